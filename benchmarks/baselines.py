"""The two baselines that ``bench_arap.py`` runs next to ``core.ARAPInterpolator``.

Both solve the same problem as ours: each frame minimizes
``sum_f |B_f(t) - A_f(t)|_F^2`` (uniform weights, report eq. 9) over the
vertex positions, with vertex ``anchor`` moving on its straight line from P to
Q (the report's section 4.4). Both take the per-triangle rotation angles and
stretches from ``core.IdealMaps`` (so that all three methods interpolate the
very same rotations, angles made consistent across neighbours); everything
else - the least-squares system, its solution and the per-frame right-hand
side - is written here in plain numpy/scipy, independently of ``core``.

(a) ``DensePinvARAP``: the report's method as written. The unknowns are
    ``(x0, y0, x1, y1, ...)`` (2n of them, as in Alexa et al. 2000); the
    normal matrix of the least-squares system is built as a dense
    ``2(n-1) x 2(n-1)`` array (the anchor's two coordinates are fixed), its
    pseudo-inverse is precomputed once with ``np.linalg.pinv`` (``hermitian=True``,
    the faster of numpy's two pinv paths for this symmetric matrix), and a
    frame is one dense matrix-vector product with it.

(b) ``ScipyARAP``: a straightforward scipy version. The same normal matrix as a
    sparse matrix (x and y share it: ``(n-1) x (n-1)``), factored once with
    ``scipy.sparse.linalg.splu`` with its default options; a frame assembles
    the two right-hand-side columns with ``np.bincount`` and calls
    ``splu(...).solve`` on them.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from shapeinterp.core import IdealMaps

__all__ = ["ScipyARAP", "DensePinvARAP", "dense_bytes", "normal_blocks", "normal_matrix"]

#: d(edge matrix)/d(corner positions): E = X_f^T D for the 3 corners X_f (3 x 2).
_D = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]])


def _gradients(P, F):
    """Per-triangle G_f (3 x 2) with B_f = X_f^T G_f for the frame's corners X_f."""
    E = np.stack([P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]], axis=2)
    return _D @ np.linalg.inv(E)


def _ideal_maps(theta, S, t):
    """A_f(t) = R(t theta_f) ((1 - t) I + t S_f), plain numpy."""
    c, s = np.cos(t * theta), np.sin(t * theta)
    R = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], 1)
    return R @ ((1 - t) * np.eye(2) + t * S)


def normal_blocks(G, F):
    """Each triangle's 3 x 3 block of the normal matrix (the same for x and y), with the
    row and column vertex of every entry: (m * 9,) values, rows and columns."""
    local = G @ np.swapaxes(G, 1, 2)  # (m, 3, 3)
    return local.ravel(), np.repeat(F, 3, axis=1).ravel(), np.tile(F, 3).ravel()


def normal_matrix(P, F, G=None):
    """The (n, n) sparse normal matrix of the x (or y) coordinates, no vertex held."""
    values, rows, cols = normal_blocks(_gradients(P, F) if G is None else G, F)
    return sp.coo_matrix((values, (rows, cols)), shape=(len(P), len(P))).tocsr()


class _Baseline:
    """What both baselines share: the rotations from ``core.IdealMaps``, the
    per-triangle blocks of the normal matrix, the per-corner terms of a
    frame's right-hand side and the anchor's straight path."""

    def __init__(self, P, Q, F, anchor):
        self.P, self.Q, self.F, self.anchor = P, Q, F, anchor
        ideal = IdealMaps(P, Q, F)
        self.theta, self.S = ideal.theta, ideal.S
        self.G = _gradients(P, F)

    def normal_blocks(self):
        """See :func:`normal_blocks`."""
        return normal_blocks(self.G, self.F)

    def corner_terms(self, t):
        """(m, 3, 2): G_f A_f(t)^T, what corner c of triangle f adds to its vertex."""
        A = _ideal_maps(self.theta, self.S, t)
        return self.G @ np.swapaxes(A, 1, 2)

    def translation(self, t):
        """(2,): where the anchor vertex is at time t."""
        return (1 - t) * self.P[self.anchor] + t * self.Q[self.anchor]


class ScipyARAP(_Baseline):
    """Baseline (b): sparse normal matrix, ``splu`` with default options.

    Parameters
    ----------
    P, Q : (n, 2) float64 arrays
    F : (m, 3) int64 array
        One connected mesh (the benchmark meshes are).
    anchor : int
    """

    def __init__(self, P, Q, F, anchor=0):
        super().__init__(P, Q, F, anchor)
        n = len(P)
        L = normal_matrix(P, F, self.G)
        self.keep = np.flatnonzero(np.arange(n) != anchor)
        self.L = L[self.keep][:, self.keep].tocsc()
        self.lu = splu(self.L)

    def rhs(self, t):
        """(n, 2) right-hand side sum_f G_f A_f(t)^T scattered to the corners."""
        C = self.corner_terms(t)
        n, idx = len(self.P), self.F.ravel()
        return np.stack([np.bincount(idx, C[:, :, 0].ravel(), minlength=n),
                         np.bincount(idx, C[:, :, 1].ravel(), minlength=n)], axis=1)

    def at(self, t):
        b = self.rhs(t)
        X = np.zeros_like(self.P)
        X[self.keep] = self.lu.solve(b[self.keep])
        return X + self.translation(t)


def dense_bytes(n):
    """Estimated peak memory of baseline (a) for n vertices.

    The dense ``N x N`` normal matrix (N = 2(n - 1)) and, inside
    ``np.linalg.pinv(hermitian=True)``, its copy, the eigenvectors, the
    LAPACK workspace and two temporaries of the same size: about 6 N^2 doubles.
    """
    N = 2 * (n - 1)
    return 6 * 8 * N * N


class DensePinvARAP(_Baseline):
    """Baseline (a): dense normal matrix, pseudo-inverse precomputed, one dense product per frame.

    Parameters
    ----------
    P, Q : (n, 2) float64 arrays
    F : (m, 3) int64 array
    anchor : int
    """

    def __init__(self, P, Q, F, anchor=0):
        super().__init__(P, Q, F, anchor)
        n = len(P)
        H = np.zeros((2 * n, 2 * n))
        values, rows, cols = self.normal_blocks()
        for d in (0, 1):  # unknowns interleaved: x_i at 2i, y_i at 2i + 1
            np.add.at(H, (2 * rows + d, 2 * cols + d), values)
        self.keep = np.flatnonzero(np.repeat(np.arange(n) != anchor, 2))
        H = H[np.ix_(self.keep, self.keep)]
        self.H_pinv = np.linalg.pinv(H, hermitian=True)

    def at(self, t):
        C = self.corner_terms(t)
        g = np.zeros(2 * len(self.P))
        np.add.at(g, 2 * self.F.ravel(), C[:, :, 0].ravel())
        np.add.at(g, 2 * self.F.ravel() + 1, C[:, :, 1].ravel())
        x = np.zeros(2 * len(self.P))
        x[self.keep] = self.H_pinv @ g[self.keep]
        return x.reshape(-1, 2) + self.translation(t)

"""Posing by handles: as-rigid-as-possible deformation (local/global).

:class:`ARAPDeformer` minimises the per-triangle ARAP energy of the
interpolators, ``sum_f w_f |J_f(X) - R_f|_F^2`` (J_f the map of triangle f
from the rest pose P to the pose X, R_f a rotation), with some vertices,
the handles, held at target positions. It alternates, after Sorkine &
Alexa (2007) and Liu et al. (2008):

- the local step: each triangle's best rotation, the closed-form 2x2 polar
  ``theta = atan2(c - b, a + d)`` of ``J_f = [[a, b], [c, d]]``, all at once;
- the global step: one solve of the normal matrix (the one the interpolators
  factor), with the handle rows eliminated; it is factored once per set of
  handles, in the constructor, and every :meth:`ARAPDeformer.solve` reuses it.
  ``with_handles(h, update=True)`` instead corrects the factorization of a
  set a few held vertices away (a pin added or removed): milliseconds, not a
  factorization, and the same solves but for rounding.

Each step minimises the energy over its own unknowns, so the energy never
increases from one iteration to the next. With ``weights="area"`` this is
the "elements" energy of libigl's ``arap_solve`` in 2D, iteration for
iteration (``tests/test_deform.py`` checks it).

Handles
-------
A handle is a vertex index (a pin: the vertex goes to its target) or a
sequence of vertex indices, a *region* (a starch pin): its vertices are held
rigid, one rotation plus a translation, exactly, not by a large weight. The
region's anchor point, the mean of its rest positions, goes to its target;
its rotation is a further unknown of the optimisation, fitted in closed form
in the local step (so a dragged region turns with the shape, and the energy
still never increases). A large weight would only approximate rigidity and
would make the system worse conditioned the stiffer it is made; the exact
constraint costs nothing in the factorization (its vertices are eliminated
like a pin's) and O(region) per iteration.

Components
----------
The energy does not see how separate pieces lie relative to each other, so
each connected component is treated on its own:

- two or more handles: solved;
- one handle: only a translation is determined; the component is
  translated as it is in ``x0`` (by default the rest pose, then the exact
  minimiser: zero energy) so that the handle's anchor point is at its
  target, and an :class:`~core.errors.InputWarning` says so;
- no handle: left where it is (as in ``x0``, or at rest), also with an
  :class:`~core.errors.InputWarning`.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Literal, NamedTuple, cast

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from .arap_system import check_arap_options
from .arraytypes import BoolArray, ComplexArray, FloatArray, IntArray
from .deform_update import CorrectedFactor
from .errors import ArrayError, InputWarning
from .handles import check_regions_apart, handle_members, parse_handles
from .ideal import RestTriangles
from .mesh import Mesh, as_integer, as_mesh, as_vertices
from .options import check_number, is_integer
from .rotation_fit import group_sum, rotation_fit, unit_rotation
from .solvers import Factorization, factor
from .system import gradient_matrix, hat_gradients, held_matrix, normal_matrix

__all__ = ["ARAPDeformer", "DeformResult", "arap_deform", "DEFAULT_TOL", "DEFAULT_ITERATIONS", "MAX_ITERATIONS",
           "UPDATE_MAX_VERTICES", "handle_members", "CorrectedFactor"]

#: Convergence tolerance of :meth:`ARAPDeformer.solve`: the largest vertex
#: move of the last iteration, relative to the rest mesh's diagonal.
DEFAULT_TOL = 1e-8
#: Iterations of :meth:`ARAPDeformer.solve` at the most when none are given.
DEFAULT_ITERATIONS = 1000
#: Largest ``iterations`` accepted.
MAX_ITERATIONS = 1_000_000
#: ``with_handles(..., update=True)`` corrects the factorization it started from
#: while at most this many vertices have changed from held to free or back
#: since (each costs a solve or two once and O(vertices) every solve after);
#: beyond, it factors anew. ``benchmarks/bench_deform.py`` measures an
#: iteration at this many against one factored anew.
UPDATE_MAX_VERTICES = 8


class DeformResult(NamedTuple):
    """What :meth:`ARAPDeformer.solve` returns.

    Attributes
    ----------
    X : (n, 2) float64 array
        The pose.
    iterations : int
        Local/global iterations done (0 when the start was already the answer).
    change : float
        Largest vertex move of the last iteration, relative to the rest
        mesh's diagonal (0.0 after no iteration).
    converged : bool
        ``change <= tol`` after at least one iteration (or no iteration
        needed: the start was the answer).
    """

    X: np.ndarray
    iterations: int
    change: float
    converged: bool


class ARAPDeformer:
    """As-rigid-as-possible posing of a mesh by handles; factors once per handle set.

    Parameters
    ----------
    P : (n, 2) array_like or Mesh
        Rest pose, or the rest mesh (:class:`core.mesh.Mesh`: trusted, not
        checked again; then F is None).
    F : (m, 3) array_like or None
        Triangles (0-based); none may have zero area at rest. None with a
        Mesh: ``ARAPDeformer(mesh, handles=[...])``.
    handles : sequence of int or of sequences of int
        Each entry a vertex (a pin) or a set of vertices held rigid (a
        region, see the module docstring). A vertex may be in one handle
        only; every handle vertex must be used by a triangle; a region
        must lie in one component, and two regions may not share a triangle.
    weights : {"uniform", "area"}
        Triangle weights, as in :class:`~core.interpolate.ARAPInterpolator`
        (``core.interpolate.WEIGHTS``).
    solver : {"cholespy", "auto", "splu"}
        Sparse factorization (:func:`core.solvers.factor`): cholespy by
        default, whose solves are the fastest; each iteration is one solve.

    Attributes
    ----------
    mesh : Mesh
    P : (n, 2) float64 array
    F : (m, 3) int64 array
    handles : tuple of (int or tuple of int)
        The handles, as given (regions as tuples).
    anchors : (h, 2) float64 array
        Rest position of each handle's anchor point: the vertex, or the
        mean of the region's vertices. ``solve(anchors)`` is the rest pose.
    labels : (n,) int64 array
        Component of each vertex (-1: used by no triangle).
    n_components : int
    translated_components, still_components : tuple of int
        Components with one handle (translated) and with none (left where they are).

    Warns
    -----
    InputWarning
        A component with one handle, or with none (see the module docstring).

    Examples
    --------
    >>> deformer = ARAPDeformer(P, F, handles=[0, 17, (40, 41, 42)])   # doctest: +SKIP
    >>> result = deformer.solve(targets)                               # doctest: +SKIP
    >>> result = deformer.solve(new_targets, x0=result.X, iterations=8)  # a drag step  # doctest: +SKIP
    """

    def __init__(self, P: ArrayLike | Mesh, F: ArrayLike | None = None, handles: Sequence[int | Sequence[int]] = (),
                 weights: Literal["uniform", "area"] = "uniform",
                 solver: Literal["cholespy", "auto", "splu"] = "cholespy"):
        check_arap_options(weights, None)
        self.mesh = as_mesh(P, F, "ARAPDeformer")  # arrays are checked once here, a Mesh not again
        self.P, self.F = self.mesh.vertices, self.mesh.faces
        self.weights, self.solver = weights, solver
        self.labels, self.n_components = self.mesh.components()
        self._size = self.mesh.scale
        self._build_rest(self.mesh.areas)
        self._set_handles(handles)

    def with_handles(self, handles: Sequence[int | Sequence[int]], update: bool = False) -> ARAPDeformer:
        """A deformer of the same rest mesh and weights with other handles.

        Shares everything that depends on the rest mesh alone (and is never
        changed) with this one. This deformer is left as it is.

        Parameters
        ----------
        handles : sequence of int or of sequences of int
            As in the constructor.
        update : bool
            False: the handles' system is factored anew, and the result is
            bit for bit a fresh ``ARAPDeformer`` with these handles. True:
            while at most ``UPDATE_MAX_VERTICES`` vertices are held where
            the factorization this deformer rests on frees them, or the
            other way round (adding or removing a pin changes one), that
            factorization is reused with a small dense correction, in
            milliseconds instead of a factorization: the same poses to
            rounding, not bit for bit (``benchmarks/bench_deform.py``
            reports how far apart and how much dearer an iteration is).
            Beyond, it factors anew, and later updates rest on that.

        Returns
        -------
        ARAPDeformer
        """
        other = object.__new__(type(self))
        other.__dict__.update({k: v for k, v in self.__dict__.items() if k in self._REST})
        other._set_handles(handles, self._base if update else None)
        return other

    #: Attributes that depend on the rest mesh and weights only (shared by ``with_handles``).
    _REST = frozenset(("mesh", "P", "F", "weights", "solver", "labels", "n_components", "_size", "_w", "_D", "_Dg", "_K",
                       "_N", "_lower"))

    # -- construction ---------------------------------------------------------------------------------

    def _set_handles(self, handles: object, base: tuple[Factorization, BoolArray] | None = None) -> None:
        self.handles, members = parse_handles(handles, self.labels)
        self._classify(members)
        self._build_handles(base)

    def _classify(self, members: list[IntArray]) -> None:
        """Components by number of handles; handle vertices, anchor points and offsets."""
        P, nc = self.P, self.n_components
        self.anchors = np.array([P[v].mean(axis=0) for v in members]).reshape(-1, 2)
        self._handle_comp = np.array([self.labels[v[0]] for v in members], np.int64)
        per_comp = np.bincount(self._handle_comp, minlength=nc)
        self.translated_components = tuple(int(c) for c in np.flatnonzero(per_comp == 1))
        self.still_components = tuple(int(c) for c in np.flatnonzero(per_comp == 0))
        self._solved = per_comp >= 2
        self._translated_handles = np.flatnonzero(per_comp[self._handle_comp] == 1)
        for comps, what in ((self.translated_components, "has one handle: only a translation is determined, "
                             "so it moves with the handle, unrotated and unbent"),
                            (self.still_components, "has no handle: it is left where it is")):
            if comps:
                names = ", ".join(str(c) for c in comps[:5]) + (", ..." if len(comps) > 5 else "")
                word = "component" if len(comps) == 1 else "components"
                warnings.warn(InputWarning(f"{word} {names} (of {nc}, numbered from 0) {what}; "
                                           f"add a handle to pose it"), stacklevel=4)
        # Handle vertices of solved components, each with its handle and offset from the anchor.
        hv = np.concatenate(members)
        hk = np.repeat(np.arange(len(members)), [len(v) for v in members])
        keep = self._solved[self._handle_comp[hk]]
        self._hv, self._hk = hv[keep], hk[keep]
        self._hoff = self._complex(P[self._hv] - self.anchors[self._hk])
        is_region = np.array([not is_integer(h) and len(cast("Sequence[int]", h)) > 1 for h in self.handles])
        self._regions = np.flatnonzero(is_region & self._solved[self._handle_comp])
        self._region_vertex = is_region[self._hk]  # which of _hv are region vertices

    def _build_rest(self, areas: FloatArray) -> None:
        n, F, P = len(self.P), self.F, self.P
        rest = RestTriangles(P, F, areas)
        s = rest.scale
        Gx, Gy = hat_gradients(rest.start_inverse)
        self._w = np.ones(len(F)) if self.weights == "uniform" else np.abs(areas)
        # With g_c = Gx[c] + i Gy[c], the gradient of corner c's hat function (in P's units: times s):
        # sum_c conj(g_c) x_c = (a + d) + i (c - b), whose angle is the local step's rotation of
        # J_f = [[a, b], [c, d]], and sum_c g_c x_c = (a - d) + i (c + b), for the energy.
        G = gradient_matrix(n, F, Gx, Gy, None, length=s).T  # (m, n)
        self._D, self._Dg = G.conj().tocsr(), G.tocsr()
        # Global step: N x = K z with z = exp(i theta) per triangle (built in the unit box, x in P's units).
        self._K = gradient_matrix(n, F, Gx, Gy, self._w, length=1.0 / s).tocsr()
        # The lower triangle with its duplicates (one entry per pair of corners of every triangle) added
        # up once here: each handle set's matrix is then a third as many triplets for cholespy to sort.
        lower = normal_matrix(n, F, Gx, Gy, None if self.weights == "uniform" else self._w, np.empty(0, np.int64))
        lower.sum_duplicates()
        self._lower = lower
        self._N = (lower + lower.T - sp.diags(lower.diagonal())).tocsr()

    def _build_handles(self, base: tuple[Factorization, BoolArray] | None = None) -> None:
        """The global step's system; ``base`` (factorization, held mask): correct that one if it is near."""
        n, N, lower = len(self.P), self._N, self._lower
        # Held: handle vertices of solved components, every vertex of the others, unused vertices.
        free = self._solved[self.labels] & (self.labels >= 0)
        free[self._hv] = False
        self._free = np.flatnonzero(free)
        self._held = np.flatnonzero(~free)
        changed = None if base is None else int(np.count_nonzero(base[1] == free))
        if base is not None and changed is not None and changed <= UPDATE_MAX_VERTICES:  # both or neither None
            self._base = base
            self._factor = base[0] if changed == 0 else CorrectedFactor(base[0], N, base[1], ~free)
        else:
            self._factor = factor(held_matrix(n, lower.row, lower.col, lower.data, self._held), self.solver,
                                  lower=True)
            self._base = (self._factor, ~free)  # what updates from this deformer correct
        self._coupling = N[self._free][:, self._hv].tocsr()  # free rows' entries at handle vertices
        self._rv = np.flatnonzero(self._region_vertex)  # positions in _hv of region vertices
        if len(self._regions):
            region = np.isin(self._hk, self._regions)
            check_regions_apart(self.F, len(self.P), self._hv[region], self._hk[region])
            rows = self._hv[self._rv]
            self._region_rows = N[rows].tocsr()
            block = N[rows][:, rows].tocoo()
            rk = self._hk[self._rv]
            same = rk[block.row] == rk[block.col]
            off = self._hoff[self._rv]
            kappa = np.conj(off[block.row[same]]) * block.data[same] * off[block.col[same]]
            self._kappa = np.bincount(rk[block.row[same]], kappa.real, minlength=len(self.handles))

    @staticmethod
    def _complex(XY: ArrayLike) -> ComplexArray:
        return np.ascontiguousarray(XY, dtype=np.float64).view(np.complex128).ravel()

    # -- queries --------------------------------------------------------------------------------------

    def energy(self, X: ArrayLike) -> float:
        """ARAP energy of a pose, each triangle with its best rotation.

        Parameters
        ----------
        X : (n, 2) array_like

        Returns
        -------
        float
            ``sum_f w_f min_R |J_f(X) - R|_F^2``, with the area weights
            measured in the rest pose scaled into the unit box (so the
            value does not depend on units); 0 for a rigid motion of P.
        """
        x = self._complex(as_vertices(X, "X", n=len(self.P)))
        q, r = np.abs(self._D @ x), np.abs(self._Dg @ x)
        # |J|^2 = (|q|^2 + |r|^2) / 2 and max_R tr(R^T J) = |q|.
        return float(self._w @ (0.5 * (q - 2.0) ** 2 + 0.5 * r * r))

    def handle_points(self, X: ArrayLike) -> np.ndarray:
        """Where each handle's anchor point is in pose X (a vertex, or the mean of a region's vertices).

        Parameters
        ----------
        X : (n, 2) array_like

        Returns
        -------
        (h, 2) float64 array
            ``solve(handle_points(X))`` keeps the handles where X has them.
        """
        X = as_vertices(X, "X", n=len(self.P))
        out = np.zeros((len(self.handles), 2))
        idx = np.repeat(np.arange(len(self.handles)), [len(self._members(k)) for k in range(len(self.handles))])
        verts = np.fromiter((v for k in range(len(self.handles)) for v in self._members(k)), np.int64)
        np.add.at(out, idx, X[verts])
        return out / np.bincount(idx)[:, None]

    # -- solving --------------------------------------------------------------------------------------

    def _targets(self, targets: ArrayLike) -> FloatArray:
        h = len(self.handles)
        T = as_vertices(targets, "targets")
        if len(T) != h:
            raise ArrayError(f"targets must have shape ({h}, 2), one row per handle, got {T.shape}")
        return T

    def solve(self, targets: ArrayLike, x0: ArrayLike | None = None, iterations: int | None = None,
              tol: float = DEFAULT_TOL) -> DeformResult:
        """Pose the mesh with each handle's anchor point at its target.

        Parameters
        ----------
        targets : (h, 2) array_like
            One row per handle, in the order of ``handles``.
        x0 : (n, 2) array_like, optional
            Start (warm start): e.g. the previous drag step's pose. Its
            handles are first moved onto their targets (a region rigidly,
            with the rotation that fits it best), as libigl does. Default:
            the rest pose moved by the rigid motion that fits the handles
            best (per component), so a rigid motion of every handle gives
            that motion at once.
        iterations : int, optional
            Most local/global iterations (0 to ``MAX_ITERATIONS``);
            default ``DEFAULT_ITERATIONS``.
        tol : float
            Stop once an iteration moves no vertex by more than ``tol``
            times the rest mesh's diagonal; 0 runs every iteration.

        Returns
        -------
        DeformResult
            ``(X, iterations, change, converged)``. Targets at the rest
            anchor points give P itself, bit for bit, with 0 iterations
            (components with fewer than two handles as described above).

        Raises
        ------
        ArrayError
            Targets of the wrong shape or not finite; a bad x0, iterations or tol.
        """
        T = self._targets(targets)
        n = len(self.P)
        iterations = DEFAULT_ITERATIONS if iterations is None else as_integer(iterations, "iterations", 0,
                                                                                  MAX_ITERATIONS)
        check_number("tol", tol, minimum=0)
        X = self.P.copy() if x0 is None else as_vertices(x0, "x0", n=n)
        self._translate(X, T)
        if not self._solved.any():
            return DeformResult(X, 0, 0.0, True)
        if np.array_equal(T, self.anchors):  # the exact minimiser (zero energy)
            solved = self._solved[self.labels] & (self.labels >= 0)
            X[solved] = self.P[solved]
            return DeformResult(X, 0, 0.0, True)
        x, t = self._complex(X), self._complex(T)
        if x0 is None:
            self._rigid_start(x, t)
        u = self._region_rotations(x)
        x[self._hv] = t[self._hk] + u[self._hk] * self._hoff
        change, done = 0.0, 0
        while done < iterations:
            x_new = self._iterate(x, t, u)
            change = float(np.abs(x_new - x).max(initial=0.0)) / self._size
            x, done = x_new, done + 1
            if change <= tol:
                break
        X = x.view(np.float64).reshape(n, 2)
        return DeformResult(X, done, change, done > 0 and change <= tol)

    def _translate(self, X: FloatArray, T: FloatArray) -> None:
        """Components with one handle: translated as they are in X, the handle's anchor point onto its target."""
        if not self.translated_components:
            return
        k = self._translated_handles
        shift = np.zeros((self.n_components, 2))
        shift[self._handle_comp[k]] = T[k] - self.handle_points(X)[k]
        part = np.isin(self.labels, self.translated_components)
        X[part] += shift[self.labels[part]]

    def _members(self, k: int) -> tuple[int, ...]:
        return handle_members(self.handles[k])

    def _rigid_start(self, x: ComplexArray, t: ComplexArray) -> None:
        """The rest pose moved, per solved component, by the rigid motion best fitting its handles."""
        solved = np.flatnonzero(self._solved[self._handle_comp])
        if not len(solved):
            return
        comp = self._handle_comp[solved]
        u, ms, md = rotation_fit(self._complex(self.anchors)[solved], t[solved], comp, self.n_components)
        part = np.flatnonzero(self._solved[self.labels] & (self.labels >= 0))
        c = self.labels[part]
        x[part] = md[c] + u[c] * (self._complex(self.P)[part] - ms[c])

    def _region_rotations(self, x: ComplexArray) -> ComplexArray:
        """Rotation of each region (unit complex, per handle; 1 for pins) best fitting its vertices in x."""
        u = np.ones(len(self.handles), np.complex128)
        if len(self._regions):
            rv = self._rv
            fit, _, _ = rotation_fit(self._hoff[rv], x[self._hv[rv]], self._hk[rv], len(self.handles))
            u[self._regions] = fit[self._regions]
        return u

    def _iterate(self, x: ComplexArray, t: ComplexArray, u: ComplexArray) -> ComplexArray:
        """One local/global iteration from x (handles at their targets); u, the regions' rotations, is updated."""
        z = unit_rotation(self._D @ x)  # local step: each triangle's rotation
        b = self._K @ z
        if len(self._regions):  # each region's rotation, the other unknowns held
            rv, rk = self._rv, self._hk[self._rv]
            off = self._hoff[rv]
            grad = np.conj(off) * (self._region_rows @ x - b[self._hv[rv]])
            h = group_sum(grad, rk, len(self.handles)) - u * self._kappa
            fit = unit_rotation(-h, fallback=u)
            u[self._regions] = fit[self._regions]
            x = x.copy()
            x[self._hv] = t[self._hk] + u[self._hk] * self._hoff
        b[self._free] -= self._coupling @ x[self._hv]  # global step, handles eliminated
        b[self._held] = x[self._held]
        n = len(x)
        out = self._factor.solve(b.view(np.float64).reshape(n, 2)).view(np.complex128).ravel()
        out[self._held] = x[self._held]
        return out


def arap_deform(P: ArrayLike, F: ArrayLike, handles: Sequence[int | Sequence[int]], targets: ArrayLike,
                weights: Literal["uniform", "area"] = "uniform", x0: ArrayLike | None = None,
                iterations: int | None = None, tol: float = DEFAULT_TOL) -> np.ndarray:
    """One-call ARAP posing: ``ARAPDeformer(P, F, handles, weights).solve(targets, x0, iterations, tol).X``.

    Parameters
    ----------
    P : (n, 2) array_like
    F : (m, 3) array_like
    handles : sequence of int or of sequences of int
    targets : (h, 2) array_like
    weights : {"uniform", "area"}
    x0 : (n, 2) array_like, optional
    iterations : int, optional
    tol : float

    Returns
    -------
    (n, 2) float64 array
    """
    return ARAPDeformer(P, F, handles, weights).solve(targets, x0, iterations, tol).X


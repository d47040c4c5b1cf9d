"""Sparse assembly of the ARAP least-squares system (factored once, solved per frame).

The frame's map of triangle f is ``B_f = sum_c x_c G_f[c]`` over its three
corners, with ``G_f`` the gradients of the hat functions of the start
triangle; minimizing ``sum_f w_f |B_f - A_f(t)|_F^2`` gives one normal
matrix, the same for x and y and for every t, and a right-hand side that
depends on t only through ``exp(i t theta_f)``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .arraytypes import AnyArray, ComplexArray, FloatArray, IntArray

__all__ = ["index_dtype", "hat_gradients", "normal_matrix", "rhs_matrices", "gradient_matrix", "held_matrix"]


def index_dtype(n: int) -> type[np.int32] | type[np.int64]:
    """32-bit sparse indices where they fit (half the memory, and what cholespy takes)."""
    return np.int32 if n < 2**31 - 1 else np.int64


def hat_gradients(start_inverse: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Gradients of each triangle's three hat functions.

    Parameters
    ----------
    start_inverse : (m, 2, 2) float64 array
        Inverse edge matrices of the start triangles.

    Returns
    -------
    Gx, Gy : (3, m) float64 arrays
        Corner c of triangle f contributes ``x_c [Gx[c, f], Gy[c, f]]`` to
        the triangle's map B_f; the three corners' gradients sum to zero.
    """
    inv = start_inverse
    Gx, Gy = np.empty((3, len(inv))), np.empty((3, len(inv)))
    Gx[1], Gx[2], Gy[1], Gy[2] = inv[:, 0, 0], inv[:, 1, 0], inv[:, 0, 1], inv[:, 1, 1]
    np.add(Gx[1], Gx[2], out=Gx[0])
    np.negative(Gx[0], out=Gx[0])
    np.add(Gy[1], Gy[2], out=Gy[0])
    np.negative(Gy[0], out=Gy[0])
    return Gx, Gy


def normal_matrix(n: int, F: IntArray, Gx: FloatArray, Gy: FloatArray, w: FloatArray | None,
                  held: IntArray) -> sp.coo_matrix:
    """Lower triangle of the ARAP normal matrix, as coordinate triplets.

    One entry per pair of corners of every triangle (duplicates add up). A
    held vertex's row and column are the identity's instead (its entries
    from triangles are zeroed), so the right-hand side is used as it is and
    the held vertices come out 0.

    Parameters
    ----------
    n : int
    F : (m, 3) int64 array
    Gx, Gy : (3, m) float64 arrays
        From ``hat_gradients``.
    w : (m,) float64 array or None
        Triangle weights; None for uniform.
    held : (h,) int64 array

    Returns
    -------
    (n, n) scipy.sparse.coo_matrix
    """
    m = len(F)
    index = index_dtype(n)
    Fi = F.T.astype(index)
    rows, cols, vals = np.empty(6 * m, index), np.empty(6 * m, index), np.empty(6 * m)
    for p, (a, b) in enumerate(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))):
        s = slice(p * m, (p + 1) * m)
        if a == b:
            rows[s] = cols[s] = Fi[a]
        else:
            np.maximum(Fi[a], Fi[b], out=rows[s])
            np.minimum(Fi[a], Fi[b], out=cols[s])
        np.multiply(Gx[a], Gx[b], out=vals[s])
        vals[s] += Gy[a] * Gy[b]
        if w is not None:
            vals[s] *= w
    return held_matrix(n, rows, cols, vals, held)


def held_matrix(n: int, rows: AnyArray, cols: AnyArray, vals: FloatArray, held: IntArray) -> sp.coo_matrix:
    """A matrix's coordinate triplets with the held rows and columns made the identity's.

    Parameters
    ----------
    n : int
    rows, cols : (k,) integer arrays
    vals : (k,) float64 array
        Not changed: the result has its own copy.
    held : (h,) int64 array

    Returns
    -------
    (n, n) scipy.sparse.coo_matrix
        The entries in a held row or column are 0, and each held vertex has
        a 1 on the diagonal (the triplets then the h diagonal entries).
    """
    nh = len(held)
    is_held = np.zeros(n, bool)
    is_held[held] = True
    out_rows, out_cols, out_vals = (np.concatenate((a, np.empty(nh, a.dtype))) for a in (rows, cols, vals))
    k = len(vals)
    out_vals[:k][is_held[rows] | is_held[cols]] = 0.0
    out_rows[k:], out_cols[k:], out_vals[k:] = held, held, 1.0
    return sp.coo_matrix((out_vals, (out_rows, out_cols)), shape=(n, n))


def rhs_matrices(n: int, F: IntArray, Gx: FloatArray, Gy: FloatArray, S: FloatArray, w: FloatArray | None,
                 length: float = 1.0) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """The two (n, m) complex matrices of a frame's right-hand side.

    With the frame's x + iy as one complex number, corner c of triangle f
    adds ``w G_f[c] A_f(t)^T = exp(i t theta_f) (g + t (h - g))`` with
    ``g = w G_f[c]`` and ``h = w G_f[c] S_f^T``; so ``b = Kg z + t Kd z``
    for ``z = exp(i t theta)``, one column per triangle.

    Parameters
    ----------
    n : int
    F : (m, 3) int64 array
    Gx, Gy : (3, m) float64 arrays
    S : (m, 2, 2) float64 array
        Stretch of each ideal map.
    w : (m,) float64 array or None
    length : float
        Unit of the solution: the matrices are multiplied by it, so a
        system built in the unit box (``core.mesh.unit_scale``) gives
        frames in the caller's units with no work per frame. A power of
        two keeps this exact.

    Returns
    -------
    Kg, Kd : (n, m) complex128 scipy.sparse.csc_matrix
    """
    m = len(F)
    s00, s01, s10, s11 = S[:, 0, 0] - 1.0, S[:, 0, 1].copy(), S[:, 1, 0].copy(), S[:, 1, 1] - 1.0
    g, d = np.empty((m, 3), dtype=np.complex128), np.empty((m, 3), dtype=np.complex128)
    for c in range(3):  # entry by entry: no (m, 3, 2) temporaries
        g.real[:, c], g.imag[:, c] = Gx[c], Gy[c]
        dx, dy = d.real[:, c], d.imag[:, c]  # h - g
        np.multiply(Gx[c], s00, out=dx)
        dx += Gy[c] * s01
        np.multiply(Gx[c], s10, out=dy)
        dy += Gy[c] * s11
    weight = _weight(m, w, length)
    g *= weight[:, None]
    d *= weight[:, None]
    return _corner_matrix(n, F, g), _corner_matrix(n, F, d)


def gradient_matrix(n: int, F: IntArray, Gx: FloatArray, Gy: FloatArray, w: FloatArray | None,
                    length: float = 1.0) -> sp.csc_matrix:
    """The (n, m) complex matrix of the weighted hat gradients, ``Kg`` of :func:`rhs_matrices`.

    Column f holds ``w_f (Gx[c, f] + i Gy[c, f])`` at the rows of the
    triangle's corners c. With the stretch of triangle f written as
    ``S = p I + [[Re rho, Im rho], [Im rho, -Re rho]]`` and ``z`` its rotation
    ``exp(i theta)``, the right-hand side of maps ``A = R(theta) S`` is
    ``Kg (p z) + conj(Kg) (rho z)`` (:mod:`core.keyframes`).

    Parameters
    ----------
    n : int
    F : (m, 3) int64 array
    Gx, Gy : (3, m) float64 arrays
    w : (m,) float64 array or None
    length : float
        As in :func:`rhs_matrices`.

    Returns
    -------
    (n, m) complex128 scipy.sparse.csc_matrix
    """
    m = len(F)
    g = np.empty((m, 3), dtype=np.complex128)
    for c in range(3):
        g.real[:, c], g.imag[:, c] = Gx[c], Gy[c]
    g *= _weight(m, w, length)[:, None]
    return _corner_matrix(n, F, g)


def _weight(m: int, w: FloatArray | None, length: float) -> FloatArray:
    return np.full(m, float(length)) if w is None else w * length


def _corner_matrix(n: int, F: IntArray, K: ComplexArray) -> sp.csc_matrix:
    """(n, m) csc matrix with K[f, c] at row F[f, c] of column f."""
    m = len(F)
    index = index_dtype(n)
    corners, starts = F.astype(index).ravel(), np.arange(0, 3 * m + 1, 3, dtype=index)
    return sp.csc_matrix((K.ravel(), corners, starts), shape=(n, m))

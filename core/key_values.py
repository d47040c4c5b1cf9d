"""The per-key values of a keyframe sequence and how they are blended.

Each key k of a sequence (:mod:`core.keyframes`) is kept as one row of a
``(K, 4 m)`` float64 array: the rotation angle of each triangle's ideal map
from the rest pose (continued from the previous key's, plus the segment's
whole turns), then the isotropic stretch p, then the deviatoric stretch
``rho = a + i b`` (re, im interleaved) of ``S = [[p + a, b], [b, p - a]]``;
with ``stretch="log"``, those of ``log S``. A frame blends at most four
rows with weights (:func:`blend`): the piecewise sequence two, the smooth
one a Hermite spline's four, whose tangents :func:`tangent_matrix` gives.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .angles import AngleForest
from .arraytypes import ComplexArray, FloatArray, IntArray
from .errors import ArrayError
from .ideal import IdealMaps, RestTriangles

__all__ = ["key_values", "blend", "tangent_matrix", "log_stretch", "exp_stretch", "wrap_pi", "BLEND_COLUMNS"]


def key_values(P: np.ndarray, F: np.ndarray, poses: Sequence[np.ndarray], rest: RestTriangles, forest: AngleForest,
               turns: Sequence[int], stretch: str) -> np.ndarray:
    """(K, 4 m) float64, read-only: each key's angles, then p, then rho (re, im interleaved).

    Parameters
    ----------
    P : (n, 2) float64 array
        The rest pose.
    F : (m, 3) int64 array
    poses : sequence of K (n, 2) float64 arrays
        The keys' poses.
    rest : RestTriangles
        The rest pose's triangles (``rest.areas`` weigh the mean angles).
    forest : tuple
        ``core.angles.angle_forest(F)`` (e.g. ``Mesh.angle_forest``).
    turns : sequence of K - 1 int
        Whole turns added to each segment's mean angle change.
    stretch : {"linear", "log"}

    Returns
    -------
    (K, 4 m) float64 array

    Raises
    ------
    ArrayError
        ``stretch="log"`` with a key whose triangles are inverted or collapsed.
    """
    K, m = len(poses), len(F)
    values = np.empty((K, 4 * m))
    w = np.abs(rest.areas)
    face_labels: IntArray | None = None
    for k, pose in enumerate(poses):
        maps = IdealMaps(P, pose, F, rest=rest, forest=forest)
        theta = maps.theta
        if face_labels is None:
            face_labels = maps.face_labels
            count = int(face_labels.max()) + 1 if m else 0
            total_w = np.maximum(np.bincount(face_labels, w, minlength=count), 1e-300)
        if k > 0:  # continue from the previous key: mean change in (-pi, pi] + turns
            change = np.bincount(face_labels, w * (theta - values[k - 1, :m]), minlength=count) / total_w
            whole = np.round((wrap_pi(change) - change) / (2 * np.pi)) + turns[k - 1]
            theta = theta + (2 * np.pi) * whole[face_labels]  # S = R^T A is the same for theta + 2 pi j
        values[k, :m] = theta
        S = maps.S
        del maps
        p, a, b = (S[:, 0, 0] + S[:, 1, 1]) / 2, (S[:, 0, 0] - S[:, 1, 1]) / 2, (S[:, 0, 1] + S[:, 1, 0]) / 2
        if stretch == "log":
            p, a, b = log_stretch(p, a, b, k)
        values[k, m:2 * m] = p
        rho = values[k, 2 * m:].view(np.complex128)
        rho.real, rho.imag = a, b
    values.setflags(write=False)
    return values


def wrap_pi(x: FloatArray) -> FloatArray:
    """x shifted by a multiple of 2 pi into (-pi, pi]."""
    return x - 2 * np.pi * np.ceil((x - np.pi) / (2 * np.pi))


#: Columns of one matrix-vector product of the blend (:func:`blend`): BLAS takes
#: such a product in one thread, and the keys' rows stay in cache.
BLEND_COLUMNS = 16384


def blend(w: FloatArray, V: FloatArray, lo: int, hi: int) -> FloatArray:
    """``w @ V[:, lo:hi]``, in blocks of ``BLEND_COLUMNS`` columns.

    OpenBLAS spreads a larger product over every core, which costs up to
    40 times more on a loaded machine than the product itself
    (``benchmarks/bench_keyframes.py``); the loop is over blocks of
    thousands of triangles.
    """
    if hi - lo <= BLEND_COLUMNS:
        return w @ V[:, lo:hi]
    out = np.empty(hi - lo)
    for a in range(lo, hi, BLEND_COLUMNS):
        b = min(a + BLEND_COLUMNS, hi)
        out[a - lo:b - lo] = w @ V[:, a:b]
    return out


def tangent_matrix(times: FloatArray) -> FloatArray:
    """(K, K): row k gives key k's tangent (per second) as a combination of the keys' values.

    Interior keys take the three-point derivative of the parabola through
    the key and its neighbours (non-uniform spacing); the end keys the
    slope of their segment.
    """
    K = len(times)
    D = np.zeros((K, K))
    h = np.diff(times)
    D[0, 0], D[0, 1] = -1 / h[0], 1 / h[0]
    D[-1, -2], D[-1, -1] = -1 / h[-1], 1 / h[-1]
    for k in range(1, K - 1):  # over keys, not triangles
        before, after = h[k - 1], h[k]
        D[k, k + 1] = before / (after * (before + after))
        D[k, k - 1] = -after / (before * (before + after))
        D[k, k] = -D[k, k + 1] - D[k, k - 1]
    return D


def log_stretch(p: FloatArray, a: FloatArray, b: FloatArray, k: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(p, a, b) of log S for S = [[p + a, b], [b, p - a]]; S must be positive definite."""
    d = np.hypot(a, b)
    low = p - d
    bad = np.flatnonzero(~(low > 0))
    if len(bad):
        raise ArrayError(f"stretch='log' needs every triangle un-inverted, but key {k} has {len(bad)} inverted "
                         f"or collapsed triangles (the first is {int(bad[0])}); use stretch='linear'")
    high = p + d
    lp = (np.log(high) + np.log(low)) / 2
    half = (np.log(high) - np.log(low)) / 2
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(d > 0, half / d, 0.0)
    return lp, a * scale, b * scale


def exp_stretch(lp: FloatArray, lrho: ComplexArray) -> tuple[FloatArray, ComplexArray]:
    """(p, rho) of exp(L) for the log-stretch L given as (lp, lrho)."""
    size = np.abs(lrho)
    grow = np.exp(lp)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(size > 0, np.sinh(size) / size, 1.0)
    return grow * np.cosh(size), lrho * (grow * ratio)

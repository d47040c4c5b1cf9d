"""Pixel spans of triangles: the rows of pixel centres each one covers, and per-face affine maps.

The scan conversion of :mod:`app.raster` (its conventions: pixel centres, the top-left rule): every
triangle's rows at once, with numpy array operations, never a Python loop over triangles.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from ...core.errors import ArrayError

__all__ = ["as_points", "span_pairs", "sample_centres", "affine_maps", "evaluate_maps"]


def _first_centre(v: np.ndarray, limit: int) -> np.ndarray:
    """Smallest integer k with ``k + 0.5 >= v``, clipped to ``0..limit`` (int64; 0 for NaN).

    ``v - 0.5`` is exact for ``v > 0.5`` (same binade, or Sterbenz), so the
    ceiling is exact wherever the result is not clipped to 0. NaN comes from
    an edge whose slope overflows (x spanning 1e300 over a pixel row, say)
    where a row crosses it at its end (0 * inf): clipped like the rest.
    """
    k = np.subtract(v, 0.5)
    np.ceil(k, out=k)
    np.fmax(k, 0, out=k)  # (fmax, unlike clip, takes 0 over NaN)
    np.minimum(k, limit, out=k)
    return k.astype(np.int64)


def as_points(P: ArrayLike) -> np.ndarray:
    """Screen points as an (n, 2) float64 array; :class:`core.ArrayError` for another shape."""
    P = np.asarray(P, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] != 2:
        raise ArrayError(f"screen points must have shape (n, 2), got {P.shape}")
    return P


def _sorted_by_y(x: Iterable[np.ndarray], y: Iterable[np.ndarray]) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Corners of each triangle ordered by y: three (x, y) pairs of 1-D arrays (a sorting network)."""
    xs, ys = list(x), list(y)
    for a, b in ((0, 1), (1, 2), (0, 1)):
        swap = ys[a] > ys[b]
        xs[a], xs[b] = np.where(swap, xs[b], xs[a]), np.where(swap, xs[a], xs[b])
        ys[a], ys[b] = np.minimum(ys[a], ys[b]), np.maximum(ys[a], ys[b])
    return xs, ys


def _slope(xa: np.ndarray, ya: np.ndarray, xb: np.ndarray, yb: np.ndarray) -> np.ndarray:
    """dx/dy of edges from (xa, ya) to (xb, yb) with ya <= yb; 0 for horizontal ones (never crossed)."""
    dy = yb - ya
    return (xb - xa) / np.where(dy == 0, 1.0, dy)


def _spans(x: np.ndarray, y: np.ndarray, width: int, height: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Pixel spans of triangles with corners ``x[k], y[k]`` (three (m,) arrays each).

    A triangle with corners sorted by y is cut at its middle corner into a
    top half (rows with ``y0 <= yc < y1``) and a bottom half
    (``y1 <= yc < y2``); in each, a row's span lies between the long edge
    (corner 0 to 2) and that half's short edge. An edge's crossing of a row
    is always ``x_low + (yc - y_low) * slope`` from its lower end, the same
    operations in both triangles that share it.

    Returns
    -------
    face, row, i0, i1 : (s,) int64 arrays
        Triangle (index into the arrays given), pixel row, first column and
        end column (exclusive) of each span; some spans are empty.
    """
    with np.errstate(over="ignore", invalid="ignore"):  # overflowing slopes: see _first_centre
        (x0, x1, x2), (y0, y1, y2) = _sorted_by_y(x, y)
        r0, r1, r2 = (_first_centre(v, height) for v in (y0, y1, y2))
        m = len(x0)
        counts = np.concatenate([r1 - r0, r2 - r1])  # top halves, then bottom halves
        rows = int(counts.sum())
        if rows == 0:
            return (np.empty(0, np.int64),) * 4
        long_slope = _slope(x0, y0, x2, y2)
        short_x, short_y = np.concatenate([x0, x1]), np.concatenate([y0, y1])
        short_slope = np.concatenate([_slope(x0, y0, x1, y1), _slope(x1, y1, x2, y2)])
        half = np.repeat(np.arange(2 * m), counts)
        first = np.concatenate([r0, r1])
        row = np.arange(rows) - np.repeat(np.cumsum(counts) - counts - first, counts)
        face = half % m if m else half
        yc = row + 0.5
        a = np.take(x0, face) + (yc - np.take(y0, face)) * np.take(long_slope, face)
        b = np.take(short_x, half) + (yc - np.take(short_y, half)) * np.take(short_slope, half)
        i0 = _first_centre(np.minimum(a, b), width)
        i1 = np.maximum(_first_centre(np.maximum(a, b), width), i0)
    return face, row, i0, i1


def span_pairs(x: np.ndarray, y: np.ndarray, width: int, height: int) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, ...]]:
    """Every (sample, triangle) pair of triangles with corners ``x, y`` ((3, m) arrays), with overlaps.

    Returns
    -------
    index, rank : (k,) int64 arrays
        Flat sample index (row-major, ``width`` per row) and triangle of each pair.
    spans : tuple
        Triangle, row, first column and length of each span ((s,) int64
        arrays; the pairs are the spans' samples in order), and the span of
        each pair ((k,) int32: one ``repeat``, then gathers, which are
        cheaper than a ``repeat`` of each per-span array over spans a few
        samples long).
    """
    face, row, i0, i1 = _spans(x, y, width, height)
    length = i1 - i0
    total = int(length.sum())
    start = np.cumsum(length) - length
    span = np.repeat(np.arange(len(length), dtype=np.int32), length)
    index = np.arange(total) - np.take(start - (row * width + i0), span)
    return index, np.take(face, span), (face, row, i0, length, span)


def sample_centres(index: np.ndarray, columns: int) -> np.ndarray:
    """Sample centres (x, y) of flat indices, (k, 2) float64."""
    row, col = np.divmod(index, columns)
    return np.column_stack([col + 0.5, row + 0.5])


def affine_maps(P: np.ndarray, F: np.ndarray, corner_values: np.ndarray) -> np.ndarray:
    """Per-face affine maps of values given at the corners: ``value = G[f] @ (x, y, 1)``.

    Parameters
    ----------
    P : (n, 2) float array
    F : (m, 3) int array
    corner_values : (m, 3, d) array

    Returns
    -------
    (m, d, 3) float64 array
        Zero-area faces get constant maps (their first corner's value).
    """
    T = P[F]
    a = T[:, 0]
    e1, e2 = T[:, 1] - a, T[:, 2] - a
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    inv = np.where(det == 0, 0.0, 1.0 / np.where(det == 0, 1.0, det))
    V = np.asarray(corner_values, dtype=np.float64)
    d1, d2 = V[:, 1] - V[:, 0], V[:, 2] - V[:, 0]  # (m, d)
    # barycentric (l1, l2) = M (p - a) with M = [[e2y, -e2x], [-e1y, e1x]] / det
    gx = (d1 * e2[:, 1:] - d2 * e1[:, 1:]) * inv[:, None]
    gy = (d2 * e1[:, :1] - d1 * e2[:, :1]) * inv[:, None]
    g0 = V[:, 0] - gx * a[:, :1] - gy * a[:, 1:]
    return np.stack([gx, gy, g0], axis=-1)


def evaluate_maps(G: np.ndarray, index: np.ndarray, face: np.ndarray, columns: int, dtype: DTypeLike) -> np.ndarray:
    """Affine maps ``G`` (m, d, 3) of ``face`` evaluated at samples ``index``: (k, d)."""
    xy = sample_centres(index, columns)
    g = G[face]
    return (g[..., 0] * xy[:, :1] + g[..., 1] * xy[:, 1:] + g[..., 2]).astype(dtype)

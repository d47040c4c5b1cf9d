"""The fill engine: which triangle covers each sample of a pixel grid (:func:`rasterize`, :class:`Raster`),
and the outline's anti-aliasing fringe (:class:`Boundary`, :class:`Fringe`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from ...core.errors import ArrayError
from ...core.geometry import unique_edges
from ...core.mesh import as_faces
from ...core.options import check_integer
from .spans import affine_maps, as_points, evaluate_maps, sample_centres, span_pairs

__all__ = ["Raster", "Fringe", "Boundary", "rasterize", "rasterize_checked"]


class Raster:
    """The triangles covering each sample of a pixel grid (made by :func:`rasterize`).

    Attributes
    ----------
    width, height : int
        Size of the picture in pixels.
    samples : int
        Samples per pixel along each axis; the sample grid is
        :attr:`grid_shape`, ``(height * samples, width * samples)``.
    index : (k,) int64 array
        The covered samples, each once, as flat (row-major) indices into the
        sample grid, in no particular order.
    face : (k,) int64 array
        The face covering each of them (an index into the ``F`` given).
    points : (n, 2) float64 array
        The screen points in sample-grid units (``P * samples``).
    faces : (m, 3) int64 array
    """

    def __init__(self, width: int, height: int, samples: int, index: np.ndarray, face: np.ndarray, points: np.ndarray, faces: np.ndarray,
                 ranks: np.ndarray, drawn: np.ndarray, spans: tuple[np.ndarray, ...] | None = None) -> None:
        self.width, self.height, self.samples = int(width), int(height), int(samples)
        self.index, self.face, self.points, self.faces = index, face, points, faces
        self._ranks, self._drawn = ranks, drawn  # flat image of drawing ranks (-1: none); rank -> face
        self._spans = spans  # (face, row, first column, length, span of each sample) when index lists the spans' samples in order

    @property
    def grid_shape(self) -> tuple[int, int]:
        """(int, int) : rows and columns of the sample grid."""
        return self.height * self.samples, self.width * self.samples

    def face_image(self) -> np.ndarray:
        """The face of every sample, -1 where none.

        Returns
        -------
        :attr:`grid_shape` int64 array
        """
        out = np.full(self.grid_shape[0] * self.grid_shape[1], -1, dtype=np.int64)
        out[self.index] = self.face
        return out.reshape(self.grid_shape)

    def sample_xy(self) -> np.ndarray:
        """Positions of the covered samples in sample-grid pixels (sample centres are at +0.5).

        Returns
        -------
        (k, 2) float64 array
        """
        return sample_centres(self.index, self.grid_shape[1])

    def interpolate(self, values: ArrayLike, dtype: DTypeLike = np.float32, _maps: np.ndarray | None = None) -> np.ndarray:
        """Per-vertex values interpolated linearly over each triangle, at each covered sample.

        Parameters
        ----------
        values : (n,) or (n, d) array_like
            E.g. texture coordinates (n, 2).
        dtype : numpy dtype
            Of the result (float32 by default: half the memory traffic).

        Returns
        -------
        (k,) or (k, d) array
            In the order of :attr:`index`.
        """
        values = np.asarray(values, dtype=np.float64)
        if values.shape[:1] != (len(self.points),):
            raise ArrayError(f"values must have one row per point ({len(self.points)}), got shape {values.shape}")
        G = affine_maps(self.points, self.faces, values.reshape(len(values), -1)[self.faces]) if _maps is None else _maps
        if self._spans is None:
            out = evaluate_maps(G, self.index, self.face, self.grid_shape[1], dtype)
        else:
            face, row, i0, length, span = self._spans
            x0, y0 = (i0 + 0.5).astype(dtype), (row + 0.5).astype(dtype)  # each span's first sample centre
            step = np.arange(len(self.index), dtype=dtype)  # samples along its span
            step -= np.take((np.cumsum(length) - length).astype(dtype), span)
            planes = np.empty((G.shape[1], len(self.index)), dtype=dtype)  # one contiguous row per value
            for c, plane in enumerate(planes):  # value = gx x + gy y + g0, from each span's first sample on
                gx, gy, g0 = (np.take(np.ascontiguousarray(G[:, c, k], dtype=dtype), face) for k in range(3))
                first = gx * x0
                first += gy * y0
                first += g0
                np.multiply(np.take(gx, span), step, out=plane)
                plane += np.take(first, span)
            out = planes.T
        return out.reshape((len(self.index),) + values.shape[1:])

    def barycentric(self) -> np.ndarray:
        """Barycentric coordinates of each covered sample in its face.

        Returns
        -------
        (k, 3) float64 array
            Weights of the face's corners ``F[face, 0..2]``; rows sum to 1.
        """
        G = affine_maps(self.points, self.faces, np.broadcast_to(np.eye(3), (len(self.faces), 3, 3)))
        return evaluate_maps(G, self.index, self.face, self.grid_shape[1], np.float64)

    def resolve(self, values: np.ndarray, dtype: DTypeLike = np.float32) -> np.ndarray:
        """Average per-sample values over each pixel's samples (uncovered samples count as 0).

        Parameters
        ----------
        values : (k, c) array
            One row per covered sample, e.g. premultiplied RGBA.
        dtype : numpy dtype

        Returns
        -------
        (height, width, c) array
            With ``samples = 1``, the values themselves, scattered.
        """
        values = np.asarray(values)
        c = values.shape[1]
        s = self.samples
        grid = np.zeros((self.grid_shape[0] * self.grid_shape[1], c), dtype=dtype)
        grid[self.index] = values
        if s == 1:
            return grid.reshape(self.height, self.width, c)
        grid = grid.reshape(self.height, s, self.width, s, c).sum(axis=(1, 3), dtype=dtype)
        grid *= 1.0 / (s * s)
        return grid

    def coverage(self) -> np.ndarray:
        """Fraction of each pixel's samples that a triangle covers.

        Returns
        -------
        (height, width) float32 array in [0, 1]
        """
        return self.resolve(np.ones((len(self.index), 1), dtype=np.float32))[..., 0]

    def fringe(self, boundary: Boundary) -> Fringe:
        """Anti-aliasing of the mesh's outline: coverage of the samples within half a sample of it.

        A covered sample whose centre lies ``d < 0.5`` inside the outline
        gets coverage ``0.5 + d``, an uncovered one ``d`` outside gets
        ``0.5 - d`` (the area of a pixel that a straight edge at that
        distance covers, to first order), with ``d`` the distance to the
        nearest outline segment. A covered sample keeps full coverage when
        the pixel one step outwards is covered too (an outline edge lying over
        another part of a folded mesh is no silhouette).

        Parameters
        ----------
        boundary : Boundary
            The outline edges of :attr:`faces` (:meth:`Boundary.of`).

        Returns
        -------
        Fringe
        """
        rows, cols = self.grid_shape
        a, u, length, kept = _segments(self.points, boundary.edges)
        third = self.points[boundary.third[kept]]
        n = np.column_stack([u[:, 1], -u[:, 0]])
        n *= np.where(((third - a) * n).sum(axis=1) > 0, -1.0, 1.0)[:, None]  # pointing out of the face
        index, edge, d, p = _nearest_segment(a, u, length, 0.5, cols, rows)
        rank = self._ranks[index]
        inside = rank >= 0
        probe = np.floor(p + n[edge]).astype(np.int64)
        on_grid = (probe[:, 0] >= 0) & (probe[:, 0] < cols) & (probe[:, 1] >= 0) & (probe[:, 1] < rows)
        beyond = np.where(on_grid, self._ranks[np.clip(probe[:, 1] * cols + probe[:, 0], 0, rows * cols - 1)], -1)
        alpha = np.where(inside, np.where(beyond >= 0, 1.0, 0.5 + d), 0.5 - d)
        alpha = np.clip(alpha, 0.0, 1.0).astype(np.float32)
        keep = np.where(inside, alpha < 1, alpha > 0)
        covering = self._drawn[np.maximum(rank, 0)] if len(self._drawn) else np.zeros_like(rank)
        face = np.where(inside, covering, boundary.face[kept][edge])
        return Fringe(index[keep], face[keep], alpha[keep], inside[keep])


def _segments(P: np.ndarray, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Segments ``P[edges[:, 0]] -> P[edges[:, 1]]``: start, unit direction, length, and which edges were kept
    (not of zero length nor with a non-finite end)."""
    a, b = P[edges[:, 0]], P[edges[:, 1]]
    along = b - a
    length = np.hypot(along[:, 0], along[:, 1])
    keep = np.isfinite(length) & (length > 0)
    return a[keep], along[keep] / length[keep, None], length[keep], keep


def _nearest_segment(a: np.ndarray, u: np.ndarray, length: np.ndarray, radius: float, cols: int,
                     rows: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The samples within ``radius`` of a segment, each once with its nearest segment.

    Each segment is widened to a rectangle ``radius`` beyond it on every
    side, rasterised as two triangles; the distance to the segment then
    decides.

    Returns
    -------
    index, segment : (e,) int64 arrays
    distance : (e,) float64 array
    xy : (e, 2) float64 array
        Sample centres.
    """
    if len(a) == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0), np.empty((0, 2))
    b = a + u * length[:, None]
    n = np.column_stack([u[:, 1], -u[:, 0]])
    r = float(radius)
    corners = np.stack([a - r * (u + n), b + r * (u - n), b + r * (u + n), a + r * (n - u)])  # (4, e, 2)
    quads = np.concatenate([corners[[0, 1, 2]], corners[[0, 2, 3]]], axis=1)  # two triangles each
    index, rank, _ = span_pairs(quads[..., 0], quads[..., 1], cols, rows)
    segment = rank % len(a)
    p = sample_centres(index, cols)
    q = p - a[segment]
    t = np.clip((q * u[segment]).sum(axis=1), 0.0, length[segment])
    d = np.hypot(q[:, 0] - t * u[segment, 0], q[:, 1] - t * u[segment, 1])
    near = d < r
    index, segment, d = index[near], segment[near], d[near]
    order = np.lexsort((d, index))  # by sample, nearest first: no pass over the whole grid
    first = np.ones(len(order), dtype=bool)
    first[1:] = index[order[1:]] != index[order[:-1]]
    pick = order[first]  # of equally near segments, any one
    index = index[pick]
    return index, segment[pick], d[pick], sample_centres(index, cols)


class Fringe:
    """Samples along the outline with their partial coverage (from :meth:`Raster.fringe`).

    Attributes
    ----------
    index : (e,) int64 array
        Flat sample indices, each once.
    face : (e,) int64 array
        The face that colors each: the covering one inside, the nearest
        outline edge's face outside.
    alpha : (e,) float32 array
        Coverage in (0, 1).
    inside : (e,) bool array
        The sample is covered (it is in the raster).
    """

    def __init__(self, index: np.ndarray, face: np.ndarray, alpha: np.ndarray, inside: np.ndarray) -> None:
        self.index, self.face, self.alpha, self.inside = index, face, alpha, inside

    def outside(self) -> np.ndarray:
        """(e,) bool array : the samples that no triangle covers."""
        return ~self.inside


class Boundary:
    """The outline edges of a triangle mesh, with the face each belongs to (computed once per mesh).

    Attributes
    ----------
    edges : (b, 2) int64 array
        Vertex pairs used by exactly one face.
    face : (b,) int64 array
        That face.
    third : (b,) int64 array
        The face's vertex opposite the edge (tells which side is inside).
    """

    def __init__(self, edges: np.ndarray, face: np.ndarray, third: np.ndarray) -> None:
        self.edges, self.face, self.third = edges, face, third

    @classmethod
    def of(cls, F: ArrayLike) -> Boundary:
        """The outline of faces ``F`` ((m, 3) int array)."""
        F = np.asarray(F, dtype=np.int64)
        m = len(F)
        _, first, counts = unique_edges(F)
        which = first[counts == 1]  # position in (edges (0, 1) of all faces, then (1, 2), then (2, 0))
        corner, face = np.divmod(which, m)
        a, b, c = F[face, corner], F[face, (corner + 1) % 3], F[face, (corner + 2) % 3]
        return cls(np.column_stack([a, b]), face, c)


def rasterize(P: ArrayLike, F: ArrayLike, width: int, height: int, samples: int = 1,
              order: ArrayLike | None = None) -> Raster:
    """Which triangle covers each pixel (or sample) of a ``width`` x ``height`` picture.

    Parameters
    ----------
    P : (n, 2) array_like
        Screen positions in pixels (x right, y down). Triangles with a
        non-finite corner are skipped; triangles reaching beyond the
        picture are clipped.
    F : (m, 3) int array
        Vertex indices; any orientation (inverted triangles are covered
        like the others); triangles of zero area cover nothing.
    width, height : int
        Picture size in pixels.
    samples : int
        Samples per pixel along each axis (1: pixel centres only; 2 or 4
        for anti-aliasing through :meth:`Raster.resolve`).
    order : (m,) int array, optional
        Drawing order (a permutation of the faces, or a subset); where
        triangles overlap, the later one wins. Default: face order.

    Returns
    -------
    Raster

    Raises
    ------
    core.ArrayError
        Bad shapes, face indices outside ``0..n-1``, a size or ``samples``
        below 1.
    """
    P = as_points(P)
    F = as_faces(F, len(P))
    width, height, samples = (check_integer(name, int(value), minimum=1)
                              for name, value in (("width", width), ("height", height), ("samples", samples)))
    drawn = np.arange(len(F)) if order is None else np.asarray(order, dtype=np.int64).reshape(-1)
    if len(drawn) and (drawn.min() < 0 or drawn.max() >= len(F)):
        raise ArrayError(f"order must hold face indices in 0..{len(F) - 1}")
    return rasterize_checked(P * samples if samples > 1 else P, F, width, height, samples, drawn)


def rasterize_checked(S: np.ndarray, F: np.ndarray, width: int, height: int, samples: int, drawn: np.ndarray,
                      scratch: np.ndarray | None = None) -> Raster:
    """:func:`rasterize` on checked arrays: ``S`` in sample units, ``drawn`` the drawing order.

    ``scratch``, a flat int32 array of -1 covering the sample grid, is used
    for the image of ranks instead of a new one (the caller resets the
    returned raster's ``index`` samples to -1: those are the ones written).
    """
    W, H = width * samples, height * samples
    corners = np.ascontiguousarray(F[drawn].T)
    x, y = (np.take(np.ascontiguousarray(S[:, k]), corners) for k in (0, 1))  # (3, m) each
    with np.errstate(invalid="ignore", over="ignore"):
        area2 = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0])
    ok = np.isfinite(area2) & (area2 != 0)  # skips non-finite corners and zero areas
    if not ok.all():
        drawn, x, y = drawn[ok], x[:, ok], y[:, ok]
    index, rank, spans = span_pairs(x, y, W, H)
    if scratch is not None and len(drawn) < 2**31:
        image = scratch
    else:
        image = np.full(W * H, -1, dtype=np.int32 if len(drawn) < 2**31 else np.int64)
    image[index] = rank
    lost = image[index] != rank  # overlapping triangles: the last in drawing order (highest rank) wins
    if lost.any():
        np.maximum.at(image, index[lost], rank[lost])
        index = np.flatnonzero(image >= 0)
        return Raster(width, height, samples, index, drawn[image[index]], S, F, image, drawn)
    face, row, i0, length, span = spans
    if len(drawn) < len(F) or not _is_identity(drawn):  # ranks are face indices already in face order
        rank, face = drawn[rank], drawn[face]
    return Raster(width, height, samples, index, rank, S, F, image, drawn, spans=(face, row, i0, length, span))


def _is_identity(order: np.ndarray) -> bool:
    """True if ``order`` is 0, 1, 2, ... (cheaper to check than to apply)."""
    return len(order) == 0 or (order[0] == 0 and order[-1] == len(order) - 1 and bool((np.diff(order) == 1).all()))

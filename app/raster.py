"""A vectorised triangle rasteriser in numpy: which triangle covers each pixel, and where in it.

One module serves the app's fill of large meshes (flat colors per
triangle, :class:`CanvasFill`) and textured pictures (:func:`render_texture`,
:func:`sample_bilinear`), with no GUI toolkit.

Conventions
-----------
Screen coordinates are pixels, x right and y down. Pixel ``(i, j)`` (column
``i``, row ``j``) is the square ``[i, i + 1) x [j, j + 1)`` and is sampled
at its centre ``(i + 0.5, j + 0.5)``: a triangle covers the pixels whose
centres lie inside it, so there is no half-pixel offset. A centre exactly
on an edge belongs to the triangle on the edge's right (left edges are
inclusive, right edges exclusive) or below it (top edges inclusive, bottom
edges exclusive): the top-left rule of Direct3D and OpenGL. Triangles that
share an edge therefore cover every pixel centre along it exactly once,
with no gaps and no double cover, because both compute the edge's crossing
of a pixel row with the same floating-point operations.

With ``samples = s`` each pixel has ``s x s`` samples at the centres of its
sub-pixels (a supersampling grid ``s`` times finer); averaging them gives
anti-aliased edges (:meth:`Raster.resolve`).

Texture coordinates ``(u, v)`` follow OBJ's ``vt``: ``u`` runs left to
right and ``v`` bottom to top over the image, ``(0, 0)`` is the bottom-left
corner of the image and ``(1, 1)`` its top-right corner (not pixel
centres). Texel ``(c, r)`` of a ``W x H`` image has its centre at
``u = (c + 0.5) / W``, ``v = 1 - (r + 0.5) / H``.

How it works: the triangles are cut into rows of pixel centres (every
triangle's rows at once), each row into the span between its two edge
crossings, and the spans into pixels, all with numpy array operations:
the work is proportional to the rows and pixels covered, never a Python
loop over triangles. Where triangles overlap (a folded pose), the later
one in the drawing order wins.
"""

from __future__ import annotations

import functools
import importlib.util
import logging

import numpy as np

from ..core.errors import ArrayError
from ..core.geometry import triangle_edges
from ..core.mesh import as_faces
from ..core.optional import missing

LOG = logging.getLogger(__name__)

__all__ = ["Raster", "Fringe", "Boundary", "rasterize", "fill_faces", "sample_bilinear", "premultiplied",
           "TexturePainter", "render_texture", "CanvasFill", "ENGINES", "fill_engine", "warm_fill"]


def _first_centre(v, limit):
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


def _points(P):
    P = np.asarray(P, dtype=np.float64)
    if P.ndim != 2 or P.shape[1] != 2:
        raise ArrayError(f"screen points must have shape (n, 2), got {P.shape}")
    return P


def _sorted_by_y(x, y):
    """Corners of each triangle ordered by y: three (x, y) pairs of 1-D arrays (a sorting network)."""
    x, y = list(x), list(y)
    for a, b in ((0, 1), (1, 2), (0, 1)):
        swap = y[a] > y[b]
        x[a], x[b] = np.where(swap, x[b], x[a]), np.where(swap, x[a], x[b])
        y[a], y[b] = np.minimum(y[a], y[b]), np.maximum(y[a], y[b])
    return x, y


def _slope(xa, ya, xb, yb):
    """dx/dy of edges from (xa, ya) to (xb, yb) with ya <= yb; 0 for horizontal ones (never crossed)."""
    dy = yb - ya
    return (xb - xa) / np.where(dy == 0, 1.0, dy)


def _spans(x, y, width, height):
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


def _pairs(x, y, width, height):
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

    def __init__(self, width, height, samples, index, face, points, faces, ranks, drawn, spans=None):
        self.width, self.height, self.samples = int(width), int(height), int(samples)
        self.index, self.face, self.points, self.faces = index, face, points, faces
        self._ranks, self._drawn = ranks, drawn  # flat image of drawing ranks (-1: none); rank -> face
        self._spans = spans  # (face, row, first column, length, span of each sample) when index lists the spans' samples in order

    @property
    def grid_shape(self):
        """(int, int) : rows and columns of the sample grid."""
        return self.height * self.samples, self.width * self.samples

    def face_image(self):
        """The face of every sample, -1 where none.

        Returns
        -------
        :attr:`grid_shape` int64 array
        """
        out = np.full(self.grid_shape[0] * self.grid_shape[1], -1, dtype=np.int64)
        out[self.index] = self.face
        return out.reshape(self.grid_shape)

    def sample_xy(self):
        """Positions of the covered samples in sample-grid pixels (sample centres are at +0.5).

        Returns
        -------
        (k, 2) float64 array
        """
        return _xy(self.index, self.grid_shape[1])

    def interpolate(self, values, dtype=np.float32, _maps=None):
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
        G = _affine(self.points, self.faces, values.reshape(len(values), -1)[self.faces]) if _maps is None else _maps
        if self._spans is None:
            out = _evaluate(G, self.index, self.face, self.grid_shape[1], dtype)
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

    def barycentric(self):
        """Barycentric coordinates of each covered sample in its face.

        Returns
        -------
        (k, 3) float64 array
            Weights of the face's corners ``F[face, 0..2]``; rows sum to 1.
        """
        G = _affine(self.points, self.faces, np.broadcast_to(np.eye(3), (len(self.faces), 3, 3)))
        return _evaluate(G, self.index, self.face, self.grid_shape[1], np.float64)

    def resolve(self, values, dtype=np.float32):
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

    def coverage(self):
        """Fraction of each pixel's samples that a triangle covers.

        Returns
        -------
        (height, width) float32 array in [0, 1]
        """
        return self.resolve(np.ones((len(self.index), 1), dtype=np.float32))[..., 0]

    def fringe(self, boundary):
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


def _segments(P, edges):
    """Segments ``P[edges[:, 0]] -> P[edges[:, 1]]``: start, unit direction, length, and which edges were kept
    (not of zero length nor with a non-finite end)."""
    a, b = P[edges[:, 0]], P[edges[:, 1]]
    along = b - a
    length = np.hypot(along[:, 0], along[:, 1])
    keep = np.isfinite(length) & (length > 0)
    return a[keep], along[keep] / length[keep, None], length[keep], keep


def _nearest_segment(a, u, length, radius, cols, rows):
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
    index, rank, _ = _pairs(quads[..., 0], quads[..., 1], cols, rows)
    segment = rank % len(a)
    p = _xy(index, cols)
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
    return index, segment[pick], d[pick], _xy(index, cols)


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

    def __init__(self, index, face, alpha, inside):
        self.index, self.face, self.alpha, self.inside = index, face, alpha, inside

    def outside(self):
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

    def __init__(self, edges, face, third):
        self.edges, self.face, self.third = edges, face, third

    @classmethod
    def of(cls, F):
        """The outline of faces ``F`` ((m, 3) int array)."""
        F = np.asarray(F, dtype=np.int64)
        m = len(F)
        _, first, counts = np.unique(triangle_edges(F), axis=0, return_index=True, return_counts=True)
        which = first[counts == 1]  # position in (edges (0, 1) of all faces, then (1, 2), then (2, 0))
        corner, face = np.divmod(which, m)
        a, b, c = F[face, corner], F[face, (corner + 1) % 3], F[face, (corner + 2) % 3]
        return cls(np.column_stack([a, b]), face, c)


def _xy(index, columns):
    """Sample centres (x, y) of flat indices, (k, 2) float64."""
    row, col = np.divmod(index, columns)
    return np.column_stack([col + 0.5, row + 0.5])


def _affine(P, F, corner_values):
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


def _evaluate(G, index, face, columns, dtype):
    """Affine maps ``G`` (m, d, 3) of ``face`` evaluated at samples ``index``: (k, d)."""
    xy = _xy(index, columns)
    g = G[face]
    return (g[..., 0] * xy[:, :1] + g[..., 1] * xy[:, 1:] + g[..., 2]).astype(dtype)


def rasterize(P, F, width, height, samples=1, order=None):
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
    P = _points(P)
    F = as_faces(F, len(P))
    width, height, samples = int(width), int(height), int(samples)
    if width < 1 or height < 1 or samples < 1:
        raise ArrayError(f"width, height and samples must be at least 1, got {width}, {height}, {samples}")
    drawn = np.arange(len(F)) if order is None else np.asarray(order, dtype=np.int64).reshape(-1)
    if len(drawn) and (drawn.min() < 0 or drawn.max() >= len(F)):
        raise ArrayError(f"order must hold face indices in 0..{len(F) - 1}")
    return _rasterize(P * samples if samples > 1 else P, F, width, height, samples, drawn)


def _rasterize(S, F, width, height, samples, drawn, scratch=None):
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
    index, rank, spans = _pairs(x, y, W, H)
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


def _is_identity(order):
    """True if ``order`` is 0, 1, 2, ... (cheaper to check than to apply)."""
    return len(order) == 0 or (order[0] == 0 and order[-1] == len(order) - 1 and bool((np.diff(order) == 1).all()))


def fill_faces(raster, face_rgba, boundary=None):
    """A picture of flat-colored triangles.

    Parameters
    ----------
    raster : Raster
    face_rgba : (m, 4) uint8 array_like
        Color of each face, straight (not premultiplied) alpha.
    boundary : Boundary, optional
        Anti-alias the outline with :meth:`Raster.fringe` (one sample per
        pixel); with several samples per pixel they are averaged instead.

    Returns
    -------
    (height, width, 4) uint8 array
        Straight alpha; transparent where no triangle is.
    """
    colors = np.ascontiguousarray(face_rgba, dtype=np.uint8)
    return _picture(raster, lambda face, index: _take_rows(colors, face), boundary)


def _picture(raster, shade, boundary):
    """An RGBA uint8 picture from ``shade(face, index)``: straight-alpha uint8 colors of samples."""
    if raster.samples > 1:
        averaged = raster.resolve(premultiplied(shade(raster.face, raster.index)))
        return _straight(averaged.reshape(-1, 4)).reshape(raster.height, raster.width, 4)
    out = np.zeros((raster.height * raster.width, 4), dtype=np.uint8)
    _compose(out, raster, shade, boundary)
    return out.reshape(raster.height, raster.width, 4)


def _compose(out, raster, shade, boundary):
    """Write the colors ``shade(face, index)`` of the covered samples, and the fringe's, into ``out`` (k, 4).

    Straight alpha makes the edges cheap: a sample partly covered by one
    triangle keeps its color and scales its alpha. Returns the indices written.
    """
    _items(out)[raster.index] = _items(shade(raster.face, raster.index))
    if boundary is None:
        return raster.index
    edge = raster.fringe(boundary)
    rows = edge.index[edge.inside]
    out[rows, 3] = _scaled(out[rows, 3], edge.alpha[edge.inside])
    outside = edge.outside()
    rows = edge.index[outside]
    colors = shade(edge.face[outside], rows)
    colors[:, 3] = _scaled(colors[:, 3], edge.alpha[outside])
    out[rows] = colors
    return np.concatenate([raster.index, rows])


def _items(rgba):
    """A C-contiguous (k, 4) uint8 or float32 array as (k,) items of 4 or 16 bytes (fast 1-D take and put)."""
    return rgba.view(np.uint32 if rgba.dtype == np.uint8 else np.complex128).reshape(-1)


def _take_rows(rgba, index):
    """``rgba[index]`` for a C-contiguous (k, 4) array, through :func:`_items`."""
    return _items(rgba).take(index).view(rgba.dtype).reshape(-1, 4)


def _scaled(alpha, coverage):
    """Alpha values (uint8 or float) times coverage, in their own type."""
    if alpha.dtype == np.uint8:
        return (alpha * coverage + np.float32(0.5)).astype(np.uint8)
    return alpha * coverage


def premultiplied(rgba):
    """RGBA (uint8, straight alpha) as float32 in [0, 1] with color multiplied by alpha.

    Parameters
    ----------
    rgba : (..., 4) uint8 array_like

    Returns
    -------
    (..., 4) float32 array
    """
    out = np.asarray(rgba, dtype=np.float32) * np.float32(1 / 255)
    out[..., :3] *= out[..., 3:]
    return out


def _straight(premult, dtype=np.uint8):
    """Premultiplied RGBA floats in [0, 1] ((k, 4)) to straight alpha: uint8, or floats in [0, 1]."""
    premult = np.ascontiguousarray(premult, dtype=np.float32)
    alpha = premult[:, 3]
    inverse = np.zeros(len(premult), dtype=np.float32)
    np.divide(np.float32(255 if dtype == np.uint8 else 1), alpha, out=inverse, where=alpha > 0)
    factor = np.repeat(inverse, 4).reshape(-1, 4)
    factor[:, 3] = 255 if dtype == np.uint8 else 1
    factor *= premult
    if dtype != np.uint8:
        return factor
    factor += np.float32(0.5)
    return np.minimum(factor, 255, out=factor).astype(np.uint8)


def sample_bilinear(texture, uv):
    """Bilinear texture lookup at texture coordinates (OBJ convention: u right, v up).

    Parameters
    ----------
    texture : (H, W, 4) float32 array
        E.g. :func:`premultiplied` RGBA (filtering premultiplied colors
        keeps transparent texels from darkening the edges).
    uv : (k, 2) float array
        Coordinates in [0, 1]; beyond, the border texels repeat (clamp).

    Returns
    -------
    (k, 4) float32 array
    """
    H, W = texture.shape[:2]
    texels = np.ascontiguousarray(texture, dtype=np.float32).reshape(-1).view(np.complex128)  # one item per texel
    uv = np.asarray(uv)
    x = np.clip(uv[:, 0].astype(np.float32) * np.float32(W) - np.float32(0.5), 0, W - 1)
    y = np.clip((1 - uv[:, 1].astype(np.float32)) * np.float32(H) - np.float32(0.5), 0, H - 1)
    x0 = np.minimum(x.astype(np.int32), max(W - 2, 0))
    y0 = np.minimum(y.astype(np.int32), max(H - 2, 0))
    fx = np.repeat(x - x0, 4)  # per channel: (k, 4) arithmetic without broadcasting, which numpy does slowly
    fy = np.repeat(y - y0, 4)
    i = y0 * W + x0
    dx, dy = (1 if W > 1 else 0), (W if H > 1 else 0)

    def lerp(a, b, f):  # in place: fresh temporaries of this size would cost more than the arithmetic
        b -= a
        b *= f
        a += b
        return a

    def at(k):
        return texels.take(k).view(np.float32)

    top = lerp(at(i), at(i + dx), fx)
    i += dy
    return lerp(top, lerp(at(i), at(i + dx), fx), fy).reshape(-1, 4)


class TexturePainter:
    """Textured pictures of one mesh: the texture, its coordinates and the outline prepared once.

    Parameters
    ----------
    F : (m, 3) int array
    uv : (n, 2) array_like
        Texture coordinates of each vertex (see the module's conventions).
    texture : (H, W, 4) uint8 array_like
        RGBA image, straight alpha (as Pillow gives it).
    antialias : bool
        Smooth the outline (:meth:`Raster.fringe`).
    engine : {"auto", "numba", "numpy"}
        Who colors the covered pixels (:func:`fill_engine`): the compiled
        bilinear lookup of :mod:`app.fastfill` (a channel may differ by a
        level from numpy's float32 passes), or numpy; coverage and the
        outline's fringe are numpy's either way.
    """

    def __init__(self, F, uv, texture, antialias=True, engine="auto"):
        uv = np.asarray(uv, dtype=np.float64)
        self.faces = as_faces(F, len(uv))
        self.uv = _uv(uv, len(uv))
        self.texture = premultiplied(_texture(texture))
        self.boundary = Boundary.of(self.faces) if antialias else None
        #: str : "numba" or "numpy" (:func:`fill_engine`).
        self.engine = fill_engine(engine)
        self._fast = _compiled_fill() if self.engine == "numba" else None

    def render(self, P, size, order=None, samples=1):
        """The mesh at screen positions ``P`` on a transparent ``size`` (width, height) picture.

        Parameters
        ----------
        P : (n, 2) array_like
            Screen positions in pixels (x right, y down).
        size : (int, int)
        order : (m,) int array, optional
            Drawing order where triangles overlap (see :func:`rasterize`).
        samples : int
            Samples per pixel along each axis; more than 1 supersamples
            (slow, exact coverage) instead of the outline fringe.

        Returns
        -------
        (height, width, 4) uint8 array
            Straight-alpha RGBA.
        """
        P = _points(P)
        if len(P) != len(self.uv):
            raise ArrayError(f"uv must have shape ({len(P)}, 2), one (u, v) per point, got {self.uv.shape}")
        raster = rasterize(P, self.faces, size[0], size[1], samples=samples, order=order)
        return _picture(raster, _texture_shader(raster, self.texture, self.uv, np.uint8, compiled=self._fast),
                        self.boundary)


def render_texture(P, F, uv, texture, size, samples=1, order=None, antialias=True):
    """A picture of the triangles with a texture mapped onto them, on a transparent background.

    One call of :class:`TexturePainter`; keep a painter to draw many frames.

    Parameters
    ----------
    P : (n, 2) array_like
        Screen positions in pixels (x right, y down) of the pose drawn.
    F : (m, 3) int array
    uv : (n, 2) array_like
        Texture coordinates of each vertex (see the module's conventions).
    texture : (H, W, 4) uint8 array_like
        RGBA image, straight alpha (as Pillow gives it).
    size : (int, int)
        Width and height of the picture.
    samples : int
        Samples per pixel along each axis; more than 1 supersamples (slow,
        exact coverage).
    order : (m,) int array, optional
        Drawing order where triangles overlap (see :func:`rasterize`).
    antialias : bool
        With one sample per pixel, smooth the outline (:meth:`Raster.fringe`).

    Returns
    -------
    (height, width, 4) uint8 array
        Straight-alpha RGBA.
    """
    return TexturePainter(F, uv, texture, antialias).render(P, size, order, samples)


def _texture_shader(raster, texture, uv, dtype, nearest=False, compiled=None):
    """``shade(face, index)``: straight-alpha colors of ``texture`` mapped by ``uv``.

    ``texture`` is premultiplied float32 for bilinear filtering, straight
    float32 for ``nearest`` (the texel under each sample, no filtering).
    ``compiled`` (:mod:`app.fastfill`) colors the covered samples bilinearly
    into uint8 instead of numpy's passes.
    """
    uv = _uv(uv, len(raster.points))
    G = _affine(raster.points, raster.faces, uv[raster.faces])

    def shade(face, index):
        if index is raster.index and compiled is not None and not nearest and dtype == np.uint8:
            return compiled.shade_bilinear(index, face, G, raster.grid_shape[1], texture)
        if index is raster.index:
            at = raster.interpolate(uv, _maps=G)
        else:
            at = _evaluate(G, index, face, raster.grid_shape[1], np.float32)
        if nearest:
            return _take_rows(texture.reshape(-1, 4), _texel(at, *texture.shape[1::-1]))
        return _straight(sample_bilinear(texture, at), dtype)

    return shade


def _texel(uv, width, height):
    """Flat index of the texel under each (u, v) (clamped to the image; NaN, from a texture map that
    overflowed, to its first row or column)."""
    col = np.multiply(uv[:, 0], np.float32(width))
    np.fmax(col, 0, out=col)  # (fmax, unlike clip, takes 0 over NaN)
    np.minimum(col, width - 1, out=col)
    row = np.multiply(uv[:, 1], np.float32(-height))
    row += np.float32(height)
    np.fmax(row, 0, out=row)
    np.minimum(row, height - 1, out=row)
    index = row.astype(np.int32)
    index *= width
    index += col.astype(np.int32)
    return index


def _texture(texture):
    texture = np.asarray(texture)
    if texture.ndim != 3 or texture.shape[2] != 4 or texture.dtype != np.uint8 or 0 in texture.shape:
        raise ArrayError(f"the texture must be an (H, W, 4) uint8 RGBA image, got {texture.dtype} {texture.shape}")
    return texture


def _uv(uv, n):
    uv = np.asarray(uv, dtype=np.float64)
    if uv.shape != (n, 2):
        raise ArrayError(f"uv must have shape ({n}, 2), one (u, v) per vertex, got {uv.shape}")
    if not np.isfinite(uv).all():
        raise ArrayError(f"uv row {int(np.flatnonzero(~np.isfinite(uv).all(axis=1))[0])} is not finite")
    return uv


class CanvasFill:
    """The pixels of a canvas covered by a mesh, kept as a float RGBA buffer for a GPU texture.

    The app's rasterised fill: flat colors per face or a texture,
    rasterised at pixel centres; its edge is left to the lines the app
    draws over it (the wireframe or the outline), or anti-aliased. The
    buffer has ``(height // downscale, width // downscale)`` texels, shown
    stretched over the canvas.

    Parameters
    ----------
    width, height : int
        Canvas size in pixels.
    downscale : int
        Canvas pixels per buffer pixel along each axis.
    antialias : bool
        Smooth the fill's edge (:meth:`Raster.fringe`); the app draws lines over it instead.
    engine : {"auto", "numba", "numpy"}
        Who paints (:data:`ENGINES`): the compiled loop of :mod:`app.fastfill`
        (same pixels, several times faster) or this module's numpy passes.
        ``"auto"`` takes numba where it is installed (:func:`fill_engine`); the
        compiled loop paints flat colors and the nearest texel, without the
        anti-aliased edge, and the numpy passes the rest.

    Raises
    ------
    core.optional.MissingDependencyError
        ``engine="numba"`` without numba.
    """

    def __init__(self, width, height, downscale=1, antialias=False, engine="auto"):
        #: str : "numba" or "numpy", who paints flat colors and nearest texels (:func:`fill_engine`).
        self.engine = fill_engine(engine)
        self.downscale = max(int(downscale), 1)
        self.antialias = bool(antialias)
        self.size = (int(width), int(height))
        self.w = max(self.size[0] // self.downscale, 1)
        self.h = max(self.size[1] // self.downscale, 1)
        #: (h * w * 4,) float32 : straight-alpha RGBA in [0, 1], rows top to bottom.
        self.buffer = np.zeros(self.h * self.w * 4, dtype=np.float32)
        self._painted = np.empty(0, np.int64)  # what the numpy passes painted last
        self._ranks = np.full(self.h * self.w, -1, dtype=np.int32)  # scratch of _rasterize, kept all -1
        self._fast = _compiled_fill() if self.engine == "numba" else None  # the compiled loop's module
        self._rows = (np.full(self.h, self.w, np.int64), np.zeros(self.h, np.int64))  # extent the compiled loop painted
        self._texture = None
        self._faces = self._boundary = self._points = None

    def _checked(self, F, n):
        if F is not self._faces or n != self._points:  # validated once per mesh and point count, not per frame
            self._faces, self._points = F, n
            self._checked_faces = as_faces(F, n)
            self._boundary = Boundary.of(self._checked_faces)
        return self._checked_faces

    def _paint(self, screen_points, F, shader, compiled=None):
        """Clear the last paint, then paint with ``compiled(S, F, pixels)`` (the fast engine) or the numpy
        passes and ``shader(raster)``."""
        P = _points(screen_points)
        F = self._checked(F, len(P))
        # buffer pixel (i, j) covers canvas [i d, (i + 1) d) x [j d, (j + 1) d): its centre is canvas (i + 0.5) d
        S = P / self.downscale if self.downscale > 1 else P
        pixels = self.buffer.reshape(-1, 4)
        _items(pixels)[self._painted] = 0  # clear what the last paint covered, not the whole buffer
        self._painted = np.empty(0, np.int64)
        if self._fast is not None:
            self._fast.clear(pixels, *self._rows)
        if compiled is not None and self._fast is not None and not self.antialias:
            compiled(S, F, pixels)
            return
        raster = _rasterize(S, F, self.w, self.h, 1, np.arange(len(F)), self._ranks)
        try:
            self._painted = _compose(pixels, raster, shader(raster), self._boundary if self.antialias else None)
        finally:
            self._ranks[raster.index] = -1  # the scratch image is all -1 again for the next paint, come what may

    def paint_faces(self, screen_points, F, face_rgba):
        """Paint each face in its color.

        Parameters
        ----------
        screen_points : (n, 2) float array
            Canvas pixels (x right, y down).
        F : (m, 3) int array
            The same array object from frame to frame (it is checked once).
        face_rgba : (m, 4) float32 array
            Straight-alpha RGBA in [0, 1] of each face.
        """
        colors, m = np.ascontiguousarray(face_rgba, dtype=np.float32), len(F)
        if colors.shape != (m, 4):
            raise ArrayError(f"face colors must have shape ({m}, 4), got {colors.shape}")
        self._paint(screen_points, F, lambda raster: (lambda face, index: _take_rows(colors, face)),
                    lambda S, F, pixels: self._fast.paint(S, F, self.w, self.h, pixels, *self._rows, colors=colors))

    def set_texture(self, texture):
        """Use ``texture`` ((H, W, 4) uint8 RGBA, straight alpha) for :meth:`paint_texture`."""
        texture = _texture(texture)
        self._texture = {"nearest": np.ascontiguousarray(texture, dtype=np.float32) * np.float32(1 / 255),
                         "bilinear": premultiplied(texture), "bytes": np.ascontiguousarray(texture)}

    def paint_texture(self, screen_points, F, uv, filter="nearest"):
        """Paint the texture of :meth:`set_texture` mapped by per-vertex ``uv`` (n, 2) (see the module).

        Parameters
        ----------
        screen_points : (n, 2) float array
        F : (m, 3) int array
        uv : (n, 2) float array
        filter : {"nearest", "bilinear"}
            The texel under each pixel (fastest), or bilinear filtering.
        """
        texture = self._texture[filter]

        def compiled(S, F, pixels):
            maps = _affine(S, F, _uv(uv, len(S))[F])
            self._fast.paint(S, F, self.w, self.h, pixels, *self._rows, maps=maps, texture=self._texture["bytes"])

        self._paint(screen_points, F,
                    lambda raster: _texture_shader(raster, texture, uv, np.float32, nearest=filter == "nearest"),
                    compiled if filter == "nearest" else None)


#: Who paints a :class:`CanvasFill`.
ENGINES = ("auto", "numba", "numpy")


def fill_engine(engine="auto", load=True):
    """The engine a ``CanvasFill(engine=engine)`` paints with: ``"numba"`` where it works, else ``"numpy"``.

    Parameters
    ----------
    engine : {"auto", "numba", "numpy"}
    load : bool
        Make sure the compiled fill works: import numba and compile the
        kernels, or load them from numba's cache (once per process, about
        half a second; :func:`warm_fill`). Without, the answer only says
        whether numba is installed, and is taken back by a fill made later
        where it does not work.

    Raises
    ------
    core.ArrayError
        An engine not in :data:`ENGINES`.
    core.optional.MissingDependencyError
        ``"numba"`` without numba: one line saying how to install it.
    """
    if engine not in ENGINES:
        raise ArrayError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    installed = engine != "numpy" and importlib.util.find_spec("numba") is not None
    if engine == "numba" and not installed:
        raise missing("numba", "the compiled canvas fill", extra="fast")
    return "numba" if installed and (not load or _compiled_fill() is not None) else "numpy"


def warm_fill(engine="auto"):
    """Make the compiled fill ready now, where it is used (:func:`fill_engine` with ``load``).

    The app does it in a thread at start, not in the first frame that it
    rasterises.
    """
    fill_engine(engine)


@functools.cache
def _compiled_fill():
    """:mod:`app.fastfill` with its kernels compiled (or loaded from numba's cache), or None where numba is
    installed but does not work (built for another numpy release, llvmlite unable to compile, say): said once
    in the log, and fills paint with their numpy passes instead."""
    try:
        from . import fastfill

        fastfill.warm()
    except Exception as exc:  # an optional accelerator: whatever stops it, the numpy passes paint the same
        LOG.warning("numba is installed but does not work here (%s: %s): the canvas fill uses numpy instead",
                    type(exc).__name__, exc)
        return None
    return fastfill

"""The canvas fill compiled with numba: one pass over each triangle's pixels, no per-pixel arrays.

:class:`app.raster.CanvasFill` paints the app's large meshes into a float
RGBA buffer every frame. Its numpy path builds arrays of spans and of
pixels and passes over them a dozen times; :func:`paint` does the same in
one compiled loop per triangle, two to four times faster at 5k triangles
on 800 x 800 (``benchmarks/bench_raster.py`` measures both). It covers
exactly the pixels the numpy path covers: the same sorting network, the
same edge crossings in the same floating-point operations, the same
top-left rule (``app/raster/``), later triangles over earlier ones; the
texture is looked up at the texel under each pixel centre ("nearest").
:func:`shade_bilinear` colors the pixels of ``render --texture``'s
pictures (:class:`app.raster.TexturePainter`) with bilinear filtering.

numba is optional (the ``fast`` extra): this module imports it, and
``app.raster`` imports this module only where numba is installed and
works (:func:`app.raster.fill_engine`; else it uses its numpy passes).
The kernels compile on first use (:func:`warm`) and numba caches them on
disk where it can: in ``NUMBA_CACHE_DIR`` if set, else in the user cache
directory (``platformdirs.user_cache_dir("shapeinterp")/numba``, so
``XDG_CACHE_HOME`` is honoured), never in the installed package.
"""

from __future__ import annotations

import os
from pathlib import Path

import numba
import numpy as np
import platformdirs

if not os.environ.get("NUMBA_CACHE_DIR"):  # numba reads its cache folder when a kernel is decorated
    numba.config.CACHE_DIR = str(Path(platformdirs.user_cache_dir("shapeinterp")) / "numba")  # type: ignore[attr-defined]

__all__ = ["paint", "clear", "shade_bilinear", "warm"]


def _jit(function):
    """``numba.njit`` with numba's on-disk cache, or without it where numba finds nowhere to write one (a
    read-only install and no writable home: it refuses ``cache=True`` then, and the kernels are compiled
    anew in each process)."""
    try:
        return numba.njit(cache=True, nogil=True)(function)
    except RuntimeError:  # "cannot cache function ...: no locator available for file ..."
        return numba.njit(nogil=True)(function)


def clear(pixels, lo, hi):
    """Zero the pixels that earlier paints touched, row by row (``lo[r]:hi[r]`` of row ``r``), and forget them.

    Parameters
    ----------
    pixels : (h * w, 4) float32 array
    lo, hi : (h,) int64 arrays
        Per row, the first column painted and the end column; ``lo = w``,
        ``hi = 0`` on return.
    """
    height = len(lo) if isinstance(lo, np.ndarray) else -1
    width = len(pixels) // height if height > 0 and isinstance(pixels, np.ndarray) else 0
    if height < 0 or not _is_buffer(pixels, lo, hi, width, height):
        raise ValueError("fastfill.clear: a buffer and row extents that do not fit each other")
    _clear_rows(pixels, lo, hi)


def paint(S, F, width, height, pixels, lo, hi, colors=None, maps=None, texture=None):
    """Paint triangles in face order, each in its color or with a texture, over a cleared buffer.

    Parameters
    ----------
    S : (n, 2) float64 array
        Corners in buffer pixels (x right, y down).
    F : (m, 3) int64 array
        Checked faces.
    width, height : int
        Buffer size.
    pixels : (height * width, 4) float32 array
        Straight-alpha RGBA, written where triangles cover pixel centres.
    lo, hi : (height,) int64 arrays
        Painted extent of each row (see :func:`clear`), widened by this paint.
    colors : (m, 4) float32 array, optional
        Color of each face.
    maps : (m, 2, 3) float64 array, optional
        With ``texture``: each face's affine map from buffer pixels to
        texture coordinates, ``(u, v) = g[:, 0] x + g[:, 1] y + g[:, 2]``.
    texture : (th, tw, 4) uint8 array, optional
        Straight-alpha RGBA texels, row 0 at the top (v = 1); painted as
        ``float32(texel) * float32(1 / 255)``. Bytes, not floats: a big
        image's texels are looked up all over it, and four times fewer
        bytes miss the cache four times less often.
    """
    if (colors is None) == (texture is None) or (texture is None) != (maps is None):
        raise ValueError("give colors, or a texture with its maps")
    S = np.ascontiguousarray(S, dtype=np.float64)
    F = np.ascontiguousarray(F, dtype=np.int64)
    width, height, m = int(width), int(height), len(F)
    # the kernel reads colors or maps and texels, whichever is given; the other is an empty stand-in
    if texture is None:
        colors = np.ascontiguousarray(colors, dtype=np.float32)
        maps, texels, tw, th = _NO_MAPS, _NO_TEXELS, 0, 0
        read = colors.shape == (m, 4)
    else:
        th, tw = texture.shape[:2]
        texels = np.ascontiguousarray(texture, dtype=np.uint8).reshape(-1, 4)
        maps, colors = np.ascontiguousarray(maps, dtype=np.float64), _NO_COLORS
        read = maps.shape == (m, 2, 3) and tw * th > 0 and len(texels) == tw * th
    # the kernel checks no index: each array it reads or writes is checked against the others here
    fits = (S.ndim == 2 and S.shape[1] == 2 and F.ndim == 2 and F.shape[1] == 3 and read
            and _is_buffer(pixels, lo, hi, width, height))
    if not fits or (m and (F.min() < 0 or F.max() >= len(S))):
        raise ValueError("fastfill.paint: arrays whose shapes, types or indices do not fit each other")
    _paint_triangles(S, F, width, height, pixels, lo, hi, colors, maps, texels, int(tw), int(th))


_NO_COLORS, _NO_MAPS, _NO_TEXELS = np.zeros((0, 4), np.float32), np.zeros((0, 2, 3)), np.zeros((0, 4), np.uint8)


def _is_buffer(pixels, lo, hi, width, height):
    """Whether ``pixels``, ``lo`` and ``hi`` are a (height * width, 4) float32 buffer and its row extents."""
    return (isinstance(pixels, np.ndarray) and pixels.shape == (width * height, 4) and pixels.dtype == np.float32
            and pixels.flags.c_contiguous and pixels.flags.writeable
            and all(isinstance(a, np.ndarray) and a.shape == (height,) and a.dtype == np.int64 and a.flags.writeable
                    for a in (lo, hi))
            and (height == 0 or (lo.min() >= 0 and hi.max() <= width)))


def shade_bilinear(index, face, maps, columns, texture):
    """Bilinearly filtered texture colors of pixels, as ``app.raster.sample_bilinear`` then straight alpha.

    The textured pictures of ``render --texture`` (:class:`app.raster.TexturePainter`): the numpy
    rasteriser says which face covers each pixel, this colors them, in float64 where numpy's passes work in
    float32 (so a channel may differ by a level).

    Parameters
    ----------
    index, face : (k,) int64 arrays
        Flat pixel (or sample) indices, ``columns`` per row, and the face covering each.
    maps : (m, 2, 3) float64 array
        Each face's affine map from pixel coordinates to texture coordinates (OBJ ``vt``: v up).
    columns : int
    texture : (th, tw, 4) float32 array
        Premultiplied RGBA in [0, 1] (``app.raster.premultiplied``).

    Returns
    -------
    (k, 4) uint8 array
        Straight-alpha RGBA.
    """
    index = np.ascontiguousarray(index, dtype=np.int64)
    face = np.ascontiguousarray(face, dtype=np.int64)
    maps = np.ascontiguousarray(maps, dtype=np.float64)
    th, tw = texture.shape[:2]
    texels = np.ascontiguousarray(texture, dtype=np.float32).reshape(-1, 4)
    fits = (index.shape == face.shape and index.ndim == 1 and maps.ndim == 3 and maps.shape[1:] == (2, 3)
            and tw * th > 0 and int(columns) > 0)
    if not fits or (len(face) and (face.min() < 0 or face.max() >= len(maps))):
        raise ValueError("fastfill.shade_bilinear: arrays whose shapes or indices do not fit each other")
    out = np.empty((len(index), 4), np.uint8)
    _shade_bilinear(index, face, maps, int(columns), texels, int(tw), int(th), out)
    return out


def warm():
    """Compile the kernels, or load them from numba's cache, by painting one triangle each way (about 0.2 s
    from the cache, a second or two without)."""
    pixels = np.zeros((4, 4), np.float32)
    lo, hi = np.full(2, 2, np.int64), np.zeros(2, np.int64)
    S, F = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]), np.array([[0, 1, 2]])
    paint(S, F, 2, 2, pixels, lo, hi, colors=np.ones((1, 4), np.float32))
    texture = np.zeros((1, 1, 4), np.uint8)
    paint(S, F, 2, 2, pixels, lo, hi, maps=np.zeros((1, 2, 3)), texture=texture)
    texture.setflags(write=False)  # a document's texture is read-only: numba compiles that type apart
    paint(S, F, 2, 2, pixels, lo, hi, maps=np.zeros((1, 2, 3)), texture=texture)
    clear(pixels, lo, hi)
    shade_bilinear(np.zeros(1, np.int64), np.zeros(1, np.int64), np.zeros((1, 2, 3)), 2, np.zeros((1, 1, 4), np.float32))


# --- the kernels ---------------------------------------------------------------------------

@_jit
def _clear_rows(pixels, lo, hi):
    w = pixels.shape[0] // len(lo) if len(lo) else 0
    for r in range(len(lo)):
        base = r * w
        for p in range(base + lo[r], base + hi[r]):
            for c in range(4):
                pixels[p, c] = 0.0
        lo[r] = w
        hi[r] = 0


@_jit
def _first_centre(v, limit):
    """Smallest k with k + 0.5 >= v, clipped to 0..limit, 0 for NaN (as the scan conversion of ``app.raster.spans``):
    never an index outside the picture, whatever the corners."""
    k = np.ceil(v - 0.5)
    if k >= limit:
        return limit
    if k > 0.0:
        return int(k)
    return 0


@_jit
def _clamped(v, high):
    """v clipped to [0, high], 0 for NaN (a texture map that overflowed): as the texel lookup of ``app.raster.texture``."""
    if v >= high:
        return high
    if v > 0.0:
        return v
    return 0.0


@_jit
def _slope(xa, ya, xb, yb):
    dy = yb - ya
    return (xb - xa) / (1.0 if dy == 0 else dy)


@_jit
def _paint_triangles(S, F, width, height, pixels, lo, hi, colors, maps, texels, tw, th):
    textured = tw > 0
    for f in range(F.shape[0]):
        x0, y0 = S[F[f, 0], 0], S[F[f, 0], 1]
        x1, y1 = S[F[f, 1], 0], S[F[f, 1], 1]
        x2, y2 = S[F[f, 2], 0], S[F[f, 2], 1]
        area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
        if not np.isfinite(area2) or area2 == 0:
            continue
        if y0 > y1:  # the sorting network of app.raster.spans: (0, 1), (1, 2), (0, 1)
            x0, x1, y0, y1 = x1, x0, y1, y0
        if y1 > y2:
            x1, x2, y1, y2 = x2, x1, y2, y1
        if y0 > y1:
            x0, x1, y0, y1 = x1, x0, y1, y0
        r0, r1, r2 = _first_centre(y0, height), _first_centre(y1, height), _first_centre(y2, height)
        long_slope = _slope(x0, y0, x2, y2)
        for half in range(2):
            if half == 0:
                sx, sy, first, end, short_slope = x0, y0, r0, r1, _slope(x0, y0, x1, y1)
            else:
                sx, sy, first, end, short_slope = x1, y1, r1, r2, _slope(x1, y1, x2, y2)
            for row in range(first, end):
                yc = row + 0.5
                a = x0 + (yc - y0) * long_slope
                b = sx + (yc - sy) * short_slope
                i0 = _first_centre(min(a, b), width)
                i1 = max(_first_centre(max(a, b), width), i0)
                if i1 == i0:
                    continue
                lo[row] = min(lo[row], i0)
                hi[row] = max(hi[row], i1)
                base = row * width
                if not textured:
                    for p in range(base + i0, base + i1):
                        for c in range(4):
                            pixels[p, c] = colors[f, c]
                    continue
                gu, gv = maps[f, 0], maps[f, 1]
                u_row, v_row = gu[1] * yc + gu[2], gv[1] * yc + gv[2]
                for i in range(i0, i1):
                    xc = i + 0.5
                    col = _clamped((gu[0] * xc + u_row) * tw, tw - 1.0)
                    top = _clamped(th - (gv[0] * xc + v_row) * th, th - 1.0)
                    t = int(top) * tw + int(col)
                    for c in range(4):
                        pixels[base + i, c] = np.float32(texels[t, c]) * np.float32(1 / 255)


@_jit
def _lerp(a, b, f):
    return a + (b - a) * f


@_jit
def _shade_bilinear(index, face, maps, columns, texels, tw, th, out):
    dx = 1 if tw > 1 else 0
    dy = tw if th > 1 else 0
    for k in range(len(index)):
        f = face[k]
        row = index[k] // columns
        x, y = index[k] - row * columns + 0.5, row + 0.5
        u = maps[f, 0, 0] * x + maps[f, 0, 1] * y + maps[f, 0, 2]
        v = maps[f, 1, 0] * x + maps[f, 1, 1] * y + maps[f, 1, 2]
        sx = _clamped(u * tw - 0.5, tw - 1.0)  # as sample_bilinear: texel centres, the border repeated
        sy = _clamped((1.0 - v) * th - 0.5, th - 1.0)
        x0, y0 = min(int(sx), max(tw - 2, 0)), min(int(sy), max(th - 2, 0))
        fx, fy = sx - x0, sy - y0
        i = y0 * tw + x0
        alpha = _lerp(_lerp(texels[i, 3], texels[i + dx, 3], fx), _lerp(texels[i + dy, 3], texels[i + dy + dx, 3], fx), fy)
        scale = 255.0 / alpha if alpha > 0 else 0.0  # premultiplied to straight, as app.raster.draw.straight
        for c in range(3):
            value = _lerp(_lerp(texels[i, c], texels[i + dx, c], fx), _lerp(texels[i + dy, c], texels[i + dy + dx, c], fx), fy)
            out[k, c] = np.uint8(min(value * scale + 0.5, 255.0))
        out[k, 3] = np.uint8(min(alpha * 255.0 + 0.5, 255.0))

"""Texture sampling: textured pictures of a mesh (:class:`TexturePainter`, :func:`render_texture`) and the
bilinear lookup (:func:`sample_bilinear`), in the texture conventions of :mod:`app.raster`.
"""

from __future__ import annotations

from types import ModuleType

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from ...core.errors import ArrayError
from ...core.mesh import as_faces
from .draw import Shader, premultiplied, shaded_picture, straight, take_rows
from .engine import Boundary, Raster, rasterize
from .engines import compiled_fill, fill_engine
from .spans import affine_maps, as_points, evaluate_maps

__all__ = ["sample_bilinear", "TexturePainter", "render_texture", "texture_shader", "checked_texture", "checked_uv"]


def sample_bilinear(texture: np.ndarray, uv: np.ndarray) -> np.ndarray:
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

    def lerp(a: np.ndarray, b: np.ndarray, f: np.ndarray) -> np.ndarray:  # in place: fresh temporaries of this size would cost more than the arithmetic
        b -= a
        b *= f
        a += b
        return a

    def at(k: np.ndarray) -> np.ndarray:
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

    def __init__(self, F: ArrayLike, uv: ArrayLike, texture: ArrayLike, antialias: bool = True,
                 engine: str = "auto") -> None:
        uv = np.asarray(uv, dtype=np.float64)
        self.faces = as_faces(F, len(uv))
        self.uv = checked_uv(uv, len(uv))
        self.texture = premultiplied(checked_texture(texture))
        self.boundary = Boundary.of(self.faces) if antialias else None
        #: str : "numba" or "numpy" (:func:`fill_engine`).
        self.engine = fill_engine(engine)
        self._fast = compiled_fill() if self.engine == "numba" else None

    def render(self, P: ArrayLike, size: tuple[int, int], order: ArrayLike | None = None, samples: int = 1) -> np.ndarray:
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
        P = as_points(P)
        if len(P) != len(self.uv):
            raise ArrayError(f"uv must have shape ({len(P)}, 2), one (u, v) per point, got {self.uv.shape}")
        raster = rasterize(P, self.faces, size[0], size[1], samples=samples, order=order)
        return shaded_picture(raster, texture_shader(raster, self.texture, self.uv, np.uint8, compiled=self._fast),
                        self.boundary)


def render_texture(P: ArrayLike, F: ArrayLike, uv: ArrayLike, texture: ArrayLike, size: tuple[int, int],
                   samples: int = 1, order: ArrayLike | None = None, antialias: bool = True) -> np.ndarray:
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


def texture_shader(raster: Raster, texture: np.ndarray, uv: ArrayLike, dtype: DTypeLike, nearest: bool = False,
                   compiled: ModuleType | None = None) -> Shader:
    """``shade(face, index)``: straight-alpha colors of ``texture`` mapped by ``uv``.

    ``texture`` is premultiplied float32 for bilinear filtering, straight
    float32 for ``nearest`` (the texel under each sample, no filtering).
    ``compiled`` (:mod:`app.fastfill`) colors the covered samples bilinearly
    into uint8 instead of numpy's passes.
    """
    uv = checked_uv(uv, len(raster.points))
    G = affine_maps(raster.points, raster.faces, uv[raster.faces])

    def shade(face: np.ndarray, index: np.ndarray) -> np.ndarray:
        if index is raster.index and compiled is not None and not nearest and dtype == np.uint8:
            return compiled.shade_bilinear(index, face, G, raster.grid_shape[1], texture)
        if index is raster.index:
            at = raster.interpolate(uv, _maps=G)
        else:
            at = evaluate_maps(G, index, face, raster.grid_shape[1], np.float32)
        if nearest:
            return take_rows(texture.reshape(-1, 4), _texel(at, *texture.shape[1::-1]))
        return straight(sample_bilinear(texture, at), dtype)

    return shade


def _texel(uv: np.ndarray, width: int, height: int) -> np.ndarray:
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


def checked_texture(texture: ArrayLike) -> np.ndarray:
    """``texture`` if it is an (H, W, 4) uint8 RGBA image, else :class:`core.ArrayError`."""
    texture = np.asarray(texture)
    if texture.ndim != 3 or texture.shape[2] != 4 or texture.dtype != np.uint8 or 0 in texture.shape:
        raise ArrayError(f"the texture must be an (H, W, 4) uint8 RGBA image, got {texture.dtype} {texture.shape}")
    return texture


def checked_uv(uv: ArrayLike, n: int) -> np.ndarray:
    """``uv`` as an (n, 2) float64 array of finite texture coordinates, else :class:`core.ArrayError`."""
    uv = np.asarray(uv, dtype=np.float64)
    if uv.shape != (n, 2):
        raise ArrayError(f"uv must have shape ({n}, 2), one (u, v) per vertex, got {uv.shape}")
    if not np.isfinite(uv).all():
        raise ArrayError(f"uv row {int(np.flatnonzero(~np.isfinite(uv).all(axis=1))[0])} is not finite")
    return uv

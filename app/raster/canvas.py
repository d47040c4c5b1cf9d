"""The app's canvas fill (:class:`CanvasFill`): a mesh's pixels, flat colours or a texture, in a float RGBA
buffer that the window shows as a GPU texture.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from ...core.errors import ArrayError
from ...core.mesh import as_faces
from .draw import Shader, as_items, compose_into, premultiplied, take_rows
from .engine import Boundary, Raster, rasterize_checked
from .engines import compiled_fill, fill_engine
from .spans import affine_maps, as_points
from .texture import checked_texture, checked_uv, texture_shader

__all__ = ["CanvasFill"]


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

    def __init__(self, width: int, height: int, downscale: int = 1, antialias: bool = False,
                 engine: str = "auto") -> None:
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
        self._ranks = np.full(self.h * self.w, -1, dtype=np.int32)  # scratch of rasterize_checked, kept all -1
        self._fast: Any = compiled_fill() if self.engine == "numba" else None  # the compiled loop's module
        self._rows = (np.full(self.h, self.w, np.int64), np.zeros(self.h, np.int64))  # extent the compiled loop painted
        self._texture: dict[str, np.ndarray] | None = None
        self._faces: object = None
        self._boundary: Boundary | None = None
        self._points: int | None = None

    def _checked(self, F: np.ndarray, n: int) -> np.ndarray:
        if F is not self._faces or n != self._points:  # validated once per mesh and point count, not per frame
            self._faces, self._points = F, n
            self._checked_faces = as_faces(F, n)
            self._boundary = Boundary.of(self._checked_faces) if self.antialias else None  # only drawn anti-aliased
        return self._checked_faces

    def _paint(self, screen_points: ArrayLike, F: np.ndarray, shader: Callable[[Raster], Shader],
               compiled: Callable[[np.ndarray, np.ndarray, np.ndarray], None] | None = None) -> None:
        """Clear the last paint, then paint with ``compiled(S, F, pixels)`` (the fast engine) or the numpy
        passes and ``shader(raster)``."""
        P = as_points(screen_points)
        F = self._checked(F, len(P))
        # buffer pixel (i, j) covers canvas [i d, (i + 1) d) x [j d, (j + 1) d): its centre is canvas (i + 0.5) d
        S = P / self.downscale if self.downscale > 1 else P
        pixels = self.buffer.reshape(-1, 4)
        as_items(pixels)[self._painted] = 0  # clear what the last paint covered, not the whole buffer
        self._painted = np.empty(0, np.int64)
        if self._fast is not None:
            self._fast.clear(pixels, *self._rows)
        if compiled is not None and self._fast is not None and not self.antialias:
            compiled(S, F, pixels)
            return
        raster = rasterize_checked(S, F, self.w, self.h, 1, np.arange(len(F)), self._ranks)
        try:
            self._painted = compose_into(pixels, raster, shader(raster), self._boundary if self.antialias else None)
        finally:
            self._ranks[raster.index] = -1  # the scratch image is all -1 again for the next paint, come what may

    def paint_faces(self, screen_points: ArrayLike, F: np.ndarray, face_rgba: ArrayLike) -> None:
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
        self._paint(screen_points, F, lambda raster: (lambda face, index: take_rows(colors, face)),
                    lambda S, F, pixels: self._fast.paint(S, F, self.w, self.h, pixels, *self._rows, colors=colors))

    def set_texture(self, texture: ArrayLike) -> None:
        """Use ``texture`` ((H, W, 4) uint8 RGBA, straight alpha) for :meth:`paint_texture`."""
        self._texture = {"bytes": np.ascontiguousarray(checked_texture(texture))}  # the other forms when first used

    def _texture_as(self, form: str) -> np.ndarray:
        """The texture of :meth:`set_texture` as the painters read it, made once: ``"bytes"`` (the compiled fill),
        ``"nearest"`` (float32 in [0, 1]) or ``"bilinear"`` (premultiplied)."""
        textures = cast("dict[str, np.ndarray]", self._texture)  # set by set_texture (None: a TypeError here)
        if form not in textures:
            image = textures["bytes"]
            makers = {"nearest": lambda: np.ascontiguousarray(image, dtype=np.float32) * np.float32(1 / 255),
                      "bilinear": lambda: premultiplied(image)}
            textures[form] = makers[form]()  # another form: a KeyError, as before
        return textures[form]

    def paint_texture(self, screen_points: ArrayLike, F: np.ndarray, uv: ArrayLike, filter: str = "nearest") -> None:
        """Paint the texture of :meth:`set_texture` mapped by per-vertex ``uv`` (n, 2) (see the module).

        Parameters
        ----------
        screen_points : (n, 2) float array
        F : (m, 3) int array
        uv : (n, 2) float array
        filter : {"nearest", "bilinear"}
            The texel under each pixel (fastest), or bilinear filtering.
        """
        def compiled(S: np.ndarray, F: np.ndarray, pixels: np.ndarray) -> None:
            maps = affine_maps(S, F, checked_uv(uv, len(S))[F])
            self._fast.paint(S, F, self.w, self.h, pixels, *self._rows, maps=maps, texture=self._texture_as("bytes"))

        self._paint(screen_points, F,
                    lambda raster: texture_shader(raster, self._texture_as(filter), uv, np.float32,
                                                  nearest=filter == "nearest"),
                    compiled if filter == "nearest" else None)

"""Drawing covered samples: flat-coloured pictures, the outline's fringe, alpha compositing.

Colours are straight (not premultiplied) alpha at the edges of this module; in between, premultiplied
float32, which is what filtering and averaging need.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from .engine import Boundary, Raster

#: ``shade(face, index)``: the colors of the samples ``index`` covered by ``face``.
Shader = Callable[[np.ndarray, np.ndarray], np.ndarray]

__all__ = ["fill_faces", "shaded_picture", "compose_into", "as_items", "take_rows", "premultiplied", "straight"]


def fill_faces(raster: Raster, face_rgba: ArrayLike, boundary: Boundary | None = None) -> np.ndarray:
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
    return shaded_picture(raster, lambda face, index: take_rows(colors, face), boundary)


def shaded_picture(raster: Raster, shade: Shader, boundary: Boundary | None) -> np.ndarray:
    """An RGBA uint8 picture from ``shade(face, index)``: straight-alpha uint8 colors of samples."""
    if raster.samples > 1:
        averaged = raster.resolve(premultiplied(shade(raster.face, raster.index)))
        return straight(averaged.reshape(-1, 4)).reshape(raster.height, raster.width, 4)
    out = np.zeros((raster.height * raster.width, 4), dtype=np.uint8)
    compose_into(out, raster, shade, boundary)
    return out.reshape(raster.height, raster.width, 4)


def compose_into(out: np.ndarray, raster: Raster, shade: Shader, boundary: Boundary | None) -> np.ndarray:
    """Write the colors ``shade(face, index)`` of the covered samples, and the fringe's, into ``out`` (k, 4).

    Straight alpha makes the edges cheap: a sample partly covered by one
    triangle keeps its color and scales its alpha. Returns the indices written.
    """
    as_items(out)[raster.index] = as_items(shade(raster.face, raster.index))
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


def as_items(rgba: np.ndarray) -> np.ndarray:
    """A C-contiguous (k, 4) uint8 or float32 array as (k,) items of 4 or 16 bytes (fast 1-D take and put)."""
    return rgba.view(np.uint32 if rgba.dtype == np.uint8 else np.complex128).reshape(-1)


def take_rows(rgba: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``rgba[index]`` for a C-contiguous (k, 4) array, through :func:`as_items`."""
    return as_items(rgba).take(index).view(rgba.dtype).reshape(-1, 4)


def _scaled(alpha: np.ndarray, coverage: np.ndarray) -> np.ndarray:
    """Alpha values (uint8 or float) times coverage, in their own type."""
    if alpha.dtype == np.uint8:
        return (alpha * coverage + np.float32(0.5)).astype(np.uint8)
    return alpha * coverage


def premultiplied(rgba: ArrayLike) -> np.ndarray:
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


def straight(premult: np.ndarray, dtype: DTypeLike = np.uint8) -> np.ndarray:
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

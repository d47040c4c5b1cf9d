"""Meshes made from drawings: outline, quality triangulation, texture coordinates.

:class:`DrawingMesher` traces a drawing's outline once (:mod:`core.image_outline`
for PNG and other images, :mod:`core.svg_outline` for SVG) and meshes it at
any density (:mod:`core.triangulate`); :func:`mesh_drawing` is the one call.
The mesh is in the picture's units (pixels), y up, its bottom-left corner at
(0, 0); each vertex's texture coordinate is where it lies in the picture,
``(x / width, y / height)``, and the mesh remembers the picture as its image.

Needs the optional ``mesh`` extra (scikit-image, svgelements, triangle).
"""

from __future__ import annotations

import os
import warnings
from typing import Any

from .errors import InputWarning, display_path
from .image_outline import (ALPHA_THRESHOLD, KEY_TOLERANCE, MIN_PART_PX, SIMPLIFY_PX, TracedImage, parse_colour,
                            trace_image)
from .mesh import Mesh, as_faces, as_vertices
from .options import check_number
from .svg_outline import FLATTEN_TOLERANCE, svg_outline
from .textio import as_path
from .triangulate import COUNT_TOLERANCE, MIN_ANGLE_DEG, triangulate_outline

__all__ = ["DrawingMesher", "mesh_drawing", "is_vector_drawing", "AUTO_SIMPLIFY_MAX_PX"]

#: The coarsest tolerance that the automatic simplification goes to (doubling from ``SIMPLIFY_PX``).
AUTO_SIMPLIFY_MAX_PX = 8.0


def is_vector_drawing(path: str | os.PathLike[str]) -> bool:
    """True for an SVG file name (``.svg``, any case): meshed from its paths, not its pixels."""
    return os.fspath(path).lower().endswith(".svg")


class DrawingMesher:
    """A drawing's outline, traced once, to be meshed at any density.

    Parameters
    ----------
    path : str or os.PathLike
        A PNG (or another image Pillow reads) or an SVG file.
    alpha_threshold : float
        Images: the opacity (0..1] at which a pixel belongs to the drawing.
    simplify : float or None
        Images: outline tolerance in pixels (it never cuts into the drawing);
        None (automatic): ``SIMPLIFY_PX``, doubled (up to
        ``AUTO_SIMPLIFY_MAX_PX``) as long as the outline alone needs more
        triangles than a ``triangles`` target, with a note saying so.
    min_part : float
        Images: parts and holes below this area (square pixels) are dropped.
    background : str
        Images: ``"auto"`` or a colour ``"#rrggbb"`` to key out.
    flatten : float
        SVG: largest distance between a curve and its straight pieces.

    Attributes
    ----------
    outline : Outline
    path : str

    Warns
    -----
    InputWarning
        The outline's notes (specks dropped, no alpha channel, ...).

    Raises
    ------
    InputError
        An unreadable file (named), or nothing to mesh (:class:`EmptyDrawingError`).
    OptionError
        An option outside what it allows (named with its value), checked before the file is read.
    MissingDependencyError
        A package of the ``mesh`` extra is missing.
    """

    def __init__(self, path: str | os.PathLike[str], alpha_threshold: float = ALPHA_THRESHOLD,
                 simplify: float | None = None, min_part: float = MIN_PART_PX, background: str = "auto",
                 flatten: float = FLATTEN_TOLERANCE, key_tolerance: float = KEY_TOLERANCE) -> None:
        check_number("alpha_threshold", alpha_threshold, above=0, maximum=1)
        simplify = None if simplify is None else check_number("simplify", simplify, minimum=0)
        check_number("min_part", min_part, minimum=0)
        check_number("flatten", flatten, minimum=0)
        check_number("key_tolerance", key_tolerance, minimum=0, below=1)
        if background != "auto":
            parse_colour(background)
        self.path = as_path(path)
        self.simplify = simplify
        self._traced: TracedImage | None = None
        if is_vector_drawing(self.path):
            self.outline = svg_outline(self.path, flatten)
        else:
            self._traced = trace_image(self.path, alpha_threshold, min_part, background, key_tolerance)
            self.outline = self._traced.outline(SIMPLIFY_PX if simplify is None else simplify)
        for note in self.outline.notes:
            warnings.warn(note, InputWarning, stacklevel=2)

    def mesh(self, triangles: int | None = None, max_area: float | None = None,
             min_angle: float = MIN_ANGLE_DEG) -> Mesh:
        """The quality mesh of the drawing, with texture coordinates and the drawing as its image.

        Parameters
        ----------
        triangles : int, optional
            Aim at this many triangles; exclusive with ``max_area``.
        max_area : float, optional
            Largest triangle area in square pixels (or SVG units).
        min_angle : float
            Smallest angle in degrees.

        Returns
        -------
        Mesh
            ``uv`` and ``image`` set; ``warnings`` holds the outline's and
            the triangulation's notes (the latter issued here as
            :class:`InputWarning`, the former when the outline was traced).
        """
        outline, tolerance = self.outline, SIMPLIFY_PX
        result = triangulate_outline(outline, triangles, max_area, min_angle)
        notes = result.notes
        traced = self._traced if self.simplify is None and triangles is not None else None
        while traced is not None and triangles is not None and len(result.faces) > triangles * (1 + COUNT_TOLERANCE) \
                and tolerance < AUTO_SIMPLIFY_MAX_PX:
            tolerance *= 2
            outline = traced.outline(tolerance)
            result = triangulate_outline(outline, triangles, max_area, min_angle)
            notes = (f"{display_path(self.path)}: the outline was simplified to {tolerance:g} pixel{'s' * (tolerance != 1)} "
                     f"(from {SIMPLIFY_PX:g}) to come near {triangles} triangles; give a tolerance to keep "
                     f"another",) + result.notes
        V = as_vertices(result.vertices)
        F = as_faces(result.faces, len(V))
        for note in notes:
            warnings.warn(note, InputWarning, stacklevel=2)
        return Mesh(V, F, None, None, self.outline.notes + notes, uv=outline.uv(V), image=self.path)


def mesh_drawing(path: str | os.PathLike[str], triangles: int | None = None, max_area: float | None = None,
                 min_angle: float = MIN_ANGLE_DEG, **outline_options: Any) -> Mesh:
    """Mesh a drawing in one call: ``DrawingMesher(path, **outline_options).mesh(...)``.

    Examples
    --------
    >>> mesh = mesh_drawing("man.png", triangles=2000)        # doctest: +SKIP
    >>> mesh.uv.shape, mesh.image                             # doctest: +SKIP
    ((1042, 2), 'man.png')
    """
    return DrawingMesher(path, **outline_options).mesh(triangles, max_area, min_angle)

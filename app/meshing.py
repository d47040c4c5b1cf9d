"""Meshing a drawing into files: the OBJ with texture coordinates, its ``.mtl`` and texture.

:func:`mesh_to_files` is what ``shapeinterp mesh`` (:mod:`app.cli.mesh`) and
the app's drawing import (:mod:`app.state`) both call. It is headless: no
command line, no GUI. Each file appears only when complete (see
:mod:`app.atomic`).

Needs the ``mesh`` extra: ``pip install 'shapeinterp[mesh]'``.
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any
from pathlib import Path

from ..core import Mesh, display_path, textio
from ..core.drawing import DrawingMesher, is_vector_drawing
from ..core.mtl import format_mtl, mtl_path_for
from ..core.obj import format_obj
from ..core.svg_outline import svg_picture
from ..core.triangulate import MIN_ANGLE_DEG
from .atomic import OutputError, atomic_file, check_file_target

__all__ = ["mesh_to_files", "DEFAULT_TRIANGLES"]

#: The triangle count of a drawing's mesh when neither a count nor a largest area is given.
DEFAULT_TRIANGLES = 2000


def mesh_to_files(image: str | os.PathLike[str], out: str | os.PathLike[str], triangles: int | None = DEFAULT_TRIANGLES,
                  max_area: float | None = None, min_angle: float = MIN_ANGLE_DEG,
                  **outline: Any) -> tuple[Mesh, Path]:
    """Mesh a drawing and write the OBJ (with ``vt``) and its ``.mtl`` beside it, each atomically.

    An SVG drawing's picture is painted into a PNG of the OBJ's name
    (:func:`core.svg_outline.svg_picture`), the texture the ``.mtl`` names.

    Parameters
    ----------
    image : pathlib.Path
        The drawing (PNG or SVG).
    out : pathlib.Path
        The ``.obj`` to write; the ``.mtl`` gets its name (:func:`core.mtl.mtl_path_for`).
    triangles, max_area, min_angle
        As in :meth:`core.drawing.DrawingMesher.mesh`.
    **outline
        ``alpha_threshold``, ``simplify``, ``min_part``, ``background``, ``flatten`` of
        :class:`core.drawing.DrawingMesher` (default: its own).

    Returns
    -------
    mesh : core.Mesh
        Its ``image`` is the texture the ``.mtl`` names.
    mtl : pathlib.Path

    Raises
    ------
    InputError, OutputError, MissingDependencyError
    """
    out, image = Path(out), Path(image)
    mtl = mtl_path_for(out)
    picture = out.with_suffix(".png") if is_vector_drawing(image) else image  # an SVG is not a texture: its painting is
    for target in (out, mtl, *([picture] if picture != image else [])):
        check_file_target(target)
    mesher = DrawingMesher(image, **outline)
    mesh = mesher.mesh(triangles, max_area, min_angle)
    if mesh.n_faces > textio.MAX_FACES:
        raise OutputError(f"{mesh.n_faces} triangles, more than the readers' limit of {textio.MAX_FACES}")
    size = mesher.outline
    comments = [f"shapeinterp mesh of {display_path(image.name)}: {mesh.n_vertices} vertices, "
                f"{mesh.n_faces} triangles, min angle {min_angle:g} deg",
                f"coordinates: pixels of the {size.width:g} x {size.height:g} picture, y up; "
                f"vt = (x / {size.width:g}, y / {size.height:g})"]
    if picture != image:
        from PIL import Image

        with atomic_file(picture) as tmp:
            Image.fromarray(svg_picture(image), "RGBA").save(tmp, format="PNG")
    with atomic_file(mtl) as tmp:
        tmp.write_text(format_mtl(picture, mtl), encoding="utf-8", newline="\n")
    with atomic_file(out) as tmp:
        tmp.write_text(format_obj(mesh.vertices, mesh.faces, comments, uv=mesh.uv, mtllib=mtl.name),
                       encoding="utf-8", newline="\n")
    return dataclasses.replace(mesh, image=str(picture)), mtl

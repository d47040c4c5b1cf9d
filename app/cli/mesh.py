"""``shapeinterp mesh``: a quality triangle mesh of a drawing, with texture coordinates.

::

    shapeinterp mesh IMAGE --out mesh.obj [--triangles N | --max-area A] [--min-angle DEG]
                     [--alpha-threshold V] [--simplify PX|auto] [--min-part PX2] [--background auto|#rrggbb]
                     [--flatten TOL]

IMAGE is a PNG (or another image Pillow reads; its alpha channel, else a
colour key, says what is drawing) or an SVG (its filled shapes). The OBJ
gets one ``vt`` per vertex and names its image through ``mesh.mtl``
(``map_Kd``), written beside it; an SVG's picture is painted into
``mesh.png`` beside them (:func:`core.svg_outline.svg_picture`), which the
``.mtl`` names instead. Each appears only when complete (see
:mod:`app.atomic`). Mesh coordinates are the picture's pixels, y up, its
bottom-left corner at (0, 0). What was dropped (specks, pinholes) is said
on stderr as a warning.

Needs the ``mesh`` extra: ``pip install 'shapeinterp[mesh]'``.
"""

from __future__ import annotations

import argparse
import logging
import math
import os
from pathlib import Path
from typing import Any, cast

from ...core import OptionError, display_path
from ...core.drawing import AUTO_SIMPLIFY_MAX_PX
from ...core.image_outline import ALPHA_THRESHOLD, MIN_PART_PX, SIMPLIFY_PX, parse_colour
from ...core.svg_outline import FLATTEN_TOLERANCE
from ...core.triangulate import MAX_MIN_ANGLE_DEG, MAX_TRIANGLES, MIN_ANGLE_DEG
from ..atomic import OutputError
from ..limits import Range
from ..loading import collected_warnings
from ..logs import PREFIX
from ..meshing import DEFAULT_TRIANGLES, mesh_to_files
from .arguments import add_globals, whole

__all__ = ["add_parser", "run", "TRIANGLES", "DEFAULT_TRIANGLES"]

_LOG = logging.getLogger(__name__)

#: Triangle counts that ``--triangles`` accepts (without ``--triangles`` or ``--max-area``:
#: :data:`app.meshing.DEFAULT_TRIANGLES`).
TRIANGLES = Range(1, MAX_TRIANGLES, integer=True)
#: ``--min-angle`` in degrees.
MIN_ANGLE = Range(0, MAX_MIN_ANGLE_DEG)
#: ``--alpha-threshold``: a fraction of full opacity.
ALPHA = Range(0, 1, open_low=True)
#: ``--simplify`` and ``--flatten`` tolerances (pixels, SVG units).
TOLERANCE = Range(0, 1000)
#: ``--min-part`` in square pixels.
MIN_PART = Range(0, 1e12)


def _number(text: str, what: str, limits: Range) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if value not in limits:
        raise argparse.ArgumentTypeError(f"expected {what} in {limits.describe()}, got {text!r}")
    return value


def _simplify(text: str) -> float | None:
    """``--simplify``: pixels, or ``auto`` (None)."""
    return None if text.strip().lower() == "auto" else _number(text, "pixels or 'auto'", TOLERANCE)


def _triangles(text: str) -> int:
    return whole(text, "triangles", TRIANGLES)


def _background(text: str) -> str:
    """``--background``: ``auto``, or a colour ``#rrggbb`` to key out."""
    if text.strip().lower() == "auto":
        return "auto"
    try:
        parse_colour(text)
    except OptionError:
        raise argparse.ArgumentTypeError(f"expected auto or a colour #rrggbb, got {text!r}") from None
    return text


def _area(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive area in square pixels, got {text!r}")
    return value


def add_parser(sub: Any) -> None:  # sub: the subcommands' argparse action
    """Add the ``mesh`` command to the command line's subparsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = sub.add_parser(
        "mesh", help="mesh a drawing (PNG or SVG) into an OBJ with texture coordinates",
        description="A quality triangle mesh (constrained Delaunay, every angle at least --min-angle) of the "
        "drawing in a PNG (pixels at or above --alpha-threshold; without alpha, those unlike the border's "
        "colour) or of the filled shapes of an SVG. Holes stay holes, separate parts separate components. "
        "The OBJ has one texture coordinate (vt) per vertex and names the image in an .mtl file written "
        "beside it. Coordinates are the picture's pixels, y up. Needs: pip install 'shapeinterp[mesh]'. "
        "The mesher, Shewchuk's Triangle, is free for non-commercial use only.")
    parser.add_argument("image", metavar="IMAGE", type=Path, help="a PNG (or other image) or an SVG file")
    parser.add_argument("--out", type=Path, required=True, metavar="MESH.obj",
                        help="the OBJ to write (and MESH.mtl beside it)")
    target = parser.add_mutually_exclusive_group()
    target.add_argument("--triangles", type=_triangles, metavar="N",
                        help=f"aim at about N triangles (default: {DEFAULT_TRIANGLES}; the outline alone may "
                        "need more)")
    target.add_argument("--max-area", type=_area, metavar="A", help="largest triangle area in square pixels")
    parser.add_argument("--min-angle", type=lambda t: _number(t, "degrees", MIN_ANGLE), default=MIN_ANGLE_DEG,
                        metavar="DEG", help=f"smallest triangle angle (default: {MIN_ANGLE_DEG:g})")
    parser.add_argument("--alpha-threshold", type=lambda t: _number(t, "an opacity", ALPHA),
                        default=ALPHA_THRESHOLD, metavar="V",
                        help=f"opacity from which a pixel is drawing, 0..1 (default: {ALPHA_THRESHOLD:g}, "
                        "alpha 128 of 255)")
    parser.add_argument("--simplify", type=_simplify, default=None, metavar="PX|auto",
                        help=f"outline tolerance in pixels; the outline never cuts into the drawing, and up to "
                        f"0.5 covers no background pixel's centre (default: auto, {SIMPLIFY_PX:g} doubled up to "
                        f"{AUTO_SIMPLIFY_MAX_PX:g} while the outline alone needs more than --triangles)")
    parser.add_argument("--min-part", type=lambda t: _number(t, "square pixels", MIN_PART), default=MIN_PART_PX,
                        metavar="PX2", help=f"drop parts and fill holes smaller than this (default: "
                        f"{MIN_PART_PX:g} square pixels)")
    parser.add_argument("--background", type=_background, default="auto", metavar="auto|#rrggbb",
                        help="auto: the alpha channel, or the border's colour for an image without alpha; "
                        "or a colour to key out (default: auto)")
    parser.add_argument("--flatten", type=lambda t: _number(t, "SVG units", TOLERANCE), default=FLATTEN_TOLERANCE,
                        metavar="TOL", help=f"SVG: largest distance between a curve and its straight pieces "
                        f"(default: {FLATTEN_TOLERANCE:g})")
    add_globals(parser, suppress=True)
    return parser


def run(args: argparse.Namespace) -> int:
    """Run ``shapeinterp mesh``: trace, mesh, write the OBJ and its MTL.

    Returns
    -------
    int
        0; failures are raised (the command line turns them into one line and an exit code).

    Raises
    ------
    InputError
        An unreadable or empty drawing (named with its path).
    OutputError
        ``--out`` is not a ``.obj`` file name that can be written.
    MissingDependencyError
        A package of the ``mesh`` extra is missing.
    """
    out = args.out
    if out.suffix.lower() != ".obj":
        raise OutputError(f"--out: expected a .obj file name, got {display_path(out)}")
    triangles = args.triangles if args.triangles is not None or args.max_area is not None else DEFAULT_TRIANGLES
    with collected_warnings() as notes:
        mesh, mtl = mesh_to_files(args.image, out, triangles, args.max_area, args.min_angle,
                                  alpha_threshold=args.alpha_threshold, simplify=args.simplify,
                                  min_part=args.min_part, background=args.background, flatten=args.flatten)
    for note in notes:
        _LOG.warning("%s", note)
    image = cast(str, mesh.image)  # mesh_to_files names the texture
    print(f"{PREFIX}: wrote {display_path(out)} ({mesh.n_vertices} vertices, {mesh.n_faces} triangles, "
          f"{mesh.components()[1]} part{'s' * (mesh.components()[1] > 1)}) and {display_path(mtl.name)} "
          f"(image {display_path(image)}"
          f"{', painted from the SVG' if os.fspath(image) != os.fspath(args.image) else ''})")
    return 0

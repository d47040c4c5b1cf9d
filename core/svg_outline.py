"""The outline of a vector drawing: the filled paths and shapes of an SVG file.

The file is parsed by svgelements (transforms, the viewBox, units and
shapes such as ``rect`` and ``circle`` are applied there, never by a parser
of our own). Every shape with a fill (not ``fill="none"``) contributes its
sub-paths as closed rings, filled by its ``fill-rule`` (nonzero or
evenodd); strokes are not outlines and are ignored. Curves and arcs are
flattened into straight pieces that stay within ``tolerance`` of the curve.

Coordinates are the SVG's viewport units (CSS pixels), y up, the picture's
bottom-left corner at (0, 0); ``width`` and ``height`` are the viewport's.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .arraytypes import FloatArray
from .errors import ParseError, display_path
from .optional import require
from .outline import EmptyDrawingError, Outline, RingGroup, signed_area
from .textio import as_path

__all__ = ["svg_outline", "svg_picture", "FLATTEN_TOLERANCE", "PICTURE_SIDE", "flatten_segment"]

#: Default flattening tolerance of curves, in viewport units.
FLATTEN_TOLERANCE = 0.25
#: Most straight pieces for one curve segment.
MAX_PIECES = 4096


def flatten_segment(segment: Any, tolerance: float) -> FloatArray:
    """Points along one curve segment, its end included and its start left out.

    The number of pieces doubles until the curve's point halfway along
    each piece is within ``tolerance`` of the piece's chord.

    Parameters
    ----------
    segment : svgelements segment (Line, QuadraticBezier, CubicBezier, Arc)
    tolerance : float

    Returns
    -------
    (k, 2) float64 array
    """
    import svgelements

    if isinstance(segment, svgelements.Line):
        return np.array([[segment.end.x, segment.end.y]], dtype=np.float64)
    pieces = 4
    while True:
        t = np.linspace(0.0, 1.0, 2 * pieces + 1)
        pts = np.asarray(segment.npoint(t), dtype=np.float64)
        ends, mids = pts[::2], pts[1::2]
        a, b = ends[:-1], ends[1:]
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        off = mids - a
        cross = np.abs(d[:, 0] * off[:, 1] - d[:, 1] * off[:, 0])
        dist = np.where(length > 0, cross / np.maximum(length, 1e-300), np.hypot(off[:, 0], off[:, 1]))
        if dist.max() <= tolerance or pieces >= MAX_PIECES:
            return ends[1:]
        pieces *= 2


def svg_outline(path: str | os.PathLike[str], tolerance: float = FLATTEN_TOLERANCE) -> Outline:
    """The outline of an SVG file's filled shapes (see the module's text).

    Parameters
    ----------
    path : str or os.PathLike
    tolerance : float
        Largest distance between a curve and its straight pieces, in
        viewport units.

    Returns
    -------
    Outline
        One ring group per filled shape, by its fill rule.

    Raises
    ------
    ParseError
        The file is not an SVG svgelements can read (named with its path).
    EmptyDrawingError
        No filled shape with an area.
    MissingDependencyError
        svgelements is not installed.
    """
    path, svg, width, height = _parse(path)
    return _outline(path, svg, width, height, tolerance)


def _parse(path: str | os.PathLike[str]) -> tuple[str, Any, float, float]:
    """The path, the parsed SVG and its viewport's width and height."""
    svgelements = require("svgelements", "svgelements", "outlines of SVG drawings")
    path = as_path(path)
    try:
        svg = svgelements.SVG.parse(path)
        return path, svg, float(svg.width), float(svg.height)
    except Exception as exc:  # noqa: BLE001  (an XML or SVG error of any kind: named with the file)
        raise ParseError(f"cannot read the SVG: {type(exc).__name__}: {exc}; expected an SVG file", path) from None


def _outline(path: str, svg: Any, width: float, height: float, tolerance: float) -> Outline:
    """:func:`svg_outline` of a parsed SVG."""
    import svgelements

    groups, skipped = [], 0
    for element in svg.elements():
        if not isinstance(element, svgelements.Shape):
            continue
        if element.fill is None or element.fill.value is None:
            if element.stroke is not None and element.stroke.value is not None:
                skipped += 1  # a visible stroke that is not meshed
            continue
        rule = "evenodd" if str(element.values.get("fill-rule", "nonzero")).strip() == "evenodd" else "nonzero"
        shape = abs(svgelements.Path(element))  # transforms applied
        rings = []
        for sub in shape.as_subpaths():
            ring = [np.zeros((0, 2))]
            for segment in svgelements.Path(sub):
                if isinstance(segment, svgelements.Move):
                    ring.append(np.array([[segment.end.x, segment.end.y]], dtype=np.float64))
                elif not isinstance(segment, svgelements.Close) and segment.end is not None:
                    ring.append(flatten_segment(segment, tolerance))
            pts = np.vstack(ring)
            if len(pts) > 1 and np.allclose(pts[0], pts[-1]):
                pts = pts[:-1]
            if len(pts) < 3:
                continue
            pts = np.column_stack([pts[:, 0], height - pts[:, 1]])
            rel = pts[1:] - pts[0]
            if np.any(rel[:-1, 0] * rel[1:, 1] - rel[:-1, 1] * rel[1:, 0]):  # not all on one line
                rings.append(pts)  # (a self-crossing ring may have a signed area of 0 and still fill)
        if rings:
            opacity = float(element.values.get("opacity") or 1.0)  # fill-opacity is in the color's alpha
            rgba = (element.fill.red, element.fill.green, element.fill.blue,
                    int(round(element.fill.alpha * min(max(opacity, 0.0), 1.0))))
            groups.append(RingGroup(tuple(rings), rule, rgba))
    if not groups:
        raise EmptyDrawingError("the SVG has no filled shape to mesh (strokes and fill=\"none\" are not "
                                "outlines)", path)
    notes = (f"{display_path(path)}: {skipped} stroked shapes without a fill are ignored (only filled areas are meshed)",) if skipped \
        else ()
    return Outline(tuple(groups), width, height, os.fspath(path), notes)


#: Longest side, in pixels, of the picture :func:`svg_picture` paints.
PICTURE_SIDE = 1024
#: Samples per pixel along each axis of that picture (its edges' anti-aliasing).
PICTURE_SUPERSAMPLE = 4


def svg_picture(path: str | os.PathLike[str], longest_side: int = PICTURE_SIDE,
                supersample: int = PICTURE_SUPERSAMPLE) -> NDArray[np.uint8]:
    """A raster picture of an SVG's filled shapes, each in its fill color, later ones over earlier ones.

    The texture of a mesh made from the SVG: it spans the viewport as the
    texture coordinates do. Curves are flattened to a quarter of a pixel,
    each shape's rings filled by its rule (for ``nonzero``, each ring adds
    its orientation's sign where it covers) at ``supersample`` x
    ``supersample`` samples a pixel, and composited over the shapes before
    ("source over"; the element's ``opacity`` and ``fill-opacity`` count).

    Parameters
    ----------
    path : str or os.PathLike
    longest_side : int
        Pixels of the picture's longer side; the other keeps the viewport's aspect.
    supersample : int

    Returns
    -------
    (H, W, 4) uint8 array
        RGBA, straight alpha, rows top to bottom; clear where no shape is.

    Raises
    ------
    As :func:`svg_outline`.
    """
    from PIL import Image, ImageDraw

    path, svg, width, height = _parse(path)
    scale = float(longest_side) / max(width, height)
    outline = _outline(path, svg, width, height, tolerance=0.25 / scale)
    W, H = max(int(round(outline.width * scale)), 1), max(int(round(outline.height * scale)), 1)
    ss = int(supersample)
    color = np.zeros((H, W, 3), np.float32)  # premultiplied
    alpha = np.zeros((H, W), np.float32)
    for group in outline.groups:
        rgba = np.array(group.rgba if group.rgba is not None else (0, 0, 0, 255), np.float32) / 255
        rings = [np.column_stack([r[:, 0] * scale, (outline.height - r[:, 1]) * scale]) for r in group.rings]
        lo = np.floor(np.min([r.min(axis=0) for r in rings], axis=0)).astype(int).clip(0, [W, H])
        hi = np.ceil(np.max([r.max(axis=0) for r in rings], axis=0)).astype(int).clip(0, [W, H])
        if (hi <= lo).any():
            continue
        size = (hi - lo) * ss
        winding = np.zeros((size[1], size[0]), np.int16)
        for ring in rings:  # each ring's inside, in samples of the group's box
            mask = Image.new("1", (int(size[0]), int(size[1])))
            points = [tuple(p) for p in ((ring - lo) * ss - 0.5).tolist()]
            ImageDraw.Draw(mask).polygon(points, fill=1)
            inside = np.asarray(mask, dtype=bool)
            if group.rule == "evenodd":
                winding ^= inside
            else:
                winding += np.int16(1 if signed_area(ring * [1, -1]) > 0 else -1) * inside
        filled = (winding != 0) if group.rule == "nonzero" else (winding & 1).astype(bool)
        cover = filled.reshape(size[1] // ss, ss, size[0] // ss, ss).mean(axis=(1, 3), dtype=np.float32)
        top = cover * rgba[3]
        box = (slice(lo[1], hi[1]), slice(lo[0], hi[0]))
        color[box] = color[box] * (1 - top[..., None]) + top[..., None] * rgba[:3]
        alpha[box] = alpha[box] * (1 - top) + top
    out = np.zeros((H, W, 4), np.uint8)
    seen = alpha > 0
    out[seen, :3] = np.clip(color[seen] / alpha[seen, None] * 255 + 0.5, 0, 255).astype(np.uint8)
    out[..., 3] = np.clip(alpha * 255 + 0.5, 0, 255).astype(np.uint8)
    return out

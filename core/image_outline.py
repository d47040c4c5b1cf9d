"""The outline of a raster drawing (PNG, or any image Pillow reads), from its alpha channel or a colour key.

A pixel belongs to the drawing if its alpha is at least ``alpha_threshold``
(a fraction of full opacity: 0.5 is 128 of 255), or, for an image without
alpha, if its colour differs from the background colour by more than
``key_tolerance`` in some channel. The boundary of these pixels is traced
by marching squares (scikit-image) through the midpoints between pixel
centres: every pixel centre of the drawing is inside, every other one
outside. Holes stay holes and separate parts separate rings; parts and
holes smaller than ``min_part`` square pixels are dropped (holes are
filled), with a note saying how many.

Simplification (``simplify`` pixels) removes outline corners while the
outline stays within that distance of the traced one and never cuts into
the drawing: each shortcut must keep the centre of every drawing pixel
next to the part of the outline it replaces strictly inside. So every
pixel of the drawing stays covered. Up to half a pixel (the default) each
shortcut must also keep the neighbouring background pixel centres
outside, so the outline separates drawing from background pixels exactly;
a larger tolerance lets it cover background pixels by up to the excess
over half a pixel (fewer corners, a looser fit).

Coordinates are pixels, y up, the image's bottom-left corner at (0, 0): the
centre of pixel (row i, column j) is ``(j + 0.5, height - i - 0.5)``.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np

from .arraytypes import AnyArray, BoolArray, FloatArray
from .errors import OptionError, ParseError, display_path
from .optional import require
from .outline import EmptyDrawingError, Outline, RingGroup, signed_area
from .textio import as_path

__all__ = ["image_outline", "trace_image", "trace_mask", "TracedImage", "load_mask", "mask_outline", "simplify_ring",
           "parse_colour",
           "ALPHA_THRESHOLD", "SIMPLIFY_PX",
           "MIN_PART_PX", "KEY_TOLERANCE", "INSIDE_MARGIN_PX"]

#: Default alpha threshold, a fraction of full opacity.
ALPHA_THRESHOLD = 0.5
#: Default simplification tolerance, in pixels.
SIMPLIFY_PX = 0.5
#: Parts and holes smaller than this many square pixels are dropped.
MIN_PART_PX = 16.0
#: A colour-keyed pixel is drawing if some channel differs from the key by more than this fraction.
KEY_TOLERANCE = 0.1
#: How far inside a simplified outline the centres of the drawing's pixels stay at least.
INSIDE_MARGIN_PX = 0.05


def load_mask(path: str | os.PathLike[str], alpha_threshold: float = ALPHA_THRESHOLD, background: str = "auto",
              key_tolerance: float = KEY_TOLERANCE) -> tuple[BoolArray, list[str]]:
    """Which pixels of an image belong to the drawing.

    Parameters
    ----------
    path : str or os.PathLike
    alpha_threshold : float
        In (0, 1]: a pixel with alpha at least this fraction of full
        opacity belongs to the drawing.
    background : str
        ``"auto"``: the alpha channel if the image has one, else a colour key
        of the most common colour of the image's border; ``"#rrggbb"``: that
        colour is background (and so is transparency, if there is alpha).
    key_tolerance : float
        In [0, 1): how much a channel may differ from the key colour and
        still be background.

    Returns
    -------
    mask : (h, w) bool array
        True for the drawing's pixels; row 0 is the image's top.
    notes : list of str

    Raises
    ------
    InputError
        The file is not an image Pillow can read (named with its path).
    core.OptionError
        A bad ``background``.
    """
    from PIL import Image, UnidentifiedImageError

    path = as_path(path)
    key = None if background == "auto" else parse_colour(background)  # a bad option before the file is read
    try:
        with Image.open(path) as image:
            image.load()
            has_alpha = image.mode in ("RGBA", "LA", "PA", "RGBa", "La") or "transparency" in image.info
            rgba = np.asarray(image.convert("RGBA"))
    except (UnidentifiedImageError, OSError, ValueError, Image.DecompressionBombError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__
        raise ParseError(f"cannot read the image: {reason}; expected a PNG (or another image Pillow reads)",
                         path) from None
    notes = []
    where = display_path(path)
    alpha = rgba[..., 3].astype(np.float64) / 255.0
    if key is None and not has_alpha:
        key = _border_colour(rgba[..., :3])
        notes.append(f"{where}: no alpha channel: the background is the colour of the border, "
                     f"#{key[0]:02x}{key[1]:02x}{key[2]:02x}")
    mask = alpha >= alpha_threshold - 1e-12
    if key is not None:
        diff = np.abs(rgba[..., :3].astype(np.int16) - np.asarray(key, np.int16)).max(axis=2) / 255.0
        mask &= diff > key_tolerance
    elif has_alpha and mask.all():
        notes.append(f"{where}: every pixel is opaque: the whole image is meshed (give a background colour "
                     f"to key one out)")
    return mask, notes


def parse_colour(text: object) -> tuple[int, int, int]:
    """A colour ``"#rrggbb"`` (or ``"#rgb"``, the ``#`` optional) as three ints 0..255.

    Raises
    ------
    core.OptionError
        Anything else, named as the ``background`` option.
    """
    value = text.strip().lstrip("#") if isinstance(text, str) else ""
    if len(value) == 3:
        value = "".join(ch * 2 for ch in value)
    try:
        if len(value) != 6:
            raise ValueError
        return int(value[0:2], 16), int(value[2:4], 16), int(value[4:6], 16)
    except ValueError:
        raise OptionError(f"background must be 'auto' or a colour '#rrggbb'; got {text!r}") from None


def _border_colour(rgb: AnyArray) -> tuple[int, int, int]:
    """The most common colour of the image's outermost pixels."""
    border = np.concatenate([rgb[0], rgb[-1], rgb[:, 0], rgb[:, -1]])
    colours, counts = np.unique(border.reshape(-1, 3), axis=0, return_counts=True)
    red, green, blue = (int(c) for c in colours[np.argmax(counts)])
    return red, green, blue


class TracedImage:
    """The traced boundary of a mask's True pixels, to be simplified at any tolerance.

    Attributes
    ----------
    rings : list of (xy, inner, outer)
        Each ring's corners (k, 2), filled side on the left (outer
        boundaries counter-clockwise, holes clockwise), and the drawing and
        background pixel centres next to each corner (see
        :func:`simplify_ring`); pixels, y up.
    width, height : float
    source : str or None
    notes : tuple of str
    """

    def __init__(self, rings: list[tuple[FloatArray, FloatArray, FloatArray]], width: float, height: float,
                 source: str | None, notes: Iterable[str]) -> None:
        self.rings = rings
        self.width, self.height = width, height
        self.source = source
        self.notes = tuple(notes)
        self._outlines: dict[float, Outline] = {}

    def outline(self, simplify: float = SIMPLIFY_PX) -> Outline:
        """The :class:`Outline` simplified to ``simplify`` pixels (0: as traced); computed once per tolerance."""
        simplify = float(simplify)
        if simplify not in self._outlines:
            rings = tuple(simplify_ring(xy, inner, outer, simplify) if simplify > 0 else xy
                          for xy, inner, outer in self.rings)
            self._outlines[simplify] = Outline((RingGroup(rings, "nonzero"),), self.width, self.height,
                                               self.source, self.notes)
        return self._outlines[simplify]


def trace_mask(mask: BoolArray, min_part: float = MIN_PART_PX, source: str | None = None) -> TracedImage:
    """Trace the boundary of the True pixels of a mask.

    Parameters
    ----------
    mask : (h, w) bool array
        Row 0 is the top of the picture.
    min_part : float
        Parts and holes of a smaller area (square pixels) are dropped.
    source : str, optional
        For messages.

    Returns
    -------
    TracedImage

    Raises
    ------
    EmptyDrawingError
        No True pixel, or only parts smaller than ``min_part``.
    MissingDependencyError
        scikit-image is not installed.
    """
    measure = require("skimage.measure", "scikit-image", "outlines of images")
    h, w = mask.shape
    where = display_path(source or "<mask>")
    if not mask.any():
        raise EmptyDrawingError("the image has no drawing to mesh: no pixel is at or above the alpha "
                                "threshold (or differs from the background colour)", source)
    padded = np.pad(mask, 1).astype(np.float64)
    contours = measure.find_contours(padded, 0.5, fully_connected="high", positive_orientation="high")
    rings, notes = [], []
    dropped_parts, dropped_holes, largest = 0, 0, 0.0
    for contour in contours:
        ring_rc = contour[:-1]  # closed: the first point is repeated at the end
        xy = np.column_stack([ring_rc[:, 1] - 0.5, h - ring_rc[:, 0] + 0.5])
        area = signed_area(xy)
        if abs(area) < min_part:
            largest = max(largest, abs(area))
            if area > 0:
                dropped_parts += 1
            else:
                dropped_holes += 1
            continue
        rings.append((xy, *_neighbour_centres(ring_rc, padded, h)))
    if dropped_parts or dropped_holes:
        what = []
        if dropped_parts:
            what.append(f"dropped {dropped_parts} speck{'s' * (dropped_parts > 1)}")
        if dropped_holes:
            what.append(f"filled {dropped_holes} pinhole{'s' * (dropped_holes > 1)}")
        notes.append(f"{where}: {' and '.join(what)} smaller than {min_part:g} square pixels "
                     f"(the largest {largest:.3g}); a smaller minimum part size keeps them")
    if not any(signed_area(xy) > 0 for xy, _, _ in rings):
        raise EmptyDrawingError(f"the image has no part of at least {min_part:g} square pixels to mesh "
                                f"(the largest is {largest:.3g})", source)
    return TracedImage(rings, float(w), float(h), source, notes)


def mask_outline(mask: BoolArray, simplify: float = SIMPLIFY_PX, min_part: float = MIN_PART_PX,
                 source: str | None = None) -> Outline:
    """The outline of the True pixels of a mask: ``trace_mask(mask, min_part, source).outline(simplify)``.

    Returns
    -------
    Outline
        One ring group (nonzero rule): outer boundaries counter-clockwise,
        holes clockwise.
    """
    return trace_mask(mask, min_part, source).outline(simplify)


def _neighbour_centres(ring_rc: FloatArray, padded: FloatArray, h: int) -> tuple[FloatArray, FloatArray]:
    """The centres of the drawing pixel and of the background pixel next to each traced vertex.

    Each vertex lies halfway between two pixel centres along a row or a
    column, one of them in the drawing.

    Returns
    -------
    inner, outer : (k, 2) float64 arrays
        In xy (pixels, y up).
    """
    r, c = ring_rc[:, 0], ring_rc[:, 1]
    along_row = np.abs(r - np.round(r)) < 1e-9  # vertex between two centres of one row
    r0 = np.where(along_row, np.round(r), np.floor(r)).astype(np.int64)
    c0 = np.where(along_row, np.floor(c), np.round(c)).astype(np.int64)
    r1 = np.where(along_row, r0, r0 + 1)
    c1 = np.where(along_row, c0 + 1, c0)
    first = padded[r0, c0] > 0.5
    ri, ci = np.where(first, r0, r1), np.where(first, c0, c1)
    ro, co = np.where(first, r1, r0), np.where(first, c1, c0)
    return np.column_stack([ci - 0.5, h - ri + 0.5]), np.column_stack([co - 0.5, h - ro + 0.5])


def simplify_ring(ring: FloatArray, inner: FloatArray, outer: FloatArray, tolerance: float,
                  margin: float = INSIDE_MARGIN_PX) -> FloatArray:
    """Douglas-Peucker simplification of a closed ring that never cuts into the drawing.

    A run of corners is replaced by the straight shortcut between its ends
    only if every corner is within ``tolerance`` of it, every ``inner``
    point of the run lies at least ``margin`` to its left (the filled side),
    and every ``outer`` point at least ``margin`` to its right, or, for a
    tolerance above half a pixel, at most ``tolerance - 0.5 - margin`` to
    its left. So up to half a pixel the simplified ring separates the
    drawing's pixel centres from the background's exactly; above it, it may
    cover background pixels by up to the excess.

    Parameters
    ----------
    ring : (k, 2) float64 array
        Closed ring, the filled side on the left.
    inner : (k, 2) float64 array
        A point that must stay inside, for each corner.
    outer : (k, 2) float64 array
        A point that should stay outside, for each corner.
    tolerance : float
    margin : float

    Returns
    -------
    (j, 2) float64 array
        A subset of the corners, in order.
    """
    n = len(ring)
    if n <= 4:
        return ring
    P = np.vstack([ring, ring[:1]])
    Q = np.vstack([inner, inner[:1]])
    R = np.vstack([outer, outer[:1]])
    cover = max(0.0, tolerance - 0.5) - margin  # how far left of a shortcut an outer point may be

    def fits(i: int, j: int) -> bool:
        """True if the shortcut from corner i to corner j may replace the corners between."""
        a, d = P[i], P[j] - P[i]
        length = float(np.hypot(*d))
        if length == 0.0:
            return False
        run = P[i + 1:j] - a
        if np.abs(d[0] * run[:, 1] - d[1] * run[:, 0]).max() > tolerance * length:
            return False
        q, r = Q[i:j + 1] - a, R[i:j + 1] - a
        return bool(np.all(d[0] * q[:, 1] - d[1] * q[:, 0] >= margin * length)
                    and np.all(d[0] * r[:, 1] - d[1] * r[:, 0] <= cover * length))

    far = int(np.argmax(np.hypot(*(ring - ring[0]).T)))
    keep = np.zeros(n + 1, bool)
    keep[[0, far, n]] = True
    stack = [(0, far), (far, n)]
    while stack:  # Douglas-Peucker: split a run that does not fit at its farthest corner
        i, j = stack.pop()
        if j - i < 2 or fits(i, j):
            continue
        a, d = P[i], P[j] - P[i]
        run = P[i + 1:j] - a
        dist = np.abs(d[0] * run[:, 1] - d[1] * run[:, 0]) if np.any(d) else np.hypot(run[:, 0], run[:, 1])
        k = i + 1 + int(np.argmax(dist))
        keep[k] = True
        stack += [(i, k), (k, j)]
    return ring[keep[:n]]


def trace_image(path: str | os.PathLike[str], alpha_threshold: float = ALPHA_THRESHOLD, min_part: float = MIN_PART_PX,
                background: str = "auto", key_tolerance: float = KEY_TOLERANCE) -> TracedImage:
    """Trace a raster drawing's boundary (see the module's text and :func:`load_mask`).

    Returns
    -------
    TracedImage
        In pixels, y up; ``width`` and ``height`` are the image's.

    Raises
    ------
    InputError
        An unreadable file; :class:`EmptyDrawingError` for nothing to mesh.
    MissingDependencyError
        scikit-image is not installed.
    """
    path = as_path(path)
    mask, notes = load_mask(path, alpha_threshold, background, key_tolerance)
    traced = trace_mask(mask, min_part, os.fspath(path))
    return TracedImage(traced.rings, traced.width, traced.height, traced.source, tuple(notes) + traced.notes)


def image_outline(path: str | os.PathLike[str], alpha_threshold: float = ALPHA_THRESHOLD, simplify: float = SIMPLIFY_PX,
                  min_part: float = MIN_PART_PX, background: str = "auto",
                  key_tolerance: float = KEY_TOLERANCE) -> Outline:
    """The outline of a raster drawing: :func:`trace_image` simplified to ``simplify`` pixels.

    Returns
    -------
    Outline
    """
    return trace_image(path, alpha_threshold, min_part, background, key_tolerance).outline(simplify)

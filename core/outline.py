"""Outlines of drawings: closed rings that bound the filled region, and which side is filled.

An :class:`Outline` is what the mesher needs from a picture: its boundary
as closed polygons (rings) in mesh coordinates, a rule that says which
points are inside, and the picture's size so that texture coordinates map
the mesh back into the image. :mod:`core.image_outline` makes one from a
PNG (or any image Pillow reads), :mod:`core.svg_outline` from an SVG file.

Coordinates: the picture's units (pixels of an image, user units of an
SVG), x to the right and **y up** with the origin at the picture's
bottom-left corner, one scale for x and y. The texture coordinate of a
point is ``(x / width, y / height)``: OBJ's ``vt`` convention (v up, the
picture spanning 0..1).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .arraytypes import BoolArray, FloatArray, IntArray
from .errors import InputError

__all__ = ["Outline", "RingGroup", "EmptyDrawingError", "signed_area", "winding_numbers", "FILL_RULES"]

#: How a group of rings fills: nonzero winding number, or an odd one.
FILL_RULES = ("nonzero", "evenodd")


class EmptyDrawingError(InputError):
    """A picture with nothing to mesh: no pixel at or above the alpha threshold, no filled path."""


def signed_area(ring: FloatArray) -> float:
    """Signed area of a closed polygon, positive if counter-clockwise (y up).

    Parameters
    ----------
    ring : (k, 2) float64 array
        Corners; the last one connects back to the first.

    Returns
    -------
    float
    """
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def winding_numbers(points: ArrayLike, rings: Iterable[FloatArray]) -> IntArray:
    """Winding number of every point with respect to a set of closed rings.

    Parameters
    ----------
    points : (p, 2) float64 array
    rings : sequence of (k, 2) float64 arrays

    Returns
    -------
    (p,) int64 array
        Sum over the rings of how often each winds counter-clockwise
        around the point (clockwise counts negative).
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    total = np.zeros(len(points), np.int64)
    px, py = points[:, :1], points[:, 1:]
    for ring in rings:
        a = ring
        b = np.roll(ring, -1, axis=0)
        ax, ay, bx, by = a[:, 0], a[:, 1], b[:, 0], b[:, 1]
        side = (bx - ax) * (py - ay) - (px - ax) * (by - ay)  # > 0: the point is left of edge a -> b
        up = (ay <= py) & (by > py) & (side > 0)
        down = (by <= py) & (ay > py) & (side < 0)
        total += up.sum(axis=1) - down.sum(axis=1)
    return total


@dataclass(frozen=True)
class RingGroup:
    """Rings that fill together by one rule (one SVG path, or all of an image's outline).

    Attributes
    ----------
    rings : tuple of (k, 2) float64 arrays
    rule : str
        One of :data:`FILL_RULES`.
    rgba : tuple of 4 int, optional
        The fill's color, straight alpha 0-255 (an SVG path's), if known.
    """

    rings: tuple[FloatArray, ...]
    rule: str = "nonzero"
    rgba: tuple[int, int, int, int] | None = None

    def inside(self, points: ArrayLike) -> BoolArray:
        """(p,) bool array: which points the group fills."""
        w = winding_numbers(points, self.rings)
        return cast(BoolArray, w != 0 if self.rule == "nonzero" else (w % 2) == 1)


@dataclass(frozen=True)
class Outline:
    """The boundary of a drawing's filled region.

    Attributes
    ----------
    groups : tuple of RingGroup
        A point is inside if any group fills it.
    width, height : float
        The picture's size, in the outline's units.
    source : str or None
        The file it came from.
    notes : tuple of str
        What was dropped or assumed, as ``path: ...`` sentences.
    """

    groups: tuple[RingGroup, ...]
    width: float
    height: float
    source: str | None = None
    notes: tuple[str, ...] = field(default=())

    @property
    def rings(self) -> tuple[FloatArray, ...]:
        """tuple of (k, 2) float64 arrays : every ring of every group."""
        return tuple(ring for group in self.groups for ring in group.rings)

    def inside(self, points: ArrayLike) -> BoolArray:
        """(p,) bool array: which points the outline fills."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        result = np.zeros(len(points), bool)
        for group in self.groups:
            result |= group.inside(points)
        return result

    def uv(self, V: FloatArray) -> FloatArray:
        """(n, 2) float64 array: texture coordinates ``(x / width, y / height)`` of points V."""
        return cast(FloatArray, np.asarray(V, dtype=np.float64) / np.array([self.width, self.height]))

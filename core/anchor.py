"""The ARAP anchor: what moves on a straight line, parsed and checked in one place.

The ARAP energy does not see translations, so each connected component of
the mesh takes its translation from an *anchor*: one pinned vertex, or its
area-weighted centroid. An anchor is written as

- a 0-based vertex index ``k`` (Python or numpy integer): vertex k moves on
  the straight line from P[k] to Q[k]; other components follow their
  centroid;
- ``"centroid"``: every component's area-weighted centroid moves straight;
- a non-empty sequence of vertex indices, at most one per component: each
  pins its component, the others follow their centroid.

:func:`parse_anchor` reads one from text (a command line, a text field),
:func:`resolve_anchor` checks one against a mesh and gives the canonical
form every caller shows, and :func:`default_anchor` is the one a new mesh
starts with. Every problem raises :class:`~core.errors.AnchorError` with the
same message wherever it is found.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, Union, cast

import numpy as np

from .arraytypes import FloatArray, IntArray
from .errors import AnchorError
from .mesh import is_integer

__all__ = ["Anchor", "CENTROID", "parse_anchor", "format_anchor", "default_anchor", "resolve_anchor", "AnchorSnapshot",
           "AnchorWeights"]

#: The canonical anchor: a vertex index, ``"centroid"`` or a tuple of indices.
Anchor = Union[int, str, tuple[int, ...]]
CENTROID = "centroid"
_EXPECTED_TEXT = "expected a 0-based vertex index, a comma-separated list of them, or 'centroid'"
_EXPECTED_VALUE = "anchor must be a vertex index, a sequence of them, or 'centroid'"


def parse_anchor(text: str) -> Anchor:
    """Read an anchor from text, e.g. a command-line argument or a text field.

    Parameters
    ----------
    text : str
        ``"12"``, ``" centroid "`` or ``"3,17"`` (spaces around the parts
        are ignored).

    Returns
    -------
    int, "centroid" or tuple of int
        ``12``, ``"centroid"`` or ``(3, 17)``. Not checked against a mesh:
        pass it to :func:`resolve_anchor` or to the interpolator.

    Raises
    ------
    AnchorError
        Text that is none of these.
    """
    if not isinstance(text, str):
        raise AnchorError(f"{_EXPECTED_TEXT}, got {text!r}")
    stripped = text.strip()
    if stripped == CENTROID:
        return CENTROID
    parts = [part.strip() for part in stripped.split(",")]
    if not all(_is_decimal(part) for part in parts):
        raise AnchorError(f"{_EXPECTED_TEXT}, got {text!r}")
    indices = tuple(int(part) for part in parts)
    return indices[0] if len(indices) == 1 else indices


def format_anchor(anchor: Anchor) -> str:
    """The text of an anchor, as :func:`parse_anchor` reads it back.

    Parameters
    ----------
    anchor : int, "centroid" or tuple of int

    Returns
    -------
    str
        ``"12"``, ``"centroid"`` or ``"3,17"``.

    Examples
    --------
    >>> format_anchor((3, 17)), parse_anchor(format_anchor((3, 17)))
    ('3,17', (3, 17))
    """
    if isinstance(anchor, str):
        return anchor
    if isinstance(anchor, tuple):
        return ",".join(str(int(k)) for k in anchor)
    return str(int(anchor))


def _is_decimal(part: str) -> bool:
    digits = part[1:] if part[:1] in "+-" else part
    return digits.isascii() and digits.isdigit()


def default_anchor(used: np.ndarray) -> Anchor:
    """The anchor a mesh starts with: vertex 0 (the report's choice) if it can be.

    Parameters
    ----------
    used : (n,) bool array
        True where some triangle uses the vertex (``Mesh.used``).

    Returns
    -------
    int or "centroid"
        ``0`` if a triangle uses vertex 0, else ``"centroid"``.
    """
    return 0 if len(used) and bool(used[0]) else CENTROID


def resolve_anchor(anchor: Anchor | Sequence[int] | None, labels: np.ndarray) -> tuple[Anchor, tuple[int, ...]]:
    """Check an anchor against a mesh and give its canonical form.

    Parameters
    ----------
    anchor : int, "centroid", sequence of int, or None
        Python or numpy integers only (no bool, no floats, not even
        integer-valued ones, no 0-d arrays). None means
        :func:`default_anchor`.
    labels : (n,) int64 array
        Connected component of each vertex, -1 for vertices used by no
        triangle (``core.geometry.vertex_components``).

    Returns
    -------
    anchor : int, "centroid" or tuple of int
        The canonical anchor: a plain ``int``, ``"centroid"``, or a tuple
        of plain ints for a sequence (even of one).
    pinned : tuple of int
        The pinned vertices, one per pinned component (empty for
        ``"centroid"``).

    Raises
    ------
    AnchorError
        Anything but the above; a vertex outside the mesh or used by no
        triangle; two vertices of one component; an empty sequence.
    """
    if anchor is None:
        anchor = default_anchor(labels >= 0)
    if isinstance(anchor, str):
        if anchor != CENTROID:
            raise AnchorError(f"{_EXPECTED_VALUE}, got {anchor!r}")
        return CENTROID, ()
    if is_integer(anchor):
        k = _check_vertex(anchor, labels)
        return k, (k,)
    is_sequence = isinstance(anchor, Sequence) and not isinstance(anchor, (bytes, bytearray))
    if not (is_sequence or (isinstance(anchor, np.ndarray) and anchor.ndim == 1)):
        raise AnchorError(f"{_EXPECTED_VALUE}, got {anchor!r}")
    items = cast("Sequence[object]", anchor)
    if len(items) == 0:
        raise AnchorError(f"{_EXPECTED_VALUE}, got an empty sequence; give at least one vertex or 'centroid'")
    pinned: list[int] = []
    seen: dict[int, int] = {}
    for item in items:
        if not is_integer(item):
            raise AnchorError(f"{_EXPECTED_VALUE}, got {item!r} in {anchor!r}")
        k = _check_vertex(item, labels)
        other = seen.setdefault(int(labels[k]), k)
        if other != k or k in pinned:
            raise AnchorError(f"anchor vertices {other} and {k} are in the same component; "
                              f"give at most one per component")
        pinned.append(k)
    return tuple(pinned), tuple(pinned)


def _check_vertex(item: numbers.Integral, labels: IntArray) -> int:
    k, n = int(item), len(labels)
    if not 0 <= k < n:
        raise AnchorError(f"anchor vertex {k} is outside 0..{n - 1} (the mesh has {n} vertices)")
    if labels[k] < 0:
        raise AnchorError(f"anchor vertex {k} is used by no triangle; pick a vertex of a triangle or 'centroid'")
    return k


class AnchorWeights(Protocol):
    """What a solver's frames read of a resolved anchor (:class:`AnchorSnapshot`, a sequence's own)."""

    @property
    def anchor(self) -> Anchor:
        """The canonical anchor."""
    @property
    def pinned(self) -> tuple[int, ...]:
        """The pinned vertices."""
    @property
    def weights(self) -> FloatArray:
        """(n,) float64: each vertex's weight in its component's anchor point."""
    @property
    def pin(self) -> int | None:
        """The one pinned vertex of a mesh of one component using every vertex, else None."""


@dataclass(frozen=True, eq=False)
class AnchorSnapshot:
    """An anchor resolved against one interpolator, ready for its frames.

    Built whole by ``ARAPInterpolator`` and never changed (its arrays are
    read-only), so a frame that reads it once is computed wholly with one
    anchor even if another thread sets a new one meanwhile.

    Attributes
    ----------
    anchor : int, "centroid" or tuple of int
        The canonical anchor (:func:`resolve_anchor`).
    pinned : tuple of int
        The pinned vertices.
    weights : (n,) float64 array
        Weight of each vertex in its component's anchor point: 1 at a
        pinned vertex and 0 elsewhere in its component, the area-weighted
        centroid weights in the other components, 0 at unused vertices.
        Each component's weights sum to 1.
    pin : int or None
        The pinned vertex when the mesh is one component using every vertex
        (the frame then shifts by one vector), else None.
    start, end : (c, 2) float64 arrays
        Each component's anchor point in P and in Q.
    """

    anchor: Anchor
    pinned: tuple[int, ...]
    weights: FloatArray
    pin: int | None
    start: FloatArray
    end: FloatArray

    def __post_init__(self) -> None:
        for array in (self.weights, self.start, self.end):
            array.setflags(write=False)

    def points(self, t: float) -> np.ndarray:
        """Each component's anchor point at time t.

        Parameters
        ----------
        t : float

        Returns
        -------
        (c, 2) float64 array
            ``(1 - t) start + t end``: every anchor point moves straight.
        """
        return (1 - t) * self.start + t * self.end

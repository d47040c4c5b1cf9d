"""The user's edits of a :class:`app.document.Document`, as commands.

Each command is built from the document as it is (so building one checks
the edit and raises :class:`core.ShapeInterpError` before anything
changes), then applied with :meth:`Document.apply`; its ``undo`` restores
exactly what was there. Edits of the keys replace the document's immutable
:class:`app.sequence.Sequence` by the edited one (which shares the mesh's
factorization, so an edit costs O(K m)); an anchor change is O(n) in place.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ..core import resolve_anchor
from .document import Document
from .sequence import Sequence

__all__ = ["EditSequence", "SetAnchor", "edit_sequence", "set_anchor"]


@dataclass(frozen=True, eq=False)
class EditSequence:
    """Replace the animation's keys or settings (a key moved, added, deleted, re-eased, re-posed...).

    Attributes
    ----------
    document : Document
    before, after : app.sequence.Sequence
    label : str
        What the edit did, for the undo button ("move key 2").
    """

    document: Document
    before: Sequence
    after: Sequence
    label: str

    def do(self) -> None:
        self.document.replace_sequence(self.after)

    def undo(self) -> None:
        self.document.replace_sequence(self.before)


@dataclass(frozen=True, eq=False)
class SetAnchor:
    """Pin another ARAP anchor (a vertex, several, or the centroid).

    Attributes
    ----------
    document : Document
    before, after : int, "centroid" or tuple of int
        Canonical anchors (as :attr:`core.ARAPInterpolator.anchor` gives them).
    label : str
    """

    document: Document
    before: object
    after: object
    label: str

    def do(self) -> None:
        self.document.set_anchor(self.after)

    def undo(self) -> None:
        self.document.set_anchor(self.before)


def edit_sequence(document: Document, label: str, make: Callable[[Sequence], Sequence]) -> EditSequence:
    """The command replacing the animation by ``make(document.seq)``.

    Raises
    ------
    core.ShapeInterpError
        What ``make`` raises for an edit the sequence refuses (nothing changes).
    """
    before = document.seq
    return EditSequence(document, before, make(before), label)


def set_anchor(document: Document, anchor, label: str) -> SetAnchor | None:
    """The command pinning ``anchor``, or None when it is the anchor already.

    Raises
    ------
    core.AnchorError
        An anchor the core refuses (nothing changes).
    """
    before = document.anchor
    after, _ = resolve_anchor(anchor, document.seq.arap.labels)  # the core's check and canonical form
    return None if after == before else SetAnchor(document, before, after, label)

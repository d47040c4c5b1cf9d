"""Undo and redo of the user's changes, as a plain value history."""

from __future__ import annotations

from collections import deque

__all__ = ["History"]


class History:
    """Undo and redo of a value that the user changes step by step (the anchor).

    Parameters
    ----------
    limit : int
        Number of undo steps kept.
    """

    def __init__(self, limit=100):
        self._undo = deque(maxlen=limit)
        self._redo = []

    def record(self, previous):
        """Remember the value that a change replaces; clears the redo list."""
        self._undo.append(previous)
        self._redo.clear()

    def undo(self, current):
        """The value to go back to, or None; ``current`` becomes redoable."""
        if not self._undo:
            return None
        self._redo.append(current)
        return self._undo.pop()

    def redo(self, current):
        """The value to go forward to, or None; ``current`` becomes undoable."""
        if not self._redo:
            return None
        self._undo.append(current)
        return self._redo.pop()

    def clear(self):
        """Forget all history (e.g. a new mesh)."""
        self._undo.clear()
        self._redo.clear()

    def peek_undo(self):
        """The value an undo would go back to, or None."""
        return self._undo[-1] if self._undo else None

    def peek_redo(self):
        """The value a redo would go forward to, or None."""
        return self._redo[-1] if self._redo else None

    @property
    def can_undo(self):
        """bool : an undo step exists."""
        return bool(self._undo)

    @property
    def can_redo(self):
        """bool : a redo step exists."""
        return bool(self._redo)

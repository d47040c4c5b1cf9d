"""Undo and redo as a stack of commands (in the manner of Qt's QUndoStack).

A command is an object with ``do()``, ``undo()`` and a ``label``; doing
it again after an undo is ``do()`` once more. :class:`History` applies
commands, keeps the undo and redo stacks, and knows which state the
document is in: every state reached by a new command gets a new number
(:attr:`History.state`), undo and redo return to the numbers they left, so
"unsaved changes" is ``state != saved state`` whatever path led there,
and caches keyed on the state stay valid across undo and redo.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Protocol

__all__ = ["Command", "History", "HISTORY_LIMIT"]

#: Undo steps kept by default.
HISTORY_LIMIT = 100


class Command(Protocol):
    """One user edit: ``do`` applies it, ``undo`` takes it back exactly."""

    @property
    def label(self) -> str:
        """What the edit does, in a few words ("move key 2 to 1.5 s")."""

    def do(self) -> None:
        """Apply the edit (again, after an undo)."""

    def undo(self) -> None:
        """Restore the state from before :meth:`do`."""


@dataclass
class _Step:
    command: Command
    before: int  # History.state before the command
    after: int  # and after it


class History:
    """Commands done and undone, with a state number for "modified" and caches.

    Parameters
    ----------
    limit : int
        Undo steps kept; the oldest are forgotten beyond it.

    Attributes
    ----------
    state : int
        The number of the state the commands have led to (0 at the start).
    """

    def __init__(self, limit: int = HISTORY_LIMIT):
        self._undo: deque[_Step] = deque(maxlen=limit)
        self._redo: list[_Step] = []
        self._next = 1
        self.state = 0
        self._saved: int | None = 0

    def push(self, command: Command, done: bool = False) -> None:
        """Apply ``command`` (unless ``done``) and make it undoable; the redo stack is cleared.

        Parameters
        ----------
        command : Command
        done : bool
            The command's effect is in place already (e.g. a drag applied as
            it happened); only record it.
        """
        if not done:
            command.do()
        step = _Step(command, self.state, self._next)
        self._next += 1
        self._undo.append(step)
        self._redo.clear()
        self.state = step.after

    def undo(self) -> Command | None:
        """Take back the last command; returns it, or None with nothing to undo."""
        if not self._undo:
            return None
        step = self._undo.pop()
        step.command.undo()
        self._redo.append(step)
        self.state = step.before
        return step.command

    def redo(self) -> Command | None:
        """Apply the last undone command again; returns it, or None with nothing to redo."""
        if not self._redo:
            return None
        step = self._redo.pop()
        step.command.do()
        self._undo.append(step)
        self.state = step.after
        return step.command

    def clear(self) -> None:
        """Forget every step (a new document); the current state counts as saved."""
        self._undo.clear()
        self._redo.clear()
        self.state = self._next
        self._next += 1
        self._saved = self.state

    def mark_saved(self) -> None:
        """The current state is the one on disk."""
        self._saved = self.state

    def mark_unsaved(self) -> None:
        """No state is on disk (a document made in the app, never saved)."""
        self._saved = None

    @property
    def modified(self) -> bool:
        """bool : the current state is not the one last saved."""
        return self.state != self._saved

    @property
    def can_undo(self) -> bool:
        """bool : an undo step exists."""
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        """bool : a redo step exists."""
        return bool(self._redo)

    def peek_undo(self) -> Command | None:
        """The command an undo would take back, or None."""
        return self._undo[-1].command if self._undo else None

    def peek_redo(self) -> Command | None:
        """The command a redo would apply again, or None."""
        return self._redo[-1].command if self._redo else None

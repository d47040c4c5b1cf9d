"""The user's work is never lost: a question before unsaved changes go, autosave, recovery.

A mixin of :class:`app.state.AppState`.

- Quitting, or opening files that replace the document, while it has
  unsaved changes asks first (:attr:`AppState.prompt`): Save, Discard or
  Cancel (:meth:`AppState.answer_prompt`, keys S / Enter, D, Esc). Save
  without a scene file asks for one, and goes on once saved. A pose edited
  in Pose mode and not keyed is unsaved work too: the question says so, and
  Save keys it at its time first (as Set key does), then saves.
- :meth:`AppState.poll_autosave`, every frame, hands the document to the
  :class:`app.autosave.Autosaver` (at most every 10 s while it has changes).
- :meth:`AppState.offer_recovery` shows what a crashed or killed app left
  (:func:`app.autosave.find_recoverable`); :meth:`AppState.recover` opens
  it as a document with unsaved changes, :meth:`AppState.discard_recovery`
  deletes it.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..core.options import check_choice

__all__ = ["SafetyActions", "Prompt", "PROMPT_ANSWERS", "NEW_DOCUMENT_KINDS"]

#: The answers to :attr:`AppState.prompt`.
PROMPT_ANSWERS = ("save", "discard", "cancel")
#: File dialogs whose file replaces the document (and so asks first while it has unsaved changes).
NEW_DOCUMENT_KINDS = ("mesh", "scene", "image")

LOG = logging.getLogger(__name__)


@dataclass(frozen=True)
class Prompt:
    """A question before unsaved changes would be lost.

    Attributes
    ----------
    action : str
        What was asked for, in words ("quit", "open a scene").
    run : callable
        Does it, once the changes are saved or discarded.
    """

    action: str
    run: Callable[[], object]
    pose_at: float | None = None  # the scene time of a pose edited in Pose mode and not keyed (Save keys it)

    def text(self, document_name: str) -> str:
        """str : the question, e.g. ``"Save the changes to wave.json before you quit?"``."""
        if self.pose_at is None:
            return f"Save the changes to {document_name} before you {self.action}?"
        return (f"The pose edited at {self.pose_at:.3f} s is not keyed. Key it and save the changes to "
                f"{document_name} before you {self.action}?")


class SafetyActions:
    """Questions, autosave and recovery (mixed into :class:`app.state.AppState`)."""

    # ------------------------------------------------------------------ questions

    def document_name(self):
        """str : the scene file's name, or ``"the animation"`` before it has one."""
        path = self.document.path
        return Path(path).name if path else "the animation"

    def _guarded(self, action, run):
        """Run ``run`` now, or (with unsaved changes, a pose not keyed among them) ask first; returns what it
        returns, or False when asking."""
        self.sync_pose()  # a pose left behind by a change of t is dropped (with its notice) before asking
        if not self.modified:
            return run()
        self.prompt = Prompt(action, run, self.time if self.pose_unkeyed() else None)
        self._after_save = None
        LOG.info("asked: save before %s?", action)
        self._changed()
        return False

    def answer_prompt(self, answer):
        """Save, Discard or Cancel: the answer to :attr:`prompt`.

        Parameters
        ----------
        answer : {"save", "discard", "cancel"}

        Returns
        -------
        bool
            True if the asked-for action went ahead.
        """
        check_choice("answer", answer, PROMPT_ANSWERS)
        prompt, self.prompt = self.prompt, None
        self._changed()
        if prompt is None or answer == "cancel":
            LOG.info("%s cancelled", "nothing" if prompt is None else prompt.action)
            return False
        if answer == "discard":
            LOG.info("changes discarded to %s", prompt.action)
            prompt.run()
            return True
        if prompt.pose_at is not None and self.pose_unkeyed() and not self.set_key_from_pose():
            return False  # the pose could not be keyed (the status line says why): nothing goes
        if self.document.path is None:  # no scene file yet: Save as..., then go on
            self._after_save = prompt.run
            self.request_open("save_scene")
            return False
        if not self.save_scene():
            return False  # the status line says why; the changes stay
        prompt.run()
        return True

    def saved(self):
        """After a save: run the action a Save answer was waiting for, if any."""
        run, self._after_save = self._after_save, None
        if run is not None:
            run()

    def save_dialog_cancelled(self):
        """The Save as dialog was closed without a name: the action waiting for the save is cancelled."""
        if self._after_save is not None:
            self._after_save = None
            LOG.info("save cancelled: nothing done")
            self._changed()

    def quit(self):
        """Q: close the window (asking first with unsaved changes)."""
        return self._guarded("quit", self._quit_now)

    def _quit_now(self):
        self.quit_requested = True
        LOG.info("quit")
        return True

    def request_open(self, kind):
        """Ctrl+O / Ctrl+P / ...: ask the view for a file dialog (asking first when its file replaces the document).

        Parameters
        ----------
        kind : str
            One of :data:`app.state_view.OPEN_KINDS`.
        """
        replaces = kind in NEW_DOCUMENT_KINDS or (kind == "pose" and self.seq_is_two_pose())
        words = {"mesh": "open a mesh", "scene": "open a scene", "image": "mesh an image", "pose": "open a pose"}
        if replaces:
            return self._guarded(words[kind], lambda: self._open_dialog(kind))
        return self._open_dialog(kind)

    def open_recent(self, index):
        """Load the ``index``-th entry of :attr:`recent` (File > Open recent), asking first with unsaved changes.

        Returns
        -------
        bool
            As :meth:`load_files` (False also while asking).
        """
        first, pose = self.recent.entries[int(index)]
        return self._guarded(f"open {Path(first).name}",
                             lambda: self.open_scene(first) if not pose else self.load_files(first, pose))

    # ------------------------------------------------------------------ autosave and recovery

    def poll_autosave(self):
        """Every frame: autosave the document if due (:class:`app.autosave.Autosaver`); True if it wrote."""
        saver = self.autosaver
        if saver is None:
            return False
        had_error = saver.error
        wrote = saver.poll(self.document)
        if saver.error is not None and saver.error != had_error:
            self._notice_text(f"autosave failed: {saver.error}")
        return wrote

    def offer_recovery(self, recovery):
        """Show what an app that did not quit cleanly left (:class:`app.autosave.Recovery`), to recover or discard."""
        self.recovery = recovery
        LOG.info("recovery offered: %s", recovery.describe())
        self._changed()

    def recover(self):
        """Open the offered autosave as the document, with its changes unsaved; returns True if opened (in the
        app: its loading started, :meth:`app.state_files.FileActions.open_scene`)."""
        recovery, self.recovery = self.recovery, None
        if recovery is None:
            return False
        picture = recovery.restore_picture()
        if not self.open_scene(recovery.scene, remember=False, then=lambda: self._recovered(recovery, picture)):
            self._changed()
            return False
        return True

    def _recovered(self, recovery, picture):
        """The autosave is shown: it is the user's unsaved work, not a file opened."""
        doc = self.document
        doc.replace_sequence(doc.seq.forget_sources(recovery.folder))  # not an edit: the autosave's poses, kept
        doc.mesh_path, doc.source_path = recovery.mesh_path, recovery.source_path
        doc.retarget(recovery.saved_path)
        doc.history.mark_unsaved()
        recovery.discard()  # this app's own autosave takes over
        if self.recent is not None and recovery.saved_path:
            self.recent.add(recovery.saved_path, "")
        self.status_message = f"recovered {recovery.describe()}" + (f"; {picture}" if picture else "")
        LOG.info("%s", self.status_message)
        self._changed()

    def discard_recovery(self):
        """Delete the offered autosave."""
        recovery, self.recovery = self.recovery, None
        if recovery is not None:
            recovery.discard()
            LOG.info("recovery discarded")
        self._changed()

    def close(self):
        """The window closes cleanly: this app's autosave is removed."""
        if self.autosaver is not None:
            self.autosaver.discard()

"""The app's edits of the keys, Pose mode, and undo and redo.

A mixin of :class:`app.state.AppState`. Every edit of the keys is one
command on the document (:meth:`AppState._edit`), so undo and redo cover
them all; Pose mode's handle edits are steps of the pose editor's own
history until a key is set from the pose.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from ..core import ShapeInterpError
from .commands import EditSequence, SetAnchor
from .loading import load_pose_for
from .posing import PoseEditor
from .atomic import OutputError

__all__ = ["KeyActions"]

LOG = logging.getLogger(__name__)


class KeyActions:
    """Keys, Pose mode, undo (mixed into :class:`app.state.AppState`)."""

    # ------------------------------------------------------------------ pose mode

    def toggle_pose_mode(self):
        """P: pose the current shape by dragging handles, or go back to playback."""
        if self.posing is None:
            self.enter_pose_mode()
        else:
            self.leave_pose_mode()

    def enter_pose_mode(self):
        """Edit from the current frame (paused): handles pin vertices; dragging them poses the mesh."""
        self.playback.playing = False
        k = self.seq.key_at(self.time)  # on a key posed before: its handles again
        handles = self.seq.keys[k].handles if k is not None else ()
        start = self.frame().X
        try:
            self.posing = PoseEditor(self.mesh, start=start, handles=handles)
        except ShapeInterpError as exc:  # handles the solver does not take (from a scene file): start without
            self.posing = PoseEditor(self.mesh, start=start)
            self._notice_text(f"key {k + 1}'s handles are not used: {exc}")
        self.pose_sessions += 1
        LOG.info("pose mode at t=%.3f", self.time)
        self._changed()

    def leave_pose_mode(self):
        """Back to playback (keys set in Pose mode stay)."""
        if self.posing is not None:
            self.posing = None
            LOG.info("pose mode off")
            self._changed()

    def pose_changed(self):
        """The pose editor changed the pose or its handles: redraw."""
        if self.posing is not None and self.posing.message:
            self._notice_text(self.posing.message)
            self.posing.message = ""
        self._changed()

    def set_key_from_pose(self):
        """Set key: the pose being edited becomes the key at the current time (replacing one there)."""
        if self.posing is None:
            return self._notice_text("Set key works in Pose mode (P)") or False
        pose, time, handles = self.posing.pose.copy(), self.time, self.posing.handles
        k = self.seq.key_at(time)
        if k is not None:
            done = self._edit(f"pose key {k + 1}", lambda seq: seq.with_pose(k, pose, handles=handles))
        else:
            done = self._edit(f"add key at {time:.3f} s", lambda seq: seq.with_key(time, pose, handles=handles))
        if not done:
            return False
        self.selected_key = self.seq.key_at(time)
        self.status_message = f"key {self.selected_key + 1} set at {time:.3f} s"
        LOG.info("%s", self.status_message)
        return True

    def save_pose(self, path):
        """Save the pose being edited as a keyframe file (.txt) or an OBJ (atomic)."""
        if self.posing is None:
            return self._notice_text("Save pose works in Pose mode (P)") or False
        try:
            self.posing.save(path)
        except (ShapeInterpError, OSError, OutputError) as exc:
            return self._notice(exc)
        self.status_message = f"saved pose {Path(path).name}"
        LOG.info("%s", self.status_message)
        self._changed()
        return True

    def delete_handle(self):
        """Delete: remove the last handle added (Pose mode)."""
        if self.posing is None or not self.posing.handles:
            return False
        done = self.posing.remove_handle(len(self.posing.handles) - 1)
        self.pose_changed()
        return done

    # ------------------------------------------------------------------ time and keys

    def set_time(self, time):
        """Go to a scene time (clipped to the first and last key); the plots' clicks and drags."""
        self.playback.set_t(self.seq.fraction_of(time))

    def select_key(self, k):
        """Select key ``k`` and go to its time."""
        k = int(np.clip(int(k), 0, len(self.seq.keys) - 1))
        self.selected_key = k
        self.playback.playing = False
        self.playback.set_t(self.seq.fraction_of(self.seq.keys[k].time))
        self._changed()

    def next_key(self, direction=1):
        """Page Down / Page Up: go to the next (previous) key after (before) the current time."""
        k = self.seq.neighbour_key(self.time, direction)
        if k is None:
            k = len(self.seq.keys) - 1 if direction > 0 else 0
        self.select_key(k)

    def set_key_time(self, time, k=None):
        """Move the selected key (or key ``k``) to ``time`` seconds, between its neighbours."""
        k = self.selected_key if k is None else k
        if self._edit(f"move key {k + 1} to {float(time):g} s", lambda seq: seq.with_key_time(k, time)):
            self.select_key(k)
            return True
        return False

    def set_key_easing(self, easing, k=None):
        """The easing of the segment that starts at the selected key (or key ``k``)."""
        k = self.selected_key if k is None else k
        return self._edit(f"easing of key {k + 1}", lambda seq: seq.with_easing(k, easing))

    def set_interpolation(self, interpolation):
        """``"piecewise"`` or ``"smooth"`` (C1 through the keys)."""
        return self._edit(f"{interpolation} interpolation", lambda seq: seq.with_interpolation(interpolation))

    def add_key_from_frame(self):
        """A new key at the current time, with the current frame's pose (of the current method)."""
        time, X = self.time, self.frame().X.copy()
        if self._edit(f"add key at {time:.3f} s", lambda seq: seq.with_key(time, X)):
            self.selected_key = self.seq.key_at(time)
            return True
        return False

    def add_key_from_file(self, pose_path, time=None):
        """A new key at the current time (or ``time``) with the pose read from a file."""
        time = self.time if time is None else float(time)
        try:
            loaded = load_pose_for(self.mesh, pose_path, self.mirror, interface="app")
        except (ShapeInterpError, OSError) as exc:
            return self._fail(exc)
        if self._edit(f"add key {Path(pose_path).name} at {time:.3f} s",
                      lambda seq: seq.with_key(time, loaded.pose.positions, str(pose_path), self.mirror)):
            self.selected_key = self.seq.key_at(time)
            self.warnings = tuple(dict.fromkeys((*self.warnings, *loaded.warnings)))
            return True
        return False

    def delete_key(self, k=None):
        """Delete the selected key (or key ``k``); two keys at least remain."""
        k = self.selected_key if k is None else k
        return self._edit(f"delete key {k + 1}", lambda seq: seq.without_key(k))

    # ------------------------------------------------------------------ undo and redo

    def undo(self):
        """U: undo the last handle change in Pose mode, else the document's last edit (keys, anchor)."""
        if self.posing is not None:
            done = self.posing.undo()
            self.pose_changed()
            return done
        return self._step(self.document.undo)

    def redo(self):
        """Shift+U: redo in Pose mode, else redo the document's last undone edit."""
        if self.posing is not None:
            done = self.posing.redo()
            self.pose_changed()
            return done
        return self._step(self.document.redo)

    def _step(self, step):
        time = self.time
        command = step()
        if command is None:
            return False
        if isinstance(command, EditSequence):
            self._sequence_changed(time)
        LOG.info("%s: %s", step.__name__, command.label)
        self._changed()
        return True

    def undo_hint(self):
        """str : what undo would do, or that there is nothing to undo (the button's tooltip)."""
        command = self.history.peek_undo()
        if command is None:
            return "nothing to undo"
        if isinstance(command, SetAnchor):
            return f"undo: back to {self._anchor_words(command.before)}"
        return f"undo: {command.label}"

    def redo_hint(self):
        """str : what redo would do, or that there is nothing to redo."""
        command = self.history.peek_redo()
        if command is None:
            return "nothing to redo"
        if isinstance(command, SetAnchor):
            return f"redo: {self._anchor_words(command.after)} again"
        return f"redo: {command.label}"

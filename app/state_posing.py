"""Pose mode in time: the pose at t, keyed pins, auto-key and Set key.

A mixin of :class:`app.state.AppState`. In Pose mode the
:class:`app.posing.PoseEditor` (``state.posing``) edits from the frame the
animation shows at the current time, and follows it: whenever t (or the
method, the anchor, the keys) changes, :meth:`PoseActions.sync_pose` starts
it again from the frame at the new t, with its pins where their vertices are
in that frame. The pins a pose is edited with are

- at a key posed with handles: that key's handles (each key holds its
  handle vertex sets; their positions follow from the key's pose);
- elsewhere the pins being used (carried across time), or, with none, those
  of the nearest key that has some.

A pose is keyed by Set key (Shift+K), or, with auto-key on (K), by every pin
drag as it ends: a key added at t, or the key at t re-posed, one document
command (one undo step) per drag. With auto-key off a pose edited at t is
shown until t changes (or Pose mode ends), then dropped, with a notice (as
Spine and Blender do). Keying a pose starts the pose editor's own undo
steps afresh: U then takes back the key itself (the document's step).
"""

from __future__ import annotations

import logging
from pathlib import Path

from ..core import ShapeInterpError
from .atomic import OutputError
from .posing import PoseEditor

__all__ = ["PoseActions"]

LOG = logging.getLogger(__name__)


class PoseActions:
    """Pose mode, following the time, with keyed pins (mixed into :class:`app.state.AppState`)."""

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
        self.posing = PoseEditor(self.mesh)
        self._pose_base, self._pose_clean = None, None
        self.keys_focused = False
        self.pose_sessions += 1
        self.sync_pose()
        LOG.info("pose mode at t=%.3f", self.time)
        self._changed()

    def leave_pose_mode(self):
        """Back to playback (keys set in Pose mode stay; a pose not keyed is dropped, with a notice)."""
        if self.posing is not None:
            if self.pose_unkeyed():
                self._notice_text(f"the pose edited at {self.time:.3f} s was not keyed: dropped "
                                  "(Shift+K sets a key; auto-key, K, keys every drag)")
            self.posing = None
            LOG.info("pose mode off")
            self._changed()

    def pose_changed(self):
        """The pose editor changed the pose or its handles: redraw."""
        if self.posing is not None and self.posing.message:
            self._notice_text(self.posing.message)
            self.posing.message = ""
        self._changed()

    def pose_unkeyed(self):
        """bool : Pose mode shows a pose edited since it was keyed or started from the frame at t."""
        return self.posing is not None and self.posing.snapshot.pose is not self._pose_clean

    def _pose_key(self):
        """What the pose being edited starts from: the document's revision, method, scene time and anchor."""
        return (self.document.revision, self.mode, round(self.time, 9), self.anchor)

    def _pose_handles(self, time, carried):
        """The pins to pose with at ``time``: the key's there, else ``carried``, else the nearest key's."""
        seq = self.seq
        k = seq.key_at(time)
        if k is not None and seq.keys[k].handles:
            return seq.keys[k].handles
        if carried:
            return carried
        posed = [key for key in seq.keys if key.handles]
        return min(posed, key=lambda key: abs(key.time - time)).handles if posed else ()

    def sync_pose(self):
        """Pose mode follows the time: once t, the method, the anchor or the keys changed, edit from the frame at t.

        A pose edited and not keyed stays while only the keys change (e.g. one
        retimed in the key strip) and is dropped, with a notice, when t, the
        method or the anchor change. Called by :meth:`frame` and before a
        press on the canvas, so what is shown and what is grabbed agree.
        """
        editor = self.posing
        if editor is None:
            return
        base = self._pose_key()
        if base == self._pose_base:
            return
        old, self._pose_base = self._pose_base, base
        unkeyed = self.pose_unkeyed()
        moved = old is None or old[1:] != base[1:]
        if unkeyed and not moved:
            return
        if unkeyed and old is not None:
            self._notice_text(f"the pose edited at {old[2]:.3f} s was not keyed: dropped "
                              "(Shift+K sets a key; auto-key, K, keys every drag)")
        X = self.frame_at(self.mode, self.playback.t).X
        handles = self._pose_handles(self.time, editor.handles)
        try:
            editor.rebase(X, handles)
        except ShapeInterpError as exc:  # handles the solver does not take (from a scene file): start without
            editor.rebase(X, ())
            k = self.seq.key_at(self.time)
            whose = f"key {k + 1}'s handles" if k is not None else f"the handles at {self.time:.3f} s"
            self._notice_text(f"{whose} are not used: {exc}")
        self._pose_clean = editor.snapshot.pose
        self._changed()

    # ------------------------------------------------------------------ keying

    def toggle_auto_key(self):
        """K: auto-key on or off (on: each pin drag in Pose mode keys the pose at t)."""
        self.auto_key = not self.auto_key
        self.status_message = ("auto-key on: each pin drag keys the pose at t" if self.auto_key else
                               "auto-key off: Shift+K sets the pose as a key")
        LOG.info("%s", self.status_message)
        self._changed()

    def pose_dragged(self):
        """A pin's drag ended (:class:`app.gestures.PinDrag`): with auto-key on, the pose becomes the key at t."""
        if self.auto_key and self.pose_unkeyed():
            self._key_pose("auto-key: ")
        self.pose_changed()

    def set_key_from_pose(self):
        """Set key (Shift+K): the pose being edited becomes the key at the current time (replacing one there)."""
        if self.posing is None:
            return self._notice_text("Set key works in Pose mode (P)") or False
        return self._key_pose("")

    def _key_pose(self, prefix):
        """The pose edited, with its handles, as the key at t: one document command labelled ``prefix`` + what."""
        editor = self.posing
        pose, time, handles = editor.pose, self.time, editor.handles
        k = self.seq.key_at(time)
        if k is not None:
            done = self._edit(f"{prefix}pose key {k + 1}", lambda seq: seq.with_pose(k, pose, handles=handles))
        else:
            done = self._edit(f"{prefix}add key at {time:.3f} s", lambda seq: seq.with_key(time, pose, handles=handles))
        if not done:
            return False
        editor.forget_history()  # the key is the document's step now: U takes it back
        self._pose_base, self._pose_clean = self._pose_key(), editor.snapshot.pose
        self.select_key(self.seq.key_at(time))
        self.status_message = f"key {self.selected_key + 1} set at {time:.3f} s"
        LOG.info("%s", self.status_message)
        return True

    # ------------------------------------------------------------------ handles and output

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
        """Remove the last handle added (Pose mode)."""
        if self.posing is None or not self.posing.handles:
            return False
        done = self.posing.remove_handle(len(self.posing.handles) - 1)
        self.pose_changed()
        return done

    def focus_canvas(self):
        """A press on the canvas: Delete acts on Pose mode's handles again, not the keys selected in the strip."""
        self.keys_focused = False

"""The app's edits of the keys (one or a selection of several), and undo and redo.

A mixin of :class:`app.state.AppState`. Every edit of the keys is one
command on the document (:meth:`AppState._edit`), so undo and redo cover
them all: a key or a selection moved, copied, deleted, re-eased (the key
strip, :class:`app.gestures.KeyStripGestures`), added or re-posed. Pose
mode's handle edits are steps of the pose editor's own history until the
pose is keyed (:mod:`app.state_posing`); undo in Pose mode takes those back
first, then the document's edits.

The key strip's selection is ``selected_keys``: keys chosen in the strip
(a click, Shift-click, Page Up / Page Down), none in a document just
opened. It follows its keys by identity (:attr:`app.sequence.AppKey.identity`)
across edits, undo and redo: a key moved stays selected, a key an undo
takes away leaves the selection (and comes back to it with the redo), and
the selection never points at another key. The Keys panel shows one key,
``selected_key`` (one of the selection when there is one). Delete deletes
the selected keys only (with none selected it says so and does nothing),
except in Pose mode after a press on the canvas (or on entering Pose mode),
when it removes the last handle: a click in the key strip gives Delete to
the keys again (``keys_focused``).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from ..core import ShapeInterpError
from .commands import EditSequence, SetAnchor
from .loading import load_pose_for

__all__ = ["KeyActions"]

LOG = logging.getLogger(__name__)


class KeyActions:
    """Keys, Pose mode, undo (mixed into :class:`app.state.AppState`)."""

    # ------------------------------------------------------------------ the selection

    @property
    def selected_keys(self):
        """frozenset of int : the keys selected in the key strip (maybe none), found by identity."""
        chosen = self._selection
        return frozenset(k for k, key in enumerate(self.seq.keys) if key.identity in chosen)

    @selected_keys.setter
    def selected_keys(self, ks):
        keys = self.seq.keys
        self._selection = frozenset(keys[int(k)].identity for k in ks)

    @property
    def selected_key(self):
        """int : the key the Keys panel shows (a neighbour once it is gone)."""
        for k, key in enumerate(self.seq.keys):
            if key.identity is self._current:
                self._current_at = k
                return k
        return min(self._current_at, len(self.seq.keys) - 1)

    @selected_key.setter
    def selected_key(self, k):
        self._current_at = int(k)
        self._current = self.seq.keys[self._current_at].identity

    # ------------------------------------------------------------------ a drag under way

    def begin_gesture(self, cancel):
        """A mouse gesture started (a key strip drag); ``cancel()`` drops it (:meth:`cancel_gesture`)."""
        self._gesture_cancel = cancel

    def end_gesture(self, cancel):
        """The gesture ``cancel`` belongs to ended (released)."""
        if self._gesture_cancel == cancel:
            self._gesture_cancel = None

    def cancel_gesture(self):
        """Esc during a drag (or a new document): drop it, changing nothing; True if one was under way."""
        cancel, self._gesture_cancel = self._gesture_cancel, None
        if cancel is None:
            return False
        cancel()
        LOG.info("drag cancelled")
        self._changed()
        return True

    # ------------------------------------------------------------------ time and keys

    def set_time(self, time):
        """Go to a scene time (clipped to the first and last key); the plots' clicks and drags."""
        self.playback.set_t(self.seq.fraction_of(time))

    def select_key(self, k):
        """Select key ``k`` (alone) and go to its time."""
        k = int(np.clip(int(k), 0, len(self.seq.keys) - 1))
        self.selected_key, self.selected_keys = k, frozenset({k})
        self.playback.playing = False
        self.playback.set_t(self.seq.fraction_of(self.seq.keys[k].time))
        self._changed()

    def select_keys(self, ks, primary=None):
        """The key strip's selection: keys ``ks`` (the time stays); ``primary`` (default the first) in the Keys panel."""
        n = len(self.seq.keys)
        ks = frozenset(int(k) for k in ks if 0 <= int(k) < n)
        if not ks:
            return
        self.selected_keys = ks
        self.selected_key = int(primary) if primary is not None and int(primary) in ks else min(ks)
        self.keys_focused = True
        self._changed()

    def _keys(self, ks):
        """Sorted key indices: ``ks``, or the selection (empty: a notice says to select keys first)."""
        ks = sorted(self.selected_keys if ks is None else {int(k) for k in ks})
        if not ks:
            self._notice_text("no key selected: click a key's marker in the strip above the timeline first")
        return ks

    @staticmethod
    def _which(ks):
        return f"key {ks[0] + 1}" if len(ks) == 1 else f"{len(ks)} keys"

    def move_keys(self, delta, ks=None):
        """Move the selected keys (or keys ``ks``) by ``delta`` seconds, each kept between the keys not moved."""
        ks = self._keys(ks)
        if not ks:
            return False
        if self._edit(f"move {self._which(ks)} by {float(delta):g} s", lambda seq: seq.with_keys_moved(ks, delta)):
            self.select_keys(ks, self.selected_key)
            return True
        return False

    def copy_keys(self, delta, ks=None):
        """Copies of the selected keys (or keys ``ks``), ``delta`` seconds later; the copies become the selection."""
        ks = self._keys(ks)
        if not ks:
            return False
        times = [self.seq.keys[k].time + float(delta) for k in ks]
        label = (f"copy key {ks[0] + 1} to {times[0]:g} s" if len(ks) == 1 else
                 f"copy {len(ks)} keys by {float(delta):g} s")
        if self._edit(label, lambda seq: seq.with_keys_copied(ks, delta)):
            copies = [self.seq.key_at(t) for t in times]
            self.select_keys(copies, copies[0])
            return True
        return False

    def delete_keys(self, ks=None):
        """Delete the selected keys (or keys ``ks``); two keys at least remain."""
        ks = self._keys(ks)
        if not ks:
            return False
        return self._edit(f"delete {self._which(ks)}", lambda seq: seq.without_keys(ks))  # nothing selected after

    def set_keys_easing(self, easing, ks=None):
        """The easing of the segments that start at the selected keys (or keys ``ks``): one edit."""
        ks = self._keys(ks)
        if not ks:
            return False
        name = easing if isinstance(easing, str) else "bezier"
        return self._edit(f"easing {name} on {self._which(ks)}", lambda seq: seq.with_easings(ks, easing))

    def delete_selected(self):
        """Delete: the keys selected in the strip, or in Pose mode after a press on the canvas the last handle."""
        if self.posing is not None and not self.keys_focused:
            return self.delete_handle()
        return self.delete_keys()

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
        """U: undo Pose mode's last handle change not keyed yet, else the document's last edit (keys, anchor)."""
        if self.posing is not None and self.posing.can_undo:
            done = self.posing.undo()
            self.pose_changed()
            return done
        return self._step(self.document.undo)

    def redo(self):
        """Shift+U: redo Pose mode's last undone handle change, else the document's last undone edit."""
        if self.posing is not None and self.posing.can_redo:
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
        self.sync_pose()  # Pose mode shows the frame at t as it is now (its own redo steps then go)
        LOG.info("%s: %s", step.__name__, command.label)
        self._changed()
        return True

    def undo_hint(self):
        """str : what undo would do, or that there is nothing to undo (the button's tooltip)."""
        if self.posing is not None and self.posing.can_undo:  # Pose mode's own step first, as U takes it
            return f"undo: {self.posing.history.peek_undo().label}"
        command = self.history.peek_undo()
        if command is None:
            return "nothing to undo"
        if isinstance(command, SetAnchor):
            return f"undo: back to {self._anchor_words(command.before)}"
        return f"undo: {command.label}"

    def redo_hint(self):
        """str : what redo would do, or that there is nothing to redo."""
        if self.posing is not None and self.posing.can_redo:
            return f"redo: {self.posing.history.peek_redo().label}"
        command = self.history.peek_redo()
        if command is None:
            return "nothing to redo"
        if isinstance(command, SetAnchor):
            return f"redo: {self._anchor_words(command.after)} again"
        return f"redo: {command.label}"

"""The app's keyboard: which key does what, and one action per press.

Keys arrive as names (``"z"``, ``"space"``, ``"shift+u"``, ``"ctrl+o"``)
from the view. :class:`Keyboard` turns the press events, which repeat while
a key is held, into one action per press, ignores keys while a text field
is being edited, and calls the action on its target (the app state or its
playback). No GUI toolkit here.
"""

from __future__ import annotations

import logging

LOG = logging.getLogger(__name__)

__all__ = ["SHORTCUTS", "KEY_ACTIONS", "MENUS", "shortcut_for", "REPEATING", "HOLD_DELAY_S", "HOLD_RATE_HZ", "KeyLatch", "Keyboard"]

#: Every keyboard and mouse shortcut, as the help overlay lists it:
#: (key as shown, action, description). The action is the name of the
#: method the key calls ("" for mouse gestures handled by the view).
SHORTCUTS = (
    ("Z", "set_linear", "linear mode, reset t to 0"),
    ("X", "set_arap", "ARAP mode, reset t to 0"),
    ("R", "playback.reset_t", "reset t to 0"),
    ("Q", "quit", "quit"),
    ("Space", "playback.toggle_play", "play / pause"),
    ("Left / Right", "playback.step", "step one frame back / forward; hold to scrub"),
    ("Home / End", "playback.go_start", "jump to t = 0 / t = 1 (the first / last key)"),
    ("Page Up / Page Down", "next_key", "previous / next key"),
    ("O", "display.toggle_onion", "onion skin: start and end outlines, nearby frames"),
    ("C", "display.toggle_color", "color: plain / distortion"),
    ("S", "display.toggle_side_by_side", "linear and ARAP side by side"),
    ("T", "show_texture", "draw the mesh's texture image (a mesh made from a drawing)"),
    ("W", "display.toggle_wireframe", "wireframe on / off"),
    ("M", "display.next_measure", "next distortion measure"),
    ("L", "playback.next_loop_mode", "playback: once / loop / ping-pong"),
    ("[ / ]", "playback.slower", "playback slower / faster"),
    ("U / Shift+U", "undo", "undo / redo the last edit: keys, anchor (in Pose mode: handle change)"),
    ("P", "toggle_pose_mode", "Pose mode: click to pin handles, drag them to pose, Shift-drag a box or Ctrl-drag a lasso for a region"),
    ("K", "toggle_auto_key", "auto-key on / off: in Pose mode each pin drag keys the pose at t"),
    ("Shift+K", "set_key_from_pose", "Pose mode: set the pose as the key at this time"),
    ("Delete", "delete_selected", "delete the selected keys (in Pose mode after a canvas click: the last handle)"),
    ("F", "fit", "fit the mesh to the canvas"),
    ("I", "focus_inverted", "zoom to the next inverted triangle"),
    ("E", "open_export", "export an animation (GIF, MP4, PNG / OBJ frames, glTF)"),
    ("Ctrl+O", "request_open", "open a mesh, then its end pose"),
    ("Ctrl+P", "request_open", "open another end pose for this mesh"),
    ("Ctrl+S", "save_scene", "save the scene: keys, times, easings"),
    ("F1 or ?", "toggle_help", "show / hide this list"),
    ("Esc", "close_help", "cancel a strip drag; close the export dialog, this list or an error; else dismiss the warnings"),
    ("Left click", "", "pin the nearest vertex as anchor"),
    ("Key strip: click / Shift-click / right-click", "", "select a key / add it to the selection / its easing"),
    ("Key strip: drag / Ctrl-drag", "", "move the selected keys (snapped to frames) / copy them"),
    ("Wheel", "", "zoom about the cursor"),
    ("Drag off the pins, or right / middle drag", "", "pan"),
)

#: Key name -> (action, arguments); "shift+" / "ctrl+" prefixes for chords.
KEY_ACTIONS = {
    "z": ("set_linear", ()),
    "x": ("set_arap", ()),
    "r": ("playback.reset_t", ()),
    "q": ("quit", ()),
    "space": ("playback.toggle_play", ()),
    "left": ("playback.step", (-1,)),
    "right": ("playback.step", (1,)),
    "home": ("playback.go_start", ()),
    "pageup": ("next_key", (-1,)),
    "pagedown": ("next_key", (1,)),
    "end": ("playback.go_end", ()),
    "o": ("display.toggle_onion", ()),
    "c": ("display.toggle_color", ()),
    "s": ("display.toggle_side_by_side", ()),
    "t": ("show_texture", ()),
    "w": ("display.toggle_wireframe", ()),
    "m": ("display.next_measure", ()),
    "l": ("playback.next_loop_mode", ()),
    "[": ("playback.slower", ()),
    "]": ("playback.faster", ()),
    "u": ("undo", ()),
    "shift+u": ("redo", ()),
    "p": ("toggle_pose_mode", ()),
    "k": ("toggle_auto_key", ()),
    "shift+k": ("set_key_from_pose", ()),
    "delete": ("delete_selected", ()),
    "f": ("fit", ()),
    "i": ("focus_inverted", ()),
    "e": ("open_export", ()),
    "ctrl+o": ("request_open", ("mesh",)),
    "ctrl+p": ("request_open", ("pose",)),
    "ctrl+s": ("save_scene", ()),
    "f1": ("toggle_help", ()),
    "shift+/": ("toggle_help", ()),
    "escape": ("close_help", ()),
}

#: Keys answering "save the changes first?" (:attr:`AppState.prompt`); no other key acts while it is open.
PROMPT_KEYS = {
    "s": ("answer_prompt", ("save",)), "return": ("answer_prompt", ("save",)),
    "d": ("answer_prompt", ("discard",)),
    "escape": ("answer_prompt", ("cancel",)), "c": ("answer_prompt", ("cancel",)),
}
#: Keys answering the offer to recover an autosave (:attr:`AppState.recovery`).
RECOVERY_KEYS = {
    "r": ("recover", ()), "return": ("recover", ()),
    "d": ("discard_recovery", ()), "escape": ("discard_recovery", ()),
}

#: The menu bar: (menu, entries), each entry (label, action, arguments) or
#: "recent" (File's submenu of recent files) or "-" (a separator). Every
#: key's action is in a menu too (tests/test_state.py checks it), so nothing
#: needs a key; the shortcut shown beside an entry is :func:`shortcut_for`.
MENUS = (
    ("File", (
        ("Open mesh and pose...", "request_open", ("mesh",)),
        ("Open pose...", "request_open", ("pose",)),
        ("Open scene...", "request_open", ("scene",)),
        ("New mesh from image...", "request_open", ("image",)),
        "recent",
        ("Save scene", "save_scene", ()),
        ("Save scene as...", "request_open", ("save_scene",)),
        ("Export...", "open_export", ()),
        "-",
        ("Quit", "quit", ()),
    )),
    ("Method", (
        ("Linear", "set_linear", ()),
        ("ARAP", "set_arap", ()),
    )),
    ("Playback", (
        ("Play / pause", "playback.toggle_play", ()),
        ("Step back", "playback.step", (-1,)),
        ("Step forward", "playback.step", (1,)),
        ("Go to t = 0", "playback.go_start", ()),
        ("Go to t = 1", "playback.go_end", ()),
        ("Reset t", "playback.reset_t", ()),
        ("Next loop mode", "playback.next_loop_mode", ()),
        ("Slower", "playback.slower", ()),
        ("Faster", "playback.faster", ()),
    )),
    ("View", (
        ("Onion skin", "display.toggle_onion", ()),
        ("Linear and ARAP side by side", "display.toggle_side_by_side", ()),
        ("Plain / distortion colors", "display.toggle_color", ()),
        ("Texture", "show_texture", ()),
        ("Wireframe", "display.toggle_wireframe", ()),
        ("Next measure", "display.next_measure", ()),
        ("Fit to canvas", "fit", ()),
        ("Next inverted triangle", "focus_inverted", ()),
        ("Dismiss warnings", "dismiss_warnings", ()),
    )),
    ("Keys", (
        ("Previous key", "next_key", (-1,)),
        ("Next key", "next_key", (1,)),
        ("Add key from pose file...", "request_open", ("key_pose",)),
        ("Add key from this frame", "add_key_from_frame", ()),
        ("Delete selected keys", "delete_keys", ()),
    )),
    ("Pose", (
        ("Pose mode", "toggle_pose_mode", ()),
        ("Auto-key", "toggle_auto_key", ()),
        ("Set key from the pose", "set_key_from_pose", ()),
        ("Remove the last handle", "delete_handle", ()),
        ("Delete (the keys selected in the strip, or the last handle)", "delete_selected", ()),
        ("Save pose...", "request_open", ("save_pose",)),
    )),
    ("Anchor", (
        ("Undo", "undo", ()),
        ("Redo", "redo", ()),
        ("Pin the centroid", "set_anchor_centroid", ()),
    )),
    ("Help", (
        ("Keyboard shortcuts", "toggle_help", ()),
    )),
)
_KEY_WORDS = {"left": "Left", "right": "Right", "home": "Home", "end": "End", "space": "Space", "escape": "Esc",
              "pageup": "Page Up", "pagedown": "Page Down", "delete": "Delete",
              "shift+/": "?"}


def shortcut_for(action, args=()):
    """The key shown beside a menu entry, e.g. ``"Ctrl+O"``, ``"Left"`` or ``"Z"``; '' if none.

    Parameters
    ----------
    action : str
    args : tuple

    Returns
    -------
    str
    """
    for key, (name, arguments) in KEY_ACTIONS.items():
        if (name, tuple(arguments)) == (action, tuple(args)):
            if key in _KEY_WORDS:
                return _KEY_WORDS[key]
            parts = key.split("+")
            return "+".join(p.capitalize() if len(p) > 1 else p.upper() for p in parts)
    return ""


_MODIFIERS = ("shift+", "ctrl+")
#: Keys that act again while held: once on the press, then, after
#: :data:`HOLD_DELAY_S`, at a steady :data:`HOLD_RATE_HZ` (whatever the
#: system's key repeat). Every other key acts once per press.
REPEATING = frozenset({"left", "right"})
HOLD_DELAY_S = 0.35
HOLD_RATE_HZ = 15.0


class KeyLatch:
    """Turns key-press events (which repeat while a key is held) into one action.

    Examples
    --------
    >>> latch = KeyLatch()
    >>> latch.press("z"), latch.press("z"), latch.release("z"), latch.press("z")
    (True, False, None, True)
    """

    def __init__(self):
        self._held = set()

    def press(self, key):
        """Record a press; True only if the key was not already held.

        Parameters
        ----------
        key : str

        Returns
        -------
        bool
        """
        if key in self._held:
            return False
        self._held.add(key)
        return True

    def release(self, key):
        """Record a release of ``key``."""
        self._held.discard(key)

    @property
    def holding(self):
        """bool : a repeating key is held (it acts again at its steady rate)."""
        return bool(self._holding)

    def release_all(self):
        """Forget every held key (e.g. when the window loses focus)."""
        self._held.clear()

    @property
    def held(self):
        """frozenset of str : keys currently held."""
        return frozenset(self._held)


def resolve(target, action):
    """The bound method that an action name (``"quit"``, ``"playback.step"``) names on ``target``."""
    obj = target
    for part in action.split("."):
        obj = getattr(obj, part)
    return obj


class Keyboard:
    """Key presses to actions on a target object.

    Parameters
    ----------
    target : object
        What the actions of :data:`KEY_ACTIONS` are called on (the app state).
    """

    def __init__(self, target):
        self.target = target
        self.latch = KeyLatch()
        self._holding = {}  # repeating key -> [seconds held, repeats done]

    def key_down(self, key, typing=False):
        """A key-press event (repeats while held): act once per press.

        Parameters
        ----------
        key : str
            Key name, with a ``"shift+"`` prefix when Shift is held or
            ``"ctrl+"`` when Control is, e.g. ``"z"``, ``"space"``,
            ``"shift+u"``, ``"ctrl+o"``. Control chords act only as listed
            in :data:`KEY_ACTIONS`, never as the plain key.
        typing : bool
            A text field is being edited: the key is only recorded.

        Returns
        -------
        str or None
            The action performed.
        """
        if not self.latch.press(key) or typing:
            LOG.debug("key %s: %s", key, "typing" if typing else "held")
            return None
        question = self._question()
        if question is not None:  # a question is open: only its keys answer it (modifiers or not), nothing else acts
            action = question.get(key.rsplit("+", 1)[-1])
            return None if action is None else self._act(action)
        if key.rsplit("+", 1)[-1] == "escape" and getattr(self.target, "cancel_gesture", bool)():
            return "cancel_gesture"  # Esc during a drag (Ctrl held for a copy or not) cancels it, nothing else
        action = KEY_ACTIONS.get(key)
        if action is None and key.startswith("shift+"):
            action = KEY_ACTIONS.get(key.removeprefix("shift+"))
        if action is None:
            return None
        if key in REPEATING:
            self._holding[key] = [0.0, 0]
        return self._act(action)

    def _question(self):
        """The keys of the question the target shows (:data:`PROMPT_KEYS`, :data:`RECOVERY_KEYS`), or None."""
        if getattr(self.target, "prompt", None) is not None:
            return PROMPT_KEYS
        if getattr(self.target, "recovery", None) is not None:
            return RECOVERY_KEYS
        return None

    def _act(self, action):
        name, args = action
        resolve(self.target, name)(*args)
        return name

    def tick(self, dt):
        """Time passes: held repeating keys act at their steady rate.

        Parameters
        ----------
        dt : float
            Seconds since the last tick.

        Returns
        -------
        int
            Number of repeated actions.
        """
        count = 0
        for key, hold in list(self._holding.items()):
            hold[0] += max(float(dt), 0.0)
            due = int((hold[0] - HOLD_DELAY_S) * HOLD_RATE_HZ) + 1 if hold[0] >= HOLD_DELAY_S else 0
            while hold[1] < due:
                hold[1] += 1
                count += 1
                self._act(KEY_ACTIONS[key])
        return count

    @property
    def holding(self):
        """bool : a repeating key is held (it acts again at its steady rate)."""
        return bool(self._holding)

    def release_all(self):
        """Forget every held key (the window lost focus)."""
        self.latch.release_all()
        self._holding.clear()

    def key_up(self, key):
        """A key release: the key may act again, with or without modifiers."""
        base = key.split("+", 1)[1] if key.startswith(_MODIFIERS) else key
        for prefix in ("", *_MODIFIERS):
            self.latch.release(prefix + base)
        self._holding.pop(base, None)

"""The app's keyboard: which key does what, and one action per press.

Keys arrive as names (``"z"``, ``"space"``, ``"shift+u"``, ``"ctrl+o"``)
from the view. :class:`Keyboard` turns the press events, which repeat while
a key is held, into one action per press, ignores keys while a text field
is being edited, and calls the action on its target (the app state or its
playback). No GUI toolkit here.
"""

from __future__ import annotations

__all__ = ["SHORTCUTS", "KEY_ACTIONS", "KeyLatch", "Keyboard"]

#: Every keyboard and mouse shortcut, as the help overlay lists it:
#: (key as shown, action, description). The action is the name of the
#: method the key calls ("" for mouse gestures handled by the view).
SHORTCUTS = (
    ("Z", "set_linear", "linear mode, reset t to 0"),
    ("X", "set_arap", "ARAP mode, reset t to 0"),
    ("R", "playback.reset_t", "reset t to 0"),
    ("Q", "quit", "quit"),
    ("Space", "playback.toggle_play", "play / pause"),
    ("Left / Right", "playback.step", "step one frame back / forward"),
    ("Home / End", "playback.go_start", "jump to t = 0 / t = 1"),
    ("O", "display.toggle_onion", "onion skin: start and end outlines"),
    ("C", "display.toggle_color", "color: plain / distortion"),
    ("M", "display.next_measure", "next distortion measure"),
    ("L", "playback.next_loop_mode", "playback: once / loop / ping-pong"),
    ("[ / ]", "playback.slower", "playback slower / faster"),
    ("U / Shift+U", "undo_anchor", "undo / redo anchor change"),
    ("F", "fit", "fit the mesh to the canvas"),
    ("E", "open_export", "export an animation (GIF, MP4, PNG / OBJ frames)"),
    ("Ctrl+O", "request_open", "open a mesh, then its end pose"),
    ("Ctrl+P", "request_open", "open another end pose for this mesh"),
    ("F1 or ?", "toggle_help", "show / hide this list"),
    ("Esc", "close_help", "close this list or an error; else dismiss the warnings"),
    ("Left click", "", "pin the nearest vertex as anchor"),
    ("Wheel", "", "zoom about the cursor"),
    ("Right / middle drag", "", "pan"),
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
    "end": ("playback.go_end", ()),
    "o": ("display.toggle_onion", ()),
    "c": ("display.toggle_color", ()),
    "m": ("display.next_measure", ()),
    "l": ("playback.next_loop_mode", ()),
    "[": ("playback.slower", ()),
    "]": ("playback.faster", ()),
    "u": ("undo_anchor", ()),
    "shift+u": ("redo_anchor", ()),
    "f": ("fit", ()),
    "e": ("open_export", ()),
    "ctrl+o": ("request_open", ("mesh",)),
    "ctrl+p": ("request_open", ("pose",)),
    "f1": ("toggle_help", ()),
    "shift+/": ("toggle_help", ()),
    "escape": ("close_help", ()),
}

_MODIFIERS = ("shift+", "ctrl+")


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
            return None
        action = KEY_ACTIONS.get(key)
        if action is None and key.startswith("shift+"):
            action = KEY_ACTIONS.get(key.removeprefix("shift+"))
        if action is None:
            return None
        name, args = action
        resolve(self.target, name)(*args)
        return name

    def key_up(self, key):
        """A key release: the key may act again, with or without modifiers."""
        base = key.split("+", 1)[1] if key.startswith(_MODIFIERS) else key
        for prefix in ("", *_MODIFIERS):
            self.latch.release(prefix + base)

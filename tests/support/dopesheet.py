"""The key strip and Pose mode by synthetic events, for tests on the small grid (tests/conftest.py ``small``).

:func:`with_four_keys` puts keys at 0, 1, 2 and 3 s (30 fps); a strip of
:func:`strip_of` is 316 pixels wide with 8 px pads: 100 pixels a second,
key k at pixel :func:`px` (k) = 8 + 100 k.
"""

from __future__ import annotations

import numpy as np

from shapeinterp.app.gestures import LEFT, KeyStripGestures, Modifiers, StripAxis

__all__ = ["px", "with_four_keys", "strip_of", "strip_drag", "pin_drag"]


def px(seconds):
    """The strip's pixel of a scene time."""
    return 8.0 + 100.0 * seconds


def with_four_keys(state):
    """Keys at 0, 1, 2, 3 s (the end pose copied), no undo steps, at t = 0; returns ``state``."""
    pose = state.seq.keys[1].pose
    state.document.replace_sequence(state.seq.with_key_time(1, 3.0).with_key(1.0, pose).with_key(2.0, pose))
    state.history.clear()
    state.playback.set_t(0.0)
    assert state.seq.times == (0.0, 1.0, 2.0, 3.0) and state.seq.fps == 30.0
    return state


def strip_of(state):
    """The key strip's gestures on ``state``, 316 pixels wide with 8 px pads."""
    return KeyStripGestures(state, StripAxis(316.0, 8.0))


def strip_drag(strip, start, end, modifiers=Modifiers()):
    """Press at scene time ``start``, move there in four steps, release at ``end``."""
    strip.press(px(start), LEFT, modifiers)
    for x in np.linspace(px(start), px(end), 5)[1:]:
        strip.move(x)
    strip.release(px(end))


def pin_drag(state, handle, by):
    """One whole pin drag, as app.gestures.PinDrag makes it: begin, a step, release (which settles)."""
    editor = state.posing
    editor.begin_drag(handle)
    editor.drag_to(editor.targets[handle] + np.asarray(by, dtype=float))
    editor.end_drag()
    state.pose_dragged()

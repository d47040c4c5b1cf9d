"""The plain canvas events the gesture controllers take: buttons and modifier keys.

A position is canvas pixels, ``(x, y)`` with y down, from the canvas's
top-left corner; a wheel delta is in steps (positive: away from the user).
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["LEFT", "RIGHT", "MIDDLE", "BUTTONS", "Modifiers", "NO_MODIFIERS"]

LEFT, RIGHT, MIDDLE = "left", "right", "middle"
#: The mouse buttons a press or release names.
BUTTONS = (LEFT, RIGHT, MIDDLE)


class Modifiers(NamedTuple):
    """Modifier keys held with a press.

    Attributes
    ----------
    shift, ctrl : bool
    """

    shift: bool = False
    ctrl: bool = False


NO_MODIFIERS = Modifiers()

"""Dear PyGui's mouse on the canvas and the key strip, as the plain events of :mod:`app.gestures`.

:class:`CanvasMouse` turns the window's mouse handlers and, each frame,
the mouse's position and buttons into calls of a
:class:`~app.gestures.CanvasGestures` (presses, moves, releases, wheel
steps, a tick) and of the key strip's :class:`~app.gestures.KeyStripGestures`.
It decides nothing about what a gesture does.
"""

from __future__ import annotations

import time

import numpy as np

import dearpygui.dearpygui as dpg

from ..gestures import LEFT, MIDDLE, RIGHT

__all__ = ["CanvasMouse", "DPG_BUTTONS"]

#: Dear PyGui's mouse buttons -> the gestures' button names.
DPG_BUTTONS = {dpg.mvMouseButton_Left: LEFT, dpg.mvMouseButton_Right: RIGHT, dpg.mvMouseButton_Middle: MIDDLE}
BUTTON_CODES = {name: code for code, name in DPG_BUTTONS.items()}


class CanvasMouse:
    """The mouse over one canvas drawlist and one key strip.

    Parameters
    ----------
    canvas : int or str
        The canvas's drawlist (positions are relative to its top-left corner).
    gestures : app.gestures.CanvasGestures
    strip : int or str
        The key strip's drawlist.
    strip_gestures : app.gestures.KeyStripGestures
    modifiers : callable
        Returns the :class:`~app.gestures.Modifiers` held now.

    Attributes
    ----------
    mouse : (2,) float64 array or None
        The pointer in canvas pixels while it is over the canvas (the hover).
    """

    def __init__(self, canvas, gestures, strip, strip_gestures, modifiers):
        self.canvas, self.gestures = canvas, gestures
        self.strip, self.strip_gestures = strip, strip_gestures
        self.modifiers = modifiers
        self.mouse = None
        self._last = None
        self._ignore_until = 0.0
        #: app.gui.pointer.LivePointer or None : where the pointer is now (set once the window is shown); None,
        #: or no position from it: Dear PyGui's, from the start of the last frame.
        self.live = None

    def bind(self):
        """Add the mouse handlers (inside a handler registry)."""
        dpg.add_mouse_wheel_handler(callback=self._wheel)
        for code in DPG_BUTTONS:
            dpg.add_mouse_click_handler(button=code, callback=self._pressed)

    def ignore_for(self, seconds):
        """Presses on the canvas are ignored for ``seconds`` from now (the click that closed a modal dialog)."""
        self._ignore_until = time.perf_counter() + float(seconds)

    def local(self, live=False):
        """The mouse in canvas pixels, and whether the canvas is under it (as of Dear PyGui's last frame);
        ``live``: where it is now if known (a drag under way; presses, clicks and the hover keep the frame's)."""
        now = None if self.live is None or not live else self.live.position()
        mouse = np.array(dpg.get_mouse_pos(local=False) if now is None else now, dtype=np.float64)
        origin = np.array(dpg.get_item_rect_min(self.canvas), dtype=np.float64)
        return mouse - origin, dpg.is_item_hovered(self.canvas)

    def _wheel(self, sender, delta):
        local, hovered = self.local()
        if hovered:
            self.gestures.wheel(local, float(delta))

    def _pressed(self, sender, code):
        button = DPG_BUTTONS.get(code)
        if button == LEFT and dpg.is_item_hovered(self.strip):  # a key marker: select that key
            self.strip_gestures.click(dpg.get_mouse_pos(local=False)[0] - dpg.get_item_rect_min(self.strip)[0])
            return
        local, hovered = self.local()
        if button is None or not hovered or time.perf_counter() <= self._ignore_until:
            return
        self._last = local
        self.gestures.press(local, button, self.modifiers())

    def poll(self):
        """Per frame: the pointer's motion, the release of the gesture's button, the gesture's tick; the hover."""
        gestures = self.gestures
        button = gestures.button
        local, hovered = self.local(live=gestures.following)
        if button is not None:
            if self._last is None or np.any(local != self._last):
                gestures.move(local)
            if not dpg.is_mouse_button_down(BUTTON_CODES[button]):
                gestures.release(local, button)
        self._last = local
        gestures.tick()
        self.mouse = local if hovered else None

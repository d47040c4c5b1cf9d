"""Dear PyGui's keys as the key names of :mod:`app.keys`, with Shift and Ctrl chords.

:class:`KeyInput` is bound to the key press and release events; it turns a
key code into a name (``"z"``, ``"shift+u"``, ``"ctrl+o"``) and hands it to
the state, and tells which modifiers go with a mouse press.
"""

from __future__ import annotations

import logging

import dearpygui.dearpygui as dpg

from ..gestures import Modifiers

__all__ = ["KEY_NAMES", "KeyInput", "MODIFIER_KEYS", "CHORD_FRAMES"]

LOG = logging.getLogger(__name__)

#: Modifier keys, and the frames after its release that a modifier still makes a chord.
MODIFIER_KEYS = (dpg.mvKey_LControl, dpg.mvKey_RControl, dpg.mvKey_LShift, dpg.mvKey_RShift)
CTRL_KEYS, SHIFT_KEYS = MODIFIER_KEYS[:2], MODIFIER_KEYS[2:]
CHORD_FRAMES = 2


def _key_names():
    names = {getattr(dpg, f"mvKey_{c}"): c.lower() for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ"}
    names.update({
        dpg.mvKey_Spacebar: "space", dpg.mvKey_Left: "left", dpg.mvKey_Right: "right",
        dpg.mvKey_Home: "home", dpg.mvKey_End: "end", dpg.mvKey_F1: "f1", dpg.mvKey_Slash: "/",
        dpg.mvKey_Escape: "escape", dpg.mvKey_Open_Brace: "[", dpg.mvKey_Close_Brace: "]",
        # Dear PyGui 2 has no constants for ImGui's PageUp / PageDown (its mvKey_Prior / mvKey_Next are
        # the old Win32 codes); in ImGuiKey they come just before Home.
        dpg.mvKey_Home - 2: "pageup", dpg.mvKey_Home - 1: "pagedown", dpg.mvKey_Delete: "delete",
        dpg.mvKey_Return: "return", dpg.mvKey_NumPadEnter: "return",
    })
    return names


#: Dear PyGui (ImGui) key code -> key name used by AppState.key_down.
KEY_NAMES = _key_names()


class KeyInput:
    """The window's keyboard.

    Parameters
    ----------
    app : app.gui.view.App
        Its state gets the keys; its file and export dialogs and text fields decide whether keys are typed.
    """

    def __init__(self, app):
        self.app = app
        self._modifier_seen = {}

    def bind(self):
        """Add the key handlers (inside a handler registry)."""
        dpg.add_key_press_handler(dpg.mvKey_None, callback=self.pressed)
        dpg.add_key_release_handler(dpg.mvKey_None, callback=self.released)

    def held(self, keys):
        """A modifier is part of this key's chord if it is down, or was down in the last frame or two.

        ImGui applies a burst of events one frame at a time per key only, so
        the modifier's release can arrive in the frame of the key's press, or
        before it (``xdotool key ctrl+o``); it still belongs to the chord.
        """
        frame = dpg.get_frame_count()
        return any(dpg.is_key_down(k) or dpg.is_key_released(k) or frame - self._modifier_seen.get(k, -99) <= CHORD_FRAMES
                   for k in keys)

    def modifiers(self):
        """Modifiers : Shift and Ctrl as :meth:`held` sees them."""
        return Modifiers(shift=self.held(SHIFT_KEYS), ctrl=self.held(CTRL_KEYS))

    def poll(self):
        """Per frame: remember the last frame each modifier was down (see :meth:`held`)."""
        frame = dpg.get_frame_count()
        for k in MODIFIER_KEYS:
            if dpg.is_key_down(k) or dpg.is_key_released(k):
                self._modifier_seen[k] = frame

    def pressed(self, sender, code):
        app = self.app
        name = KEY_NAMES.get(code)
        if name is None:
            LOG.debug("key code %s: no action", code)
            return
        if name == "escape" and (app.files.visible() or app.export.browsing()):  # Esc cancels a file dialog
            app.files.close()
            app.export.close_browser()
            return
        if self.held(CTRL_KEYS):
            name = "ctrl+" + name
        elif self.held(SHIFT_KEYS):
            name = "shift+" + name
        app.state.key_down(name, typing=self.typing())

    def typing(self):
        """True while a text field is being edited or a file dialog is open."""
        app = self.app
        inputs = (*app.panel.text_inputs, app.key_panel.time, *app.export.text_inputs)
        return any(dpg.is_item_active(item) for item in inputs) or app.files.visible() or app.export.browsing()

    def released(self, sender, code):
        name = KEY_NAMES.get(code)
        if name is not None:
            self.app.state.key_up(name)

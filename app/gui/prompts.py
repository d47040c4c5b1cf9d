"""The questions that keep the user's work: save before it is lost, recover what a crash left.

Two modal windows over the state's :attr:`AppState.prompt` and
:attr:`AppState.recovery`; their buttons and keys (handled headless by
:class:`app.keys.Keyboard`) answer them.
"""

from __future__ import annotations

import dearpygui.dearpygui as dpg

__all__ = ["PromptDialog", "RecoveryDialog"]


class PromptDialog:
    """Save / Discard / Cancel before unsaved changes would be lost (quit, open other files).

    Parameters
    ----------
    state : app.state.AppState
    width : int
    """

    def __init__(self, state, width):
        self.state = state
        self._shown = None
        with dpg.window(label="Unsaved changes", modal=True, show=False, autosize=True, no_collapse=True,
                        no_close=True) as self.window:
            self.text = dpg.add_text("", wrap=width - 20)
            with dpg.group(horizontal=True):
                self.save = dpg.add_button(label="Save (S, Enter)", callback=lambda *a: state.answer_prompt("save"))
                self.discard = dpg.add_button(label="Discard (D)", callback=lambda *a: state.answer_prompt("discard"))
                self.cancel = dpg.add_button(label="Cancel (Esc)", callback=lambda *a: state.answer_prompt("cancel"))

    def update(self, viewport_w, viewport_h):
        """Show or hide the window to match the state."""
        prompt = self.state.prompt
        if prompt is self._shown:
            return
        self._shown = prompt
        if prompt is None:
            dpg.configure_item(self.window, show=False)
            return
        dpg.set_value(self.text, prompt.text(self.state.document_name()))
        dpg.configure_item(self.window, show=True, pos=(viewport_w // 4, viewport_h // 3))

    @property
    def visible(self):
        """bool : the question is shown."""
        return self._shown is not None


class RecoveryDialog:
    """Recover / Discard what an app that did not quit cleanly autosaved.

    Parameters
    ----------
    state : app.state.AppState
    width : int
    """

    def __init__(self, state, width):
        self.state = state
        self._shown = None
        with dpg.window(label="Recover unsaved work", modal=True, show=False, autosize=True, no_collapse=True,
                        no_close=True) as self.window:
            dpg.add_text("shapeinterp did not quit cleanly last time. Its unsaved work was autosaved:",
                         wrap=width - 20)
            self.text = dpg.add_text("", wrap=width - 20)
            with dpg.group(horizontal=True):
                self.recover = dpg.add_button(label="Recover (R, Enter)", callback=lambda *a: state.recover())
                self.discard = dpg.add_button(label="Discard (D)", callback=lambda *a: state.discard_recovery())

    def update(self, viewport_w, viewport_h):
        """Show or hide the window to match the state."""
        recovery = self.state.recovery
        if recovery is self._shown:
            return
        self._shown = recovery
        if recovery is None:
            dpg.configure_item(self.window, show=False)
            return
        dpg.set_value(self.text, recovery.describe())
        dpg.configure_item(self.window, show=True, pos=(viewport_w // 4, viewport_h // 3))

    @property
    def visible(self):
        """bool : the offer is shown."""
        return self._shown is not None

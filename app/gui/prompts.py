"""The questions that keep the user's work: save before it is lost, recover what a crash left.

Two modal windows over the state's :attr:`AppState.prompt` and
:attr:`AppState.recovery`; their buttons and keys (handled headless by
:class:`app.keys.Keyboard`) answer them.
"""

from __future__ import annotations

import dearpygui.dearpygui as dpg

__all__ = ["StateWindow", "PromptDialog", "RecoveryDialog"]


class StateWindow:
    """A modal window shown while a value of the state is set, filled from it when it changes.

    Subclasses build :attr:`window` and implement :meth:`fill`; :meth:`value` reads the state.
    """

    window = None

    def __init__(self):
        self._shown = None

    def value(self):
        """The value shown (None: hidden)."""
        raise NotImplementedError

    def fill(self, value):
        """Put ``value`` into the window's widgets."""
        raise NotImplementedError

    def update(self, viewport_w, viewport_h):
        """Show or hide the window to match the state."""
        value = self.value()
        if value is self._shown:
            return
        self._shown = value
        if value is None:
            dpg.configure_item(self.window, show=False)
            return
        self.fill(value)
        dpg.configure_item(self.window, show=True, pos=(viewport_w // 4, viewport_h // 3))

    @property
    def visible(self):
        """bool : the window is shown."""
        return self._shown is not None


class PromptDialog(StateWindow):
    """Save / Discard / Cancel before unsaved changes would be lost (quit, open other files).

    Parameters
    ----------
    state : app.state.AppState
    width : int
    """

    def __init__(self, state, width):
        super().__init__()
        self.state = state
        with dpg.window(label="Unsaved changes", modal=True, show=False, autosize=True, no_collapse=True,
                        no_close=True) as self.window:
            self.text = dpg.add_text("", wrap=width - 20)
            with dpg.group(horizontal=True):
                self.save = dpg.add_button(label="Save (S, Enter)", callback=lambda *a: state.answer_prompt("save"))
                self.discard = dpg.add_button(label="Discard (D)", callback=lambda *a: state.answer_prompt("discard"))
                self.cancel = dpg.add_button(label="Cancel (Esc)", callback=lambda *a: state.answer_prompt("cancel"))

    def value(self):
        return self.state.prompt

    def fill(self, prompt):
        dpg.set_value(self.text, prompt.text(self.state.document_name()))


class RecoveryDialog(StateWindow):
    """Recover / Discard what an app that did not quit cleanly autosaved.

    Parameters
    ----------
    state : app.state.AppState
    width : int
    """

    def __init__(self, state, width):
        super().__init__()
        self.state = state
        with dpg.window(label="Recover unsaved work", modal=True, show=False, autosize=True, no_collapse=True,
                        no_close=True) as self.window:
            dpg.add_text("shapeinterp did not quit cleanly last time. Its unsaved work was autosaved:",
                         wrap=width - 20)
            self.text = dpg.add_text("", wrap=width - 20)
            with dpg.group(horizontal=True):
                self.recover = dpg.add_button(label="Recover (R, Enter)", callback=lambda *a: state.recover())
                self.discard = dpg.add_button(label="Discard (D)", callback=lambda *a: state.discard_recovery())

    def value(self):
        return self.state.recovery

    def fill(self, recovery):
        dpg.set_value(self.text, recovery.describe())

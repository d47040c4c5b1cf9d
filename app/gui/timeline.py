"""The key strip above the timeline, and the key panel: select, time, easing, add, delete.

The strip shows a marker for every key at its time, the selected one
filled, and a line at the current time; clicking near a marker selects that
key and goes to it (:class:`app.gestures.KeyStripGestures`, along the
strip's :attr:`KeyStrip.axis`). The panel edits the selected key through the state
(:meth:`app.state.AppState.set_key_time`, ``set_key_easing``, ...), with a
small drawing of the segment's easing curve.
"""

from __future__ import annotations

import numpy as np

import dearpygui.dearpygui as dpg

from ...core import EASINGS, INTERPOLATIONS
from ...core.easing import parse_easing
from ..gestures import StripAxis
from ..limits import MARKER_PICK_PX

__all__ = ["KeyStrip", "KeyPanel", "MARKER_PICK_PX"]

MARKER = (235, 190, 60, 255)
SELECTED = (255, 120, 40, 255)
NOW = (250, 250, 250, 200)
CURVE = (120, 200, 255, 255)
PREVIEW_W, PREVIEW_H = 64, 34


class KeyStrip:
    """Key markers over the timeline.

    Parameters
    ----------
    parent : int or str
    width, height : int
    """

    def __init__(self, parent, width, height):
        self.height = int(height)
        self.drawlist = dpg.add_drawlist(int(width), self.height, parent=parent)
        self._shown = None
        self._markers = []
        self._now = dpg.draw_line((0, 0), (0, self.height), color=NOW, thickness=1, parent=self.drawlist)
        self.axis = StripAxis(width, MARKER_PICK_PX)
        self.resize(width)

    def resize(self, width):
        """A new width (the timeline's)."""
        self.width = max(int(width), 10)
        self.axis.width = float(self.width)
        dpg.configure_item(self.drawlist, width=self.width)
        self._shown = None

    def _x(self, fraction):
        return float(self.axis.x_of(fraction))

    def update(self, state):
        """Markers at the keys, the selected one filled; the line at the current time."""
        seq = state.seq
        fractions = [seq.fraction_of(t) for t in seq.times]
        key = (tuple(fractions), state.selected_key, self.width)
        if key != self._shown:
            self._shown = key
            for item in self._markers:
                dpg.delete_item(item)
            h = self.height
            self._markers = [
                dpg.draw_triangle((self._x(f), h - 1), (self._x(f) - 6, 2), (self._x(f) + 6, 2),
                                  color=SELECTED if k == state.selected_key else MARKER,
                                  fill=SELECTED if k == state.selected_key else (0, 0, 0, 0), thickness=2,
                                  parent=self.drawlist)
                for k, f in enumerate(fractions)]
        x = self._x(state.playback.t)
        dpg.configure_item(self._now, p1=(x, 0), p2=(x, self.height))


class KeyPanel:
    """The selected key's time and easing, and the buttons that add and delete keys.

    Parameters
    ----------
    state : app.state.AppState
    line_h : int
    """

    def __init__(self, state, line_h):
        self.state = state
        st = state
        self._path = None
        with dpg.collapsing_header(label="Keys", default_open=False) as self.header:
            with dpg.group(horizontal=True):
                self.label = dpg.add_text("key 1 of 2 at")
                self.time = dpg.add_input_float(width=4 * line_h, step=0, format="%.3f", on_enter=True,
                                                callback=lambda s, v: st.set_key_time(v))
                dpg.add_text("s")
                dpg.add_button(label="< (PgUp)", callback=lambda *a: st.next_key(-1))
                dpg.add_button(label="> (PgDn)", callback=lambda *a: st.next_key(1))
            with dpg.group(horizontal=True):
                self.easing = dpg.add_combo(EASINGS, width=7 * line_h, label="easing",
                                            callback=lambda s, v: st.set_key_easing(v))
                with dpg.tooltip(self.easing):
                    dpg.add_text("shapes the segment that starts at this key (easings.net names)")
                self.preview = dpg.add_drawlist(PREVIEW_W, PREVIEW_H)
                self._curve = dpg.draw_polyline([(0, 0), (1, 1)], color=CURVE, thickness=2, parent=self.preview)
                dpg.draw_rectangle((0, 0), (PREVIEW_W, PREVIEW_H), color=(90, 90, 90, 255), parent=self.preview)
            with dpg.group(horizontal=True):
                dpg.add_button(label="add key from file...", callback=lambda *a: st.request_open("key_pose"))
                dpg.add_button(label="add from frame", callback=lambda *a: st.add_key_from_frame())
                self.delete = dpg.add_button(label="delete key", callback=lambda *a: st.delete_key())
            self.interpolation = dpg.add_radio_button(INTERPOLATIONS, horizontal=True,
                                                      callback=lambda s, v: st.set_interpolation(v))
        self._shown = None

    def update(self):
        """Show the selected key (unless its field is being edited)."""
        st = self.state
        seq, k = st.seq, st.selected_key
        key = seq.keys[k]
        shown = (id(seq), k)
        if shown == self._shown:
            return
        if self._shown is None or seq.path != self._path:  # open for a scene, closed for two poses
            self._path = seq.path
            dpg.set_value(self.header, not st.seq_is_two_pose())
        self._shown = shown
        dpg.set_value(self.label, f"key {k + 1} of {len(seq.keys)} at")
        if not dpg.is_item_active(self.time):
            dpg.set_value(self.time, key.time)
        last = k == len(seq.keys) - 1
        dpg.set_value(self.easing, key.easing.name if key.easing.bezier is None else "bezier")
        dpg.configure_item(self.easing, enabled=not last)  # the last key starts no segment
        dpg.configure_item(self.delete, enabled=len(seq.keys) > 2)
        dpg.set_value(self.interpolation, seq.interpolation)
        u = np.linspace(0.0, 1.0, 33)
        s = parse_easing(key.easing.spec)(u)
        pts = np.column_stack([2 + u * (PREVIEW_W - 4), PREVIEW_H - 2 - np.asarray(s) * (PREVIEW_H - 4)])
        dpg.configure_item(self._curve, points=pts.tolist())

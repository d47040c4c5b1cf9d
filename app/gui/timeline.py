"""The key strip above the timeline (a small dopesheet), and the key panel: select, time, easing, add, delete.

The strip shows a marker for every key at its time, the selected ones
filled, and a line at the current time; its mouse (:class:`StripMouse`)
feeds :class:`app.gestures.KeyStripGestures` (select, Shift-select, drag,
Ctrl-drag, right-click for :class:`EasingMenu`), along the strip's
:attr:`KeyStrip.axis`; the auto-key button sits right of it. The panel edits the selected key through the state
(:meth:`app.state.AppState.set_key_time`, ``set_key_easing``, ...), with a
small drawing of the segment's easing curve.
"""

from __future__ import annotations

import numpy as np

import dearpygui.dearpygui as dpg

from ...core import EASINGS, INTERPOLATIONS
from ...core.easing import parse_easing
from ..gestures import LEFT, RIGHT, StripAxis
from ..limits import MARKER_PICK_PX

__all__ = ["KeyStrip", "KeyPanel", "EasingMenu", "StripMouse", "MARKER_PICK_PX"]

MARKER = (235, 190, 60, 255)
SELECTED = (255, 120, 40, 255)
DRAGGED = (255, 120, 40, 140)
NOW = (250, 250, 250, 200)
CURVE = (120, 200, 255, 255)
CLEAR = (0, 0, 0, 0)
AUTO_KEY_ON = (190, 40, 40, 255)
PREVIEW_W, PREVIEW_H = 64, 34
#: Half the width of a key's marker, pixels.
MARKER_HALF_W = 6
#: Height of one line of the easing menu, and its padding (the menu opens above the pointer).
MENU_LINE_H, MENU_PAD = 17, 8
#: Width of the auto-key button right of the strip.
AUTO_KEY_W = 100


class KeyStrip:
    """Key markers over the timeline (a small dopesheet), the auto-key button beside it, and the easing menu.

    The markers are a pool of triangles updated in place (moved, recoloured, shown or hidden), never
    re-created per change; while keys are dragged their markers follow the pointer (copies: extra
    markers), and the edit happens at the release (:class:`app.gestures.KeyStripGestures`).

    Parameters
    ----------
    parent : int or str
    width, height : int
    state : app.state.AppState
        The auto-key button and the easing menu act on it.
    """

    def __init__(self, parent, width, height, state):
        self.height, self.state = int(height), state
        with dpg.group(horizontal=True, parent=parent):
            self.drawlist = dpg.add_drawlist(int(width), self.height)
            self.auto_key = dpg.add_button(label="auto-key (K)", width=AUTO_KEY_W, height=self.height + 4,
                                           callback=lambda *a: state.toggle_auto_key())
            with dpg.tooltip(self.auto_key):
                dpg.add_text("auto-key: in Pose mode each pin drag keys the pose at t (K)")
        with dpg.theme() as self.auto_key_theme:
            with dpg.theme_component(dpg.mvButton):
                dpg.add_theme_color(dpg.mvThemeCol_Button, AUTO_KEY_ON)
        self._auto_shown = None
        self._shown = None
        self._markers = []  # triangle items, the first len(keys) shown
        self._now = dpg.draw_line((0, 0), (0, self.height), color=NOW, thickness=1, parent=self.drawlist)
        self.axis = StripAxis(width, MARKER_PICK_PX)
        self.menu = EasingMenu(state)
        self.resize(width)

    def resize(self, width):
        """A new width (the timeline's; the auto-key button goes in the room right of it)."""
        self.width = max(int(width), 10)
        self.axis.width = float(self.width)
        dpg.configure_item(self.drawlist, width=self.width)
        self._shown = None

    def _x(self, fraction):
        return float(self.axis.x_of(fraction))

    def _marker(self, i):
        while len(self._markers) <= i:
            self._markers.append(dpg.draw_triangle((0, 0), (0, 0), (0, 0), color=MARKER, thickness=2,
                                                   parent=self.drawlist))
        return self._markers[i]

    def update(self, state, dragged=None):
        """Markers at the keys (the selected filled; ``dragged``: key -> seconds where a drag has them, extra
        markers for copies), the line at the current time, the auto-key button's state."""
        seq = state.seq
        copies = dragged is not None and dragged[1]
        times = dict(dragged[0]) if dragged is not None else {}
        shown = (seq.times, seq.start, seq.end, state.selected_keys, self.width, tuple(times.items()), copies)
        if shown != self._shown:
            self._shown = shown
            marks = [(t, k in state.selected_keys) for k, t in enumerate(seq.times)
                     if copies or k not in times]
            marks += [(t, None) for t in times.values()]  # where the drag has them
            h = self.height
            for i, (t, selected) in enumerate(marks):
                x = self._x(np.clip((t - seq.start) / seq.duration, -0.05, 1.05))
                colour = DRAGGED if selected is None else SELECTED if selected else MARKER
                dpg.configure_item(self._marker(i), p1=(x, h - 1), p2=(x - MARKER_HALF_W, 2),
                                   p3=(x + MARKER_HALF_W, 2), color=colour,
                                   fill=CLEAR if selected is False else colour, show=True)
            for item in self._markers[len(marks):]:
                dpg.configure_item(item, show=False)
        x = self._x(state.playback.t)
        dpg.configure_item(self._now, p1=(x, 0), p2=(x, self.height))
        if state.auto_key != self._auto_shown:
            self._auto_shown = state.auto_key
            dpg.bind_item_theme(self.auto_key, self.auto_key_theme if state.auto_key else 0)
            dpg.configure_item(self.auto_key, label="AUTO-KEY (K)" if state.auto_key else "auto-key (K)")

    def marker_xs(self):
        """list of float : strip pixels of the markers shown (tests and the snapshot)."""
        seq = self.state.seq
        return [self._x(seq.fraction_of(t)) for t in seq.times]


class EasingMenu:
    """The right-click menu of a key's marker: the easings of ``core.EASINGS`` for the keys it was opened on.

    The keys are those of the sequence it opened on: any edit meanwhile (an undo, a Delete) closes it
    (:meth:`StripMouse.poll`), and a choice then changes nothing, so it never re-eases other keys.

    Parameters
    ----------
    state : app.state.AppState
    """

    def __init__(self, state):
        self.state = state
        self.keys = ()
        self.seq = None  # the sequence the keys are of
        with dpg.window(popup=True, show=False, no_title_bar=True, autosize=True, no_move=True) as self.window:
            self.title = dpg.add_text("easing")
            self.items = {name: dpg.add_selectable(label=name, callback=self._chosen, user_data=name)
                          for name in EASINGS}

    def open(self, keys, pos):
        """Show the menu at window pixel ``pos`` for ``keys``, the current easing of the first marked."""
        self.keys = tuple(keys)
        seq = self.seq = self.state.seq
        current = seq.keys[self.keys[0]].easing.name if self.keys and self.keys[0] < len(seq.keys) else None
        for name, item in self.items.items():
            dpg.set_value(item, name == current)
        which = f"key {self.keys[0] + 1}" if len(self.keys) == 1 else f"{len(self.keys)} keys"
        dpg.set_value(self.title, f"easing of {which}")
        height = (len(self.items) + 1) * MENU_LINE_H + 2 * MENU_PAD  # above the strip, which is near the bottom
        dpg.configure_item(self.window, pos=(int(pos[0]), max(int(pos[1]) - height, 0)), show=True)

    def _chosen(self, sender, app_data, name):
        self.close()
        if not self.stale:  # (an edit in the same frame as the click: nothing)
            self.state.set_keys_easing(name, self.keys)

    @property
    def stale(self):
        """bool : the keys were edited since the menu opened (its keys may be others now)."""
        return self.state.seq is not self.seq

    def close(self):
        """Hide the menu (an easing chosen, Esc)."""
        dpg.configure_item(self.window, show=False)

    @property
    def visible(self):
        """bool : the menu is open."""
        return bool(dpg.is_item_shown(self.window))

    def snapshot(self):
        """The menu's keys and each entry's centre in window pixels (tests click them), or None when closed."""
        if not self.visible:
            return None
        items = {}
        for name, item in self.items.items():
            if dpg.is_item_visible(item):
                (x, y), (w, h) = dpg.get_item_rect_min(item), dpg.get_item_rect_size(item)
                items[name] = [x + min(w, 80) / 2, y + h / 2]
        return {"keys": list(self.keys), "items": items}


class StripMouse:
    """Dear PyGui's mouse on the key strip, as the plain events of :class:`app.gestures.KeyStripGestures`.

    Left presses come from :class:`app.gui.mouse.CanvasMouse` (its ``strip_gestures.click``); right presses
    from this object's own handler; each frame :meth:`poll` follows a drag and its release.

    Parameters
    ----------
    strip : KeyStrip
    gestures : app.gestures.KeyStripGestures
    modifiers : callable
        Returns the :class:`~app.gestures.Modifiers` held now.
    """

    def __init__(self, strip, gestures, modifiers):
        self.strip, self.gestures, self.modifiers = strip, gestures, modifiers
        self._dragging = False

    def bind(self):
        """Add the right-click handler (inside a handler registry)."""
        dpg.add_mouse_click_handler(button=dpg.mvMouseButton_Right, callback=self._right)

    def _x(self):
        return dpg.get_mouse_pos(local=False)[0] - dpg.get_item_rect_min(self.strip.drawlist)[0]

    def click(self, x):
        """A left press on the strip at strip pixel ``x`` (from the canvas's mouse)."""
        self.gestures.press(x, LEFT, self.modifiers())
        self._dragging = self.gestures.drag is not None

    def _right(self, sender, code):
        if not dpg.is_item_hovered(self.strip.drawlist):
            return
        self.gestures.press(self._x(), RIGHT, self.modifiers())
        if self.gestures.menu is not None:
            keys, self.gestures.menu = self.gestures.menu, None
            self.strip.menu.open(keys, dpg.get_mouse_pos(local=False))

    @property
    def busy(self):
        """bool : a drag on the strip is under way (the loop must not rest)."""
        return self._dragging

    def poll(self):
        """Per frame: the dragged markers follow the pointer; the release applies the edit; Esc, or an edit of
        the keys (an undo, a Delete), closes the menu."""
        menu = self.strip.menu
        if menu.visible and (dpg.is_key_pressed(dpg.mvKey_Escape) or menu.stale):
            menu.close()
        if not self._dragging:
            return
        x = self._x()
        self.gestures.move(x)
        if not dpg.is_mouse_button_down(dpg.mvMouseButton_Left):
            self.gestures.release(x)
            self._dragging = False
        drag = self.gestures.drag
        times = self.gestures.dragged_times()
        st = self.strip.state
        self.strip.update(st, None if times is None else (times, drag is not None and drag.copy))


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
                self.delete = dpg.add_button(label="delete key", callback=lambda *a: st.delete_keys(
                    st.selected_keys or (st.selected_key,)))  # the keys selected, or the one shown here
            self.interpolation = dpg.add_radio_button(INTERPOLATIONS, horizontal=True,
                                                      callback=lambda s, v: st.set_interpolation(v))
        self._shown = None

    def update(self):
        """Show the selected key (unless its field is being edited)."""
        st = self.state
        seq, k = st.seq, st.selected_key
        key = seq.keys[k]
        shown = (id(seq), k, st.selected_keys)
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
        chosen = len(st.selected_keys) or 1  # none selected: the button deletes the key shown
        dpg.configure_item(self.delete, enabled=len(seq.keys) - chosen >= 2,
                           label=f"delete key {k + 1}" if chosen == 1 else f"delete {chosen} keys")
        dpg.set_value(self.interpolation, seq.interpolation)
        u = np.linspace(0.0, 1.0, 33)
        s = parse_easing(key.easing.spec)(u)
        pts = np.column_stack([2 + u * (PREVIEW_W - 4), PREVIEW_H - 2 - np.asarray(s) * (PREVIEW_H - 4)])
        dpg.configure_item(self._curve, points=pts.tolist())

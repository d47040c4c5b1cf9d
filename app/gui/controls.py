"""The side panel's controls: mode, Pose mode, files, playback, display, anchor and mirror.

:class:`SidePanel` builds the widgets, binds each to a state method, and
shows the state's settings in them (:meth:`SidePanel.sync`), leaving a
control being edited as the user has it.
"""

from __future__ import annotations

import dearpygui.dearpygui as dpg

from ...core import MEASURE_INFO, MIRROR_CHOICES, format_anchor
from ..display import COLOR_MODES
from ..limits import FRAMES, GHOSTS, SPEED
from ..playback import LOOP_MODES

__all__ = ["SidePanel", "HOVER_PROMPT", "LOOP_LABELS", "MIRROR_LABELS"]

HOVER_PROMPT = "hover a triangle for its values"
LOOP_LABELS = {"once": "once", "loop": "loop", "pingpong": "ping-pong"}
MEASURE_BY_LABEL = {m.label: name for name, m in MEASURE_INFO.items()}
MIRROR_LABELS = {"auto": "auto", "never": "never", "flip-y": "flip y", "flip-x": "flip x"}
MIRROR_BY_LABEL = {v: k for k, v in MIRROR_LABELS.items()}


class SidePanel:
    """The controls above the key panel and the plots, built in the current container.

    Parameters
    ----------
    state : app.state.AppState
    line_h : int
        Height of one widget line.
    active_theme : int
        Theme of the button of the method shown (and of Pose while posing).

    Attributes
    ----------
    axis_radio : int or None
        The over-t plot's y-axis choice (built with the plots), synced with the rest.
    """

    def __init__(self, state, line_h, active_theme):
        self.state, self.line_h, self.active_theme = state, int(line_h), active_theme
        self.axis_radio = None
        self._synced = None
        self.container = dpg.top_container_stack()  # the rows' parent (the key panel's too, if built after)
        self._build()

    def snapshot(self):
        """dict : what tests read: the window-pixel box (x0, y0, x1, y1) of each row of controls in the
        container and of the scrolling panel that shows them, the width of its content region (less the
        scroll bar), its scroll position and range (y), and the undo and redo buttons (enabled, tooltip)."""
        def box(item):
            state = dpg.get_item_state(item)
            if "rect_min" not in state or "rect_size" not in state:  # (an item that is not drawn)
                return None
            (x, y), (w, h) = state["rect_min"], state["rect_size"]
            return [x, y, x + w, y + h]

        panel = dpg.get_item_state(dpg.get_item_parent(self.container))  # a child window: its pos, in the window
        (x, y), (w, h) = panel.get("pos", (0, 0)), panel.get("rect_size", (0, 0))
        rows = [box(item) for item in dpg.get_item_children(self.container, 1) if dpg.is_item_shown(item)]
        return {"rows": [r for r in rows if r is not None], "panel": [x, y, x + w, y + h],
                "content_w": panel.get("content_region_avail", (0, 0))[0],
                "scroll": [panel.get("scroll_pos", (0, 0))[1], panel.get("scroll_max", (0, 0))[1]],
                **{name: [bool(dpg.get_item_configuration(button)["enabled"]), dpg.get_value(tip)]
                   for name, button, tip in (("undo", self.undo_button, self.undo_tip),
                                             ("redo", self.redo_button, self.redo_tip))}}

    def _build(self):
        st = self.state
        with dpg.group(horizontal=True):
            self.mode_buttons = {"linear": dpg.add_button(label="Linear (Z)", callback=lambda *a: st.set_linear()),
                                 "arap": dpg.add_button(label="ARAP (X)", callback=lambda *a: st.set_arap())}
            dpg.add_button(label="Reset t (R)", callback=lambda *a: st.playback.reset_t())
            self.quit_button = dpg.add_button(label="Quit (Q)", callback=lambda *a: st.quit())
        with dpg.group(horizontal=True):
            self.pose_button = dpg.add_button(label="Pose (P)", callback=lambda *a: st.toggle_pose_mode())
            with dpg.tooltip(self.pose_button):
                dpg.add_text("click a vertex to pin it, drag pins to pose, Shift-drag a box (Ctrl-drag a lasso) for a "
                             "rigid region, right-click a pin to remove it; drag elsewhere to pan")
            dpg.add_button(label="Set key (Shift+K)", callback=lambda *a: st.set_key_from_pose())
            dpg.add_button(label="Save pose...", callback=lambda *a: st.request_open("save_pose"))
        with dpg.group(horizontal=True):
            dpg.add_button(label="Open...", callback=lambda *a: st.request_open("mesh"))
            dpg.add_button(label="Export...", callback=lambda *a: st.open_export())
            dpg.add_button(label="Fit (F)", callback=lambda *a: st.fit())
            dpg.add_button(label="Help (F1)", callback=lambda *a: st.toggle_help())
        with dpg.group(horizontal=True):
            dpg.add_button(label="|<", callback=lambda *a: st.playback.go_start())
            dpg.add_button(label="<", callback=lambda *a: st.playback.step(-1))
            self.play_button = dpg.add_button(label="Play (Space)", width=6 * self.line_h,
                                              callback=lambda *a: st.playback.toggle_play())
            dpg.add_button(label=">", callback=lambda *a: st.playback.step(1))
            dpg.add_button(label=">|", callback=lambda *a: st.playback.go_end())
        self.loop_radio = dpg.add_radio_button([LOOP_LABELS[m] for m in LOOP_MODES], horizontal=True,
                                               default_value=LOOP_LABELS[st.playback.loop_mode],
                                               callback=self._loop_chosen)
        width = 8 * self.line_h
        with dpg.group(horizontal=True):
            self.speed = dpg.add_slider_float(label="speed", min_value=SPEED.low, max_value=SPEED.high,
                                              default_value=st.playback.speed, format="%.2fx", width=6 * self.line_h,
                                              callback=lambda s, v: st.playback.set_speed(v))
            self.frames = dpg.add_input_int(label="frames", default_value=st.playback.frames, min_value=FRAMES.low,
                                            min_clamped=True, width=4 * self.line_h, on_enter=True,
                                            callback=lambda s, v: st.playback.set_frames(v))
        with dpg.group(horizontal=True):
            self.onion = dpg.add_checkbox(label="onion skin (O)", default_value=st.display.onion,
                                          callback=lambda s, v: st.display.set_onion(v))
            self.ghosts = dpg.add_input_int(label="ghosts", default_value=st.display.ghosts, width=3 * self.line_h,
                                            min_value=int(GHOSTS.low), max_value=int(GHOSTS.high), min_clamped=True,
                                            max_clamped=True, callback=lambda s, v: st.display.set_ghosts(v))
            with dpg.tooltip(self.ghosts):
                dpg.add_text("outlines of the frames before and after t, with the onion skin on")
        with dpg.group(horizontal=True):  # (rows short enough for the narrowest side panel, MIN_SIZE's)
            self.wireframe = dpg.add_checkbox(label="wireframe (W)", default_value=st.display.wireframe,
                                              callback=lambda s, v: st.display.set_wireframe(v))
            self.side_by_side = dpg.add_checkbox(label="side by side (S)", default_value=st.display.side_by_side,
                                                 callback=lambda s, v: st.display.set_side_by_side(v))
        self.color = dpg.add_radio_button(COLOR_MODES, horizontal=True, default_value=st.display.color,
                                          callback=lambda s, v: st.show_texture() if v == "texture"
                                          else st.display.set_color(v))
        self.measure = dpg.add_combo([m.label for m in MEASURE_INFO.values()], label="measure (M)",
                                     default_value=MEASURE_INFO[st.display.measure].label, width=width,
                                     callback=lambda s, v: st.display.set_measure(MEASURE_BY_LABEL[v]))
        with dpg.group(horizontal=True):
            self.anchor_input = dpg.add_input_text(label="anchor", default_value=format_anchor(st.anchor),
                                                   width=4 * self.line_h, on_enter=True,
                                                   callback=lambda s, v: st.set_anchor_text(v))
            with dpg.tooltip(self.anchor_input):
                dpg.add_text("a vertex (12), several (3,40: one per part) or centroid; Enter pins it")
            dpg.add_button(label="centroid", callback=lambda *a: st.set_anchor_centroid())
            self.undo_button = dpg.add_button(label="undo (U)", callback=lambda *a: st.undo())
            with dpg.tooltip(self.undo_button):
                self.undo_tip = dpg.add_text("")
            self.redo_button = dpg.add_button(label="redo", callback=lambda *a: st.redo())
            with dpg.tooltip(self.redo_button):
                self.redo_tip = dpg.add_text("")
        with dpg.group(horizontal=True):
            self.mirror = dpg.add_combo([MIRROR_LABELS[m] for m in MIRROR_CHOICES], label="mirror (end pose)",
                                        default_value=MIRROR_LABELS[st.mirror], width=width,
                                        callback=lambda s, v: st.set_mirror(MIRROR_BY_LABEL[v]))
            with dpg.tooltip(self.mirror):
                dpg.add_text("auto corrects a mirrored (y-down) end pose; never keeps it as it is; "
                             "flip y / flip x always reflect it. Changing it reloads the pose.")
        self.hover_text = dpg.add_text(HOVER_PROMPT)

    def _loop_chosen(self, sender, label):
        self.state.playback.set_loop_mode({v: k for k, v in LOOP_LABELS.items()}[label])

    def sync(self):
        """Show the state's settings (only when one changed: while playing only t moves)."""
        st = self.state
        pb, d = st.playback, st.display
        settings = (st.mode, st.posing is not None, pb.playing, pb.loop_mode, pb.speed, pb.effective_fps, pb.frames,
                    d.onion, d.ghosts, d.side_by_side, d.wireframe, d.color, d.measure, d.plot_axis, st.anchor,
                    st.mirror, st.undo_available(), st.redo_available(), st.undo_hint(), st.redo_hint(),
                    tuple(self._editing()))
        if settings != self._synced:
            self._synced = settings
            self._sync_controls()

    @property
    def text_inputs(self):
        """The text fields (keys typed there are not shortcuts)."""
        return (self.frames, self.anchor_input)

    @staticmethod
    def _set(item, value):
        if not dpg.is_item_active(item) and dpg.get_value(item) != value:
            dpg.set_value(item, value)


    def _editing(self):
        """The controls being edited now (they keep the user's value until let go)."""
        items = (self.loop_radio, self.speed, self.frames, self.onion, self.ghosts, self.side_by_side, self.wireframe,
                 self.color, self.measure, self.axis_radio, self.anchor_input, self.mirror)
        return (item for item in items if dpg.is_item_active(item))

    def _sync_controls(self):
        """The controls from the state: only what ``settings`` in :meth:`sync` lists
        (a value read here and missing there would show late)."""
        st = self.state
        for mode, button in self.mode_buttons.items():
            dpg.bind_item_theme(button, self.active_theme if mode == st.mode else 0)
        dpg.bind_item_theme(self.pose_button, self.active_theme if st.posing is not None else 0)
        dpg.configure_item(self.play_button, label="Pause (Space)" if st.playback.playing else "Play (Space)")
        self._set(self.loop_radio, LOOP_LABELS[st.playback.loop_mode])
        self._set(self.speed, st.playback.speed)
        dpg.configure_item(self.speed, format=f"%.2fx, {st.playback.effective_fps:.3g} fps")
        self._set(self.frames, st.playback.frames)
        self._set(self.onion, st.display.onion)
        self._set(self.ghosts, st.display.ghosts)
        self._set(self.side_by_side, st.display.side_by_side)
        self._set(self.wireframe, st.display.wireframe)
        self._set(self.color, st.display.color)
        self._set(self.measure, MEASURE_INFO[st.display.measure].label)
        self._set(self.axis_radio, st.display.plot_axis)
        self._set(self.anchor_input, format_anchor(st.anchor))
        self._set(self.mirror, MIRROR_LABELS[st.mirror])
        dpg.configure_item(self.undo_button, enabled=st.undo_available())  # Pose mode's own steps too
        dpg.configure_item(self.redo_button, enabled=st.redo_available())
        dpg.set_value(self.undo_tip, st.undo_hint())
        dpg.set_value(self.redo_tip, st.redo_hint())


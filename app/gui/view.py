"""The Dear PyGui window: draws an :class:`app.state.AppState` and forwards input.

Nothing here decides anything: widgets and keys call state methods, and
each frame the view updates its existing draw items from the state (see
:mod:`app.gui_canvas`). Entry point: :func:`run`, called by ``shapeinterp``
(:mod:`app.cli`).
"""

from __future__ import annotations

import gc
import logging
import time
from collections import deque

import numpy as np

import dearpygui.dearpygui as dpg

from ...core import MEASURE_INFO
from ..limits import FRAMES, PICK_RADIUS_PX, SPEED
from ..picking import triangle_at
from ..playback import LOOP_MODES
from ..display import COLOR_MODES
from ..state import AppState
from .canvas import MeshCanvas
from .canvas_math import Layout, color_lut, color_range
from .dialogs import ErrorDialog, ExportDialog, FileDialogs, HelpOverlay
from .plots import DistortionPlots
from .screen import NoDisplayError, no_display_reason
from .testhooks import TestHooks

__all__ = ["run", "App", "KEY_NAMES", "FrameTimer"]

LOG = logging.getLogger(__name__)
#: Initial viewport size (the layout follows the real size); run(size=...) overrides it.
DEFAULT_SIZE = (1280, 820)
#: Height of one line of widgets for the default font (13 px + padding).
LINE_H = 23
ZOOM_STEP = 1.15
#: Seconds after a modal dialog closes during which canvas clicks are ignored (the closing click).
DIALOG_GRACE_S = 0.3
WARNING_COLOR = (255, 200, 90, 255)
HOVER_PROMPT = "hover a triangle for its values"
LOOP_LABELS = {"once": "once", "loop": "loop", "pingpong": "ping-pong"}


def _key_names():
    names = {getattr(dpg, f"mvKey_{c}"): c.lower() for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ"}
    names.update({
        dpg.mvKey_Spacebar: "space", dpg.mvKey_Left: "left", dpg.mvKey_Right: "right",
        dpg.mvKey_Home: "home", dpg.mvKey_End: "end", dpg.mvKey_F1: "f1", dpg.mvKey_Slash: "/",
        dpg.mvKey_Escape: "escape", dpg.mvKey_Open_Brace: "[", dpg.mvKey_Close_Brace: "]",
    })
    return names


#: Dear PyGui (ImGui) key code -> key name used by AppState.key_down.
KEY_NAMES = _key_names()


class FrameTimer:
    """Rolling statistics of the Python-side work per frame.

    Parameters
    ----------
    window : int
        Number of recent frames averaged.
    log_every : int
        Log the statistics at info level every this many frames (0: never).
    """

    def __init__(self, window=120, log_every=300):
        self._ms = deque(maxlen=window)
        self.log_every = int(log_every)
        self.count = 0

    def add(self, ms):
        """Record one frame's work in milliseconds; logs every ``log_every`` frames."""
        self._ms.append(float(ms))
        self.count += 1
        if self.log_every and self.count % self.log_every == 0:
            LOG.info("frame time: %s", self.summary())

    @property
    def mean(self):
        """float : mean milliseconds over the window (0 if empty)."""
        return float(np.mean(self._ms)) if self._ms else 0.0

    @property
    def worst(self):
        """float : largest milliseconds in the window (0 if empty)."""
        return float(np.max(self._ms)) if self._ms else 0.0

    def summary(self):
        """str : e.g. ``"1.9 ms mean, 3.1 ms max over 120 frames"``."""
        return f"{self.mean:.1f} ms mean, {self.worst:.1f} ms max over {len(self._ms)} frames"



def run(loaded, mesh_path, pose_path, size=None):
    """Open the app window and run until Q or the window is closed.

    Logging is set up by the caller (:func:`app.logs.logging_to_stderr`):
    at info level, one line per state change.

    Parameters
    ----------
    loaded : app.loading.LoadedInput
    mesh_path, pose_path : str or os.PathLike
    size : (int, int), optional
        Initial viewport size.

    Returns
    -------
    int
        Exit code: 0.

    Raises
    ------
    NoDisplayError
        No window can be opened here (checked first: without a display the
        windowing library would abort the process).
    """
    reason = no_display_reason()
    if reason:
        raise NoDisplayError(reason)
    try:
        state = AppState(loaded, mesh_path, pose_path, background=True)
        return App(state, TestHooks.from_env(), size or DEFAULT_SIZE).run()
    finally:
        state = None
        gc.unfreeze()
        gc.collect()


def _freeze_garbage():
    """Move everything alive now out of the garbage collector's sight.

    The draw items' many long-lived lists otherwise make full collections
    take ~20 ms in the middle of playback; frozen objects are not scanned.
    :func:`run` unfreezes and collects at the end.
    """
    gc.collect()
    gc.freeze()


class App:
    """The window of one :class:`AppState`.

    Parameters
    ----------
    state : AppState
    hooks : app.gui_testhooks.TestHooks or None
    size : (int, int)
        Initial viewport size.
    line_h : int
        Height of one widget line, from which the layout is derived.
    headless : bool
        Build the widgets without ever showing a viewport (benchmarks).
    """

    def __init__(self, state, hooks=None, size=DEFAULT_SIZE, line_h=LINE_H, headless=False):
        self.state = state
        self.headless = bool(headless)
        self.hooks = hooks
        self.line_h = int(line_h)
        self.size = (int(size[0]), int(size[1]))
        self.layout = Layout.from_viewport(*self.size, self.line_h)
        self.timer = FrameTimer()
        self._seen = None
        self._mesh_key = None
        self._scale_key = None
        self._mouse = None
        self._drag_from = None
        self._hover_key = None
        self._hover_face = None
        self._transform_dirty = False
        self._dialog_until = 0.0
        self._resized = not headless  # lay out from the real client size on the first frame
        self._title = None
        dpg.create_context()
        self._build()

    # ------------------------------------------------------------------ building

    def _build(self):
        lay, st = self.layout, self.state
        with dpg.colormap_registry():
            self.colormap = dpg.add_colormap([list(map(int, c)) for c in color_lut()[:-1]], qualitative=False)
        with dpg.window(no_title_bar=True, no_move=True, no_resize=True, no_scrollbar=True) as self.window:
            self._menu()
            with dpg.group(horizontal=True):
                self.canvas_group = dpg.add_group()
                self.canvas = MeshCanvas(self.canvas_group, lay.canvas_w, lay.canvas_h)
                with dpg.group() as self.scale_group:
                    # keeps the column as wide when the scale is hidden (plain colors): nothing moves
                    self.scale_spacer = dpg.add_spacer(width=lay.scale_w, height=0)
                    self.scale_title = dpg.add_text("", wrap=lay.scale_w)
                    self.scale = dpg.add_colormap_scale(colormap=self.colormap, width=lay.scale_w,
                                                        height=lay.canvas_h - 3 * self.line_h, format="%.2f")
                    self.inverted_text = dpg.add_text("inverted", color=(230, 30, 60, 255))
                with dpg.child_window(width=lay.side_w, height=lay.canvas_h, border=False) as self.side:
                    self._controls()
                    self.plots = DistortionPlots(self.side, lay.plot_h, st.playback.set_t)
            with dpg.group(horizontal=True):
                self.timeline = dpg.add_slider_int(label="", min_value=0, max_value=st.playback.frames - 1, width=-110,
                                                   format="frame %d", callback=lambda s, v: st.playback.set_frame(v))
                self.t_text = dpg.add_text("t = 0.000")
            self.status = dpg.add_text("")
            with dpg.group(horizontal=True):
                self.dismiss_button = dpg.add_button(label="dismiss (Esc)", show=False,
                                                     callback=lambda *a: st.dismiss_warnings())
                self.warning = dpg.add_text("", color=WARNING_COLOR, wrap=0)
        self.files = FileDialogs(st, int(self.size[0] * 0.7), int(self.size[1] * 0.7))
        self.error_dialog = ErrorDialog(st, int(self.size[0] * 0.6))
        self.help = HelpOverlay(st)
        self.export = ExportDialog(st, int(self.size[0] * 0.45))
        self._handlers()

    def _menu(self):
        st = self.state
        with dpg.menu_bar():
            with dpg.menu(label="File"):
                dpg.add_menu_item(label="Open mesh and pose...", shortcut="Ctrl+O",
                                  callback=lambda *a: self.files.open_mesh())
                dpg.add_menu_item(label="Open pose...", shortcut="Ctrl+P", callback=lambda *a: self.files.open_pose())
                dpg.add_menu_item(label="Export...", shortcut="E", callback=lambda *a: st.open_export())
                dpg.add_separator()
                dpg.add_menu_item(label="Quit", shortcut="Q", callback=lambda *a: st.quit())
            with dpg.menu(label="View"):
                dpg.add_menu_item(label="Onion skin", shortcut="O", callback=lambda *a: st.display.toggle_onion())
                dpg.add_menu_item(label="Fit to canvas", shortcut="F", callback=lambda *a: st.fit())
            with dpg.menu(label="Help"):
                dpg.add_menu_item(label="Keyboard shortcuts", shortcut="F1", callback=lambda *a: st.toggle_help())

    def _controls(self):
        st = self.state
        with dpg.group(horizontal=True):
            dpg.add_button(label="Linear (Z)", callback=lambda *a: st.set_linear())
            dpg.add_button(label="ARAP (X)", callback=lambda *a: st.set_arap())
            dpg.add_button(label="Reset t (R)", callback=lambda *a: st.playback.reset_t())
            dpg.add_button(label="Quit (Q)", callback=lambda *a: st.quit())
        self.mode_text = dpg.add_text("")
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
        self.speed = dpg.add_slider_float(label="speed", min_value=SPEED.low, max_value=SPEED.high, default_value=st.playback.speed,
                                          format="%.2fx", width=width,
                                          callback=lambda s, v: st.playback.set_speed(v))
        self.frames = dpg.add_input_int(label="frames", default_value=st.playback.frames, min_value=FRAMES.low, min_clamped=True,
                                        width=width, on_enter=True, callback=lambda s, v: st.playback.set_frames(v))
        with dpg.group(horizontal=True):
            self.onion = dpg.add_checkbox(label="onion skin (O)", default_value=st.display.onion,
                                          callback=lambda s, v: st.display.set_onion(v))
            self.color = dpg.add_radio_button(COLOR_MODES, horizontal=True, default_value=st.display.color,
                                                  callback=lambda s, v: st.display.set_color(v))
        self.measure = dpg.add_combo(list(MEASURE_INFO), label="measure (M)", default_value=st.display.measure, width=width,
                                     callback=lambda s, v: st.display.set_measure(v))
        with dpg.group(horizontal=True):
            self.anchor_input = dpg.add_input_int(label="anchor", default_value=0, width=5 * self.line_h,
                                                  on_enter=True, callback=lambda s, v: st.set_anchor(v))
            self.centroid = dpg.add_checkbox(label="centroid", callback=self._centroid_chosen)
            self.undo_button = dpg.add_button(label="undo", callback=lambda *a: st.undo_anchor())
            self.redo_button = dpg.add_button(label="redo", callback=lambda *a: st.redo_anchor())
        self.hover_text = dpg.add_text(HOVER_PROMPT)

    def _loop_chosen(self, sender, label):
        self.state.playback.set_loop_mode({v: k for k, v in LOOP_LABELS.items()}[label])

    def _centroid_chosen(self, sender, on):
        st = self.state
        if on:
            st.set_anchor_centroid()
        else:
            st.set_anchor(int(dpg.get_value(self.anchor_input)))

    def _handlers(self):
        with dpg.handler_registry():
            dpg.add_key_press_handler(dpg.mvKey_None, callback=self._key_pressed)
            dpg.add_key_release_handler(dpg.mvKey_None, callback=self._key_released)
            dpg.add_mouse_wheel_handler(callback=self._wheel)
            dpg.add_mouse_click_handler(button=dpg.mvMouseButton_Left, callback=self._clicked)

    # ------------------------------------------------------------------ input

    @staticmethod
    def _modifier(*keys):
        """A modifier is part of this key's chord if it is down, or was released in this same frame.

        ImGui applies a burst of events one frame at a time per key only, so
        the modifier's release can arrive in the frame of the key's press
        (``xdotool key ctrl+o``); it still belongs to the chord.
        """
        return any(dpg.is_key_down(k) or dpg.is_key_released(k) for k in keys)

    def _key_pressed(self, sender, code):
        name = KEY_NAMES.get(code)
        if name is None:
            return
        if self._modifier(dpg.mvKey_LControl, dpg.mvKey_RControl):
            name = "ctrl+" + name
        elif self._modifier(dpg.mvKey_LShift, dpg.mvKey_RShift):
            name = "shift+" + name
        self.state.key_down(name, typing=self._typing())

    def _typing(self):
        """True while a text field is being edited or a file dialog is open."""
        return any(dpg.is_item_active(item) for item in self._text_inputs()) or self.files.visible()

    def _text_inputs(self):
        return (self.frames, self.anchor_input, *self.export.text_inputs)

    def _key_released(self, sender, code):
        name = KEY_NAMES.get(code)
        if name is not None:
            self.state.key_up(name)

    def _canvas_mouse(self):
        """Mouse position in canvas pixels, and whether the canvas is under it."""
        mouse = np.array(dpg.get_mouse_pos(local=False), dtype=np.float64)
        origin = np.array(dpg.get_item_rect_min(self.canvas.drawlist), dtype=np.float64)
        return mouse - origin, dpg.is_item_hovered(self.canvas.drawlist)

    def _wheel(self, sender, delta):
        local, hovered = self._canvas_mouse()
        if hovered:
            self.canvas.transform.zoom_at(local, ZOOM_STEP ** float(delta))
            self._view_changed()

    def _clicked(self, sender, button):
        local, hovered = self._canvas_mouse()
        if hovered and time.perf_counter() > self._dialog_until:
            self.state.pick_anchor(local, self.canvas.transform.world_to_screen, PICK_RADIUS_PX)

    def _poll_mouse(self):
        """Pan with right or middle drag; hover a triangle."""
        local, hovered = self._canvas_mouse()
        dragging = dpg.is_mouse_button_down(dpg.mvMouseButton_Right) or \
            dpg.is_mouse_button_down(dpg.mvMouseButton_Middle)
        if dragging and (self._drag_from is not None or hovered):
            if self._drag_from is not None:
                delta = local - self._drag_from
                if np.any(delta):
                    self.canvas.transform.pan(*delta)
                    self._view_changed()
            self._drag_from = local
        else:
            self._drag_from = None
        self._mouse = local if hovered else None

    def _poll_dialogs(self):
        """Open pending dialogs; clicks reach the canvas only a moment after every modal closed."""
        self.files.poll()
        if self.files.visible() or self.error_dialog.visible:
            self._dialog_until = time.perf_counter() + DIALOG_GRACE_S

    def _view_changed(self):
        """Zoom or pan: apply the transform with the next update (with any fill repaint)."""
        self._transform_dirty = True
        self._seen = None

    def _on_resize(self, *args):
        self._resized = True

    # ------------------------------------------------------------------ per frame

    def _relayout(self):
        w, h = dpg.get_viewport_client_width(), dpg.get_viewport_client_height()
        if w <= 0 or h <= 0:
            return
        self.size = (w, h)
        lay = self.layout = Layout.from_viewport(w, h, self.line_h)
        self.canvas.resize(lay.canvas_w, lay.canvas_h)
        dpg.configure_item(self.scale, width=lay.scale_w, height=lay.canvas_h - 3 * self.line_h)
        dpg.configure_item(self.side, width=lay.side_w, height=lay.canvas_h)
        for plot in (self.plots.triangle_plot, self.plots.summary_plot):
            dpg.configure_item(plot, height=lay.plot_h)
        self.state.fit()

    def update(self):
        """Bring every widget and draw item up to date with the state.

        Returns
        -------
        float or None
            Milliseconds of Python work, or None if nothing changed.
        """
        st = self.state
        if self._resized:
            self._resized = False
            self._relayout()
        hover_key = None if self._mouse is None else (tuple(self._mouse), st.version)
        if st.version == self._seen and hover_key == self._hover_key:
            return None
        start = time.perf_counter()
        built = False
        if self._seen != st.version:
            built = self._draw()
        self._hover(hover_key)
        return None if built else (time.perf_counter() - start) * 1000.0

    def _draw(self):
        """Update everything from the state; True if a new mesh was built (not timed)."""
        st = self.state
        version = st.version  # a background summary may bump it while drawing
        mesh_key = (id(st.mesh), id(st.Q))
        built = mesh_key != self._mesh_key
        if built:
            self._mesh_key = mesh_key
            self.canvas.build(st)
            self.plots.build(st)
            _freeze_garbage()
        if st.export_dialog_requested:
            st.export_dialog_requested = False
            self.export.open()
        if st.open_requested is not None:
            kind, st.open_requested = st.open_requested, None
            self.files.open_mesh() if kind == "mesh" else self.files.open_pose()
        if st.fit_requested:
            st.fit_requested = False
            self.canvas.fit(*st.bounds())
        frame = st.frame()
        low, high = color_range(st.display.measure, st.summaries())
        self.canvas.update(st, frame, low, high)
        self.plots.update(st, frame, low, high)
        self._update_scale(low, high)
        if self._transform_dirty:
            self._transform_dirty = False
            self.canvas.apply_transform()
        self._sync_widgets()
        self._seen = version
        return built

    def _update_scale(self, low, high):
        st = self.state
        key = (st.display.color, st.display.measure, low, high)
        if key == self._scale_key:
            return
        self._scale_key = key
        distortion = st.display.color == "distortion"
        width = dpg.get_item_rect_size(self.scale)[0] if dpg.is_item_shown(self.scale) else 0
        if width > 0:  # the scale's drawn width, labels included, holds the column while it is hidden
            dpg.configure_item(self.scale_spacer, width=int(width))
        dpg.configure_item(self.scale, min_scale=low, max_scale=high, show=distortion)
        dpg.configure_item(self.inverted_text, show=distortion)
        dpg.set_value(self.scale_title, MEASURE_INFO[st.display.measure].label if distortion else "plain colors")

    def _set(self, item, value):
        if not dpg.is_item_active(item) and dpg.get_value(item) != value:
            dpg.set_value(item, value)

    def _sync_widgets(self):
        st = self.state
        title = st.title()
        if title != self._title and not self.headless:
            self._title = title
            dpg.set_viewport_title(title)
        dpg.configure_item(self.timeline, max_value=st.playback.frames - 1)
        self._set(self.timeline, st.playback.frame_index)
        dpg.set_value(self.t_text, f"t = {st.playback.t:.3f}")
        dpg.set_value(self.mode_text, f"mode: {st.mode_label()}    anchor: {st.anchor_label()}")
        dpg.configure_item(self.play_button, label="Pause (Space)" if st.playback.playing else "Play (Space)")
        self._set(self.loop_radio, LOOP_LABELS[st.playback.loop_mode])
        self._set(self.speed, st.playback.speed)
        dpg.configure_item(self.speed, format=f"%.2fx, {st.playback.effective_fps:.3g} fps")
        self._set(self.frames, st.playback.frames)
        self._set(self.onion, st.display.onion)
        self._set(self.color, st.display.color)
        self._set(self.measure, st.display.measure)
        self._set(self.centroid, st.anchor == "centroid")
        if isinstance(st.anchor, int):
            self._set(self.anchor_input, st.anchor)
        dpg.configure_item(self.undo_button, enabled=st.history.can_undo)
        dpg.configure_item(self.redo_button, enabled=st.history.can_redo)
        dpg.set_value(self.status, st.status_line(self.timer.mean))
        outline = self.canvas.outline_only
        notes = [st.warning_line()] + ([f"{st.n_faces} triangles (over {self.canvas.item_budget}): "
                                         "fast fill without wireframe, no hover"] if outline else [])
        dpg.set_value(self.warning, "; ".join(n for n in notes if n))
        dpg.configure_item(self.dismiss_button, show=bool(st.warning_line()))

    def _hover(self, hover_key):
        if hover_key == self._hover_key:
            return
        self._hover_key = hover_key
        st = self.state
        frame = st.frame()
        face = None
        if self._mouse is not None and not self.canvas.outline_only:
            world = self.canvas.transform.screen_to_world(self._mouse)
            face = triangle_at(frame.X, st.mesh.faces, world)
        lines = []
        if face is not None:
            d = frame.distortion
            values = {m.name: f"{m.label} {d.measure(m.name)[face]:.3f}" for m in MEASURE_INFO.values()}
            inverted = ["inverted"] if d.inverted[face] else []
            lines = [f"triangle {face}", *values.values(), *inverted]  # the tooltip: every measure
            dpg.set_value(self.hover_text, ", ".join([f"triangle {face}: {values[st.display.measure]}", *inverted]))
        else:  # nothing under the cursor: no stale values
            dpg.set_value(self.hover_text, HOVER_PROMPT)
        self._hover_face = face
        self.canvas.show_hover(frame.X, face, self._mouse, lines)

    def snapshot(self):
        """dict : what tests read: canvas rectangle and transform, and the state."""
        st = self.state
        rect = dpg.get_item_rect_min(self.canvas.drawlist)
        return {
            "canvas_min": list(rect), "canvas_size": [self.canvas.width, self.canvas.height],
            "transform": self.canvas.transform.as_dict(), "viewport": list(self.size),
            "mode": st.mode, "t": st.playback.t, "frame": st.playback.frame_index, "frames": st.playback.frames,
            "anchor": st.anchor, "onion": st.display.onion, "color": st.display.color, "measure": st.display.measure,
            "playing": st.playback.playing, "loop_mode": st.playback.loop_mode, "speed": st.playback.speed,
            "error": st.error, "help": st.help_visible, "mesh": st.mesh_path, "pose": st.pose_path,
            "n_faces": st.n_faces, "title": st.title(), "warnings": st.warning_line(),
            "outline_only": self.canvas.outline_only,
            "summaries": st.summaries() is not None, "frame_ms": self.timer.mean,
            "summary_title": dpg.get_item_configuration(self.plots.summary_plot)["label"],
            "widgets": self._widget_rects(), "file_dialog": self.files.shown(),
            "export": None if st.export_task is None else st.export_task.message(),
            "texts": {"frames": str(dpg.get_value(self.frames)), "anchor": str(dpg.get_value(self.anchor_input)),
                      "export_out": str(dpg.get_value(self.export.out))},
            "hover": self._hover_face, "hover_text": dpg.get_value(self.hover_text), "mouse": None if self._mouse is None else self._mouse.tolist(),
        }

    def _widget_rects(self):
        """Window-pixel centres of the widgets tests click or type into."""
        items = {"frames": self.frames, "anchor": self.anchor_input, "export_out": self.export.out,
                 "export_start": self.export.start_button, "export_cancel": self.export.cancel_button,
                 "export_frames_note": self.export.message}
        rects = {}
        for name, item in items.items():
            if dpg.is_item_visible(item):
                (x, y), (w, h) = dpg.get_item_rect_min(item), dpg.get_item_rect_size(item)
                rects[name] = [x + w / 2, y + h / 2]
        return rects

    # ------------------------------------------------------------------ main loop

    def close(self):
        """Destroy the Dear PyGui context (after :meth:`run` or headless use)."""
        dpg.destroy_context()

    def run(self):
        """Show the viewport and loop until quit; returns the exit code 0."""
        st = self.state
        dpg.create_viewport(title=st.title(), width=self.size[0], height=self.size[1])
        dpg.set_viewport_resize_callback(self._on_resize)
        dpg.setup_dearpygui()
        dpg.show_viewport()
        dpg.set_primary_window(self.window, True)
        last = time.perf_counter()
        try:
            while dpg.is_dearpygui_running() and not st.quit_requested:
                now = time.perf_counter()
                st.playback.tick(min(now - last, 0.25))
                last = now
                self._poll_mouse()
                self._poll_dialogs()
                st.poll_export()
                self.export.update()
                if self.files.settled():
                    self.error_dialog.update(*self.size)
                self.help.update(*self.size)
                ms = self.update()
                if ms is not None:
                    self.timer.add(ms)
                if self.hooks is not None:
                    self.hooks.after_frame(self)
                dpg.render_dearpygui_frame()
        finally:
            st.cancel_export()
            if st.export_task is not None:
                st.export_task.wait(2.0)
            self.close()
        LOG.info("closed")
        return 0

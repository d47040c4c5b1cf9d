"""The Dear PyGui window: draws an :class:`app.state.AppState` and forwards input.

Nothing here decides anything: widgets and keys call state methods, and
each frame the view updates its existing draw items from the state (see
:mod:`app.gui_canvas`). Entry point: :func:`run`, called by ``shapeinterp``
(:mod:`app.cli`).
"""

from __future__ import annotations

import gc
import hashlib
import logging
import threading
import time
from collections import deque
from pathlib import Path

import numpy as np

import dearpygui.dearpygui as dpg

from ...core import MEASURE_INFO, METHOD_LABELS, MIRROR_CHOICES, format_anchor
from ...core.errors import display_path
from ..keys import MENUS, resolve, shortcut_for
from ..limits import FRAMES, GHOSTS, PICK_RADIUS_PX, SPEED
from ..picking import triangle_at
from ..playback import LOOP_MODES
from ..raster import warm_fill
from ..display import COLOR_MODES, PLOT_AXES
from ..recent import RecentFiles
from ..state import AppState
from .canvas import MeshCanvas
from .canvas_math import Layout, focus_box
from .legend import ColorLegend
from .timeline import KeyPanel, KeyStrip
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
DISABLED_TEXT = (115, 115, 115, 255)
#: Smallest window: at it, everything is on screen (the side panel scrolls).
MIN_SIZE = (800, 560)
#: Height of the warnings box, in lines (it scrolls when they are longer).
WARNING_LINES = 2
#: Room right of the timeline for the time text; height of the key strip above it.
TIME_TEXT_W = 130
KEY_STRIP_H = 14
#: Modifier keys, and the frames after its release that a modifier still makes a chord.
MODIFIER_KEYS = (dpg.mvKey_LControl, dpg.mvKey_RControl, dpg.mvKey_LShift, dpg.mvKey_RShift)
CHORD_FRAMES = 2
#: Width of the export dialog.
EXPORT_WIDTH = 520
ACTIVE_BUTTON = (40, 110, 190, 255)
DISABLED_BUTTON = (45, 45, 48, 255)
HOVER_PROMPT = "hover a triangle for its values"
LOOP_LABELS = {"once": "once", "loop": "loop", "pingpong": "ping-pong"}
MEASURE_BY_LABEL = {m.label: name for name, m in MEASURE_INFO.items()}
MIRROR_LABELS = {"auto": "auto", "never": "never", "flip-y": "flip y", "flip-x": "flip x"}
MIRROR_BY_LABEL = {v: k for k, v in MIRROR_LABELS.items()}


def _key_names():
    names = {getattr(dpg, f"mvKey_{c}"): c.lower() for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ"}
    names.update({
        dpg.mvKey_Spacebar: "space", dpg.mvKey_Left: "left", dpg.mvKey_Right: "right",
        dpg.mvKey_Home: "home", dpg.mvKey_End: "end", dpg.mvKey_F1: "f1", dpg.mvKey_Slash: "/",
        dpg.mvKey_Escape: "escape", dpg.mvKey_Open_Brace: "[", dpg.mvKey_Close_Brace: "]",
        # Dear PyGui 2 has no constants for ImGui's PageUp / PageDown (its mvKey_Prior / mvKey_Next are
        # the old Win32 codes); in ImGuiKey they come just before Home.
        dpg.mvKey_Home - 2: "pageup", dpg.mvKey_Home - 1: "pagedown", dpg.mvKey_Delete: "delete",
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



def run(loaded, mesh_path, pose_path, size=None, mirror="auto", scene=None):
    """Open the app window and run until Q or the window is closed.

    Logging is set up by the caller (:func:`app.logs.logging_to_stderr`):
    at info level, one line per state change.

    Parameters
    ----------
    loaded : app.loading.LoadedInput
    mesh_path, pose_path : str or os.PathLike
    size : (int, int), optional
        Initial viewport size.
    mirror : str
        The mirror choice ``loaded`` was read with.
    scene : str or os.PathLike, optional
        A scene file to open instead (checked by the caller).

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
        state = AppState(loaded, mesh_path, pose_path, background=True, mirror=mirror, recent=RecentFiles())
        if scene is not None:
            state.open_scene(scene)
        return App(state, TestHooks.from_env(), size or DEFAULT_SIZE).run()
    finally:
        state = None
        gc.unfreeze()
        gc.collect()


def edge_error(mesh, X):
    """float : largest relative change of an edge's length from the rest mesh (tests read it)."""
    E = np.unique(np.sort(mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
    rest = np.linalg.norm(mesh.vertices[E[:, 0]] - mesh.vertices[E[:, 1]], axis=1)
    now = np.linalg.norm(X[E[:, 0]] - X[E[:, 1]], axis=1)
    return float(np.max(np.abs(now / rest - 1.0)))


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
        self._mouse = None
        self._drag_from = None
        self._hover_key = None
        self._hover_face = None
        self._transform_dirty = False
        self._dialog_until = 0.0
        self._resized = not headless  # lay out from the real client size on the first frame
        self._title = None
        self._laid_out_controls = None
        self._side_by_side = False
        self._pose_drag = self._pose_last = self._box_from = None
        self._pose_settled = True
        self._edge_cache = None
        self._modifier_seen = {}
        self._synced = None  # the settings the controls show
        dpg.create_context()
        self._build()

    # ------------------------------------------------------------------ building

    def _build(self):
        lay, st = self.layout, self.state
        with dpg.window(no_title_bar=True, no_move=True, no_resize=True, no_scrollbar=True) as self.window:
            self._menu()
            with dpg.group(horizontal=True) as row:
                self.canvas_group = dpg.add_group()
                self.canvas = MeshCanvas(self.canvas_group, lay.canvas_w, lay.canvas_h)
                self.legend = ColorLegend(row, lay.scale_w, lay.canvas_h, self.line_h)
                with dpg.child_window(width=lay.side_w, height=lay.canvas_h, border=False) as self.side:
                    with dpg.group() as self.controls_group:
                        self._controls()
                        self.key_panel = KeyPanel(st, self.line_h)
                    self.plots = DistortionPlots(self.side, lay.plot_h, st.set_time,
                                                 axis_choice=(PLOT_AXES, st.display.set_plot_axis))
            self.key_strip = KeyStrip(self.window, self.size[0] - TIME_TEXT_W, KEY_STRIP_H)
            with dpg.group(horizontal=True):
                self.timeline = dpg.add_slider_int(label="", min_value=0, max_value=st.playback.frames - 1,
                                                   width=-TIME_TEXT_W + 10, format="frame %d",
                                                   callback=lambda s, v: st.playback.set_frame(v))
                self.t_text = dpg.add_text("t = 0.000")
            self.status = dpg.add_text("")
            with dpg.child_window(height=WARNING_LINES * self.line_h - 6, border=False) as self.warning_box, \
                    dpg.group(horizontal=True):
                self.dismiss_button = dpg.add_button(label="dismiss (Esc)", show=False,
                                                     callback=lambda *a: st.dismiss_warnings())
                self.inverted_button = dpg.add_button(label="show inverted (I)", show=False,
                                                      callback=lambda *a: st.focus_inverted())
                self.warning = dpg.add_text("", color=WARNING_COLOR, wrap=0)
        with dpg.theme() as self.theme:  # disabled buttons (undo with nothing to undo) look disabled
            with dpg.theme_component(dpg.mvButton, enabled_state=False):
                dpg.add_theme_color(dpg.mvThemeCol_Text, DISABLED_TEXT)
                dpg.add_theme_color(dpg.mvThemeCol_Button, DISABLED_BUTTON)
                dpg.add_theme_color(dpg.mvThemeCol_ButtonHovered, DISABLED_BUTTON)
                dpg.add_theme_color(dpg.mvThemeCol_ButtonActive, DISABLED_BUTTON)
        dpg.bind_theme(self.theme)
        with dpg.theme() as self.active_theme:  # the method shown
            with dpg.theme_component(dpg.mvButton):
                dpg.add_theme_color(dpg.mvThemeCol_Button, ACTIVE_BUTTON)
        self.files = FileDialogs(st, int(self.size[0] * 0.7), int(self.size[1] * 0.7))
        self.error_dialog = ErrorDialog(st, int(self.size[0] * 0.6))
        self.help = HelpOverlay(st)
        self.export = ExportDialog(st, EXPORT_WIDTH, self.line_h)
        self._handlers()

    def _menu(self):
        with dpg.menu_bar():
            for title, entries in MENUS:
                with dpg.menu(label=title):
                    for entry in entries:
                        if entry == "-":
                            dpg.add_separator()
                        elif entry == "recent":
                            self.recent_menu = dpg.add_menu(label="Open recent")
                        else:
                            label, action, args = entry
                            dpg.add_menu_item(label=label, shortcut=shortcut_for(action, args),
                                              callback=self._menu_action, user_data=(action, args))
        self._recent_shown = None

    def _menu_action(self, sender, app_data, user_data):
        action, args = user_data
        resolve(self.state, action)(*args)

    def _update_recent(self):
        """Rebuild File > Open recent when the list changed."""
        recent = self.state.recent
        entries = tuple(recent.entries) if recent is not None else ()
        if entries == self._recent_shown:
            return
        self._recent_shown = entries
        dpg.delete_item(self.recent_menu, children_only=True)
        if not entries:
            dpg.add_menu_item(label="(none yet)", enabled=False, parent=self.recent_menu)
        for i, (mesh, pose) in enumerate(entries):
            dpg.add_menu_item(label=f"{display_path(Path(mesh).name)} + {display_path(Path(pose).name)}",
                              parent=self.recent_menu, user_data=i,
                              callback=lambda s, a, i: self.state.open_recent(i))

    def _controls(self):
        st = self.state
        with dpg.group(horizontal=True):
            self.mode_buttons = {"linear": dpg.add_button(label="Linear (Z)", callback=lambda *a: st.set_linear()),
                                 "arap": dpg.add_button(label="ARAP (X)", callback=lambda *a: st.set_arap())}
            dpg.add_button(label="Reset t (R)", callback=lambda *a: st.playback.reset_t())
            self.quit_button = dpg.add_button(label="Quit (Q)", callback=lambda *a: st.quit())
        with dpg.group(horizontal=True):
            self.pose_button = dpg.add_button(label="Pose (P)", callback=lambda *a: st.toggle_pose_mode())
            with dpg.tooltip(self.pose_button):
                dpg.add_text("click a vertex to pin it, drag pins to pose, Shift-drag a box for a rigid region, "
                             "right-click a pin to remove it")
            dpg.add_button(label="Set key (K)", callback=lambda *a: st.set_key_from_pose())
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
            self.wireframe = dpg.add_checkbox(label="wireframe (W)", default_value=st.display.wireframe,
                                              callback=lambda s, v: st.display.set_wireframe(v))
        with dpg.group(horizontal=True):
            self.color = dpg.add_radio_button(COLOR_MODES, horizontal=True, default_value=st.display.color,
                                              callback=lambda s, v: st.show_texture() if v == "texture"
                                              else st.display.set_color(v))
            self.side_by_side = dpg.add_checkbox(label="side by side (S)", default_value=st.display.side_by_side,
                                                 callback=lambda s, v: st.display.set_side_by_side(v))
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

    def _handlers(self):
        with dpg.handler_registry():
            dpg.add_key_press_handler(dpg.mvKey_None, callback=self._key_pressed)
            dpg.add_key_release_handler(dpg.mvKey_None, callback=self._key_released)
            dpg.add_mouse_wheel_handler(callback=self._wheel)
            dpg.add_mouse_click_handler(button=dpg.mvMouseButton_Left, callback=self._clicked)
            dpg.add_mouse_click_handler(button=dpg.mvMouseButton_Right, callback=self._right_clicked)

    # ------------------------------------------------------------------ input

    def _modifier(self, *keys):
        """A modifier is part of this key's chord if it is down, or was down in the last frame or two.

        ImGui applies a burst of events one frame at a time per key only, so
        the modifier's release can arrive in the frame of the key's press, or
        before it (``xdotool key ctrl+o``); it still belongs to the chord.
        """
        frame = dpg.get_frame_count()
        return any(dpg.is_key_down(k) or dpg.is_key_released(k) or frame - self._modifier_seen.get(k, -99) <= CHORD_FRAMES
                   for k in keys)

    def _poll_modifiers(self):
        """Per frame: remember the last frame each modifier was down (see :meth:`_modifier`)."""
        frame = dpg.get_frame_count()
        for k in MODIFIER_KEYS:
            if dpg.is_key_down(k) or dpg.is_key_released(k):
                self._modifier_seen[k] = frame

    def _key_pressed(self, sender, code):
        name = KEY_NAMES.get(code)
        if name is None:
            LOG.debug("key code %s: no action", code)
            return
        if name == "escape" and (self.files.visible() or self.export.browsing()):  # Esc cancels a file dialog
            self.files.close()
            self.export.close_browser()
            return
        if self._modifier(dpg.mvKey_LControl, dpg.mvKey_RControl):
            name = "ctrl+" + name
        elif self._modifier(dpg.mvKey_LShift, dpg.mvKey_RShift):
            name = "shift+" + name
        self.state.key_down(name, typing=self._typing())

    def _typing(self):
        """True while a text field is being edited or a file dialog is open."""
        return any(dpg.is_item_active(item) for item in self._text_inputs()) or self.files.visible() or \
            self.export.browsing()

    def _text_inputs(self):
        return (self.frames, self.anchor_input, self.key_panel.time, *self.export.text_inputs)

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
            self.view_changed()

    def _clicked(self, sender, button):
        if dpg.is_item_hovered(self.key_strip.drawlist):  # a key marker: select that key
            x = dpg.get_mouse_pos(local=False)[0] - dpg.get_item_rect_min(self.key_strip.drawlist)[0]
            k = self.key_strip.key_under(self.state, x)
            if k is not None:
                self.state.select_key(k)
            return
        local, hovered = self._canvas_mouse()
        if not hovered or time.perf_counter() <= self._dialog_until:
            return
        editor, w2s = self.state.posing, self.canvas.transform.world_to_screen
        if editor is None:
            self.state.pick_anchor(local, w2s, PICK_RADIUS_PX)
            return
        k = editor.handle_at(local, w2s)
        if k is not None:  # a pin: drag it (followed in _poll_pose)
            editor.begin_drag(k)
            self._pose_drag = k
        elif self._modifier(dpg.mvKey_LShift, dpg.mvKey_RShift):  # a box of vertices: one region handle
            self._box_from = local
        else:
            editor.add_handle(local, w2s)
        self.state.pose_changed()

    def _right_clicked(self, sender, button):
        """Pose mode: a right click on a pin removes its handle."""
        editor = self.state.posing
        local, hovered = self._canvas_mouse()
        if editor is not None and hovered:
            k = editor.handle_at(local, self.canvas.transform.world_to_screen)
            if k is not None:
                editor.remove_handle(k)
                self.state.pose_changed()

    def _poll_pose(self):
        """Pose mode: follow a dragged pin or a Shift box while the left button is down; finish on release."""
        editor = self.state.posing
        if editor is None:
            self._pose_drag = self._box_from = None
            self.canvas.show_box(None, None)
            return
        local, _ = self._canvas_mouse()
        down = dpg.is_mouse_button_down(dpg.mvMouseButton_Left)
        if self._pose_drag is not None:
            if down:
                world = self.canvas.transform.screen_to_world(local)
                if self._pose_last is None or np.any(world != self._pose_last):
                    editor.drag_to(world)
                    self._pose_last, self._pose_settled = world, False
                    self.state.pose_changed()
                elif not self._pose_settled:  # the pin rests: the pose goes on converging, a step a frame
                    self._pose_settled = editor.refine()
                    self.state.pose_changed()
            else:
                editor.end_drag()
                self._pose_drag = self._pose_last = None
                self.state.pose_changed()
        if self._box_from is not None:
            if down:
                self.canvas.show_box(self._box_from, local)
            else:
                editor.add_region_in_box(self._box_from, local, self.canvas.transform.world_to_screen)
                self._box_from = None
                self.canvas.show_box(None, None)
                self.state.pose_changed()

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
                    self.view_changed()
            self._drag_from = local
        else:
            self._drag_from = None
        self._mouse = local if hovered else None

    def _poll_dialogs(self):
        """Open pending dialogs; clicks reach the canvas only a moment after every modal closed."""
        self.files.poll()
        if self.files.visible() or self.error_dialog.visible:
            self._dialog_until = time.perf_counter() + DIALOG_GRACE_S

    def view_changed(self):
        """Zoom or pan: apply the transform with the next update (with any fill repaint)."""
        self._transform_dirty = True
        self._seen = None

    def _on_resize(self, *args):
        self._resized = True

    # ------------------------------------------------------------------ per frame

    def _controls_height(self):
        """Drawn height of the controls above the plots (None before the first frame)."""
        h = dpg.get_item_rect_size(self.controls_group)[1]
        return int(h) if h > 0 else None

    def _relayout(self):
        w, h = dpg.get_viewport_client_width(), dpg.get_viewport_client_height()
        if w <= 0 or h <= 0:
            return
        if not self.headless and (w < MIN_SIZE[0] or h < MIN_SIZE[1]):  # no window manager enforces the minimum
            dpg.set_viewport_width(max(w, MIN_SIZE[0]))
            dpg.set_viewport_height(max(h, MIN_SIZE[1]))
            self._resized = True
            return
        self.size = (w, h)
        self._laid_out_controls = self._controls_height()
        lay = self.layout = Layout.from_viewport(w, h, self.line_h, self._laid_out_controls)
        self.canvas.resize(lay.canvas_w, lay.canvas_h)
        self.legend.resize(lay.scale_w, lay.canvas_h)
        self.key_strip.resize(w - TIME_TEXT_W)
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
        self.canvas.flush()  # what the last frame deferred, whether or not this one changes
        if not self.headless and self._controls_height() != self._laid_out_controls:
            self._resized = True  # the controls' real height is known a frame after they are built
        if self._resized:
            self._resized = False
            self._relayout()
        if self._mouse is not None:
            hover_key = (tuple(self._mouse), st.version)
        else:  # no cursor on the canvas: the bar hovered in the plot, else the focused inverted triangle
            face = self.plots.hovered_triangle
            face = st.focus_face if face is None else face
            hover_key = None if face is None else (None, face, st.version)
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
        if st.open_requested is not None:
            kind, st.open_requested = st.open_requested, None
            self.files.open(kind)
        if st.fit_requested:
            st.fit_requested = False
            self.canvas.fit(*st.bounds())
        if st.focus_requested and st.focus_face is not None:
            st.focus_requested = False
            self.canvas.fit(*focus_box(st.frame().X, st.mesh.faces, st.focus_face, st.bounds()))
        frame = st.frame()
        if st.display.side_by_side != self._side_by_side:  # twice as wide, or back: refit
            self._side_by_side = st.display.side_by_side
            self.canvas.fit(*st.bounds())
        scale = st.color_scale()
        self.canvas.update(st, frame, scale, None if st.posing is not None else st.twin())
        self.canvas.update_pins(st.posing)
        self.plots.update(st, frame, scale)
        self.legend.update(scale, plain=st.display.color == "plain")
        if self._transform_dirty:
            self._transform_dirty = False
            self.canvas.apply_transform()
        self._sync_widgets()
        self._update_recent()
        self._seen = version
        return built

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
        dpg.set_value(self.t_text, st.time_text())
        self.key_strip.update(st)
        self.key_panel.update()
        pb, d = st.playback, st.display
        settings = (st.mode, st.posing is not None, pb.playing, pb.loop_mode, pb.speed, pb.effective_fps, pb.frames,
                    d.onion, d.ghosts, d.side_by_side, d.wireframe, d.color, d.measure, d.plot_axis, st.anchor,
                    st.mirror, st.history.can_undo, st.history.can_redo, st.undo_hint(), st.redo_hint(),
                    tuple(self._editing()))
        if settings != self._synced:  # while playing only t moves: the controls are left as they are
            self._synced = settings
            self._sync_controls()
        self._sync_frame_text()

    def _editing(self):
        """The controls being edited now (they keep the user's value until let go)."""
        items = (self.loop_radio, self.speed, self.frames, self.onion, self.ghosts, self.side_by_side, self.wireframe,
                 self.color, self.measure, self.plots.axis_radio, self.anchor_input, self.mirror)
        return (item for item in items if dpg.is_item_active(item))

    def _sync_controls(self):
        """The side panel's controls from the state: only what ``settings`` in :meth:`_sync_widgets` lists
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
        self._set(self.plots.axis_radio, st.display.plot_axis)
        self._set(self.anchor_input, format_anchor(st.anchor))
        self._set(self.mirror, MIRROR_LABELS[st.mirror])
        dpg.configure_item(self.undo_button, enabled=st.history.can_undo)
        dpg.configure_item(self.redo_button, enabled=st.history.can_redo)
        dpg.set_value(self.undo_tip, st.undo_hint())
        dpg.set_value(self.redo_tip, st.redo_hint())

    def _sync_frame_text(self):
        st = self.state
        dpg.set_value(self.status, st.status_line(self.timer.mean))
        outline = self.canvas.outline_only
        notes = [st.warning_line()] + ([f"{st.n_faces} triangles (over {self.canvas.wire_budget}): "
                                         "fast fill without wireframe, no hover"] if outline else [])
        dpg.set_value(self.warning, "; ".join(n for n in notes if n))
        dpg.configure_item(self.dismiss_button, show=bool(st.warning_line()))
        inverted = len(st.inverted_faces())
        end_inverted = st.end_inverted()
        dpg.configure_item(self.inverted_button, show=bool(inverted or end_inverted),
                           label=f"show inverted (I): {inverted} at this t" if inverted else
                           f"show inverted (I): {end_inverted} in the end pose")

    def _hover(self, hover_key):
        if hover_key == self._hover_key:
            return
        self._hover_key = hover_key
        st = self.state
        frame = st.frame()
        face, at, shift = None, self._mouse, 0.0
        if self._mouse is not None and not self.canvas.outline_only:
            world = self.canvas.transform.screen_to_world(self._mouse)
            face = triangle_at(frame.X, st.mesh.faces, world, frame.distortion.inverted)
            twin = st.twin()
            if face is None and twin is not None:  # the other method, beside
                face = triangle_at(twin.frame.X, st.mesh.faces, world - twin.offset, twin.frame.distortion.inverted)
                frame, shift = (twin.frame, twin.offset) if face is not None else (frame, 0.0)
        elif hover_key is not None and hover_key[0] is None:  # a bar of the per-triangle plot, or the focus
            face = hover_key[1]
        if face is not None and at is None:  # label it beside the triangle itself
            at = self.canvas.transform.world_to_screen(frame.X[st.mesh.faces[face]].mean(axis=0))
        lines = []
        if face is not None:
            d = frame.distortion
            values = {m.name: f"{m.label} {d.measure(m.name)[face]:.3f}" for m in MEASURE_INFO.values()}
            inverted = ["inverted"] if d.inverted[face] else []
            lines = [f"triangle {face} ({METHOD_LABELS[frame.mode]})", *values.values(), *inverted]  # every measure
            dpg.set_value(self.hover_text, ", ".join([f"triangle {face}: {values[st.display.measure]}", *inverted]))
        else:  # nothing under the cursor: no stale values
            dpg.set_value(self.hover_text, HOVER_PROMPT)
        self._hover_face = face
        self.canvas.show_hover(frame.X + shift, face, at, lines)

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
            "outline_only": self.canvas.outline_only, "rastered": self.canvas.rastered,
            "summaries": st.summaries() is not None, "frame_ms": self.timer.mean,
            "summary_title": dpg.get_item_configuration(self.plots.summary_plot)["label"],
            "summary_points": self.plots.points_shown(),
            "widgets": self._widget_rects(), "boxes": self._boxes(), "file_dialog": self.files.shown(),
            "export": None if st.export_task is None else st.export_task.message(),
            "export_window": self.export.snapshot(),
            "texts": {"frames": str(dpg.get_value(self.frames)), "anchor": str(dpg.get_value(self.anchor_input)),
                      "export_out": str(dpg.get_value(self.export.out))},
            "undo_enabled": st.history.can_undo, "undo_tip": st.undo_hint(), "mirror": st.mirror,
            "recent": [list(e) for e in st.recent.entries] if st.recent is not None else [],
            "keys": [[k.time, k.easing.name] for k in st.seq.keys], "selected_key": st.selected_key,
            "scene": st.seq.path, "interpolation": st.seq.interpolation,
            "x_digest": hashlib.sha1(np.ascontiguousarray(st.frame().X).tobytes()).hexdigest(),
            "posing": st.posing is not None, "handles": [] if st.posing is None else list(map(str, st.posing.handles)),
            "pins": [] if st.posing is None else self.canvas.transform.world_to_screen(st.posing.targets).tolist(),
            "edge_error": self._edge_error(),
            "texture_shown": self.canvas.texture_shown, "wireframe": st.display.wireframe,
            "side_by_side": st.display.side_by_side, "ghosts_shown": self.canvas.ghosts_shown(),
            "focus": st.focus_face, "plot_axis": st.display.plot_axis,
            "hover": self._hover_face, "hover_text": dpg.get_value(self.hover_text), "mouse": None if self._mouse is None else self._mouse.tolist(),
        }

    def _edge_error(self):
        X = self.state.frame().X
        if self._edge_cache is None or self._edge_cache[0] is not X:  # the snapshot is taken every frame
            self._edge_cache = (X, edge_error(self.state.mesh, X))
        return self._edge_cache[1]

    def _widget_rects(self):
        """Window-pixel centres of the widgets tests click or type into."""
        items = {"frames": self.frames, "anchor": self.anchor_input, "export_out": self.export.out,
                 "export_format": self.export.format, "export_fps": self.export.fps,
                 "export_browse": self.export.browse_button, "quit": self.quit_button,
                 "export_start": self.export.start_button, "export_cancel": self.export.cancel_button,
                 "export_frames_note": self.export.message}
        rects = {}
        for name, item in items.items():
            if dpg.is_item_visible(item):
                (x, y), (w, h) = dpg.get_item_rect_min(item), dpg.get_item_rect_size(item)
                field = dpg.get_item_configuration(item).get("width", 0)  # the text box, not its label
                field = min(field, w) if field and field > 0 else w
                if dpg.get_item_type(item).endswith(("InputInt", "InputFloat")):
                    field -= 2 * h  # nor its - and + buttons (square, as tall as the field)
                rects[name] = [x + field / 2, y + h / 2]
        return rects

    def _boxes(self):
        """Window-pixel boxes (x0, y0, x1, y1) of the parts a small window could cut off."""
        items = {"quit": self.quit_button, "status": self.status, "warning_box": self.warning_box,
                 "timeline": self.timeline, "key_strip": self.key_strip.drawlist,
                 "canvas": self.canvas.drawlist, "legend": self.legend.drawlist,
                 "triangle_plot": self.plots.triangle_plot, "summary_plot": self.plots.summary_plot}
        boxes = {}
        for name, item in items.items():
            state = dpg.get_item_state(item)
            if "rect_min" in state and "rect_size" in state:
                (x, y), (w, h) = state["rect_min"], state["rect_size"]
                boxes[name] = [x, y, x + w, y + h]
        return boxes

    # ------------------------------------------------------------------ main loop

    def close(self):
        """Destroy the Dear PyGui context (after :meth:`run` or headless use)."""
        dpg.destroy_context()

    def run(self):
        """Show the viewport and loop until quit; returns the exit code 0."""
        st = self.state
        dpg.create_viewport(title=st.title(), width=max(self.size[0], MIN_SIZE[0]), height=max(self.size[1], MIN_SIZE[1]),
                            min_width=MIN_SIZE[0], min_height=MIN_SIZE[1])
        dpg.set_viewport_resize_callback(self._on_resize)
        dpg.setup_dearpygui()
        dpg.show_viewport()
        dpg.set_primary_window(self.window, True)
        warming = threading.Thread(target=warm_fill, name="shapeinterp-warm-fill", daemon=True)
        warming.start()  # the compiled fill, loaded beside the first frames instead of in the first rasterised one
        last = time.perf_counter()
        try:
            while dpg.is_dearpygui_running() and not st.quit_requested:
                now = time.perf_counter()
                st.playback.tick(min(now - last, 0.25))
                st.keyboard.tick(min(now - last, 0.25))
                last = now
                self._poll_modifiers()
                self._poll_mouse()
                self._poll_pose()
                self._poll_dialogs()
                st.poll_export()
                self.export.sync(self.size[0])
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
            warming.join(10.0)  # not in compiled code while the interpreter shuts down
            self.close()
        LOG.info("closed")
        return 0

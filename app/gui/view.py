"""The Dear PyGui window: draws an :class:`app.state.AppState` and forwards input.

Nothing here decides anything: widgets and keys call state methods, the
mouse on the canvas and the key strip goes to the gesture controllers of
:mod:`app.gestures` (:mod:`app.gui.mouse` translates it), and each frame
the view updates its existing draw items from the state (see
:mod:`app.gui.canvas`). Entry point: :func:`run`, called by ``shapeinterp``
(:mod:`app.cli`).
"""

from __future__ import annotations

import gc
import logging
import threading
import time

import dearpygui.dearpygui as dpg

from ...core import MEASURE_INFO, METHOD_LABELS
from ..display import PLOT_AXES
from ..gestures import CanvasGestures, KeyStripGestures, PanZoom, TimeScrub, hover_at
from ..raster import warm_fill
from ..autosave import Autosaver, autosave_root, find_recoverable
from ..recent import RecentFiles
from ..state import AppState
from .canvas import MeshCanvas
from .canvas_math import Layout
from .controls import HOVER_PROMPT, SidePanel
from .dialogs import ErrorDialog, ExportDialog, FileDialogs, HelpOverlay
from .prompts import PromptDialog, RecoveryDialog
from .keyboard import KEY_NAMES, KeyInput
from .legend import ColorLegend
from .loop import FrameTimer, Pacer, run_callbacks
from .menus import MenuBar
from .mouse import CanvasMouse
from .plots import DistortionPlots
from .pointer import LivePointer
from .screen import NoDisplayError, initial_viewport, no_display_reason
from .snapshot import EdgeErrors, snapshot
from .testhooks import TestHooks
from .timeline import KeyPanel, KeyStrip, StripMouse
from .waker import Waker

__all__ = ["run", "App", "KEY_NAMES", "FrameTimer"]

LOG = logging.getLogger(__name__)
#: Initial viewport size (the layout follows the real size); run(size=...) overrides it.
DEFAULT_SIZE = (1280, 820)
#: Height of one line of widgets for the default font (13 px + padding).
LINE_H = 23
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
#: Width of the export dialog.
EXPORT_WIDTH = 520
ACTIVE_BUTTON = (40, 110, 190, 255)
DISABLED_BUTTON = (45, 45, 48, 255)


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
        root = autosave_root()
        state = AppState(loaded, mesh_path, pose_path, background=True, mirror=mirror, recent=RecentFiles(),
                         autosaver=Autosaver(root))
        if scene is not None:
            state.open_scene(scene)
        recoverable = find_recoverable(root)
        if recoverable:  # the newest; older ones stay for a later start
            state.offer_recovery(recoverable[0])
        return App(state, TestHooks.from_env(), size or DEFAULT_SIZE).run()
    finally:
        state = None
        gc.unfreeze()
        gc.collect()


def _freeze_garbage():
    """Move everything alive now out of the garbage collector's sight.

    The draw items' many long-lived lists otherwise make full collections
    take ~20 ms in the middle of playback; frozen objects are not scanned.
    :func:`run` unfreezes and collects at the end. Only the young
    generations are collected here: a full collection takes 20-30 ms after
    a new document, which its loading thread has made already
    (:class:`app.loading_task.LoadTask`).
    """
    gc.collect(1)
    gc.freeze()


class App:
    """The window of one :class:`AppState`.

    Parameters
    ----------
    state : AppState
    hooks : app.gui.testhooks.TestHooks or None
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
        self.changed = False  # the last update changed what is drawn
        self.waker = Waker()  # resting until run() has a window to sleep on
        self.pacer = Pacer(self.waker)
        self.edges = EdgeErrors()
        self.hover_face = None
        self._seen = None
        self._mesh_key = None
        self._freeze_due = False  # the garbage collector's freeze (_freeze_garbage), due at the next update
        self._hover_key = None
        self._resized = not headless  # lay out from the real client size on the first frame
        self._title = None
        self._laid_out_controls = None
        dpg.create_context()
        self._build()

    # ------------------------------------------------------------------ building

    def _build(self):
        lay, st = self.layout, self.state
        self._themes()
        self.scrub = TimeScrub(st)
        with dpg.window(no_title_bar=True, no_move=True, no_resize=True, no_scrollbar=True) as self.window:
            self.menus = MenuBar(st)
            with dpg.group(horizontal=True) as row:
                self.canvas_group = dpg.add_group()
                self.canvas = MeshCanvas(self.canvas_group, lay.canvas_w, lay.canvas_h)
                st.prepare.append(self.canvas.prepare)
                self.legend = ColorLegend(row, lay.scale_w, lay.canvas_h, self.line_h)
                with dpg.child_window(width=lay.side_w, height=lay.canvas_h, border=False) as self.side:
                    with dpg.group() as self.controls_group:
                        self.panel = SidePanel(st, self.line_h, self.active_theme)
                        self.key_panel = KeyPanel(st, self.line_h)
                    self.plots = DistortionPlots(self.side, lay.plot_h, self.scrub.drag,
                                                 axis_choice=(PLOT_AXES, st.display.set_plot_axis))
                    self.panel.axis_radio = self.plots.axis_radio
            self.key_strip = KeyStrip(self.window, self.size[0] - TIME_TEXT_W, KEY_STRIP_H, st)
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
        self.files = FileDialogs(st, int(self.size[0] * 0.7), int(self.size[1] * 0.7))
        self.error_dialog = ErrorDialog(st, int(self.size[0] * 0.6))
        self.help = HelpOverlay(st)
        self.export = ExportDialog(st, EXPORT_WIDTH, self.line_h)
        self.prompt = PromptDialog(st, int(self.size[0] * 0.5))
        self.recovery = RecoveryDialog(st, int(self.size[0] * 0.5))
        self.panzoom = PanZoom(self.canvas.transform, self.canvas.width, self.canvas.height)
        self.gestures = CanvasGestures(st, self.panzoom)
        self.keys = KeyInput(self)
        self.strip_mouse = StripMouse(self.key_strip, KeyStripGestures(st, self.key_strip.axis), self.keys.modifiers)
        self.mouse = CanvasMouse(self.canvas.drawlist, self.gestures, self.key_strip.drawlist, self.strip_mouse,
                                 self.keys.modifiers)
        with dpg.handler_registry():
            self.keys.bind()
            self.mouse.bind()
            self.strip_mouse.bind()

    def _themes(self):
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

    # ------------------------------------------------------------------ input

    def _poll_input(self):
        """Per frame: the keyboard's modifiers, the mouse's gestures, the region being selected drawn."""
        self.keys.poll()
        self.mouse.poll()
        self.strip_mouse.poll()
        self.state.playback.hold(dpg.is_item_active(self.timeline))  # a grabbed slider pauses the clock, not play
        self.canvas.show_selection(self.gestures.selection())
        if self.panzoom.changed:
            self._seen = None  # the new transform is applied with the next update (with any fill repaint)

    def _poll_dialogs(self):
        """Open pending dialogs; clicks reach the canvas only a moment after every modal closed."""
        self.files.poll()
        self.prompt.update(*self.size)
        self.recovery.update(*self.size)
        if self.files.visible() or self.error_dialog.visible or self.prompt.visible or self.recovery.visible:
            self.mouse.ignore_for(DIALOG_GRACE_S)

    def view_changed(self):
        """Zoom or pan: apply the transform with the next update (with any fill repaint)."""
        self.panzoom.changed = True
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
        if self._freeze_due:  # a frame after a new mesh was built: not in the frame that built it
            self._freeze_due = False
            _freeze_garbage()
        if not self.headless and self._controls_height() != self._laid_out_controls:
            self._resized = True  # the controls' real height is known a frame after they are built
        if self._resized:
            self._resized = False
            self._relayout()
        mouse = self.mouse.mouse
        if mouse is not None:
            hover_key = (tuple(mouse), st.version)
        else:  # no cursor on the canvas: the bar hovered in the plot, else the focused inverted triangle
            face = self.plots.hovered_triangle
            face = st.focus_face if face is None else face
            hover_key = None if face is None else (None, face, st.version)
        self.changed = not (st.version == self._seen and hover_key == self._hover_key)
        if not self.changed:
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
            self._freeze_due = True
        if st.open_requested is not None:
            kind, st.open_requested = st.open_requested, None
            self.files.open(kind)
        self.panzoom.resize(self.canvas.width, self.canvas.height)
        self.panzoom.follow(st)  # fit, focus, side by side switched
        frame = st.frame()
        scale = st.color_scale()
        self.canvas.update(st, frame, scale, None if st.posing is not None else st.twin())
        self.canvas.update_pins(st.posing)
        self.plots.update(st, frame, scale)
        self.legend.update(scale, plain=st.display.color == "plain")
        if self.panzoom.consume():
            self.canvas.apply_transform()
        self._sync_widgets()
        self.menus.update()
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
        self.panel.sync()
        self._sync_frame_text()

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
        face = hover_key[1] if hover_key is not None and hover_key[0] is None else None
        target = hover_at(st, self.canvas.transform, self.mouse.mouse, face, pick=not self.canvas.outline_only)
        face, frame = target.face, target.frame
        lines = []
        if face is not None:
            d = frame.distortion
            values = {m.name: f"{m.label} {d.measure(m.name)[face]:.3f}" for m in MEASURE_INFO.values()}
            inverted = ["inverted"] if d.inverted[face] else []
            lines = [f"triangle {face} ({METHOD_LABELS[frame.mode]})", *values.values(), *inverted]  # every measure
            dpg.set_value(self.panel.hover_text,
                          ", ".join([f"triangle {face}: {values[st.display.measure]}", *inverted]))
        else:  # nothing under the cursor: no stale values
            dpg.set_value(self.panel.hover_text, HOVER_PROMPT)
        self.hover_face = face
        self.canvas.show_hover(frame.X + target.shift, face, target.at, lines)

    def snapshot(self):
        """dict : what tests read: canvas rectangle and transform, and the state (:func:`app.gui.snapshot.snapshot`)."""
        return snapshot(self)

    # ------------------------------------------------------------------ main loop

    def _idle(self):
        """bool : nothing plays, is dragged, exported, opened, computed or typed: the loop may rest, then sleep."""
        st = self.state
        busy = (st.playback.playing or st.playback.held or self.gestures.active is not None or self.strip_mouse.busy
                or (st.export_task is not None and st.export_task.running) or st.loading is not None
                or st.summaries() is None
                or st.keyboard.holding or self.keys.typing())  # typed keys reach ImGui one a frame
        return not busy

    def close(self):
        """Destroy the Dear PyGui context (after :meth:`run` or headless use)."""
        dpg.destroy_context()

    def _sleep_due(self):
        """Seconds until something is due without input (the next autosave), or None."""
        st = self.state
        return None if st.autosaver is None else st.autosaver.due_in(st.document)

    def run(self):
        """Show the viewport and loop until quit; returns the exit code 0.

        While nothing changes the loop draws no frame: it sleeps until input,
        a wake-up (:class:`app.gui.waker.Waker`: the test hooks' commands) or
        the next autosave (:class:`app.gui.loop.Pacer`).
        """
        st = self.state
        dpg.configure_app(manual_callback_management=True)  # callbacks run in the loop (run_callbacks)
        x, y, w, h = initial_viewport(self.size, MIN_SIZE)  # on the screen, fitted to it
        dpg.create_viewport(title=st.title(), disable_close=True,  # the close button asks the state (st.quit)
                            x_pos=x, y_pos=y, width=w, height=h, min_width=MIN_SIZE[0], min_height=MIN_SIZE[1])
        dpg.set_viewport_resize_callback(self._on_resize)
        dpg.set_exit_callback(lambda *a: st.quit())
        dpg.setup_dearpygui()
        dpg.show_viewport()
        dpg.set_primary_window(self.window, True)
        self.waker = Waker.for_dearpygui()
        self.mouse.live = LivePointer.for_dearpygui()  # a drag follows the pointer as the frame starts
        self.waker.start()
        self.pacer = Pacer(self.waker, on_sleep=None if self.hooks is None else lambda: self.hooks.write_state(self))
        if self.hooks is not None:
            self.hooks.watch(self.waker.wake)
        warming = threading.Thread(target=warm_fill, name="shapeinterp-warm-fill", daemon=True)
        warming.start()  # the compiled fill, loaded beside the first frames instead of in the first rasterised one
        last = time.perf_counter()
        try:
            while dpg.is_dearpygui_running() and not st.quit_requested:
                now = time.perf_counter()
                st.playback.tick()  # by the clock: a slow frame is dropped, not played slower
                st.keyboard.tick(min(now - last, 0.25))
                last = now
                self._poll_input()
                self._poll_dialogs()
                st.poll_export()
                st.poll_load()  # a file opened in a worker thread, built: shown now, between two frames
                st.poll_autosave()
                self.export.sync(self.size[0])
                self.export.update()
                if self.files.settled():
                    self.error_dialog.update(*self.size)
                self.help.update(*self.size)
                ms = self.update()
                if ms is not None:
                    self.timer.add(ms)
                acted = self.hooks is not None and self.hooks.after_frame(self)
                dpg.render_dearpygui_frame()
                if self.hooks is not None:
                    self.hooks.frame_drawn(self, self.changed)
                called = run_callbacks()
                self.pacer.after_frame(not (self.changed or acted or called) and self._idle(), self._sleep_due())
            if st.quit_requested:  # a clean quit (Q, or the close button answered): no autosave is left
                st.close()
        finally:
            self.waker.stop()
            if self.hooks is not None:
                self.hooks.close()
            st.cancel_export()
            if st.export_task is not None:
                st.export_task.wait(2.0)
            warming.join(10.0)  # not in compiled code while the interpreter shuts down
            self.close()
        LOG.info("closed")
        return 0

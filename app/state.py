"""Everything the app does, as a plain object with no GUI toolkit.

:class:`AppState` holds the loaded files, both interpolators, the mode,
time, playback, anchor (with undo), distortion measure and messages, and
offers every user action as a method. The Dear PyGui view
(:mod:`app.view`) only draws this state and forwards input to it, so all
behaviour is unit-tested without a display (``tests/test_state.py``).

Keyboard input arrives as key names (``"z"``, ``"space"``, ...) through
:meth:`AppState.key_down` / :meth:`AppState.key_up`; a held key acts once,
and keys are ignored while a text field is being edited.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core import MEASURES, ARAPInterpolator, LinearInterpolator, ShapeInterpError

from .loading import LoadedInput, load_input, load_pose_for

__all__ = [
    "MODES",
    "LOOP_MODES",
    "COLOURINGS",
    "SHORTCUTS",
    "AppState",
    "Frame",
    "KeyLatch",
    "AnchorHistory",
    "FrameTimer",
    "ExportTask",
    "default_anchor",
    "summary_samples",
]

LOG = logging.getLogger("shapeinterp")

MODES = ("linear", "arap")
LOOP_MODES = ("once", "loop", "pingpong")
COLOURINGS = ("plain", "distortion")
MIN_FRAMES, MAX_FRAMES = 2, 100_000
MIN_SPEED, MAX_SPEED = 0.05, 20.0
#: Work budget (triangles x samples) for one distortion summary.
SUMMARY_BUDGET = 3_000_000

#: Every keyboard shortcut: (key as shown, action method, description).
SHORTCUTS = (
    ("Z", "set_linear", "linear mode, reset t to 0"),
    ("X", "set_arap", "ARAP mode, reset t to 0"),
    ("R", "reset_t", "reset t to 0"),
    ("Q", "quit", "quit"),
    ("Space", "toggle_play", "play / pause"),
    ("Left / Right", "step", "step one frame back / forward"),
    ("Home / End", "go_start", "jump to t = 0 / t = 1"),
    ("O", "toggle_onion", "onion skin: start and end outlines"),
    ("C", "toggle_colouring", "colouring: plain / distortion"),
    ("M", "next_measure", "next distortion measure"),
    ("L", "next_loop_mode", "playback: once / loop / ping-pong"),
    ("[ / ]", "slower", "playback slower / faster"),
    ("U / Shift+U", "undo_anchor", "undo / redo anchor change"),
    ("F", "fit", "fit the mesh to the canvas"),
    ("E", "open_export", "export an animation (GIF, MP4, PNG / OBJ frames)"),
    ("Ctrl+O", "request_open", "open a mesh, then its end pose"),
    ("Ctrl+P", "request_open", "open another end pose for this mesh"),
    ("F1 or ?", "toggle_help", "show / hide this list"),
    ("Esc", "close_help", "close this list"),
    ("Left click", "", "pin the nearest vertex (within 10 px) as anchor"),
    ("Wheel", "", "zoom about the cursor"),
    ("Right / middle drag", "", "pan"),
)

#: Key name -> (method, args); "shift+" prefix for shifted keys.
KEY_ACTIONS = {
    "z": ("set_linear", ()),
    "x": ("set_arap", ()),
    "r": ("reset_t", ()),
    "q": ("quit", ()),
    "space": ("toggle_play", ()),
    "left": ("step", (-1,)),
    "right": ("step", (1,)),
    "home": ("go_start", ()),
    "end": ("go_end", ()),
    "o": ("toggle_onion", ()),
    "c": ("toggle_colouring", ()),
    "m": ("next_measure", ()),
    "l": ("next_loop_mode", ()),
    "[": ("slower", ()),
    "]": ("faster", ()),
    "u": ("undo_anchor", ()),
    "shift+u": ("redo_anchor", ()),
    "f": ("fit", ()),
    "e": ("open_export", ()),
    "ctrl+o": ("request_open", ("mesh",)),
    "ctrl+p": ("request_open", ("pose",)),
    "f1": ("toggle_help", ()),
    "shift+/": ("toggle_help", ()),
    "escape": ("close_help", ()),
}


def default_anchor(mesh):
    """The anchor a newly loaded mesh starts with.

    Parameters
    ----------
    mesh : core.Mesh

    Returns
    -------
    int or str
        Vertex 0 (the report's choice) if a triangle uses it, else
        ``"centroid"``.
    """
    labels, _ = mesh.components()
    return 0 if labels[0] >= 0 else "centroid"


def summary_samples(n_faces, budget=SUMMARY_BUDGET):
    """Number of times sampled for a distortion summary of a mesh.

    Parameters
    ----------
    n_faces : int
    budget : int
        Triangles times samples allowed.

    Returns
    -------
    int
        101 for small meshes, fewer (at least 11) for large ones.
    """
    return int(np.clip(budget // max(int(n_faces), 1), 11, 101))


class KeyLatch:
    """Turns key-press events (which repeat while a key is held) into one action.

    Examples
    --------
    >>> latch = KeyLatch()
    >>> latch.press("z"), latch.press("z"), latch.release("z"), latch.press("z")
    (True, False, None, True)
    """

    def __init__(self):
        self._held = set()

    def press(self, key):
        """Record a press; True only if the key was not already held.

        Parameters
        ----------
        key : str

        Returns
        -------
        bool
        """
        if key in self._held:
            return False
        self._held.add(key)
        return True

    def release(self, key):
        """Record a release of ``key``."""
        self._held.discard(key)

    def release_all(self):
        """Forget every held key (e.g. when the window loses focus)."""
        self._held.clear()

    @property
    def held(self):
        """frozenset of str : keys currently held."""
        return frozenset(self._held)


class AnchorHistory:
    """Undo and redo of anchor choices.

    Parameters
    ----------
    limit : int
        Number of undo steps kept.
    """

    def __init__(self, limit=100):
        self._undo = deque(maxlen=limit)
        self._redo = []

    def record(self, previous):
        """Remember the anchor that a change replaces; clears the redo list."""
        self._undo.append(previous)
        self._redo.clear()

    def undo(self, current):
        """The anchor to go back to, or None; ``current`` becomes redoable."""
        if not self._undo:
            return None
        self._redo.append(current)
        return self._undo.pop()

    def redo(self, current):
        """The anchor to go forward to, or None; ``current`` becomes undoable."""
        if not self._redo:
            return None
        self._undo.append(current)
        return self._redo.pop()

    def clear(self):
        """Forget all history (a new mesh)."""
        self._undo.clear()
        self._redo.clear()

    @property
    def can_undo(self):
        """bool : an undo step exists."""
        return bool(self._undo)

    @property
    def can_redo(self):
        """bool : a redo step exists."""
        return bool(self._redo)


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


@dataclass
class ExportTask:
    """One export running in a worker thread, polled by the view.

    Parameters
    ----------
    job : object
        An ``app.export.ExportJob``.
    exporter : callable
        ``exporter(job, progress=None, cancelled=None) -> pathlib.Path``
        (``app.export.export_animation``).
    cancelled_type : type, optional
        Exception the exporter raises when cancelled.
    """

    job: object
    exporter: object
    cancelled_type: type | None = None
    done: int = 0
    total: int = 0
    result: Path | None = None
    error: str | None = None
    was_cancelled: bool = False
    logged: bool = False
    _cancel: threading.Event = field(default_factory=threading.Event, repr=False)
    _thread: threading.Thread | None = field(default=None, repr=False)

    def start(self):
        """Start the worker thread."""
        self._thread = threading.Thread(target=self._run, name="shapeinterp-export", daemon=True)
        self._thread.start()
        return self

    def _progress(self, done, total):
        self.done, self.total = int(done), int(total)

    def _run(self):
        try:
            self.result = Path(self.exporter(self.job, progress=self._progress, cancelled=self._cancel.is_set))
        except Exception as exc:  # noqa: BLE001  (any failure is shown to the user)
            if self.cancelled_type is not None and isinstance(exc, self.cancelled_type):
                self.was_cancelled = True
            else:
                self.error = str(exc) or type(exc).__name__

    def cancel(self):
        """Ask the exporter to stop at the next frame."""
        self._cancel.set()

    def wait(self, timeout=None):
        """Wait for the worker; True if it finished."""
        if self._thread is not None:
            self._thread.join(timeout)
        return not self.running

    @property
    def running(self):
        """bool : the worker is still running."""
        return self._thread is not None and self._thread.is_alive()

    @property
    def fraction(self):
        """float : progress in [0, 1]."""
        return self.done / self.total if self.total else 0.0

    def message(self):
        """str : one line for the dialog."""
        if self.running:
            return f"exporting frame {self.done} of {self.total or '?'}"
        if self.was_cancelled:
            return "export cancelled; no file written"
        if self.error:
            return f"export failed: {self.error}"
        return f"exported {self.result}"


@dataclass(frozen=True)
class Frame:
    """One computed frame: positions and distortion at a time, in a mode.

    Attributes
    ----------
    t : float
    mode : str
    X : (n, 2) float64 array
    distortion : core.Distortion
    """

    t: float
    mode: str
    X: np.ndarray
    distortion: object


class AppState:
    """The whole app without its window.

    Parameters
    ----------
    loaded : app.loading.LoadedInput
        Mesh, end pose and their warnings.
    mesh_path, pose_path : str or os.PathLike
    frames : int
        Frame count of the timeline and exports.
    fps : float
        Frames per second at speed 1.
    background : bool
        Compute distortion summaries in a worker thread (the app) or at
        once (tests).
    clock : callable
        Returns seconds; used for nothing but messages' time stamps.

    Attributes
    ----------
    mode : {"linear", "arap"}
    t : float
    playing : bool
    loop_mode : {"once", "loop", "pingpong"}
    direction : {1, -1}
        Ping-pong direction.
    speed : float
        Playback speed multiplier.
    onion : bool
    colouring : {"plain", "distortion"}
    measure : str
        One of :data:`core.MEASURES`.
    error : str or None
        The last load error, until :meth:`dismiss_error`.
    warnings : tuple of str
        Warnings of the files loaded last.
    help_visible : bool
    quit_requested : bool
    fit_requested : bool
        The view should refit the canvas (set by :meth:`fit`, loading).
    export_dialog_requested : bool
        The view should open the export dialog (set by :meth:`open_export`).
    open_requested : {None, "mesh", "pose"}
        The view should open that file dialog (set by :meth:`request_open`).
    version : int
        Increases whenever what is displayed may have changed.
    """

    def __init__(self, loaded, mesh_path, pose_path, frames=100, fps=30.0, background=False,
                 clock=time.monotonic):
        self.frames = int(frames)
        self.fps = float(fps)
        self.background = bool(background)
        self.clock = clock
        self.mode = "arap"
        self.t = 0.0
        self.playing = False
        self.loop_mode = "loop"
        self.direction = 1
        self.speed = 1.0
        self.onion = False
        self.colouring = "distortion"
        self.measure = MEASURES[0]
        self.error = None
        self.status_message = ""
        self.help_visible = False
        self.quit_requested = False
        self.fit_requested = True
        self.export_dialog_requested = False
        self.open_requested = None
        self.version = 0
        self.keys = KeyLatch()
        self.history = AnchorHistory()
        self.export_task = None
        self._frame = None
        self._summaries = None
        self._summary_generation = 0
        self._lock = threading.Lock()
        self._install(loaded, mesh_path, pose_path, anchor=default_anchor(loaded.mesh))
        LOG.info("loaded %s", self.describe_files())

    # ------------------------------------------------------------------ files

    @property
    def n_vertices(self):
        """int : vertices of the current mesh."""
        return self.mesh.n_vertices

    @property
    def n_faces(self):
        """int : triangles of the current mesh."""
        return self.mesh.n_faces

    @property
    def interpolator(self):
        """The interpolator of the current mode."""
        return self.arap if self.mode == "arap" else self.linear

    def interpolator_for(self, mode):
        """The interpolator of ``mode`` ("linear" or "arap")."""
        return self.arap if mode == "arap" else self.linear

    def describe_files(self):
        """str : e.g. ``"man.obj + keyframe.txt (335 vertices, 642 triangles)"``."""
        return (f"{Path(self.mesh_path).name} + {Path(self.pose_path).name} "
                f"({self.n_vertices} vertices, {self.n_faces} triangles)")

    def title(self):
        """str : the window title: file names and mode."""
        return f"shapeinterp - {Path(self.mesh_path).name} + {Path(self.pose_path).name} - {self.mode_label()}"

    def mode_label(self):
        """str : "linear" or "ARAP"."""
        return "ARAP" if self.mode == "arap" else "linear"

    def _install(self, loaded, mesh_path, pose_path, anchor):
        """Build both interpolators for ``loaded``; raises before changing anything."""
        mesh = loaded.mesh
        Q = loaded.pose.positions
        linear = LinearInterpolator(mesh.vertices, Q, mesh.faces)
        arap = ARAPInterpolator(mesh.vertices, Q, mesh.faces, anchor=anchor)
        self.loaded, self.mesh, self.Q = loaded, mesh, Q
        self.mesh_path, self.pose_path = str(mesh_path), str(pose_path)
        self.linear, self.arap = linear, arap
        self.warnings = tuple(loaded.warnings)
        self._frame = None
        self.fit_requested = True
        self._start_summaries()
        self._changed()

    def load_files(self, mesh_path, pose_path):
        """Load a new mesh and end pose; on any error keep everything as it was.

        Parameters
        ----------
        mesh_path, pose_path : str or os.PathLike

        Returns
        -------
        bool
            True if loaded; otherwise :attr:`error` holds the message.
        """
        try:
            loaded = load_input(mesh_path, pose_path)
            self._install(loaded, mesh_path, pose_path, anchor=default_anchor(loaded.mesh))
        except (ShapeInterpError, OSError) as exc:
            return self._fail(exc)
        self.history.clear()
        self.error = None
        LOG.info("loaded %s", self.describe_files())
        return True

    def load_pose(self, pose_path):
        """Load a new end pose for the current mesh; on error keep everything.

        Parameters
        ----------
        pose_path : str or os.PathLike

        Returns
        -------
        bool
        """
        try:
            loaded = load_pose_for(self.mesh, pose_path)
            self._install(loaded, self.mesh_path, pose_path, anchor=self.anchor)
        except (ShapeInterpError, OSError) as exc:
            return self._fail(exc)
        self.error = None
        LOG.info("loaded pose %s", Path(pose_path).name)
        return True

    def _fail(self, exc):
        self.error = str(exc) or type(exc).__name__
        LOG.error("%s", self.error)
        self._changed()
        return False

    def dismiss_error(self):
        """Close the error message."""
        self.error = None
        self._changed()

    # ------------------------------------------------------------------ mode and time

    def set_mode(self, mode, reset=True):
        """Switch interpolation mode.

        Parameters
        ----------
        mode : {"linear", "arap"}
        reset : bool
            Also reset t to 0 (what the Z and X keys do).
        """
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
        self.mode = mode
        if reset:
            self.t = 0.0
            self.direction = 1
        LOG.info("mode %s%s", mode, ", t reset to 0" if reset else "")
        self._changed()

    def set_linear(self):
        """Z: linear mode and t = 0."""
        self.set_mode("linear")

    def set_arap(self):
        """X: ARAP mode and t = 0."""
        self.set_mode("arap")

    def reset_t(self):
        """R: t = 0."""
        self.t = 0.0
        self.direction = 1
        LOG.info("t reset to 0")
        self._changed()

    def set_t(self, t):
        """Set the time, clamped to [0, 1] (scrubbing).

        Parameters
        ----------
        t : float
        """
        t = float(np.clip(float(t), 0.0, 1.0))
        if t != self.t:
            self.t = t
            self._changed()

    @property
    def frame_index(self):
        """int : the timeline frame nearest to t, in 0..frames-1."""
        return int(round(self.t * (self.frames - 1)))

    def set_frame(self, index):
        """Jump to timeline frame ``index`` (clamped)."""
        index = int(np.clip(int(index), 0, self.frames - 1))
        self.set_t(index / (self.frames - 1))

    def step(self, delta):
        """Left / Right: move ``delta`` frames from the nearest frame; pauses playback."""
        if self.playing:
            self.pause()
        self.set_frame(self.frame_index + int(delta))

    def go_start(self):
        """Home: t = 0."""
        self.set_t(0.0)

    def go_end(self):
        """End: t = 1."""
        self.set_t(1.0)

    def set_frames(self, frames):
        """Set the frame count (at least 2); t is kept.

        Parameters
        ----------
        frames : int
        """
        self.frames = int(np.clip(int(frames), MIN_FRAMES, MAX_FRAMES))
        self._changed()

    # ------------------------------------------------------------------ playback

    def play(self):
        """Start playback (from 0 if a one-shot playback had ended at 1)."""
        if self.loop_mode == "once" and self.t >= 1.0:
            self.t = 0.0
        self.playing = True
        LOG.info("play")
        self._changed()

    def pause(self):
        """Stop playback."""
        self.playing = False
        LOG.info("pause at t=%.3f", self.t)
        self._changed()

    def toggle_play(self):
        """Space: play / pause."""
        if self.playing:
            self.pause()
        else:
            self.play()

    def set_loop_mode(self, mode):
        """Set the playback mode: "once", "loop" or "pingpong"."""
        if mode not in LOOP_MODES:
            raise ValueError(f"loop mode must be one of {LOOP_MODES}, got {mode!r}")
        self.loop_mode = mode
        if mode != "pingpong":
            self.direction = 1
        LOG.info("playback %s", mode)
        self._changed()

    def next_loop_mode(self):
        """L: cycle once -> loop -> ping-pong."""
        self.set_loop_mode(LOOP_MODES[(LOOP_MODES.index(self.loop_mode) + 1) % len(LOOP_MODES)])

    def set_speed(self, speed):
        """Set the playback speed multiplier (clamped to 0.05..20)."""
        self.speed = float(np.clip(float(speed), MIN_SPEED, MAX_SPEED))
        LOG.info("speed %.2gx", self.speed)
        self._changed()

    def faster(self):
        """]: double the speed."""
        self.set_speed(self.speed * 2)

    def slower(self):
        """[: halve the speed."""
        self.set_speed(self.speed / 2)

    def tick(self, dt):
        """Advance playback by ``dt`` seconds of wall time.

        At speed 1, one timeline frame lasts ``1 / fps`` seconds.

        Parameters
        ----------
        dt : float

        Returns
        -------
        bool
            True if t changed.
        """
        if not self.playing or dt <= 0:
            return False
        t = self.t + self.direction * self.speed * self.fps * float(dt) / (self.frames - 1)
        if self.loop_mode == "once":
            if t >= 1.0:
                t, self.playing = 1.0, False
                LOG.info("playback ended")
        elif self.loop_mode == "loop":
            t = t % 1.0 if t > 1.0 else t
        else:
            while t > 1.0 or t < 0.0:
                t = 2.0 - t if t > 1.0 else -t
                self.direction = -self.direction
        self.t = float(t)
        self._changed()
        return True

    # ------------------------------------------------------------------ anchor

    @property
    def anchor(self):
        """int or "centroid" : the ARAP anchor."""
        return self.arap.anchor

    def set_anchor(self, anchor, record=True):
        """Pin a vertex (or the centroid) as the ARAP anchor; O(n).

        Parameters
        ----------
        anchor : int or "centroid"
        record : bool
            Make the change undoable.

        Returns
        -------
        bool
            False (and :attr:`status_message` says why) for an invalid vertex.
        """
        if not isinstance(anchor, str):
            anchor = int(anchor)
        previous = self.anchor
        if anchor == previous:
            return True
        try:
            self.arap.set_anchor(anchor)
        except ShapeInterpError as exc:
            self.status_message = str(exc)
            LOG.warning("%s", exc)
            self._changed()
            return False
        if record:
            self.history.record(previous)
        LOG.info("anchor %s", self.anchor_label())
        self._changed()
        return True

    def set_anchor_centroid(self):
        """Pin the area-weighted centroid."""
        return self.set_anchor("centroid")

    def anchor_label(self):
        """str : e.g. ``"vertex 12"`` or ``"centroid"``."""
        return "centroid" if self.anchor == "centroid" else f"vertex {self.anchor}"

    def undo_anchor(self):
        """U: go back to the previous anchor."""
        previous = self.history.undo(self.anchor)
        return previous is not None and self.set_anchor(previous, record=False)

    def redo_anchor(self):
        """Shift+U: redo an undone anchor change."""
        following = self.history.redo(self.anchor)
        return following is not None and self.set_anchor(following, record=False)

    def pick_anchor(self, screen_xy, world_to_screen, radius_px=10.0):
        """Pin the vertex nearest a click if it is within ``radius_px``.

        Parameters
        ----------
        screen_xy : (2,) array_like
            Click position in canvas pixels.
        world_to_screen : callable
            Maps (n, 2) world positions to (n, 2) canvas pixels.
        radius_px : float

        Returns
        -------
        int or None
            The vertex pinned, or None if every vertex is farther away.
        """
        k = nearest_vertex(world_to_screen(self.frame().X), screen_xy, radius_px, self._used_mask())
        if k is None:
            LOG.debug("click at %s: no vertex within %g px", tuple(screen_xy), radius_px)
            return None
        self.set_anchor(k)
        return k

    def _used_mask(self):
        return self.mesh.components()[0] >= 0

    def anchor_path(self):
        """Start and end position of the anchor: (2, 2) float64 array."""
        if self.anchor == "centroid":
            w = self.arap._centroid_w  # noqa: SLF001  (same weights as the solver)
            return np.array([w @ self.mesh.vertices, w @ self.Q]) / max(float(w.sum()), 1e-300)
        k = self.anchor
        return np.array([self.mesh.vertices[k], self.Q[k]])

    def anchor_position(self):
        """Where the anchor is at the current t: (2,) float64 array."""
        a, b = self.anchor_path()
        return (1 - self.t) * a + self.t * b

    # ------------------------------------------------------------------ display options

    def set_onion(self, on):
        """Show or hide start and end outlines."""
        self.onion = bool(on)
        LOG.info("onion %s", "on" if self.onion else "off")
        self._changed()

    def toggle_onion(self):
        """O: toggle the onion skin."""
        self.set_onion(not self.onion)

    def set_colouring(self, colouring):
        """Colour triangles "plain" or by "distortion"."""
        if colouring not in COLOURINGS:
            raise ValueError(f"colouring must be one of {COLOURINGS}, got {colouring!r}")
        self.colouring = colouring
        LOG.info("colouring %s", colouring)
        self._changed()

    def toggle_colouring(self):
        """C: plain <-> distortion."""
        self.set_colouring("plain" if self.colouring == "distortion" else "distortion")

    def set_measure(self, measure):
        """Select the distortion measure (one of core.MEASURES)."""
        if measure not in MEASURES:
            raise ValueError(f"measure must be one of {MEASURES}, got {measure!r}")
        self.measure = measure
        LOG.info("measure %s", measure)
        self._changed()

    def next_measure(self):
        """M: cycle the measures."""
        self.set_measure(MEASURES[(MEASURES.index(self.measure) + 1) % len(MEASURES)])

    def toggle_help(self):
        """F1 / ?: show or hide the shortcut list."""
        self.help_visible = not self.help_visible
        self._changed()

    def close_help(self):
        """Esc: hide the shortcut list (and dismiss an error)."""
        self.help_visible = False
        self.error = None
        self._changed()

    def fit(self):
        """F: ask the view to fit the mesh to the canvas."""
        self.fit_requested = True
        self._changed()

    def open_export(self):
        """E: ask the view to open the export dialog."""
        self.export_dialog_requested = True
        LOG.info("export dialog")
        self._changed()

    def request_open(self, kind):
        """Ctrl+O / Ctrl+P: ask the view for the file dialog of a mesh or a pose.

        Parameters
        ----------
        kind : {"mesh", "pose"}
        """
        if kind not in ("mesh", "pose"):
            raise ValueError(f"kind must be 'mesh' or 'pose', got {kind!r}")
        self.open_requested = kind
        self._changed()

    def quit(self):
        """Q: ask the view to close."""
        self.quit_requested = True
        LOG.info("quit")

    # ------------------------------------------------------------------ keys

    def key_down(self, key, typing=False):
        """A key-press event (repeats while held): act once per press.

        Parameters
        ----------
        key : str
            Key name, with a ``"shift+"`` prefix when Shift is held or
            ``"ctrl+"`` when Control is, e.g. ``"z"``, ``"space"``,
            ``"shift+u"``, ``"ctrl+o"``. Control chords act only as listed
            in ``KEY_ACTIONS``, never as the plain key.
        typing : bool
            A text field is being edited: the key is only recorded.

        Returns
        -------
        str or None
            The action performed.
        """
        if not self.keys.press(key) or typing:
            return None
        action = KEY_ACTIONS.get(key)
        if action is None and key.startswith("shift+"):
            action = KEY_ACTIONS.get(key.removeprefix("shift+"))
        if action is None:
            return None
        name, args = action
        getattr(self, name)(*args)
        return name

    def key_up(self, key):
        """A key release: the key may act again."""
        base = key.split("+", 1)[1] if key.startswith(("shift+", "ctrl+")) else key
        for prefix in ("", "shift+", "ctrl+"):
            self.keys.release(prefix + base)

    # ------------------------------------------------------------------ frames

    def _changed(self):
        self.version += 1

    def frame(self):
        """The current frame (solved and measured once per change).

        Returns
        -------
        Frame
        """
        f = self._frame
        key = (self.t, self.mode, self.anchor, id(self.interpolator))
        if f is None or self._frame_key != key:
            interp = self.interpolator
            X = interp.at(self.t)
            f = Frame(self.t, self.mode, X, interp.distortion(X, self.t))
            self._frame, self._frame_key = f, key
        return f

    def bounds(self):
        """World box holding the start, end and both methods' middle frames.

        Returns
        -------
        lo, hi : (2,) float64 arrays
        """
        used = self._used_mask()
        frames = [self.mesh.vertices[used], self.Q[used], self.arap.at(0.5)[used]]
        points = np.concatenate(frames)
        return points.min(axis=0), points.max(axis=0)

    def frame_at(self, mode, t):
        """A frame of ``mode`` at ``t`` without changing the state."""
        interp = self.interpolator_for(mode)
        X = interp.at(t)
        return Frame(float(t), mode, X, interp.distortion(X, t))

    def _start_summaries(self):
        """(Re)compute both methods' distortion summaries, maybe in a thread."""
        self._summary_generation += 1
        generation = self._summary_generation
        interps = {"linear": self.linear, "arap": self.arap}
        samples = summary_samples(self.mesh.n_faces)
        with self._lock:
            self._summaries = None
        if self.background:
            threading.Thread(target=self._compute_summaries, args=(generation, interps, samples),
                             name="shapeinterp-summary", daemon=True).start()
        else:
            self._compute_summaries(generation, interps, samples)

    def _compute_summaries(self, generation, interps, samples):
        try:
            result = {mode: interp.distortion_summary(samples) for mode, interp in interps.items()}
        except ShapeInterpError as exc:
            LOG.error("distortion summary failed: %s", exc)
            return
        with self._lock:
            if generation == self._summary_generation:
                self._summaries = result
                self.version += 1

    def summaries(self, wait=0.0):
        """Distortion summaries of both methods, or None while computing.

        Parameters
        ----------
        wait : float
            Seconds to wait for a background computation.

        Returns
        -------
        dict of str to core.DistortionSummary or None
        """
        deadline = time.monotonic() + wait
        while True:
            with self._lock:
                if self._summaries is not None or time.monotonic() >= deadline:
                    return self._summaries
            time.sleep(0.005)

    # ------------------------------------------------------------------ export

    def start_export(self, job, exporter, cancelled_type=None):
        """Run an export in a worker thread.

        Parameters
        ----------
        job : app.export.ExportJob
        exporter : callable
            ``app.export.export_animation``.
        cancelled_type : type, optional
            ``app.export.ExportCancelled``.

        Returns
        -------
        ExportTask or None
            None if an export is already running.
        """
        if self.export_task is not None and self.export_task.running:
            return None
        self.export_task = ExportTask(job, exporter, cancelled_type).start()
        LOG.info("export started: %s", getattr(job, "out", ""))
        return self.export_task

    def poll_export(self):
        """Log the end of an export once; returns the task (or None).

        Returns
        -------
        ExportTask or None
        """
        task = self.export_task
        if task is not None and not task.running and not task.logged:
            task.logged = True
            (LOG.error if task.error else LOG.info)("%s", task.message())
            self._changed()
        return task

    def cancel_export(self):
        """Cancel the running export, if any."""
        if self.export_task is not None and self.export_task.running:
            self.export_task.cancel()
            LOG.info("export cancel requested")

    # ------------------------------------------------------------------ status

    def status_line(self, frame_ms=None):
        """str : the status bar: mesh size, mode, t, anchor, frame time."""
        parts = [
            f"{self.n_vertices} vertices, {self.n_faces} triangles",
            self.mode_label(),
            f"t = {self.t:.3f} (frame {self.frame_index} / {self.frames - 1})",
            f"anchor {self.anchor_label()}",
            ("playing " + self.loop_mode + f" {self.speed:g}x") if self.playing else "paused",
        ]
        if frame_ms is not None:
            parts.append(f"frame {frame_ms:.1f} ms")
        return "  |  ".join(parts)

    def warning_line(self):
        """str : warnings of the files loaded and the last notice, or ''."""
        items = list(self.warnings)
        if self.status_message:
            items.append(self.status_message)
        return "; ".join(items)


def nearest_vertex(screen_points, xy, radius_px, mask=None):
    """Index of the point nearest ``xy`` within ``radius_px``, or None.

    Parameters
    ----------
    screen_points : (n, 2) float array
    xy : (2,) array_like
    radius_px : float
    mask : (n,) bool array, optional
        Only these points may be picked.

    Returns
    -------
    int or None
    """
    d2 = np.sum((np.asarray(screen_points, dtype=np.float64) - np.asarray(xy, dtype=np.float64)) ** 2, axis=1)
    if mask is not None:
        d2 = np.where(mask, d2, np.inf)
    k = int(np.argmin(d2))
    return k if d2[k] <= radius_px ** 2 else None


def loaded_from_arrays(mesh, Q, warnings=()):
    """A :class:`~app.loading.LoadedInput` for arrays (tests, benchmarks).

    Parameters
    ----------
    mesh : core.Mesh
    Q : (n, 2) array_like
    warnings : tuple of str

    Returns
    -------
    app.loading.LoadedInput
    """
    from ..core import Pose

    pose = Pose(np.ascontiguousarray(Q, dtype=np.float64), "<array>", None, 0, ())
    return LoadedInput(mesh, pose, tuple(warnings))

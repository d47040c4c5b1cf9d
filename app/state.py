"""Everything the app does, as a plain object with no GUI toolkit.

:class:`AppState` is the application session: it holds the
:class:`app.document.Document` being edited (what the user makes, changed
only by commands, :mod:`app.commands`), the view and playback settings,
the messages, and **one** cache of what is derived from the document
(:class:`app.frames.DerivedCache`, keyed by the document's revision). It
offers every user action as a method; the actions are grouped by what they
act on in mixins beside this module (files and their loading in the
background, keys and Pose mode, the anchor, the view's requests). Beside it, each in its own module, are the
parts that change for their own reasons: the timeline
(:class:`app.playback.Playback`, ``state.playback``), what the canvas shows
(:class:`app.display.Display`, ``state.display``), the keyboard
(:class:`app.keys.Keyboard`) and the work done in the background
(:mod:`app.tasks`). The Dear PyGui view (:mod:`app.gui.view`) only draws
this state and forwards input to it, so all behaviour is unit-tested
without a display.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from ..core import METHOD_LABELS
from ..core.geometry import flipped_triangles
from .colors import ColorScale
from .commands import edit_sequence
from .display import Display
from .frames import FRAME_CAPACITY, DerivedCache, Frame, Twin
from .ghosts import ghost_indices
from .keys import Keyboard
from .loading import collected_warnings
from .loading_task import two_pose_document
from .playback import Playback
from .sequence import Sequence
from .state_anchor import AnchorActions
from .state_files import FileActions
from .state_keys import KeyActions
from .state_loading import LoadActions
from .state_posing import PoseActions
from .state_safety import SafetyActions
from .state_view import ViewActions
from .tasks import SummaryTask, summary_samples
from ..core import ShapeInterpError

__all__ = ["AppState", "Frame", "Twin", "SIDE_GAP"]

#: Gap between the two methods side by side, as a share of the mesh's width.
SIDE_GAP = 0.12

LOG = logging.getLogger(__name__)


class AppState(LoadActions, SafetyActions, FileActions, PoseActions, KeyActions, AnchorActions, ViewActions):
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
        Compute distortion summaries and open files in worker threads (the
        app), or at once (tests).
    mirror : str
        The mirror choice ``loaded`` was read with (:data:`core.MIRROR_CHOICES`).
    recent : app.recent.RecentFiles, optional
        Where opened files are remembered (the app's File > Open recent).
    autosaver : app.autosave.Autosaver, optional
        Where the document's unsaved changes are autosaved (the app); None: not at all.

    Attributes
    ----------
    document : app.document.Document
        What the user makes; ``seq``, ``mesh``, ``history``, ``mesh_path``
        and ``pose_path`` read it.
    mode : {"linear", "arap"}
    playback : app.playback.Playback
        t, frames, speed and loop mode.
    keyboard : app.keys.Keyboard
    display : app.display.Display
        Onion skin, color mode and distortion measure.
    derived : app.frames.DerivedCache
        Frames and values computed from the document.
    error : str or None
        The last load error, until :meth:`dismiss_error`.
    warnings : tuple of str
        Warnings of the files loaded last.
    help_visible, quit_requested, fit_requested, focus_requested, export_open : bool
    focus_face : int or None
        The triangle outlined by :meth:`focus_inverted`.
    open_requested : str or None
        The file dialog the view should open (:meth:`request_open`).
    prompt : app.state_safety.Prompt or None
        The question asked before unsaved changes would be lost (:meth:`answer_prompt`).
    recovery : app.autosave.Recovery or None
        An autosave of an app that did not quit cleanly, offered (:meth:`recover`, :meth:`discard_recovery`).
    load_task : app.loading_task.LoadTask or None
        The file being opened in the background (:meth:`poll_load` shows it when built).
    version : int
        Increases whenever what is displayed may have changed.
    """

    def __init__(self, loaded, mesh_path, pose_path, frames=100, fps=30.0, background=False, mirror="auto",
                 recent=None, autosaver=None):
        self.playback = Playback(frames, fps, on_change=self._changed, on_notice=self._notice_text)
        self.keyboard = Keyboard(self)
        self.mode = "arap"
        self.display = Display(on_change=self._changed)
        self.error = None
        self.status_message = ""
        self.help_visible = False
        self.quit_requested = False
        self.fit_requested = True
        self.export_open = False
        self.open_requested = None
        self.focus_face = None
        self.focus_requested = False
        self.version = 0
        self.export_task = None
        self.summary = SummaryTask(background, on_done=self._changed)
        #: What a view computes of a new document's mesh before its first frame: callables
        #: ``prepare(document, derived)`` that :meth:`derived_for` runs in the loading thread (the canvas's wireframe).
        self.prepare = []
        self._selection = frozenset()  # the key strip's selection: identities of keys (AppKey.identity)
        self._current, self._current_at = None, 0  # the Keys panel's key: its identity, and its index last seen
        self._gesture_cancel = None  # drops the mouse gesture under way (a key strip drag): Esc, a new document
        self.keys_focused = False  # Delete acts on the selected keys even in Pose mode (the strip was clicked last)
        self.auto_key = False  # K: a pin drag in Pose mode keys the pose at t
        self.posing = None
        self._pose_base = self._pose_clean = None  # what the pose editor started from, and its pose then
        self.pose_sessions = 0  # Pose mode entered so often (with the editor's revision, the pose frame's key)
        self.derived = DerivedCache()
        self.recent = recent
        self.autosaver = autosaver
        self.prompt = None
        self.recovery = None
        self._after_save = None  # what a Save answer waits for while the Save as dialog is open
        self.document = None
        self.background = bool(background)  # files open in a worker thread (:meth:`_load`), as summaries compute
        self.load_task = None  # the file being opened in the background (:attr:`loading`)
        self._before_load = ("", None)  # the status line before "loading NAME...", and the document then
        self._install(loaded, mesh_path, pose_path, anchor=None, mirror=mirror)
        LOG.info("loaded %s", self.describe_files())

    # ------------------------------------------------------------------ the document

    @property
    def seq(self) -> Sequence:
        """app.sequence.Sequence : the document's animation."""
        return self.document.seq

    @property
    def mesh(self):
        """core.Mesh : the document's mesh."""
        return self.document.mesh

    @property
    def history(self):
        """app.history.History : the document's undo and redo (of every edit but Pose mode's own)."""
        return self.document.history

    @property
    def mesh_path(self) -> str:
        """str : the mesh file."""
        return self.document.mesh_path

    @property
    def pose_path(self) -> str:
        """str : the end pose's file, or the scene file."""
        return self.document.source_path

    @property
    def mirror(self) -> str:
        """str : how the end pose's mirroring is handled (:data:`core.MIRROR_CHOICES`; :meth:`set_mirror`)."""
        return self.document.mirror

    @property
    def modified(self) -> bool:
        """bool : the document has changes not saved, or Pose mode a pose not keyed (the title's ``*``)."""
        return self.document.modified or self.pose_unkeyed()

    @property
    def n_vertices(self):
        """int : vertices of the current mesh."""
        return self.mesh.n_vertices

    @property
    def n_faces(self):
        """int : triangles of the current mesh."""
        return self.mesh.n_faces

    @property
    def linear(self):
        """core.KeyframeInterpolator : the sequence's linear method."""
        return self.seq.linear

    @property
    def arap(self):
        """core.KeyframeInterpolator : the sequence's ARAP method."""
        return self.seq.arap

    @property
    def Q(self):
        """(n, 2) float64 array : the last key's pose (the end pose of two)."""
        return self.seq.keys[-1].pose

    @property
    def time(self):
        """float : the scene time at the timeline's t, in seconds (t itself for two poses)."""
        return self.seq.time_of(self.playback.t)

    @property
    def interpolator(self):
        """The interpolator of the current mode."""
        return self.interpolator_for(self.mode)

    def interpolator_for(self, mode):
        """The interpolator of ``mode`` ("linear" or "arap")."""
        return self.arap if mode == "arap" else self.linear

    def describe_files(self):
        """str : e.g. ``"man.obj + keyframe.txt (335 vertices, 642 triangles)"``."""
        return (f"{Path(self.mesh_path).name} + {Path(self.pose_path).name} "
                f"({self.n_vertices} vertices, {self.n_faces} triangles)")

    def title(self):
        """str : the window title: file names, a ``*`` for unsaved changes, and the mode."""
        mark = " *" if self.modified else ""
        return f"shapeinterp - {Path(self.mesh_path).name} + {Path(self.pose_path).name}{mark} - {self.mode_label()}"

    def mode_label(self):
        """str : "linear" or "ARAP"."""
        return METHOD_LABELS[self.mode]

    def _install(self, loaded, mesh_path, pose_path, anchor, mirror):
        """A new two-key document of ``loaded`` (mesh at 0 s, pose at 1 s); raises before changing anything."""
        self._install_document(*two_pose_document(loaded, mesh_path, pose_path, anchor, mirror))

    def _install_document(self, document, warnings, frames=None, remember=True, derived=None):
        """Show a new document (built already); ``frames`` sets the timeline's frame count; ``remember`` adds
        it to the recent files; ``derived`` is what :meth:`derived_for` computed of it already."""
        self.cancel_gesture()  # a drag of the old document's keys ends, doing nothing
        self.document = document
        self.derived = DerivedCache() if derived is None else derived
        self.posing = None
        self.warnings = tuple(warnings)
        if frames is not None:  # a scene: its timeline is its frames at its fps
            self.playback.frames = frames
            self.playback.fps = document.seq.fps
        self.selected_key = min(self._current_at, len(document.seq.keys) - 1)  # the Keys panel's; nothing selected
        self._selection = frozenset()
        self.status_message = ""  # a notice about the previous files is no longer true
        self.focus_face = None
        self.fit_requested = True
        if self.recent is not None and remember:
            self.recent.add(*((document.path, "") if document.path else (self.mesh_path, self.pose_path)))
        self._start_summaries()
        self._changed()

    def seq_is_two_pose(self):
        """bool : the sequence is a mesh and one pose as opened (0 s and 1 s, linear, piecewise)."""
        seq = self.seq
        return (len(seq.keys) == 2 and seq.times == (0.0, 1.0) and seq.keys[0].is_rest
                and seq.interpolation == "piecewise" and all(k.easing.name == "linear" for k in seq.keys))

    def end_inverted(self):
        """int : triangles of the last key inverted against the mesh (once per revision)."""
        return self.derived.value("end_inverted", self.document.revision,
                                  lambda: len(flipped_triangles(self.mesh.vertices, self.Q, self.mesh.faces)))

    def _edit(self, label, make):
        """Apply one edit of the keys (``make(seq)`` returns the new sequence) as a command, keeping the scene time."""
        time = self.time
        try:
            with collected_warnings("app") as notes:
                self.document.apply(edit_sequence(self.document, label, make))
        except ShapeInterpError as exc:
            return self._notice(exc)
        self._sequence_changed(time, notes)
        return True

    def _sequence_changed(self, time, notes=()):
        """The keys changed (an edit, its undo or redo): keep the scene time and recompute what depends on them."""
        self.warnings = tuple(dict.fromkeys((*self.warnings, *notes)))
        self.playback.frames = max(self.playback.frames, 2)
        self.playback.t = self.seq.fraction_of(time)
        self.selected_key = self.selected_key  # the selection follows its keys; the panel's key, gone, a neighbour
        self._start_summaries()
        self._changed()

    # ------------------------------------------------------------------ frames

    def _changed(self):
        self.version += 1

    def _frame_key(self, mode, t):
        return (self.document.revision, mode, float(t), self.anchor)

    def frame(self):
        """The current frame (solved once per change; in Pose mode the pose being edited, from the frame at t).

        Returns
        -------
        Frame
        """
        if self.posing is not None:  # the pose being edited, measured against the rest shape
            self.sync_pose()
            editor = self.posing
            key = (self.pose_sessions, editor.revision, self.mode, self.playback.t)
            return self.derived.value("pose", key, lambda: Frame(
                self.playback.t, self.mode, editor.snapshot.pose, lambda X: editor.distortion()))
        return self.frame_at(self.mode, self.playback.t)

    def frame_at(self, mode, t):
        """A frame of ``mode`` at the timeline's ``t`` (0..1), from the cache or solved."""
        def solve():
            interp, time = self.interpolator_for(mode), self.seq.time_of(t)
            return Frame(float(t), mode, interp.at(time), lambda X: interp.distortion(X, time))
        self.derived.capacity = self._frame_capacity()
        return self.derived.frame(self._frame_key(mode, t), solve, group=mode)

    def _frame_capacity(self):
        """Frames kept per method: a few, and with the onion skin on every frame its ghosts reach, plus what
        stepping one frame touches before a frame comes back (2 reach + spacing), so a step solves one."""
        d = self.display
        if not (d.onion and d.ghosts):
            return FRAME_CAPACITY
        return FRAME_CAPACITY + 2 * d.ghosts * d.ghost_spacing + d.ghost_spacing + 1

    def _box(self):
        """The box of the mesh, every key and both methods' frames halfway between keys (once per revision)."""
        doc = self.document
        return self.derived.value("box", (doc.revision, doc.anchor), lambda: _solve_box(doc.seq))

    def derived_for(self, document, mode, t):
        """What the first frame of ``document`` needs, computed now (in a loading thread: touches no state).

        The box to fit, the end pose's inverted triangles, and the frame of
        ``mode`` at the timeline's ``t`` with its distortion, in a cache for
        :meth:`_install_document` (a frame shown at another t or mode is
        solved then, as it would be); the mesh's edges, which the canvas
        outlines and draws as its wireframe (``Mesh.edge_table``, kept by
        the mesh), and what the views ask for (:attr:`prepare`).

        Returns
        -------
        app.frames.DerivedCache
        """
        derived, seq, t = DerivedCache(), document.seq, float(t)
        derived.value("box", (document.revision, document.anchor), lambda: _solve_box(seq))
        derived.value("end_inverted", document.revision, lambda: len(flipped_triangles(
            seq.mesh.vertices, seq.keys[-1].pose, seq.mesh.faces)))
        interp, time = (seq.arap if mode == "arap" else seq.linear), seq.time_of(t)
        frame = derived.frame((document.revision, mode, t, document.anchor),
                              lambda: Frame(t, mode, interp.at(time), lambda X: interp.distortion(X, time)), group=mode)
        frame.distortion  # noqa: B018  (computed now, not in the first frame)
        seq.mesh.edge_table  # noqa: B018  (the same)
        for prepare in self.prepare:
            prepare(document, derived)
        return derived

    def bounds(self):
        """World box to fit: the start, end and both methods' middle frames, twice as wide side by side, and in
        Pose mode the pose being edited with its pins.

        Returns
        -------
        lo, hi : (2,) float64 arrays
        """
        lo, hi = self._box()
        if self.display.side_by_side:
            hi = hi + self._twin_offset(lo, hi)
        if self.posing is not None:  # F fits what is shown: the pose being edited and its pins too
            self.sync_pose()
            shown = np.concatenate([self.posing.snapshot.pose[self.mesh.used], self.posing.snapshot.targets])
            lo, hi = np.minimum(lo, shown.min(axis=0)), np.maximum(hi, shown.max(axis=0))
        return lo, hi

    @staticmethod
    def _twin_offset(lo, hi):
        return np.array([(hi[0] - lo[0]) * (1 + SIDE_GAP), 0.0])

    def twin(self):
        """The other method at the current t, to draw beside, or None (side by side off).

        Returns
        -------
        Twin or None
        """
        if not self.display.side_by_side:
            return None
        other = "linear" if self.mode == "arap" else "arap"
        lo, hi = self._box()
        return Twin(self.frame_at(other, self.playback.t), self._twin_offset(lo, hi),
                    (self.mode_label(), METHOD_LABELS[other]), (lo, hi))

    def ghost_frames(self):
        """The onion skin's neighbouring frames: before t, then after, nearest first.

        :attr:`Display.ghosts` on each side, :attr:`Display.ghost_spacing`
        frames apart, on the timeline's frames (from the frame nearest t), in
        the current mode; those outside the timeline are left out (the rule
        exports share: :func:`app.ghosts.ghost_indices`). The cache keeps
        every frame within their reach of t, so that stepping on by one
        frame solves one new frame (the farthest ghost ahead).

        Returns
        -------
        list of ((n, 2) float64 array, float)
            Positions and opacity (1 nearest, fading with distance).
        """
        d, pb = self.display, self.playback
        last = max(pb.frames - 1, 1)
        return [(self.frame_at(self.mode, index / last).X, fade)
                for index, fade in ghost_indices(pb.frame_index, pb.frames, d.ghosts, d.ghost_spacing)]

    def _start_summaries(self):
        """(Re)compute both methods' distortion summaries, maybe in a thread."""
        self.summary.start({"linear": self.linear, "arap": self.arap}, summary_samples(self.mesh.n_faces),
                           span=(self.seq.start, self.seq.end))

    def summaries(self, wait=0.0):
        """Both methods' complete distortion summaries, or None while computing (:meth:`SummaryTask.result`)."""
        return self.summary.result(wait)

    def summary_progress(self):
        """The summaries computed so far, or None (:meth:`app.tasks.SummaryTask.progress`)."""
        return self.summary.progress()

    def color_scale(self):
        """The colour scale of the canvas, the plots and the app's exports.

        The selected measure's (also while the canvas is plain), fitted to
        both methods' frames over t (both share one scale, so their colours
        compare), as far as the summaries have come; before the first
        samples, a default extent of 1.

        Returns
        -------
        app.colors.ColorScale
        """
        color = self.display.measure
        progress = self.summary.progress()
        return ColorScale(color, 1.0) if progress is None else progress.scale(color)


def _solve_box(seq):
    """The box of a sequence's mesh, keys and both methods' frames halfway between keys: ``(lo, hi)``."""
    used = seq.mesh.used
    times = np.asarray(seq.times)
    middles = (times[:-1] + times[1:]) / 2
    frames = [seq.mesh.vertices, *(k.pose for k in seq.keys),
              *(interp.at(t) for t in middles for interp in (seq.arap, seq.linear))]
    points = np.concatenate([X[used] for X in frames])
    return points.min(axis=0), points.max(axis=0)


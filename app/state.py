"""Everything the app does, as a plain object with no GUI toolkit.

:class:`AppState` holds the loaded files, both interpolators, the mode, the
anchor (with undo) and the messages, and offers every user action as a
method. Beside it, each in its own module, are the parts that change for
their own reasons: the timeline (:class:`app.playback.Playback`,
``state.playback``), what the canvas shows (:class:`app.display.Display`,
``state.display``), the keyboard (:class:`app.keys.Keyboard`) and the work
done in the background (:mod:`app.tasks`). The Dear PyGui view
(:mod:`app.gui.view`) only draws this state and forwards input to it, so all
behaviour is unit-tested without a display (``tests/test_state.py``).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.geometry import flipped_triangles, signed_areas
from ..core import (
    METHOD_LABELS,
    METHODS,
    MIRROR_CHOICES,
    ShapeInterpError,
    format_scene,
    load_scene,
    read_scene,
    write_pose,
    parse_anchor,
)
from .colors import ColorScale
from .sequence import Sequence
from .display import Display
from .export import ExportCancelled, ExportJob, export_animation
from .history import History
from .keys import Keyboard
from .limits import PICK_RADIUS_PX
from .atomic import OutputError, atomic_file
from .loading import collected_warnings, load_mesh, load_pose_for
from .picking import nearest_vertex
from .posing import PoseEditor
from .meshing import mesh_to_files
from .render import Texture
from ..core.mtl import mtl_path_for
from .playback import Playback
from .tasks import ExportTask, SummaryTask, summary_samples

__all__ = ["AppState", "Frame", "Twin"]

#: File dialogs the state can ask the view for: open a mesh (then its pose), another
#: end pose, a scene, a pose to add as a key; save the scene under a name.
OPEN_KINDS = ("mesh", "pose", "scene", "key_pose", "save_scene", "save_pose", "image")
#: Samples per segment of the anchor's drawn path.
PATH_SAMPLES = 24

#: Gap between the two methods side by side, as a share of the mesh's width.
SIDE_GAP = 0.12

LOG = logging.getLogger(__name__)



@dataclass(frozen=True)
class Twin:
    """The other method's frame, drawn beside the current one (side by side).

    Attributes
    ----------
    frame : Frame
    offset : (2,) float64 array
        World shift of the twin (to the right of the current method's box).
    labels : (str, str)
        Names of the current method and of the twin.
    box : (lo, hi) pair of (2,) float64 arrays
        The current method's world box (the twin's is shifted by ``offset``).
    """

    frame: "Frame"
    offset: np.ndarray
    labels: tuple
    box: tuple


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
    mirror : str
        The mirror choice ``loaded`` was read with (:data:`core.MIRROR_CHOICES`).
    recent : app.recent.RecentFiles, optional
        Where opened files are remembered (the app's File > Open recent).

    Attributes
    ----------
    mode : {"linear", "arap"}
    mirror : str
        How the end pose's mirroring is handled (:data:`core.MIRROR_CHOICES`);
        :meth:`set_mirror` changes it.
    playback : app.playback.Playback
        t, frames, speed and loop mode.
    keyboard : app.keys.Keyboard
    display : app.display.Display
        Onion skin, color mode and distortion measure.
    error : str or None
        The last load error, until :meth:`dismiss_error`.
    warnings : tuple of str
        Warnings of the files loaded last.
    help_visible : bool
    quit_requested : bool
    fit_requested : bool
        The view should refit the canvas (set by :meth:`fit`, loading).
    focus_face : int or None
        The triangle outlined by :meth:`focus_inverted`.
    focus_requested : bool
        The view should zoom to :attr:`focus_face`.
    export_open : bool
        The export dialog is shown (:meth:`open_export`, :meth:`close_export`).
    open_requested : {None, "mesh", "pose"}
        The view should open that file dialog (set by :meth:`request_open`).
    version : int
        Increases whenever what is displayed may have changed.
    """

    def __init__(self, loaded, mesh_path, pose_path, frames=100, fps=30.0, background=False, mirror="auto",
                 recent=None):
        self.playback = Playback(frames, fps, on_change=self._changed, on_notice=self._notice_text)
        self.keyboard = Keyboard(self)
        self.mode = "arap"
        self.mirror = mirror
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
        self.history = History()
        self.export_task = None
        self.summary = SummaryTask(background, on_done=self._changed)
        self.selected_key = 0
        self.posing = None
        self._texture = None
        self._end_inverted = None
        self._areas_of = self._box_of = None
        self._frame = None
        self._twin_cache = None
        self._ghosts = {}
        self._anchor_path = None  # (interpolator, anchor, path) of the last anchor_path()
        self.recent = recent
        self._install(loaded, mesh_path, pose_path, anchor=None)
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
        return METHOD_LABELS[self.mode]

    def _install(self, loaded, mesh_path, pose_path, anchor):
        """Build the two-key sequence of ``loaded`` (mesh at 0 s, pose at 1 s); raises before changing anything."""
        with collected_warnings("app") as notes:  # e.g. an ill-conditioned system or a mirror-image pose
            seq = Sequence.two_pose(loaded.mesh, loaded.pose.positions, pose_path, anchor, self.mirror)
        self.loaded = loaded
        self._install_sequence(seq, mesh_path, pose_path, tuple(loaded.warnings) + tuple(notes))

    def _install_sequence(self, seq, mesh_path, pose_path, warnings, frames=None):
        """Show the sequence ``seq`` (built already); ``frames`` sets the timeline's frame count."""
        self.seq, self.mesh = seq, seq.mesh
        self.posing = None
        self.mesh_path, self.pose_path = str(mesh_path), str(pose_path)
        self.warnings = tuple(warnings)
        if frames is not None:
            self.playback.frames = frames
        self.selected_key = min(self.selected_key, len(seq.keys) - 1)
        self.status_message = ""  # a notice about the previous files is no longer true
        self.focus_face = None
        self._frame = None
        self.fit_requested = True
        if self.recent is not None:
            self.recent.add(*((seq.path, "") if seq.path else (self.mesh_path, self.pose_path)))
        self._start_summaries()
        self._changed()

    def seq_is_two_pose(self):
        """bool : the sequence is a mesh and one pose as opened (0 s and 1 s, linear, piecewise)."""
        seq = self.seq
        return (len(seq.keys) == 2 and seq.times == (0.0, 1.0) and seq.keys[0].is_rest
                and seq.interpolation == "piecewise" and all(k.easing.name == "linear" for k in seq.keys))

    def end_inverted(self):
        """int : triangles of the last key inverted against the mesh."""
        cached = self._end_inverted
        if cached is None or cached[0] is not self.Q:  # asked every drawn frame: once per end pose
            count = len(flipped_triangles(self.mesh.vertices, self.Q, self.mesh.faces))
            self._end_inverted = cached = (self.Q, count)
        return cached[1]

    # ------------------------------------------------------------------ scenes and keys

    def open_scene(self, path):
        """Open a scene file (its mesh, keys, fps and interpolation); on error keep everything.

        Returns
        -------
        bool
            True if opened; otherwise :attr:`error` holds the message.
        """
        try:
            scene = read_scene(path)
            with collected_warnings("app") as notes:
                loaded = load_scene(scene)
                seq = Sequence.from_scene(loaded)
        except (ShapeInterpError, OSError) as exc:
            return self._fail(exc)
        self.loaded = None
        self.playback.t = 0.0
        self._install_sequence(seq, scene.mesh, path, notes, frames=seq.frame_count())
        self.history.clear()
        self.error = None
        LOG.info("opened scene %s (%d keys, %g s)", Path(path).name, len(seq.keys), seq.duration)
        return True

    def save_scene(self, path=None):
        """Ctrl+S: write the scene file (atomically), and a pose file for each key made in the app.

        Parameters
        ----------
        path : str or os.PathLike, optional
            Default: the file the scene was opened from or saved to last.

        Returns
        -------
        bool
            False (and the status line says why) if it could not be written.
        """
        path = path or self.seq.path
        if path is None:
            self.request_open("save_scene")
            return False
        path = Path(path)
        if path.suffix.lower() != ".json":  # a name typed without its extension
            path = path.with_name(path.name + ".json")
        try:
            written = {}
            for k in self.seq.unsaved_keys():
                pose_path = path.with_name(f"{path.stem}.key{k}.txt")
                with atomic_file(pose_path) as tmp:
                    write_pose(tmp, self.seq.keys[k].pose, comments=f"key {k} of {path.name}")
                written[k] = pose_path
            scene = self.seq.scene(self.mesh_path, path, written)
            with atomic_file(path) as tmp:
                tmp.write_text(format_scene(scene, path), encoding="utf-8")  # paths relative to the real name
        except (ShapeInterpError, OSError, OutputError) as exc:
            return self._notice(exc)
        self.seq = self.seq.saved_as(str(path), written)
        self.pose_path = str(path)
        if self.recent is not None:
            self.recent.add(str(path), "")
        self.status_message = f"saved {path.name}" + (f" and {len(written)} pose file(s) beside it" if written else "")
        LOG.info("%s", self.status_message)
        self._changed()
        return True

    def _edit(self, make):
        """Apply one edit of the keys (``make(seq)`` returns the new sequence), keeping the scene time."""
        time = self.time
        try:
            with collected_warnings("app") as notes:
                seq = make(self.seq)
        except ShapeInterpError as exc:
            return self._notice(exc)
        self.seq = seq
        self.warnings = tuple(dict.fromkeys((*self.warnings, *notes)))
        self.playback.frames = max(self.playback.frames, 2)
        self.playback.t = seq.fraction_of(time)
        self.selected_key = min(self.selected_key, len(seq.keys) - 1)
        self._frame = self._twin_cache = None
        self._ghosts = {}
        self._start_summaries()
        self._changed()
        return True

    # ------------------------------------------------------------------ texture

    def texture(self):
        """The mesh's texture (its image through its texture coordinates), or None without one.

        Read once per mesh; an image that cannot be read is said once in
        the status line and the mesh has no texture.

        Returns
        -------
        app.render.Texture or None
        """
        mesh = self.mesh
        if self._texture is not None and self._texture[0] is mesh:
            return self._texture[1]
        texture = None
        if mesh.uv is not None and mesh.image:
            try:
                texture = Texture.read(mesh.image, mesh.uv)
            except ShapeInterpError as exc:
                self._notice(exc)
        self._texture = (mesh, texture)
        return texture

    def new_mesh_from_image(self, image):
        """File > New mesh from image: mesh a drawing, write it beside the image, open it textured.

        The OBJ (with texture coordinates) and its ``.mtl`` go next to the
        image as ``NAME_mesh.obj`` (``NAME_mesh2.obj``, ... if taken), so a
        scene can refer to them; the end pose is the mesh itself, ready for
        Pose mode. On any error everything stays as it was.

        Returns
        -------
        bool
        """
        image = Path(image)
        out = next(p for p in (image.with_name(f"{image.stem}_mesh{k or ''}.obj") for k in range(1000))
                   if not p.exists() and not mtl_path_for(p).exists())
        try:
            with collected_warnings("app") as notes:
                mesh_to_files(image, out)
        except (ShapeInterpError, OSError, OutputError) as exc:
            return self._fail(exc)
        if not self.load_files(out, out):
            return False
        self.warnings = tuple(dict.fromkeys((*self.warnings, *notes)))
        self.show_texture()
        self.status_message = f"meshed {image.name}: {self.n_faces} triangles, written to {out.name}"
        LOG.info("%s", self.status_message)
        return True

    def show_texture(self):
        """T: draw the mesh's texture image on it; refused (in words) for a mesh without one."""
        if self.texture() is None:
            return self._notice_text(f"{Path(self.mesh_path).name} has no texture: mesh a drawing with "
                                     "'shapeinterp mesh IMAGE' (or File > New mesh from image)") or False
        self.display.set_color("texture")
        return True

    # ------------------------------------------------------------------ pose mode

    def toggle_pose_mode(self):
        """P: pose the current shape by dragging handles, or go back to playback."""
        if self.posing is None:
            self.enter_pose_mode()
        else:
            self.leave_pose_mode()

    def enter_pose_mode(self):
        """Edit from the current frame (paused): handles pin vertices; dragging them poses the mesh."""
        self.playback.playing = False
        k = self.seq.key_at(self.time)  # on a key posed before: its handles again
        handles = self.seq.keys[k].handles if k is not None else ()
        try:
            self.posing = PoseEditor(self.mesh, start=self.frame().X, handles=handles)
        except ShapeInterpError as exc:  # handles the solver does not take (from a scene file): start without
            self.posing = PoseEditor(self.mesh, start=self.frame().X)
            self._notice_text(f"key {k + 1}'s handles are not used: {exc}")
        self._frame = None
        LOG.info("pose mode at t=%.3f", self.time)
        self._changed()

    def leave_pose_mode(self):
        """Back to playback (keys set in Pose mode stay)."""
        if self.posing is not None:
            self.posing = None
            self._frame = None
            LOG.info("pose mode off")
            self._changed()

    def pose_changed(self):
        """The pose editor changed the pose or its handles: redraw."""
        self._frame = None
        if self.posing is not None and self.posing.message:
            self._notice_text(self.posing.message)
            self.posing.message = ""
        self._changed()

    def set_key_from_pose(self):
        """Set key: the pose being edited becomes the key at the current time (replacing one there)."""
        if self.posing is None:
            return self._notice_text("Set key works in Pose mode (P)") or False
        pose, time, handles = self.posing.pose.copy(), self.time, self.posing.handles
        k = self.seq.key_at(time)
        make = (lambda seq: seq.with_pose(k, pose, handles=handles)) if k is not None else \
            (lambda seq: seq.with_key(time, pose, handles=handles))
        if not self._edit(make):
            return False
        self.selected_key = self.seq.key_at(time)
        self.status_message = f"key {self.selected_key + 1} set at {time:.3f} s"
        LOG.info("%s", self.status_message)
        return True

    def save_pose(self, path):
        """Save the pose being edited as a keyframe file (.txt) or an OBJ (atomic)."""
        if self.posing is None:
            return self._notice_text("Save pose works in Pose mode (P)") or False
        try:
            self.posing.save(path)
        except (ShapeInterpError, OSError, OutputError) as exc:
            return self._notice(exc)
        self.status_message = f"saved pose {Path(path).name}"
        LOG.info("%s", self.status_message)
        self._changed()
        return True

    def set_time(self, time):
        """Go to a scene time (clipped to the first and last key); the plots' clicks and drags."""
        self.playback.set_t(self.seq.fraction_of(time))

    def select_key(self, k):
        """Select key ``k`` and go to its time."""
        k = int(np.clip(int(k), 0, len(self.seq.keys) - 1))
        self.selected_key = k
        self.playback.playing = False
        self.playback.set_t(self.seq.fraction_of(self.seq.keys[k].time))
        self._changed()

    def next_key(self, direction=1):
        """Page Down / Page Up: go to the next (previous) key after (before) the current time."""
        k = self.seq.neighbour_key(self.time, direction)
        if k is None:
            k = len(self.seq.keys) - 1 if direction > 0 else 0
        self.select_key(k)

    def set_key_time(self, time, k=None):
        """Move the selected key (or key ``k``) to ``time`` seconds, between its neighbours."""
        k = self.selected_key if k is None else k
        if self._edit(lambda seq: seq.with_key_time(k, time)):
            self.select_key(k)
            return True
        return False

    def set_key_easing(self, easing, k=None):
        """The easing of the segment that starts at the selected key (or key ``k``)."""
        k = self.selected_key if k is None else k
        return self._edit(lambda seq: seq.with_easing(k, easing))

    def set_interpolation(self, interpolation):
        """``"piecewise"`` or ``"smooth"`` (C1 through the keys)."""
        return self._edit(lambda seq: seq.with_interpolation(interpolation))

    def add_key_from_frame(self):
        """A new key at the current time, with the current frame's pose (of the current method)."""
        time, X = self.time, self.frame().X.copy()
        if self._edit(lambda seq: seq.with_key(time, X)):
            self.selected_key = self.seq.key_at(time)
            return True
        return False

    def add_key_from_file(self, pose_path, time=None):
        """A new key at the current time (or ``time``) with the pose read from a file."""
        time = self.time if time is None else float(time)
        try:
            loaded = load_pose_for(self.mesh, pose_path, self.mirror, interface="app")
        except (ShapeInterpError, OSError) as exc:
            return self._fail(exc)
        if self._edit(lambda seq: seq.with_key(time, loaded.pose.positions, str(pose_path), self.mirror)):
            self.selected_key = self.seq.key_at(time)
            self.warnings = tuple(dict.fromkeys((*self.warnings, *loaded.warnings)))
            return True
        return False

    def delete_key(self, k=None):
        """Delete the selected key (or key ``k``); two keys at least remain."""
        k = self.selected_key if k is None else k
        return self._edit(lambda seq: seq.without_key(k))

    def read_mesh(self, mesh_path):
        """Read and check a mesh before its pose is asked for; shows the error if it fails.

        Parameters
        ----------
        mesh_path : str or os.PathLike

        Returns
        -------
        (core.Mesh, tuple of str) or None
            The mesh and its warnings, for :meth:`load_files`; None (and
            :attr:`error` holds the message) if it cannot be used.
        """
        try:
            return load_mesh(mesh_path, interface="app")
        except (ShapeInterpError, OSError) as exc:
            self._fail(exc)
            return None

    def load_files(self, mesh_path, pose_path, mesh=None):
        """Load a new mesh and end pose; on any error keep everything as it was.

        Parameters
        ----------
        mesh_path, pose_path : str or os.PathLike
        mesh : (core.Mesh, tuple of str), optional
            The mesh already read by :meth:`read_mesh` from ``mesh_path``.

        Returns
        -------
        bool
            True if loaded; otherwise :attr:`error` holds the message.
        """
        try:
            mesh = load_mesh(mesh_path, interface="app") if mesh is None else mesh
            loaded = load_pose_for(mesh[0], pose_path, self.mirror, interface="app", mesh_warnings=mesh[1])
            self._install(loaded, mesh_path, pose_path, anchor=None)
        except (ShapeInterpError, OSError) as exc:
            return self._fail(exc)
        self.history.clear()
        self.error = None
        LOG.info("loaded %s", self.describe_files())
        return True

    def open_recent(self, index):
        """Load the ``index``-th entry of :attr:`recent` (File > Open recent): a mesh and pose, or a scene.

        Returns
        -------
        bool
            As :meth:`load_files`.
        """
        first, pose = self.recent.entries[int(index)]
        return self.open_scene(first) if not pose else self.load_files(first, pose)

    def set_mirror(self, mirror):
        """Choose how the end pose's mirroring is handled, and reload the pose with it.

        Parameters
        ----------
        mirror : {"auto", "never", "flip-y", "flip-x"}
            One of :data:`core.MIRROR_CHOICES`.

        Returns
        -------
        bool
            False (and :attr:`error` says why) if the pose cannot be reloaded;
            the previous choice is kept then.
        """
        if mirror not in MIRROR_CHOICES:
            raise ValueError(f"mirror must be one of {MIRROR_CHOICES}, got {mirror!r}")
        if not self.seq_is_two_pose():
            return self._notice_text("a scene's keys keep the mirror choice they were read with "
                                     "(\"mirror\" per key in the scene file)") or False
        previous, self.mirror = self.mirror, mirror
        if self.load_pose(self.pose_path):
            LOG.info("mirror %s", mirror)
            return True
        self.mirror = previous
        return False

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
            loaded = load_pose_for(self.mesh, pose_path, self.mirror, interface="app")
            if self.seq_is_two_pose():
                self._install(loaded, self.mesh_path, pose_path, anchor=self.anchor)
            elif not self._edit(lambda seq: seq.with_pose(len(seq.keys) - 1, loaded.pose.positions, str(pose_path),
                                                          self.mirror)):
                return False  # a sequence's other keys are kept: the pose replaces its last key's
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
        if mode not in METHODS:
            raise ValueError(f"mode must be one of {METHODS}, got {mode!r}")
        self.mode = mode
        if reset:
            self.playback.t, self.playback.direction = 0.0, 1
        LOG.info("mode %s%s", mode, ", t reset to 0" if reset else "")
        self._changed()

    def set_linear(self):
        """Z: linear mode and t = 0."""
        self.set_mode("linear")

    def set_arap(self):
        """X: ARAP mode and t = 0."""
        self.set_mode("arap")

    # ------------------------------------------------------------------ anchor

    @property
    def anchor(self):
        """int or "centroid" : the ARAP anchor."""
        return self.arap.anchor

    def set_anchor(self, anchor, record=True):
        """Pin a vertex (or the centroid) as the ARAP anchor; O(n).

        Parameters
        ----------
        anchor : int, "centroid" or tuple of int
        record : bool
            Make the change undoable.

        Returns
        -------
        bool
            False (and :attr:`status_message` says why, in the core's words)
            for an anchor :func:`core.resolve_anchor` refuses.
        """
        previous = self.anchor
        try:
            self.arap.set_anchor(anchor)  # the core validates it and gives its canonical form
        except ShapeInterpError as exc:
            return self._notice(exc)
        if self.anchor == previous:
            return True
        if record:
            self.history.record(previous)
        LOG.info("anchor %s", self.anchor_label())
        self._changed()
        return True

    def set_anchor_text(self, text):
        """Pin the anchor written as text (``"12"``, ``"centroid"``, ``"3,40"``; :func:`core.parse_anchor`).

        Returns
        -------
        bool
            False (and :attr:`status_message` says why) for text or an
            anchor the core refuses.
        """
        try:
            anchor = parse_anchor(text)
        except ShapeInterpError as exc:
            return self._notice(exc)
        return self.set_anchor(anchor)

    def _notice(self, exc):
        """Show a refused action's reason in the status line; returns False."""
        self._notice_text(str(exc))
        return False

    def _notice_text(self, message):
        """Show a notice in the status line (until dismissed or the next load)."""
        self.status_message = message
        LOG.warning("%s", message)
        self._changed()

    def set_anchor_centroid(self):
        """Pin the area-weighted centroid."""
        return self.set_anchor("centroid")

    def anchor_label(self):
        """str : e.g. ``"vertex 12"``, ``"vertices 3, 40"`` or ``"centroid"``."""
        return self._anchor_words(self.anchor)

    @staticmethod
    def _anchor_words(anchor):
        if anchor == "centroid":
            return anchor
        return f"vertex {anchor}" if isinstance(anchor, int) else "vertices " + ", ".join(map(str, anchor))

    def undo(self):
        """U: undo the last handle change in Pose mode, else the last anchor change."""
        if self.posing is not None:
            done = self.posing.undo()
            self.pose_changed()
            return done
        return self.undo_anchor()

    def redo(self):
        """Shift+U: redo in Pose mode, else redo an anchor change."""
        if self.posing is not None:
            done = self.posing.redo()
            self.pose_changed()
            return done
        return self.redo_anchor()

    def delete_handle(self):
        """Delete: remove the last handle added (Pose mode)."""
        if self.posing is None or not self.posing.handles:
            return False
        done = self.posing.remove_handle(len(self.posing.handles) - 1)
        self.pose_changed()
        return done

    def undo_anchor(self):
        """U: go back to the previous anchor."""
        previous = self.history.undo(self.anchor)
        return previous is not None and self.set_anchor(previous, record=False)

    def redo_anchor(self):
        """Shift+U: redo an undone anchor change."""
        following = self.history.redo(self.anchor)
        return following is not None and self.set_anchor(following, record=False)

    def undo_hint(self):
        """str : what undo would do, or that there is nothing to undo (the button's tooltip)."""
        previous = self.history.peek_undo()
        return "nothing to undo" if previous is None else f"undo: back to {self._anchor_words(previous)}"

    def redo_hint(self):
        """str : what redo would do, or that there is nothing to redo."""
        following = self.history.peek_redo()
        return "nothing to redo" if following is None else f"redo: {self._anchor_words(following)} again"

    def pick_anchor(self, screen_xy, world_to_screen, radius_px=PICK_RADIUS_PX):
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
        k = nearest_vertex(world_to_screen(self.frame().X), screen_xy, radius_px, self.mesh.used)
        if k is None:
            LOG.debug("click at %s: no vertex within %g px", tuple(screen_xy), radius_px)
            return None
        self.set_anchor(k)
        return k

    def anchor_path(self):
        """Start and end of the anchor's straight path: (2, 2) float64 array.

        The pinned vertex's (the first one's, if several are pinned), or
        the area-weighted centroid of the whole mesh.
        """
        arap, anchor = self.arap, self.anchor
        cached = self._anchor_path
        if cached is not None and cached[0] is arap and cached[1] == anchor:  # drawn every frame: once per anchor
            return cached[2]
        seq = self.seq
        samples = np.unique(np.concatenate([np.linspace(seq.start, seq.end, PATH_SAMPLES * (len(seq.keys) - 1) + 1),
                                            seq.times]))
        path = np.stack([self._anchor_point(arap, anchor, t) for t in samples])
        path.setflags(write=False)
        self._anchor_path = (arap, anchor, path)
        return path

    def _anchor_point(self, arap, anchor, time):
        points = arap.anchor_points(time)  # (components, 2)
        if anchor == "centroid":
            weights = self._component_areas(arap)
            return weights @ points / weights.sum()
        return points[arap.labels[anchor if isinstance(anchor, int) else anchor[0]]]

    def _component_areas(self, arap):
        """(c,) float64 array : each component's rest area (the centroid's weights), once per mesh."""
        cached = self._areas_of
        if cached is None or cached[0] is not self.mesh:  # the anchor marker asks every drawn frame
            F = self.mesh.faces
            areas = np.bincount(arap.labels[F[:, 0]], np.abs(signed_areas(self.mesh.vertices, F)),
                                minlength=arap.n_components)
            self._areas_of = cached = (self.mesh, areas)
        return cached[1]

    def anchor_position(self):
        """Where the anchor is at the current t: (2,) float64 array."""
        return self._anchor_point(self.arap, self.anchor, self.time)

    # ------------------------------------------------------------------ inverted triangles

    def inverted_faces(self):
        """(k,) int64 array : triangles inverted in the current frame."""
        return np.flatnonzero(self.frame().distortion.inverted)

    def focus_inverted(self):
        """I: outline the next inverted triangle of the frame, and ask the view to zoom to it.

        With none at the current t, goes to the end pose (t = 1) if that
        has some. Repeated presses cycle through them.

        Returns
        -------
        int or None
            The triangle focused, or None (the status line says why).
        """
        faces = self.inverted_faces()
        if not len(faces) and self.playback.t != 1.0 and self.frame_at(self.mode, 1.0).distortion.inverted.any():
            self.playback.set_t(1.0)
            faces = self.inverted_faces()
        if not len(faces):
            self._notice_text(f"no inverted triangles in {self.mode_label()} at t = {self.playback.t:.3f} "
                              "or in the end pose")
            self.focus_face = None
            return None
        later = faces[faces > self.focus_face] if self.focus_face is not None else faces
        self.focus_face = int(later[0] if len(later) else faces[0])
        self.focus_requested = True
        self.status_message = (f"inverted triangle {self.focus_face} ({int(np.searchsorted(faces, self.focus_face)) + 1}"
                               f" of {len(faces)} at t = {self.playback.t:.3f}); I: next, F: fit")
        LOG.info("focus on inverted triangle %d", self.focus_face)
        self._changed()
        return self.focus_face

    # ------------------------------------------------------------------ overlays and requests to the view

    def toggle_help(self):
        """F1 / ?: show or hide the shortcut list."""
        self.help_visible = not self.help_visible
        self._changed()

    def close_help(self):
        """Esc: close the export dialog, else hide the shortcut list and dismiss an error; with none shown, dismiss the warnings."""
        if self.export_open:
            self.close_export()
            return
        if not (self.help_visible or self.error):
            self.dismiss_warnings()
            return
        self.help_visible = False
        self.error = None
        self._changed()

    def dismiss_warnings(self):
        """Clear the warning line (the files' warnings and the last notice) until something new happens."""
        self.warnings, self.status_message = (), ""
        self._changed()

    def fit(self):
        """F: ask the view to fit the mesh to the canvas (and end a focus on a triangle)."""
        self.fit_requested = True
        self.focus_face = None
        self._changed()

    def open_export(self):
        """E: open the export dialog."""
        self.export_open = True
        LOG.info("export dialog")
        self._changed()

    def close_export(self):
        """Esc or Close: hide the export dialog (an export keeps running)."""
        if self.export_open:
            self.export_open = False
            LOG.info("export dialog closed")
            self._changed()

    def request_open(self, kind):
        """Ctrl+O / Ctrl+P / ...: ask the view for a file dialog.

        Parameters
        ----------
        kind : str
            One of :data:`OPEN_KINDS`.
        """
        if kind not in OPEN_KINDS:
            raise ValueError(f"kind must be one of {OPEN_KINDS}, got {kind!r}")
        self.open_requested = kind
        self._changed()

    def quit(self):
        """Q: ask the view to close."""
        self.quit_requested = True
        LOG.info("quit")

    # ------------------------------------------------------------------ keys

    def key_down(self, key, typing=False):
        """A key-press event; see :meth:`app.keys.Keyboard.key_down`."""
        return self.keyboard.key_down(key, typing)

    def key_up(self, key):
        """A key release; see :meth:`app.keys.Keyboard.key_up`."""
        self.keyboard.key_up(key)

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
        key = (self.playback.t, self.mode, self.anchor, id(self.interpolator))
        if self.posing is not None:  # the pose being edited, measured against the rest shape
            snapshot = self.posing.snapshot
            if f is None or self._frame_key != ("pose", id(snapshot)):  # the pose itself, not a copy
                f = Frame(self.playback.t, self.mode, snapshot.pose, self.posing.distortion())
                self._frame, self._frame_key = f, ("pose", id(snapshot))
            return f
        if f is None or self._frame_key != key:
            f = self.frame_at(self.mode, self.playback.t)
            self._frame, self._frame_key = f, key
        return f

    def _box(self):
        """The box of the mesh, every key and both methods' frames halfway between keys (once per sequence and anchor)."""
        key = (self.seq, self.anchor)
        if self._box_of is None or self._box_of[0] != key:  # side by side asks at every new t
            self._box_of = (key, self._solve_box())
        return self._box_of[1]

    def _solve_box(self):
        seq, used = self.seq, self.mesh.used
        times = np.asarray(seq.times)
        middles = (times[:-1] + times[1:]) / 2
        frames = [self.mesh.vertices, *(k.pose for k in seq.keys),
                  *(interp.at(t) for t in middles for interp in (seq.arap, seq.linear))]
        points = np.concatenate([X[used] for X in frames])
        return points.min(axis=0), points.max(axis=0)

    def bounds(self):
        """World box to fit: the start, end and both methods' middle frames, twice as wide side by side.

        Returns
        -------
        lo, hi : (2,) float64 arrays
        """
        lo, hi = self._box()
        if self.display.side_by_side:
            hi = hi + self._twin_offset(lo, hi)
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
        key = (self.playback.t, other, self.anchor, id(self.interpolator_for(other)))
        if self._twin_cache is None or self._twin_cache[0] != key:
            lo, hi = self._box()
            self._twin_cache = (key, Twin(self.frame_at(other, self.playback.t), self._twin_offset(lo, hi),
                                          (self.mode_label(), METHOD_LABELS[other]), (lo, hi)))
        return self._twin_cache[1]

    def ghost_frames(self):
        """The onion skin's neighbouring frames: before t, then after, nearest first.

        :attr:`Display.ghosts` on each side, :attr:`Display.ghost_spacing`
        frames apart, on the timeline's frames (from the frame nearest t), in
        the current mode; those outside the timeline are left out. Every frame
        within their reach of t is kept, so that stepping on by one frame
        solves one new frame (the farthest ghost ahead).

        Returns
        -------
        list of ((n, 2) float64 array, float)
            Positions and opacity (1 nearest, fading with distance).
        """
        d, pb = self.display, self.playback
        last = max(pb.frames - 1, 1)
        reach = d.ghosts * d.ghost_spacing
        context = (last, self.mode, self.anchor, id(self.interpolator))
        # every frame within reach of t is kept, not only those shown: stepping on by one frame then
        # needs one new solve (the farthest ghost ahead), whatever the spacing
        cache = {key: X for key, X in self._ghosts.items()
                 if key[1:] == context and abs(key[0] - pb.frame_index) <= reach}
        out = []
        for sign in (-1, 1):
            for k in range(1, d.ghosts + 1):
                index = pb.frame_index + sign * k * d.ghost_spacing
                if not 0 <= index <= last:
                    continue
                key = (index, *context)
                X = cache.get(key)
                if X is None:
                    X = cache[key] = self.interpolator.at(self.seq.time_of(index / last))
                out.append((X, 1.0 - 0.6 * (k - 1) / max(d.ghosts, 1)))
        self._ghosts = cache
        return out

    def frame_at(self, mode, t):
        """A frame of ``mode`` at the timeline's ``t`` (0..1) without changing the state."""
        interp, time = self.interpolator_for(mode), self.seq.time_of(t)
        X = interp.at(time)
        return Frame(float(t), mode, X, interp.distortion(X, time))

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

    # ------------------------------------------------------------------ export

    def export_job(self, out, fmt, method, fps, size, onion):
        """An export of the state's mesh, pose, anchor, frame count and color.

        Parameters
        ----------
        out : str or os.PathLike
        fmt : str
            One of :data:`app.export.FORMATS`.
        method : {"linear", "arap", "both"}
            ``"both"`` exports linear and ARAP side by side.
        fps : float
        size : (int, int)
        onion : bool

        Returns
        -------
        app.export.ExportJob
        """
        scene = None if self.seq_is_two_pose() else self.seq.loaded_scene(self.mesh_path)
        texture = self.texture() if self.display.color == "texture" else None
        return ExportJob(mesh=self.mesh, Q=self.Q, out=Path(out), format=fmt, scene=scene, texture=texture,
                         method="arap" if method == "both" else method, anchor=self.anchor,
                         frames=self.playback.frames, fps=float(fps), size=(int(size[0]), int(size[1])),
                         color=self.display.export_color(), onion=bool(onion), side_by_side=method == "both",
                         scale=self.color_scale())

    def start_export(self, job, exporter=export_animation, cancelled_type=ExportCancelled):
        """Run an export in a worker thread.

        Parameters
        ----------
        job : app.export.ExportJob
        exporter : callable
            ``exporter(job, progress=None, cancelled=None)``; tests pass a fake.
        cancelled_type : type
            The exception ``exporter`` raises when cancelled.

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
            f"{self.time_text()} (frame {self.playback.frame_index}/{self.playback.frames - 1})",
            f"anchor {self.anchor_label()}",
            (f"playing {self.playback.loop_mode} {self.playback.speed:g}x" if self.playback.playing
             else "paused"),
        ]
        if self.posing is not None:
            parts[1] = f"POSE MODE ({len(self.posing.handles)} handles, "\
                f"{len(self.posing.inverted_triangles())} inverted)"
        if frame_ms is not None:
            parts.append(f"{frame_ms:.1f} ms/frame")
        return " | ".join(parts)

    def time_text(self):
        """str : ``"t = 0.500"`` for two poses, ``"t = 1.250 s"`` on a scene's clock."""
        return f"t = {self.time:.3f}" + ("" if self.seq_is_two_pose() else " s")

    def warning_line(self):
        """str : warnings of the files loaded and the last notice, or ''."""
        items = list(self.warnings)
        if self.status_message:
            items.append(self.status_message)
        return "; ".join(items)



"""The app's animation: a sequence of keys on one mesh, both methods, and its edits.

A :class:`Sequence` holds the keys (time, pose, easing, and the file each
pose came from), the interpolation mode and the two
:class:`core.KeyframeInterpolator` s (linear and ARAP) built on one
factorization. Each edit (a key's time or easing, a key added or deleted,
the interpolation) returns a new sequence that shares that factorization
(``with_keys``), so edits cost O(K m). A mesh and one pose opened as
before make the two-key sequence [mesh at 0, pose at 1] with linear
easing, whose frames are the two-pose interpolators' (to 1e-12). No GUI
toolkit here.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..core import KeyframeInterpolator, ShapeInterpError
from ..core.easing import parse_easing
from ..core.scene import INTERPOLATIONS, LoadedScene, Scene, SceneKey

__all__ = ["AppKey", "Sequence", "SequenceEditError"]


class SequenceEditError(ShapeInterpError):
    """An edit of the keys that the sequence refuses (the message says why)."""


@dataclass(frozen=True)
class AppKey:
    """One key of the app's sequence.

    Attributes
    ----------
    time : float
        Seconds.
    pose : (n, 2) float64 array
    easing : core.easing.Easing
        Shapes the segment that starts at this key.
    source : str or None
        The pose file it was read from; None for the mesh itself
        (``is_rest``) or a pose made in the app.
    is_rest : bool
        The pose is the mesh's own vertices (a scene's ``"pose": null``).
    mirror : str
        How ``source`` was read.
    handles : tuple
        The Pose mode handles the key was posed with (vertices, or tuples of
        them for rigid regions); Pose mode on this key starts with them.
    identity : object
        Which key this is, kept through its edits (moved, re-eased, re-posed:
        ``dataclasses.replace``) and new for a new key or a copy; the key
        strip's selection follows keys by it across edits, undo and redo.
        Not compared.
    """

    time: float
    pose: np.ndarray
    easing: object
    source: str | None = None
    is_rest: bool = False
    mirror: str = "auto"
    handles: tuple = ()
    identity: object = field(default_factory=object, compare=False, repr=False)


class Sequence:
    """Keys of one mesh with their linear and ARAP sequence interpolators.

    Parameters
    ----------
    mesh : core.Mesh
    keys : sequence of AppKey
        At least two, at increasing times.
    interpolation : {"piecewise", "smooth"}
    anchor : int, "centroid", tuple of int or None
    fps : float
        Frames per second of the scene (its timeline).
    path : str or None
        The scene file it was read from or saved to.
    base : Sequence, optional
        A sequence of the same mesh whose factorization is reused.
    solver : str
        The ARAP factorization without a ``base`` (:data:`core.solvers.SOLVERS`): a document built beside the
        window takes :data:`app.loading_task.WORKER_SOLVER`.

    Raises
    ------
    ShapeInterpError
        Keys the core refuses (times not increasing, a bad pose).
    """

    def __init__(self, mesh, keys, interpolation="piecewise", anchor=None, fps=30.0, path=None, base=None,
                 solver="auto"):
        self.mesh, self.keys = mesh, tuple(keys)
        self.interpolation, self.fps, self.path = interpolation, float(fps), path
        core_keys = [(k.time, k.pose, k.easing) for k in self.keys]
        if base is None:
            self.linear = KeyframeInterpolator(mesh, None, core_keys, method="linear", interpolation=interpolation)
            self.arap = KeyframeInterpolator(mesh, None, core_keys, method="arap", interpolation=interpolation,
                                             anchor=anchor, solver=solver)  # the validated mesh, not checked again
        else:
            self.linear = base.linear.with_keys(core_keys, interpolation=interpolation)
            self.arap = base.arap.with_keys(core_keys, interpolation=interpolation)

    # ------------------------------------------------------------------ making one

    @classmethod
    def two_pose(cls, mesh, Q, pose_path, anchor=None, mirror="auto", solver="auto"):
        """The sequence [mesh at 0 s, pose at 1 s], linear easing (a mesh and a pose opened as before)."""
        linear = parse_easing("linear")
        keys = (AppKey(0.0, mesh.vertices, linear, None, True), AppKey(1.0, np.asarray(Q), linear,
                                                                        str(pose_path), False, mirror))
        return cls(mesh, keys, anchor=anchor, solver=solver)

    @classmethod
    def from_scene(cls, loaded, anchor=None, solver="auto"):
        """The sequence of a loaded scene file (:class:`core.LoadedScene`)."""
        scene = loaded.scene
        keys = [AppKey(k.time, pose, k.easing, None if k.pose is None else str(k.pose), k.pose is None, k.mirror,
                       k.handles) for k, pose in zip(scene.keys, loaded.poses)]
        return cls(loaded.mesh, keys, scene.interpolation, scene.anchor if anchor is None else anchor, scene.fps,
                   None if scene.path is None else str(scene.path), solver=solver)

    # ------------------------------------------------------------------ time

    @property
    def times(self):
        """tuple of float : the key times in seconds."""
        return tuple(k.time for k in self.keys)

    @property
    def start(self):
        """float : the first key's time."""
        return self.keys[0].time

    @property
    def end(self):
        """float : the last key's time."""
        return self.keys[-1].time

    @property
    def duration(self):
        """float : from the first key to the last, in seconds."""
        return self.end - self.start

    def time_of(self, u):
        """Scene time at the timeline's fraction ``u`` in [0, 1]."""
        return self.start + float(u) * self.duration

    def fraction_of(self, time):
        """The timeline's fraction (0..1) at a scene time, clipped."""
        return float(np.clip((float(time) - self.start) / self.duration, 0.0, 1.0))

    def frame_count(self):
        """int : frames of the scene at its fps from the first key to the last (``duration * fps + 1``)."""
        return int(round(self.duration * self.fps)) + 1

    def key_at(self, time, tol=1e-9):
        """int or None : the key at ``time`` (within ``tol`` seconds)."""
        for k, t in enumerate(self.times):
            if abs(t - time) <= tol:
                return k
        return None

    def neighbour_key(self, time, direction):
        """Index of the next key after ``time`` (direction +1) or before it (-1), or None."""
        times = np.asarray(self.times)
        k = np.flatnonzero(times > time + 1e-9) if direction > 0 else np.flatnonzero(times < time - 1e-9)
        if not len(k):
            return None
        return int(k[0] if direction > 0 else k[-1])

    # ------------------------------------------------------------------ edits (each returns a new sequence)

    def _with(self, keys, interpolation=None):
        return Sequence(self.mesh, keys, interpolation or self.interpolation, fps=self.fps, path=self.path,
                        base=self)

    def with_key_time(self, k, time):
        """Key ``k`` moved to ``time``: strictly between its neighbours."""
        time = float(time)
        if not np.isfinite(time):
            raise SequenceEditError(f"key {k}: time must be a finite number of seconds, got {time!r}")
        lo = self.keys[k - 1].time if k > 0 else -np.inf
        hi = self.keys[k + 1].time if k + 1 < len(self.keys) else np.inf
        if not lo < time < hi:
            bounds = ", ".join(f"{b:g} s" for b in (lo, hi) if np.isfinite(b))
            raise SequenceEditError(f"key {k}: time must stay between its neighbours ({bounds}), got {time:g} s")
        keys = list(self.keys)
        keys[k] = replace(keys[k], time=time)
        return self._with(keys)

    def with_easing(self, k, easing):
        """Key ``k`` with another easing (a name of core.easing.EASINGS or [x1, y1, x2, y2])."""
        try:
            parsed = parse_easing(easing)
        except ShapeInterpError as exc:
            raise SequenceEditError(f"key {k}: {exc}") from None
        keys = list(self.keys)
        keys[k] = replace(keys[k], easing=parsed)
        return self._with(keys)

    def with_key(self, time, pose, source=None, mirror="auto", handles=()):
        """A new key at ``time`` (not at an existing key's time).

        Inside a segment it takes that segment's easing (as Blender's inserted
        key keeps the curve's interpolation), so both halves are shaped as the
        segment was (a key added inside a hold segment holds too); before the
        first key or after the last, linear easing.
        """
        time = float(time)
        at = self.key_at(time)
        if at is not None:
            raise SequenceEditError(f"key {at} is already at {time:g} s: move or delete it first")
        inside = self.start < time < self.end
        easing = self.keys[self.neighbour_key(time, -1)].easing if inside else parse_easing("linear")
        key = AppKey(time, np.array(pose, dtype=np.float64), easing, source, False, mirror, tuple(handles))
        keys = sorted([*self.keys, key], key=lambda k: k.time)
        return self._with(keys)

    def with_pose(self, k, pose, source=None, mirror="auto", handles=()):
        """Key ``k`` with another pose (read from ``source``, or posed with ``handles``)."""
        keys = list(self.keys)
        keys[k] = replace(keys[k], pose=np.array(pose, dtype=np.float64), source=source, is_rest=False, mirror=mirror,
                          handles=tuple(handles))
        return self._with(keys)

    def without_key(self, k):
        """Key ``k`` deleted; a sequence keeps at least two keys."""
        if len(self.keys) <= 2:
            raise SequenceEditError("a sequence needs at least two keys: add one before deleting this one")
        return self._with([key for i, key in enumerate(self.keys) if i != k])

    def move_range(self, ks):
        """The shifts (seconds) keys ``ks`` may move by together: (lo, hi), each key kept strictly between the
        nearest keys not moved (a key keeps its place in the order: moving clamps, never reorders)."""
        ks, times = set(int(k) for k in ks), self.times
        lo, hi = -np.inf, np.inf
        for k in ks:
            before = [times[j] for j in range(k) if j not in ks]
            after = [times[j] for j in range(k + 1, len(times)) if j not in ks]
            if before:
                lo = max(lo, before[-1] - times[k])
            if after:
                hi = min(hi, after[0] - times[k])
        return lo, hi

    def with_keys_moved(self, ks, delta):
        """Keys ``ks`` all moved by ``delta`` seconds, each staying strictly between the keys not moved."""
        delta = float(delta)
        if not np.isfinite(delta):
            raise SequenceEditError(f"keys must move by a finite number of seconds, got {delta!r}")
        lo, hi = self.move_range(ks)
        if not lo < delta < hi:
            raise SequenceEditError(f"keys {', '.join(str(k + 1) for k in sorted(ks))}: a shift of {delta:g} s would "
                                    "pass a neighbouring key (keys keep their order)")
        moved = set(int(k) for k in ks)
        keys = [replace(key, time=key.time + delta) if k in moved else key for k, key in enumerate(self.keys)]
        return self._with(keys)

    def with_keys_copied(self, ks, delta):
        """Copies of keys ``ks`` (pose, easing, handles, source) added ``delta`` seconds later (earlier if < 0),
        none at an existing key's time."""
        delta = float(delta)
        copies = [replace(self.keys[k], time=self.keys[k].time + delta, identity=object()) for k in sorted(set(ks))]
        for key in copies:
            if not np.isfinite(key.time):
                raise SequenceEditError(f"a copy's time must be a finite number of seconds, got {key.time!r}")
            at = self.key_at(key.time)
            if at is not None:
                raise SequenceEditError(f"key {at + 1} is already at {key.time:g} s: drop the copy elsewhere")
        return self._with(sorted([*self.keys, *copies], key=lambda k: k.time))

    def without_keys(self, ks):
        """Keys ``ks`` deleted; a sequence keeps at least two keys."""
        ks = set(int(k) for k in ks)
        if len(self.keys) - len(ks) < 2:
            raise SequenceEditError("a sequence needs at least two keys: "
                                    f"deleting {len(ks)} of {len(self.keys)} would leave {len(self.keys) - len(ks)}")
        return self._with([key for i, key in enumerate(self.keys) if i not in ks])

    def with_easings(self, ks, easing):
        """Keys ``ks`` with another easing (a name of core.easing.EASINGS or [x1, y1, x2, y2])."""
        try:
            parsed = parse_easing(easing)
        except ShapeInterpError as exc:
            raise SequenceEditError(f"easing: {exc}") from None
        ks = set(int(k) for k in ks)
        return self._with([replace(key, easing=parsed) if k in ks else key for k, key in enumerate(self.keys)])

    def with_interpolation(self, interpolation):
        """The same keys, interpolated ``"piecewise"`` or ``"smooth"``."""
        if interpolation not in INTERPOLATIONS:
            raise SequenceEditError(f"interpolation must be one of {', '.join(INTERPOLATIONS)}, "
                                    f"got {interpolation!r}")
        return self._with(self.keys, interpolation)

    # ------------------------------------------------------------------ saving

    def scene(self, mesh_path, path, pose_paths=None):
        """The :class:`core.Scene` of this sequence, to be written to ``path``.

        Parameters
        ----------
        mesh_path : str or os.PathLike
        path : str or os.PathLike
            Where the scene file goes.
        pose_paths : dict of int to path, optional
            Files written for keys made in the app (no ``source``).

        Returns
        -------
        core.Scene
        """
        pose_paths = pose_paths or {}
        keys = []
        for k, key in enumerate(self.keys):
            pose = None if key.is_rest else Path(pose_paths.get(k, key.source))
            keys.append(SceneKey(key.time, pose, key.easing, key.mirror if key.source else "never",
                                 handles=key.handles))
        image = None if not self.mesh.image else Path(self.mesh.image).resolve()  # the texture, named as well
        return Scene(Path(mesh_path).resolve(), tuple(keys), self.fps, "arap", self.interpolation,
                     self.arap.anchor, image=image, path=Path(path))

    def loaded_scene(self, mesh_path):
        """A :class:`core.LoadedScene` of this sequence (for exports), poses as they are now."""
        scene = self.scene(mesh_path, Path(mesh_path).with_suffix(".json"),
                           {k: f"<key {k}>" for k, key in enumerate(self.keys) if key.source is None})
        return LoadedScene(scene, self.mesh, tuple(k.pose for k in self.keys), tuple(None for _ in self.keys))

    def forget_sources(self, inside):
        """This sequence with the keys whose pose file lies in folder ``inside`` made in the app (no file):
        a save writes theirs anew (a recovered autosave's poses, whose folder goes away)."""
        inside = Path(inside).resolve()
        keys = [replace(key, source=None) if key.source is not None and inside in Path(key.source).resolve().parents
                else key for key in self.keys]
        return self._with(keys)

"""Pose mode's state: handles on a shape, dragged, and the mesh following as rigidly as possible.

Plain state, no Dear PyGui: the view (``app/gui/``) turns clicks and drags
into calls here and draws :attr:`PoseEditor.pose`, the handles' pins and
:meth:`PoseEditor.inverted_triangles`.

- Handles are added at the vertex nearest a click (:func:`app.picking.nearest_vertex`)
  or as a region from a box of vertices (held rigid, see :mod:`core.deform`),
  and removed; changing the handle set re-factors the system once
  (:meth:`core.deform.ARAPDeformer.with_handles`) and leaves the pose as it is.
- A drag moves one handle's target; each step is solved warm-started from
  the pose of the step before, with a fixed iteration budget
  (:func:`drag_budget`: about ``DRAG_WORK`` triangle-iterations, what
  fits in half a frame), and releasing the handle lets the pose settle (up
  to ``SETTLE_ITERATIONS`` more iterations); :meth:`PoseEditor.refine`
  lets an idle frame continue a paused drag.
- Every handle addition, removal and whole drag is one undo step: the
  handles, their targets and the pose go back as they were, bit for bit.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from ..core import Mesh, ShapeInterpError, write_obj, write_pose
from ..core.deform import ARAPDeformer, handle_members
from ..core.distortion import Distortion, rigidity_distortion
from ..core.ideal import RestTriangles
from ..core.mesh import as_vertices, is_integer
from .atomic import atomic_file
from .history import History
from .limits import PICK_RADIUS_PX
from .loading import collected_warnings
from .picking import nearest_vertex
from .raster import fill_engine

__all__ = ["PoseEditor", "PoseSnapshot", "PoseChange", "drag_budget", "DRAG_WORK", "MAX_DRAG_ITERATIONS",
           "SETTLE_ITERATIONS", "SETTLE_TOL"]

#: Triangles times iterations of one drag step, by who rasterises the redraw
#: (``app.raster.fill_engine``): what fits in a 16 ms frame beside the redraw
#: on a 2-core machine. ``benchmarks/bench_app_frame.py --engine numba numpy``
#: measures a whole drag frame at 10k triangles: about 7 ms of redraw with
#: the compiled fill and 11 ms with numpy's, and 0.55-0.9 ms an iteration
#: (quiet to busy machine), so 7 and 5 iterations; a pin held still goes on
#: converging, a step a frame.
DRAG_WORK = {"numba": 70_000, "numpy": 50_000}
#: Most iterations of a drag step, however small the mesh.
MAX_DRAG_ITERATIONS = 64
#: Iterations at the most, and the tolerance, of the settling solve when a handle is released.
SETTLE_ITERATIONS = 200
SETTLE_TOL = 1e-7
#: Deformers (factorizations) kept for recent handle sets, so undo and redo do not re-factor.
CACHED_HANDLE_SETS = 4


def drag_budget(triangles: int, engine: str | None = None) -> int:
    """Iterations of a drag step on a mesh of ``triangles`` triangles: ``DRAG_WORK[engine] / triangles``, 1 to 64.

    ``engine`` is the canvas fill's (default: ``app.raster.fill_engine()``).
    """
    work = DRAG_WORK[fill_engine() if engine is None else engine]
    return int(np.clip(work // max(int(triangles), 1), 1, MAX_DRAG_ITERATIONS))


@dataclass(frozen=True, eq=False)
class PoseChange:
    """A command of :class:`app.history.History`: one handle added or removed, or one whole drag.

    Attributes
    ----------
    editor : PoseEditor
    before, after : PoseSnapshot
    label : str
    """

    editor: "PoseEditor"
    before: "PoseSnapshot"
    after: "PoseSnapshot"
    label: str

    def do(self) -> None:
        self.editor.restore(self.after)

    def undo(self) -> None:
        self.editor.restore(self.before)


@dataclass(frozen=True, eq=False)
class PoseSnapshot:
    """One undoable state: the handles, their targets and the pose.

    Attributes
    ----------
    handles : tuple of (int or tuple of int)
    targets : (h, 2) float64 array
    pose : (n, 2) float64 array
    """

    handles: tuple
    targets: np.ndarray = field(repr=False)
    pose: np.ndarray = field(repr=False)


class PoseEditor:
    """Handles on a mesh, dragged to pose it (ARAP); undo and redo.

    Parameters
    ----------
    mesh : core.Mesh
        Its vertices are the rest shape the energy is measured against.
    start : (n, 2) array_like, optional
        The pose to edit from (the current frame of the animation); default
        the rest pose.
    handles : sequence of int or of sequences of int, optional
        Handles to start with (e.g. those kept with a key); their targets
        are where ``start`` has them, so the pose does not move.
    weights : {"uniform", "area"}
        As in :class:`core.deform.ARAPDeformer`.
    drag_iterations : int, optional
        Iterations per drag step; default :func:`drag_budget` of the mesh.
    history_limit : int
        Undo steps kept.

    Attributes
    ----------
    message : str
        Why the last refused action was refused, or ''.
    notes : tuple of str
        The solver's warnings for the current handles (e.g. a component
        with one handle only moves, unrotated), or ().
    """

    def __init__(self, mesh: Mesh, start=None, handles=(), weights="uniform", drag_iterations=None,
                 history_limit=100):
        self.mesh = mesh
        self.weights = weights
        self.drag_iterations = drag_budget(mesh.n_faces) if drag_iterations is None else int(drag_iterations)
        X = mesh.vertices.copy() if start is None else as_vertices(start, "start", n=mesh.n_vertices)
        self._state = PoseSnapshot((), np.zeros((0, 2)), X)
        self.revision = 0  # increases whenever the snapshot changes (the frame cache's key)
        self._deformers: dict[tuple, tuple[ARAPDeformer, tuple]] = {}
        self.history_limit = int(history_limit)
        self.history = History(history_limit)
        self.message, self.notes = "", ()
        self._drag: tuple[int, PoseSnapshot] | None = None  # (handle index, snapshot before the drag) while dragging
        self._converged = True  # the last solve settled
        self._measured: tuple[PoseSnapshot, Distortion] | None = None  # (snapshot, its distortion)
        self._rest: RestTriangles | None = None  # the rest triangles' part of the maps, when first measured
        if len(handles):
            handles = tuple(int(h) if is_integer(h) else tuple(int(v) for v in h) for h in handles)
            self._deformer(handles)  # refused handles raise the solver's error here
            self._set_handles(handles, record=False)

    # -- what the view reads ------------------------------------------------------------------------------

    @property
    def pose(self) -> np.ndarray:
        """(n, 2) float64 array : the current pose (a copy: the caller's to keep, set as a key or save)."""
        return self._state.pose.copy()

    @property
    def snapshot(self) -> PoseSnapshot:
        """The current handles, targets and pose: one object per change (compare it by identity; its arrays
        are not to be modified)."""
        return self._state

    @property
    def handles(self) -> tuple:
        """tuple of (int or tuple of int) : the handles, regions as tuples."""
        return self._state.handles

    @property
    def targets(self) -> np.ndarray:
        """(h, 2) float64 array : each handle's target (where its pin is drawn), a copy."""
        return self._state.targets.copy()

    @property
    def dragging(self) -> int | None:
        """int or None : the handle being dragged."""
        return None if self._drag is None else self._drag[0]

    @property
    def can_undo(self) -> bool:
        return self.history.can_undo

    @property
    def can_redo(self) -> bool:
        return self.history.can_redo

    def inverted_triangles(self) -> np.ndarray:
        """(k,) int64 array : triangles turned over (or flat) in the current pose, against the rest pose.

        They would become inverted triangles of a key made from this pose.
        """
        return np.flatnonzero(self.distortion().inverted)  # det J <= 0

    def distortion(self) -> Distortion:
        """Per-triangle distortion of the current pose against the rest pose, for the live colouring.

        The deviation is measured from each triangle's nearest rotation
        (``|J - R| / |R|``, the root of its ARAP energy), so turning is no
        distortion; the conformal measure and the determinant are those of
        the map J from the rest triangle.
        """
        if self._measured is None or self._measured[0] is not self._state:  # once per pose
            if self._rest is None:  # the rest triangles' part of the maps, once
                self._rest = RestTriangles(self.mesh.vertices, self.mesh.faces)
            self._measured = (self._state, rigidity_distortion(self._rest.maps_to(self._state.pose)))
        return self._measured[1]

    def handle_vertices(self) -> np.ndarray:
        """(k,) int64 array : every vertex in a handle."""
        verts = [v for h in self.handles for v in handle_members(h)]
        return np.array(verts, np.int64)

    def handle_at(self, screen_xy, world_to_screen, radius_px=PICK_RADIUS_PX) -> int | None:
        """The handle whose pin (its target) is nearest a point, within ``radius_px``, or None.

        Parameters
        ----------
        screen_xy : (2,) array_like
            Canvas pixels.
        world_to_screen : callable
            Maps (k, 2) world positions to (k, 2) canvas pixels.
        radius_px : float
        """
        if not self.handles:
            return None
        return nearest_vertex(world_to_screen(self._state.targets), screen_xy, radius_px)

    # -- handles ------------------------------------------------------------------------------------------

    def add_handle(self, screen_xy, world_to_screen, radius_px=PICK_RADIUS_PX) -> int | None:
        """Pin the vertex nearest a click (within ``radius_px``, not already in a handle).

        Returns
        -------
        int or None
            The new handle's index, or None (nothing near, or refused: see :attr:`message`).
        """
        free = self.mesh.used.copy()
        free[self.handle_vertices()] = False
        k = nearest_vertex(world_to_screen(self._state.pose), screen_xy, radius_px, free)
        if k is None:
            return None
        return self.add_vertex_handle(k)

    def add_vertex_handle(self, vertex: int) -> int | None:
        """Pin one vertex where it is in the current pose; one undo step.

        Returns
        -------
        int or None
            The new handle's index, or None if the solver refuses it (see :attr:`message`).
        """
        return self._add(int(vertex))

    def add_region(self, vertices) -> int | None:
        """Hold a set of vertices rigid, as one handle where they are now; one undo step.

        Vertices already in a handle are left out.

        Returns
        -------
        int or None
            The new handle's index, or None (no vertex left, or refused: see :attr:`message`).
        """
        taken = set(self.handle_vertices().tolist())
        region = tuple(int(v) for v in vertices if int(v) not in taken)
        if not region:
            self.message = "no free vertex in the selection"
            return None
        return self._add(region if len(region) > 1 else region[0])

    def add_region_in_box(self, corner_a, corner_b, world_to_screen) -> int | None:
        """A region handle of the vertices inside a screen box (a shift-drag on empty canvas).

        Parameters
        ----------
        corner_a, corner_b : (2,) array_like
            Opposite corners of the box, canvas pixels.
        world_to_screen : callable
        """
        S = world_to_screen(self._state.pose)
        lo, hi = np.minimum(corner_a, corner_b), np.maximum(corner_a, corner_b)
        inside = np.all((S >= lo) & (S <= hi), axis=1) & self.mesh.used
        return self.add_region(np.flatnonzero(inside))

    def remove_handle(self, k: int) -> bool:
        """Remove handle k; the pose stays as it is; one undo step."""
        if not 0 <= k < len(self.handles):
            self.message = f"no handle {k}: there are {len(self.handles)}"
            return False
        handles = self.handles[:k] + self.handles[k + 1:]
        return self._set_handles(handles, targets=np.delete(self._state.targets, k, axis=0))

    def _add(self, handle):
        if self._set_handles(self.handles + (handle,)):
            return len(self.handles) - 1
        return None

    def _set_handles(self, handles, targets=None, record=True):
        """Switch to a handle set (factoring it unless cached); targets default to where the pose has them."""
        self.end_drag(settle=False)  # a drag in progress becomes its own undo step first
        try:
            deformer, notes = self._deformer(handles)
        except ShapeInterpError as exc:
            self.message = str(exc)
            return False
        if targets is None:
            targets = np.zeros((0, 2)) if deformer is None else deformer.handle_points(self._state.pose)
        before = self._state
        self._set_state(PoseSnapshot(handles, targets, before.pose))
        if record:
            added = len(handles) > len(before.handles)
            self.history.push(PoseChange(self, before, self._state, "add handle" if added else "remove handle"),
                              done=True)
        self.message, self.notes = "", notes
        return True

    def _deformer(self, handles):
        if not handles:
            return None, ()
        cached = self._deformers.pop(handles, None)
        if cached is None:
            with collected_warnings("app") as notes:
                if self._deformers:  # from the last one used: a pin more or less is an update, not a factoring
                    deformer = next(reversed(self._deformers.values()))[0].with_handles(handles, update=True)
                else:
                    deformer = ARAPDeformer(self.mesh, None, handles, self.weights)
            cached = deformer, tuple(notes)
        self._deformers[handles] = cached  # most recent last
        while len(self._deformers) > CACHED_HANDLE_SETS:
            del self._deformers[next(iter(self._deformers))]
        return cached

    def rebase(self, start, handles=None) -> None:
        """Edit from another pose (the frame at another time): the handles (``handles``, default the current
        ones) pinned where ``start`` has them; the undo steps so far are forgotten (they were of another pose).

        Raises
        ------
        core.ShapeInterpError
            Handles the solver refuses (nothing changes then).
        """
        handles = self.handles if handles is None else tuple(
            int(h) if is_integer(h) else tuple(int(v) for v in h) for h in handles)
        X = as_vertices(start, "start", n=self.mesh.n_vertices)
        deformer, notes = self._deformer(handles)  # raises before anything changes
        self._drag = None  # a drag in progress ends, unrecorded: its pose was of another time
        targets = np.zeros((0, 2)) if deformer is None else deformer.handle_points(X)
        self._set_state(PoseSnapshot(handles, targets, X))
        self.history = History(self.history_limit)
        self.message, self.notes, self._converged = "", notes, True

    def forget_history(self) -> None:
        """Forget the undo steps so far (the pose was set as a key: the document's undo takes it back)."""
        self.end_drag(settle=False)
        self.history = History(self.history_limit)

    # -- dragging -----------------------------------------------------------------------------------------

    def begin_drag(self, k: int) -> bool:
        """Start dragging handle k (the whole drag becomes one undo step)."""
        if not 0 <= k < len(self.handles):
            self.message = f"no handle {k}: there are {len(self.handles)}"
            return False
        self._drag = (k, self._state)
        return True

    def drag_to(self, world_xy) -> np.ndarray:
        """Move the dragged handle's target; returns the live pose (warm-started, ``drag_iterations``).

        Parameters
        ----------
        world_xy : (2,) array_like
            The new target, in world (mesh) coordinates.

        Returns
        -------
        (n, 2) float64 array
            The pose (a copy).
        """
        if self._drag is None:
            raise RuntimeError("drag_to without begin_drag")
        return self._solve(world_xy, self.drag_iterations, 0.0)

    def refine(self, iterations: int | None = None) -> bool:
        """More iterations of the paused drag, targets unchanged (for an idle frame).

        Parameters
        ----------
        iterations : int, optional
            Default ``drag_iterations``.

        Returns
        -------
        bool
            True once the pose has settled (to ``SETTLE_TOL``); False also when not dragging.
        """
        if self._drag is None or self._state is self._drag[1]:
            return False
        k = self._drag[0]
        self._solve(self._state.targets[k], iterations or self.drag_iterations, SETTLE_TOL)
        return self._converged

    def end_drag(self, settle: bool = True) -> None:
        """Release the dragged handle: the pose settles (unless ``settle`` is False) and the drag is recorded."""
        if self._drag is None:
            return
        k, before = self._drag
        if self._state is before:  # not moved: nothing to settle or undo
            self._drag = None
            return
        if settle:
            self._solve(self._state.targets[k], SETTLE_ITERATIONS, SETTLE_TOL)
        self._drag = None
        self.history.push(PoseChange(self, before, self._state, "drag handle"), done=True)

    def move_handle(self, k: int, world_xy, settle: bool = True) -> bool:
        """Move handle k to a target in one step (a drag of one move); one undo step."""
        if not self.begin_drag(k):
            return False
        self.drag_to(world_xy)
        self.end_drag(settle)
        return True

    def _solve(self, world_xy, iterations, tol):
        k = self._drag[0]
        targets = self._state.targets.copy()
        targets[k] = np.asarray(world_xy, dtype=np.float64)
        deformer, _ = self._deformer(self.handles)
        try:
            result = deformer.solve(targets, x0=self._state.pose, iterations=iterations, tol=tol)
        except ShapeInterpError as exc:  # a non-finite target
            self.message = str(exc)
            return self.pose
        self._set_state(PoseSnapshot(self.handles, targets, result.X))
        self._converged = result.converged
        return self.pose

    # -- undo, redo ---------------------------------------------------------------------------------------

    def undo(self) -> bool:
        """Go back one step (a handle added or removed, a drag; a drag in progress ends first)."""
        self.end_drag(settle=False)
        return self.history.undo() is not None

    def redo(self) -> bool:
        """Redo an undone step."""
        self.end_drag(settle=False)
        return self.history.redo() is not None

    def restore(self, snapshot: PoseSnapshot) -> None:
        """Make ``snapshot`` the current state (what undo and redo of a :class:`PoseChange` do)."""
        _, self.notes = self._deformer(snapshot.handles)
        self._set_state(snapshot)

    def _set_state(self, snapshot):
        self._state = snapshot
        self.revision += 1

    # -- output -------------------------------------------------------------------------------------------

    def save(self, path: str | os.PathLike[str], comments=("posed in shapeinterp",)) -> None:
        """Write the current pose, atomically: an OBJ (``.obj``, with the mesh's faces) or a keyframe file.

        Raises
        ------
        app.atomic.WriteError, app.atomic.OutputError
            The file cannot be written; an existing file is then left as it was.
        """
        with atomic_file(path) as tmp:
            if os.fspath(path).lower().endswith(".obj"):
                write_obj(tmp, self._state.pose, self.mesh.faces, comments)
            else:
                write_pose(tmp, self._state.pose, comments)

"""Pose mode's gestures: dragging a pin, and selecting a rigid region with a box or a lasso.

Each controller is one gesture, from the press that starts it to the
release that ends it. It acts through the public methods of the state's
:class:`app.posing.PoseEditor` (``state.posing``) and tells the state with
``state.pose_changed()``; if Pose mode ends or the editor is replaced in
the middle of a gesture, the rest of the gesture does nothing.
"""

from __future__ import annotations

import numpy as np

from ..limits import DRAG_START_PX
from ..picking import points_in_polygon
from .transform import CanvasTransform

__all__ = ["PinDrag", "RegionSelect", "REGION_SHAPES", "LASSO_STEP_PX"]

#: A region is the vertices inside the box spanned by the drag (Shift), or inside the path it traces (Ctrl).
REGION_SHAPES = ("box", "lasso")
#: A lasso's path keeps a pointer position once it is this many pixels from the last one kept.
LASSO_STEP_PX = 2.0


class PinDrag:
    """A pin pressed and dragged: its handle's target follows the pointer, offset as it was grabbed.

    The drag starts once the pointer is more than ``drag_start`` pixels from
    the press (a click on a pin moves nothing); from then on the target moves
    by the pointer's whole motion since the press, in world units. Each new
    position is one warm-started drag step (``PoseEditor.drag_to``); while
    the pointer rests, every :meth:`tick` refines the pose until it has
    settled; the release settles it and makes the whole drag one undo step
    (with auto-key on, one document command keying the pose at t).

    Parameters
    ----------
    state : app.state.AppState
        In Pose mode.
    transform : CanvasTransform
    handle : int
        The handle whose pin was pressed.
    xy : (2,) array_like
        The press, canvas pixels.
    canvas : (width, height), optional
        The canvas's size in pixels: the pin is kept on it (dragged past an edge, it follows along the edge).
    drag_start : float
        Pixels.
    """

    def __init__(self, state, transform: CanvasTransform, handle: int, xy, drag_start: float = DRAG_START_PX,
                 canvas=None):
        self.state, self.transform, self.handle = state, transform, int(handle)
        self.canvas = None if canvas is None else tuple(canvas)  # the pin stays within (width, height) pixels
        self.editor = state.posing
        self.drag_start = float(drag_start)
        self.start = np.asarray(xy, dtype=np.float64)
        grabbed = transform.screen_to_world(self.start)
        self.offset = self.editor.targets[self.handle] - grabbed  # target minus pointer, world units
        self.started = False
        self._last = None
        self._moved = False
        self._settled = True
        self.editor.begin_drag(self.handle)
        state.pose_changed()  # the pin shows as dragged

    @property
    def following(self) -> bool:
        """bool : the pin follows the pointer (past ``drag_start``; see ``CanvasGestures.following``)."""
        return self.started

    @property
    def live(self) -> bool:
        """bool : Pose mode still edits with the editor this drag began in, and the drag goes on."""
        return self.state.posing is self.editor and self.editor.dragging == self.handle

    def move(self, xy) -> None:
        """The pointer moved to canvas pixel ``xy`` (button still down)."""
        xy = np.asarray(xy, dtype=np.float64)
        if not self.live:
            return
        if not self.started:
            if np.hypot(*(xy - self.start)) <= self.drag_start:
                return
            self.started = True
        target = self.transform.screen_to_world(xy) + self.offset
        if self.canvas is not None:  # a pin dragged past the canvas's edge stays on it, reachable
            pin = self.transform.world_to_screen(target)
            inside = np.clip(pin, 0.0, np.maximum(np.asarray(self.canvas, dtype=np.float64) - 1.0, 0.0))
            if not np.array_equal(pin, inside):
                target = self.transform.screen_to_world(inside)
        if self._last is not None and np.array_equal(target, self._last):
            return
        self.editor.drag_to(target)
        self._last, self._moved, self._settled = target, True, False
        self.state.pose_changed()

    def tick(self) -> None:
        """Once a frame: if the pointer did not move since the last tick, refine the pose (until settled)."""
        if self._moved:
            self._moved = False
            return
        if self._settled or not self.live:
            return
        self._settled = self.editor.refine()
        self.state.pose_changed()

    def release(self, xy) -> None:
        """The button went up at ``xy``: the last step, then the pose settles (one undo step for the drag)."""
        self.move(xy)
        if self.state.posing is self.editor:
            self.editor.end_drag()
            self.state.pose_dragged()  # with auto-key on, the pose becomes the key at t


class RegionSelect:
    """A Shift-drag box or a Ctrl-drag lasso on empty canvas: its vertices become one rigid region handle.

    Parameters
    ----------
    state : app.state.AppState
        In Pose mode.
    transform : CanvasTransform
    xy : (2,) array_like
        The press, canvas pixels.
    shape : {"box", "lasso"}
        The box spanned by the press and the pointer, or the closed path the pointer traces.
    """

    def __init__(self, state, transform: CanvasTransform, xy, shape: str = "box"):
        self.state, self.transform, self.shape = state, transform, shape
        self.editor = state.posing
        self.path = [np.asarray(xy, dtype=np.float64)]
        self.pointer = self.path[0]

    #: A selection is judged on the frames' own positions throughout (see ``CanvasGestures.following``).
    following = False

    def move(self, xy) -> None:
        """The pointer moved to canvas pixel ``xy``."""
        self.pointer = np.asarray(xy, dtype=np.float64)
        if self.shape == "lasso" and np.hypot(*(self.pointer - self.path[-1])) >= LASSO_STEP_PX:
            self.path.append(self.pointer)

    def tick(self) -> None:
        """Nothing happens between events."""

    def outline(self) -> np.ndarray:
        """(k, 2) float64 array : the selection's corners in canvas pixels, as drawn (a box: four)."""
        if self.shape == "box":
            (x0, y0), (x1, y1) = self.path[0], self.pointer
            return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
        same = np.array_equal(self.pointer, self.path[-1])
        return np.array(self.path if same else [*self.path, self.pointer])

    def selected(self) -> np.ndarray:
        """(k,) int64 array : the used vertices of the current pose inside the selection."""
        S = self.transform.world_to_screen(self.editor.pose)
        if self.shape == "box":
            lo, hi = np.minimum(self.path[0], self.pointer), np.maximum(self.path[0], self.pointer)
            inside = np.all((S >= lo) & (S <= hi), axis=1)
        else:
            inside = points_in_polygon(S, self.outline())
        return np.flatnonzero(inside & self.editor.mesh.used)

    def release(self, xy) -> None:
        """The button went up at ``xy``: the selection becomes a region handle (a notice if it holds no free vertex)."""
        self.move(xy)
        if self.state.posing is not self.editor:
            return
        if self.shape == "box":  # the editor's own box test, as before
            self.editor.add_region_in_box(self.path[0], self.pointer, self.transform.world_to_screen)
        else:
            self.editor.add_region(self.selected())
        self.state.pose_changed()

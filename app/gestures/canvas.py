"""The canvas's gestures: which one a press starts, and the events of the gesture under way.

:class:`CanvasGestures` takes the canvas's plain events (a press, the
pointer moving, a release, a wheel step, one tick a frame; positions in
canvas pixels) and hands them to one controller at a time:

- a left press on a pin in Pose mode drags it (:class:`~app.gestures.pose.PinDrag`);
- a Shift-left press (Ctrl: a lasso) off the pins in Pose mode selects a rigid region
  (:class:`~app.gestures.pose.RegionSelect`);
- any other press is a :class:`ClickOrPan`: released within ``drag_start``
  pixels it is a click (left: pin the nearest vertex, as the ARAP anchor or,
  in Pose mode, as a new handle; right on a pin in Pose mode: remove its
  handle), and moved farther it pans the canvas;
- the wheel zooms about the pointer (:class:`~app.gestures.panzoom.PanZoom`).

No GUI toolkit here: ``app/gui/`` turns Dear PyGui's input into these calls.
"""

from __future__ import annotations

from typing import Union

import numpy as np

from ..limits import DRAG_START_PX, PICK_RADIUS_PX
from .events import LEFT, NO_MODIFIERS, RIGHT, Modifiers
from .panzoom import PanZoom
from .pose import PinDrag, RegionSelect

__all__ = ["CanvasGestures", "ClickOrPan", "Gesture"]


class ClickOrPan:
    """A press off every pin: a click if released where it was pressed, a pan once dragged.

    Parameters
    ----------
    state : app.state.AppState
    view : PanZoom
    button : str
        :data:`~app.gestures.events.LEFT`, ``RIGHT`` or ``MIDDLE``.
    xy : (2,) array_like
        The press, canvas pixels.
    pick_radius, drag_start : float
        Pixels.
    """

    def __init__(self, state, view: PanZoom, button: str, xy, pick_radius: float = PICK_RADIUS_PX,
                 drag_start: float = DRAG_START_PX):
        self.state, self.view, self.button = state, view, button
        self.pick_radius, self.drag_start = float(pick_radius), float(drag_start)
        self.start = self.last = np.asarray(xy, dtype=np.float64)
        self.panning = False

    @property
    def following(self) -> bool:
        """bool : the canvas pans with the pointer (see :attr:`CanvasGestures.following`)."""
        return self.panning

    def move(self, xy) -> None:
        """The pointer moved: past ``drag_start`` from the press the canvas follows it."""
        xy = np.asarray(xy, dtype=np.float64)
        if not self.panning:
            if np.hypot(*(xy - self.start)) <= self.drag_start:
                return
            self.panning = True
        self.view.pan(*(xy - self.last))
        self.last = xy

    def tick(self) -> None:
        """Nothing happens between events."""

    def release(self, xy) -> None:
        """The button went up: a pan ends; a click acts."""
        self.move(xy)
        if not self.panning:
            self.click(self.start)

    def click(self, xy) -> None:
        """A click at ``xy``: left pins the nearest vertex (the anchor, or a handle in Pose mode); right on a pin
        in Pose mode removes its handle."""
        state, w2s = self.state, self.view.transform.world_to_screen
        editor = state.posing
        if self.button == LEFT:
            if editor is None:
                state.pick_anchor(xy, w2s, self.pick_radius)
            else:
                editor.add_handle(xy, w2s, self.pick_radius)
                state.pose_changed()
        elif self.button == RIGHT and editor is not None:
            k = editor.handle_at(xy, w2s, self.pick_radius)
            if k is not None:
                editor.remove_handle(k)
                state.pose_changed()


#: A gesture under way: what :meth:`CanvasGestures.press` starts.
Gesture = Union[PinDrag, RegionSelect, "ClickOrPan"]


class CanvasGestures:
    """Routes the canvas's events to the gesture under way.

    Parameters
    ----------
    state : app.state.AppState
    view : PanZoom
        The canvas's view transform (what pans and zooms).
    pick_radius : float
        How near (pixels) a click must be to a vertex, or a press to a pin.
    drag_start : float
        How far (pixels) the pointer moves before a press becomes a drag.

    Attributes
    ----------
    active : PinDrag, RegionSelect, ClickOrPan or None
        The gesture under way (one at a time: presses of other buttons meanwhile are ignored).
    """

    def __init__(self, state, view: PanZoom, pick_radius: float = PICK_RADIUS_PX, drag_start: float = DRAG_START_PX):
        self.state, self.view = state, view
        self.pick_radius, self.drag_start = float(pick_radius), float(drag_start)
        self.active: Gesture | None = None
        self._button: str | None = None

    @property
    def button(self) -> str | None:
        """str or None : the button of the gesture under way."""
        return self._button if self.active is not None else None

    @property
    def following(self) -> bool:
        """bool : a drag is under way, past its start: its motion may be read where the pointer is now
        (``app.gui.pointer``). Until then a press is judged on the positions of the frames that saw its events,
        so that a click stays a click however the pointer moves on after its release."""
        return self.active is not None and self.active.following

    def press(self, xy, button: str, modifiers: Modifiers = NO_MODIFIERS) -> None:
        """A button went down at canvas pixel ``xy``: start the gesture it begins."""
        if self.active is not None:
            return
        xy = np.asarray(xy, dtype=np.float64)
        self.state.sync_pose()  # the pins grabbed are those of the frame at t
        self.state.focus_canvas()  # Delete acts on the handles again
        editor, transform = self.state.posing, self.view.transform
        gesture: Gesture | None = None
        if button == LEFT and editor is not None:
            k = editor.handle_at(xy, transform.world_to_screen, self.pick_radius)
            if k is not None:
                gesture = PinDrag(self.state, transform, k, xy, self.drag_start, (self.view.width, self.view.height))
            elif modifiers.shift or modifiers.ctrl:
                gesture = RegionSelect(self.state, transform, xy, "box" if modifiers.shift else "lasso")
        if gesture is None:
            gesture = ClickOrPan(self.state, self.view, button, xy, self.pick_radius, self.drag_start)
        self.active, self._button = gesture, button

    def move(self, xy) -> None:
        """The pointer moved to canvas pixel ``xy``."""
        if self.active is not None:
            self.active.move(np.asarray(xy, dtype=np.float64))

    def release(self, xy, button: str) -> None:
        """A button went up at ``xy``: the gesture it started ends."""
        if self.active is None or button != self._button:
            return
        gesture, self.active = self.active, None
        gesture.release(np.asarray(xy, dtype=np.float64))

    def wheel(self, xy, delta: float) -> None:
        """A wheel step of ``delta`` with the pointer at ``xy``: zoom about it."""
        self.view.wheel(xy, delta)

    def tick(self) -> None:
        """Once a frame, after the frame's events (a resting pin refines the pose)."""
        if self.active is not None:
            self.active.tick()

    def selection(self) -> tuple[str, np.ndarray] | None:
        """The region being selected, for drawing: (shape, (k, 2) canvas pixels), or None."""
        gesture = self.active
        if isinstance(gesture, RegionSelect) and gesture.editor is self.state.posing:
            return gesture.shape, gesture.outline()
        return None

    def cancel(self) -> None:
        """Drop the gesture under way without its release (Pose mode left meanwhile, a new mesh)."""
        self.active = None

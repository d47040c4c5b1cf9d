"""Pan and zoom of the canvas: the wheel, a drag, fitting the mesh, and the state's fit requests.

:class:`PanZoom` owns nothing but changes the :class:`~app.gestures.transform.CanvasTransform`
it is given (the canvas draws with the same object) and raises
:attr:`PanZoom.changed`, which the view consumes to send the new matrix.
"""

from __future__ import annotations

import numpy as np

from ..limits import ZOOM_STEP
from .transform import CanvasTransform, focus_box

__all__ = ["PanZoom"]


class PanZoom:
    """The view transform of a canvas of ``width`` x ``height`` pixels, changed by gestures.

    Parameters
    ----------
    transform : CanvasTransform
        Changed in place.
    width, height : float
        Canvas size in pixels (:meth:`resize` changes it).
    zoom_step : float
        Zoom factor of one wheel step.

    Attributes
    ----------
    changed : bool
        The transform changed since :meth:`consume` was last called.
    """

    def __init__(self, transform: CanvasTransform, width: float, height: float, zoom_step: float = ZOOM_STEP):
        self.transform = transform
        self.width, self.height = float(width), float(height)
        self.zoom_step = float(zoom_step)
        self.changed = False
        self._side_by_side = False

    def consume(self) -> bool:
        """True once after each change (the view then sends the transform)."""
        changed, self.changed = self.changed, False
        return changed

    def resize(self, width: float, height: float) -> None:
        """A new canvas size (refit afterwards)."""
        self.width, self.height = float(width), float(height)

    def wheel(self, xy, delta: float) -> None:
        """Zoom by ``zoom_step ** delta`` about canvas pixel ``xy`` (the world point under it stays)."""
        if delta:
            self.transform.zoom_at(np.asarray(xy, dtype=np.float64), self.zoom_step ** float(delta))
            self.changed = True

    def pan(self, dx: float, dy: float) -> None:
        """Move the picture by (dx, dy) pixels."""
        if dx or dy:
            self.transform.pan(dx, dy)
            self.changed = True

    def fit(self, lo, hi) -> None:
        """Fit the world box ``[lo, hi]`` to the canvas."""
        self.transform.fit(lo, hi, self.width, self.height)
        self.changed = True

    def follow(self, state) -> bool:
        """Do what the state asks of the view: fit the mesh (F, loading), zoom to the focused triangle (I),
        refit when side by side is switched. True if the transform changed.

        Parameters
        ----------
        state : app.state.AppState
        """
        fitted = False
        if state.fit_requested:
            state.fit_requested = False
            self.fit(*state.bounds())
            fitted = True
        if state.focus_requested and state.focus_face is not None:
            state.focus_requested = False
            self.fit(*focus_box(state.frame().X, state.mesh.faces, state.focus_face, state.bounds()))
            fitted = True
        if state.display.side_by_side != self._side_by_side:  # twice as wide, or back: refit
            self._side_by_side = state.display.side_by_side
            self.fit(*state.bounds())
            fitted = True
        return fitted

"""The canvas's view transform: world (the mesh's units, y up) to canvas pixels (y down).

Plain numpy, no GUI toolkit: the gesture controllers (:mod:`app.gestures`)
and the canvas (``app/gui/canvas.py``) share one :class:`CanvasTransform`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["CanvasTransform", "focus_box"]


@dataclass
class CanvasTransform:
    """World (y up) to canvas pixels (y down): ``screen = (x s + ox, -y s + oy)``.

    Attributes
    ----------
    scale : float
        Pixels per world unit.
    offset : (2,) float64 array
        Screen position of the world origin.
    """

    scale: float = 1.0
    offset: np.ndarray | None = None

    def __post_init__(self):
        self.offset = np.zeros(2) if self.offset is None else np.asarray(self.offset, dtype=np.float64)

    def fit(self, lo, hi, width, height, margin=0.06):
        """Fit the world box ``[lo, hi]`` centred in a ``width`` x ``height`` canvas.

        Parameters
        ----------
        lo, hi : (2,) array_like
            World bounding box.
        width, height : float
            Canvas size in pixels.
        margin : float
            Fraction of the canvas left free on each side.
        """
        lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
        size = np.maximum(hi - lo, 1e-12)
        usable = np.maximum(np.array([width, height], dtype=np.float64) * (1 - 2 * margin), 1.0)
        self.scale = float(np.min(usable / size))
        centre = (lo + hi) / 2
        self.offset = np.array([width / 2 - centre[0] * self.scale, height / 2 + centre[1] * self.scale])

    def world_to_screen(self, W):
        """Map (n, 2) world points to canvas pixels."""
        W = np.asarray(W, dtype=np.float64)
        return np.stack([W[..., 0] * self.scale + self.offset[0], -W[..., 1] * self.scale + self.offset[1]], -1)

    def screen_to_world(self, S):
        """Map (n, 2) canvas pixels to world points."""
        S = np.asarray(S, dtype=np.float64)
        return np.stack([(S[..., 0] - self.offset[0]) / self.scale, (self.offset[1] - S[..., 1]) / self.scale], -1)

    def zoom_at(self, screen_xy, factor):
        """Zoom by ``factor`` keeping the world point under ``screen_xy`` fixed."""
        before = self.screen_to_world(screen_xy)
        self.scale = float(np.clip(self.scale * factor, 1e-9, 1e12))
        self.offset = self.offset + np.asarray(screen_xy, dtype=np.float64) - self.world_to_screen(before)

    def pan(self, dx, dy):
        """Move the picture by (dx, dy) pixels."""
        self.offset = self.offset + np.array([dx, dy], dtype=np.float64)

    def as_dict(self):
        """dict : JSON-friendly ``{"scale": s, "offset": [ox, oy]}``."""
        return {"scale": self.scale, "offset": [float(v) for v in self.offset]}


def focus_box(X, F, face, bounds, share=0.12):
    """World box to zoom to one triangle: centred on it, ``share`` of the mesh's size wide.

    Parameters
    ----------
    X : (n, 2) float array
    F : (m, 3) int array
    face : int
    bounds : (lo, hi) pair of (2,) arrays
        The mesh's box (:meth:`app.state.AppState.bounds`).
    share : float

    Returns
    -------
    lo, hi : (2,) float64 arrays
    """
    corners = np.asarray(X, dtype=np.float64)[np.asarray(F)[face]]
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    half = max(share * float(np.max(np.asarray(bounds[1]) - np.asarray(bounds[0]))), float(np.max(hi - lo))) / 2
    centre = (lo + hi) / 2
    return centre - half, centre + half

"""Pure-numpy helpers of the GUI: canvas transform, colors, outlines, layout.

Nothing here imports Dear PyGui, so it is all unit-tested without a
display. Screen coordinates are canvas pixels with y down; world
coordinates are the mesh's, with y up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...core.geometry import boundary_edges

__all__ = [
    "CanvasTransform",
    "Layout",
    "boundary_loops",
    "splat",
    "packed",
    "denoised",
    "focus_box",
]

#: Lines below the canvas: the key strip, the timeline, the status line and two of warnings.
BOTTOM_LINES = 5
#: Smallest height of a plot, in lines.
MIN_PLOT_LINES = 6
#: Number of color levels; a triangle's fill is only resent when its level changes.
LEVELS = 64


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
    offset: np.ndarray = None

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


@dataclass(frozen=True)
class Layout:
    """Sizes of the window's parts, derived from the viewport size.

    Attributes
    ----------
    canvas_w, canvas_h : int
        Mesh canvas.
    scale_w : int
        Color scale beside the canvas.
    side_w : int
        Control and plot panel on the right.
    plot_h : int
        Height of each of the two plots.
    """

    canvas_w: int
    canvas_h: int
    scale_w: int
    side_w: int
    plot_h: int

    @classmethod
    def from_viewport(cls, width, height, line_h, controls_h=None):
        """Split a viewport of ``width`` x ``height`` pixels.

        The canvas takes what the side panel, the legend and the bottom
        lines (timeline, status, two lines of warnings) leave; the two plots
        share the side panel's height below its controls, each at least
        :data:`MIN_PLOT_LINES` lines tall (the panel scrolls if they do not fit).

        Parameters
        ----------
        width, height : int
            Client size of the viewport.
        line_h : int
            Height of one line of widgets (font size plus padding).
        controls_h : int, optional
            Measured height of the controls above the plots (default: an estimate).

        Returns
        -------
        Layout
        """
        side_w = int(np.clip(0.3 * width, 16 * line_h, 0.45 * width))
        scale_w = int(5.5 * line_h)
        menu_and_bottom = int((BOTTOM_LINES + 1.5) * line_h)  # menu bar, bottom lines, paddings
        canvas_w = max(width - side_w - scale_w - 2 * line_h, 4 * line_h)
        canvas_h = max(height - menu_and_bottom, 4 * line_h)
        controls = 12 * line_h if controls_h is None else int(controls_h) + 2 * line_h  # + the y-axis row, spacing
        plot_h = max((canvas_h - controls) // 2, MIN_PLOT_LINES * line_h)
        return cls(int(canvas_w), int(canvas_h), int(scale_w), int(side_w), int(plot_h))


def boundary_loops(F):
    """Boundary edges of a triangle mesh chained into vertex loops.

    Parameters
    ----------
    F : (m, 3) int array

    Returns
    -------
    list of (k,) int64 arrays
        Each loop's vertices; the first vertex is repeated at the end of a
        closed loop.
    """
    neighbours = {}
    for a, b in boundary_edges(F).tolist():
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    loops, seen = [], set()
    for start in sorted(neighbours):
        if start in seen:
            continue
        loop, previous, current = [start], None, start
        seen.add(start)
        while True:
            options = [v for v in neighbours[current] if v != previous and (v not in seen or v == start)]
            if not options:
                break
            previous, current = current, options[0]
            loop.append(current)
            if current == start:
                break
            seen.add(current)
        loops.append(np.array(loop, dtype=np.int64))
    return loops


def splat(image, points, colors, radius):
    """Paint a (2 radius + 1)-pixel square of color at each point (later points on top).

    Parameters
    ----------
    image : (h, w) uint32 array
        Packed RGBA pixels, modified in place.
    points : (k, 2) float array
        Pixel positions (x right, y down).
    colors : (k,) uint32 array
        Packed RGBA color of each point.
    radius : int

    Returns
    -------
    (h, w) uint32 array
        ``image``.
    """
    h, w = image.shape
    flat = image.reshape(-1)
    p = np.rint(np.asarray(points, dtype=np.float64)).astype(np.int64)
    for dy in range(-radius, radius + 1):
        y = p[:, 1] + dy
        y_ok = (y >= 0) & (y < h)
        for dx in range(-radius, radius + 1):
            x = p[:, 0] + dx
            ok = y_ok & (x >= 0) & (x < w)
            flat[y[ok] * w + x[ok]] = colors[ok]
    return image


def packed(rgba):
    """(k, 4) uint8 RGBA rows packed into (k,) uint32 (memory order R, G, B, A)."""
    return np.ascontiguousarray(rgba, dtype=np.uint8).view(np.uint32).reshape(-1)


def denoised(values, ideal, floor):
    """Values within ``floor`` of ``ideal`` replaced by ``ideal`` (round-off shown as none).

    Parameters
    ----------
    values : (k,) array_like
    ideal : float
        The measure's undistorted value (0 or 1).
    floor : float
        The noise floor (:data:`app.limits.NOISE_FLOOR`).

    Returns
    -------
    (k,) float64 array
        A new array.

    Examples
    --------
    >>> denoised([8e-11, 0.5], 0.0, 1e-9).tolist()
    [0.0, 0.5]
    """
    v = np.array(values, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        v[np.abs(v - ideal) < floor] = ideal
    return v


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

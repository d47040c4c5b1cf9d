"""Pure-numpy helpers of the GUI: canvas transform, colors, outlines, layout.

Nothing here imports Dear PyGui, so it is all unit-tested without a
display. Screen coordinates are canvas pixels with y down; world
coordinates are the mesh's, with y up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...core import MEASURE_INFO
from ...core.geometry import boundary_edges

__all__ = [
    "CanvasTransform",
    "Layout",
    "VIRIDIS",
    "INVERTED_RGBA",
    "PLAIN_FILL",
    "color_lut",
    "color_range",
    "color_indices",
    "boundary_loops",
]

#: Key colors of matplotlib's viridis (public domain), low to high.
VIRIDIS = (
    (68, 1, 84), (72, 35, 116), (64, 67, 135), (52, 94, 141), (41, 120, 142),
    (32, 144, 140), (34, 167, 132), (68, 190, 112), (121, 209, 81), (189, 222, 38), (253, 231, 36),
)
#: Fill of inverted triangles (det J <= 0): a red no viridis shade resembles.
INVERTED_RGBA = (230, 30, 60, 255)
#: Fill in plain color (gingerbread).
PLAIN_FILL = (205, 150, 90, 255)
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
    def from_viewport(cls, width, height, line_h):
        """Split a viewport of ``width`` x ``height`` pixels.

        Parameters
        ----------
        width, height : int
            Client size of the viewport.
        line_h : int
            Height of one line of widgets (font size plus padding).

        Returns
        -------
        Layout
        """
        side_w = int(np.clip(0.3 * width, 16 * line_h, 0.45 * width))
        scale_w = 4 * line_h
        menu_and_bottom = 5 * line_h  # menu bar, timeline, status and warning lines, paddings
        canvas_w = max(width - side_w - scale_w - 2 * line_h, 4 * line_h)
        canvas_h = max(height - menu_and_bottom, 4 * line_h)
        controls = 11 * line_h
        plot_h = max((canvas_h - controls) // 2, 5 * line_h)
        return cls(int(canvas_w), int(canvas_h), int(scale_w), int(side_w), int(plot_h))


def color_lut(levels=LEVELS):
    """A (levels + 1, 4) uint8 table: viridis levels, then the inverted color.

    Parameters
    ----------
    levels : int

    Returns
    -------
    (levels + 1, 4) uint8 array
    """
    keys = np.array(VIRIDIS, dtype=np.float64)
    x = np.linspace(0.0, 1.0, len(keys))
    u = np.linspace(0.0, 1.0, levels)
    rgb = np.stack([np.interp(u, x, keys[:, k]) for k in range(3)], axis=1).round()
    lut = np.full((levels + 1, 4), 255, dtype=np.uint8)
    lut[:levels, :3] = rgb
    lut[levels] = INVERTED_RGBA
    return lut


def color_range(measure, summaries=None):
    """The fixed (low, high) of the color scale of a measure.

    Both methods share one range (so their colors compare), taken from
    the largest value over t of either method's distortion summary.

    Parameters
    ----------
    measure : str
        One of core.MEASURES.
    summaries : dict of str to core.DistortionSummary, optional

    Returns
    -------
    (float, float)
    """
    scale = MEASURE_INFO[measure].scale
    if scale == "log-diverging":
        return 0.0, 2.0
    low = MEASURE_INFO[measure].ideal
    default = 3.0 if scale == "log" else 1.0
    if not summaries:
        return low, default
    peaks = np.concatenate([np.asarray(s.max[measure], dtype=np.float64) for s in summaries.values()])
    peaks = peaks[np.isfinite(peaks)]
    high = float(peaks.max()) if len(peaks) else default
    if scale == "log":
        high = min(high, 10.0)
    return low, max(high, low + 1e-3)


def color_indices(values, inverted, low, high, levels=LEVELS):
    """Color level of each triangle: 0..levels-1, or ``levels`` if inverted.

    Parameters
    ----------
    values : (m,) float array
    inverted : (m,) bool array
    low, high : float
        Values at the two ends of the scale (clipped beyond).
    levels : int

    Returns
    -------
    (m,) int64 array
    """
    with np.errstate(invalid="ignore"):
        u = (np.asarray(values, dtype=np.float64) - low) / max(high - low, 1e-300)
    u = np.nan_to_num(u, nan=1.0, posinf=1.0, neginf=0.0)
    idx = np.clip((u * levels).astype(np.int64), 0, levels - 1)
    idx[np.asarray(inverted, dtype=bool)] = levels
    return idx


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

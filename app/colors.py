"""The one colour scale of the app and the exports, and the colours they share.

A distortion measure is shown on a :class:`ColorScale`: the measure's
values go through the transform its :attr:`core.Measure.scale` names
(``linear`` from 0, ``log`` from 1, ``log-diverging`` centred on 1 so that
shrinking and growing get opposite hues), then through one colour table.
The canvas, its legend, the plots' ranges, the exported frames and their
legend all come from here, so the same triangle has the same colour in the
app and in a GIF. Inverted triangles (det J <= 0) have their own colour,
shown as a swatch in every legend. No GUI toolkit here.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import overload

import numpy as np

from ..core import MEASURE_INFO, MEASURES, Distortion

__all__ = [
    "COLORS",
    "PALETTES",
    "INVERTED_RGB",
    "PLAIN_RGB",
    "EDGE_RGB",
    "START_RGB",
    "END_RGB",
    "GHOST_RGB",
    "ColorScale",
    "color_table",
    "color_values",
    "measure_extent",
    "frame_extents",
    "COLOR_PERCENTILE",
]

#: What a fill can show: one plain colour, or one of the distortion measures.
COLORS = ("plain", *MEASURES)
#: Key colours of the two palettes, low to high: matplotlib's viridis
#: (public domain) for measures that start at their ideal value, and
#: ColorBrewer's BrBG for area ratio (brown shrinks, teal grows, white is 1).
PALETTES = {
    "sequential": ((68, 1, 84), (72, 35, 116), (64, 67, 135), (52, 94, 141), (41, 120, 142), (32, 144, 140),
                   (34, 167, 132), (68, 190, 112), (121, 209, 81), (189, 222, 38), (253, 231, 36)),
    "diverging": ((84, 48, 5), (140, 81, 10), (191, 129, 45), (223, 194, 125), (246, 232, 195), (245, 245, 245),
                  (199, 234, 229), (128, 205, 193), (53, 151, 143), (1, 102, 94), (0, 60, 48)),
}
#: Inverted triangles: a red that neither palette contains.
INVERTED_RGB = (230, 30, 60)
#: Fill in plain colour (gingerbread).
PLAIN_RGB = (205, 150, 90)
#: Wireframe edges.
EDGE_RGB = (60, 50, 40)
#: Onion skin: outlines of the start and end poses.
START_RGB = (40, 110, 230)
END_RGB = (230, 120, 20)
#: Onion skin: ghosts of the neighbouring frames.
GHOST_RGB = (120, 120, 130)
#: Share of the triangles below the top of a scale: the few above it take
#: the end colour (and the end label reads ">="), so that one outlier does
#: not wash out every other triangle.
COLOR_PERCENTILE = 99.0
_MIN_EXTENT = 1e-6


def _kind(color: str) -> str | None:
    """The scale of a colour mode: None for plain, else the measure's ``scale``."""
    if color == "plain":
        return None
    if color not in MEASURE_INFO:
        raise ValueError(f"color must be one of {', '.join(COLORS)}, got {color!r}")
    return MEASURE_INFO[color].scale


def color_table(color: str, n: int = 256) -> np.ndarray:
    """The colour table of a colour mode, plus the inverted colour.

    Parameters
    ----------
    color : str
        One of :data:`COLORS`.
    n : int
        Levels of the scale.

    Returns
    -------
    (n + 1, 4) uint8 array
        RGBA: the ``n`` levels low to high, then :data:`INVERTED_RGB`
        (plain: every level is :data:`PLAIN_RGB`).
    """
    table = np.full((int(n) + 1, 4), 255, dtype=np.uint8)
    kind = _kind(color)
    if kind is None:
        table[:n, :3] = PLAIN_RGB
    else:
        keys = np.array(PALETTES["diverging" if kind == "log-diverging" else "sequential"], dtype=np.float64)
        x, u = np.linspace(0.0, 1.0, len(keys)), np.linspace(0.0, 1.0, int(n))
        table[:n, :3] = np.stack([np.interp(u, x, keys[:, k]) for k in range(3)], axis=1).round()
    table[n, :3] = INVERTED_RGB
    return table


def color_values(color: str, distortion: Distortion) -> np.ndarray | None:
    """The measure's values on its scale's axis (before the extent divides them).

    Parameters
    ----------
    color : str
        One of :data:`COLORS`.
    distortion : core.Distortion

    Returns
    -------
    (m,) float64 array or None
        None for plain; ``linear``: the values; ``log``: their log;
        ``log-diverging``: log2 of the area ratio, NaN where inverted.
    """
    kind = _kind(color)
    if kind is None:
        return None
    values = distortion.measure(color)
    if kind == "linear":
        return values
    with np.errstate(divide="ignore", invalid="ignore"):
        if kind == "log":
            return np.log(values)
        return np.where(distortion.inverted, np.nan, np.log2(np.abs(values)))


def measure_extent(color: str, distortion: Distortion, percentile: float = 100.0) -> float:
    """The extent a colour needs to show one frame: the top of ``|color_values|``.

    Parameters
    ----------
    color : str
        One of :data:`COLORS`.
    distortion : core.Distortion
    percentile : float
        100 gives the largest value; less ignores a few outliers.

    Returns
    -------
    float
        0 for plain or no finite value.
    """
    values = color_values(color, distortion)
    if values is None:
        return 0.0
    values = np.abs(values[np.isfinite(values)])
    return float(np.percentile(values, percentile)) if len(values) else 0.0


def frame_extents(color: str, distortion: Distortion, percentile: float = COLOR_PERCENTILE) -> tuple[float, float]:
    """:func:`measure_extent` of one frame at ``percentile`` and at 100, from one pass over the values.

    Returns
    -------
    (float, float)
        The extent and the peak (0, 0 for plain or no finite value).
    """
    values = color_values(color, distortion)
    if values is None:
        return 0.0, 0.0
    values = np.abs(values[np.isfinite(values)])
    if not len(values):
        return 0.0, 0.0
    return float(np.percentile(values, percentile)), float(values.max())


@dataclass(frozen=True)
class ColorScale:
    """Maps a frame's per-triangle measure to colours, fixed over an animation.

    Parameters
    ----------
    color : str
        One of :data:`COLORS`.
    extent : float
        Top of the scale on its axis (:func:`measure_extent` over every
        frame shown, at :data:`COLOR_PERCENTILE`).
    clipped : bool
        Some values lie beyond ``extent`` (the end labels read ``>=`` / ``<=``).
    """

    color: str
    extent: float = 0.0
    clipped: bool = False

    def __post_init__(self) -> None:
        _kind(self.color)  # refuses an unknown colour
        object.__setattr__(self, "extent", max(float(self.extent), _MIN_EXTENT))

    @classmethod
    def fitted(cls, color: str, extents: Iterable[float], peaks: Iterable[float]) -> ColorScale:
        """The scale for frames whose per-frame extents and peaks are known.

        Parameters
        ----------
        color : str
        extents : iterable of float
            :func:`measure_extent` of each frame at :data:`COLOR_PERCENTILE`.
        peaks : iterable of float
            :func:`measure_extent` of each frame at 100.

        Returns
        -------
        ColorScale
        """
        extent = max((float(e) for e in extents), default=0.0)
        peak = max((float(p) for p in peaks), default=0.0)
        return cls(color, extent, clipped=peak > max(extent, _MIN_EXTENT) * (1 + 1e-9))

    @property
    def kind(self) -> str | None:
        """str or None : the measure's scale (``"linear"``, ``"log"``, ``"log-diverging"``), None for plain."""
        return _kind(self.color)

    @property
    def title(self) -> str:
        """str : what the colours show (empty for plain)."""
        return "" if self.color == "plain" else MEASURE_INFO[self.color].title

    def table(self, n: int = 256) -> np.ndarray:
        """(n + 1, 4) uint8 array : :func:`color_table` of this scale's colour."""
        return color_table(self.color, n)

    def normalize(self, distortion: Distortion) -> np.ndarray:
        """Position of each triangle on the scale.

        Parameters
        ----------
        distortion : core.Distortion

        Returns
        -------
        (m,) float64 array in [0, 1]; NaN where the value is undefined.
        """
        values = color_values(self.color, distortion)
        if values is None:
            return np.zeros(len(distortion.inverted))
        if self.kind == "log-diverging":
            return np.clip(0.5 + 0.5 * values / self.extent, 0.0, 1.0)
        return np.clip(np.nan_to_num(values, nan=np.inf) / self.extent, 0.0, 1.0)

    @overload
    def levels(self, distortion: Distortion, n: int = 256) -> np.ndarray: ...

    @overload
    def levels(self, distortion: None, n: int = 256) -> None: ...

    def levels(self, distortion: Distortion | None, n: int = 256) -> np.ndarray | None:
        """Colour level of each triangle: 0..n-1, or ``n`` if inverted.

        Parameters
        ----------
        distortion : core.Distortion or None
            None: a frame without a measure, which has no levels
            (:meth:`colors` fills its triangles plain instead).
        n : int

        Returns
        -------
        (m,) int64 array or None
            Rows of :meth:`table`; None for no distortion.
        """
        if distortion is None:
            return None
        u = np.nan_to_num(self.normalize(distortion), nan=0.5)
        index = np.round(u * (int(n) - 1)).astype(np.int64)
        index[np.asarray(distortion.inverted, dtype=bool)] = int(n)
        return index

    def colors(self, distortion: Distortion | None, n_faces: int, n: int = 256) -> np.ndarray:
        """RGB fill of each triangle.

        Parameters
        ----------
        distortion : core.Distortion or None
            None draws every triangle plain.
        n_faces : int
        n : int
            Levels of the table.

        Returns
        -------
        (m, 3) uint8 array
        """
        if distortion is None:
            return np.tile(np.array(PLAIN_RGB, dtype=np.uint8), (int(n_faces), 1))
        return self.table(n)[self.levels(distortion, n), :3]

    def value_range(self) -> tuple[float, float]:
        """(float, float) : the measure's values at the two ends of the scale (plain: 0, 1)."""
        e, kind = self.extent, self.kind
        if kind == "linear":
            return 0.0, e
        if kind == "log":
            return 1.0, float(np.exp(e))
        if kind == "log-diverging":
            return float(2.0 ** -e), float(2.0 ** e)
        return 0.0, 1.0

    def ticks(self) -> list[tuple[float, str]]:
        """Labels along the colour bar.

        Returns
        -------
        list of (float, str)
            Position in [0, 1] and text.
        """
        e = self.extent
        hi, lo = (">=", "<=") if self.clipped else ("", "")
        kind = self.kind
        if kind == "linear":
            return [(0.0, "0"), (0.5, f"{e / 2:.3g}"), (1.0, f"{hi}{e:.3g}")]
        if kind == "log":
            return [(0.0, "1"), (0.5, f"{np.exp(e / 2):.3g}"), (1.0, f"{hi}{np.exp(e):.3g}")]
        if kind == "log-diverging":
            return [(0.0, f"{lo}{2.0 ** -e:.3g}x"), (0.5, "1x"), (1.0, f"{hi}{2.0 ** e:.3g}x")]
        return []

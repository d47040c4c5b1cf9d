"""Per-triangle distortion of a frame, measured against the ideal maps A(t),
and the one table (:data:`MEASURE_INFO`) that names, labels and scales the
measures for every user interface.
"""

from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Iterable
from typing import Literal, cast

import numpy as np

from .arraytypes import BoolArray, FloatArray, IntArray
from .options import check_choice
from .geometry import singular_values_2x2

__all__ = ["Distortion", "DistortionSummary", "Measure", "MEASURE_INFO", "MEASURES", "SCALES", "measure_info",
           "frame_distortion", "rigidity_distortion"]

#: How a measure's values map onto a colour scale (:attr:`Measure.scale`).
SCALES = ("linear", "log", "log-diverging")


@dataclass(frozen=True)
class Measure:
    """What one per-triangle distortion measure is called and how it is shown.

    Attributes
    ----------
    name : str
        The identifier in code: a :class:`Distortion` field and the key of
        :data:`MEASURE_INFO`.
    label : str
        What menus, hover lines, legends and the CLI's help show.
    symbol : str
        The formula, in plain text.
    scale : {"linear", "log", "log-diverging"}
        How values map onto a colour scale: ``"linear"`` from 0 up,
        ``"log"`` logarithmic from 1 up, ``"log-diverging"`` logarithmic on
        both sides of 1 (values <= 0, inverted triangles, are shown apart).
    ideal : float
        The value of an undistorted triangle (a rigid frame gives it).
    description : str
        One sentence on what the value means, for tooltips.
    """

    name: str
    label: str
    symbol: str
    scale: Literal["linear", "log", "log-diverging"]
    ideal: float
    description: str

    def __post_init__(self) -> None:
        check_choice("scale", self.scale, SCALES)

    @property
    def title(self) -> str:
        """str : label and symbol, e.g. ``"area ratio det J"`` (plot titles)."""
        return f"{self.label} {self.symbol}"


#: The per-triangle measures by name, in display order.
MEASURE_INFO: dict[str, Measure] = {
    m.name: m
    for m in (
        Measure("deviation", "deviation", "|J - A(t)| / |A(t)|", "linear", 0.0,
                "How far the triangle's map is from the ideal map A(t), relative to |A(t)|; 0 is ideal."),
        Measure("conformal", "conformal", "s1 / s2", "log", 1.0,
                "Largest over smallest stretch of the triangle; 1 keeps its angles, inf is collapsed."),
        Measure("area_ratio", "area ratio", "det J", "log-diverging", 1.0,
                "Area relative to the start triangle; 1 keeps the area, 0 or less is collapsed or inverted."),
    )
}

#: Names of the per-triangle measures, in display order.
MEASURES: tuple[str, ...] = tuple(MEASURE_INFO)


def measure_info(name: str) -> Measure:
    """The :class:`Measure` called ``name``.

    Parameters
    ----------
    name : str
        One of :data:`MEASURES`.

    Returns
    -------
    Measure

    Raises
    ------
    OptionError
        An unknown name; the message lists the known ones.
    """
    return MEASURE_INFO[check_choice("measure", name, MEASURES)]


@dataclass(frozen=True)
class Distortion:
    """Per-triangle measures of one frame.

    Attributes
    ----------
    deviation : (m,) float64 array
        ``|J - A(t)|_F / |A(t)|_F``: how far the frame's triangle map J is
        from the ideal map A(t) (what ARAP minimizes); 0 is ideal.
    conformal : (m,) float64 array
        ``sigma1 / sigma2`` of J: 1 for a similarity, inf for a collapsed
        triangle.
    area_ratio : (m,) float64 array
        ``det J``: area relative to the start triangle, negative if inverted.
    inverted : (m,) bool array
        ``det J <= 0``.
    """

    deviation: FloatArray
    conformal: FloatArray
    area_ratio: FloatArray
    inverted: BoolArray

    def measure(self, name: str) -> FloatArray:
        """The per-triangle array called ``name`` (one of :data:`MEASURES`).

        Raises
        ------
        ArrayError
            An unknown name (see :func:`measure_info`).
        """
        return cast(FloatArray, getattr(self, measure_info(name).name))


@dataclass(frozen=True)
class DistortionSummary:
    """Maximum and mean of each measure at sampled times.

    Attributes
    ----------
    t : (k,) float64 array
        Sample times.
    max, mean : dict of str to (k,) float64 array
        Per measure in :data:`MEASURES`, over the triangles at each time
        (the conformal mean skips collapsed triangles).
    inverted : (k,) int64 array
        Number of inverted triangles at each time.
    """

    t: FloatArray
    max: dict[str, FloatArray]
    mean: dict[str, FloatArray]
    inverted: IntArray


def frame_distortion(J: np.ndarray, A: np.ndarray) -> Distortion:
    """Distortion of frame maps J against ideal maps A.

    Parameters
    ----------
    J : (m, 2, 2) float64 array
        Linear maps from the start triangles to the frame's triangles.
    A : (m, 2, 2) float64 array
        Ideal maps A(t) at the frame's time.

    Returns
    -------
    Distortion
    """
    norm_a = np.sqrt(np.einsum("mij,mij->m", A, A))
    diff = J - A
    return _with_deviation(J, np.sqrt(np.einsum("mij,mij->m", diff, diff)) / np.maximum(norm_a, 1e-12))


def _with_deviation(J: FloatArray, deviation: FloatArray) -> Distortion:
    """The :class:`Distortion` of maps J with the given deviation: the other measures are J's own."""
    s1, s2 = singular_values_2x2(J)
    with np.errstate(divide="ignore", invalid="ignore"):
        conformal = np.where(s2 > 1e-12 * np.maximum(s1, 1e-300), s1 / s2, np.inf)
    det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
    return Distortion(deviation, conformal, det, det <= 0)


def rigidity_distortion(J: np.ndarray) -> Distortion:
    """Distortion of maps J against each one's nearest rotation (as the ARAP energy measures it).

    ``frame_distortion(J, R)`` with ``R`` the rotation of the closed-form
    polar decomposition (:func:`core.geometry.polar_2x2`), computed without
    trigonometry: for ``J = [[a, b], [c, d]]`` the rotation's cosine and sine
    are ``(a + d, c - b) / q`` with ``q = hypot(a + d, c - b)`` (the identity
    where ``q = 0``), and ``|J - R| = |R^T J - I|``, so the deviation of an
    exact rotation is 0 to rounding.

    Parameters
    ----------
    J : (m, 2, 2) float64 array

    Returns
    -------
    Distortion
    """
    a, b, c, d = J[:, 0, 0], J[:, 0, 1], J[:, 1, 0], J[:, 1, 1]
    p, r = a + d, c - b
    q = np.hypot(p, r)
    turned = q > 0
    cos = np.divide(p, q, out=np.ones_like(q), where=turned)
    sin = np.divide(r, q, out=np.zeros_like(q), where=turned)
    s11, s12 = cos * a + sin * c - 1.0, cos * b + sin * d  # R^T J - I
    s21, s22 = cos * c - sin * a, cos * d - sin * b - 1.0
    return _with_deviation(J, np.sqrt(s11 * s11 + s12 * s12 + s21 * s21 + s22 * s22) / np.sqrt(2.0))


def summarize(frames: Iterable[tuple[float, Distortion]]) -> DistortionSummary:
    """Collect a :class:`DistortionSummary` from ``(t, Distortion)`` pairs.

    Parameters
    ----------
    frames : iterable of (float, Distortion)

    Returns
    -------
    DistortionSummary
    """
    ts: list[float] = []
    inverted: list[int] = []
    maxima: dict[str, list[float]] = {k: [] for k in MEASURES}
    means: dict[str, list[float]] = {k: [] for k in MEASURES}
    for t, d in frames:
        ts.append(t)
        for name in MEASURES:
            values = d.measure(name)
            finite = values[np.isfinite(values)]
            maxima[name].append(float(values.max()))
            means[name].append(float(finite.mean()) if len(finite) else np.inf)
        inverted.append(int(d.inverted.sum()))
    return DistortionSummary(
        np.array(ts),
        {k: np.array(v) for k, v in maxima.items()},
        {k: np.array(v) for k, v in means.items()},
        np.array(inverted, dtype=np.int64),
    )

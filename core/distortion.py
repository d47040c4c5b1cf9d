"""Per-triangle distortion of a frame, measured against the ideal maps A(t)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import singular_values_2x2

__all__ = ["Distortion", "DistortionSummary", "MEASURES", "frame_distortion"]

#: Names of the per-triangle measures, in display order.
MEASURES = ("deviation", "conformal", "area_ratio")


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

    deviation: np.ndarray
    conformal: np.ndarray
    area_ratio: np.ndarray
    inverted: np.ndarray

    def measure(self, name):
        """The per-triangle array called ``name`` (one of :data:`MEASURES`)."""
        if name not in MEASURES:
            raise KeyError(f"unknown measure {name!r}, expected one of {', '.join(MEASURES)}")
        return getattr(self, name)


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

    t: np.ndarray
    max: dict
    mean: dict
    inverted: np.ndarray


def frame_distortion(J, A):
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
    deviation = np.sqrt(np.einsum("mij,mij->m", diff, diff)) / np.maximum(norm_a, 1e-12)
    s1, s2 = singular_values_2x2(J)
    with np.errstate(divide="ignore", invalid="ignore"):
        conformal = np.where(s2 > 1e-12 * np.maximum(s1, 1e-300), s1 / s2, np.inf)
    det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
    return Distortion(deviation, conformal, det, det <= 0)


def summarize(frames):
    """Collect a :class:`DistortionSummary` from ``(t, Distortion)`` pairs.

    Parameters
    ----------
    frames : iterable of (float, Distortion)

    Returns
    -------
    DistortionSummary
    """
    ts, maxima, means, inverted = [], {k: [] for k in MEASURES}, {k: [] for k in MEASURES}, []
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

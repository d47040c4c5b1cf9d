"""The one interface of every interpolator: two-pose (linear, ARAP) and keyframe sequences.

Callers that draw, export or measure frames need only this much, so they
can take any of :class:`core.interpolate.LinearInterpolator`,
:class:`core.interpolate.ARAPInterpolator` and the sequences that
:class:`core.keyframes.KeyframeInterpolator` makes
(:class:`~core.keyframes.PiecewiseSequence`,
:class:`~core.keyframes.SmoothSequence`). The protocol is checkable at
run time: ``isinstance(x, Interpolator)``.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from .distortion import Distortion, DistortionSummary

__all__ = ["Interpolator"]


@runtime_checkable
class Interpolator(Protocol):
    """What every interpolator has.

    Attributes
    ----------
    method : {"linear", "arap"}
        How frames are made (``core.interpolate.METHODS``).
    max_time : float
        The latest time whose frames stay within ``MAX_COORDINATE`` (a
        two-pose interpolator accepts ``|t| <= max_time``; a sequence, the
        times from its ``min_time`` to ``max_time``); inf when nothing moves.
    """

    method: str
    max_time: float

    def at(self, t: float) -> np.ndarray:
        """(n, 2) float64: the frame at time t (a new array; the input pose itself at t = 0, 1 and key times)."""
        ...

    def frames(self, times: ArrayLike) -> np.ndarray:
        """(k, n, 2) float64: the frames at several times, ``frames(times)[j]`` equal to ``at(times[j])``
        (within rounding; exactly at t = 0, 1 and key times), computed together where that is faster."""
        ...

    def distortion(self, X: ArrayLike, t: float) -> Distortion:
        """Per-triangle distortion of frame X, made at time t, against the ideal maps there."""
        ...

    def distortion_summary(self, samples: int = 101) -> DistortionSummary:
        """Maximum and mean of each distortion measure over the interpolator's times."""
        ...

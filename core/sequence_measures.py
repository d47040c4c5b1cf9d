"""Distortion of a keyframe sequence's frames, and the times of its animation.

A frame of :class:`core.keyframes.KeyframeInterpolator` is measured against
the ideal maps ``R(theta(time)) S(time)`` blended from the keys' values
(:mod:`core.key_values`) with the frame's own weights; a linear sequence
builds those values on first use, for its measures alone.
"""

from __future__ import annotations

import threading
import warnings
from collections.abc import Callable
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .arraytypes import ComplexArray, FloatArray, IntArray
from .distortion import Distortion, DistortionSummary, frame_distortion, summarize
from .errors import MirrorWarning, OptionError
from .geometry import unit_complex
from .ideal import RestTriangles
from .key_values import key_values
from .mesh import Mesh, as_integer, as_vertices
from .sequence_keys import Key
from .times import MAX_SAMPLES, frame_count

__all__ = ["SequenceMeasures"]


class SequenceMeasures:
    """The measuring part of :class:`core.keyframes.KeyframeInterpolator` (a mixin).

    The sequence has ``P``, ``F``, ``keys``, ``turns``, ``stretch``,
    ``start_time``, ``end_time``, ``duration``, ``_rest``, ``_values``
    (None for linear), ``_lazy_lock``, ``_linear_values``, ``mesh``, and the
    methods ``_time``, ``_basis``, ``_maps_parts`` and ``at``.
    """

    # What the sequence provides (annotations only: no class attributes).
    P: FloatArray
    F: IntArray
    mesh: Mesh
    keys: tuple[Key, ...]
    turns: tuple[int, ...]
    stretch: str
    start_time: float
    end_time: float
    duration: float
    _rest: RestTriangles
    _values: FloatArray | None
    _linear_values: FloatArray | None
    _lazy_lock: threading.Lock
    _time: Callable[[float], float]
    _basis: Callable[[float], tuple[int, FloatArray]]
    _maps_parts: Callable[..., tuple[FloatArray, FloatArray, ComplexArray]]
    at: Callable[..., FloatArray]

    def ideal_maps(self, time: float) -> np.ndarray:
        """(m, 2, 2) float64: the ideal maps ``R(theta(time)) S(time)`` at a time."""
        first, w = self._basis(self._time(time))
        m = len(self.F)
        theta, p, rho = self._maps_parts(first, w, self._ensure_values())
        z = unit_complex(theta)
        A = np.empty((m, 2, 2))
        s00, s01, s11 = p + rho.real, rho.imag, p - rho.real
        A[:, 0, 0] = z.real * s00 - z.imag * s01
        A[:, 0, 1] = z.real * s01 - z.imag * s11
        A[:, 1, 0] = z.imag * s00 + z.real * s01
        A[:, 1, 1] = z.imag * s01 + z.real * s11
        return A

    def _ensure_values(self) -> FloatArray:
        """The keys' values; for linear, built on first use (distortion only)."""
        if self._values is not None:
            return self._values
        with self._lazy_lock:
            if self._linear_values is None:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", MirrorWarning)
                    self._linear_values = key_values(self.P, self.F, [key.pose for key in self.keys], self._rest,
                                                     self.mesh.angle_forest, self.turns, self.stretch)
            return self._linear_values

    def distortion(self, X: ArrayLike, time: float) -> Distortion:
        """Per-triangle distortion of frame X against the ideal maps at a time.

        Parameters
        ----------
        X : (n, 2) array_like
            A frame, e.g. ``self.at(time)``.
        time : float

        Returns
        -------
        Distortion
        """
        time = self._time(time)
        X = as_vertices(X, "X", n=len(self.P))
        return frame_distortion(self._rest.maps_to(X), self.ideal_maps(time))

    def distortion_summary(self, samples: int = 101) -> DistortionSummary:
        """Maximum and mean of each distortion measure over the keys' times.

        Parameters
        ----------
        samples : int
            Equally spaced times from the first key to the last, 2 to
            ``MAX_SAMPLES``.

        Returns
        -------
        DistortionSummary
        """
        samples = as_integer(samples, "samples", 2, MAX_SAMPLES)
        times = np.linspace(self.start_time, self.end_time, samples)
        return summarize((t, self.distortion(self.at(t), t)) for t in times)

    def frame_times(self, frames: int | None = None, fps: float | None = None) -> np.ndarray:
        """Times of an animation of the whole sequence.

        Parameters
        ----------
        frames : int, optional
            N >= 2 frames: frame i at ``start + i (end - start) / (N - 1)``.
        fps : float, optional
            Without ``frames``: ``duration * fps + 1`` frames (rounded),
            ``1 / fps`` apart, the last at the last key.

        Returns
        -------
        (N,) float64 array
            The first is the first key's time, the last the last key's.

        Raises
        ------
        OptionError
            Neither ``frames`` nor ``fps`` given, or the one given out of
            its range.
        """
        if frames is None:
            if fps is None:
                raise OptionError(f"frame_times needs frames or fps; got neither: give frames (an integer >= 2 and "
                                  f"<= {MAX_SAMPLES}) or fps (a finite number > 0)")
            frames = frame_count(self.duration, fps)
        frames = as_integer(frames, "frames", 2, MAX_SAMPLES)
        times = self.start_time + np.arange(frames) * (self.duration / (frames - 1))
        times[-1] = self.end_time
        return cast(FloatArray, times)

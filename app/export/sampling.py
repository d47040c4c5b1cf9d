"""Which frames a morph-target animation stores: adaptive (within a tolerance) or uniform samples.

A glTF player blends linearly between consecutive samples. :func:`adaptive_samples`
picks the fewest samples it can such that this blend stays within a tolerance
of the project's own frame: every key time is a sample, then each interval
between samples is checked at :data:`PROBES` interior times (its quarter
points) and bisected while the blend misses one of them by more than the
tolerance; last, neighbouring intervals are merged wherever the longer blend
still meets the tolerance at every time evaluated inside it. "Every time" is
therefore every time evaluated: at least :data:`PROBES` points inside each
final interval, and more where the motion needed finer samples. At those
times the blend is held to :data:`MARGIN` of the tolerance, so that a smooth
gap, peaking between them, stays within the tolerance too.

An interval shorter than :data:`MIN_SPAN` of its key segment is not split
further (a jump, as a ``hold`` easing makes, cannot be met by a linear blend):
its deviation is then reported as measured, above the tolerance.

All frames are computed by :func:`frames_at`, given many times at once. Pure
numpy: no file, no GUI.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT_TOLERANCE", "PROBES", "MIN_SPAN", "MARGIN", "Sampling", "frames_at", "bbox_diagonal",
           "adaptive_samples", "uniform_samples", "blend_deviation"]

#: Default tolerance: a fraction of the start pose's bounding-box diagonal.
DEFAULT_TOLERANCE = 1e-3
#: Interior times checked in each interval (at ``j / (PROBES + 1)`` of it).
PROBES = 3
#: Shortest interval split further, as a fraction of its key segment's length.
MIN_SPAN = 2.0 ** -20
#: The share of the tolerance the blend is held to at the times checked, so that between them (where a
#: smooth gap peaks at most a few percent higher: 1 / (1 - 4 (1/8)^2) for a parabola probed every 1/4) it
#: stays within the whole tolerance.
MARGIN = 0.9

Evaluate = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Sampling:
    """Samples of an animation and how well their linear blend follows it.

    Attributes
    ----------
    times : (k,) float64 array
        Increasing sample times, every key time among them.
    frames : (k, n, 2) float64 array
        The frame at each sample time.
    deviation : float
        Largest distance measured between the blend and the frame, as a
        fraction of the scale (the start pose's bounding-box diagonal).
    checked : int
        Times at which the blend was compared with the frame (between samples).
    """

    times: np.ndarray
    frames: np.ndarray
    deviation: float
    checked: int


def frames_at(interpolator, times) -> np.ndarray:
    """The frames of an interpolator at several times: the one place the exports' samples are computed.

    One ``at(t)`` per time today; a solve of many right-hand sides at once
    can take its place here without changing the callers.

    Parameters
    ----------
    interpolator : object
        With ``at(t) -> (n, 2)`` (the core's interpolators and sequences).
    times : (k,) array_like of float

    Returns
    -------
    (k, n, 2) float64 array
    """
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    frames = [np.asarray(interpolator.at(float(t)), dtype=np.float64) for t in times]
    if not frames:
        return np.zeros((0, 0, 2))
    return np.stack(frames)


def bbox_diagonal(vertices) -> float:
    """Length of the diagonal of the bounding box of ``(n, 2)`` points (1 for a degenerate box)."""
    V = np.asarray(vertices, dtype=np.float64)
    diagonal = float(np.hypot(*(V.max(axis=0) - V.min(axis=0))))
    return diagonal if diagonal > 0 else 1.0


def blend_deviation(t0, X0, t1, X1, times, frames) -> np.ndarray:
    """Distance of the linear blend of two samples from the frames at times between them.

    Parameters
    ----------
    t0, t1 : float
        Sample times, ``t0 < t1``.
    X0, X1 : (n, 2) array
        The frames at them.
    times : (p,) array
    frames : (p, n, 2) array

    Returns
    -------
    (p,) float64 array
        The largest vertex distance at each time.
    """
    u = (np.asarray(times, dtype=np.float64) - t0) / (t1 - t0)
    blend = X0[None] + u[:, None, None] * (X1 - X0)[None]
    return np.sqrt(((blend - frames) ** 2).sum(axis=2)).max(axis=1) if len(u) else np.zeros(0)


def _probes(lo: float, hi: float) -> list[float]:
    return [lo + (hi - lo) * j / (PROBES + 1) for j in range(1, PROBES + 1)]


class _Segment:
    """One key segment's evaluated frames, keyed by their dyadic fraction ``f`` of the segment (exact floats)."""

    def __init__(self, start: float, end: float) -> None:
        self.start, self.end = start, end
        self.frames: dict[float, np.ndarray] = {}
        self._sorted: np.ndarray | None = None

    def sorted(self) -> np.ndarray:
        """The fractions evaluated, in order."""
        if self._sorted is None or len(self._sorted) != len(self.frames):
            self._sorted = np.array(sorted(self.frames))
        return self._sorted

    def time(self, f: float) -> float:
        return self.end if f == 1.0 else self.start + (self.end - self.start) * f

    def deviation(self, lo: float, hi: float, scale: float) -> float:
        """Largest deviation of the blend over ``[lo, hi]`` at the times evaluated strictly inside it."""
        fs = self.sorted()
        inside = fs[np.searchsorted(fs, lo, side="right"):np.searchsorted(fs, hi, side="left")]
        if not len(inside):
            return 0.0
        times = np.array([self.time(float(f)) for f in inside])
        frames = np.stack([self.frames[float(f)] for f in inside])
        d = blend_deviation(self.time(lo), self.frames[lo], self.time(hi), self.frames[hi], times, frames)
        return float(d.max()) / scale


def adaptive_samples(evaluate: Evaluate, key_times: Sequence[float], scale: float, tolerance: float,
                     check: Callable[[], None] | None = None, limit: int = 100_000) -> Sampling:
    """The fewest samples (found as the module says) whose linear blend stays within ``tolerance``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(times) -> (k, n, 2)`` frames (:func:`frames_at`).
    key_times : sequence of float
        Increasing times, the first and last the animation's ends; each is a sample.
    scale : float
        What ``tolerance`` is a fraction of (:func:`bbox_diagonal` of the start pose).
    tolerance : float
        > 0.
    check : callable, optional
        Called between rounds of evaluation (raises to cancel).
    limit : int
        Most times evaluated; beyond, intervals are no longer split.

    Returns
    -------
    Sampling
    """
    keys = [float(t) for t in key_times]
    target = MARGIN * float(tolerance)
    segments = [_Segment(a, b) for a, b in zip(keys, keys[1:])]
    first = evaluate(np.array(keys))
    for k, segment in enumerate(segments):
        segment.frames[0.0], segment.frames[1.0] = first[k], first[k + 1]
    pending = [(segment, 0.0, 1.0) for segment in segments]
    done: list[tuple[_Segment, float, float]] = []
    evaluated = len(keys)
    while pending:
        if check is not None:
            check()
        index = {id(s): k for k, s in enumerate(segments)}
        wanted = list(dict.fromkeys((index[id(s)], f) for s, lo, hi in pending for f in _probes(lo, hi)
                                    if f not in s.frames))
        if wanted:
            new = evaluate(np.array([segments[k].time(f) for k, f in wanted]))
            for (k, f), X in zip(wanted, new):
                segments[k].frames[f] = X
            evaluated += len(wanted)
        split = []
        for segment, lo, hi in pending:
            bad = segment.deviation(lo, hi, scale) > target
            if bad and hi - lo > MIN_SPAN and evaluated < limit:
                mid = (lo + hi) / 2
                split += [(segment, lo, mid), (segment, mid, hi)]
            else:
                done.append((segment, lo, hi))
        pending = split
    times, frames, deviation = [keys[0]], [first[0]], 0.0
    for segment in segments:
        cuts = sorted({lo for s, lo, _ in done if s is segment} | {1.0})
        kept = _merged(segment, cuts, scale, target, evaluate)
        deviation = max([deviation] + [segment.deviation(a, b, scale) for a, b in zip(kept, kept[1:])])
        for f in kept[1:]:
            times.append(segment.time(f))
            frames.append(segment.frames[f])
    evaluated = sum(len(segment.frames) for segment in segments) - (len(segments) - 1)  # keys shared
    return Sampling(np.array(times), np.stack(frames), deviation, evaluated - len(times))


def _merged(segment: _Segment, cuts: list[float], scale: float, target: float, evaluate: Evaluate) -> list[float]:
    """Greedy farthest reach: from each kept sample, the farthest evaluated time whose blend meets ``target``
    at the :data:`PROBES` or more times evaluated inside; if none does, the next bisection cut (checked at
    :data:`PROBES` new times when the step starts between cuts)."""
    fs = [float(f) for f in segment.sorted()]
    kept, i = [0.0], 0
    while fs[i] < 1.0:
        best = None
        for j in range(i + PROBES + 1, len(fs)):
            if segment.deviation(fs[i], fs[j], scale) <= target:
                best = j
            elif fs[j] > _next(cuts, fs[i]):
                break  # past the checked interval and failing: farther ones are not tried
        if best is None:
            cut = _next(cuts, fs[i])
            if fs[i] not in cuts:  # a step from a probe: check it
                new = [f for f in _probes(fs[i], cut) if f not in segment.frames]
                if new:
                    for f, X in zip(new, evaluate(np.array([segment.time(f) for f in new]))):
                        segment.frames[f] = X
            fs = [float(f) for f in segment.sorted()]
            best = fs.index(cut)
        kept.append(fs[best])
        i = best
    return kept


def _next(cuts: list[float], f: float) -> float:
    """The first bisection cut after ``f``."""
    return next(c for c in cuts if c > f)


def uniform_samples(evaluate: Evaluate, times: Sequence[float], scale: float,
                    check: Callable[[], None] | None = None) -> Sampling:
    """Samples at given times, with the deviation of their blend measured at :data:`PROBES` times inside each interval.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(times) -> (k, n, 2)``.
    times : sequence of float
        Increasing sample times.
    scale : float
    check : callable, optional

    Returns
    -------
    Sampling
    """
    samples = np.asarray(times, dtype=np.float64)
    frames = evaluate(samples)
    if check is not None:
        check()
    probes = np.array([p for a, b in zip(samples, samples[1:]) for p in _probes(float(a), float(b))])
    probe_frames = evaluate(probes)
    index = np.repeat(np.arange(len(samples) - 1), PROBES)
    worst = 0.0
    for i in range(len(samples) - 1):
        sel = index == i
        d = blend_deviation(samples[i], frames[i], samples[i + 1], frames[i + 1], probes[sel], probe_frames[sel])
        worst = max(worst, float(d.max()) / scale)
    return Sampling(samples, frames, worst, len(probes))

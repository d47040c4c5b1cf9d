"""Which frames a morph-target animation stores: adaptive (within a tolerance) or uniform samples.

A glTF player blends linearly between consecutive samples. :func:`adaptive_samples`
picks few samples such that this blend stays within a tolerance of the
project's own frame. Every key time is a sample, and so is every kink of an
easing (where the motion turns a corner, :mod:`.sampling_bounds`). Each key
segment is first cut into equal parts, at least as many as keep every
triangle's rotation within :data:`~.sampling_bounds.MAX_ROTATION` per part
(so that a spin, whose frames at the cuts may all be the same pose, is seen).
Each interval is then checked at :data:`PROBES` interior times (the
golden-ratio fractions :data:`PROBE_FRACTIONS`, never on the dyadic grid of the
cuts) and halved while the blend of its ends misses the frame at one of the
times evaluated inside it by more than :data:`MARGIN` of the tolerance. Then
neighbouring intervals are merged, greedily from the start, wherever the
longer blend still meets that at every time evaluated inside it. Last, each
final interval is checked independently at :data:`CHECK_FRACTIONS` of it
(times not evaluated before); where the blend misses a check time by more
than the tolerance, those times join the others and the interval is split or
unmerged again. The deviation reported is the largest measured at all those
times.

An interval within :data:`RESOLUTION_ULPS` float32 steps of its time (glTF's
time type) is not split further: a jump, as a ``hold`` easing makes, cannot
be met by a linear blend, and its deviation is then reported as measured,
above the tolerance.

:func:`uniform_samples` measures its blend at :data:`CHECK_FRACTIONS` of every gap
when there are at most :data:`MEASURED_GAPS`, else of the gaps where the
samples' own second differences say the motion bends most (:func:`gap_bends`).

Only the frames of the samples are kept once a segment between two
boundaries is done; more than :data:`MAX_SAMPLES` samples raise
:class:`SampleLimitError`. All frames are computed by :func:`frames_at`, given
many times at once. Pure numpy: no file, no GUI.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT_TOLERANCE", "PROBES", "PROBE_FRACTIONS", "CHECK_FRACTIONS", "RESOLUTION_ULPS", "MARGIN",
           "MAX_SAMPLES", "MEASURED_GAPS", "Sampling", "SampleLimitError", "frames_at", "bbox_diagonal", "adaptive_samples",
           "uniform_samples", "gap_bends", "blend_deviation"]

#: Default tolerance: a fraction of the start pose's bounding-box diagonal.
DEFAULT_TOLERANCE = 1e-3
#: Interior times checked in each interval while it is bisected.
PROBES = 3
#: Where they lie, as fractions of the interval: ``frac(j / golden ratio)`` for j = 1..PROBES, sorted
#: (spread evenly, and never on the dyadic grid that halving makes).
PROBE_FRACTIONS = tuple(sorted((j * 0.6180339887498949) % 1.0 for j in range(1, PROBES + 1)))
#: The independent check of each final interval, as fractions of it (fifths: neither dyadic nor golden).
CHECK_FRACTIONS = (0.2, 0.4, 0.6, 0.8)
#: An interval no longer than this many float32 steps of its time (glTF's time type) is not split.
RESOLUTION_ULPS = 4
#: The share of the tolerance the blend is held to at the probes, so that between them (where a smooth gap
#: peaks a little higher) it stays within the whole tolerance.
MARGIN = 0.9
#: Leaves of the bisection allowed per sample still allowed, before they are merged into samples.
LEAVES_PER_SAMPLE = 4
#: Rounds of checking a segment's final intervals and cutting those that miss at most.
MAX_ROUNDS = 20
#: Most samples an adaptive export makes (each is a morph target of the whole mesh).
MAX_SAMPLES = 4096
#: Gaps between uniform samples whose blend is measured (at :data:`CHECK_FRACTIONS`): all when there are no
#: more, else those where the motion bends most (:func:`gap_bends`), so that measuring costs a bounded
#: number of frames however many samples there are.
MEASURED_GAPS = 8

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

    The interpolator's ``frames(times)`` (:class:`core.protocol.Interpolator`):
    ARAP solves them in blocks of ``core.arap_system.FRAME_BLOCK``
    right-hand sides at once, each frame the one ``at(t)`` gives (exactly at
    the keys).

    Parameters
    ----------
    interpolator : core.protocol.Interpolator
    times : (k,) array_like of float

    Returns
    -------
    (k, n, 2) float64 array
    """
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    if not len(times):
        return np.zeros((0, 0, 2))
    return np.asarray(interpolator.frames(times), dtype=np.float64)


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
    return [lo + (hi - lo) * g for g in PROBE_FRACTIONS]


class SampleLimitError(ValueError):
    """More samples than :data:`MAX_SAMPLES` would be needed for the tolerance asked."""


class _Segment:
    """The frames evaluated between two boundaries (keys or kinks), keyed by their fraction ``f`` of the segment."""

    def __init__(self, start: float, end: float) -> None:
        self.start, self.end = start, end
        self.frames: dict[float, np.ndarray] = {}
        self._sorted: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def sorted(self) -> np.ndarray:
        """The fractions evaluated, in order."""
        return self._arrays()[0]

    def _arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(fractions, times, frames) of everything evaluated, in order (rebuilt after new frames)."""
        if self._sorted is None or len(self._sorted[0]) != len(self.frames):
            fs = sorted(self.frames)
            self._sorted = (np.array(fs), np.array([self.time(f) for f in fs]), np.stack([self.frames[f] for f in fs]))
        return self._sorted

    def time(self, f: float) -> float:
        return self.end if f == 1.0 else self.start + (self.end - self.start) * f

    def shortest(self, lo: float, hi: float) -> bool:
        """``[lo, hi]`` is too short to split: within :data:`RESOLUTION_ULPS` float32 steps of its end time."""
        ulp = float(np.spacing(np.float32(max(abs(self.time(lo)), abs(self.time(hi))))))
        return (hi - lo) * (self.end - self.start) <= 2 * RESOLUTION_ULPS * ulp

    def add(self, fractions: list[float], evaluate: Evaluate) -> int:
        new = [f for f in dict.fromkeys(fractions) if f not in self.frames]
        if new:
            for f, X in zip(new, evaluate(np.array([self.time(f) for f in new]))):
                self.frames[f] = X
        return len(new)

    def deviation(self, lo: float, hi: float, scale: float) -> float:
        """Largest deviation of the blend over ``[lo, hi]`` at the times evaluated strictly inside it."""
        fs, times, frames = self._arrays()
        a, b = np.searchsorted(fs, lo, side="right"), np.searchsorted(fs, hi, side="left")
        if a >= b:
            return 0.0
        d = blend_deviation(self.time(lo), self.frames[lo], self.time(hi), self.frames[hi], times[a:b], frames[a:b])
        return float(d.max()) / scale


def adaptive_samples(evaluate: Evaluate, key_times: Sequence[float], scale: float, tolerance: float,
                     check: Callable[[], None] | None = None, limit: int = MAX_SAMPLES,
                     min_steps: Sequence[int] | None = None, kinks: Sequence[float] = ()) -> Sampling:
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
        Most samples; :class:`SampleLimitError` when the tolerance needs more.
    min_steps : sequence of int, optional
        For each key segment, the fewest equal parts it is first cut into
        (:func:`app.export.sampling_bounds.segment_steps`); default 1.
    kinks : sequence of float
        Times inside key segments where the motion turns a corner (an easing's
        breakpoints): samples too.

    Returns
    -------
    Sampling

    Raises
    ------
    SampleLimitError
        More than ``limit`` samples needed.
    """
    keys = [float(t) for t in key_times]
    if len(keys) < 2:
        raise ValueError("adaptive samples need two key times or more")
    steps = [1] * (len(keys) - 1) if min_steps is None else [max(int(n), 1) for n in min_steps]
    bounds = sorted(set(keys) | {float(t) for t in kinks if keys[0] < t < keys[-1]})
    target = MARGIN * float(tolerance)
    times, deviation, checked = [bounds[0]], 0.0, 0
    frames: list[np.ndarray] = []
    for a, b in zip(bounds, bounds[1:]):
        k = min(max(int(np.searchsorted(keys, a, side="right")) - 1, 0), len(keys) - 2)
        parts = max(1, int(np.ceil(steps[k] * (b - a) / (keys[k + 1] - keys[k]) - 1e-9)))
        segment = _Segment(a, b)
        if frames:  # the boundary frame is shared with the previous segment
            segment.frames[0.0] = frames[-1]
        kept, worst, seen = _sample_segment(segment, parts, scale, target, float(tolerance), evaluate, check,
                                            limit - len(times), limit)
        if not frames:
            frames.append(segment.frames[0.0])
        for f in kept[1:]:
            times.append(segment.time(f))
            frames.append(segment.frames[f])
        deviation, checked = max(deviation, worst), checked + seen
        del segment  # only the kept frames live on
    return Sampling(np.array(times), np.stack(frames), deviation, checked)


def _sample_segment(segment: _Segment, parts: int, scale: float, target: float, tolerance: float,
                    evaluate: Evaluate, check: Callable[[], None] | None,
                    room: int, limit: int) -> tuple[list[float], float, int]:
    """Bisect, merge and check one segment: (kept fractions, largest deviation measured, times checked)."""
    cuts = [j / parts for j in range(parts + 1)]
    pending = list(zip(cuts, cuts[1:]))
    leaves: list[tuple[float, float]] = []
    rounds = 0
    while True:
        while pending:
            if check is not None:
                check()
            if len(leaves) + len(pending) > LEAVES_PER_SAMPLE * room:  # before the merge: leaves are more
                raise SampleLimitError(f"more than {limit} samples")
            segment.add([f for lo, hi in pending for f in (lo, hi, *_probes(lo, hi))], evaluate)
            split = []
            for lo, hi in pending:
                if segment.deviation(lo, hi, scale) > target and not segment.shortest(lo, hi):
                    mid = (lo + hi) / 2
                    split += [(lo, mid), (mid, hi)]
                else:
                    leaves.append((lo, hi))
            pending = split
        leaves.sort()
        kept = _merged(segment, sorted({lo for lo, _ in leaves} | {1.0}), scale, target)
        worst, failing = _checked(segment, kept, scale, tolerance, evaluate)
        seen = len(segment.frames) - len(kept) + len(CHECK_FRACTIONS) * (len(kept) - 1)
        if len(kept) - 1 > room:
            raise SampleLimitError(f"more than {limit} samples")
        if not failing:
            return kept, worst, seen
        rounds += 1
        if rounds > MAX_ROUNDS:  # said, not hidden: the deviation is reported as measured
            return kept, worst, seen
        for lo, hi, inside in failing:  # the check saw more than the probes: its times join them; the leaves
            segment.add(inside, evaluate)  # are cut at the interval's ends and checked again
            for leaf in [leaf for leaf in leaves if leaf[0] < hi and leaf[1] > lo]:
                leaves.remove(leaf)
                ends = sorted({leaf[0], leaf[1], *[c for c in (lo, hi) if leaf[0] < c < leaf[1]]})
                pending += list(zip(ends, ends[1:]))


def _checked(segment: _Segment, kept: list[float], scale: float, tolerance: float,
             evaluate: Evaluate) -> tuple[float, list[tuple[float, float, list[float]]]]:
    """The independent check of the final intervals at :data:`CHECK_FRACTIONS` (frames computed and dropped):
    the largest deviation measured, and the intervals that miss ``tolerance`` (and may still be split)."""
    inside = [[lo + (hi - lo) * g for g in CHECK_FRACTIONS] for lo, hi in zip(kept, kept[1:])]
    new = [f for fs in inside for f in fs if f not in segment.frames]  # (one already computed is not again)
    computed = dict(zip(new, evaluate(np.array([segment.time(f) for f in new])))) if new else {}
    worst, failing = 0.0, []
    for i, (lo, hi) in enumerate(zip(kept, kept[1:])):
        frames = np.stack([computed[f] if f in computed else segment.frames[f] for f in inside[i]])
        d = blend_deviation(segment.time(lo), segment.frames[lo], segment.time(hi), segment.frames[hi],
                            [segment.time(f) for f in inside[i]], frames)
        measured = max(float(d.max()) / scale, segment.deviation(lo, hi, scale))
        if segment.shortest(lo, hi):  # a jump: its ends' distance, the most the blend can miss by so near it
            measured = max(measured, float(np.sqrt(((segment.frames[hi] - segment.frames[lo]) ** 2).sum(axis=1))
                                           .max()) / scale)
        elif measured > tolerance:
            failing.append((lo, hi, inside[i]))
        worst = max(worst, measured)
    return worst, failing


def _merged(segment: _Segment, cuts: list[float], scale: float, target: float) -> list[float]:
    """Greedy farthest reach: from each kept sample, the farthest evaluated time whose blend meets ``target`` at
    every time evaluated inside (:data:`PROBES` or more); if none does, the next leaf's end (which the final
    check verifies when the step starts at a probe)."""
    fs = [float(f) for f in segment.sorted()]
    kept, i = [0.0], 0
    while fs[i] < 1.0:
        cut = next(c for c in cuts if c > fs[i])
        best = fs.index(cut)
        for j in range(i + PROBES + 1, len(fs)):
            if segment.deviation(fs[i], fs[j], scale) <= target:
                best = max(best, j)
            elif fs[j] > cut:
                break  # past the leaf and failing: farther ones are not tried
        kept.append(fs[best])
        i = best
    return kept


def gap_bends(times, frames) -> np.ndarray:
    """How far the blend over each gap between samples is expected to miss the motion, from the samples alone.

    The blend over a gap of length ``h`` misses a motion of acceleration
    ``a`` by about ``h**2 |a| / 8``; ``a`` is estimated at each inner sample
    by the second divided difference of its neighbours (correct for unequal
    gaps, as where a key time is inserted), the largest over the vertices,
    and each gap takes the larger of its two ends' estimates.

    Parameters
    ----------
    times : (k,) float64 array
        Increasing sample times, k >= 2.
    frames : (k, n, 2) float64 array

    Returns
    -------
    (k - 1,) float64 array
        The expected deviation of each gap (only its order is used).
    """
    t = np.asarray(times, dtype=np.float64)
    h = np.diff(t)
    if len(t) < 3:
        return np.zeros(len(h))
    span = h[1:] + h[:-1]
    w_next, w_prev = 2.0 / (h[1:] * span), 2.0 / (h[:-1] * span)
    accel = np.empty(len(t) - 2)  # at the inner samples, one at a time (the frames may be large)
    for j in range(len(accel)):
        second = w_next[j] * frames[j + 2] - (w_next[j] + w_prev[j]) * frames[j + 1] + w_prev[j] * frames[j]
        second *= second
        accel[j] = np.sqrt((second[:, 0] + second[:, 1]).max())
    ends = np.concatenate([[accel[0]], accel, [accel[-1]]])  # the end samples take their neighbour's
    return h ** 2 / 8.0 * np.maximum(ends[:-1], ends[1:])


def uniform_samples(evaluate: Evaluate, times: Sequence[float], scale: float,
                    check: Callable[[], None] | None = None, budget: int = MEASURED_GAPS) -> Sampling:
    """Samples at given times, with the deviation of their blend measured at :data:`CHECK_FRACTIONS` of some gaps.

    Every gap is measured when there are at most ``budget``; else the
    ``budget`` gaps where the motion bends most (:func:`gap_bends`, from the
    samples' frames, no frame more). ``checked`` says how many times were
    measured.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(times) -> (k, n, 2)``.
    times : sequence of float
        Increasing sample times.
    scale : float
    check : callable, optional
    budget : int
        Most gaps measured (:data:`MEASURED_GAPS`).

    Returns
    -------
    Sampling
    """
    samples = np.asarray(times, dtype=np.float64)
    frames = evaluate(samples)
    gaps = np.arange(len(samples) - 1)
    if len(gaps) > budget:
        gaps = np.sort(np.argsort(-gap_bends(samples, frames), kind="stable")[:budget])
    if check is not None:
        check()
    probes = np.array([samples[i] + (samples[i + 1] - samples[i]) * f for i in gaps for f in CHECK_FRACTIONS])
    worst = 0.0
    if len(probes):
        probe_frames = evaluate(probes)
        for j, i in enumerate(gaps):
            sel = slice(j * len(CHECK_FRACTIONS), (j + 1) * len(CHECK_FRACTIONS))
            d = blend_deviation(samples[i], frames[i], samples[i + 1], frames[i + 1], probes[sel], probe_frames[sel])
            worst = max(worst, float(d.max()) / scale)
    return Sampling(samples, frames, worst, len(probes))

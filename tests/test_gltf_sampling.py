"""Adaptive and uniform samples of an animation (app/export/sampling.py) on motions whose chords are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapeinterp.app.export.sampling import (DEFAULT_TOLERANCE, PROBES, adaptive_samples, bbox_diagonal,
                                             blend_deviation, frames_at, uniform_samples)

#: Three points on the unit circle.
RING = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])


def turning(total):
    """``evaluate(times)``: RING turned by ``total * t`` radians about the origin."""

    def evaluate(times):
        a = np.asarray(times, dtype=np.float64)[:, None] * total
        x, y = RING[:, 0][None], RING[:, 1][None]
        return np.stack([np.cos(a) * x - np.sin(a) * y, np.sin(a) * x + np.cos(a) * y], axis=2)

    return evaluate


def chord_gap(angle):
    """Largest distance of a chord of the unit circle spanning ``angle`` from the arc: 1 - cos(angle / 2)."""
    return 1.0 - math.cos(angle / 2)


class Counting:
    """An evaluate that counts the times asked."""

    def __init__(self, evaluate):
        self.evaluate, self.asked = evaluate, []

    def __call__(self, times):
        self.asked.extend(np.asarray(times).tolist())
        return self.evaluate(times)


def test_a_straight_motion_needs_only_its_keys():
    move = lambda ts: RING[None] + np.asarray(ts)[:, None, None] * np.array([3.0, -1.0])  # noqa: E731
    s = adaptive_samples(move, [0.0, 0.25, 1.0], 1.0, 1e-9)
    assert s.times.tolist() == [0.0, 0.25, 1.0]
    assert s.deviation < 1e-12
    np.testing.assert_array_equal(s.frames, move(s.times))


@pytest.mark.parametrize("tolerance", [1e-1, 1e-2, DEFAULT_TOLERANCE, 1e-4])
def test_a_turn_is_sampled_within_the_tolerance_with_few_samples(tolerance):
    total = math.pi
    scale = bbox_diagonal(RING)
    evaluate = Counting(turning(total))
    s = adaptive_samples(evaluate, [0.0, 1.0], scale, tolerance)
    # every interval's chord, seen from the arc, stays within the tolerance: the analytic gap of its angle
    gaps = [chord_gap(total * (b - a)) / scale for a, b in zip(s.times, s.times[1:])]
    assert max(gaps) <= tolerance * (1 + 1e-9)
    # and the fewest possible is the turn over the widest angle that meets it; at most 1.3 times that many
    widest = 2 * math.acos(1 - tolerance * scale)
    fewest = math.ceil(total / widest) + 1
    assert fewest <= len(s.times) <= 1.3 * fewest + 1
    # the measured deviation is the largest chord gap at the probed times, so at most the analytic one
    assert s.deviation <= max(gaps) + 1e-12
    assert s.deviation > 0.5 * tolerance
    assert s.checked >= PROBES * (len(s.times) - 1)
    assert len(set(evaluate.asked)) == len(evaluate.asked)  # no frame computed twice


def test_each_key_time_is_a_sample_and_the_frames_are_the_evaluated_ones():
    keys = [0.0, 0.3, 0.35, 1.0]
    evaluate = turning(2 * math.pi)
    s = adaptive_samples(evaluate, keys, bbox_diagonal(RING), 1e-3)
    assert set(keys) <= set(s.times.tolist())
    assert np.all(np.diff(s.times) > 0)
    np.testing.assert_allclose(s.frames, evaluate(s.times), atol=1e-15)


def test_a_jump_is_cut_short_and_reported_above_the_tolerance():
    jump = lambda ts: RING[None] + (np.asarray(ts) >= 0.5)[:, None, None] * 1.0  # noqa: E731
    s = adaptive_samples(jump, [0.0, 1.0], 1.0, 1e-3)
    assert s.deviation > 1e-3  # cannot be met by a linear blend: said, not hidden
    assert len(s.times) < 200
    assert np.min(np.abs(s.times - 0.5)) < 1e-5  # the samples close in on the jump


def test_the_evaluation_limit_stops_splitting():
    s = adaptive_samples(turning(40 * math.pi), [0.0, 1.0], 1.0, 1e-9, limit=50)
    assert len(s.times) < 100


def test_cancellation_is_checked_between_rounds():
    class Stop(Exception):
        pass

    def check():
        raise Stop

    with pytest.raises(Stop):
        adaptive_samples(turning(math.pi), [0.0, 1.0], 1.0, 1e-3, check=check)


def test_uniform_samples_measure_their_blend_between_samples():
    total = math.pi
    times = np.linspace(0, 1, 5)
    s = uniform_samples(turning(total), times, 1.0)
    assert s.times.tolist() == times.tolist()
    assert s.deviation == pytest.approx(chord_gap(total / 4), rel=1e-12)  # the midpoint probe sees the full gap
    assert s.checked == PROBES * 4


def test_blend_deviation_is_the_largest_vertex_distance():
    X0, X1 = np.zeros((2, 2)), np.array([[2.0, 0.0], [0.0, 0.0]])
    frames = np.array([[[1.0, 1.0], [0.0, 0.5]]])
    assert blend_deviation(0.0, X0, 1.0, X1, [0.5], frames).tolist() == [1.0]


def test_frames_at_stacks_the_interpolator_frames():
    class Line:
        def at(self, t):
            return np.array([[t, 2 * t]])

    np.testing.assert_array_equal(frames_at(Line(), [0.0, 0.5]), [[[0.0, 0.0]], [[0.5, 1.0]]])


def test_the_scale_is_the_start_box_diagonal():
    assert bbox_diagonal(RING) == pytest.approx(math.hypot(2, 1))
    assert bbox_diagonal(np.zeros((3, 2))) == 1.0

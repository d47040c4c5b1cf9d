"""Adaptive and uniform samples of an animation (app/export/sampling.py) on motions whose chords are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapeinterp.app.export.sampling import (CHECK_FRACTIONS, DEFAULT_TOLERANCE, PROBES, RESOLUTION_ULPS,
                                             MEASURED_GAPS, SampleLimitError, adaptive_samples, bbox_diagonal,
                                             blend_deviation, frames_at, gap_bends, uniform_samples)
from shapeinterp.app.export.sampling_bounds import MAX_ROTATION, easing_kinks, segment_steps
from shapeinterp.core import ARAPInterpolator, KeyframeInterpolator
from shapeinterp.core.easing import EASINGS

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


def dense_gap(s, evaluate, scale, per_interval=40):
    """The largest deviation of the samples' blend on a dense grid of each interval (``per_interval`` times)."""
    worst = 0.0
    for i in range(len(s.times) - 1):
        ts = np.linspace(s.times[i], s.times[i + 1], per_interval + 2)[1:-1]
        d = blend_deviation(s.times[i], s.frames[i], s.times[i + 1], s.frames[i + 1], ts, evaluate(ts))
        worst = max(worst, float(d.max()) / scale)
    return worst


def test_a_spin_back_to_the_start_pose_is_sampled_not_taken_for_a_still():
    # four whole turns: the frames at the quarter points (and at every dyadic time) are the start pose
    evaluate = turning(8 * math.pi)
    s = adaptive_samples(evaluate, [0.0, 1.0], 1.0, 1e-3)
    assert len(s.times) > 50
    assert dense_gap(s, evaluate, 1.0) <= 1e-3


def test_a_late_jump_is_closed_in_on_to_the_float32_resolution_of_its_time():
    jump = lambda ts: RING[None] + (np.asarray(ts) >= 5.0)[:, None, None] * 1.0  # noqa: E731
    s = adaptive_samples(jump, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0], 1.0, 1e-3)
    t32 = s.times.astype(np.float32)
    assert np.all(np.diff(t32) > 0)  # every sample a distinct glTF time
    assert 0 < t32[-1] - t32[-2] <= 2 * RESOLUTION_ULPS * np.spacing(np.float32(5.0))
    assert s.deviation > 1e-3  # the jump said, not hidden


def test_more_samples_than_the_limit_are_refused():
    with pytest.raises(SampleLimitError, match="more than 50 samples"):
        adaptive_samples(turning(40 * math.pi), [0.0, 1.0], 1.0, 1e-6, limit=50)
    assert len(adaptive_samples(turning(40 * math.pi), [0.0, 1.0], 1.0, 1e-1, limit=500).times) <= 501


def test_a_step_from_a_probe_is_checked_before_it_is_kept():
    # a motion flat but for a narrow bump; whatever the merge tries, the reported deviation is the dense one
    bump = lambda ts: RING[None] + np.exp(-((np.asarray(ts) - 0.3) / 0.05) ** 2)[:, None, None]  # noqa: E731
    s = adaptive_samples(bump, [0.0, 1.0], 1.0, 1e-3)
    assert dense_gap(s, bump, 1.0, 400) <= 1e-3


def mesh_strip():
    """A strip of six triangles, 3 x 1."""
    P = np.array([[x, y] for y in (0.0, 1.0) for x in (0.0, 1.0, 2.0, 3.0)])
    F = np.array([[0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6]])
    return P, F


def turned(P, angle):
    c, s = math.cos(angle), math.sin(angle)
    return P @ np.array([[c, s], [-s, c]])


@pytest.mark.parametrize("interpolation", ["piecewise", "smooth"])
@pytest.mark.parametrize("easing", [e for e in EASINGS if e != "hold"])
def test_every_easing_is_sampled_within_the_tolerance_on_a_dense_grid(easing, interpolation):
    P, F = mesh_strip()
    bent = P.copy()
    bent[[3, 7]] += [[0.0, 1.5], [-0.5, 1.5]]
    keys = [(0.0, P, easing), (1.0, turned(P, 1.2), easing), (1.7, bent, easing), (2.5, P)]
    seq = KeyframeInterpolator(P, F, keys, interpolation=interpolation)
    scale, tolerance = bbox_diagonal(P), 5e-3
    evaluate = lambda ts: frames_at(seq, ts)  # noqa: E731
    s = adaptive_samples(evaluate, seq.times, scale, tolerance, min_steps=segment_steps(seq, "arap"),
                         kinks=easing_kinks(seq))
    gap = dense_gap(s, evaluate, scale, 20)
    # (the Expo easings jump by 2^-10 of their segment at a key: that jump, closed in on, is below this tolerance)
    assert gap <= tolerance, (easing, interpolation, gap, s.deviation)
    assert s.deviation <= tolerance
    assert gap <= 1.05 * s.deviation + 1e-12  # what is reported is what a dense check finds


def test_the_rotation_sets_the_fewest_parts_of_a_segment():
    P, F = mesh_strip()
    spin = ARAPInterpolator(P, P.copy(), F, turns=4)
    assert segment_steps(spin, "arap") == [math.ceil(8 * math.pi / MAX_ROTATION)]
    assert segment_steps(spin, "linear") == [1]  # a vertex blend turns nothing
    keys = [(0.0, P, "linear"), (1.0, turned(P, 2.0), "easeInCubic"), (2.0, P)]
    steps = segment_steps(KeyframeInterpolator(P, F, keys), "arap")
    assert steps[0] == math.ceil(2.0 / MAX_ROTATION)
    assert steps[1] > steps[0]  # the cubic turns faster than 2 rad a second near its end


def test_the_kinks_of_a_bounce_are_found():
    P, F = mesh_strip()
    seq = KeyframeInterpolator(P, F, [(0.0, P, "easeOutBounce"), (2.0, turned(P, 1.0), "easeInOutSine"),
                                      (3.0, P)])
    np.testing.assert_allclose(easing_kinks(seq), [2 / 2.75, 4 / 2.75, 5 / 2.75], atol=1e-9)
    hold = KeyframeInterpolator(P, F, [(0.0, P, "hold"), (5.0, turned(P, 1.0))])
    (before,) = easing_kinks(hold)  # the jump at the key, closed in on at once
    assert 0 < np.float32(5.0) - np.float32(before) <= RESOLUTION_ULPS * np.spacing(np.float32(5.0))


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
    # on the unit circle, the blend at fraction f of a chord of angle a misses the arc by |1 - f + f e^ia - e^ifa|
    a = total / 4
    gaps = [abs(1 - f + f * np.exp(1j * a) - np.exp(1j * f * a)) for f in CHECK_FRACTIONS]
    assert s.deviation == pytest.approx(max(gaps), rel=1e-12)
    assert s.checked == len(CHECK_FRACTIONS) * 4


def test_uniform_samples_beyond_the_budget_measure_the_gap_that_bends_most():
    # RING turned by an angle that is slow everywhere but in one short fast segment, [0.61, 0.63],
    # where it turns by 1 radian; 40 uniform samples and two key times, unequal gaps, inserted there
    def angle(t):
        return 0.05 * t + np.clip((t - 0.61) / 0.02, 0.0, 1.0) ** 2 * (3 - 2 * np.clip((t - 0.61) / 0.02, 0.0, 1.0))

    def evaluate(times):
        return turning(1.0)(angle(np.asarray(times, dtype=np.float64)))

    times = np.unique(np.concatenate([np.linspace(0, 1, 41), [0.61, 0.63]]))
    gaps = len(times) - 1
    assert gaps > MEASURED_GAPS
    every = uniform_samples(evaluate, times, 1.0, budget=gaps)  # all gaps: the true worst
    ranked = uniform_samples(Counting(evaluate), times, 1.0)
    assert ranked.checked == MEASURED_GAPS * len(CHECK_FRACTIONS) < every.checked
    assert ranked.deviation == every.deviation
    alone = [uniform_samples(evaluate, times[i:i + 2], 1.0).deviation for i in range(gaps)]
    worst = int(np.argmax(alone))
    assert times[worst] == pytest.approx(0.61)  # the fast segment's first gap
    ranking = np.argsort(-gap_bends(times, evaluate(times)))
    assert worst in ranking[:MEASURED_GAPS].tolist()


def test_blend_deviation_is_the_largest_vertex_distance():
    X0, X1 = np.zeros((2, 2)), np.array([[2.0, 0.0], [0.0, 0.0]])
    frames = np.array([[[1.0, 1.0], [0.0, 0.5]]])
    assert blend_deviation(0.0, X0, 1.0, X1, [0.5], frames).tolist() == [1.0]


def test_frames_at_are_the_interpolators_frames_solved_in_blocks():
    from shapeinterp import ARAPInterpolator, read_mesh, read_pose
    from tests.support.paths import ASSETS
    mesh = read_mesh(ASSETS / "man.obj")
    interp = ARAPInterpolator(mesh, read_pose(ASSETS / "keyframe.txt", mesh))
    times = np.linspace(0.0, 1.0, 21)  # more than one block
    frames = frames_at(interp, times)
    assert frames.shape == (21, mesh.n_vertices, 2)
    for t, X in zip(times, frames):
        np.testing.assert_allclose(X, interp.at(t), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(frames[0], interp.at(0.0))  # the poses themselves at the ends
    np.testing.assert_array_equal(frames[-1], interp.at(1.0))


def test_the_scale_is_the_start_box_diagonal():
    assert bbox_diagonal(RING) == pytest.approx(math.hypot(2, 1))
    assert bbox_diagonal(np.zeros((3, 2))) == 1.0

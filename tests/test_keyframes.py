"""KeyframeInterpolator: sequences of keys on small analytic meshes."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from shapeinterp.core import ARAPInterpolator, ArrayError, LinearInterpolator, MirrorWarning
from shapeinterp.core.keyframes import KeyframeInterpolator

from .meshgen import bent_bar, extent, grid_mesh, keyed_grid, rigid_pose, signed_areas, smooth_pose, union


@pytest.fixture(scope="module")
def grid():
    return keyed_grid()


# --- two keys: today's classes ---------------------------------------------------------

@pytest.mark.parametrize("weights", ["uniform", "area"])
@pytest.mark.parametrize("anchor", [0, "centroid", 17])
@pytest.mark.parametrize("turns", [0, -1])
def test_two_keys_are_the_two_pose_arap_interpolator(grid, weights, anchor, turns):
    P, F, (Q, _, _) = grid
    arap = ARAPInterpolator(P, Q, F, anchor=anchor, weights=weights, turns=turns)
    seq = KeyframeInterpolator(P, F, [(0.0, P), (1.0, Q)], anchor=anchor, weights=weights, turns=turns)
    for t in (0.1, 0.35, 0.5, 0.8, 0.999, -0.4, 1.6):
        X = seq.at(t)
        assert np.abs(X - arap.at(t)).max() <= 1e-12 * extent(P)
        np.testing.assert_allclose(seq.anchor_points(t), arap.anchor_points(t), rtol=0, atol=1e-12 * extent(P))
        mine, theirs = seq.distortion(X, t), arap.distortion(X, t)
        for name in ("deviation", "conformal", "area_ratio"):
            np.testing.assert_allclose(mine.measure(name), theirs.measure(name), rtol=1e-9, atol=1e-12)


def test_two_keys_with_threads_match_one_thread(grid):
    P, F, (Q, _, _) = grid
    one = KeyframeInterpolator(P, F, [(0, P), (1, Q)], threads=1)
    two = KeyframeInterpolator(P, F, [(0, P), (1, Q)], threads=2)
    for t in (0.3, 0.71):
        assert np.abs(one.at(t) - two.at(t)).max() <= 1e-13 * extent(P)


def test_two_keys_are_the_linear_interpolator(grid):
    P, F, (Q, _, _) = grid
    linear = LinearInterpolator(P, Q, F)
    seq = KeyframeInterpolator(P, F, [(0, P), (1, Q)], method="linear")
    for t in (0.2, 0.5, 0.77, -0.3, 1.2):
        X = seq.at(t)
        assert np.abs(X - linear.at(t)).max() <= 1e-12 * extent(P)
        np.testing.assert_allclose(seq.distortion(X, t).measure("deviation"),
                                   linear.distortion(X, t).measure("deviation"), rtol=1e-9, atol=1e-12)


def test_key_times_scale_the_two_pose_time(grid):
    P, F, (Q, _, _) = grid
    arap = ARAPInterpolator(P, Q, F)
    seq = KeyframeInterpolator(P, F, [(2.0, P), (6.0, Q)])
    assert np.abs(seq.at(3.0) - arap.at(0.25)).max() <= 1e-12 * extent(P)


# --- exact keys ------------------------------------------------------------------------

@pytest.mark.parametrize("method", ["arap", "linear"])
@pytest.mark.parametrize("interpolation", ["piecewise", "smooth"])
def test_frames_at_key_times_are_the_keys_bit_for_bit(grid, method, interpolation):
    P, F, keys = grid
    times = [0.5, 1.25, 3.0, 3.5]
    seq = KeyframeInterpolator(P, F, list(zip(times, keys + [P], ["easeOutBack", "linear", "hold", "linear"]))[:4],
                               method=method, interpolation=interpolation, anchor="centroid")
    for t, X in zip(times, keys + [P]):
        frame = seq.at(t)
        assert np.array_equal(frame, X)
        frame[0] = 99.0  # the caller's copy
        assert np.array_equal(seq.at(t), X)


# --- smooth: C1 ------------------------------------------------------------------------

def _velocities(seq, t, h):
    """Second-order one-sided velocities just before and just after t."""
    left = (3 * seq.at(t) - 4 * seq.at(t - h) + seq.at(t - 2 * h)) / (2 * h)
    right = (-3 * seq.at(t) + 4 * seq.at(t + h) - seq.at(t + 2 * h)) / (2 * h)
    return left, right


@pytest.mark.parametrize("method", ["arap", "linear"])
def test_smooth_mode_has_no_velocity_jump_at_interior_keys_and_piecewise_has(grid, method):
    P, F, keys = grid
    times = [0.0, 0.7, 2.0, 2.5]  # non-uniform
    poses = [P] + keys
    smooth = KeyframeInterpolator(P, F, list(zip(times, poses)), method=method, interpolation="smooth")
    piecewise = KeyframeInterpolator(P, F, list(zip(times, poses)), method=method)
    for t in times[1:-1]:
        left, right = _velocities(smooth, t, 1e-4)
        speed = np.abs(left).max()
        assert np.abs(right - left).max() <= 1e-6 * speed
        left, right = _velocities(piecewise, t, 1e-4)
        assert np.abs(right - left).max() > 1e-2 * np.abs(left).max()


def test_smooth_mode_passes_through_a_parabola_of_keys_exactly():
    # Vertices on parabolas in time: the three-point tangents are exact, so the
    # linear-method spline reproduces the parabola between the keys.
    P, F = grid_mesh(2, 2)
    times = np.array([0.0, 0.5, 2.0, 2.2])
    shift = np.array([1.0, -2.0])
    keys = [(t, P + (t * t) * shift) for t in times]
    seq = KeyframeInterpolator(P, F, keys, method="linear", interpolation="smooth")
    # Interior segment: both tangents exact.
    t = 1.3
    np.testing.assert_allclose(seq.at(t), P + t * t * shift, rtol=0, atol=1e-12)


# --- angles continuous from key to key ----------------------------------------------

def test_the_bent_bar_keeps_bending_through_200_and_400_degrees():
    P, Q200, F = bent_bar(160, 10, turn=math.radians(200))
    _, Q400, _ = bent_bar(160, 10, turn=math.radians(400))
    _, Q300, _ = bent_bar(160, 10, turn=math.radians(300))
    length = 4.0
    piecewise = KeyframeInterpolator(P, F, [(0, P), (1, Q200), (2, Q400)], interpolation="piecewise")
    X = piecewise.at(1.5)
    assert np.abs((X - X.mean(0)) - (Q300 - Q300.mean(0))).max() <= 1e-3 * length
    smooth = KeyframeInterpolator(P, F, [(0, P), (1, Q200), (2, Q400)], interpolation="smooth")
    for seq in (piecewise, smooth):
        for t in np.linspace(0, 2, 41):
            assert signed_areas(seq.at(t), F).min() > 0


def test_a_square_turning_in_thirds_keeps_turning():
    # Keys at 0, 120, 240 and 360 degrees: each step is +120, so halfway from
    # 120 to 240 the square has turned 180 degrees (not back through 0).
    P, F = grid_mesh(3, 3, origin=(-0.5, -0.5))
    keys = [(k, rigid_pose(P, math.radians(120 * k))) for k in range(4)]
    seq = KeyframeInterpolator(P, F, keys, anchor="centroid")
    np.testing.assert_allclose(seq.at(1.5), rigid_pose(P, math.pi), atol=1e-12)
    np.testing.assert_allclose(seq.at(2.5), rigid_pose(P, math.radians(300)), atol=1e-12)


def test_turns_per_segment_add_whole_turns():
    P, F = grid_mesh(3, 3, origin=(-0.5, -0.5))
    keys = [(0, P), (1, rigid_pose(P, 0.2)), (2, rigid_pose(P, 0.4))]
    seq = KeyframeInterpolator(P, F, keys, anchor="centroid", turns=[1, -1])
    np.testing.assert_allclose(seq.at(0.5), rigid_pose(P, (0.2 + 2 * math.pi) / 2), atol=1e-12)
    np.testing.assert_allclose(seq.at(1.5), rigid_pose(P, (0.2 + 0.4) / 2 + math.pi), atol=1e-12)
    assert seq.turns == (1, -1)
    assert KeyframeInterpolator(P, F, keys, turns=2).turns == (2, 2)


def test_each_component_continues_its_own_angles():
    # Two squares: one turns +100 then +100 more, the other -100 then -100 more.
    A, FA = grid_mesh(2, 2, origin=(-0.5, -0.5))
    P, F = union((A, FA), (A + [5.0, 0.0], FA))
    n = len(A)

    def pose(a, b):
        return np.concatenate([rigid_pose(A, a), rigid_pose(A, b) + [5.0, 0.0]])

    r = math.radians(100)
    seq = KeyframeInterpolator(P, F, [(0, P), (1, pose(r, -r)), (2, pose(2 * r, -2 * r))], anchor="centroid")
    np.testing.assert_allclose(seq.at(1.5), pose(1.5 * r, -1.5 * r), atol=1e-12)
    assert seq.n_components == 2 and n == 9


# --- invariance and anchors ------------------------------------------------------------

@pytest.mark.parametrize("interpolation", ["piecewise", "smooth"])
def test_a_rigid_motion_of_every_key_moves_every_frame(grid, interpolation):
    P, F, keys = grid
    angle, shift = 0.3, np.array([2.0, -1.0])

    def move(X):
        return rigid_pose(X, angle, shift)

    times = [0.0, 1.0, 1.5, 3.0]
    seq = KeyframeInterpolator(P, F, list(zip(times, [P] + keys)), interpolation=interpolation, anchor=5)
    moved = KeyframeInterpolator(P, F, list(zip(times, [move(X) for X in [P] + keys])),
                                 interpolation=interpolation, anchor=5)
    whole = KeyframeInterpolator(move(P), F, list(zip(times, [move(X) for X in [P] + keys])),
                                 interpolation=interpolation, anchor=5)
    for t in (0.4, 1.2, 2.2):
        np.testing.assert_allclose(moved.at(t), move(seq.at(t)), atol=1e-10 * extent(P))
        np.testing.assert_allclose(whole.at(t), move(seq.at(t)), atol=1e-10 * extent(P))


@pytest.mark.parametrize("interpolation", ["piecewise", "smooth"])
def test_several_components_with_one_anchor_each(interpolation):
    A, FA = grid_mesh(3, 2)
    P, F = union((A, FA), (A + [4.0, 0.0], FA), unused=[[9.0, 9.0]])
    n = len(A)
    rng = np.random.default_rng(5)
    poses = [P] + [np.concatenate([smooth_pose(A, rng, angle=k), smooth_pose(A, rng, angle=-k) + [4.0, 0],
                                   [[9.0 + k, 9.0]]]) for k in (1, 2, 3)]
    times = [0.0, 1.0, 1.5, 3.0]
    anchor = (2, n + 5)
    seq = KeyframeInterpolator(P, F, list(zip(times, poses)), anchor=anchor, interpolation=interpolation)
    linear = KeyframeInterpolator(P, F, list(zip(times, poses)), method="linear", interpolation=interpolation)
    for t in (0.3, 1.2, 2.0, 2.9):
        X, straight = seq.at(t), linear.at(t)
        # each pinned vertex follows the same curve as the linear method's vertex
        np.testing.assert_allclose(X[list(anchor)], straight[list(anchor)], atol=1e-12)
        np.testing.assert_allclose(seq.anchor_points(t), straight[list(anchor)], atol=1e-12)
        np.testing.assert_allclose(X[-1], straight[-1], atol=1e-12)  # the unused vertex too
    assert seq.anchor == anchor


def test_set_anchor_moves_frames_only(grid):
    P, F, keys = grid
    seq = KeyframeInterpolator(P, F, [(0, P), (1, keys[0]), (2, keys[1])], anchor=0)
    before = seq.at(1.4)
    seq.set_anchor("centroid")
    after = seq.at(1.4)
    assert seq.anchor == "centroid"
    assert np.abs(before - after).max() > 1e-6
    np.testing.assert_allclose(after - after.mean(0), before - before.mean(0), atol=1e-12)
    np.testing.assert_allclose(seq.at(1.4, anchor=0), before, atol=1e-14)


# --- easing, log stretch, reuse ----------------------------------------------------------

def test_easing_reparametrizes_its_segment(grid):
    P, F, keys = grid
    eased = KeyframeInterpolator(P, F, [(0, P), (2, keys[0], "easeInOutCubic"), (3, keys[1])])
    plain = KeyframeInterpolator(P, F, [(0, P), (2, keys[0]), (3, keys[1])])
    u = 0.3
    s = 4 * u ** 3
    np.testing.assert_allclose(eased.at(0.6), plain.at(0.6), atol=1e-12)  # segment 0 is linear
    np.testing.assert_allclose(eased.at(2 + u), plain.at(2 + s), atol=1e-12)


def test_hold_keeps_the_key_until_the_next(grid):
    P, F, keys = grid
    seq = KeyframeInterpolator(P, F, [(0, keys[0], "hold"), (1, keys[1])])
    np.testing.assert_allclose(seq.at(0.99), keys[0], atol=1e-12 * extent(P))


def test_log_stretch_blends_the_logarithm():
    P, F = grid_mesh(2, 2)
    Q = P * [4.0, 1.0]
    log = KeyframeInterpolator(P, F, [(0, P), (1, Q)], stretch="log", anchor=0)
    linear = KeyframeInterpolator(P, F, [(0, P), (1, Q)], anchor=0)
    np.testing.assert_allclose(log.at(0.5), P * [2.0, 1.0], atol=1e-12)   # geometric mean
    np.testing.assert_allclose(linear.at(0.5), P * [2.5, 1.0], atol=1e-12)
    A = log.ideal_maps(0.5)
    np.testing.assert_allclose(A, np.broadcast_to(np.diag([2.0, 1.0]), A.shape), atol=1e-12)


def test_log_stretch_refuses_inverted_keys():
    P, F = grid_mesh(2, 2)
    Q = P * [-1.0, 1.0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MirrorWarning)
        with pytest.raises(ArrayError, match="key 1 has 8 inverted"):
            KeyframeInterpolator(P, F, [(0, P), (1, Q)], stretch="log")


def test_with_keys_shares_the_factorization(grid):
    P, F, keys = grid
    seq = KeyframeInterpolator(P, F, [(0, P), (1, keys[0])], anchor=3)
    other = seq.with_keys([(0, P), (0.5, keys[1], "easeOutSine"), (2, keys[2])], interpolation="smooth")
    fresh = KeyframeInterpolator(P, F, [(0, P), (0.5, keys[1], "easeOutSine"), (2, keys[2])],
                                 interpolation="smooth", anchor=3)
    assert other._factor is seq._factor
    assert seq.times.tolist() == [0.0, 1.0]
    for t in (0.2, 0.9, 1.7):
        np.testing.assert_allclose(other.at(t), fresh.at(t), atol=1e-13)


def test_with_keys_of_a_linear_sequence_measures_against_its_own_keys(grid):
    P, F, keys = grid
    seq = KeyframeInterpolator(P, F, [(0, P), (1, keys[0])], method="linear")
    seq.distortion(seq.at(0.5), 0.5)  # builds the ideal maps of the first keys
    other = seq.with_keys([(0, P), (1, keys[1])])
    fresh = KeyframeInterpolator(P, F, [(0, P), (1, keys[1])], method="linear")
    X = other.at(0.5)
    np.testing.assert_allclose(other.distortion(X, 0.5).measure("deviation"),
                               fresh.distortion(X, 0.5).measure("deviation"), atol=1e-12)


def test_a_linear_sequence_has_no_anchor(grid):
    P, F, keys = grid
    seq = KeyframeInterpolator(P, F, [(0, P), (1, keys[0])], method="linear")
    assert seq.anchor is None
    with pytest.raises(ArrayError, match="set_anchor needs method='arap'"):
        seq.set_anchor(0)
    with pytest.raises(ArrayError, match="anchor_points needs method='arap'"):
        seq.anchor_points(0.5)


def test_frame_times():
    P, F = grid_mesh(2, 2)
    seq = KeyframeInterpolator(P, F, [(0.5, P), (1.0, P), (2.5, P)], method="linear")
    assert seq.frame_times(frames=5).tolist() == [0.5, 1.0, 1.5, 2.0, 2.5]
    times = seq.frame_times(fps=10)
    assert len(times) == 21 and times[0] == 0.5 and times[-1] == 2.5
    assert (seq.start_time, seq.end_time, seq.duration) == (0.5, 2.5, 2.0)


def test_outside_the_keys_frames_continue_the_end_segments(grid):
    P, F, keys = grid
    seq = KeyframeInterpolator(P, F, [(0, P), (1, keys[0]), (2, keys[1])], method="linear", interpolation="smooth")
    np.testing.assert_allclose(seq.at(-0.5), P - 0.5 * (keys[0] - P), atol=1e-12)
    np.testing.assert_allclose(seq.at(3.0), keys[1] + (keys[1] - keys[0]), atol=1e-12)


# --- errors --------------------------------------------------------------------------

@pytest.mark.parametrize("keys, message", [
    (lambda P: [(0.0, P), (1.0, P), (0.5, P)], "keys[2].time: must be greater than keys[1].time (1.0), got 0.5"),
    (lambda P: [(0.0, P)], "a sequence needs at least 2 keys, got 1"),
    (lambda P: [(0.0, P), (float("inf"), P)], "keys[1].time: must be finite, got inf"),
    (lambda P: [(0.0, P), ("1", P)], "keys[1].time: must be a real number, got '1'"),
    (lambda P: [(0.0, P), (1.0, P[:-1])], "keys[1].pose must have shape (9, 2) to match the start pose, got (8, 2)"),
    (lambda P: [(0.0, P), (1.0, P, "bounce")], "keys[1].easing: unknown easing 'bounce'"),
    (lambda P: [(0.0, P), (1.0,)], "keys[1]: expected (time, pose) or (time, pose, easing)"),
])
def test_bad_keys_name_the_key(keys, message):
    P, F = grid_mesh(2, 2)
    with pytest.raises(ArrayError) as info:
        KeyframeInterpolator(P, F, keys(P))
    assert str(info.value).startswith(message)


@pytest.mark.parametrize("options, message", [
    ({"interpolation": "cubic"}, "interpolation must be one of piecewise, smooth; got 'cubic'"),
    ({"stretch": "exp"}, "stretch must be one of linear, log; got 'exp'"),
    ({"method": "spline"}, "method must be one of linear, arap; got 'spline'"),
    ({"turns": [1, 2]}, "turns must be one integer or one per segment (1), got 2"),
    ({"turns": 1.5}, "turns must be an integer >= -1000000 and <= 1000000; got 1.5"),
])
def test_bad_options(options, message):
    P, F = grid_mesh(2, 2)
    with pytest.raises(ArrayError) as info:
        KeyframeInterpolator(P, F, [(0, P), (1, P)], **options)
    assert str(info.value) == message


def test_a_time_too_far_outside_is_refused(grid):
    P, F, keys = grid
    seq = KeyframeInterpolator(P, F, [(0, P), (1, keys[0])])
    with pytest.raises(ArrayError, match="too far outside the keys' times"):
        seq.at(1e300)


def test_a_mirrored_key_warns_naming_it():
    P, F = grid_mesh(2, 2)
    with pytest.warns(MirrorWarning, match="key 2's pose is a mirror image"):
        KeyframeInterpolator(P, F, [(0, P), (1, P), (2, P * [-1.0, 1.0])])

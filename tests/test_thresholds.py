"""Every threshold of the solvers, tested on both sides (and on it, where it says which side it is on).

Each test is a tiny analytic case: a one-line change of a comparison or a
constant (``<=`` to ``<``, 0.5 to 0.6) makes one of them fail.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import shapeinterp.core.arap_system as arap_system
import shapeinterp.core.deform as deform
from shapeinterp.core import (
    ARAPDeformer,
    ARAPInterpolator,
    ArrayError,
    ConditionWarning,
    DegenerateTriangleError,
    KeyframeInterpolator,
    LinearInterpolator,
    MirrorWarning,
)
from shapeinterp.core.deform_update import CorrectedFactor
from shapeinterp.core.distortion import frame_distortion
from shapeinterp.core.geometry import flipped_triangles
from shapeinterp.core.mesh import MAX_COORDINATE, as_vertices, check_start_triangles, first_bad_row
from shapeinterp.core.pose import MIRROR_FRACTION, detect_mirror
from shapeinterp.core.solvers import AUTO_CHOLESPY_MIN, factor
from shapeinterp.core.times import MAX_SAMPLES, MAX_TURNS

from .meshgen import grid_mesh

# Two separate right triangles of areas 0.55 and 0.45 (0.55 of the total is the first).
TWO_P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.1], [2.0, 0.0], [3.0, 0.0], [2.0, 0.9]])
TWO_F = np.array([[0, 1, 2], [3, 4, 5]])


def _reflect(P, vertices):
    Q = P.copy()
    Q[vertices, 1] *= -1.0
    return Q


# --- the mirror of a pose: more than half of the area inverted ---------------------------------

def test_a_pose_with_exactly_half_its_area_inverted_is_not_a_mirror():
    P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [2.0, 0.0], [3.0, 0.0], [2.0, 1.0]])
    flip, fraction = detect_mirror(P, _reflect(P, [0, 1, 2]), TWO_F)
    assert fraction == 0.5 and flip is None  # "more than half": half is not


def test_a_pose_with_a_little_more_than_half_inverted_is_a_mirror():
    flip, fraction = detect_mirror(TWO_P, _reflect(TWO_P, [0, 1, 2]), TWO_F)
    assert fraction == pytest.approx(0.55) and flip in ("flip-x", "flip-y")
    flip, fraction = detect_mirror(TWO_P, _reflect(TWO_P, [3, 4, 5]), TWO_F)  # the smaller one: 0.45
    assert fraction == pytest.approx(0.45) and flip is None


def test_the_mirror_fraction_is_one_half():
    assert MIRROR_FRACTION == 0.5


def test_the_interpolators_warn_of_a_mirror_only_above_half():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ARAPInterpolator(TWO_P, _reflect(TWO_P, [3, 4, 5]), TWO_F)
        KeyframeInterpolator(TWO_P, TWO_F, [(0, TWO_P), (1, _reflect(TWO_P, [3, 4, 5]))])
    assert not [w for w in caught if issubclass(w.category, MirrorWarning)]
    with pytest.warns(MirrorWarning, match="55%"):
        ARAPInterpolator(TWO_P, _reflect(TWO_P, [0, 1, 2]), TWO_F)
    with pytest.warns(MirrorWarning, match="key 1's pose is a mirror image"):
        KeyframeInterpolator(TWO_P, TWO_F, [(0, TWO_P), (1, _reflect(TWO_P, [0, 1, 2]))])


# --- inverted and degenerate triangles: a zero determinant counts ------------------------------

@pytest.mark.parametrize("d, inverted", [(-1e-300, True), (0.0, True), (1e-300, False), (1.0, False)])
def test_distortion_counts_a_zero_determinant_as_inverted(d, inverted):
    J = np.array([[[1.0, 0.0], [0.0, d]]])
    result = frame_distortion(J, np.eye(2)[None])
    assert result.area_ratio[0] == d and bool(result.inverted[0]) is inverted


@pytest.mark.parametrize("y, flipped", [(-1.0, [0]), (0.0, [0]), (1e-300, []), (1.0, [])])
def test_flipped_triangles_include_a_collapsed_one(y, flipped):
    P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    Q = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, y]])  # y = 0: exactly on the first edge
    assert flipped_triangles(P, Q, np.array([[0, 1, 2]])).tolist() == flipped


def test_a_frame_with_a_collapsed_triangle_reports_it_inverted():
    P, F = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 2]])
    Q = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.0]])
    lin = LinearInterpolator(P, Q, F)
    assert lin.distortion(lin.at(1.0), 1.0).inverted.tolist() == [True]
    assert lin.distortion(lin.at(0.5), 0.5).inverted.tolist() == [False]


# --- coordinates and rest areas -----------------------------------------------------------------

def test_coordinates_up_to_the_limit_are_accepted_and_beyond_refused():
    assert first_bad_row(np.array([[MAX_COORDINATE, -MAX_COORDINATE]])) is None
    assert first_bad_row(np.array([[0.0, 0.0], [np.nextafter(MAX_COORDINATE, np.inf), 0.0]])) == 1
    as_vertices([[MAX_COORDINATE, 0.0]])
    with pytest.raises(ArrayError, match="row 0 has a coordinate beyond"):
        as_vertices([[-np.nextafter(MAX_COORDINATE, np.inf), 0.0]])


@pytest.mark.parametrize("height, degenerate", [(0.0, True), (2e-14, True), (8e-14, False), (1.0, False)])
def test_rest_triangles_of_relative_area_1e_14_or_less_are_refused(height, degenerate):
    # The triangle (0, 0), (0.5, 0), (0, h), of area h / 4, in a box of diagonal 1 (fixed by a second
    # triangle): refused at most 1e-14 of the diagonal squared, so h = 4e-14 is the limit.
    P = np.array([[0.0, 0.0], [0.5, 0.0], [0.0, height], [0.6, 0.0], [0.6, 0.8], [0.0, 0.8]])
    F = np.array([[0, 1, 2], [3, 4, 5]])
    if degenerate:
        with pytest.raises(DegenerateTriangleError, match="triangle 1 "):
            check_start_triangles(P, F)
    else:
        assert check_start_triangles(P, F)[0] > 0


# --- integer ranges ------------------------------------------------------------------------------

def test_turns_and_samples_reach_their_limits_and_no_further():
    P, F = grid_mesh(1, 1)
    LinearInterpolator(P, P, F, turns=MAX_TURNS)
    LinearInterpolator(P, P, F, turns=-MAX_TURNS)
    for turns in (MAX_TURNS + 1, -MAX_TURNS - 1):
        with pytest.raises(ArrayError, match="turns must be an integer"):
            LinearInterpolator(P, P, F, turns=turns)
    lin = LinearInterpolator(P, P + 1.0, F)
    assert len(lin.distortion_summary(2).t) == 2
    for samples in (1, MAX_SAMPLES + 1):
        with pytest.raises(ArrayError, match="samples must be an integer >= 2 and <= 1000000"):
            lin.distortion_summary(samples)


# --- times beyond the frames' coordinate limit ---------------------------------------------------

def test_a_two_pose_interpolator_takes_times_up_to_max_time():
    P, F = grid_mesh(1, 1)
    lin = LinearInterpolator(P, P + [1.0, 0.0], F)
    assert lin.max_time == MAX_COORDINATE
    lin.at(lin.max_time)
    lin.at(-lin.max_time)
    with pytest.raises(ArrayError, match="too far outside"):
        lin.at(np.nextafter(lin.max_time, np.inf))


@pytest.mark.parametrize("method", ["linear", "arap"])
def test_a_sequence_takes_times_from_min_time_to_max_time(method):
    P, F = grid_mesh(1, 1)
    seq = KeyframeInterpolator(P, F, [(0.0, P), (1.0, P + [1.0, 0.0]), (3.0, P)], method=method)
    assert seq.min_time < 0 < 3 < seq.max_time < np.inf
    for time in (seq.min_time, seq.max_time):
        seq.at(time)
    for time in (np.nextafter(seq.min_time, -np.inf) * (1 + 1e-12), seq.max_time * (1 + 1e-12)):
        with pytest.raises(ArrayError, match="too far outside the keys' times"):
            seq.at(time)


def test_a_sequence_that_does_not_move_takes_any_time():
    P, F = grid_mesh(1, 1)
    seq = KeyframeInterpolator(P, F, [(0.0, P), (1.0, P)], method="linear")
    assert (seq.min_time, seq.max_time) == (-np.inf, np.inf)
    seq.at(1e300)


# --- the solver's choices -------------------------------------------------------------------------

def test_the_helper_thread_starts_at_parallel_min_triangles(monkeypatch):
    P, F = grid_mesh(2, 2)  # 8 triangles
    Q = P * [1.0, 1.5]
    monkeypatch.setattr(arap_system, "free_cpus", lambda: 2)
    monkeypatch.setattr(arap_system, "PARALLEL_MIN_TRIANGLES", len(F))
    assert ARAPInterpolator(P, Q, F).threads == 2
    assert KeyframeInterpolator(P, F, [(0, P), (1, Q)]).threads == 2
    monkeypatch.setattr(arap_system, "PARALLEL_MIN_TRIANGLES", len(F) + 1)
    assert ARAPInterpolator(P, Q, F).threads == 1
    monkeypatch.setattr(arap_system, "PARALLEL_MIN_TRIANGLES", len(F))
    monkeypatch.setattr(arap_system, "free_cpus", lambda: 1)
    assert ARAPInterpolator(P, Q, F).threads == 1


def test_a_condition_warning_above_condition_warn_only(monkeypatch):
    P, F = grid_mesh(2, 2)
    condition = ARAPInterpolator(P, P, F).condition
    monkeypatch.setattr(arap_system, "CONDITION_WARN", condition)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConditionWarning)
        ARAPInterpolator(P, P, F)  # at the estimate: no warning
    monkeypatch.setattr(arap_system, "CONDITION_WARN", np.nextafter(condition, 0))
    with pytest.warns(ConditionWarning):
        ARAPInterpolator(P, P, F)


def test_auto_takes_cholespy_from_auto_cholespy_min_unknowns(monkeypatch):
    import shapeinterp.core.solvers as solvers

    import scipy.sparse as sp
    L = sp.identity(6, format="coo")
    monkeypatch.setattr(solvers, "AUTO_CHOLESPY_MIN", 6)
    big = factor(L, "auto")
    monkeypatch.setattr(solvers, "AUTO_CHOLESPY_MIN", 7)
    small = factor(L, "auto")
    assert type(big) is type(factor(L, "cholespy")) and type(small) is not type(big)
    assert AUTO_CHOLESPY_MIN == 20_000


# --- the deformer ---------------------------------------------------------------------------------

def test_with_handles_corrects_up_to_update_max_vertices(monkeypatch):
    P, F = grid_mesh(4, 4)
    base = ARAPDeformer(P, F, [0, 24])
    monkeypatch.setattr(deform, "UPDATE_MAX_VERTICES", 2)
    two = base.with_handles([0, 24, 6, 7], update=True)  # two vertices held more
    assert isinstance(two._factor, CorrectedFactor)
    three = base.with_handles([0, 24, 6, 7, 8], update=True)  # three: factored anew
    assert not isinstance(three._factor, CorrectedFactor)
    same = base.with_handles([0, 24], update=True)
    assert same._factor is base._factor


def test_solve_stops_once_the_change_is_at_most_tol():
    P, F = grid_mesh(3, 3)
    deformer = ARAPDeformer(P, F, [0, 15])
    targets = deformer.anchors + [[0.0, 0.0], [0.3, 0.2]]
    steps = [deformer.solve(targets, iterations=k, tol=0.0) for k in (1, 2, 3)]
    # With tol exactly the change of iteration 2, it stops after iteration 2 and has converged.
    at = deformer.solve(targets, iterations=3, tol=steps[1].change)
    assert at.iterations == 2 and at.converged
    below = deformer.solve(targets, iterations=3, tol=np.nextafter(steps[1].change, 0))
    assert below.iterations == 3 and below.change == steps[2].change


# --- log stretch: every key's triangles strictly un-inverted -------------------------------------

@pytest.mark.parametrize("y, refused", [(-1.0, True), (0.0, True), (1e-3, False)])
def test_log_stretch_refuses_a_key_with_a_collapsed_triangle(y, refused):
    P, F = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 2]])
    Q = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, y]])  # y = 0: S = diag(1, 0), its smaller eigenvalue exactly 0

    def make():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MirrorWarning)  # y = -1 is a mirror image too
            return KeyframeInterpolator(P, F, [(0, P), (1, Q)], stretch="log")

    if refused:
        with pytest.raises(ArrayError, match="key 1 has 1 inverted or collapsed triangles"):
            make()
    else:
        assert np.isfinite(make().at(0.5)).all()


# --- easing: a cubic Bezier's x1 and x2 within [0, 1] --------------------------------------------

@pytest.mark.parametrize("x", [0.0, 1.0])
def test_a_bezier_easing_takes_x_at_the_ends_of_0_1(x):
    from shapeinterp.core.easing import parse_easing

    assert parse_easing([x, 0.2, 1.0 - x, 0.8]).name == "bezier"


@pytest.mark.parametrize("x", [-1e-12, 1.0 + 1e-12])
def test_a_bezier_easing_refuses_x_outside_0_1(x):
    from shapeinterp.core.easing import parse_easing

    with pytest.raises(ArrayError, match=r"x1 and x2 in \[0, 1\]"):
        parse_easing([0.5, 0.2, x, 0.8])
    with pytest.raises(ArrayError, match=r"x1 and x2 in \[0, 1\]"):
        parse_easing([x, 0.2, 0.5, 0.8])

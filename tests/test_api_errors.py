"""Every bad argument to the interpolators raises a core error with a clear message."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import ARAPInterpolator, ArrayError, LinearInterpolator

P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
F = np.array([[0, 1, 2], [1, 3, 2]])
Q = P @ np.array([[0.0, -1.0], [1.0, 0.0]]).T


def arap(**options):
    return ARAPInterpolator(P, Q, F, **options)


BAD_CALLS = {
    "anchor=1.0": (lambda: arap(anchor=1.0), "anchor must be"),
    "anchor=float64(3)": (lambda: arap(anchor=np.float64(3)), "anchor must be"),
    "anchor=()": (lambda: arap(anchor=()), "empty sequence"),
    "set_anchor(1.5)": (lambda: arap().set_anchor(1.5), "anchor must be"),
    "set_anchor(array(3))": (lambda: arap().set_anchor(np.array(3)), "anchor must be"),
    "at(10**400)": (lambda: arap().at(10**400), "t must be"),
    "linear at(10**400)": (lambda: LinearInterpolator(P, Q).at(10**400), "t must be"),
    "at('x')": (lambda: arap().at("x"), "t must be a real number"),
    "at('0.5')": (lambda: arap().at("0.5"), "t must be a real number"),
    "at(complex)": (lambda: arap().at(0.5 + 1j), "t must be a real number"),
    "at(complex128)": (lambda: arap().at(np.complex128(0.5)), "t must be a real number"),
    "at(nan)": (lambda: arap().at(float("nan")), "t must be finite"),
    "at(1e307)": (lambda: arap().at(1e307), r"t = 1e\+307 is too far outside \[0, 1\].*\|t\| <= "),
    "linear at(-1e307)": (lambda: LinearInterpolator(P, Q).at(-1e307), r"too far outside \[0, 1\]"),
    "anchor_points(1e307)": (lambda: arap().anchor_points(1e307), "too far outside"),
    "distortion at 1e307": (lambda: arap().distortion(P, 1e307), "too far outside"),
    "turns='abc'": (lambda: arap(turns="abc"), "turns must be an integer"),
    "turns=nan": (lambda: arap(turns=float("nan")), "turns must be an integer"),
    "turns=1.7": (lambda: arap(turns=1.7), "turns must be an integer"),
    "turns=2.0": (lambda: arap(turns=2.0), "turns must be an integer"),
    "turns=True": (lambda: arap(turns=True), "turns must be an integer"),
    "turns=10**400": (lambda: arap(turns=10**400), "turns must be"),
    "linear turns=1.7": (lambda: LinearInterpolator(P, Q, F, turns=1.7), "turns must be an integer"),
    "distortion_summary('x')": (lambda: arap().distortion_summary("x"), "samples must be an integer"),
    "samples=2.5": (lambda: arap().distortion_summary(samples=2.5), "samples must be an integer"),
    "samples=1": (lambda: arap().distortion_summary(samples=1), "samples must be an integer >= 2 and <= [0-9]+; got 1"),
    "samples=10**400": (lambda: arap().distortion_summary(samples=10**400), "samples must be an integer >= 2 and <= [0-9]+; got 1000"),
    "complex P": (lambda: ARAPInterpolator(P + 0j, Q, F), "P must be real"),
    "complex Q": (lambda: LinearInterpolator(P, Q.astype(np.complex64)), "Q must be real"),
    "complex X": (lambda: arap().distortion(P + 1j, 0.5), "X must be real"),
    "text P": (lambda: ARAPInterpolator(P.astype(str), Q, F), "P must be"),
    "threads=1.0": (lambda: arap(threads=1.0), "threads must be one of None, 1, 2; got 1.0"),
}


@pytest.mark.parametrize("name", BAD_CALLS)
def test_bad_argument_raises_a_core_error(name):
    call, match = BAD_CALLS[name]
    with pytest.raises(ArrayError, match=match) as info:
        call()
    assert isinstance(info.value, core.ShapeInterpError)
    assert info.value.__cause__ is None or isinstance(info.value.__cause__, core.ShapeInterpError)


def _sequence(**options):
    return core.KeyframeInterpolator(P, F, [(0.0, P), (1.0, Q)], **options)


#: One message for every bad option of the solvers: the parameter, what is allowed, the value given.
BAD_OPTIONS = {
    "weights": (lambda: arap(weights="cot"), "weights must be one of uniform, area; got 'cot'"),
    "threads": (lambda: arap(threads=3), "threads must be one of None, 1, 2; got 3"),
    "threads=True": (lambda: arap(threads=True), "threads must be one of None, 1, 2; got True"),
    "solver": (lambda: arap(solver="dense"), "solver must be one of auto, cholespy, splu, splu-symmetric; got 'dense'"),
    "method": (lambda: core.interpolate_frame(P, Q, F, 0.5, method="rigid"),
               "method must be one of linear, arap; got 'rigid'"),
    "sequence method": (lambda: _sequence(method="rigid"), "method must be one of linear, arap; got 'rigid'"),
    "interpolation": (lambda: _sequence(interpolation="cubic"),
                      "interpolation must be one of piecewise, smooth; got 'cubic'"),
    "stretch": (lambda: _sequence(stretch="exp"), "stretch must be one of linear, log; got 'exp'"),
    "fps": (lambda: _sequence().frame_times(fps=0), "fps must be a finite number > 0; got 0"),
    "frames": (lambda: _sequence().frame_times(frames=1), "frames must be an integer >= 2 and <= 1000000; got 1"),
    "deformer weights": (lambda: core.ARAPDeformer(P, F, [0, 3], weights="cot"),
                         "weights must be one of uniform, area; got 'cot'"),
    "tol": (lambda: core.ARAPDeformer(P, F, [0, 3]).solve(P[[0, 3]], tol=-1.0),
            "tol must be a finite number >= 0; got -1.0"),
    "iterations": (lambda: core.ARAPDeformer(P, F, [0, 3]).solve(P[[0, 3]], iterations=-1),
                   "iterations must be an integer >= 0 and <= 1000000; got -1"),
    "mirror": (lambda: core.load_pose("never-read.txt", core.Mesh.from_arrays(P, F), mirror="up"),
               "mirror must be one of auto, never, flip-y, flip-x; got 'up'"),
    "measure": (lambda: core.measure_info("size"), "measure must be one of deviation, conformal, area_ratio; "
                                                   "got 'size'"),
}


@pytest.mark.parametrize("name", BAD_OPTIONS)
def test_a_bad_option_names_the_parameter_the_value_and_what_is_allowed(name):
    call, message = BAD_OPTIONS[name]
    with pytest.raises(core.OptionError) as info:
        call()
    assert str(info.value) == message
    assert isinstance(info.value, ArrayError) and isinstance(info.value, ValueError)


def test_none_anchor_is_the_default_anchor():
    interp = arap(anchor=None)
    assert interp.anchor == 0
    interp.set_anchor("centroid")
    interp.set_anchor(None)
    assert interp.anchor == 0


GOOD_INTEGERS = [np.int64(1), np.int32(1), np.uint8(1), 1]


@pytest.mark.parametrize("one", GOOD_INTEGERS, ids=lambda v: type(v).__name__)
def test_numpy_integers_are_accepted_wherever_an_int_is(one):
    interp = arap(anchor=one, turns=one, threads=one)
    assert interp.anchor == 1 and interp.turns == 1 and interp.threads == 1
    interp.set_anchor(one)
    assert np.array_equal(interp.at(one), Q) and np.array_equal(interp.at(np.array(one)), Q)
    assert len(interp.distortion_summary(samples=one + 1).t) == 2
    assert np.array_equal(LinearInterpolator(P, Q, F, turns=one).at(one), Q)


def test_largest_usable_time_is_accepted_and_gives_finite_frames():
    interp = arap()
    X = interp.at(interp.max_time)
    assert np.isfinite(X).all() and np.abs(X).max() <= 10 * core.MAX_COORDINATE
    assert np.isfinite(interp.at(-interp.max_time)).all()
    assert LinearInterpolator(P, P).max_time == np.inf


@pytest.mark.parametrize("make", [lambda P_, Q_, F_: ARAPInterpolator(P_, Q_, F_),
                                  lambda P_, Q_, F_: LinearInterpolator(P_, Q_, F_)], ids=["arap", "linear"])
def test_constructor_copies_its_inputs(make):
    # Before: linear frames (and ARAP's unused vertices) followed the caller's arrays.
    P_ = np.concatenate([P, [[5.0, 5.0]]])  # vertex 4 is used by no triangle
    Q_ = np.concatenate([Q, [[6.0, 6.0]]])
    F_ = F.copy()
    interp = make(P_, Q_, F_)
    before = [interp.at(t) for t in (0.0, 0.5, 1.0)]
    d_before = interp.distortion(before[1], 0.5).deviation
    P_ += 3.0
    Q_ *= 2.0
    F_[:] = F_[:, [0, 2, 1]]
    after = [interp.at(t) for t in (0.0, 0.5, 1.0)]
    for X, Y in zip(before, after):
        assert np.array_equal(X, Y)
    assert np.array_equal(interp.distortion(before[1], 0.5).deviation, d_before)

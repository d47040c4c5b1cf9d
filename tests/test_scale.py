"""Results do not depend on units: the same mesh at any scale and position
gives the same frames and measures (the solver works in a unit box)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from shapeinterp import core
from shapeinterp.core import ARAPInterpolator, LinearInterpolator
from tests import meshgen as mg

pytestmark = pytest.mark.timeout(120)

TIMES = (0.0, 0.3, 0.5, 0.9, 1.0, 1.7, -0.4)
P0, Q0, F0 = mg.bent_bar(nx=16, ny=3, turn=0.75 * math.pi)
SIZE0 = mg.scale(P0, Q0)


def placed(V, s, c):
    return V * s + c


def frames(interp):
    return [interp.at(t) for t in TIMES]


def relative_error(X, Y, size):
    return float(np.abs(np.asarray(X) - np.asarray(Y)).max() / size)


REFERENCE = {
    "arap": frames(ARAPInterpolator(P0, Q0, F0)),
    "arap-area": frames(ARAPInterpolator(P0, Q0, F0, weights="area", anchor="centroid")),
    "linear": frames(LinearInterpolator(P0, Q0, F0)),
}
REFERENCE_DISTORTION = [ARAPInterpolator(P0, Q0, F0).distortion(X, t) for X, t in zip(REFERENCE["arap"], TIMES)]


@mg.profile(60)
@given(exponent=st.floats(-300, 148), shift=st.tuples(st.floats(-10, 10), st.floats(-10, 10)))
def test_frames_and_measures_are_the_same_at_every_scale(exponent, shift):
    # Before: below about 1e-154 every frame was 0 or the factorization was singular
    # (1e-140..1e140, the range asked for, held already; the readers accept more).
    s = 10.0**exponent
    c = np.array(shift) * SIZE0 * s
    P, Q = placed(P0, s, c), placed(Q0, s, c)
    size = SIZE0 * s
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow, no singular factor, no ill-conditioning at any scale
        arap = ARAPInterpolator(P, Q, F0)
        arap_area = ARAPInterpolator(P, Q, F0, weights="area", anchor="centroid")
        linear = LinearInterpolator(P, Q, F0)
        for name, interp in (("arap", arap), ("arap-area", arap_area), ("linear", linear)):
            for X, ref in zip(frames(interp), REFERENCE[name]):
                assert relative_error(X, placed(ref, s, c), size) <= 1e-12, name
        for X, t, ref in zip(REFERENCE["arap"], TIMES, REFERENCE_DISTORTION):
            got = arap.distortion(placed(X, s, c), t)
            for measure in core.MEASURES:
                a, b = got.measure(measure), ref.measure(measure)
                assert np.allclose(a, b, rtol=1e-9, atol=1e-9), measure
            assert np.array_equal(got.inverted, ref.inverted)


@pytest.mark.parametrize("s", [1e-155, 1e-200, 1e-300, 1e150 / 8])
def test_one_tiny_or_huge_triangle_turns_like_a_unit_one(s):
    # Before: at 1e-155 every frame was (0, 0).
    P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    Q = P @ mg.rotation(math.pi / 2).T
    ref = ARAPInterpolator(P, Q, [[0, 1, 2]]).at(0.5)
    X = ARAPInterpolator(P * s, Q * s, [[0, 1, 2]]).at(0.5)
    assert relative_error(X, ref * s, s) <= 1e-12


def test_tiny_disc_factors_without_warnings():
    # Before: RuntimeError: Factor is exactly singular, after six RuntimeWarnings.
    angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles)], 1)
    P = np.concatenate([[[0.0, 0.0]], ring])
    F = np.stack([np.zeros(24, int), 1 + np.arange(24), 1 + (np.arange(24) + 1) % 24], 1)
    Q = P @ mg.rotation(1.0).T + [0.5, 0.0]
    ref = ARAPInterpolator(P, Q, F).at(0.4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for solver in ("splu", "cholespy"):
            X = ARAPInterpolator(P * 1e-155, Q * 1e-155, F, solver=solver).at(0.4)
            assert relative_error(X, ref * 1e-155, 2e-155) <= 1e-12

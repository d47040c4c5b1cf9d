"""One factory, two sequence classes, one protocol: KeyframeInterpolator makes PiecewiseSequence or SmoothSequence."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from shapeinterp.core import (
    ARAPInterpolator,
    Interpolator,
    KeyframeInterpolator,
    LinearInterpolator,
    Mesh,
    OptionError,
    PiecewiseSequence,
    SmoothSequence,
)

from .meshgen import grid_mesh, smooth_pose


@pytest.fixture(scope="module")
def keyed():
    P, F = grid_mesh(5, 3, 2.0, 1.0, jitter=0.2, rng=7)
    poses = [smooth_pose(P, k, angle=0.5 * k, bend=0.4) for k in (1, 2, 3)]
    return P, F, [(0.0, poses[0]), (1.0, poses[1], "easeInOutSine"), (2.5, poses[2])]


@pytest.mark.parametrize("interpolation, cls", [("piecewise", PiecewiseSequence), ("smooth", SmoothSequence)])
@pytest.mark.parametrize("method", ["arap", "linear"])
def test_the_factory_makes_the_class_of_the_interpolation(keyed, interpolation, cls, method):
    P, F, keys = keyed
    by_keyword = KeyframeInterpolator(P, F, keys, method=method, interpolation=interpolation)
    by_position = KeyframeInterpolator(P, F, keys, method, interpolation)
    direct = cls(P, F, keys, method=method)
    for seq in (by_keyword, by_position, direct):
        assert type(seq) is cls and isinstance(seq, KeyframeInterpolator) and isinstance(seq, Interpolator)
        assert seq.interpolation == interpolation and seq.method == method
        for t in (0.3, 1.7, 2.2):
            np.testing.assert_array_equal(seq.at(t), by_keyword.at(t))


def test_the_default_is_piecewise(keyed):
    P, F, keys = keyed
    assert type(KeyframeInterpolator(P, F, keys)) is PiecewiseSequence


def test_the_two_classes_differ_between_keys_and_agree_on_them(keyed):
    P, F, keys = keyed
    piecewise, smooth = (KeyframeInterpolator(P, F, keys, interpolation=i) for i in ("piecewise", "smooth"))
    assert np.abs(piecewise.at(1.7) - smooth.at(1.7)).max() > 1e-3
    for key in keys:
        np.testing.assert_array_equal(piecewise.at(key[0]), smooth.at(key[0]))


def test_a_class_refuses_the_other_interpolation(keyed):
    P, F, keys = keyed
    with pytest.raises(OptionError, match="PiecewiseSequence is the 'piecewise' interpolation, got "
                                          "interpolation='smooth'"):
        PiecewiseSequence(P, F, keys, interpolation="smooth")
    with pytest.raises(OptionError, match="interpolation must be one of piecewise, smooth; got 'cubic'"):
        SmoothSequence(P, F, keys, interpolation="cubic")
    with pytest.raises(OptionError, match="interpolation must be one of piecewise, smooth; got 'cubic'"):
        KeyframeInterpolator(P, F, keys, "arap", "cubic")


@pytest.mark.parametrize("start, other", [("piecewise", "smooth"), ("smooth", "piecewise")])
def test_with_keys_switches_the_class_and_keeps_the_factorization(keyed, start, other):
    P, F, keys = keyed
    seq = KeyframeInterpolator(P, F, keys, interpolation=start, anchor="centroid")
    switched = seq.with_keys(interpolation=other)
    fresh = KeyframeInterpolator(P, F, keys, interpolation=other, anchor="centroid")
    assert type(switched) is type(fresh) and switched._factor is seq._factor
    assert type(seq.with_keys(keys[:2])) is type(seq)  # None keeps the class
    for t in (0.4, 1.3, 2.4, 3.0):
        assert np.abs(switched.at(t) - fresh.at(t)).max() <= 1e-12
    assert type(seq).__name__ == {"piecewise": "PiecewiseSequence", "smooth": "SmoothSequence"}[start]


def test_a_copy_keeps_its_class(keyed):
    P, F, keys = keyed
    seq = KeyframeInterpolator(P, F, keys, interpolation="smooth")
    assert type(copy.copy(seq)) is SmoothSequence


def test_every_interpolator_follows_the_protocol(keyed):
    P, F, keys = keyed
    Q = keys[1][1]
    mesh = Mesh.from_arrays(P, F)
    for interp in (LinearInterpolator(P, Q, F), ARAPInterpolator(mesh, Q), KeyframeInterpolator(mesh, None, keys)):
        assert isinstance(interp, Interpolator)
        assert interp.max_time > 1.0 and interp.method in ("linear", "arap")
        X = interp.at(0.5)
        assert interp.distortion(X, 0.5).deviation.shape == (len(F),)
    assert not isinstance(object(), Interpolator)

"""The distortion measures' table: names, labels, scales and ideal values."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import MEASURE_INFO, MEASURES, ArrayError, Measure, measure_info
from shapeinterp.core.distortion import frame_distortion
from shapeinterp.core.geometry import triangle_maps

#: A unit square split in two, and that square turned by 30 degrees and moved.
SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
FACES = np.array([[0, 1, 2], [0, 2, 3]])
ROTATION = np.array([[math.cos(math.pi / 6), -math.sin(math.pi / 6)], [math.sin(math.pi / 6), math.cos(math.pi / 6)]])


def test_table_names_are_the_distortion_fields():
    fields = [f.name for f in dataclasses.fields(core.Distortion) if f.name != "inverted"]
    assert list(MEASURE_INFO) == fields == list(MEASURES)
    assert all(MEASURE_INFO[name].name == name for name in MEASURE_INFO)
    assert isinstance(MEASURES, tuple)


def test_table_values():
    assert [(m.label, m.symbol, m.scale, m.ideal) for m in MEASURE_INFO.values()] == [
        ("deviation", "|J - A(t)| / |A(t)|", "linear", 0.0),
        ("conformal", "s1 / s2", "log", 1.0),
        ("area ratio", "det J", "log-diverging", 1.0),
    ]
    assert measure_info("area_ratio").title == "area ratio det J"
    assert measure_info("deviation").title == "deviation |J - A(t)| / |A(t)|"
    for m in MEASURE_INFO.values():
        assert m.description and "\n" not in m.description
        assert m.scale in core.distortion.SCALES
    with pytest.raises(dataclasses.FrozenInstanceError):
        MEASURE_INFO["deviation"].label = "x"


@pytest.mark.parametrize("end", ["identity", "rotation"])
def test_ideal_is_what_a_rigid_frame_gives(end):
    """The identity map, or a rotation with A(t) the same rotation, gives every measure its ideal value."""
    R = np.eye(2) if end == "identity" else ROTATION
    X = SQUARE @ R.T + [3.0, -2.0]
    J = triangle_maps(SQUARE, X, FACES)
    A = np.broadcast_to(R, J.shape).copy()
    d = frame_distortion(J, A)
    for m in MEASURE_INFO.values():
        assert d.measure(m.name) == pytest.approx([m.ideal] * len(FACES), abs=1e-12), m.name
    assert not d.inverted.any()


def test_ideal_through_the_interpolators():
    """A rigid end pose: every ARAP and linear frame is rigid, so its measures are ideal."""
    Q = SQUARE @ ROTATION.T + [1.0, 0.5]
    for interp in (core.ARAPInterpolator(SQUARE, Q, FACES), core.LinearInterpolator(SQUARE, Q, FACES)):
        d = interp.distortion(interp.at(1.0), 1.0)
        for m in MEASURE_INFO.values():
            assert d.measure(m.name) == pytest.approx([m.ideal] * len(FACES), abs=1e-9), (type(interp), m.name)


def test_a_stretch_is_not_ideal():
    """x doubled: the measures move away from their ideal values as their formulas say."""
    J = np.array([[[2.0, 0.0], [0.0, 1.0]]])
    d = frame_distortion(J, np.eye(2)[None])
    assert d.deviation[0] == pytest.approx(1 / math.sqrt(2))
    assert d.conformal[0] == pytest.approx(2.0)
    assert d.area_ratio[0] == pytest.approx(2.0)


@pytest.mark.parametrize("name", ["area", "Deviation", "", "inverted", None, ["deviation"]])
def test_unknown_names_raise(name):
    d = frame_distortion(np.eye(2)[None], np.eye(2)[None])
    for call in (measure_info, d.measure):
        with pytest.raises(ArrayError, match="measure must be one of deviation, conformal, area_ratio; got ") as info:
            call(name)
        assert isinstance(info.value, ValueError)
    assert str(pytest.raises(ArrayError, measure_info, "area").value) == str(
        pytest.raises(ArrayError, d.measure, "area").value)


def test_unknown_scale_raises():
    with pytest.raises(ArrayError, match="scale"):
        Measure("x", "x", "x", "logarithmic", 1.0, "x")


def test_rigidity_distortion_is_the_distortion_against_the_polar_rotation():
    from shapeinterp.core.distortion import frame_distortion, rigidity_distortion
    from shapeinterp.core.geometry import polar_2x2, rotation_matrices

    rng = np.random.default_rng(7)
    J = rng.normal(size=(500, 2, 2))
    J[:3] = 0.0  # no rotation at all: the identity is taken
    J[3] = [[0.0, 1.0], [-1.0, 0.0]]  # a quarter turn
    J[4] = [[-1.0, 0.0], [0.0, 1.0]]  # a reflection (inverted)
    theta, _ = polar_2x2(J)
    want, got = frame_distortion(J, rotation_matrices(theta)), rigidity_distortion(J)
    for name in ("deviation", "conformal", "area_ratio"):
        np.testing.assert_allclose(getattr(got, name), getattr(want, name), rtol=1e-12, atol=1e-14)
    assert np.array_equal(got.inverted, want.inverted) and got.inverted[4]
    turns = rotation_matrices(rng.uniform(-np.pi, np.pi, 200))
    assert rigidity_distortion(turns).deviation.max() < 1e-15  # a rotation is no distortion
    assert np.allclose(rigidity_distortion(2.0 * turns).deviation, 1.0)  # |2R - R| / |R|

"""Exact end frames, ill-conditioned systems and mirror-image end poses of the two-pose ARAP interpolator."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import ARAPInterpolator, LinearInterpolator, read_mesh

from .support.shapes import rot, square_mesh


def sliver_strip(aspect, k=20):
    """A 1-high row of k cells of width 1 and height 1 / aspect, and the row bent gently."""
    xs = np.arange(k + 1.0)
    P = np.concatenate([np.stack([xs, np.zeros_like(xs)], 1), np.stack([xs, np.full_like(xs, 1 / aspect)], 1)])
    a, b = np.arange(k), np.arange(k) + 1
    F = np.concatenate([np.stack([a, b, b + k + 1], 1), np.stack([a, b + k + 1, a + k + 1], 1)])
    angle = 0.05 * P[:, 0]
    Q = np.stack([np.cos(angle) * P[:, 0] - np.sin(angle) * P[:, 1],
                  np.sin(angle) * P[:, 0] + np.cos(angle) * P[:, 1]], 1)
    return P, Q, F


@pytest.mark.filterwarnings("ignore::shapeinterp.core.InputWarning")
@pytest.mark.parametrize("aspect", [1.0, 1e4, 1e7])
@pytest.mark.parametrize("anchor", [None, "centroid", 7])
def test_end_frames_are_the_input_poses_bit_for_bit(aspect, anchor):
    # Before: frame 0 of the 1e7 strip was off by 0.37 of the mesh size, and
    # linear frame 1 (P + (Q - P)) was not Q to the last bit.
    P, Q, F = sliver_strip(aspect)
    Q[3] = [0.321403, 0.5]
    arap = ARAPInterpolator(P, Q, F, anchor=anchor)
    for interp in (arap, LinearInterpolator(P, Q, F)):
        assert np.array_equal(interp.at(0), P) and np.array_equal(interp.at(1.0), Q)
        assert np.array_equal(interp.at(np.float64(1)), Q) and np.array_equal(interp.at(0), P)
    assert np.array_equal(arap.at(1, anchor="centroid"), Q)
    assert arap.at(1)[3, 0] == 0.321403
    X = arap.at(1)
    X[0] = 99.0  # a new array each time
    assert np.array_equal(arap.at(1), Q)


def test_ill_conditioned_system_warns_naming_the_worst_triangles():
    P, Q, F = sliver_strip(1e7)
    with pytest.warns(core.ConditionWarning) as record:
        arap = ARAPInterpolator(P, Q, F)
    message = str(record[0].message)
    assert "ill-conditioned" in message and "condition number about" in message
    assert f"{arap.condition:.1e}" in message
    assert arap.condition > 1e12
    assert record[0].message.triangles == tuple(int(f) for f in record[0].message.triangles)
    assert set(record[0].message.triangles) <= set(range(len(F)))
    assert "triangles " in message and str(record[0].message.triangles[0]) in message
    assert isinstance(record[0].message, core.InputWarning)


@pytest.mark.parametrize("aspect", [1.0, 10.0, 1e3])
def test_well_conditioned_system_does_not_warn(aspect):
    P, Q, F = sliver_strip(aspect)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        arap = ARAPInterpolator(P, Q, F)
    assert 1.0 <= arap.condition < 1e10


def test_condition_estimate_grows_with_the_aspect_ratio():
    conditions = []
    for aspect in (10.0, 100.0, 1000.0):
        conditions.append(ARAPInterpolator(*sliver_strip(aspect)).condition)
    assert conditions[0] < conditions[1] < conditions[2]
    assert conditions[2] > 1e4 * conditions[0] / 10  # about the square of the aspect ratio


def test_mirror_image_end_pose_warns_and_points_to_the_mirror_option():
    V, F = square_mesh(3)
    V = V @ rot(20).T
    Q = V * [1.0, -1.0]  # an exact reflection
    with pytest.warns(core.MirrorWarning) as record:
        ARAPInterpolator(V, Q, F)
    warning = record[0].message
    assert "mirror image" in str(warning) and "undefined" in str(warning)
    assert "mirror='auto'" in str(warning) and "read_pose" in str(warning)
    assert "--mirror auto" in warning.worded("cli")


def test_normal_end_pose_does_not_warn_about_mirrors():
    V, F = square_mesh(3)
    Q = V @ rot(170).T * 1.5
    Q[0] = [3.0, 3.0]  # one folded corner is not a mirror image
    with warnings.catch_warnings():
        warnings.simplefilter("error", core.MirrorWarning)
        ARAPInterpolator(V, Q, F)


@pytest.mark.seed
def test_seed_keyframe_read_with_mirror_never_warns_when_interpolated(seed_dir):
    # Before: no warning, and frames that moved by 0.35-0.54 under a rigid motion of both poses.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        mesh = read_mesh(seed_dir / "man.obj")
        raw = core.load_pose(seed_dir / "keyframe.txt", mesh, mirror="never")
        fixed = core.load_pose(seed_dir / "keyframe.txt", mesh)
    with pytest.warns(core.MirrorWarning, match=r"mirror image.*mirror='auto'"):
        ARAPInterpolator(mesh.vertices, raw.positions, mesh.faces)
    with warnings.catch_warnings():
        warnings.simplefilter("error", core.MirrorWarning)
        ARAPInterpolator(mesh.vertices, fixed.positions, mesh.faces)

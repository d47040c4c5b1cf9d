"""Interpolators on tiny analytic cases and on the report's seed data."""

from __future__ import annotations

import gc
import math
import threading
import time
import warnings

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import ARAPInterpolator, ArrayError, LinearInterpolator, read_mesh, read_pose
from shapeinterp.core.angles import consistent_angles
from shapeinterp.core.geometry import polar_2x2, rotation_matrices, singular_values_2x2, triangle_maps, unit_complex

from .support.shapes import TRI_F, TRI_P, rot, square_mesh


# --- closed-form 2x2 algebra ------------------------------------------------

def test_polar_is_exact_for_every_map_including_inverted():
    rng = np.random.default_rng(1)
    A = rng.normal(size=(500, 2, 2))
    A[:5] = [[1, 0], [0, -1]]  # reflections
    A[5] = 0.0  # collapsed triangle
    theta, S = polar_2x2(A)
    assert np.allclose(rotation_matrices(theta) @ S, A, atol=1e-13)
    assert np.allclose(S, np.swapaxes(S, 1, 2), atol=1e-12)  # symmetric, inverted maps too
    good = np.linalg.det(A) > 0
    assert np.all(np.linalg.eigvalsh(S[good]) > 0) and np.all(np.linalg.eigvalsh(S[~good])[:, 0] <= 0)
    assert np.all(np.abs(theta) <= math.pi)


def test_polar_recovers_rotation_of_rotation_times_stretch():
    theta0 = np.radians([10.0, 170.0, -170.0, 90.0])
    stretch = np.array([[2.0, 0.3], [0.3, 0.5]])
    A = rotation_matrices(theta0) @ stretch
    theta, S = polar_2x2(A)
    assert np.allclose(theta, theta0)
    assert np.allclose(S, stretch)


def test_unit_complex_is_cos_and_sin_to_rounding():
    # every quadrant, the half-turn points where tan(phi / 2) is huge, and many turns
    special = np.pi * np.array([0.0, 0.5, 1.0, -1.0, 1.5, 2.0, 3.0, -7.0, 40.5])
    theta = np.concatenate([special, np.random.default_rng(1).uniform(-30, 30, 10_000)])
    for t in (1.0, 0.37, -1.25):
        z = unit_complex(theta, t)
        assert np.abs(z.real - np.cos(t * theta)).max() < 1e-14
        assert np.abs(z.imag - np.sin(t * theta)).max() < 1e-14
    assert unit_complex(np.zeros(0)).shape == (0,)


def test_singular_values_match_numpy():
    A = np.random.default_rng(2).normal(size=(200, 2, 2))
    s1, s2 = singular_values_2x2(A)
    ref = np.linalg.svd(A, compute_uv=False)
    assert np.allclose(s1, ref[:, 0]) and np.allclose(s2, ref[:, 1])


# --- one triangle ------------------------------------------------------------

@pytest.mark.parametrize("deg", [90.0, 179.0, -120.0])
def test_one_triangle_rotation_is_rigid_and_turns_by_t_theta(deg):
    Q = TRI_P @ rot(deg).T + [3.0, -1.0]
    arap = ARAPInterpolator(TRI_P, Q, TRI_F, anchor=0)
    for t in (0.25, 0.5, 0.75):
        X = arap.at(t)
        assert np.allclose(X - X[0], (TRI_P - TRI_P[0]) @ rot(t * deg).T, atol=1e-12)
        assert np.allclose(X[0], (1 - t) * TRI_P[0] + t * Q[0])


def test_270_degree_rotation_is_taken_as_minus_90():
    Q = TRI_P @ rot(270.0).T
    X = ARAPInterpolator(TRI_P, Q, TRI_F).at(0.5)
    assert np.allclose(X - X[0], TRI_P @ rot(-45.0).T, atol=1e-12)


def test_extra_turns_on_request():
    Q = TRI_P @ rot(270.0).T
    X = ARAPInterpolator(TRI_P, Q, TRI_F, turns=1).at(0.5)
    assert np.allclose(X - X[0], TRI_P @ rot(135.0).T, atol=1e-12)


def test_one_call_convenience_function():
    Q = TRI_P @ rot(90.0).T
    X = core.interpolate_frame(TRI_P, Q, TRI_F, 0.5, anchor="centroid")
    assert np.allclose(X, ARAPInterpolator(TRI_P, Q, TRI_F, anchor="centroid").at(0.5))
    assert np.allclose(core.interpolate_frame(TRI_P, Q, TRI_F, 0.5, method="linear"), (TRI_P + Q) / 2)


def test_linear_is_the_report_equation():
    Q = TRI_P * 2 + 1
    lin = LinearInterpolator(TRI_P, Q)
    assert np.allclose(lin.at(0.3), TRI_P + 0.3 * (Q - TRI_P))
    assert np.allclose(lin.at(1.5), TRI_P + 1.5 * (Q - TRI_P))  # extrapolates


def test_inverted_end_triangle_reaches_its_end_pose():
    Q = TRI_P * [1.0, -1.0]  # mirror image: det < 0
    arap = ARAPInterpolator(TRI_P, Q, TRI_F)
    assert np.allclose(arap.at(1.0), Q, atol=1e-12)
    assert np.allclose(arap.at(0.0), TRI_P, atol=1e-12)


def test_collapsed_end_triangle_is_fine():
    Q = np.zeros((3, 2))
    arap = ARAPInterpolator(TRI_P, Q, TRI_F)
    assert np.allclose(arap.at(1.0), Q, atol=1e-12)
    assert np.isfinite(arap.at(0.5)).all()


# --- angle consistency ---------------------------------------------------------

def test_consistent_angles_remove_2pi_jumps_along_a_strip():
    V, F = square_mesh(6)
    true = np.linspace(0, 1.5 * math.pi, len(F))  # smooth along face order
    order = np.argsort(V[F].mean(1)[:, 0], kind="stable")
    smooth = np.empty(len(F))
    smooth[order] = np.linspace(0, 1.5 * math.pi, len(F))
    raw = np.angle(np.exp(1j * smooth))  # wrapped into (-pi, pi]
    out = consistent_angles(raw, F)
    assert np.allclose(np.exp(1j * out), np.exp(1j * smooth))
    # neighbours now differ by less than pi, and the mean lies in (-pi, pi]
    from shapeinterp.core.geometry import face_adjacency
    pairs = face_adjacency(F)
    assert np.all(np.abs(out[pairs[:, 0]] - out[pairs[:, 1]]) < math.pi)
    assert -math.pi < out.mean() <= math.pi
    del true


def test_bar_bent_270_degrees_has_no_folds(assets_dir):
    mesh = read_mesh(assets_dir / "bar.obj")
    Q = read_pose(assets_dir / "bar_bent.txt", mesh)
    X = ARAPInterpolator(mesh.vertices, Q, mesh.faces).at(0.5)
    A = triangle_maps(mesh.vertices, X, mesh.faces)
    assert np.all(np.linalg.det(A) > 0)
    P, F = mesh.vertices, mesh.faces
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    length = lambda Y: np.linalg.norm(Y[e[:, 0]] - Y[e[:, 1]], axis=1)  # noqa: E731
    mean = (length(P) + length(Q)) / 2
    assert np.max(np.abs(length(X) / mean - 1)) < 0.02


# --- anchors, components, unused vertices ---------------------------------------

def test_anchor_change_is_a_translation_and_needs_no_refactor(monkeypatch):
    V, F = square_mesh(5)
    Q = V @ rot(130.0).T * 1.3 + [2.0, 1.0]
    Q[3] += 0.4
    arap = ARAPInterpolator(V, Q, F, anchor=0)
    X0 = arap.at(0.4)
    import shapeinterp.core.arap_system as ci
    monkeypatch.setattr(ci, "factor", lambda *a, **k: pytest.fail("refactored"))
    for anchor in (7, "centroid", 35):
        arap.set_anchor(anchor)
        X = arap.at(0.4)
        shift = X - X0
        assert np.allclose(shift, shift[0], atol=1e-12)
    arap.set_anchor(7)
    assert np.allclose(arap.at(0.4)[7], 0.6 * V[7] + 0.4 * Q[7])


def test_centroid_anchor_moves_the_area_weighted_centroid_straight():
    V, F = square_mesh(3)
    V = V ** 1.3  # uneven areas
    Q = V @ rot(100.0).T + [1.0, 2.0]
    arap = ARAPInterpolator(V, Q, F, anchor="centroid")
    from shapeinterp.core.geometry import signed_areas

    def centroid(X):
        a = np.abs(signed_areas(V, F))
        return (a[:, None] * X[F].mean(1)).sum(0) / a.sum()

    t = 0.35
    assert np.allclose(centroid(arap.at(t)), (1 - t) * centroid(V) + t * centroid(Q))


def test_two_components_each_follow_their_own_anchor():
    V, F = square_mesh(2)
    V2 = np.concatenate([V, V + [10.0, 0.0]])
    F2 = np.concatenate([F, F + len(V)])
    Q = np.concatenate([V @ rot(90).T, (V @ rot(-60).T) + [10.0, 5.0]])
    arap = ARAPInterpolator(V2, Q, F2, anchor=[0, len(V) + 4])
    assert arap.n_components == 2
    X = arap.at(0.5)
    assert np.allclose(X[: len(V)] - X[0], (V - V[0]) @ rot(45).T, atol=1e-12)
    k = len(V) + 4
    assert np.allclose(X[k], 0.5 * (V2[k] + Q[k]))
    assert np.allclose(X[len(V):] - X[k], (V - V[4]) @ rot(-30).T, atol=1e-12)
    with pytest.raises(ArrayError, match="same component"):
        arap.set_anchor([0, 1])


def test_unused_vertex_follows_linear_path():
    V = np.concatenate([TRI_P, [[5.0, 5.0]]])
    Q = np.concatenate([TRI_P @ rot(90).T, [[7.0, 3.0]]])
    arap = ARAPInterpolator(V, Q, TRI_F)
    assert np.allclose(arap.at(0.25)[3], [5.5, 4.5])
    with pytest.raises(ArrayError, match="no triangle"):
        arap.set_anchor(3)


@pytest.mark.parametrize("weights", ["uniform", "area"])
@pytest.mark.parametrize("solver", ["auto", "cholespy", "splu"])
def test_endpoints_are_exact(weights, solver, assets_dir):
    mesh = read_mesh(assets_dir / "man.obj")
    Q = read_pose(assets_dir / "keyframe.txt", mesh)
    arap = ARAPInterpolator(mesh.vertices, Q, mesh.faces, weights=weights, solver=solver)
    size = np.hypot(*np.ptp(mesh.vertices, 0))
    assert np.abs(arap.at(0) - mesh.vertices).max() < 1e-9 * size
    assert np.abs(arap.at(1) - Q).max() < 1e-9 * size


def test_uniform_and_area_weights_differ_on_uneven_mesh():
    V, F = square_mesh(4)
    V = V ** 1.5
    Q = V.copy()
    Q[F[0]] += 0.3
    a = ARAPInterpolator(V, Q, F, weights="uniform").at(0.5)
    b = ARAPInterpolator(V, Q, F, weights="area").at(0.5)
    assert np.abs(a - b).max() > 1e-4


def test_helper_thread_gives_the_same_frames_and_does_not_outlive_its_interpolator():
    V, F = square_mesh(12)
    Q = V @ rot(200.0).T * [1.3, 0.7]
    one = ARAPInterpolator(V, Q, F, anchor="centroid", weights="area", threads=1)
    threads_before = threading.active_count()
    for _ in range(5):
        two = ARAPInterpolator(V, Q, F, anchor="centroid", weights="area", threads=2)
        for t in (-0.5, 0.0, 0.3, 1.0, 1.7):
            assert np.array_equal(one.at(t), two.at(t))
        del two
    gc.collect()
    deadline = time.monotonic() + 5
    while threading.active_count() > threads_before and time.monotonic() < deadline:
        time.sleep(0.01)
    assert threading.active_count() <= threads_before


def _frame_in_child(arap, t, queue):
    queue.put(arap.at(t))


@pytest.mark.timeout(60)
def test_helper_thread_works_in_a_forked_child():
    """multiprocessing's fork copies the interpolator but not its helper thread."""
    import multiprocessing

    V, F = square_mesh(8)
    arap = ARAPInterpolator(V, V @ rot(120.0).T, F, threads=2)
    expected = arap.at(0.4)  # the parent's helper thread now exists
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_frame_in_child, args=(arap, 0.4, queue))
    child.start()
    try:
        got = queue.get(timeout=30)
    finally:
        child.join(10)
        if child.is_alive():
            child.kill()
    assert child.exitcode == 0 and np.array_equal(got, expected)


def test_threads_default_to_one_on_small_meshes():
    V, F = square_mesh(4)
    assert ARAPInterpolator(V, V, F).threads == 1


# --- bad arguments ---------------------------------------------------------------

@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(P=np.zeros((3, 3))), r"shape \(n, 2\), got \(3, 3\)"),
        (dict(Q=np.zeros((4, 2))), r"shape \(3, 2\).*got \(4, 2\)"),
        (dict(F=np.array([[0, 1, 3]])), "outside 0..2"),
        (dict(F=np.array([[0, 1, 1]])), "zero area"),
        (dict(F=np.zeros((0, 3), int)), "no faces"),
        (dict(anchor=5), "outside 0..2"),
        (dict(anchor="middle"), "centroid"),
        (dict(weights="cot"), "uniform, area"),
        (dict(solver="dense"), "auto, cholespy, splu, splu-symmetric"),
        (dict(threads=4), "threads must be one of None, 1, 2; got 4"),
        (dict(Q=np.full((3, 2), np.nan)), "non-finite"),
        (dict(P=np.array([[0.0, 0.0], [1e200, 0.0], [0.0, 1.0]])), r"P row 1 has a coordinate beyond \+-1e\+150"),
    ],
)
def test_bad_arguments_raise_clear_errors(kwargs, match):
    args = dict(P=TRI_P, Q=TRI_P, F=TRI_F)
    args.update(kwargs)
    with pytest.raises(core.ShapeInterpError, match=match):
        ARAPInterpolator(args.pop("P"), args.pop("Q"), args.pop("F"), **args)


def test_bad_time_is_refused():
    arap = ARAPInterpolator(TRI_P, TRI_P, TRI_F)
    for t in (float("nan"), "half", None):
        with pytest.raises(ArrayError, match="t must be"):
            arap.at(t)


# --- distortion --------------------------------------------------------------------

def test_distortion_of_arap_is_lower_than_linear_on_rotation():
    V, F = square_mesh(4)
    Q = V @ rot(120).T
    arap, lin = ARAPInterpolator(V, Q, F), LinearInterpolator(V, Q, F)
    da, dl = arap.distortion(arap.at(0.5), 0.5), lin.distortion(lin.at(0.5), 0.5)
    assert np.allclose(da.deviation, 0, atol=1e-10) and np.allclose(da.conformal, 1)
    assert np.allclose(da.area_ratio, 1) and not da.inverted.any()
    # linear shrinks a 120-degree turn by cos(60 deg) = 0.5 along both axes
    assert np.allclose(dl.area_ratio, 0.25)
    assert np.allclose(dl.deviation, np.linalg.norm(0.5 * rot(60) - rot(60)) / np.sqrt(2))


def test_distortion_flags_inverted_triangles():
    Q = TRI_P * [1.0, -1.0]
    lin = LinearInterpolator(TRI_P, Q, TRI_F)
    d = lin.distortion(lin.at(0.75), 0.75)
    assert d.inverted.all() and d.area_ratio[0] < 0


def test_distortion_summary_over_t():
    V, F = square_mesh(3)
    Q = V @ rot(150).T
    s_lin = LinearInterpolator(V, Q, F).distortion_summary(11)
    s_arap = ARAPInterpolator(V, Q, F).distortion_summary(11)
    assert s_lin.t.shape == (11,) and s_lin.max["deviation"].shape == (11,)
    assert s_lin.max["deviation"][5] > 0.5 and s_arap.max["deviation"].max() < 1e-9
    assert s_lin.max["deviation"][0] < 1e-12 and s_lin.max["deviation"][-1] < 1e-12


def test_distortion_needs_the_frames_time():
    """No time is remembered from an earlier at(t) (another thread may have called it)."""
    arap = ARAPInterpolator(TRI_P, TRI_P @ rot(40).T, TRI_F)
    X = arap.at(0.5)
    with pytest.raises(TypeError, match="t"):
        arap.distortion(X)
    assert not hasattr(arap, "_last_t")


def test_distortion_needs_faces_for_linear():
    with pytest.raises(ArrayError, match="no faces"):
        LinearInterpolator(TRI_P, TRI_P).distortion(TRI_P, 0.5)


# --- the report's observation on its own data ----------------------------------

@pytest.mark.seed
def test_report_arm_observation_on_seed_data(seed_dir):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        mesh = read_mesh(seed_dir / "man.obj")
        Q = read_pose(seed_dir / "keyframe.txt", mesh)
    P = mesh.vertices
    tip = int(np.argmin(P[:, 0]))  # the raised arm's tip: the leftmost vertex
    shoulder = 138  # where that arm meets the body, under the armpit's top
    assert tip == 171 and Q[tip, 1] > 1.4  # the arm is raised above the head
    length = lambda X: np.linalg.norm(X[tip] - X[shoulder])  # noqa: E731
    l0, l1 = length(P), length(Q)
    assert l1 / l0 == pytest.approx(1.19, abs=0.01)  # the end pose stretches the arm
    lin = length(LinearInterpolator(P, Q).at(0.5))
    arap = length(ARAPInterpolator(P, Q, mesh.faces, anchor=0).at(0.5))
    assert lin < 0.85 * min(l0, l1)
    assert abs(arap / ((l0 + l1) / 2) - 1) < 0.03


@pytest.mark.seed
@pytest.mark.filterwarnings("ignore::core.InputWarning")
def test_seed_keyframe_mirror_is_detected_and_corrected(seed_dir):
    with pytest.warns(core.InputWarning, match=r"mirrored.*reflected y -> -y"):
        mesh = read_mesh(seed_dir / "man.obj")
        pose = core.load_pose(seed_dir / "keyframe.txt", mesh)
    assert pose.mirrored == "flip-y" and pose.inverted == 1
    raw = core.load_pose(seed_dir / "keyframe.txt", mesh, mirror="never")
    assert raw.mirrored is None and raw.inverted > 300
    arap = ARAPInterpolator(mesh.vertices, pose.positions, mesh.faces)
    assert np.abs(arap.at(1) - pose.positions).max() < 1e-9


@pytest.mark.seed
def test_seed_deform2d_copy_loads_with_z_warning(seed_dir):
    with pytest.warns(core.InputWarning, match="z varies"):
        mesh = read_mesh(seed_dir / "man_deform2d.obj")
    assert (mesh.n_vertices, mesh.n_faces) == (214, 332)
    ref = read_mesh(seed_dir / "man.obj")
    assert np.abs(mesh.vertices - ref.vertices).max() < 1e-5
    # same triangles, though this copy lists their corners clockwise
    assert np.array_equal(np.sort(mesh.faces, 1), np.sort(ref.faces, 1))

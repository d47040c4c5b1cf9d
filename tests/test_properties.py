"""Properties of the interpolators over random valid meshes and poses.

Meshes and poses come from :mod:`meshgen` (numpy/scipy only). Every test
is bounded (see ``meshgen.profile``) and derandomized, so the file gives
the same examples on every run and stays well under a minute.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from shapeinterp import core
import shapeinterp.core.ideal  # noqa: F401  (loads core.ideal)
from tests import meshgen as mg
from shapeinterp.core import WEIGHTS, ARAPInterpolator, LinearInterpolator

pytestmark = [pytest.mark.timeout(120), pytest.mark.slow]  # hypothesis runs: many cases each

TOL = 1e-9  # relative to the mesh size (bounding-box diagonal)
TIMES = (0.0, 0.25, 0.5, 0.8, 1.0)


def components(n, F):
    """Vertex components through the triangles; -1 for unused vertices."""
    g = coo_matrix((np.ones(3 * len(F)), (F.ravel(), F[:, [1, 2, 0]].ravel())), shape=(n, n))
    labels = connected_components(g, directed=False)[1]
    used = np.zeros(n, bool)
    used[F.ravel()] = True
    return np.where(used, labels, -1)


def pick_vertex(F, index):
    """A vertex used by a triangle, chosen by an arbitrary integer."""
    used = np.unique(F)
    return int(used[index % len(used)])


def close(X, Y, size, tol=TOL):
    X, Y = np.broadcast_arrays(np.asarray(X, float), np.asarray(Y, float))
    err = np.abs(X - Y).max(initial=0.0) / size
    assert err <= tol, f"differs by {err:.3g} of the mesh size (tolerance {tol:g})"


# --- end points ------------------------------------------------------------------------

@mg.profile(250)
@given(case=mg.mesh_and_pose(), pick=st.integers(0, 10**6), solver=st.sampled_from(["cholespy", "splu"]))
def test_end_points_are_the_start_and_end_pose(case, pick, solver):
    P, Q, F, _ = case
    size = mg.scale(P, Q)
    lin = LinearInterpolator(P, Q, F)
    close(lin.at(0), P, size)
    close(lin.at(1), Q, size)
    k = pick_vertex(F, pick)
    for weights in WEIGHTS:
        for anchor in (k, "centroid"):
            arap = ARAPInterpolator(P, Q, F, anchor=anchor, weights=weights, solver=solver)
            close(arap.at(0), P, size)
            close(arap.at(1), Q, size)
        arap.set_anchor(k)  # and after changing the anchor
        close(arap.at(1), Q, size)
        close(arap.at(0), P, size)


# --- rigid motions -------------------------------------------------------------------------

def _rigid_angles():
    """Angles in degrees, any size, but not an odd multiple of 180, where float rounding of the
    motion itself decides the sign (exact 180-degree turns are tested below)."""
    exact = st.sampled_from([-540.0 + 1e-9, 90.0, 270.0, -270.0, 360.0, 0.0, 630.0, -90.0, 720.0])
    near_cut = st.sampled_from([179.0, -179.0, 181.0, 179.9999, -179.9999, 180.0001, 359.5, 539.0])
    any_ = st.floats(-1000.0, 1000.0, allow_nan=False).filter(lambda d: abs(abs((d + 180) % 360 - 180) - 180) > 1e-7)
    return st.one_of(exact, near_cut, any_)


@mg.profile(300)
@given(mesh=mg.meshes(), deg=_rigid_angles(), shift=st.tuples(st.floats(-5, 5), st.floats(-5, 5)),
       weights=st.sampled_from(WEIGHTS), pick=st.integers(0, 10**6))
def test_rigid_motion_gives_rigid_frames_turning_by_t_times_the_angle(mesh, deg, shift, weights, pick):
    P, F = mesh
    size = mg.scale(P)
    R = mg.rotation(math.radians(deg))
    Q = P @ R.T + np.array(shift) * size
    phi = math.atan2(R[1, 0], R[0, 0])  # the motion's angle in (-pi, pi]
    assert -math.pi < phi <= math.pi
    k = pick_vertex(F, pick)
    arap = ARAPInterpolator(P, Q, F, anchor=k, weights=weights)
    E = mg.edges(F)
    L0 = mg.edge_lengths(P, E)
    for t in TIMES + (0.1, 0.6):
        X = arap.at(t)
        stretch = np.abs(mg.edge_lengths(X, E) / L0 - 1).max()
        assert stretch <= TOL, f"t={t}: an edge changed length by {stretch:.3g}"
        turn = mg.triangle_maps(P, X, F)
        expected = mg.rotation(t * phi)
        err = np.abs(turn - expected).max()
        assert err <= TOL, (
            f"t={t}: frame rotation is {np.degrees(mg.rotation_angles(turn)[0]):.9g} deg, "
            f"expected {math.degrees(t * phi):.9g} deg (motion {deg} deg)"
        )
        close(X[k], (1 - t) * P[k] + t * Q[k], size)


# Found by the property above with angles of exactly 180 degrees; bugs in
# core/angles.py (not owned by this file's author), reported to the lead.

#: A sliver-free Delaunay mesh on which Q = -P (exactly 180 degrees) turns
#: clockwise: the area-weighted mean of six angles equal to pi rounds to
#: pi + 4e-16, which consistent_angles then shifts to -pi.
MESH_180 = (
    np.array([[1.6369616873214543, 1.2697867137638703], [1.0409735239361946, 1.016527635528529],
              [1.8132702392002724, 1.9127555772777218], [1.6066357757671799, 1.7294965609839985],
              [1.543624991465423, 1.9350724237877683], [1.8158535541215322, 1.002738500170148]]),
    np.array([[5, 0, 1], [2, 0, 5], [0, 3, 1], [3, 2, 4], [3, 0, 2]]),
)

#: One vertex component made of two edge-connected face groups that share
#: only vertices 4 and 7: consistent_angles normalizes each group on its own.
MESH_JOINED_AT_VERTICES = (
    np.array([[0.9606159903269161, 0.00817666225077118], [0.9801589232434721, 0.46985090835150045],
              [0.6912937283916519, 0.5648763475554103], [0.8608457676291348, 0.7529677283569467],
              [0.9062009034513758, 0.16115747101647526], [0.5614201583605672, 0.9477893028970115],
              [0.32918518606265124, 0.6239803582446037], [0.8119464269765855, 0.10828826233517919],
              [0.02762553417884916, 0.253786205394424]]),
    np.array([[6, 2, 5], [3, 2, 1], [2, 3, 5], [7, 6, 8], [7, 2, 6], [2, 4, 1], [4, 7, 0]]),
)


def test_rotation_by_exactly_180_degrees_is_taken_as_plus_180():
    P, F = MESH_180
    X = ARAPInterpolator(P, -P, F).at(0.5)
    turn = np.degrees(mg.rotation_angles(mg.triangle_maps(P, X, F)))
    assert np.allclose(turn, 90.0), turn


def test_face_groups_joined_at_a_vertex_turn_the_same_way():
    # exactly 180 degrees: the frames are not even rigid
    P, F = MESH_JOINED_AT_VERTICES
    X = ARAPInterpolator(P, -P, F).at(0.25)
    E = mg.edges(F)
    stretch = np.abs(mg.edge_lengths(X, E) / mg.edge_lengths(P, E) - 1).max()
    # a bow tie whose wings turn by 179 and 181 degrees: halfway they should
    # have turned by about 89.5 and 90.5 degrees, not by +89.5 and -89.5
    B = np.array([[0, 0], [1, -0.5], [1, 0.5], [-1, 0.5], [-1, -0.5]], float)
    BF = np.array([[0, 1, 2], [0, 3, 4]])
    BQ = B.copy()
    BQ[[1, 2]] = B[[1, 2]] @ mg.rotation(math.radians(179)).T
    BQ[[3, 4]] = B[[3, 4]] @ mg.rotation(math.radians(181)).T
    turn = np.degrees(mg.rotation_angles(mg.triangle_maps(B, ARAPInterpolator(B, BQ, BF).at(0.5), BF)))
    assert stretch < 1e-9 and np.all(np.abs(turn - 90.0) < 2.0), (stretch, turn)


# --- optimality --------------------------------------------------------------------------

def dense_arap(P, F, A, weights, k, target):
    """Reference frame: dense least squares of sum_f w_f |B_f(X) - A_f|^2, X[k] = target.

    B_f(X) = [x1 - x0, x2 - x0] E_f^-1 is linear in X; x and y decouple.
    Only for meshes whose used vertices form one component.
    """
    E = np.stack([P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]], axis=2)
    G = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]]) @ np.linalg.inv(E)  # (m, 3, 2)
    w = np.ones(len(F)) if weights == "uniform" else np.abs(mg.signed_areas(P, F))
    root = np.sqrt(w)
    M = np.zeros((2 * len(F), len(P)))
    for c in range(3):
        for s in range(2):
            np.add.at(M, (2 * np.arange(len(F)) + s, F[:, c]), root * G[:, c, s])
    X = np.empty_like(P)
    for r in range(2):
        rhs = (root[:, None] * A[:, r, :]).ravel()
        X[:, r] = np.linalg.lstsq(M, rhs, rcond=None)[0]
    return X + (target - X[k])


@mg.profile(250)
@given(case=mg.mesh_and_pose(),
       t=st.one_of(st.sampled_from([0.5, 0.999, 1e-3, 1e-300]), st.floats(-0.5, 1.5, allow_subnormal=False)),
       weights=st.sampled_from(WEIGHTS), pick=st.integers(0, 10**6))
def test_frames_minimize_the_arap_energy(case, t, weights, pick):
    """Every frame is the least-squares fit to the ideal maps A(t) (whatever
    the solver does to get it fast), checked against a dense solve."""
    P, Q, F, _ = case
    labels = components(len(P), F)
    assume(labels.max() == 0 and np.all(labels == 0))  # one component, no unused vertex
    k = pick_vertex(F, pick)
    arap = ARAPInterpolator(P, Q, F, anchor=k, weights=weights)
    A = core.IdealMaps(P, Q, F).at(t)
    ref = dense_arap(P, F, A, weights, k, (1 - t) * P[k] + t * Q[k])
    close(arap.at(t), ref, mg.scale(P, Q))


def test_subnormal_times_give_finite_frames():
    P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    F = np.array([[0, 1, 2]])
    arap = ARAPInterpolator(P, P @ mg.rotation(math.pi / 2).T, F)
    for t in (5e-324, 2.2e-309):
        assert np.isfinite(arap.at(t)).all() and np.allclose(arap.at(t), P)


# --- anchors ---------------------------------------------------------------------------

@mg.profile(250)
@given(case=mg.mesh_and_pose(), picks=st.lists(st.integers(0, 10**6), min_size=2, max_size=3),
       weights=st.sampled_from(WEIGHTS))
def test_changing_the_anchor_translates_each_component(case, picks, weights):
    P, Q, F, _ = case
    size = mg.scale(P, Q)
    labels = components(len(P), F)
    anchors = [pick_vertex(F, p) for p in picks] + ["centroid"]
    arap = ARAPInterpolator(P, Q, F, anchor=anchors[0], weights=weights)
    ref = {t: arap.at(t) for t in (0.3, 0.5, 0.9)}
    for anchor in anchors[1:]:
        arap.set_anchor(anchor)
        for t, X0 in ref.items():
            X = arap.at(t)
            for c in np.unique(labels[labels >= 0]):
                shift = X[labels == c] - X0[labels == c]
                close(shift, shift[0], size)
            close(X[labels < 0], X0[labels < 0], size)


# --- numbering ---------------------------------------------------------------------------

@mg.profile(250)
@given(case=mg.mesh_and_pose(kind="smooth"), seed=st.integers(0, 2**32 - 1), pick=st.integers(0, 10**6),
       weights=st.sampled_from(WEIGHTS), anchor_kind=st.sampled_from(["vertex", "centroid"]))
def test_renumbering_vertices_and_faces_permutes_the_output(case, seed, pick, weights, anchor_kind):
    P, Q, F, _ = case
    size = mg.scale(P, Q)
    rng = np.random.default_rng(seed)
    new = rng.permutation(len(P))  # old vertex i becomes new vertex new[i]
    P2 = np.empty_like(P)
    Q2 = np.empty_like(Q)
    P2[new], Q2[new] = P, Q
    F2 = new[F][rng.permutation(len(F))]
    shift = rng.integers(0, 3, size=len(F2))  # rotate the corners, keeping the orientation
    F2 = np.take_along_axis(F2, (np.arange(3)[None, :] + shift[:, None]) % 3, axis=1)
    k = pick_vertex(F, pick)
    a1, a2 = (k, int(new[k])) if anchor_kind == "vertex" else ("centroid", "centroid")
    one = ARAPInterpolator(P, Q, F, anchor=a1, weights=weights)
    two = ARAPInterpolator(P2, Q2, F2, anchor=a2, weights=weights)
    for t in (0.3, 0.7, 1.0):
        close(two.at(t)[new], one.at(t), size)


# --- similarity transforms ------------------------------------------------------------------

@mg.profile(250)
@given(case=mg.mesh_and_pose(kind="smooth"), s=st.sampled_from([1e-3, 0.5, 3.0, 1e3]),
       deg=st.floats(-720, 720), shift=st.tuples(st.floats(-10, 10), st.floats(-10, 10)),
       weights=st.sampled_from(WEIGHTS), anchor_kind=st.sampled_from(["vertex", "centroid"]),
       pick=st.integers(0, 10**6))
def test_similarity_of_both_poses_transforms_every_frame(case, s, deg, shift, weights, anchor_kind, pick):
    P, Q, F, _ = case
    R = mg.rotation(math.radians(deg))
    c = np.array(shift) * mg.scale(P, Q) * s

    def move(V):
        return s * V @ R.T + c

    anchor = pick_vertex(F, pick) if anchor_kind == "vertex" else "centroid"
    one = ARAPInterpolator(P, Q, F, anchor=anchor, weights=weights)
    two = ARAPInterpolator(move(P), move(Q), F, anchor=anchor, weights=weights)
    lin1, lin2 = LinearInterpolator(P, Q, F), LinearInterpolator(move(P), move(Q), F)
    size = mg.scale(move(P), move(Q))
    for t in (0.25, 0.5, 1.0):
        close(two.at(t), move(one.at(t)), size)
        close(lin2.at(t), move(lin1.at(t)), size)


# --- the 270-degree bar ----------------------------------------------------------------------

def bar_check(P, Q, F, X):
    """Folded triangles and worst relative edge error against the mean of start and end."""
    E = mg.edges(F)
    mean = (mg.edge_lengths(P, E) + mg.edge_lengths(Q, E)) / 2
    err = np.abs(mg.edge_lengths(X, E) / mean - 1)
    folded = int(np.count_nonzero(mg.signed_areas(X, F) <= 0))
    return folded, float(err.max()), int(np.count_nonzero(err > 0.02))


def bar_ok(result):
    folded, worst, _ = result
    return folded == 0 and worst <= 0.02


@pytest.fixture(scope="module")
def bar():
    P, Q, F = mg.bent_bar()
    assert 2000 <= len(F) <= 5000
    # the end pose is the bar wrapped onto a 270-degree arc: no fold, the
    # centre line keeps its length, the sides change by about +-width/(2R)
    assert np.all(mg.signed_areas(Q, F) > 0)
    E = mg.edges(F)
    ratio = mg.edge_lengths(Q, E) / mg.edge_lengths(P, E)
    R = 4.0 / (1.5 * math.pi)
    assert ratio.min() == pytest.approx(1 - 0.125 / R, rel=1e-2)
    assert ratio.max() == pytest.approx(1 + 0.125 / R, rel=1e-2)
    return P, Q, F


def test_bar_bent_270_degrees_interpolates_without_folds(bar):
    P, Q, F = bar
    X = ARAPInterpolator(P, Q, F).at(0.5)
    result = bar_check(P, Q, F, X)
    assert bar_ok(result), f"folded triangles, worst edge error, edges off by > 2%: {result}"
    # and the halfway frame is bent through 135 degrees
    turn = np.degrees(mg.rotation_angles(mg.triangle_maps(P, X, F)))
    assert turn.max() == pytest.approx(135.0, abs=3.0) and turn.min() == pytest.approx(0.0, abs=3.0)


def test_bar_check_discriminates_without_angle_consistency(bar, monkeypatch):
    """The same check fails when the 2*pi jumps of atan2 are left in."""
    P, Q, F = bar
    real = core.ideal.consistent_angles

    def raw_angles(theta, F, weights=None, turns=0, return_labels=False, forest=None):
        _, labels = real(theta, F, weights, turns, return_labels=True, forest=forest)
        angles = theta + 2 * math.pi * turns
        return (angles, labels) if return_labels else angles

    monkeypatch.setattr(core.ideal, "consistent_angles", raw_angles)
    X = ARAPInterpolator(P, Q, F).at(0.5)
    folded, worst, off = result = bar_check(P, Q, F, X)
    assert not bar_ok(result)
    assert folded >= 10, result  # the bar folds where the raw angle jumps from +180 to -180
    assert worst > 1.0, result  # some edges are off by more than 100%
    assert off > 100, result
    # the straight-line interpolation fails the check too (it shrinks the bend)
    assert not bar_ok(bar_check(P, Q, F, LinearInterpolator(P, Q, F).at(0.5)))


# --- components, unused vertices, inverted and collapsed end triangles -------------------------

@st.composite
def awkward_cases(draw):
    parts = draw(st.lists(mg.meshes(max_side=4), min_size=1, max_size=3))
    # parts of one size (the start-triangle check is relative to the whole mesh's size)
    parts = [((V - V.min(0)) / mg.scale(V) + [1.5 * i, 0.0], F) for i, (V, F) in enumerate(parts)]
    n_unused = draw(st.integers(0, 3))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    P, F = mg.union(*parts, unused=rng.uniform(-1, 1, size=(n_unused, 2)))
    # shuffle so that unused vertices and components interleave in the numbering
    new = rng.permutation(len(P))
    P2 = np.empty_like(P)
    P2[new] = P
    P, F = P2, new[F]
    Q = mg.noisy_pose(P, rng, draw(st.sampled_from([0.0, 0.05, 1.0])))
    for f in rng.choice(len(F), size=min(len(F), draw(st.integers(0, 3))), replace=False):
        a, b, c = F[f]
        Q[a] = Q[b] + Q[c] - Q[a]  # reflect a corner across the opposite edge midpoint: inverted
    for f in rng.choice(len(F), size=min(len(F), draw(st.integers(0, 3))), replace=False):
        a, b, c = F[f]
        if draw(st.booleans()):
            Q[a] = Q[b] = Q[c]  # collapsed to a point
        else:
            Q[c] = (Q[a] + Q[b]) / 2  # collapsed to a segment
    if draw(st.booleans()) and draw(st.booleans()):
        Q[:] = Q[0]  # the whole end pose collapsed to one point
    return P, Q, F


@pytest.mark.filterwarnings("ignore::shapeinterp.core.MirrorWarning")  # some end poses are mostly inverted
@mg.profile(250)
@given(case=awkward_cases(), weights=st.sampled_from(WEIGHTS), pick=st.integers(0, 10**6))
def test_components_unused_vertices_and_bad_end_triangles(case, weights, pick):
    P, Q, F = case
    size = mg.scale(P, Q)
    labels = components(len(P), F)
    firsts = [int(np.flatnonzero(labels == c)[0]) for c in np.unique(labels[labels >= 0])]
    anchors = [pick_vertex(F, pick), "centroid", firsts]
    for anchor in anchors:
        arap = ARAPInterpolator(P, Q, F, anchor=anchor, weights=weights)
        assert arap.n_components == len(firsts)
        # the same partition as a graph search over the vertices, numbered by first vertex
        assert np.array_equal(arap.labels >= 0, labels >= 0)
        used = labels >= 0
        pairs = np.unique(np.stack([arap.labels[used], labels[used]], axis=1), axis=0)
        assert len(pairs) == len(firsts) == len(np.unique(pairs[:, 1]))
        assert [int(arap.labels[v]) for v in firsts] == list(range(len(firsts)))
        close(arap.at(0), P, size)
        close(arap.at(1), Q, size)
        for t in (-0.5, 0.3, 0.5, 0.99, 1.5):
            X = arap.at(t)
            assert np.isfinite(X).all()
            unused = labels < 0
            close(X[unused], P[unused] + t * (Q[unused] - P[unused]), size)
    lin = LinearInterpolator(P, Q, F)
    close(lin.at(1), Q, size)
    assert np.isfinite(lin.at(0.5)).all()

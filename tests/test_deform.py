"""ARAP posing by handles (core/deform.py): proven properties, libigl as the oracle, errors."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from shapeinterp.core import ArrayError, InputWarning
from shapeinterp.core.deform import ARAPDeformer, arap_deform
from tests.conftest import skip_or_fail
from tests import meshgen as mg
from tests.meshgen import grid_mesh, rotation, union


def bar(nx=24, ny=4, jitter=0.2, seed=3):
    """A 4 x 1 grid bar (jittered inside) and the vertices of its left and right ends."""
    P, F = grid_mesh(nx, ny, 4.0, 1.0, jitter=jitter, rng=seed)
    return P, F, np.flatnonzero(P[:, 0] < 1e-12), np.flatnonzero(P[:, 0] > 4 - 1e-12)


def bend_targets(P, right, degrees=90.0):
    """The right end turned by ``degrees`` about the bar's top right corner and lifted."""
    c = np.array([4.0, 1.0])
    return (P[right] - c) @ rotation(math.radians(degrees)).T + c + [-0.5, 0.8]


def rigid(V, degrees, shift):
    return V @ rotation(math.radians(degrees)).T + np.asarray(shift, float)


def quiet(*args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return ARAPDeformer(*args, **kwargs)


# --- libigl, the oracle ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def igl():
    try:
        import igl
    except ImportError:
        skip_or_fail("libigl is not installed (pip install -e '.[test]')")
    return igl


@pytest.mark.parametrize("iterations", [1, 4, 25])
@pytest.mark.parametrize("degrees", [90.0, 200.0])
def test_matches_libigl_elements_energy_with_area_weights(igl, iterations, degrees):
    P, F, left, right = bar()
    handles = np.concatenate([left, right])
    T = np.concatenate([P[left], bend_targets(P, right, degrees)])
    U0 = P.copy()
    U0[handles] = T  # libigl places the handles before its first local step: start from there
    data = igl.ARAPData()
    data.energy = igl.ARAP_ENERGY_TYPE_ELEMENTS
    data.max_iter = iterations
    igl.arap_precomputation(P, F, 2, handles.astype(np.int32), data)
    expected = igl.arap_solve(T, data, U0)
    result = quiet(P, F, list(handles), weights="area").solve(T, x0=U0, iterations=iterations, tol=0)
    assert result.iterations == iterations
    assert np.abs(result.X - expected).max() <= 1e-6 * 4.0
    assert np.abs(result.X - U0).max() > 0.05  # it did move


def test_uniform_weights_differ_from_area_weights_on_an_uneven_mesh():
    P, F, left, right = bar(jitter=0.28)
    handles = list(np.concatenate([left, right]))
    T = np.concatenate([P[left], bend_targets(P, right)])
    a = quiet(P, F, handles, weights="area").solve(T, iterations=30, tol=0).X
    u = quiet(P, F, handles, weights="uniform").solve(T, iterations=30, tol=0).X
    assert np.abs(a - u).max() > 1e-4


# --- proven properties ------------------------------------------------------------------------------

@pytest.mark.parametrize("weights", ["uniform", "area"])
@pytest.mark.parametrize("regions", [False, True])
def test_energy_never_increases(weights, regions):
    P, F, left, right = bar()
    if regions:  # the right end held rigid, its anchor dragged; plus a pin at the left end's corner
        handles, T = [int(left[0]), tuple(right)], np.array([P[left[0]], [2.5, 2.8]])
    else:
        handles, T = list(np.concatenate([left, right])), np.concatenate([P[left], bend_targets(P, right, 150)])
    deformer = quiet(P, F, handles, weights=weights)
    X = deformer.solve(T, iterations=1, tol=0).X
    energies = [deformer.energy(X)]
    for _ in range(40):
        X = deformer.solve(T, x0=X, iterations=1, tol=0).X
        energies.append(deformer.energy(X))
    steps = np.diff(energies)
    assert steps.max() <= 1e-12 * energies[0], steps.max()
    assert energies[-1] < 0.9 * energies[0]  # and it does go down


@pytest.mark.parametrize("weights", ["uniform", "area"])
def test_one_rigid_motion_of_every_handle_gives_that_motion(weights):
    P, F, left, right = bar()
    handles = [int(left[0]), int(left[-1]), tuple(right), int(np.argmin(np.abs(P - [2, 0.5]).sum(1)))]
    deformer = quiet(P, F, handles, weights=weights)
    for degrees, shift in ((90.0, (1.0, -2.0)), (-170.0, (1e3, 5.0)), (33.0, (0.0, 0.0))):
        T = rigid(deformer.anchors, degrees, shift)
        result = deformer.solve(T)
        assert np.abs(result.X - rigid(P, degrees, shift)).max() <= 1e-12 * np.abs(T).max().clip(1)
        assert result.iterations <= 2


def test_targets_at_rest_give_the_rest_pose_bit_for_bit():
    P, F, left, right = bar()
    deformer = quiet(P, F, [int(left[0]), tuple(right)])
    result = deformer.solve(deformer.anchors)
    assert np.array_equal(result.X, P) and result.iterations == 0 and result.converged
    X0 = P + 0.1 * np.sin(P[:, ::-1] * 3)  # from any start
    assert np.array_equal(deformer.solve(deformer.anchors, x0=X0).X, P)


def test_region_is_held_rigid_with_its_anchor_at_the_target():
    P, F, left, right = bar()
    deformer = quiet(P, F, [tuple(left), tuple(right)])
    T = np.array([deformer.anchors[0], [3.0, 2.5]])
    X = deformer.solve(T).X
    for region, target in zip((left, right), T):
        assert np.allclose(X[region].mean(0), target, atol=1e-12)
        d_rest = np.linalg.norm(P[region][:, None] - P[region][None], axis=2)
        d_now = np.linalg.norm(X[region][:, None] - X[region][None], axis=2)
        assert np.abs(d_now - d_rest).max() <= 1e-12
    # the dragged end turned (its rotation is an unknown, not held at rest)
    v = X[right[-1]] - X[right[0]]
    assert abs(math.atan2(v[1], v[0]) - math.pi / 2) > 0.1


def test_converges_and_a_warm_start_at_the_answer_stays_there():
    P, F, left, right = bar()
    deformer = quiet(P, F, list(np.concatenate([left, right])))
    T = np.concatenate([P[left], bend_targets(P, right)])
    result = deformer.solve(T, tol=1e-10)
    assert result.converged and 1 < result.iterations < 1000 and result.change <= 1e-10
    again = deformer.solve(T, x0=result.X, tol=1e-10)
    assert again.iterations == 1 and np.abs(again.X - result.X).max() <= 1e-9
    assert deformer.energy(result.X) < deformer.energy(deformer.solve(T, iterations=5, tol=0).X)
    assert np.allclose(deformer.handle_points(result.X), T, atol=1e-12)


def test_iterations_are_a_budget_and_tol_zero_runs_them_all():
    P, F, left, right = bar()
    deformer = quiet(P, F, list(np.concatenate([left, right])))
    T = np.concatenate([P[left], bend_targets(P, right)])
    r = deformer.solve(T, iterations=0)
    assert r.iterations == 0 and not r.converged
    r = deformer.solve(T, iterations=7, tol=0)
    assert r.iterations == 7 and not r.converged


def test_one_call_function_is_the_solver():
    P, F, left, right = bar()
    handles = list(np.concatenate([left, right]))
    T = np.concatenate([P[left], bend_targets(P, right)])
    X = arap_deform(P, F, handles, T, iterations=5, tol=0)
    assert np.array_equal(X, ARAPDeformer(P, F, handles).solve(T, iterations=5, tol=0).X)


# --- components --------------------------------------------------------------------------------------

def test_components_solved_translated_and_left_where_they_are():
    a = grid_mesh(8, 2, 4.0, 1.0)
    b = grid_mesh(3, 3, 1.0, 1.0, origin=(6.0, 0.0))
    c = grid_mesh(2, 2, 1.0, 1.0, origin=(9.0, 0.0))
    P, F = union(a, b, c, unused=[[20.0, 20.0]])
    na, nb = len(a[0]), len(b[0])
    in_b, in_c = np.arange(na, na + nb), np.arange(na + nb, len(P) - 1)
    handles = [0, 8, na + 5]  # two in a (its left and right bottom corners), one in b, none in c
    with pytest.warns(InputWarning) as record:
        deformer = ARAPDeformer(P, F, handles)
    text = " ".join(str(w.message) for w in record)
    assert "component 1" in text and "only a translation" in text
    assert "component 2" in text and "left where it is" in text
    assert deformer.translated_components == (1,) and deformer.still_components == (2,)
    X0 = P + 0.01
    T = np.array([P[0], P[8] + [0.0, 1.5], P[na + 5] + [3.0, -1.0]])
    X = deformer.solve(T, x0=X0, iterations=50).X
    X1 = X0.copy()
    X1[in_b[1:]] += [[0.0, 0.2 * k] for k in range(1, nb)]  # any shape in x0
    X = deformer.solve(T, x0=X1, iterations=50).X
    assert np.allclose(X[in_b], X1[in_b] + T[2] - X1[na + 5], atol=1e-14)  # translated as it is in x0
    assert np.allclose(deformer.solve(T).X[in_b], P[in_b] + [3.0, -1.0], atol=1e-14)  # by default: the rest shape
    assert np.array_equal(X[in_c], X0[in_c]) and np.array_equal(X[-1], X0[-1])  # where they were
    assert np.array_equal(X[[0, 8]], T[:2]) and np.abs(X[:na] - P[:na]).max() > 0.5


# --- ill-posed input ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def small():
    P, F = grid_mesh(4, 2, 4.0, 1.0)
    P2, F2 = union((P, F), grid_mesh(1, 1, origin=(8.0, 0.0)), unused=[[30.0, 0.0]])
    return P, F, P2, F2


@pytest.mark.parametrize("handles, match", [
    ([], "handles is empty"),
    (3, "must be a sequence"),
    ("0,1", "must be a sequence"),
    ([0, 99], r"handles\[1\] = 99 is not a vertex: expected 0\.\.14"),
    ([0, -1], r"handles\[1\] = -1 is not a vertex"),
    ([0, 1.0], r"handles\[1\] must be a vertex index"),
    ([0, True], r"handles\[1\] must be a vertex index"),
    ([0, 4, 0], r"handles\[2\] = 0 repeats vertex 0 of handles\[0\]"),
    ([0, (4, 9, 4)], r"handles\[1\]\[2\] = 4 repeats vertex 4 of an earlier entry of the same region"),
    ([0, (3, 4), (8, 9)], r"handles\[1\] and handles\[2\] are regions that share triangle"),
    ([0, ()], r"handles\[1\] is an empty region"),
    ([0, "4"], r"handles\[1\] must be a vertex index"),
])
def test_bad_handles(small, handles, match):
    P, F, _, _ = small
    with pytest.raises(ArrayError, match=match):
        ARAPDeformer(P, F, handles)


def test_handle_on_an_unused_vertex_or_a_region_across_components(small):
    _, _, P2, F2 = small
    with pytest.raises(ArrayError, match=r"handles\[1\] = 19 is a vertex that no triangle uses"):
        ARAPDeformer(P2, F2, [0, 19])
    with pytest.raises(ArrayError, match=r"handles\[1\] is a region across 2 components"):
        ARAPDeformer(P2, F2, [0, (4, 15)])


@pytest.mark.parametrize("targets, match", [
    ([[0.0, 0.0], [np.nan, 1.0]], r"targets row 1 has a non-finite coordinate"),
    ([[np.inf, 0.0], [1.0, 1.0]], r"targets row 0 has a non-finite coordinate"),
    ([[0.0, 0.0]], r"targets must have shape \(2, 2\), one row per handle, got \(1, 2\)"),
    ([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]], r"targets must have shape \(n, 2\)"),
    ([["a", 0.0], [1.0, 1.0]], r"targets must be real numbers"),
    ([[1e300, 0.0], [1.0, 1.0]], r"targets row 0 has a coordinate beyond"),
    ([[1j, 0.0], [1.0, 1.0]], r"targets must be real numbers"),
])
def test_bad_targets(small, targets, match):
    P, F, _, _ = small
    deformer = ARAPDeformer(P, F, [0, 14])
    with pytest.raises(ArrayError, match=match):
        deformer.solve(targets)


def test_bad_options(small):
    P, F, _, _ = small
    with pytest.raises(ArrayError, match="weights must be one of uniform, area"):
        ARAPDeformer(P, F, [0, 14], weights="cotan")
    deformer = ARAPDeformer(P, F, [0, 14])
    T = deformer.anchors + 1
    with pytest.raises(ArrayError, match="iterations must be an integer >= 0 and <= [0-9]+; got -1"):
        deformer.solve(T, iterations=-1)
    with pytest.raises(ArrayError, match="iterations must be an integer"):
        deformer.solve(T, iterations=2.0)
    for tol in (-1.0, float("nan"), "1e-3"):
        with pytest.raises(ArrayError, match="tol must be a finite number >= 0"):
            deformer.solve(T, tol=tol)
    with pytest.raises(ArrayError, match=r"x0 must have shape \(15, 2\)"):
        deformer.solve(T, x0=P[:3])


def test_with_handles_is_a_fresh_deformer_with_those_handles():
    P, F, left, right = bar()
    first = quiet(P, F, [int(left[0]), int(right[0])], weights="area")
    handles = [tuple(left), int(right[0]), int(right[-1])]
    T = np.array([[0.5, 0.5], [3.0, 2.0], [3.0, 3.0]])
    other = first.with_handles(handles)
    assert other.handles == (tuple(int(v) for v in left), int(right[0]), int(right[-1]))
    expected = quiet(P, F, handles, weights="area").solve(T, iterations=6, tol=0).X
    assert np.array_equal(other.solve(T, iterations=6, tol=0).X, expected)
    assert first.handles == (int(left[0]), int(right[0]))  # unchanged, and still solves as before
    T2 = np.array([P[left[0]], [4.0, 2.0]])
    assert np.array_equal(first.solve(T2, iterations=3, tol=0).X,
                          quiet(P, F, first.handles, weights="area").solve(T2, iterations=3, tol=0).X)


# --- random meshes ------------------------------------------------------------------------------------

@mg.profile(40)
@given(mesh=mg.meshes(), data=st.data())
def test_random_handles_reach_their_targets_and_the_energy_never_rises(mesh, data):
    P, F = mesh
    used = np.unique(F)
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    count = data.draw(st.integers(2, min(5, len(used))))
    chosen = rng.choice(used, size=count, replace=False)
    weights = data.draw(st.sampled_from(["uniform", "area"]))
    size = mg.scale(P)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputWarning)  # a Delaunay mesh may come in pieces
        deformer = ARAPDeformer(P, F, list(chosen), weights=weights)
    T = P[chosen] + rng.normal(scale=0.3 * size, size=(count, 2))
    X = deformer.solve(T, iterations=1, tol=0).X
    energies = [deformer.energy(X)]
    for _ in range(10):
        X = deformer.solve(T, x0=X, iterations=1, tol=0).X
        energies.append(deformer.energy(X))
    solved = np.isin(deformer.labels[chosen], np.flatnonzero(np.bincount(deformer.labels[chosen]) >= 2))
    assert np.array_equal(X[chosen[solved]], T[solved])  # held exactly
    assert np.allclose(X[chosen], T, atol=1e-12 * size)  # translated pieces too, to rounding
    assert np.diff(energies).max(initial=0.0) <= 1e-9 * max(energies[0], 1e-300), energies


def test_several_pieces_with_one_handle_each_move_by_their_own_handle():
    parts = [grid_mesh(2, 2, origin=(3.0 * k, 0.0)) for k in range(3)]
    P, F = union(*parts)
    size = len(parts[0][0])
    handles = [0, size + 4, (2 * size, 2 * size + 1)]  # a pin, a pin, a two-vertex region
    with pytest.warns(InputWarning, match="components 0, 1, 2"):
        deformer = ARAPDeformer(P, F, handles)
    shifts = np.array([[1.0, 0.0], [0.0, -2.0], [5.0, 5.0]])
    result = deformer.solve(deformer.anchors + shifts)
    assert result.iterations == 0 and result.converged
    expected = P + np.repeat(shifts, size, axis=0)
    assert np.allclose(result.X, expected, atol=1e-14)


# --- large regions: checked at once -------------------------------------------------------------------

def test_a_region_as_a_list_a_tuple_or_an_array_is_the_same_handle():
    P, F, left, right = bar()
    region = [int(v) for v in right[::-1]]  # not sorted: the order is kept
    T = np.array([[0.0, 0.0], [3.5, 2.0]])
    results = []
    for as_given in (region, tuple(region), np.array(region), np.array(region, np.int32), [np.int64(v) for v in region]):
        deformer = quiet(P, F, [int(left[0]), as_given])
        assert deformer.handles == (int(left[0]), tuple(region))
        assert all(type(v) is int for v in deformer.handles[1])
        results.append(deformer.solve(T, iterations=4, tol=0).X)
    assert all(np.array_equal(X, results[0]) for X in results)


@pytest.mark.parametrize("region, match", [
    ([5, 6, 99], r"handles\[1\]\[2\] = 99 is not a vertex"),
    (np.array([5, -1]), r"handles\[1\]\[1\] = -1 is not a vertex"),
    ([5, True], r"handles\[1\]\[1\] must be a vertex index \(an integer\), got True"),
    (np.array([5.0, 6.0]), r"handles\[1\]\[0\] must be a vertex index"),
    (np.array([6, 7, 6]), r"handles\[1\]\[2\] = 6 repeats vertex 6 of an earlier entry of the same region"),
    ([6, 0], r"handles\[1\]\[1\] = 0 repeats vertex 0 of handles\[0\]"),
    (np.array([[6, 7]]), r"handles\[1\]\[0\] must be a vertex index"),
])
def test_a_bad_entry_of_a_large_region_is_named(region, match):
    P, F, _, _ = bar(nx=4, ny=2)
    with pytest.raises(ArrayError, match=match):
        ARAPDeformer(P, F, [0, region])


# --- with_handles(update=True): the factorization it rests on, corrected ------------------------------

def near(P, *points):
    """The vertex nearest each point."""
    return [int(np.argmin(np.abs(P - p).sum(axis=1))) for p in points]


def corrected_cases(P, left, right):
    """(from, to) handle sets a few held vertices apart: a pin added, removed, moved; a small region added;
    a region shrunk and a pin added."""
    two = [int(left[0]), int(right[0])]
    a, b, c, d, e = near(P, (2.0, 0.5), (1.0, 0.8), (2.5, 0.2), (2.7, 0.2), (2.6, 0.4))
    return [(two, two + [a]), (two + [a], two), (two + [a], two + [b]),
            (two, [*two, (c, d, e)]), ([tuple(left), int(right[0])], [tuple(left[:-1]), int(right[0]), a])]


@pytest.mark.parametrize("case", range(5))
def test_with_handles_update_solves_as_a_fresh_deformer_to_rounding(case):
    from shapeinterp.core.deform_update import CorrectedFactor
    P, F, left, right = bar()
    before, after = corrected_cases(P, left, right)[case]
    first = quiet(P, F, before, weights="area")
    other = first.with_handles(after, update=True)
    fresh = quiet(P, F, after, weights="area")
    assert isinstance(other._factor, CorrectedFactor)  # the correction, not a factorization
    assert other.handles == fresh.handles and np.array_equal(other.anchors, fresh.anchors)
    rng = np.random.default_rng(case)
    T = fresh.anchors + rng.normal(scale=0.4, size=fresh.anchors.shape)
    X, Y = other.solve(T, iterations=1, tol=0).X, fresh.solve(T, iterations=1, tol=0).X
    energies = [other.energy(X)]
    for _ in range(8):
        X, Y = other.solve(T, x0=X, iterations=1, tol=0).X, fresh.solve(T, x0=Y, iterations=1, tol=0).X
        energies.append(other.energy(X))
    assert np.abs(X - Y).max() <= 1e-12 * 4.0
    assert np.diff(energies).max() <= 1e-12 * energies[0]
    assert np.array_equal(other.solve(other.anchors).X, P)  # targets at rest: the rest pose, bit for bit


def test_with_handles_update_back_to_the_factored_set_is_that_factorization_and_far_sets_factor_anew():
    from shapeinterp.core.deform import UPDATE_MAX_VERTICES
    P, F, left, right = bar()
    two = [int(left[0]), int(right[0])]
    first = quiet(P, F, two)
    back = first.with_handles(two + near(P, (2.0, 0.5)), update=True).with_handles(two, update=True)
    assert back._factor is first._factor  # no held vertex differs from the factorization it rests on
    T = np.array([[0.0, 0.2], [3.0, 2.5]])
    assert np.array_equal(back.solve(T, iterations=5, tol=0).X, first.solve(T, iterations=5, tol=0).X)
    region = tuple(int(v) for v in np.flatnonzero(np.abs(P[:, 0] - 2.0) < 0.6))
    assert len(region) > UPDATE_MAX_VERTICES
    far = first.with_handles([*two, region], update=True)  # too many changed: factored anew, as a fresh one
    T3 = np.vstack([T, [[2.0, 1.5]]])
    fresh = quiet(P, F, [*two, region])
    assert np.array_equal(far.solve(T3, iterations=5, tol=0).X, fresh.solve(T3, iterations=5, tol=0).X)
    assert far.with_handles(two, update=True)._factor is not first._factor  # later updates rest on the new one


def test_corrected_solves_are_the_held_matrix_solves():
    from shapeinterp.core.deform_update import CorrectedFactor
    from shapeinterp.core.solvers import factor
    from shapeinterp.core.system import held_matrix
    P, F, left, right = bar()
    deformer = quiet(P, F, [int(left[0]), int(right[0])])
    N, lower, n = deformer._N, deformer._lower, len(P)
    rng = np.random.default_rng(11)

    def matrix(held):
        return held_matrix(n, lower.row, lower.col, lower.data, np.flatnonzero(held))

    held0 = np.zeros(n, bool)
    held0[rng.choice(n, 12, replace=False)] = True
    base = factor(matrix(held0), "cholespy", lower=True)
    for freed, held in ((0, 3), (3, 0), (2, 4)):
        held1 = held0.copy()
        held1[rng.choice(np.flatnonzero(held0), freed, replace=False)] = False
        held1[rng.choice(np.flatnonzero(~held0), held, replace=False)] = True
        direct = factor(matrix(held1), "cholespy", lower=True)
        corrected = CorrectedFactor(base, N, held0, held1)
        for b in (rng.normal(size=n), rng.normal(size=(n, 2))):
            x = corrected.solve(b)
            assert x.shape == b.shape
            assert np.abs(x - direct.solve(b)).max() <= 1e-11 * np.abs(direct.solve(b)).max()

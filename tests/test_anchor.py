"""The anchor: parsing, the default, one validation with one message per problem,
per-frame anchors and the public anchor path."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import AnchorError, ARAPInterpolator, ArrayError, Mesh
from shapeinterp.core.anchor import default_anchor, parse_anchor, resolve_anchor
from shapeinterp.core.geometry import rotation_matrices, signed_areas, vertex_components


def grid(k=3, offset=(0.0, 0.0)):
    xs, ys = np.meshgrid(np.arange(k + 1.0), np.arange(k + 1.0))
    V = np.stack([xs.ravel(), ys.ravel()], 1) + offset
    idx = np.arange((k + 1) ** 2).reshape(k + 1, k + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    return V, np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])


def turned(V, deg, shift=(0.0, 0.0)):
    return V @ rotation_matrices(np.array([np.radians(deg)]))[0].T + shift


@pytest.fixture
def two_pieces():
    """Two 3x3 grids side by side, and a loose vertex 0 used by no triangle."""
    V1, F1 = grid(3)
    V2, F2 = grid(3, (10.0, 0.0))
    V = np.concatenate([[[-5.0, -5.0]], V1 ** 1.2, V2])  # uneven areas in the first piece
    F = np.concatenate([F1 + 1, F2 + 1 + len(V1)])
    Q = np.concatenate([[[-6.0, -4.0]], turned(V1 ** 1.2, 100.0, (1.0, 2.0)), turned(V2, -70.0, (3.0, 1.0))])
    Q[5] += 0.3  # not a rigid motion
    return V, Q, F


# --- parsing ---------------------------------------------------------------------

@pytest.mark.parametrize("text, anchor", [("12", 12), (" 12 ", 12), ("0", 0), ("centroid", "centroid"),
                                          (" centroid ", "centroid"), ("3,17", (3, 17)), (" 3 , 17 ", (3, 17))])
def test_parse_anchor(text, anchor):
    got = parse_anchor(text)
    assert got == anchor and type(got) is type(anchor)


@pytest.mark.parametrize("text", ["abc", "", " ", "1.0", "3,", ",3", "3;17", "Centroid", "1e3", "٣"])
def test_parse_anchor_refuses_other_text_with_one_message(text):
    with pytest.raises(AnchorError) as info:
        parse_anchor(text)
    assert str(info.value) == ("expected a 0-based vertex index, a comma-separated list of them, "
                               f"or 'centroid', got {text!r}")


def test_anchor_error_is_an_array_error_exported_from_core():
    assert issubclass(AnchorError, ArrayError) and core.AnchorError is AnchorError
    assert "AnchorError" in core.__all__


# --- the default -----------------------------------------------------------------

def test_default_anchor_is_vertex_0_when_used_else_centroid():
    assert default_anchor(np.array([True, False])) == 0
    assert default_anchor(np.array([False, True])) == "centroid"


def test_default_anchor_of_the_interpolator_takes_the_centroid_when_vertex_0_is_unused(two_pieces):
    V, Q, F = two_pieces
    arap = ARAPInterpolator(V, Q, F)  # vertex 0 is used by no triangle
    assert arap.anchor == "centroid"
    V2, F2 = grid(2)
    assert ARAPInterpolator(V2, turned(V2, 30.0), F2).anchor == 0


# --- validation ------------------------------------------------------------------

LABELS = np.array([-1, 0, 0, 0, 1, 1, 1])


@pytest.mark.parametrize("anchor, canonical, pinned", [
    (1, 1, (1,)), (np.int64(4), 4, (4,)), (np.uint8(2), 2, (2,)), ("centroid", "centroid", ()),
    ([1, 4], (1, 4), (1, 4)), ((np.int32(5),), (5,), (5,)), (np.array([6, 3]), (6, 3), (6, 3)),
    (None, "centroid", ()),  # vertex 0 is unused here
])
def test_resolve_anchor_gives_the_canonical_form(anchor, canonical, pinned):
    got, got_pinned = resolve_anchor(anchor, LABELS)
    assert got == canonical and got_pinned == pinned
    assert type(got) is type(canonical) and all(type(k) is int for k in got_pinned)
    assert resolve_anchor(None, LABELS[1:]) == (0, (0,))


WHAT = "anchor must be a vertex index, a sequence of them, or 'centroid'"


@pytest.mark.parametrize("anchor, message", [
    (7, "anchor vertex 7 is outside 0..6 (the mesh has 7 vertices)"),
    (-1, "anchor vertex -1 is outside 0..6 (the mesh has 7 vertices)"),
    (0, "anchor vertex 0 is used by no triangle; pick a vertex of a triangle or 'centroid'"),
    ([2, 3], "anchor vertices 2 and 3 are in the same component; give at most one per component"),
    ((4, 1, 6), "anchor vertices 4 and 6 are in the same component; give at most one per component"),
    ((2, 2), "anchor vertices 2 and 2 are in the same component; give at most one per component"),
    (1.0, f"{WHAT}, got 1.0"),
    (True, f"{WHAT}, got True"),
    (np.float64(3), f"{WHAT}, got {np.float64(3)!r}"),
    (np.array(3), f"{WHAT}, got {np.array(3)!r}"),
    ("middle", f"{WHAT}, got 'middle'"),
    ((), f"{WHAT}, got an empty sequence; give at least one vertex or 'centroid'"),
    ([1, 4.0], f"{WHAT}, got 4.0 in [1, 4.0]"),
    ({1, 4}, f"{WHAT}, got {{1, 4}}"),
    (b"\x01", WHAT + ", got b'\\x01'"),
])
def test_resolve_anchor_refuses_with_one_message_per_problem(anchor, message):
    with pytest.raises(AnchorError) as info:
        resolve_anchor(anchor, LABELS)
    assert str(info.value) == message


def test_the_interpolator_gives_the_same_messages_everywhere_and_keeps_its_anchor(two_pieces):
    V, Q, F = two_pieces
    labels, _ = vertex_components(len(V), F)
    arap = ARAPInterpolator(V, Q, F, anchor=3)
    for bad in (0, 1.0, (), (1, 2), len(V)):
        with pytest.raises(AnchorError) as expected:
            resolve_anchor(bad, labels)
        for attempt in (lambda: ARAPInterpolator(V, Q, F, anchor=bad), lambda: arap.set_anchor(bad),
                        lambda: arap.at(0.5, anchor=bad), lambda: arap.anchor_points(0.5, anchor=bad)):
            with pytest.raises(AnchorError) as info:
                attempt()
            assert str(info.value) == str(expected.value)
        assert arap.anchor == 3


def test_the_interpolator_reports_the_canonical_anchor(two_pieces):
    V, Q, F = two_pieces
    arap = ARAPInterpolator(V, Q, F, anchor=np.int64(3))
    assert arap.anchor == 3 and type(arap.anchor) is int
    arap.set_anchor([np.int32(2), 20])
    assert arap.anchor == (2, 20)
    arap.set_anchor(None)
    assert arap.anchor == "centroid"


# --- per-frame anchors and the anchor path ---------------------------------------------

def centroids(X, F, labels, P):
    """Area-weighted centroid of each component's triangles (start areas)."""
    a = np.abs(signed_areas(P, F))
    face_labels = labels[F[:, 0]]
    out = np.zeros((labels.max() + 1, 2))
    for c in range(len(out)):
        f = face_labels == c
        out[c] = (a[f, None] * X[F[f]].mean(1)).sum(0) / a[f].sum()
    return out


@pytest.mark.parametrize("anchor", [3, "centroid", (2, 20), (20,)])
@pytest.mark.parametrize("t", [0.0, 0.3, 1.0, 1.6])
def test_anchor_points_are_the_frames_anchor_points(two_pieces, anchor, t):
    V, Q, F = two_pieces
    arap = ARAPInterpolator(V, Q, F, anchor=anchor, weights="area")
    labels = arap.labels
    X = arap.at(t)
    points = arap.anchor_points(t)
    assert points.shape == (arap.n_components, 2) == (2, 2) and points.dtype == np.float64
    expected = centroids(X, F, labels, V)
    _, pinned = resolve_anchor(anchor, labels)
    for k in pinned:
        expected[labels[k]] = X[k]
    np.testing.assert_allclose(points, expected, rtol=1e-12, atol=1e-12 * np.abs(X).max())
    # and they move on straight lines
    np.testing.assert_allclose(points, (1 - t) * arap.anchor_points(0) + t * arap.anchor_points(1), rtol=1e-12)


def test_anchor_points_of_a_one_piece_mesh():
    V, F = grid(4)
    Q = turned(V, 140.0, (2.0, -1.0))
    Q[7] += 0.2
    arap = ARAPInterpolator(V, Q, F, anchor=7)
    for t in (0.25, 0.8):
        np.testing.assert_allclose(arap.anchor_points(t)[0], arap.at(t)[7], rtol=1e-12)
        np.testing.assert_allclose(arap.anchor_points(t, "centroid"), centroids(arap.at(t, "centroid"), F,
                                                                                arap.labels, V), rtol=1e-12)


def test_a_frames_own_anchor_leaves_the_interpolators_anchor(two_pieces):
    V, Q, F = two_pieces
    arap = ARAPInterpolator(V, Q, F, anchor=3)
    for anchor in ("centroid", (2, 20), 20):
        other = ARAPInterpolator(V, Q, F, anchor=anchor)
        np.testing.assert_array_equal(arap.at(0.4, anchor=anchor), other.at(0.4))
        np.testing.assert_array_equal(arap.anchor_points(0.4, anchor), other.anchor_points(0.4))
        assert arap.anchor == 3
    np.testing.assert_array_equal(arap.at(0.4), ARAPInterpolator(V, Q, F, anchor=3).at(0.4))


def test_a_frames_own_anchor_needs_no_refactorization(two_pieces, monkeypatch):
    import shapeinterp.core.arap_system as ci

    V, Q, F = two_pieces
    arap = ARAPInterpolator(V, Q, F)
    monkeypatch.setattr(ci, "factor", lambda *a, **k: pytest.fail("refactored"))
    arap.at(0.5, anchor=(2, 20))
    arap.set_anchor(20)


# --- used vertices on the mesh -----------------------------------------------------------

def test_mesh_used_and_unused_vertices(two_pieces):
    V, _, F = two_pieces
    V = np.concatenate([V, [[50.0, 50.0]]])  # a second unused vertex, at the end
    mesh = Mesh.from_arrays(V, F)
    assert mesh.used.dtype == bool and mesh.used.shape == (len(V),)
    expected = np.ones(len(V), bool)
    expected[[0, len(V) - 1]] = False
    np.testing.assert_array_equal(mesh.used, expected)
    np.testing.assert_array_equal(mesh.unused_vertices, [0, len(V) - 1])
    assert default_anchor(mesh.used) == "centroid"

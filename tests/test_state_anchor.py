"""The app's ARAP anchor: pinning, picking, undo, its path; inverted triangles."""

from __future__ import annotations


import numpy as np

from shapeinterp.app.gui.canvas_math import CanvasTransform
from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.picking import nearest_vertex
from shapeinterp.app.history import History
from shapeinterp.app.state import AppState



# ---------------------------------------------------------------------- anchor


def test_anchor_change_moves_but_does_not_reshape(state):
    state.playback.set_t(0.5)
    before = state.frame().X.copy()
    arap = state.arap
    assert state.set_anchor(120)
    after = state.frame().X
    assert state.arap is arap  # set_anchor, no new interpolator
    shift = after - before
    np.testing.assert_allclose(shift, np.broadcast_to(shift[0], shift.shape), atol=1e-9)
    assert np.linalg.norm(shift[0]) > 1e-6
    np.testing.assert_allclose(after[120], 0.5 * (state.mesh.vertices[120] + state.Q[120]), atol=1e-9)


def assert_straight_path(path, a, b):
    """A two-pose anchor path: from ``a`` to ``b`` along the segment between them (drawn as a polyline)."""
    np.testing.assert_allclose(path[[0, -1]], [a, b], atol=1e-12)
    length = np.linalg.norm(b - a)
    if length == 0:  # a vertex that does not move
        np.testing.assert_allclose(path, np.broadcast_to(a, path.shape), atol=1e-12)
        return
    d = (b - a) / length
    off = (path - a) @ np.array([-d[1], d[0]])
    assert np.abs(off).max() < 1e-9 * max(1.0, length) and len(path) > 2


def test_anchor_position_and_path(state):
    state.set_anchor(7)
    state.playback.set_t(0.25)
    assert_straight_path(state.anchor_path(), state.mesh.vertices[7], state.Q[7])
    np.testing.assert_allclose(state.anchor_position(), state.frame().X[7], atol=1e-9)


def test_centroid_anchor(state, small):
    def area_centroid(X, F, areas):
        """Centroid of the triangles ``F`` at positions ``X``, each weighted by its ``areas`` entry."""
        return areas @ X[F].mean(axis=1) / areas.sum()

    # the 3 x 3 grid: 8 triangles of equal area, centroid (1, 1); its end pose is an
    # affine image of it (stretch by (1.5, 1), turn by 0.8 rad, shift by (3, 1))
    turn = np.array([[np.cos(0.8), -np.sin(0.8)], [np.sin(0.8), np.cos(0.8)]])
    middle = 0.5 * (np.array([1.0, 1.0]) + turn @ [1.5, 1.0] + [3.0, 1.0])
    small.playback.set_t(0.5)
    assert small.set_anchor_centroid()
    assert small.anchor == "centroid" and small.anchor_label() == "centroid"
    np.testing.assert_allclose(small.anchor_position(), middle, atol=1e-12)
    np.testing.assert_allclose(small.frame().X[small.mesh.faces].mean(axis=(0, 1)), middle, atol=1e-9)
    # the man: the start-area-weighted centroid moves on the line between its start and end
    F, P, Q = state.mesh.faces, state.mesh.vertices, state.Q
    a, b = P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]
    areas = 0.5 * np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    start, end = area_centroid(P, F, areas), area_centroid(Q, F, areas)
    assert state.set_anchor_centroid()
    for t in (0.25, 0.5, 0.9):
        state.playback.set_t(t)
        np.testing.assert_allclose(state.anchor_position(), (1 - t) * start + t * end, atol=1e-9)
        np.testing.assert_allclose(area_centroid(state.frame().X, F, areas), state.anchor_position(), atol=1e-9)


def test_invalid_anchor_keeps_previous(state):
    assert not state.set_anchor(10_000)
    assert state.anchor == 0
    assert "outside" in state.warning_line()


def test_anchor_undo_redo(state):
    assert state.set_anchor(0) and not state.history.can_undo  # the anchor already: no step
    state.set_anchor(5)
    state.set_anchor("centroid")
    assert state.undo() and state.anchor == 5
    assert state.undo() and state.anchor == 0
    assert not state.undo()
    assert state.redo() and state.anchor == 5
    state.key_down("shift+u")
    assert state.anchor == "centroid"
    state.key_down("u")
    assert state.anchor == 5


def test_anchor_history_limit(state):
    state.document.history = History(limit=2)
    for a in (1, 2, 3):
        state.set_anchor(a)
    assert state.undo() and state.undo() and not state.undo()
    assert state.anchor == 1 and state.history.can_redo


def test_pick_anchor_within_radius(state):
    tr = CanvasTransform()
    tr.fit(*state.bounds(), 800, 600)
    target = tr.world_to_screen(state.mesh.vertices[42])
    assert state.pick_anchor(target + [4.0, -3.0], tr.world_to_screen, 10.0) == 42
    assert state.anchor == 42


def test_pick_far_from_every_vertex_changes_nothing(state):
    tr = CanvasTransform()
    tr.fit(*state.bounds(), 800, 600)
    version = state.version
    assert state.pick_anchor([2.0, 2.0], tr.world_to_screen, 10.0) is None  # canvas corner
    assert state.anchor == 0 and state.version == version


def test_pick_uses_current_frame(state):
    tr = CanvasTransform()
    tr.fit(*state.bounds(), 800, 600)
    state.playback.set_t(1.0)
    where = tr.world_to_screen(state.Q[300])
    assert state.pick_anchor(where, tr.world_to_screen) == 300


def test_nearest_vertex_mask():
    pts = np.array([[0.0, 0.0], [5.0, 0.0]])
    assert nearest_vertex(pts, [1, 0], 10) == 0
    assert nearest_vertex(pts, [1, 0], 10, mask=np.array([False, True])) == 1
    assert nearest_vertex(pts, [100, 0], 10) is None


def test_anchor_path_follows_every_anchor_change_and_new_pose(state):
    state.set_anchor(7)
    assert_straight_path(state.anchor_path(), state.mesh.vertices[7], state.Q[7])
    state.set_anchor(12)
    assert_straight_path(state.anchor_path(), state.mesh.vertices[12], state.Q[12])
    state.undo()
    assert_straight_path(state.anchor_path(), state.mesh.vertices[7], state.Q[7])
    assert state.load_pose(default_files()[1])  # a new interpolator, the same anchor
    assert_straight_path(state.anchor_path(), state.mesh.vertices[7], state.Q[7])


def test_focus_inverted_names_and_cycles(man, tmp_path):
    from shapeinterp.core import write_pose
    F = man.mesh.faces
    Q = man.pose.positions.copy()
    a, b, c = F[10]
    Q[a] = Q[b] + Q[c] - Q[a]  # reflect vertex a across edge bc: triangle 10 (and maybe neighbours) inverted
    write_pose(tmp_path / "q.txt", Q)
    mesh_path = default_files()[0]
    state = AppState(load_input(mesh_path, tmp_path / "q.txt"), mesh_path, tmp_path / "q.txt")
    flipped = state.frame_at("linear", 1.0).distortion.inverted.nonzero()[0].tolist()
    assert 10 in flipped
    named = [w for w in state.warnings if "inverted" in w]
    assert named and named[0].endswith(f"({'triangles' if len(flipped) > 1 else 'triangle'} {', '.join(map(str, flipped))})")
    state.set_mode("linear")
    assert not len(state.inverted_faces())
    first = state.focus_inverted()
    assert state.playback.t == 1.0 and first in state.inverted_faces() and state.focus_requested
    faces = state.inverted_faces().tolist()
    seen = [first] + [state.focus_inverted() for _ in range(len(faces))]
    assert sorted(set(seen)) == faces and seen[-1] == seen[0], "cycles through every inverted triangle"
    state.fit()
    assert state.focus_face is None


def test_anchor_text_round_trip_and_undo_hints(state):
    from shapeinterp.core import format_anchor, parse_anchor
    for anchor in (0, 12, "centroid", (3, 40)):
        assert parse_anchor(format_anchor(anchor)) == anchor
    assert state.undo_hint() == "nothing to undo" and state.redo_hint() == "nothing to redo"
    state.set_anchor_text("centroid")
    assert format_anchor(state.anchor) == "centroid"
    assert state.undo_hint() == "undo: back to vertex 0"
    state.undo()
    assert state.redo_hint() == "redo: centroid again"

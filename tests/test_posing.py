"""Pose mode's plain state (app/posing.py): handles, drags, undo and redo, output."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from shapeinterp.app import posing
from shapeinterp.app.posing import PoseEditor, drag_budget
from shapeinterp.core import Mesh, read_mesh, read_pose
from shapeinterp.core.deform import ARAPDeformer
from shapeinterp.core.deform_update import CorrectedFactor
from tests.meshgen import edge_lengths, edges, grid_mesh, signed_areas
from tests.support.paths import ASSETS

SCALE, OFFSET = 100.0, np.array([400.0, 300.0])


def to_screen(X):
    return np.asarray(X) * SCALE + OFFSET


def screen(xy):
    return np.asarray(xy) * SCALE + OFFSET


@pytest.fixture(scope="module")
def bar():
    return read_mesh(ASSETS / "bar.obj")  # 4 x 0.25, centred on the origin


def strain(mesh, X):
    E = edges(mesh.faces)
    return np.abs(edge_lengths(X, E) / edge_lengths(mesh.vertices, E) - 1).max()


def test_bar_drag_through_a_quarter_arc_keeps_edge_lengths_and_undo_restores(bar):
    editor = PoseEditor(bar)
    left = editor.add_handle(screen([-2.0, 0.0]), to_screen)
    right = editor.add_handle(screen([2.0, 0.0]), to_screen)
    assert (left, right) == (0, 1)
    pivot, tip = editor.targets
    assert abs(pivot[0] + 2) < 0.05 and abs(tip[0] - 2) < 0.05  # vertices at the ends were picked
    rest = editor.pose
    radius = np.linalg.norm(tip - pivot)
    start_angle = math.atan2(*(tip - pivot)[::-1])
    assert editor.begin_drag(right)
    live = []
    for a in np.linspace(0, math.pi / 2, 31)[1:]:  # 3 degrees a step
        angle = start_angle + a
        X = editor.drag_to(pivot + radius * np.array([math.cos(angle), math.sin(angle)]))
        live.append(strain(bar, X))
        assert np.array_equal(X[bar.faces[0]], editor.pose[bar.faces[0]])
    editor.end_drag()
    bent = editor.pose
    assert max(live) <= 0.02, max(live)  # during the drag, each step warm-started with the budget
    assert strain(bar, bent) <= 0.02
    v = bent[editor.handles[1]] - bent[editor.handles[0]]
    assert abs(math.atan2(v[1], v[0]) - (start_angle + math.pi / 2)) < 1e-6  # the end went round the arc
    assert len(editor.inverted_triangles()) == 0
    assert editor.undo()
    assert np.array_equal(editor.pose, rest) and len(editor.handles) == 2
    assert editor.redo()
    assert np.array_equal(editor.pose, bent)
    assert editor.undo() and editor.undo()  # the second handle's addition
    assert editor.handles == (editor.handles[0],) and np.array_equal(editor.pose, rest)


def test_drag_steps_are_warm_started_with_the_budget_and_refactor_only_on_new_handles(bar, monkeypatch):
    factored = []
    real = posing.ARAPDeformer.with_handles

    def counting(self, handles, update=False):
        factored.append(handles)
        return real(self, handles, update)

    monkeypatch.setattr(posing.ARAPDeformer, "with_handles", counting)
    editor = PoseEditor(bar)
    a = editor.add_vertex_handle(int(np.argmin(bar.vertices[:, 0])))
    b = editor.add_vertex_handle(int(np.argmax(bar.vertices[:, 0])))
    assert len(factored) == 1  # the first handle set built the deformer, the second re-factored
    reference = ARAPDeformer(bar.vertices, bar.faces, editor.handles)
    editor.begin_drag(b)
    previous, T = editor.pose, editor.targets
    for step in range(1, 6):
        T[b] = T[b] + [-0.05, 0.1]
        X = editor.drag_to(T[b])
        expected = reference.solve(T, x0=previous, iterations=editor.drag_iterations, tol=0).X
        assert np.array_equal(X, expected)
        previous = X
    editor.end_drag()
    assert len(factored) == 1  # dragging never re-factors
    editor.remove_handle(a)
    editor.undo()  # back to two handles: a cached factorization
    editor.redo()
    editor.undo()
    assert len(factored) == 2  # only the removal's new set


def test_region_from_a_box_is_held_rigid(bar):
    editor = PoseEditor(bar)
    editor.add_vertex_handle(int(np.argmin(bar.vertices[:, 0])))
    k = editor.add_region_in_box(screen([1.7, -1.0]), screen([2.5, 1.0]), to_screen)
    region = np.array(editor.handles[k])
    assert len(region) > 3 and np.all(bar.vertices[region, 0] >= 1.7)
    editor.move_handle(k, editor.targets[k] + [-1.0, 1.5])
    X, P = editor.pose, bar.vertices
    d = lambda V: np.linalg.norm(V[region][:, None] - V[region][None], axis=2)  # noqa: E731
    assert np.abs(d(X) - d(P)).max() < 1e-12
    assert np.allclose(X[region].mean(0), editor.targets[k], atol=1e-12)


def test_handles_change_not_the_pose_and_refusals_leave_the_state(bar):
    start = bar.vertices @ np.array([[0.0, -1.0], [1.0, 0.0]]) + [5.0, 1.0]  # a frame: the bar turned
    editor = PoseEditor(bar, start=start)
    assert editor.add_handle(screen([40.0, 40.0]), to_screen) is None  # nothing near
    k = editor.add_handle(to_screen(start[[10]])[0], to_screen)
    assert editor.handles == (10,) and np.array_equal(editor.pose, start)
    assert any("one handle" in note for note in editor.notes)
    editor.move_handle(k, start[10] + [1.0, 2.0])  # one handle: the frame moves as it is
    assert np.allclose(editor.pose, start + [1.0, 2.0], atol=1e-13)
    before = (editor.handles, editor.pose)
    assert editor.add_region([10]) is None and "no free vertex" in editor.message
    r = editor.add_region([int(v) for v in bar.faces[5]])
    assert r == 1
    touching = [int(v) for v in bar.faces[np.flatnonzero((bar.faces == bar.faces[5][0]).any(1))[-1]]]
    assert editor.add_region(touching) is None and "share triangle" in editor.message
    assert editor.handles[0] == before[0][0] and len(editor.handles) == 2
    assert editor.remove_handle(1) and editor.handles == (10,)
    assert np.allclose(editor.pose, before[1])
    assert not editor.remove_handle(5) and "no handle 5" in editor.message


def test_handles_kept_with_a_key_restart_without_moving_the_pose(bar):
    editor = PoseEditor(bar)
    editor.add_vertex_handle(0)
    editor.add_region([1, 2, 3] if all(v in bar.faces for v in (1, 2, 3)) else [1])
    editor.move_handle(0, editor.targets[0] + [0.3, 0.4])
    again = PoseEditor(bar, start=editor.pose, handles=editor.handles)
    assert again.handles == editor.handles and np.array_equal(again.pose, editor.pose)
    assert np.allclose(again.targets, editor.targets, atol=1e-12)
    with pytest.raises(Exception, match=r"handles\[1\] = 99999 is not a vertex"):
        PoseEditor(bar, handles=[0, 99999])


def test_inverted_triangles_of_the_pose():
    P, F = grid_mesh(2, 1)
    mesh = Mesh.from_arrays(P, F)
    X = P.copy()
    X[4] = [0.5, -1.0]  # folds the triangles at vertex 4 over
    editor = PoseEditor(mesh, start=X)
    flipped = np.flatnonzero(signed_areas(P, F) * signed_areas(X, F) <= 0)
    assert len(flipped) and set(flipped) <= set(np.flatnonzero((F == 4).any(1)))
    assert np.array_equal(editor.inverted_triangles(), flipped)
    assert len(PoseEditor(mesh).inverted_triangles()) == 0


@pytest.mark.parametrize("name", ["pose.txt", "pose.obj"])
def test_save_writes_the_current_pose(bar, tmp_path, name):
    editor = PoseEditor(bar)
    editor.add_vertex_handle(0)
    editor.add_vertex_handle(int(np.argmax(bar.vertices[:, 0])))
    editor.move_handle(1, editor.targets[1] + [-0.5, 1.0])
    path = tmp_path / name
    editor.save(path)
    assert np.array_equal(read_pose(path, bar), editor.pose)
    assert not list(tmp_path.glob(".*"))  # no temporary left behind


def test_posing_state_imports_no_dear_pygui():
    code = "import sys, shapeinterp.app.posing; print('dearpygui' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_drag_budget_scales_with_the_mesh_and_refine_settles_a_paused_drag(bar):
    assert drag_budget(10_000, "numpy") == 5 and drag_budget(10_000, "numba") == 7
    assert drag_budget(100) == 64 and drag_budget(10**7) == 1
    editor = PoseEditor(bar, drag_iterations=2)
    editor.add_vertex_handle(int(np.argmin(bar.vertices[:, 0])))
    editor.add_vertex_handle(int(np.argmax(bar.vertices[:, 0])))
    assert not editor.refine()  # not dragging
    editor.begin_drag(1)
    assert not editor.refine()  # nothing moved yet
    editor.drag_to(editor.targets[1] + [-1.0, 1.0])
    first = strain(bar, editor.pose)
    settled = False
    for _ in range(200):
        if editor.refine(iterations=10):
            settled = True
            break
    assert settled and strain(bar, editor.pose) < first
    editor.end_drag()
    assert editor.undo() and np.array_equal(editor.pose, bar.vertices)


def test_distortion_against_the_rest_pose_ignores_rotation(bar):
    editor = PoseEditor(bar)
    d = editor.distortion()
    assert np.abs(d.deviation).max() < 1e-12 and np.allclose(d.area_ratio, 1.0) and not d.inverted.any()
    c, s = math.cos(1.0), math.sin(1.0)
    turned = PoseEditor(bar, start=bar.vertices @ np.array([[c, -s], [s, c]]).T + 3.0).distortion()
    assert np.abs(turned.deviation).max() < 1e-12
    stretched = PoseEditor(bar, start=bar.vertices * [1.1, 1.0]).distortion()
    assert np.allclose(stretched.deviation, np.sqrt(0.01 / 2), atol=1e-12)  # |diag(1.1, 1) - I| / |I|
    assert np.allclose(stretched.area_ratio, 1.1)


def test_undo_or_a_new_handle_during_a_drag_ends_the_drag_first(bar):
    editor = PoseEditor(bar)
    editor.add_vertex_handle(int(np.argmin(bar.vertices[:, 0])))
    editor.add_vertex_handle(int(np.argmax(bar.vertices[:, 0])))
    editor.begin_drag(1)
    editor.drag_to(editor.targets[1] + [-0.5, 1.0])
    assert editor.undo() and editor.dragging is None  # the drag, ended and undone
    assert np.array_equal(editor.pose, bar.vertices) and len(editor.handles) == 2
    editor.begin_drag(1)
    moved = editor.drag_to(editor.targets[1] + [-0.5, 1.0])
    assert editor.add_vertex_handle(5) == 2 and editor.dragging is None
    assert np.array_equal(editor.pose, moved)
    assert editor.undo() and len(editor.handles) == 2 and np.array_equal(editor.pose, moved)
    assert editor.undo() and np.array_equal(editor.pose, bar.vertices)


def test_a_pin_added_or_removed_updates_the_last_factorization(bar):
    """A third pin corrects the two-pin factorization (milliseconds at 100k triangles, not a factoring)."""

    editor = PoseEditor(bar)
    ends = [int(np.argmin(bar.vertices[:, 0])), int(np.argmax(bar.vertices[:, 0]))]
    for v in ends:
        editor.add_vertex_handle(v)
    two = editor._deformer(editor.handles)[0]
    middle = int(np.argmin(np.abs(bar.vertices[:, 0]) + np.abs(bar.vertices[:, 1])))
    editor.add_vertex_handle(middle)
    three = editor._deformer(editor.handles)[0]
    assert isinstance(three._factor, CorrectedFactor) and three._factor is not two._factor
    editor.begin_drag(2)
    X = editor.drag_to(editor.targets[2] + [0.0, 0.5])
    fresh = ARAPDeformer(bar.vertices, bar.faces, editor.handles)
    T = editor.targets
    expected = fresh.solve(T, x0=editor._drag[1].pose, iterations=editor.drag_iterations, tol=0).X
    assert np.abs(X - expected).max() < 1e-10  # the same poses, to rounding
    editor.end_drag()

"""Unit tests of the app's state object and GUI math, without any display."""

from __future__ import annotations

import logging
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from shapeinterp.app.gui.canvas_math import TRAIL_MIN_ANGLE, CanvasTransform, Layout, boundary_loops, edge_trails
from shapeinterp.app.keys import KEY_ACTIONS, SHORTCUTS, KeyLatch, resolve
from shapeinterp.app.loading import default_files, load_input, loaded_from_arrays
from shapeinterp.app.picking import nearest_vertex, triangle_at
from shapeinterp.app.export import ExportCancelled, export_animation
from shapeinterp.app.history import History
from shapeinterp.app.state import AppState
from shapeinterp.app.tasks import ExportTask, summary_samples
from shapeinterp.core import MEASURES, Mesh
from shapeinterp.core.geometry import triangle_edges


@pytest.fixture
def state(man):
    return AppState(man, *default_files())


def square(n=3):
    """A small n x n grid mesh and a rotated, stretched end pose."""
    x, y = np.meshgrid(np.arange(n, dtype=float), np.arange(n, dtype=float))
    V = np.column_stack([x.ravel(), y.ravel()])
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    angle = 0.8
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    Q = (V * [1.5, 1.0]) @ R.T + [3.0, 1.0]
    return Mesh.from_arrays(V, F), Q


@pytest.fixture
def small():
    mesh, Q = square()
    return AppState(loaded_from_arrays(mesh, Q), "grid.obj", "grid.txt")


# ---------------------------------------------------------------------- start


def test_starts_in_arap_at_t0_with_vertex0_anchor(state):
    assert (state.mode, state.playback.t, state.anchor, state.playback.frames, state.playback.playing) == ("arap", 0.0, 0, 100, False)
    np.testing.assert_allclose(state.frame().X, state.mesh.vertices, atol=1e-9)


def test_title_shows_file_names_and_mode(state):
    assert state.title() == "shapeinterp - man.obj + keyframe.txt - ARAP"
    state.set_linear()
    assert state.title().endswith("- linear")


def test_status_line_has_size_mode_t_anchor_and_frame_time(state):
    line = state.status_line(frame_ms=1.25)
    for part in ("379 vertices", "642 triangles", "ARAP", "t = 0.000", "anchor vertex 0", "1.2 ms"):
        assert part in line


# ---------------------------------------------------------------------- keys


@pytest.mark.parametrize("key, mode", [("z", "linear"), ("x", "arap")])
def test_mode_keys_set_mode_and_reset_t(state, key, mode):
    state.set_mode("linear" if mode == "arap" else "arap", reset=False)
    state.playback.set_t(0.6)
    assert state.key_down(key) is not None
    assert (state.mode, state.playback.t) == (mode, 0.0)


def test_r_resets_t_only(state):
    state.set_linear()
    state.playback.set_t(0.4)
    state.key_down("r")
    assert (state.mode, state.playback.t) == ("linear", 0.0)


def test_q_requests_quit(state):
    state.key_down("q")
    assert state.quit_requested


def test_held_key_acts_once(state):
    assert state.key_down("right") == "playback.step"
    for _ in range(10):  # key repeat while held
        assert state.key_down("right") is None
    assert state.playback.frame_index == 1
    state.key_up("right")
    state.key_down("right")
    assert state.playback.frame_index == 2


def test_keys_do_nothing_while_typing(state):
    state.playback.set_t(0.5)
    assert state.key_down("r", typing=True) is None
    assert state.playback.t == 0.5
    state.key_up("r")
    state.key_down("r")
    assert state.playback.t == 0.0


def test_shifted_keys(state):
    state.key_down("shift+/")
    assert state.help_visible
    state.key_up("/")
    state.key_down("f1")
    assert not state.help_visible
    state.key_down("shift+z")  # Shift does not stop an unshifted shortcut
    assert state.mode == "linear"


def test_control_chords_open_files_and_never_act_as_the_plain_key(state):
    version = state.version
    assert state.key_down("ctrl+o") == "request_open"
    assert state.open_requested == "mesh" and state.version > version
    state.open_requested = None
    assert state.key_down("ctrl+o") is None  # held: once
    state.key_up("o")
    state.key_down("ctrl+p")
    assert state.open_requested == "pose"
    state.key_up("p")
    state.key_down("ctrl+o")
    assert state.open_requested == "mesh"  # released, so it acts again
    assert state.key_down("ctrl+z") is None and state.mode == "arap"  # not Z
    state.key_up("o")
    state.open_requested = None
    assert state.key_down("ctrl+o", typing=True) is None and state.open_requested is None
    with pytest.raises(ValueError):
        state.request_open("export")


def test_space_plays_and_pauses(state):
    state.key_down("space")
    assert state.playback.playing
    state.key_up("space")
    state.key_down("space")
    assert not state.playback.playing


def test_home_end_and_unknown_keys(state):
    state.key_down("end")
    assert state.playback.t == 1.0
    state.key_down("home")
    assert state.playback.t == 0.0
    assert state.key_down("j") is None  # no action


def test_every_shortcut_key_maps_to_a_method(state):
    for name, _args in KEY_ACTIONS.values():
        assert callable(resolve(state, name))
    assert all(method == "" or callable(resolve(state, method)) for _, method, _ in SHORTCUTS)


def test_escape_closes_help_and_error(state):
    state.toggle_help()
    state.error = "x"
    state.key_down("escape")
    assert not state.help_visible and state.error is None


def test_key_latch():
    latch = KeyLatch()
    assert latch.press("a") and not latch.press("a")
    assert latch.held == {"a"}
    latch.release_all()
    assert latch.press("a")


# ---------------------------------------------------------------------- time and playback


def test_step_moves_one_frame_and_clamps(state):
    state.playback.step(1)
    assert state.playback.t == pytest.approx(1 / 99)
    state.playback.step(-5)
    assert state.playback.t == 0.0
    state.playback.go_end()
    state.playback.step(1)
    assert state.playback.t == 1.0


def test_step_pauses_playback(state):
    state.playback.play()
    state.playback.step(1)
    assert not state.playback.playing


def test_set_frames_keeps_t_and_changes_step(state):
    state.playback.set_t(0.5)
    state.playback.set_frames(11)
    assert (state.playback.frames, state.playback.t, state.playback.frame_index) == (11, 0.5, 5)
    state.playback.step(1)
    assert state.playback.t == pytest.approx(0.6)
    state.playback.set_frames(1)
    assert state.playback.frames == 2


def test_set_t_clamps(state):
    state.playback.set_t(3)
    assert state.playback.t == 1.0
    state.playback.set_t(-1)
    assert state.playback.t == 0.0


def test_tick_advances_one_frame_per_frame_time(state):
    state.playback.play()
    state.playback.tick(1 / state.playback.fps)
    assert state.playback.t == pytest.approx(1 / 99)
    state.playback.pause()
    assert not state.playback.tick(1.0)
    assert state.playback.t == pytest.approx(1 / 99)


def test_speed_scales_playback(state):
    state.playback.set_speed(2)
    state.playback.play()
    state.playback.tick(1 / state.playback.fps)
    assert state.playback.t == pytest.approx(2 / 99)
    state.playback.faster()
    assert state.playback.speed == 4
    state.playback.slower()
    state.playback.slower()
    assert state.playback.speed == 1
    state.playback.set_speed(1000)
    assert state.playback.speed == 20


def test_loop_wraps(state):
    state.playback.set_loop_mode("loop")
    state.playback.set_t(0.9)
    state.playback.play()
    state.playback.tick(0.2 * 99 / state.playback.fps)
    assert state.playback.t == pytest.approx(0.1)
    assert state.playback.playing


def test_pingpong_reflects_and_reverses(state):
    state.playback.set_loop_mode("pingpong")
    state.playback.set_t(0.9)
    state.playback.play()
    state.playback.tick(0.2 * 99 / state.playback.fps)
    assert state.playback.t == pytest.approx(0.9) and state.playback.direction == -1
    state.playback.tick(0.5 * 99 / state.playback.fps)
    assert state.playback.t == pytest.approx(0.4)
    state.playback.tick(0.5 * 99 / state.playback.fps)
    assert state.playback.t == pytest.approx(0.1) and state.playback.direction == 1


def test_once_stops_at_end_and_restarts(state):
    state.playback.set_loop_mode("once")
    state.playback.set_t(0.95)
    state.playback.play()
    state.playback.tick(1.0)
    assert state.playback.t == 1.0 and not state.playback.playing
    state.playback.play()
    assert state.playback.t == 0.0 and state.playback.playing


def test_l_cycles_loop_modes(state):
    modes = []
    for _ in range(3):
        state.playback.next_loop_mode()
        modes.append(state.playback.loop_mode)
    assert modes == ["pingpong", "once", "loop"]


def test_invalid_choices_raise(state):
    for call in (lambda: state.set_mode("cubic"), lambda: state.playback.set_loop_mode("x"),
                 lambda: state.display.set_measure("x"), lambda: state.display.set_color("x")):
        with pytest.raises(ValueError):
            call()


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
    state.set_anchor(5)
    state.set_anchor("centroid")
    assert state.undo_anchor() and state.anchor == 5
    assert state.undo_anchor() and state.anchor == 0
    assert not state.undo_anchor()
    assert state.redo_anchor() and state.anchor == 5
    state.key_down("shift+u")
    assert state.anchor == "centroid"
    state.key_down("u")
    assert state.anchor == 5


def test_anchor_history_limit():
    history = History(limit=2)
    for a in (1, 2, 3):
        history.record(a)
    assert history.undo(4) == 3 and history.undo(3) == 2 and history.undo(2) is None
    assert history.can_redo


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


# ---------------------------------------------------------------------- files and errors


def _snapshot(state):
    return (state.mesh, state.Q.copy(), state.mode, state.playback.t, state.anchor, state.mesh_path, state.pose_path)


def _assert_same(state, snap):
    mesh, Q, mode, t, anchor, mesh_path, pose_path = snap
    assert state.mesh is mesh
    np.testing.assert_array_equal(state.Q, Q)
    assert (state.mode, state.playback.t, state.anchor, state.mesh_path, state.pose_path) == (mode, t, anchor, mesh_path,
                                                                                      pose_path)


@pytest.mark.parametrize("text, where", [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", ":4:"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", ":4:"),
    ("", "empty"),
])
def test_bad_mesh_keeps_everything(state, tmp_path, text, where):
    state.set_linear()
    state.playback.set_t(0.3)
    state.set_anchor(9)
    snap = _snapshot(state)
    bad = tmp_path / "bad.obj"
    bad.write_text(text)
    assert not state.load_files(bad, default_files()[1])
    assert str(bad) in state.error and where in state.error
    _assert_same(state, snap)


def test_bad_pose_keeps_everything(state, tmp_path):
    state.playback.set_t(0.7)
    snap = _snapshot(state)
    bad = tmp_path / "pose.txt"
    bad.write_text("0 0\n1 1\n")
    assert not state.load_pose(bad)
    assert "pose.txt" in state.error and "vertices" in state.error
    _assert_same(state, snap)
    state.dismiss_error()
    assert state.error is None


def test_missing_file_keeps_everything(state, tmp_path):
    snap = _snapshot(state)
    assert not state.load_files(tmp_path / "nope.obj", tmp_path / "nope.txt")
    assert "nope.obj" in state.error
    _assert_same(state, snap)


def test_load_error_is_logged(state, tmp_path, caplog):
    with caplog.at_level(logging.ERROR, logger="shapeinterp"):
        state.load_pose(tmp_path / "missing.txt")
    assert "missing.txt" in caplog.text


def test_load_new_files_replaces_mesh_and_resets_anchor(state, assets_dir):
    state.set_anchor(12)
    assert state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert state.n_faces == 1368 and state.anchor == 0 and not state.history.can_undo
    assert state.title().startswith("shapeinterp - bar.obj + bar_bent.txt")
    assert state.fit_requested and state.error is None


def test_load_pose_keeps_anchor_and_shows_mirror_warning(state, tmp_path):
    state.set_anchor(12)
    mirrored = state.Q.copy()
    mirrored[:, 1] *= -1
    path = tmp_path / "mirrored.txt"
    np.savetxt(path, mirrored)
    assert state.load_pose(path)
    assert state.anchor == 12 and state.pose_path == str(path)
    assert "mirrored" in state.warning_line()
    np.testing.assert_allclose(state.Q, load_input(*default_files()).pose.positions, atol=1e-6)


def test_unused_vertex_warning_in_status(tmp_path):
    mesh_path, pose_path = default_files()
    obj = tmp_path / "unused.obj"
    obj.write_text(mesh_path.read_text() + "\nv 5 5 0\n")
    pose = tmp_path / "pose.txt"
    pose.write_text(pose_path.read_text() + "\n5 5\n")
    st = AppState(load_input(obj, pose), obj, pose)
    assert "unused" in st.warning_line() or "no triangle" in st.warning_line()


# ---------------------------------------------------------------------- display options and frames


def test_onion_color_measure_toggles(state):
    state.key_down("o")
    assert state.display.onion
    state.key_down("c")
    assert state.display.color == "plain"
    seen = []
    for _ in MEASURES:
        state.display.next_measure()
        seen.append(state.display.measure)
    assert sorted(seen) == sorted(MEASURES)


def test_frame_is_cached_until_something_changes(state):
    first = state.frame()
    assert state.frame() is first
    state.playback.set_t(0.5)
    second = state.frame()
    assert second is not first and second.t == 0.5
    np.testing.assert_allclose(second.X, state.arap.at(0.5))
    np.testing.assert_allclose(second.distortion.deviation, state.arap.distortion(second.X, 0.5).deviation)
    state.set_linear()
    np.testing.assert_allclose(state.frame().X, state.linear.at(0.0))


def test_version_increases_on_every_change(state):
    v = state.version
    state.playback.set_t(0.2)
    state.display.toggle_onion()
    assert state.version >= v + 2


def test_summaries_for_both_methods(state):
    s = state.summaries()
    assert set(s) == {"linear", "arap"}
    assert len(s["arap"].t) == 101
    assert s["arap"].max["deviation"].max() < s["linear"].max["deviation"].max()


def test_background_summaries(man):
    st = AppState(man, *default_files(), background=True)
    assert st.summaries(wait=30.0) is not None


def test_summary_samples_shrink_for_large_meshes():
    assert summary_samples(642) == 101
    assert 11 <= summary_samples(50_000) < 101
    assert summary_samples(10**9) == 11


def test_bounds_hold_start_and_end(state):
    lo, hi = state.bounds()
    for V in (state.mesh.vertices, state.Q):
        assert np.all(V.min(0) >= lo - 1e-12) and np.all(V.max(0) <= hi + 1e-12)


def test_logs_one_line_per_change(state, caplog):
    with caplog.at_level(logging.INFO, logger="shapeinterp"):
        state.key_down("z")
        state.set_anchor(3)
        state.playback.toggle_play()
        state.quit()
    messages = [r.getMessage() for r in caplog.records]
    assert messages == ["mode linear, t reset to 0", "anchor vertex 3", "play", "quit"]


def test_frame_timer_logs(caplog):
    FrameTimer = pytest.importorskip("shapeinterp.app.gui.view").FrameTimer
    timer = FrameTimer(window=4, log_every=3)
    with caplog.at_level(logging.INFO, logger="shapeinterp"):
        for ms in (1, 2, 3):
            timer.add(ms)
    assert timer.mean == 2 and timer.worst == 3
    assert "frame time: 2.0 ms mean, 3.0 ms max over 3 frames" in caplog.text


# ---------------------------------------------------------------------- export


class FakeExport:
    """Stands in for app.export.export_animation."""

    class Cancelled(Exception):
        pass

    def __init__(self, frames=50, fail=None):
        self.frames, self.fail, self.started = frames, fail, threading.Event()
        self.gate = threading.Event()

    def __call__(self, job, progress=None, cancelled=None):
        self.started.set()
        for i in range(self.frames):
            self.gate.wait(5)
            if cancelled():
                raise self.Cancelled()
            if self.fail and i == 3:
                raise OSError(self.fail)
            progress(i + 1, self.frames)
        return job


def test_export_runs_in_a_thread_with_progress(state, tmp_path):
    fake = FakeExport()
    task = state.start_export(tmp_path / "a.gif", fake, FakeExport.Cancelled)
    assert fake.started.wait(5) and task.running
    assert state.start_export("other", fake) is None  # one export at a time
    fake.gate.set()
    assert task.wait(5)
    assert (task.done, task.total, task.fraction) == (50, 50, 1.0)
    assert task.result == tmp_path / "a.gif" and "exported" in task.message()
    assert state.poll_export() is task


def test_export_cancel(state, tmp_path):
    fake = FakeExport()
    task = state.start_export(tmp_path / "a.gif", fake, FakeExport.Cancelled)
    fake.started.wait(5)
    state.cancel_export()
    fake.gate.set()
    assert task.wait(5)
    assert task.was_cancelled and task.result is None and "cancelled" in task.message()


def test_export_failure_message(state, tmp_path):
    fake = FakeExport(fail="disk full")
    fake.gate.set()
    task = state.start_export(tmp_path / "a.gif", fake, FakeExport.Cancelled)
    assert task.wait(5)
    assert task.error == "disk full" and "export failed: disk full" in task.message()


def test_export_job_from_state_with_real_exporter(small, tmp_path):
    small.playback.set_frames(4)
    small.set_anchor(2)
    job = small.export_job(tmp_path / "out.json", "json", "arap", 10, (64, 64), False)
    assert job.anchor == 2 and job.frames == 4 and job.format == "json"
    task = small.start_export(job)
    assert task.wait(30) and task.error is None, task.message()
    assert (tmp_path / "out.json").is_file()


def test_export_cancel_with_real_exporter_leaves_no_file(small, tmp_path):
    job = small.export_job(tmp_path / "out.gif", "gif", "both", 10, (64, 64), True)
    assert job.side_by_side and job.onion
    task = ExportTask(job, export_animation, ExportCancelled)
    task.cancel()  # cancelled before the first frame
    task.start().wait(30)
    assert task.was_cancelled, task.message()
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------- GUI math


def test_transform_fit_centres_and_flips_y():
    tr = CanvasTransform()
    tr.fit([0, 0], [2, 1], 400, 300, margin=0.0)
    np.testing.assert_allclose(tr.world_to_screen([[0, 0], [2, 1]]), [[0, 250], [400, 50]])
    np.testing.assert_allclose(tr.world_to_screen([1, 0.5]), [200, 150])


def test_transform_roundtrip_zoom_and_pan():
    tr = CanvasTransform()
    tr.fit([-1, -1], [1, 1], 500, 400)
    p = np.array([[0.3, -0.2], [1.0, 2.0]])
    np.testing.assert_allclose(tr.screen_to_world(tr.world_to_screen(p)), p)
    cursor = np.array([120.0, 80.0])
    under = tr.screen_to_world(cursor)
    tr.zoom_at(cursor, 1.5)
    np.testing.assert_allclose(tr.world_to_screen(under), cursor)
    before = tr.world_to_screen(p)
    tr.pan(10, -5)
    np.testing.assert_allclose(tr.world_to_screen(p), before + [10, -5])


def test_layout_fits_the_viewport():
    for w, h in ((1280, 820), (800, 600), (2560, 1440)):
        lay = Layout.from_viewport(w, h, 23)
        assert lay.canvas_w + lay.scale_w + lay.side_w < w and lay.canvas_h < h
        assert min(lay.canvas_w, lay.canvas_h, lay.plot_h) > 0


def test_boundary_loops_of_grid():
    mesh, _ = square(3)
    loops = boundary_loops(mesh.faces)
    assert len(loops) == 1 and loops[0][0] == loops[0][-1] and len(loops[0]) == 9


def test_boundary_loops_two_parts(assets_dir):
    loaded = load_input(assets_dir / "two_parts.obj", assets_dir / "two_parts_pose.txt")
    assert len(boundary_loops(loaded.mesh.faces)) == 2


def _walked(trails):
    """The edges the paths walk, as sorted vertex pairs with their counts."""
    pairs = np.sort(np.concatenate([np.stack([t[:-1], t[1:]], axis=1) for t in trails]), axis=1)
    return np.unique(pairs, axis=0, return_counts=True)


def _turn_cosines(P, trail):
    a, b = P[trail[:-2]] - P[trail[1:-1]], P[trail[2:]] - P[trail[1:-1]]
    return (a * b).sum(axis=1) / (np.hypot(*a.T) * np.hypot(*b.T))


@pytest.mark.parametrize("name", ["one triangle", "grid", "man", "two_parts"])
def test_edge_trails_walk_every_edge_once_or_twice_in_few_paths(name, man, assets_dir):
    if name == "one triangle":
        P, F = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 2]])
    elif name == "grid":
        mesh, _ = square(6)
        P, F = mesh.vertices, mesh.faces
    elif name == "man":
        P, F = man.mesh.vertices, man.mesh.faces
    else:
        loaded = load_input(assets_dir / "two_parts.obj", assets_dir / "two_parts_pose.txt")
        P, F = loaded.mesh.vertices, loaded.mesh.faces
    trails = edge_trails(F, P)
    edges = np.unique(triangle_edges(F), axis=0)
    walked, counts = _walked(trails)
    assert np.array_equal(walked, edges)  # every edge, and nothing else
    assert set(counts.tolist()) <= {1, 2}
    odd = int((np.bincount(edges.ravel()) % 2).sum())
    assert (counts == 2).sum() <= odd // 2  # an edge twice only to pair two odd vertices
    assert all(len(t) >= 2 and len(t) <= 4096 for t in trails)
    for t in trails:  # no joint going (nearly) straight back
        cos = _turn_cosines(P, t)
        assert np.all(cos <= np.cos(np.radians(TRAIL_MIN_ANGLE)) + 1e-12)
    if name == "one triangle":
        assert len(trails) == 1 and trails[0][0] == trails[0][-1]
    if name == "man":  # far fewer draw items than triangles (642)
        assert len(trails) < 60


def test_edge_trails_split_long_paths_and_the_empty_mesh():
    mesh, _ = square(12)
    trails = edge_trails(mesh.faces, mesh.vertices, max_points=10)
    assert max(len(t) for t in trails) == 10
    walked, counts = _walked(trails)
    assert np.array_equal(walked, np.unique(triangle_edges(mesh.faces), axis=0))
    assert edge_trails(np.zeros((0, 3), np.int64)) == []


def test_triangle_at():
    mesh, _ = square(2)
    assert triangle_at(mesh.vertices, mesh.faces, [0.8, 0.2]) == 0
    assert triangle_at(mesh.vertices, mesh.faces, [0.2, 0.8]) == 1
    assert triangle_at(mesh.vertices, mesh.faces, [3, 3]) is None


def test_no_module_outside_the_gui_package_loads_dear_pygui():
    """Import every module of the package but those of app/gui/ in a fresh interpreter."""
    import importlib
    import pkgutil

    packages = [importlib.import_module(f"shapeinterp{p}")
                for p in ("", ".core", ".app", ".app.export", ".assets", ".app.gui")]
    names = [p.__name__ for p in packages] + [m.name for p in packages[:-1]
                                              for m in pkgutil.iter_modules(p.__path__, p.__name__ + ".")]
    names += ["shapeinterp.app.gui.canvas_math"]
    assert "shapeinterp.app.state" in names and "shapeinterp.app.cli" in names
    code = ("import importlib, sys\n"
            f"for name in {names!r}:\n"
            "    importlib.import_module(name)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'dearpygui'))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_tick_is_cheap(state):
    state.playback.play()
    start = time.perf_counter()
    for _ in range(1000):
        state.playback.tick(0.016)
    assert time.perf_counter() - start < 0.5


def test_typed_path_in_a_file_dialog(monkeypatch, tmp_path):
    from shapeinterp.app.loading import typed_path

    monkeypatch.setenv("HOME", str(tmp_path))
    assert typed_path("/data/assets", "/home/me/art/badnum.obj") == Path("/home/me/art/badnum.obj")
    assert typed_path("/data/assets", "~/art/a.obj") == tmp_path / "art" / "a.obj"
    assert typed_path("/data/assets", "sub/a.obj") == Path("/data/assets/sub/a.obj")


def test_a_bad_mesh_is_reported_before_a_pose_is_asked_for(state, tmp_path):
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0\nv 1 x\n")
    assert state.read_mesh(broken) is None and state.error.startswith(f"{broken}:2: ")
    mesh, notes = state.read_mesh(default_files()[0])
    assert mesh.n_vertices == 379 and notes == ()
    assert state.load_files(*default_files(), mesh=(mesh, notes)) and state.mesh is mesh


def test_warnings_can_be_dismissed_and_are_replaced_on_the_next_load(state):
    assert not state.set_anchor(999999)
    assert "anchor vertex 999999 is outside" in state.warning_line()
    state.close_help()  # Esc with no help or error shown: the warnings go
    assert state.warning_line() == ""
    assert not state.set_anchor(999999)
    assert state.load_pose(default_files()[1])  # a new load replaces the old notice
    assert "999999" not in state.warning_line()
    state.toggle_help()
    state.close_help()  # Esc closes the help first, warnings stay
    assert not state.help_visible


def test_frames_below_the_limit_say_what_they_became_and_speed_has_fps(state):
    state.playback.set_frames(1)
    assert state.playback.frames == 2 and "frames must be 2..100000: 1 became 2" in state.warning_line()
    state.playback.set_speed(2.0)
    assert state.playback.effective_fps == 2.0 * state.playback.fps == 60.0


def test_anchor_path_follows_every_anchor_change_and_new_pose(state):
    state.set_anchor(7)
    assert_straight_path(state.anchor_path(), state.mesh.vertices[7], state.Q[7])
    state.set_anchor(12)
    assert_straight_path(state.anchor_path(), state.mesh.vertices[12], state.Q[12])
    state.undo_anchor()
    assert_straight_path(state.anchor_path(), state.mesh.vertices[7], state.Q[7])
    assert state.load_pose(default_files()[1])  # a new interpolator, the same anchor
    assert_straight_path(state.anchor_path(), state.mesh.vertices[7], state.Q[7])


def test_held_arrow_scrubs_at_a_steady_rate(state):
    from shapeinterp.app.keys import HOLD_DELAY_S, HOLD_RATE_HZ
    kb = state.keyboard
    kb.key_down("right")
    assert state.playback.frame_index == 1
    for _ in range(10):  # the system's own repeats do nothing
        kb.key_down("right")
    kb.tick(HOLD_DELAY_S - 0.01)
    assert state.playback.frame_index == 1, "acted again before the hold delay"
    kb.tick(0.01)
    assert state.playback.frame_index == 2
    for _ in range(100):  # one second in 10 ms frames: HOLD_RATE_HZ more steps
        kb.tick(0.01)
    assert state.playback.frame_index == 2 + int(HOLD_RATE_HZ)
    kb.key_up("right")
    kb.tick(1.0)
    assert state.playback.frame_index == 2 + int(HOLD_RATE_HZ)
    state.set_mode("arap")
    kb.key_down("z")
    kb.tick(2.0)
    kb.key_down("z")
    assert state.mode == "linear" and state.playback.frame_index == 0  # Z: once per press


def test_hover_prefers_the_inverted_sliver():
    # a big triangle and an inverted sliver folded over it
    X = np.array([[0, 0], [4, 0], [0, 4], [1, 1], [1.2, 1.1], [1.1, 1.3]], dtype=float)
    F = np.array([[0, 1, 2], [3, 5, 4]])
    assert triangle_at(X, F, (1.1, 1.12)) == 1, "the smaller triangle under the cursor"
    assert triangle_at(X, F, (1.1, 1.12), inverted=[False, True]) == 1
    assert triangle_at(X, F, (3.0, 0.5)) == 0 and triangle_at(X, F, (5.0, 5.0)) is None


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


def test_every_key_action_has_a_menu_entry(state):
    from shapeinterp.app.keys import MENUS
    entries = {(e[1], tuple(e[2])) for _, items in MENUS for e in items if isinstance(e, tuple)}
    for key, (action, args) in KEY_ACTIONS.items():
        if action == "close_help":  # Esc: the overlay and the error have Close buttons, the warnings "dismiss"
            continue
        assert (action, tuple(args)) in entries, f"key {key!r} ({action}) has no menu entry"
    for action, args in entries:
        assert callable(resolve(state, action))


def test_recent_files_kept_newest_first(man, tmp_path):
    from shapeinterp.app.recent import RecentFiles
    path = tmp_path / "cfg" / "recent.json"
    recent = RecentFiles(path, limit=3)
    st = AppState(man, *default_files(), recent=recent)
    mesh, pose = (str(Path(p).resolve()) for p in default_files())
    assert RecentFiles(path).entries == [(mesh, pose)], "saved at the first load"
    for i in range(4):
        recent.add(tmp_path / f"m{i}.obj", tmp_path / f"p{i}.txt")
    recent.add(mesh, pose)  # opened again: moves to the front, no duplicate
    again = RecentFiles(path, limit=3).entries
    assert again[0] == (mesh, pose) and len(again) == 3 and len(set(again)) == 3
    assert st.open_recent(0) and st.mesh_path == mesh
    assert not st.open_recent(1) and "m3.obj" in st.error  # a file since deleted: a clear error, state kept


def test_recent_files_tolerate_a_broken_file(tmp_path, caplog):
    from shapeinterp.app.recent import RecentFiles
    path = tmp_path / "recent.json"
    for text in ("{not json", '{"recent": 3}', '[1, 2]', '{"recent": [["a", 1], "b"]}'):
        path.write_text(text)
        with caplog.at_level(logging.WARNING):
            assert RecentFiles(path).entries == []
    assert "recent files not read" in caplog.text
    (tmp_path / "ro").mkdir()
    (tmp_path / "ro").chmod(0o500)
    try:
        recent = RecentFiles(tmp_path / "ro" / "sub" / "recent.json")
        assert recent.add("a.obj", "b.txt")  # cannot save: logged, kept in memory
    finally:
        (tmp_path / "ro").chmod(0o700)


def test_mirror_choice_reloads_the_pose(tmp_path, man):
    from shapeinterp.core import write_pose
    flipped = man.pose.positions * [1.0, -1.0]
    write_pose(tmp_path / "down.txt", flipped)
    mesh_path = default_files()[0]
    st = AppState(load_input(mesh_path, tmp_path / "down.txt", interface="app"), mesh_path, tmp_path / "down.txt")
    np.testing.assert_allclose(st.Q, man.pose.positions)  # auto: corrected
    assert any("mirrored" in w and "(use mirror: never beside the anchor" in w for w in st.warnings), st.warnings
    assert st.set_mirror("never") and st.mirror == "never"
    np.testing.assert_allclose(st.Q, flipped)
    assert st.set_mirror("flip-x")
    np.testing.assert_allclose(st.Q, flipped * [-1.0, 1.0])
    (tmp_path / "down.txt").write_text("garbage\n")
    assert not st.set_mirror("auto") and st.mirror == "flip-x" and st.error


def test_anchor_text_round_trip_and_undo_hints(state):
    from shapeinterp.core import format_anchor, parse_anchor
    for anchor in (0, 12, "centroid", (3, 40)):
        assert parse_anchor(format_anchor(anchor)) == anchor
    assert state.undo_hint() == "nothing to undo" and state.redo_hint() == "nothing to redo"
    state.set_anchor_text("centroid")
    assert format_anchor(state.anchor) == "centroid"
    assert state.undo_hint() == "undo: back to vertex 0"
    state.undo_anchor()
    assert state.redo_hint() == "redo: centroid again"


def test_export_task_reports_the_encoding_stage(state, tmp_path):
    release = threading.Event()

    def exporter(job, progress=None, cancelled=None):
        for i in range(3):
            progress(i + 1, 3)
        progress.stage("encoding")
        release.wait(10)
        return job.out

    task = state.start_export(state.export_job(tmp_path / "a.gif", "gif", "arap", 30, (64, 64), False),
                              exporter=exporter)
    for _ in range(500):
        if task.stage == "encoding":
            break
        time.sleep(0.01)
    assert task.message() == "encoding the GIF (3 frames drawn)..."
    release.set()
    task.wait(10)
    assert task.message().startswith("exported")


def test_export_refuses_a_name_of_another_format_and_both_for_frames(state, tmp_path):
    from shapeinterp.app.export import ExportOptionError, validate_job
    with pytest.raises(ExportOptionError, match=r"a\.xyz: a gif export is written as a \.gif file, got '\.xyz'"):
        validate_job(state.export_job(tmp_path / "a.xyz", "gif", "arap", 30, (64, 64), False))
    with pytest.raises(ExportOptionError, match="side by side need an image format"):
        validate_job(state.export_job(tmp_path / "frames", "obj", "both", 30, (64, 64), False))
    with pytest.raises(ExportOptionError, match="written into a folder"):
        validate_job(state.export_job(tmp_path / "frames.gif", "obj", "arap", 30, (64, 64), False))
    validate_job(state.export_job(tmp_path / "frames", "obj", "arap", 30, (64, 64), False))
    validate_job(state.export_job(tmp_path / "a.GIF", "gif", "both", 30, (64, 64), False))


def test_esc_closes_the_export_dialog_first(state):
    state.open_export()
    state.toggle_help()
    state.key_down("escape")
    assert not state.export_open and state.help_visible
    state.key_up("escape")
    state.key_down("escape")
    assert not state.help_visible


def test_ghost_frames_are_the_timeline_frames_around_t_and_one_is_solved_per_step(small):
    small.display.set_onion(True)
    pb, d, calls = small.playback, small.display, []
    solve = small.interpolator.at
    small.interpolator.at = lambda time: calls.append(time) or solve(time)  # counts the solves
    last = pb.frames - 1
    small.playback.set_t(30 / last)
    ghosts = small.ghost_frames()
    wanted = [30 - 5, 30 - 10, 30 + 5, 30 + 10]
    assert [round(fade, 6) for _, fade in ghosts] == [1.0, 0.7, 1.0, 0.7]
    for (X, _), index in zip(ghosts, wanted):
        np.testing.assert_array_equal(X, solve(small.seq.time_of(index / last)))
    for step in range(1, 30):  # one frame on at a time: once the window is filled only the farthest ghost is new
        calls.clear()
        small.playback.set_t((30 + step) / last)
        assert pb.frame_index == 30 + step
        small.ghost_frames()
        if step > 20:
            assert calls == [small.seq.time_of((30 + step + 10) / last)]
    assert d.ghosts == 2 and d.ghost_spacing == 5

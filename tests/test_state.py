"""The app session without a display: start, status, frames and their cache, summaries, logs, exports."""

from __future__ import annotations

import logging
import threading
import time

import numpy as np
import pytest

from shapeinterp.app.loading import default_files
from shapeinterp.app.export import ExportCancelled, export_animation
from shapeinterp.app.state import AppState
from shapeinterp.app.tasks import ExportTask, summary_samples
from shapeinterp.core import MEASURES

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
    assert messages == ["mode linear, t reset to 0", "anchor vertex 3", "play",
                        "asked: save before quit?"]  # the anchor is an unsaved change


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


def test_tick_is_cheap(state):
    state.playback.play()
    start = time.perf_counter()
    for _ in range(1000):
        state.playback.tick(0.016)
    assert time.perf_counter() - start < 0.5


def test_frames_below_the_limit_say_what_they_became_and_speed_has_fps(state):
    state.playback.set_frames(1)
    assert state.playback.frames == 2 and "frames must be 2..100000: 1 became 2" in state.warning_line()
    state.playback.set_speed(2.0)
    assert state.playback.effective_fps == 2.0 * state.playback.fps == 60.0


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


@pytest.mark.parametrize("spacing", [5, 12])
@pytest.mark.parametrize("side_by_side", [False, True])
def test_ghost_frames_are_the_timeline_frames_around_t_and_one_is_solved_per_step(small, spacing, side_by_side):
    small.display.set_onion(True)
    small.display.set_ghosts(2, spacing)
    if side_by_side:
        small.display.toggle_side_by_side()
    pb, d, calls = small.playback, small.display, []
    solve = small.interpolator.at
    small.interpolator.at = lambda time: calls.append(time) or solve(time)  # counts the solves
    small.playback.frames = 200
    last = pb.frames - 1
    small.playback.set_t(30 / last)
    ghosts = small.ghost_frames()
    wanted = [30 - spacing, 30 - 2 * spacing, 30 + spacing, 30 + 2 * spacing]
    assert [round(fade, 6) for _, fade in ghosts] == [1.0, 0.7, 1.0, 0.7]
    for (X, _), index in zip(ghosts, wanted):
        np.testing.assert_array_equal(X, solve(small.seq.time_of(index / last)))
    for step in range(1, 60):  # one frame on at a time, as the app draws it (the frame, its twin, the ghosts):
        calls.clear()           # once the window is filled only the farthest ghost ahead is new
        small.playback.set_t((30 + step) / last)
        assert pb.frame_index == 30 + step
        small.frame()
        small.twin()
        small.ghost_frames()
        if step > 4 * spacing:
            assert calls == [small.seq.time_of((30 + step + 2 * spacing) / last)], (step, len(calls))
    assert d.ghosts == 2 and d.ghost_spacing == spacing


def test_fit_in_pose_mode_holds_the_posed_shape_and_its_pins(small):
    small.toggle_pose_mode()
    editor = small.posing
    assert editor.add_vertex_handle(8) is not None
    lo, hi = small.bounds()
    editor.move_handle(0, hi + [10.0, 5.0])  # the pin dragged far outside the animation's box
    lo2, hi2 = small.bounds()
    assert np.all(hi2 >= editor.targets[0]) and np.all(hi2 >= editor.pose[8] - 1e-9)
    assert np.all(lo2 <= lo)

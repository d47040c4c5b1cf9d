"""The timeline: stepping, frame counts, playing at a speed, loop modes."""

from __future__ import annotations


import pytest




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


def test_a_held_timeline_stops_the_clock_not_playback(state):
    pb = state.playback
    pb.toggle_play()
    pb.hold(True)
    pb.set_frame(40)
    assert not pb.tick(0.5) and pb.frame_index == 40 and pb.playing  # the drag sets t, the clock does not
    pb.set_frame(60)
    assert pb.frame_index == 60
    pb.hold(False)
    assert pb.tick(1 / pb.fps) and pb.frame_index == 61  # let go: playing goes on from where it was dropped

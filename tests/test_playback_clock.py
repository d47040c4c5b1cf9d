"""Playback follows the clock, through the real window: a 3.0 s timeline plays in 3.00 s, a slow frame or not.

The app logs the clock when each frame was on screen and the t it showed
(the test hooks' ``frames.log``); the tests compare those with the moment
playing started (the state's ``play_started``), on the same monotonic clock.
"""

from __future__ import annotations

import pytest

from shapeinterp.app.playback import Playback
from tests.support.gui import summarised_app, wait_for


#: Seconds the timeline lasts: 91 frames at 30 frames a second.
DURATION = 3.0
FRAMES = 91
#: How far the end may be off the clock.
TOLERANCE_S = 0.05
#: Seconds between a frame's tick and the previous frame on screen (the loop's bookkeeping), at most.
SLACK_S = 0.01


class FakeClock:
    def __init__(self, now=100.0):
        self.now = now

    def __call__(self):
        return self.now


def test_ticks_follow_the_clock_from_the_moment_play_starts():
    clock = FakeClock()
    pb = Playback(FRAMES, 30.0, clock=clock)
    pb.set_loop_mode("once")
    clock.now = 250.0  # long after the last tick (the loop slept): none of it is played
    assert not pb.tick()
    pb.play()
    assert pb.started == 250.0 and pb.tick() is False  # no time has passed
    clock.now += 0.5
    assert pb.tick() and pb.t == pytest.approx(0.5 / DURATION)
    clock.now += 0.4  # a slow frame: its time is played, not clamped
    pb.tick()
    assert pb.t == pytest.approx(0.9 / DURATION)
    pb.hold(True)
    clock.now += 1.0  # the timeline held: the clock does not move t
    assert not pb.tick()
    pb.hold(False)
    clock.now += DURATION
    assert pb.tick() and pb.t == 1.0 and not pb.playing and pb.ended == clock.now


def test_a_paused_playback_resumes_from_the_moment_it_resumes():
    clock = FakeClock()
    pb = Playback(FRAMES, 30.0, clock=clock)
    pb.play()
    clock.now += 0.3
    pb.tick()
    pb.pause()
    clock.now += 5.0
    pb.tick()
    pb.play()
    clock.now += 0.3
    pb.tick()
    assert pb.t == pytest.approx(0.6 / DURATION)


@pytest.fixture(scope="module")
def app(display, tmp_path_factory):
    pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")
    with summarised_app(display, tmp_path_factory.mktemp("clock")) as running:
        yield running


def play_once(app, *during):
    """Play the 3 s timeline once from t = 0 (Space, as a user does), running hook commands ``during`` it;
    returns the moments play started and reached t = 1, and the frames drawn from then on."""
    app.command(f"frames {FRAMES}", "loop_mode once", "t 0")
    app.wait_state(lambda s: s["frames"] == FRAMES and s["t"] == 0.0 and s["loop_mode"] == "once")
    before = app.state()["play_started"]  # read before Space: the app may start playing before a read after it
    app.focus()
    app.key("space")
    started = app.wait_state(lambda s: s["play_started"] not in (None, before) and s["playing"], 5,
                             "playing")["play_started"]
    for line in during:
        app.wait_state(lambda s: s["t"] > 0.2, 5, "t past 0.2")
        app.command(line)
    ended = app.wait_state(lambda s: s["play_ended"] is not None and not s["playing"], 10,
                           "the end of playback")["play_ended"]
    wait_for(lambda: any(f[1] == 1.0 for f in app.frames() if f[0] >= started), 5, "the frame of t = 1 drawn")
    return started, ended, [f for f in app.frames() if f[0] >= started]


def check_on_clock(started, ended, frames):
    """Each frame shows the t of the clock when it began (the tick right after the frame before was on
    screen), so no frame lags more than its own time, whatever the frames cost; the tick reaching t = 1 comes
    3.00 +- 0.05 s after play started (plus, at most, the one frame then being drawn)."""
    end = next(i for i, f in enumerate(frames) if f[1] == 1.0)
    for (before, *_), (drawn, t, *_) in zip(frames, frames[1:end]):
        clock = drawn - started
        assert t * DURATION <= clock + 1e-3, f"t = {t:.3f} shown {clock:.3f} s after play: ahead of the clock"
        assert clock - t * DURATION <= drawn - before + SLACK_S, \
            f"t = {t:.3f} shown {clock:.3f} s after play: {clock - t * DURATION:.3f} s behind the clock, " \
            f"more than the frame's own {drawn - before:.3f} s"
    gap = frames[end][0] - frames[end - 1][0]
    assert DURATION - 1e-3 <= ended - started <= DURATION + TOLERANCE_S + gap, \
        f"the 3 s timeline reached t = 1 after {ended - started:.3f} s (its last frame took {gap:.3f} s)"


@pytest.mark.gui
@pytest.mark.timeout(90)
def test_a_3_s_timeline_plays_in_3_s(app):
    check_on_clock(*play_once(app))


@pytest.mark.gui
@pytest.mark.timeout(90)
def test_a_slow_frame_is_dropped_not_played_slower(app):
    """A frame that takes 0.4 s (opening a large mesh, say) mid-playback: the end stays on time."""
    started, ended, frames = play_once(app, "stall 0.4")
    gaps = [b[0] - a[0] for a, b in zip(frames, frames[1:]) if b[1] < 1.0]
    assert max(gaps) >= 0.4  # the stall happened while playing
    check_on_clock(started, ended, frames)

"""The idle window sleeps, and whatever must reach it without input wakes it: through the real window.

While nothing changes the app's loop draws no frame: it sleeps until input,
a wake-up or its next deadline (``app.limits.IDLE_SLEEP_MAX_S`` at most,
longer than any wait here, so what each test sees is the wake-up, not the
end of a sleep). The state's ``loop`` tells whether it sleeps (the test
hooks write it as a sleep begins), how many sleeps began and how many
ended by a wake-up.
"""

from __future__ import annotations

import json

import pytest

from shapeinterp.app.autosave import Autosaver
from shapeinterp.app.limits import IDLE_SLEEP_MAX_S
from shapeinterp.app.loading import default_files, loaded_from_arrays
from shapeinterp.app.state import AppState
from tests.support.gui import after_all_input, summarised_app, wait_for
from tests.support.states import square

GUI = pytest.mark.gui

#: Seconds a test waits for what a wake-up brings: well inside a sleep.
WAKE_TIMEOUT = 10.0
assert WAKE_TIMEOUT < IDLE_SLEEP_MAX_S


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_the_autosave_says_when_it_is_due(tmp_path):
    """What the sleeping loop's deadline is: None with nothing to write, else the seconds until the write."""
    clock = Clock()
    mesh, Q = square()
    state = AppState(loaded_from_arrays(mesh, Q), "grid.obj", "grid.txt",
                     autosaver=Autosaver(tmp_path, interval=10.0, clock=clock))
    saver = state.autosaver
    assert saver.due_in(state.document) is None  # nothing unsaved
    state.set_anchor(4)
    assert saver.due_in(state.document) == 0.0  # the first change: at once
    assert state.poll_autosave() and saver.due_in(state.document) is None  # written
    state.set_anchor(5)
    clock.now += 4.0
    assert saver.due_in(state.document) == pytest.approx(6.0)  # 10 s after the last write
    clock.now += 6.0
    assert saver.due_in(state.document) == 0.0 and state.poll_autosave()


class FakeWaker:
    """A waker whose waits end as told: ``early`` waits end at once (input came), the others time out."""

    blocking = True

    def __init__(self):
        self.timeouts, self.early, self.woken = [], False, False

    def wait(self, timeout):
        self.timeouts.append(timeout)
        return 0.0 if self.early else timeout


def test_the_loop_settles_then_sleeps_until_a_deadline():
    Pacer = pytest.importorskip("shapeinterp.app.gui.loop", reason="needs Dear PyGui").Pacer
    waker = FakeWaker()
    pacer = Pacer(waker, settle=2, rest=0.05, longest=30.0)
    assert pacer.after_frame(False) == 0.0 and waker.timeouts == []  # something changed: no pause
    pacer.after_frame(True)
    pacer.after_frame(True)
    assert waker.timeouts == [0.05, 0.05] and pacer.sleeps == 0  # settling: rests
    pacer.after_frame(True, due=7.0)
    pacer.after_frame(True)
    assert waker.timeouts[2:] == [7.0, 30.0] and pacer.sleeps == 2  # asleep until the autosave, then longest


def test_input_during_a_rest_or_a_sleep_makes_the_loop_settle_again():
    """A click's press and release take two frames: after input the loop must draw again before sleeping."""
    Pacer = pytest.importorskip("shapeinterp.app.gui.loop", reason="needs Dear PyGui").Pacer
    waker = FakeWaker()
    pacer = Pacer(waker, settle=2, rest=0.05, longest=30.0)
    pacer.after_frame(True)
    waker.early = True
    pacer.after_frame(True)  # the last rest, ended by input
    waker.early = False
    pacer.after_frame(True)
    assert waker.timeouts == [0.05, 0.05, 0.05] and pacer.sleeps == 0  # settling again, not asleep
    pacer.after_frame(True)
    waker.early = True
    pacer.after_frame(True)  # a sleep ended by input
    waker.early = False
    pacer.after_frame(True)
    assert pacer.sleeps == 1 and waker.timeouts[-1] == 0.05


@pytest.fixture(scope="module")
def app(display, tmp_path_factory):
    pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")
    with summarised_app(display, tmp_path_factory.mktemp("idle")) as running:
        yield running


def asleep(app, where=lambda s: True):
    """Wait until the loop sleeps (in a state where ``where`` holds); returns that state."""
    return app.wait_state(lambda s: s["loop"]["asleep"] and where(s), 20, "the idle loop asleep")


@GUI
@pytest.mark.timeout(90)
def test_the_idle_loop_sleeps_and_a_command_wakes_it(app):
    s = asleep(app)
    assert s["loop"]["blocking"]  # it sleeps on the window's events, not in rests
    drawn = len(app.frames())
    app.command("t 0.25", timeout=WAKE_TIMEOUT)  # woken by the hooks' thread, not by the end of the sleep
    s = app.wait_state(lambda s: s["t"] == 0.25 and not s["loop"]["asleep"], WAKE_TIMEOUT, "t = 0.25 drawn")
    assert s["loop"]["wakes"] >= 1 and s["loop"]["sleeps"] >= 1
    assert len(app.frames()) > drawn
    asleep(app)  # and it falls asleep again


@GUI
@pytest.mark.timeout(90)
def test_input_wakes_the_sleeping_loop(app):
    sleeps = asleep(app)["loop"]["sleeps"]
    s = after_all_input(app, "a key pressed while asleep", timeout=WAKE_TIMEOUT)  # O flips the onion skin
    assert s["loop"]["sleeps"] >= sleeps
    after_all_input(app, "the onion skin back")


@GUI
@pytest.mark.timeout(90)
def test_an_autosave_due_wakes_the_sleeping_loop(app):
    """The first change is autosaved at once, the next one when the interval has passed: the loop sleeps
    until then, with no input."""
    _, pose = default_files()
    keys = len(asleep(app)["keys"])
    app.command("t 0.3", f"key_file {pose}")
    info = wait_for(lambda: next(iter(app.dir.glob("state/shapeinterp/autosave/*/autosave.json")), None),
                    WAKE_TIMEOUT, "the first autosave")
    first = json.loads(info.read_text())["revision"]
    app.command("t 0.6", f"key_file {pose}")
    asleep(app, lambda s: len(s["keys"]) == keys + 2)
    assert json.loads(info.read_text())["revision"] == first  # not written yet: due later
    wait_for(lambda: json.loads(info.read_text())["revision"] > first, 15, "the second autosave, while asleep")

"""Stress tests of the real app window under Xvfb, driven with xdotool.

One app runs for the whole module, as in ``test_gui_e2e.py``, and takes in
turn: a burst of 200 key presses with no delay, keys held down during
playback, the timeline slider dragged back and forth during playback,
the window shrunk to tiny sizes (1x1 included) and restored, and finally
Q. After each step the app must still be alive, must still act on keys, its
state file must be consistent (t in [0, 1], a known mode, a frame index
in range, a valid anchor, the canvas laid out for the real window size),
and its log must hold no traceback.

The tests depend on each other's order (the last one quits), like
``test_gui_e2e.py``. Skipped without Xvfb or xdotool on a user's
machine, failed in CI.
"""

from __future__ import annotations

import math
import random
import re
import threading
import time

import numpy as np
import pytest

from shapeinterp.app.gui.canvas_math import Layout
from shapeinterp.app.limits import SPEED
from shapeinterp.app.playback import LOOP_MODES
from shapeinterp.app.display import COLOR_MODES
from shapeinterp.core import MEASURES, METHODS
from tests.support.gui import HarnessError, RunningApp, after_all_input, canvas, mesh_pixels

pytest.importorskip("dearpygui", reason="the GUI tests need Dear PyGui")  # app.gui.view imports it
from shapeinterp.app.gui.view import LINE_H, MIN_SIZE  # noqa: E402

pytestmark = [pytest.mark.gui, pytest.mark.timeout(120)]  # a net: the tests wait on state, slowly when loaded

#: Keys of the burst (xdotool names); all act at once, none opens a dialog.
BURST_KEYS = ("z x r space Left Right Home End o c m l bracketleft bracketright").split()
BURST_LENGTH = 200
#: Log lines of the burst's keys; the first group is what the state must show after it.
BURST_LOG = (r"info: mode (linear|arap)", r"info: onion (on|off)$", r"info: color (\w+)$",
             r"info: measure (\w+)$", r"info: playback (once|loop|pingpong)$", r"info: speed (\S+)x$",
             r"info: (play$|pause at|playback ended)")
#: Seconds a key's effect may take to show in the state file.
KEY_TIMEOUT = 3.0
#: Seconds the app may take to handle the whole burst (a slow, loaded machine).
BURST_TIMEOUT = 30.0

# Where a frame sits on the timeline slider (its box is in the state): ImGui's
# default style gives 2 px grab padding and a 12 px minimum grab.
GRAB_PADDING = 2
GRAB_MIN = 12


@pytest.fixture(scope="module")
def n_vertices(man):
    return man.mesh.n_vertices


@pytest.fixture(scope="module")
def app(display, tmp_path_factory):
    with RunningApp(display, workdir=tmp_path_factory.mktemp("gui-stress")) as running:
        take_keyboard(running)
        yield running


@pytest.fixture
def watch(app, n_vertices):
    """A :class:`StateWatch` of the app during one test."""
    w = StateWatch(app, n_vertices)
    yield w
    w.stop()


# ---------------------------------------------------------------------- helpers


def take_keyboard(app, tries=4):
    """Focus the window until a key reaches the app (the first focus can come too early)."""
    for _ in range(tries):
        app.focus()
        time.sleep(0.1)
        before = app.state()["onion"]
        app.key("o")
        try:
            app.wait_state(lambda s: s["onion"] != before, 1.5, "the probe key O")
        except HarnessError:
            continue
        press(app, "o", lambda s: s["onion"] == before, "the probe key O again")
        return
    raise HarnessError("the app window never took keyboard input")


def press(app, key, predicate, what, timeout=KEY_TIMEOUT):
    """Press one key and wait until the state shows its effect."""
    app.key(key)
    return app.wait_state(predicate, timeout, f"{what} (key {key})")


def count(app, pattern):
    """Number of log lines matching ``pattern`` (a regex)."""
    return len(re.findall(pattern, app.log(), re.MULTILINE))


def last(app, pattern):
    """The first group of the last log line matching ``pattern``, or None."""
    found = re.findall(pattern, app.log(), re.MULTILINE)
    return found[-1] if found else None


def action_lines(app):
    """Log lines of user actions (not the periodic frame-time lines nor the hooks)."""
    return [line for line in app.log().splitlines()
            if "info: frame time:" not in line and "info: test hook:" not in line]


def assert_healthy(app):
    """The app runs and has printed no traceback."""
    assert app.proc.poll() is None, f"the app exited with code {app.proc.returncode}:\n{app.log()[-3000:]}"
    log = app.log()
    assert "Traceback" not in log and "Exception" not in log, log[-3000:]


def violations(s, n_vertices):
    """What is wrong with a state (from the state file): a list of str, empty if nothing."""
    bad = []
    t, frames = s.get("t"), s.get("frames")
    if not (isinstance(t, float) and math.isfinite(t) and 0.0 <= t <= 1.0):
        bad.append(f"t = {t!r}")
    if s.get("mode") not in METHODS or not s.get("title", "").endswith("ARAP" if s.get("mode") == "arap" else "linear"):
        bad.append(f"mode {s.get('mode')!r}, title {s.get('title')!r}")
    if frames != 100:  # no key changes the frame count
        bad.append(f"frames = {frames!r}")
    elif not (0 <= s.get("frame", -1) < frames and isinstance(t, float) and s["frame"] == int(round(t * (frames - 1)))):
        bad.append(f"frame {s.get('frame')!r} at t = {t!r}")
    anchor = s.get("anchor")
    if not (anchor == "centroid" or (isinstance(anchor, int) and 0 <= anchor < n_vertices)):
        bad.append(f"anchor {anchor!r}")
    if s.get("loop_mode") not in LOOP_MODES or s.get("color") not in COLOR_MODES \
            or s.get("measure") not in MEASURES:
        bad.append(f"loop {s.get('loop_mode')!r}, color {s.get('color')!r}, measure {s.get('measure')!r}")
    if not (isinstance(s.get("speed"), float) and SPEED.low <= s["speed"] <= SPEED.high):
        bad.append(f"speed {s.get('speed')!r}")
    if s.get("error") is not None or s.get("export") is not None or s.get("help"):
        bad.append(f"error {s.get('error')!r}, export {s.get('export')!r}, help {s.get('help')!r}")
    if s.get("n_faces") != 642 or not str(s.get("mesh")).endswith("man.obj"):
        bad.append(f"mesh {s.get('mesh')!r} with {s.get('n_faces')!r} triangles")
    tr = s.get("transform") or {}
    if not (math.isfinite(tr.get("scale", math.nan)) and tr["scale"] > 0 and all(map(math.isfinite, tr["offset"]))):
        bad.append(f"transform {tr!r}")
    return bad


def assert_consistent(app, n_vertices, s=None):
    """Check the invariants of a state (the app's current one by default); returns it."""
    assert_healthy(app)
    s = s or app.state()
    assert s, "no state file"
    assert not violations(s, n_vertices), (violations(s, n_vertices), s)
    lay = Layout.from_viewport(*s["viewport"], LINE_H)
    assert s["canvas_size"] == [lay.canvas_w, lay.canvas_h], s
    return s


class StateWatch:
    """Reads the state file every ~20 ms in a thread and keeps the states that break an invariant.

    The checks after each step see one moment; this sees (most of) the frames in between.
    """

    def __init__(self, app, n_vertices, interval=0.02):
        self.app, self.n_vertices, self.interval = app, n_vertices, interval
        self.bad, self.reads = [], 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="state-watch", daemon=True)
        self._thread.start()

    def _run(self):
        last = None
        while not self._stop.wait(self.interval):
            s = self.app.state()
            if not s or s == last:
                continue
            last = s
            self.reads += 1
            wrong = violations(s, self.n_vertices)
            if wrong and len(self.bad) < 20:
                self.bad.append(wrong)

    def stop(self):
        self._stop.set()
        self._thread.join(2)

    def assert_clean(self):
        self.stop()
        assert self.reads > 0, "the state file never changed"
        assert not self.bad, f"inconsistent states seen: {self.bad}"


def pause(app):
    if app.state()["playing"]:
        press(app, "space", lambda s: not s["playing"], "pause")


def play(app):
    if not app.state()["playing"]:
        press(app, "space", lambda s: s["playing"], "play")
    t = app.state()["t"]
    app.wait_state(lambda s: s["t"] != t, KEY_TIMEOUT, "t moving during playback")


def loop_forever_at_about_1x(app):
    """Loop playback at a speed in [0.7, 1.5] (predictable motion of t), paused, at t = 0."""
    pause(app)
    for _ in range(len(LOOP_MODES)):
        mode = app.state()["loop_mode"]
        if mode == "loop":
            break
        press(app, "l", lambda s: s["loop_mode"] != mode, "next loop mode")
    assert app.state()["loop_mode"] == "loop"
    for _ in range(12):
        speed = app.state()["speed"]
        if speed > 1.5:
            press(app, "bracketleft", lambda s: s["speed"] < speed, "slower")
        elif speed < 0.7:
            press(app, "bracketright", lambda s: s["speed"] > speed, "faster")
        else:
            break
    assert 0.7 <= app.state()["speed"] <= 1.5
    app.command("mode arap", "t 0", "onion 0", "color distortion", "measure deviation", "anchor 0")
    app.focus()


def timeline_x(app):
    """Window x of timeline fraction f (0: frame 0, 1: the last frame), and the slider's y."""
    x0, y0, x1, y1 = app.state()["boxes"]["timeline"]
    y = (y0 + y1) / 2
    s = app.state()
    inner = x1 - x0 - 2 * GRAB_PADDING
    grab = max(inner / s["frames"], GRAB_MIN)  # ImGui's grab of an integer slider

    def x_at(f):
        return x0 + GRAB_PADDING + grab / 2 + f * (inner - grab)

    return x_at, y


# ---------------------------------------------------------------------- tests


def test_burst_of_200_keys_leaves_app_consistent_and_every_key_working(app, n_vertices, watch):
    rng = random.Random(20240611)
    burst = [rng.choice(BURST_KEYS) for _ in range(BURST_LENGTH)]
    app.command("anchor 5")  # for U after the burst (which has no U) to undo
    app.wait_state(lambda s: s["anchor"] == 5, KEY_TIMEOUT, "anchor 5")
    before = len(action_lines(app))
    logged_before = {pattern: count(app, pattern) for pattern in BURST_LOG}
    done = app._xdotool("key", "--delay", 0, *burst, "u", timeout=20)
    assert done.returncode == 0, done.stderr
    # input is handled in order: once U has acted, so has every key of the burst
    app.wait_state(lambda s: s["anchor"] == 0, BURST_TIMEOUT, "U after the burst")
    assert_healthy(app)
    acted = len(action_lines(app)) - before - 1
    # Presses of a key repeated within the same millisecond never reach the
    # app (GLFW's X11 backend drops a key press with the same timestamp as
    # that key's previous press), so not every key acts; but many must.
    assert acted >= 10, f"only {acted} actions logged for {BURST_LENGTH} keys"
    s = assert_consistent(app, n_vertices)

    # each kind of key acted during the burst, and what the log says last agrees with the state
    for pattern, n in logged_before.items():
        assert count(app, pattern) > n, f"the burst logged no line matching {pattern!r}"
    mode, onion, color, measure, loop_mode, speed, playing = (last(app, pattern) for pattern in BURST_LOG)
    assert (mode, onion, color, measure, loop_mode) == (
        s["mode"], "on" if s["onion"] else "off", s["color"], s["measure"], s["loop_mode"])
    assert float(speed) == float(f"{s['speed']:.2g}")
    assert s["playing"] == (playing == "play"), (playing, s)

    # no key is stuck: each one still acts, once per press
    pause(app)
    app.command("t 0.5")
    press(app, "End", lambda s: s["t"] == 1.0, "t = 1")
    press(app, "Home", lambda s: s["t"] == 0.0, "t = 0")
    press(app, "Right", lambda s: s["frame"] == 1, "one frame forward")
    press(app, "Left", lambda s: s["frame"] == 0, "one frame back")
    for key, field in (("o", "onion"), ("c", "color"), ("m", "measure"), ("l", "loop_mode")):
        value = app.state()[field]
        press(app, key, lambda s: s[field] != value, f"a new {field}")
    for key, factor in (("bracketright", 2.0), ("bracketleft", 0.5)):
        n, speed = count(app, r"info: speed "), app.state()["speed"]
        app.key(key)
        app.wait_log(r"info: speed ", KEY_TIMEOUT, count=n + 1)
        expected = float(np.clip(speed * factor, SPEED.low, SPEED.high))
        assert app.wait_state(lambda s: abs(s["speed"] - expected) < 1e-9, KEY_TIMEOUT, "the new speed")
    for key, mode in (("z", "linear"), ("x", "arap")):
        app.command("t 0.5")
        press(app, key, lambda s: s["mode"] == mode and s["t"] == 0.0, f"{mode} at t = 0")
    app.command("t 0.5")
    n = count(app, r"info: t reset to 0$")
    app.key("r")
    app.wait_log(r"info: t reset to 0$", KEY_TIMEOUT, count=n + 1)
    app.wait_state(lambda s: s["t"] == 0.0, KEY_TIMEOUT, "t reset")
    loop_forever_at_about_1x(app)
    play(app)
    pause(app)
    assert_consistent(app, n_vertices)
    watch.assert_clean()


def test_held_keys_act_once_during_playback(app, n_vertices, watch):
    loop_forever_at_about_1x(app)
    play(app)
    pauses = count(app, r"info: pause at t=")
    app.hold("Right", 1.0)  # ImGui repeats a held key every 50 ms after 275 ms; the app scrubs at its own rate
    after_all_input(app, "holding Right")
    first = assert_consistent(app, n_vertices)
    assert not first["playing"]
    assert count(app, r"info: pause at t=") == pauses + 1
    paused_at = int(round(float(last(app, r"info: pause at t=([\d.]+)")) * (first["frames"] - 1)))
    # stepped on from the frame it paused at (the logged t has 3 decimals: +-1 frame), wrapping at the end
    assert (first["frame"] - paused_at) % first["frames"] >= 1, (paused_at, first)
    after_all_input(app, "a check of the frame")
    assert app.state()["frame"] == first["frame"]

    plays = count(app, r"info: play$")
    app.hold("space", 1.0)
    after_all_input(app, "holding Space")
    s = assert_consistent(app, n_vertices)
    assert s["playing"] and count(app, r"info: play$") == plays + 1
    assert count(app, r"info: pause at t=") == pauses + 1
    app.wait_state(lambda s: s["t"] != first["t"], KEY_TIMEOUT, "playback after holding Space")
    app.hold("space", 0.8)
    after_all_input(app, "holding Space again")
    s = assert_consistent(app, n_vertices)
    assert not s["playing"] and count(app, r"info: pause at t=") == pauses + 2
    assert count(app, r"info: play$") == plays + 1
    after_all_input(app, "a check of t")  # some frames later: paused, so t has not moved
    assert app.state()["t"] == s["t"]

    n = count(app, r"info: t reset to 0$")
    press(app, "r", lambda s: s["t"] == 0.0, "t reset")
    assert count(app, r"info: t reset to 0$") == n + 1
    watch.assert_clean()


def test_dragging_the_timeline_during_playback(app, n_vertices, watch):
    loop_forever_at_about_1x(app)
    x_at, y = timeline_x(app)
    # the computed slider position is right: clicks while paused land on their frames
    for f in (0.1, 0.5, 0.9):
        app.click(x_at(f), y)
        want = round(f * 99)
        s = app.wait_state(lambda s: abs(s["frame"] - want) <= 1, KEY_TIMEOUT, f"frame {want} from a click")
        assert not s["playing"]
    play(app)
    checkpoints = []

    def drag_to(f, path):
        """Wait until t follows the pointer to f; on the way it stays within the pointer's path (lo, hi).

        (Playback alone, always forward in loop mode, would have to wrap past 1 to go back.)
        """
        app.move(x_at(f), y)
        seen = []

        def arrived(s):
            seen.append(s["t"])
            return f - 0.03 <= s["t"] <= f + 0.2  # plus a frame or two of playback

        s = assert_consistent(app, n_vertices, app.wait_state(arrived, KEY_TIMEOUT, f"t following the pointer to {f}"))
        lo, hi = path[0] - 0.03, path[1] + 0.2
        assert all(lo <= t <= hi for t in seen), (f, path, seen)
        checkpoints.append((f, s["t"], s["playing"]))

    for _ in range(3):
        app.move(x_at(0.1), y)
        time.sleep(0.05)
        app._xdotool("mousedown", 1)
        try:
            for f in np.linspace(0.1, 0.75, 8):  # sweep right, slowly
                app.move(x_at(f), y)
                time.sleep(0.02)
            drag_to(0.75, (0.1, 0.75))
            for f in np.linspace(0.75, 0.15, 8):  # and back
                app.move(x_at(f), y)
                time.sleep(0.02)
            drag_to(0.15, (0.15, 0.75))
            for f in np.concatenate([np.linspace(0, 1, 25), np.linspace(1, 0, 25)]):  # and fast
                app.move(x_at(f), y)
            drag_to(0.5, (0.0, 1.0))
            # the pointer held still at 0.5 (its queued moves all seen): playback does not move t under it
            app.move(x_at(0.5), y)
            app.wait_state(lambda s: s["held"] and abs(s["t"] - 0.5) <= 1.5 / 99, KEY_TIMEOUT, "t at the pointer")
            time.sleep(0.3)
            s = app.state()
            assert abs(s["t"] - 0.5) <= 1.5 / 99 and s["playing"], s["t"]
        finally:
            app._xdotool("mouseup", 1)
        time.sleep(0.1)
    # t followed the pointer and playback went on
    for f, t, playing in checkpoints:
        assert f - 0.03 <= t <= f + 0.2 and playing, checkpoints
    t = app.state()["t"]
    s = app.wait_state(lambda s: s["t"] != t, KEY_TIMEOUT, "playback after the drags")
    assert s["playing"]
    pause(app)
    assert_consistent(app, n_vertices)
    watch.assert_clean()


def test_tiny_window_sizes_then_mesh_drawn_again(app, n_vertices, watch, tmp_path):
    loop_forever_at_about_1x(app)
    play(app)
    smallest = Layout.from_viewport(*MIN_SIZE, LINE_H)
    for w, h in ((120, 90), (40, 30), (1, 1), (120, 90), (40, 30)):
        done = app._xdotool("windowsize", app.window, w, h)
        assert done.returncode == 0, done.stderr
        # the app puts the window back to its minimum size (there is no window manager to do it)
        app.wait_state(lambda s: s["viewport"] == list(MIN_SIZE), KEY_TIMEOUT, f"the minimum after {w}x{h}")
        onion = app.state()["onion"]
        press(app, "o", lambda s: s["onion"] != onion, f"onion toggled after {w}x{h}")
        app.key("Right", "space", "c", "End", "m", "Home", "space")
        app.click(MIN_SIZE[0] // 4, 60)  # on the canvas, never on a menu
        app.click(MIN_SIZE[0] - 1, MIN_SIZE[1] - 1)
        after_all_input(app, f"the keys and clicks after {w}x{h}")
        s = assert_consistent(app, n_vertices)
        assert s["canvas_size"] == [smallest.canvas_w, smallest.canvas_h]
    done = app._xdotool("windowsize", app.window, 1000, 700)
    assert done.returncode == 0, done.stderr
    app.wait_state(lambda s: s["viewport"] == [1000, 700], KEY_TIMEOUT, "the 1000x700 viewport")
    pause(app)
    app.command("onion 0", "color distortion", "t 0.5")
    s = assert_consistent(app, n_vertices)
    restored = Layout.from_viewport(1000, 700, LINE_H)
    assert s["canvas_size"] == [restored.canvas_w, restored.canvas_h]
    (x, y), (cw, ch) = s["canvas_min"], s["canvas_size"]
    assert x >= 0 and y >= 0 and x + cw <= 1000 and y + ch <= 700, s
    image = app.screenshot(tmp_path / "restored.png")
    assert image.shape == (700, 1000, 3)
    mesh = mesh_pixels(canvas(app, image))
    assert mesh.mean() > 0.1, f"only {mesh.mean():.3f} of the canvas is drawn"
    rows, cols = np.flatnonzero(mesh.any(axis=1)), np.flatnonzero(mesh.any(axis=0))
    assert rows[-1] - rows[0] > 0.6 * ch and cols[-1] - cols[0] > 0.3 * cw  # refitted, not tiny
    onion = app.state()["onion"]
    press(app, "o", lambda s: s["onion"] != onion, "onion toggled after the restore")
    watch.assert_clean()


def test_q_exits_with_code_0_and_no_traceback(app):
    assert_healthy(app)
    app.focus()
    modified = app.state()["modified"]
    app.key("q")
    if modified:  # the bursts before changed the anchor: Q asks first, D discards
        app.wait_state(lambda s: s["prompt"] == "quit", what="the question before quitting")
        app.key("d")
    assert app.wait_exit(10) == 0
    log = app.log()
    assert "info: quit" in log and "info: closed" in log
    assert "Traceback" not in log and "Exception" not in log, log[-3000:]

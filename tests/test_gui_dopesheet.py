"""The key strip as a dopesheet and Pose mode in time, through the real window under Xvfb.

Drags, Ctrl-drags, Shift-clicks, Delete and right-clicks on the key markers
of the bundled wave scene (keys at 0, 0.8, 1.3, 1.8 and 2.8 s, 30 fps), the
auto-key toggle and a pin drag at a time without a key on the bar, and the
undo of each, checked in the state file (and looked at in screenshots).
Skipped without Xvfb or xdotool on a user's machine, failed in CI.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.support.gui import after_all_input, summarised_app
from tests.support.paths import ASSETS

pytestmark = [pytest.mark.gui, pytest.mark.timeout(120)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")

WAVE = (0.0, 0.8, 1.3, 1.8, 2.8)


@pytest.fixture(scope="module")
def app(display, tmp_path_factory):
    with summarised_app(display, tmp_path_factory.mktemp("dopesheet")) as running:
        yield running


def _reset(app):
    s = app.state()
    if s["posing"]:
        app.key("p")
        app.wait_state(lambda s: not s["posing"], what="Pose mode off")
    if s["auto_key"]:
        app.key("k")
        app.wait_state(lambda s: not s["auto_key"], what="auto-key off")
    if s["easing_menu"] is not None:
        app.key("Escape")


@pytest.fixture
def wave(app):
    _reset(app)
    app.command("resize 1280 820", f"open_scene {ASSETS / 'wave.json'}", "t 0")
    app.wait_state(lambda s: tuple(k[0] for k in s["keys"]) == WAVE and s["t"] == 0 and not s["modified"],
                   20, "the wave scene at t = 0")
    app.focus()
    after_all_input(app, "the fixture's commands")
    return app


def marker(s, k):
    """Window pixel of key k's marker."""
    x0, y0, _, y1 = s["boxes"]["key_strip"]
    return x0 + s["key_markers"][k], (y0 + y1) / 2


def px_per_s(s):
    xs = s["key_markers"]
    return (xs[-1] - xs[0]) / (s["keys"][-1][0] - s["keys"][0][0])


def times(s):
    return [round(k[0], 6) for k in s["keys"]]


def drag_marker(app, k, seconds, shot=None):
    """Drag key k's marker by ``seconds``; with ``shot``, a screenshot before the release (returns its state)."""
    s = app.state()
    x, y = marker(s, k)
    to = x + seconds * px_per_s(s)
    seen = {}

    def step(i, *_):
        seen["s"] = app.wait_state(lambda s: s["key_drag"], what=f"the drag at move {i}")
        if shot is not None and i == 2:  # the pointer at the drop: nothing edited yet, the markers shown there
            seen["s"] = app.wait_state(lambda s: abs(next(iter(s["key_drag"].values())) - s["keys"][k][0] - seconds)
                                       <= 1 / 30 + 1e-9, what="the marker at the drop")
            app.screenshot(shot)

    app.drag([(x, y), (x + np.sign(seconds) * 6, y), ((x + to) / 2, y), (to, y)], step=step)
    return seen.get("s")


def test_delete_in_a_scene_just_opened_deletes_nothing(wave):
    assert wave.state()["selected_keys"] == []
    wave.key("Delete")
    s = after_all_input(wave, "Delete")
    assert times(s) == list(WAVE) and s["undo_tip"] == "nothing to undo" and "no key selected" in s["warnings"]


def test_drag_a_marker_retimes_its_key_snapped_and_undo_puts_it_back(wave, tmp_path):
    drag_marker(wave, 1, 0.2)
    s = wave.wait_state(lambda s: len(s["keys"]) == 5 and s["keys"][1][0] != 0.8, what="key 2 moved")
    assert abs(s["keys"][1][0] - 1.0) <= 1 / 30 + 1e-9 and round(s["keys"][1][0] * 30, 6) % 1 == 0, s["keys"]
    assert s["undo_tip"].startswith("undo: move key 2 by ") and s["modified"]
    assert s["t"] == 0, "a drag (of a key not selected) leaves the time where it was"
    wave.screenshot(tmp_path / "retimed.png")
    wave.key("u")
    s = wave.wait_state(lambda s: times(s) == list(WAVE), what="the retime undone")
    drag_marker(wave, 1, 0.9)  # past key 3 (1.3 s): clamped a frame before it
    s = wave.wait_state(lambda s: s["keys"][1][0] != 0.8, what="key 2 clamped")
    assert s["keys"][1][0] == pytest.approx(1.3 - 1 / 30) and times(s)[2:] == list(WAVE[2:])


def test_ctrl_drag_copies_a_key_and_undo_removes_the_copy(wave, tmp_path):
    wave._xdotool("keydown", "ctrl")
    try:
        during = drag_marker(wave, 1, 1.5, shot=tmp_path / "copying.png")  # 0.8 s -> 2.3 s
    finally:
        wave._xdotool("keyup", "ctrl")
    assert len(during["keys"]) == 5 and list(during["key_drag"]) == ["1"], "nothing edited before the release"
    s = wave.wait_state(lambda s: len(s["keys"]) == 6, what="the copy")
    assert times(s)[:4] == list(WAVE[:4]) and times(s)[5] == 2.8
    assert abs(s["keys"][4][0] - 2.3) <= 1 / 30 + 1e-9 and s["selected_keys"] == [4]
    assert s["undo_tip"].startswith("undo: copy key 2 to ")
    wave.command("key u")  # (a U typed just after Ctrl's release could still read as Ctrl+U, no action)
    wave.wait_state(lambda s: times(s) == list(WAVE), what="the copy undone")


def test_esc_during_a_marker_drag_cancels_it(wave, tmp_path):
    s = wave.state()
    x, y = marker(s, 1)
    to, before = x + 0.3 * px_per_s(s), s["key_markers"]

    def step(i, *_):
        if i == 2:  # the pointer at the drop, the button still down: Esc
            wave.wait_state(lambda s: s["key_drag"], what="the drag")
            wave.key("Escape")
            wave.wait_state(lambda s: s["key_drag"] is None, what="Esc cancels the drag")

    wave.drag([(x, y), (x + 6, y), ((x + to) / 2, y), (to, y)], step=step)
    after_all_input(wave, "the release")
    s = wave.state()
    assert times(s) == list(WAVE) and s["undo_tip"] == "nothing to undo" and not s["modified"]
    assert s["key_markers"] == before, "the markers back where they were"


def test_shift_click_selects_two_keys_a_drag_moves_both_and_delete_removes_them(wave, tmp_path):
    s = wave.state()
    wave.click(*marker(s, 1))
    wave.wait_state(lambda s: s["selected_keys"] == [1], what="key 2 selected")
    wave._xdotool("keydown", "shift")
    try:
        wave.click(*marker(s, 3))
        wave.wait_state(lambda s: s["selected_keys"] == [1, 3], what="keys 2 and 4 selected")
    finally:
        wave._xdotool("keyup", "shift")
    wave.screenshot(tmp_path / "selected.png")
    drag_marker(wave, 1, 0.1)
    s = wave.wait_state(lambda s: s["keys"][1][0] != 0.8, what="both moved")
    shift = s["keys"][1][0] - 0.8
    assert shift > 0 and s["keys"][3][0] == pytest.approx(1.8 + shift) and s["keys"][2][0] == 1.3
    assert s["undo_tip"].startswith("undo: move 2 keys by ") and s["selected_keys"] == [1, 3]
    wave.key("Delete")
    s = wave.wait_state(lambda s: len(s["keys"]) == 3, what="both deleted")
    assert times(s) == [0.0, 1.3, 2.8] and s["undo_tip"] == "undo: delete 2 keys"
    wave.key("u")
    s = wave.wait_state(lambda s: len(s["keys"]) == 5, what="the delete undone")
    wave.key("u")
    wave.wait_state(lambda s: times(s) == list(WAVE), what="the move undone")


def test_right_click_a_marker_opens_the_easing_menu_and_sets_its_easing(wave, tmp_path):
    s = wave.state()
    wave.click(*marker(s, 2), button=3)
    s = wave.wait_state(lambda s: s["easing_menu"] is not None and "easeOutBack" in s["easing_menu"]["items"],
                        what="the easing menu")
    assert s["easing_menu"]["keys"] == [2] and s["selected_keys"] == [2]
    wave.screenshot(tmp_path / "easing_menu.png")
    wave.click(*s["easing_menu"]["items"]["easeOutBack"])
    s = wave.wait_state(lambda s: s["keys"][2][1] == "easeOutBack", what="the easing set")
    assert s["easing_menu"] is None and s["undo_tip"] == "undo: easing easeOutBack on key 3"
    assert [k[1] for k in s["keys"][:2]] == ["easeInOutSine"] * 2
    wave.key("u")
    s = wave.wait_state(lambda s: s["keys"][2][1] == "easeInOutSine", what="the easing undone")
    wave.click(*marker(s, 1), button=3)
    wave.wait_state(lambda s: s["easing_menu"] is not None and s["easing_menu"]["keys"] == [1], what="the menu again")
    wave.key("Escape")
    s = wave.wait_state(lambda s: s["easing_menu"] is None, what="Esc closes the menu")
    assert [k[1] for k in s["keys"]] == ["easeInOutSine"] * 4 + ["linear"], "and changes nothing"


def test_an_edit_while_the_easing_menu_is_open_closes_it(wave):
    s = wave.state()
    wave.click(*marker(s, 2), button=3)
    s = wave.wait_state(lambda s: s["easing_menu"] is not None and s["easing_menu"]["keys"] == [2], what="the menu")
    wave.key("Delete")  # key 3, selected by the right-click, deleted: the menu's key is another one now
    s = wave.wait_state(lambda s: len(s["keys"]) == 4, what="key 3 deleted")
    s = wave.wait_state(lambda s: s["easing_menu"] is None, what="the menu closed by the edit")
    wave.key("u")
    s = wave.wait_state(lambda s: times(s) == list(WAVE), what="the delete undone")
    assert [k[1] for k in s["keys"]] == ["easeInOutSine"] * 4 + ["linear"] and s["easing_menu"] is None


def test_pose_mode_shows_the_pose_at_t_and_auto_key_keys_a_drag(app, tmp_path):
    from shapeinterp.core import read_mesh
    _reset(app)
    V = read_mesh(ASSETS / "bar.obj").vertices
    app.command("resize 1280 820", f"open {ASSETS / 'bar.obj'} {ASSETS / 'bar_bent.txt'}", "t 0.5")
    s = app.wait_state(lambda s: len(s["keys"]) == 2 and s["t"] == 0.5 and not s["posing"], 20, "the bar at 0.5")
    at_half = s["x_digest"]
    app.command("t 0")
    app.wait_state(lambda s: s["t"] == 0, what="t = 0")
    app.focus()
    app.key("p")
    app.wait_state(lambda s: s["posing"], what="Pose mode")
    mid = (V[:, 1].min() + V[:, 1].max()) / 2
    left = int(np.argmin(V[:, 0] + np.abs(V[:, 1] - mid)))
    right = int(np.argmax(V[:, 0] - np.abs(V[:, 1] - mid)))
    for vertex in (left, right):
        app.click(*app.world_to_window(V[vertex]))
    s = app.wait_state(lambda s: len(s["handles"]) == 2, what="two pins")
    pins0 = np.array(s["pins"])
    app.key("Right")  # t changes in Pose mode: the frame at the new t, the pins on their vertices
    s = app.wait_state(lambda s: s["frame"] == 1, what="one frame on")
    app.command("t 0.5")
    s = app.wait_state(lambda s: s["t"] == 0.5 and s["posing"], what="t = 0.5 in Pose mode")
    assert s["x_digest"] == at_half, "Pose mode shows the animation's frame at t"
    assert len(s["handles"]) == 2 and np.abs(np.array(s["pins"]) - pins0).max() > 5, "the pins followed"
    app.screenshot(tmp_path / "pose_at_half.png")
    app.key("k")
    s = app.wait_state(lambda s: s["auto_key"], what="auto-key on")
    assert "auto-key on" in s["warnings"]
    x, y = np.array(s["pins"][1]) + s["canvas_min"]
    app.drag([(x, y), (x, y - 10), (x, y - 40), (x, y - 60)], step=lambda i, *_: after_all_input(app, f"move {i}"))
    s = app.wait_state(lambda s: len(s["keys"]) == 3, what="the key added by the drag")
    assert s["keys"][1][0] == 0.5 and s["undo_tip"] == "undo: auto-key: add key at 0.500 s"
    assert s["x_digest"] != at_half
    app.screenshot(tmp_path / "auto_keyed.png")
    app.key("u")
    s = app.wait_state(lambda s: len(s["keys"]) == 2, what="the key undone")
    assert s["x_digest"] == at_half and s["posing"] and len(s["handles"]) == 2
    app.key("k")
    app.wait_state(lambda s: not s["auto_key"], what="auto-key off")


def test_a_pose_not_keyed_marks_the_title_and_q_asks(app):
    from shapeinterp.core import read_mesh
    _reset(app)
    V = read_mesh(ASSETS / "bar.obj").vertices
    app.command("resize 1280 820", f"open {ASSETS / 'bar.obj'} {ASSETS / 'bar_bent.txt'}", "t 0")
    app.wait_state(lambda s: len(s["keys"]) == 2 and s["t"] == 0 and not s["modified"], 20, "the bar at 0")
    app.focus()
    app.key("p")
    app.wait_state(lambda s: s["posing"], what="Pose mode")
    mid = (V[:, 1].min() + V[:, 1].max()) / 2
    for vertex in (int(np.argmin(V[:, 0] + np.abs(V[:, 1] - mid))), int(np.argmax(V[:, 0] - np.abs(V[:, 1] - mid)))):
        app.click(*app.world_to_window(V[vertex]))
    app.wait_state(lambda s: len(s["handles"]) == 2, what="two pins")
    app.command("t 0.5")
    s = app.wait_state(lambda s: s["t"] == 0.5 and s["posing"] and len(s["handles"]) == 2, what="t = 0.5, pinned")
    assert not s["modified"] and not s["title"].endswith("*") and " * " not in s["title"], "pins alone: no change"
    x, y = np.array(s["pins"][1]) + s["canvas_min"]
    app.drag([(x, y), (x, y - 10), (x, y - 40), (x, y - 60)], step=lambda i, *_: after_all_input(app, f"move {i}"))
    s = app.wait_state(lambda s: s["modified"], what="the pose not keyed counts as unsaved")
    assert " * " in s["title"] and len(s["keys"]) == 2 and s["undo_tip"] == "nothing to undo"
    app.key("q")
    app.wait_state(lambda s: s["prompt"] == "quit", what="the question before quitting")
    app.key("Escape")
    s = app.wait_state(lambda s: s["prompt"] is None, what="cancelled")
    assert s["posing"] and s["modified"], "the pose kept"
    app.key("p")  # leaving Pose mode drops it, saying so
    s = app.wait_state(lambda s: not s["posing"] and not s["modified"], what="the pose dropped")
    assert "not keyed: dropped" in s["warnings"]

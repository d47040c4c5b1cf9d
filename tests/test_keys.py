"""The keyboard: shortcut keys, chords, held keys, typing, and the menus that list them."""

from __future__ import annotations


import pytest

from shapeinterp.app.keys import KEY_ACTIONS, SHORTCUTS, KeyLatch, resolve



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


def test_every_key_action_has_a_menu_entry(state):
    from shapeinterp.app.keys import MENUS
    entries = {(e[1], tuple(e[2])) for _, items in MENUS for e in items if isinstance(e, tuple)}
    for key, (action, args) in KEY_ACTIONS.items():
        if action == "close_help":  # Esc: the overlay and the error have Close buttons, the warnings "dismiss"
            continue
        assert (action, tuple(args)) in entries, f"key {key!r} ({action}) has no menu entry"
    for action, args in entries:
        assert callable(resolve(state, action))

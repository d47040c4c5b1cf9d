"""Pose mode in time (app/state_posing.py): the pose at t, keyed pins, auto-key, Set key and undo, on a 3 x 3 grid."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.app.keys import KEY_ACTIONS
from tests.support.dopesheet import pin_drag as drag


@pytest.fixture
def pinned(small):
    """Pose mode at t = 0 on the grid, pinned at two opposite corners (vertices 0 and 8)."""
    small.enter_pose_mode()
    assert small.posing.add_vertex_handle(0) == 0 and small.posing.add_vertex_handle(8) == 1
    small.pose_changed()
    return small


def test_changing_t_in_pose_mode_shows_the_frame_at_t_with_the_pins_on_their_vertices(pinned):
    st = pinned
    for t in (0.5, 0.25, 1.0):
        st.playback.set_t(t)
        X = st.frame().X
        np.testing.assert_array_equal(X, st.frame_at("arap", t).X)  # the sequence's frame, bit for bit
        np.testing.assert_array_equal(st.posing.targets, X[[0, 8]])  # pins where their vertices are in it
        assert st.posing.handles == (0, 8), "the pins carried across time"
    st.set_linear()
    st.playback.set_t(0.5)
    np.testing.assert_array_equal(st.frame().X, st.frame_at("linear", 0.5).X)


def test_posing_at_t_starts_from_the_frame_at_t(pinned):
    from shapeinterp.app.posing import PoseEditor
    st = pinned
    st.playback.set_t(0.5)
    start = st.frame().X.copy()
    fresh = PoseEditor(st.mesh, start=start, handles=(0, 8))  # what posing from the frame at t does
    for editor in (st.posing, fresh):
        editor.begin_drag(1)
        editor.drag_to(editor.targets[1] + [0.0, 0.01])
    np.testing.assert_allclose(st.posing.pose, fresh.pose, atol=1e-9)


def test_auto_key_drag_adds_a_key_at_t_then_updates_it_one_undo_step_each(pinned):
    st = pinned
    st.toggle_auto_key()
    assert st.auto_key and "auto-key on" in st.warning_line()
    st.playback.set_t(0.5)
    st.frame()
    drag(st, 1, [0.0, 1.0])
    assert st.seq.times == (0.0, 0.5, 1.0) and st.history.peek_undo().label == "auto-key: add key at 0.500 s"
    posed = st.posing.pose
    np.testing.assert_array_equal(st.seq.keys[1].pose, posed)
    assert st.seq.keys[1].handles == (0, 8), "the key holds its pins"
    drag(st, 0, [0.5, 0.0])  # at a key's time: that key is re-posed
    assert st.seq.times == (0.0, 0.5, 1.0) and st.history.peek_undo().label == "auto-key: pose key 2"
    assert st.undo() and np.array_equal(st.seq.keys[1].pose, posed)
    np.testing.assert_array_equal(st.frame().X, posed)  # Pose mode shows the key as it was
    assert st.undo() and st.seq.times == (0.0, 1.0)
    np.testing.assert_array_equal(st.frame().X, st.frame_at("arap", 0.5).X)
    assert st.redo() and st.seq.times == (0.0, 0.5, 1.0)
    np.testing.assert_array_equal(st.frame().X, posed)


def test_without_auto_key_a_pose_not_keyed_is_dropped_when_t_changes_with_a_notice(pinned):
    st = pinned
    assert not st.auto_key
    st.playback.set_t(0.5)
    st.frame()
    drag(st, 1, [0.0, 1.0])
    assert st.seq.times == (0.0, 1.0), "no key without auto-key"
    bent = st.frame().X.copy()
    assert not np.array_equal(bent, st.frame_at("arap", 0.5).X)  # shown while t stays
    st.playback.set_t(0.75)
    np.testing.assert_array_equal(st.frame().X, st.frame_at("arap", 0.75).X)
    assert "0.500 s was not keyed: dropped" in st.warning_line()
    st.playback.set_t(0.5)
    np.testing.assert_array_equal(st.frame().X, st.frame_at("arap", 0.5).X)  # gone for good


def test_set_key_is_shift_k_and_keys_the_pose_with_its_handles(pinned):
    st = pinned
    assert KEY_ACTIONS["k"] == ("toggle_auto_key", ()) and KEY_ACTIONS["shift+k"] == ("set_key_from_pose", ())
    st.playback.set_t(0.5)
    st.frame()
    drag(st, 1, [0.0, 1.0])
    posed = st.posing.pose
    st.key_down("shift+k")
    assert st.seq.times == (0.0, 0.5, 1.0) and st.seq.keys[1].handles == (0, 8)
    np.testing.assert_array_equal(st.seq.keys[1].pose, posed)
    st.keyboard.key_up("shift+k")
    st.key_down("k")
    assert st.auto_key, "K toggles auto-key"
    st.playback.set_t(0.75)
    st.frame()
    assert "not keyed" not in st.warning_line(), "a keyed pose is not dropped"


def test_undo_in_pose_mode_takes_back_pin_edits_first_then_the_keys(pinned):
    st = pinned
    st.toggle_auto_key()
    st.playback.set_t(0.5)
    st.frame()
    drag(st, 1, [0.0, 1.0])  # a key (the document's step)
    assert st.posing.add_vertex_handle(4) == 2  # a pin (the editor's step)
    assert st.undo() and st.posing.handles == (0, 8) and st.seq.times == (0.0, 0.5, 1.0)
    assert st.undo() and st.seq.times == (0.0, 1.0)
    assert st.redo() and st.seq.times == (0.0, 0.5, 1.0)


def test_each_key_holds_its_pins_and_nearest_keys_lend_theirs(small):
    st = small
    st.playback.set_t(0.5)
    st.enter_pose_mode()
    assert st.posing.handles == ()
    st.posing.add_vertex_handle(2)
    st.posing.add_vertex_handle(6)
    st.set_key_from_pose()
    st.leave_pose_mode()
    st.playback.set_t(1.0)
    st.enter_pose_mode()  # no pins carried: the nearest key's
    assert st.posing.handles == (2, 6)
    np.testing.assert_array_equal(st.posing.targets, st.seq.keys[2].pose[[2, 6]])
    st.posing.remove_handle(1)
    st.posing.add_vertex_handle(0)
    st.set_key_from_pose()
    assert st.seq.keys[2].handles == (2, 0)
    st.playback.set_t(0.5)  # at key 2: its own pins, where its pose has them
    st.frame()
    assert st.posing.handles == (2, 6)
    np.testing.assert_array_equal(st.posing.targets, st.seq.keys[1].pose[[2, 6]])
    st.playback.set_t(0.25)  # between keys: the pins in use carried
    st.frame()
    assert st.posing.handles == (2, 6)


def test_playback_in_pose_mode_shows_each_frame(pinned):
    st = pinned
    st.playback.play()
    st.playback.tick(0.3)
    assert st.playback.t > 0
    np.testing.assert_array_equal(st.frame().X, st.frame_at("arap", st.playback.t).X)


def test_leaving_pose_mode_with_a_pose_not_keyed_says_it_is_dropped(pinned):
    st = pinned
    drag(st, 1, [0.0, 1.0])
    st.leave_pose_mode()
    assert "not keyed: dropped" in st.warning_line()
    assert st.seq.times == (0.0, 1.0)


def test_an_auto_key_pin_drag_through_the_canvas_gestures_adds_one_key(pinned):
    from shapeinterp.app.gestures import LEFT, CanvasGestures, CanvasTransform, PanZoom
    st = pinned
    st.toggle_auto_key()
    st.playback.set_t(0.25)
    view = PanZoom(CanvasTransform(100.0, [50.0, 450.0]), 600, 500)
    gestures = CanvasGestures(st, view)
    pin = view.transform.world_to_screen(st.frame_at("arap", 0.25).X[8])  # the pin is on vertex 8 at t
    gestures.press(pin, LEFT)
    for dy in (5, 20, 40):
        gestures.move(pin - [0, dy])
    gestures.release(pin - [0, 40], LEFT)
    assert st.seq.times == (0.0, 0.25, 1.0) and st.history.peek_undo().label == "auto-key: add key at 0.250 s"
    assert st.undo() and st.seq.times == (0.0, 1.0)


def test_page_down_in_pose_mode_goes_to_the_next_key_showing_its_pose(pinned):
    st = pinned
    st.playback.set_t(0.5)
    st.frame()
    st.key_down("pagedown")
    assert st.playback.t == 1.0
    np.testing.assert_array_equal(st.frame().X, st.seq.keys[1].pose)  # the key's pose, exactly
    np.testing.assert_array_equal(st.posing.targets, st.seq.keys[1].pose[[0, 8]])

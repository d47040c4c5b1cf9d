"""The key strip as a small dopesheet (app/gestures/timeline.py, app/state_keys.py), by synthetic events.

A 3 x 3 grid with keys at 0, 1, 2 and 3 s (30 fps) on a strip 316 pixels
wide with 8 px pads: 100 pixels a second, key k at pixel 8 + 100 k.
"""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.app.gestures import LEFT, RIGHT, Modifiers
from shapeinterp.app.gestures.timeline import snapped_shift
from shapeinterp.app.sequence import SequenceEditError
from shapeinterp.core import EASINGS
from tests.support.dopesheet import px, strip_drag as drag

SHIFT, CTRL = Modifiers(shift=True), Modifiers(ctrl=True)


def test_drag_a_marker_retimes_its_key_snapped_to_frames_one_undo_step(four, strip):
    drag(strip, 1.0, 1.513)
    assert four.seq.times == pytest.approx((0.0, 1.5, 2.0, 3.0))  # 1.513 s: frame 45 of 30 fps
    assert four.seq.times[1] * 30 == pytest.approx(45, abs=1e-9)
    assert four.history.peek_undo().label == "move key 2 by 0.5 s"
    assert four.undo() and four.seq.times == (0.0, 1.0, 2.0, 3.0)
    assert four.redo() and four.seq.times[1] == pytest.approx(1.5)


def test_a_dragged_key_is_clamped_between_its_neighbours(four, strip):
    drag(strip, 1.0, 2.7)  # past key 3 at 2 s: stops a frame before it
    assert four.seq.times == pytest.approx((0.0, 2.0 - 1 / 30, 2.0, 3.0))
    assert four.seq.times[:2] == tuple(sorted(four.seq.times[:2]))
    assert snapped_shift(four.seq, 1, -5.0, [1]) == pytest.approx(1 / 30 - four.seq.times[1])


def test_while_dragging_the_markers_follow_and_nothing_is_edited_until_release(four, strip):
    strip.press(px(1.0))
    strip.move(px(1.0) + 2.0)  # within the drag threshold: not a drag yet
    assert strip.dragged_times() is None
    strip.move(px(1.21))
    assert strip.dragged_times() == {1: pytest.approx(36 / 30)}  # 1.21 s: frame 36
    assert four.seq.times == (0.0, 1.0, 2.0, 3.0) and not four.history.can_undo
    strip.release(px(1.21))
    assert strip.dragged_times() is None and four.history.can_undo


def test_ctrl_drag_copies_the_key_to_the_drop_time(four, strip):
    before = four.seq.keys[1]
    drag(strip, 1.0, 2.5, CTRL)
    assert four.seq.times == pytest.approx((0.0, 1.0, 2.0, 2.5, 3.0))
    copy = four.seq.keys[3]
    assert copy.pose is before.pose or np.array_equal(copy.pose, before.pose)
    assert copy.easing == before.easing and copy.handles == before.handles
    assert four.selected_keys == {3} and four.history.peek_undo().label == "copy key 2 to 2.5 s"
    assert four.undo() and four.seq.times == (0.0, 1.0, 2.0, 3.0)
    drag(strip, 1.0, 2.0, CTRL)  # onto a key: refused, with the reason
    assert four.seq.times == (0.0, 1.0, 2.0, 3.0) and "already at 2 s" in four.warning_line()


def test_shift_click_selects_several_and_a_drag_moves_them_all(four, strip):
    strip.click(px(1.0))
    strip.press(px(2.0), LEFT, SHIFT)
    strip.release(px(2.0))
    assert four.selected_keys == {1, 2}
    drag(strip, 2.0, 2.26)
    assert four.seq.times == pytest.approx((0.0, 1.2666667, 2.2666667, 3.0), abs=1e-6)  # frame 68 of 30 fps
    assert four.history.peek_undo().label == "move 2 keys by 0.266667 s"
    assert four.selected_keys == {1, 2}
    drag(strip, four.seq.times[2], 3.5)  # the block is clamped by key 4
    assert four.seq.times[2] == pytest.approx(3.0 - 1 / 30)
    assert four.undo() and four.undo() and four.seq.times == (0.0, 1.0, 2.0, 3.0)
    strip.press(px(2.0), LEFT, SHIFT)  # Shift-click a selected key: out of the selection
    strip.release(px(2.0))
    assert four.selected_keys == {1}


def test_a_click_on_one_key_of_a_selection_selects_it_alone(four, strip):
    four.select_keys({1, 2})
    strip.click(px(2.0))
    assert four.selected_keys == {2} and four.playback.t == pytest.approx(2 / 3)


def test_delete_removes_the_selected_keys_one_undo_step(four, strip):
    strip.click(px(1.0))
    strip.press(px(3.0), LEFT, SHIFT)
    strip.release(px(3.0))
    four.key_down("delete")
    assert four.seq.times == (0.0, 2.0) and four.history.peek_undo().label == "delete 2 keys"
    assert four.undo() and four.seq.times == (0.0, 1.0, 2.0, 3.0)
    four.select_keys({0, 1, 2})
    assert not four.delete_selected() and "at least two keys" in four.warning_line()
    assert four.seq.times == (0.0, 1.0, 2.0, 3.0)


def test_delete_in_pose_mode_removes_a_handle_unless_the_strip_was_clicked_last(four, strip):
    four.enter_pose_mode()
    four.posing.add_vertex_handle(0)
    four.posing.add_vertex_handle(8)
    four.key_down("delete")  # entering Pose mode gives Delete to the handles
    assert four.posing.handles == (0,) and len(four.seq.keys) == 4
    four.keyboard.key_up("delete")
    strip.click(px(2.0))
    four.key_down("delete")
    assert len(four.seq.keys) == 3 and four.posing.handles == (0,)
    four.keyboard.key_up("delete")
    four.focus_canvas()  # a press on the canvas
    four.key_down("delete")
    assert four.posing.handles == () and len(four.seq.keys) == 3


def test_right_click_asks_for_the_easing_menu_of_the_selection(four, strip):
    assert strip.press(px(2.0), RIGHT) == 2 and strip.menu == (2,) and four.selected_keys == {2}
    four.select_keys({0, 1})
    strip.press(px(1.0), RIGHT)
    assert strip.menu == (0, 1), "a selected key: the whole selection"
    assert "easeInOutSine" in EASINGS
    assert four.set_keys_easing("easeInOutSine", strip.menu)
    assert [k.easing.name for k in four.seq.keys] == ["easeInOutSine", "easeInOutSine", "linear", "linear"]
    assert four.history.peek_undo().label == "easing easeInOutSine on 2 keys"
    assert four.undo() and all(k.easing.name == "linear" for k in four.seq.keys)
    assert strip.press(px(0.5), RIGHT) is None, "off the markers: no menu"


def test_sequence_edits_of_several_keys_check_their_input(four):
    seq = four.seq
    assert seq.move_range([1, 2]) == (-1.0, 1.0)
    with pytest.raises(SequenceEditError, match="keep their order"):
        seq.with_keys_moved([1], 1.0)
    with pytest.raises(SequenceEditError, match="finite"):
        seq.with_keys_moved([1], float("nan"))
    with pytest.raises(SequenceEditError, match="at least two keys"):
        seq.without_keys([0, 1, 2])
    with pytest.raises(SequenceEditError, match="easing"):
        seq.with_easings([0], "wobbly")
    assert seq.with_keys_moved([0], -1.0).times == (-1.0, 1.0, 2.0, 3.0), "the first key may move earlier"


def test_a_drag_whose_keys_change_under_it_ends_doing_nothing(four, strip):
    four.move_keys(0.5, [2])
    strip.press(px(1.0))
    strip.move(px(1.3))
    assert strip.dragged_times() is not None
    four.undo()  # U while the button is down
    assert strip.dragged_times() is None
    strip.move(px(1.5))
    strip.release(px(1.5))
    assert four.seq.times == (0.0, 1.0, 2.0, 3.0) and not four.history.can_undo


def test_the_undo_hint_in_pose_mode_names_the_step_u_takes_first(four):
    four.enter_pose_mode()
    four.posing.add_vertex_handle(0)
    assert four.undo_hint() == "undo: add handle"
    four.undo()
    assert four.redo_hint() == "redo: add handle" and four.undo_hint() == "nothing to undo"

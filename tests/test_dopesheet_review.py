"""The key strip and Pose mode in time, as Blender, Spine and After Effects users expect (a review's findings).

On a 3 x 3 grid (tests/conftest.py ``small``); ``four`` has keys at 0, 1, 2 and 3 s (30 fps), on a strip
316 pixels wide with 8 px pads: 100 pixels a second, key k at pixel 8 + 100 k.
"""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.app.gestures import LEFT, Modifiers
from tests.support.dopesheet import pin_drag, px, strip_drag as drag

CTRL = Modifiers(ctrl=True)


def test_an_auto_key_inside_a_hold_segment_holds_too(small):
    st = small
    assert st.set_key_easing("hold", 0)
    held = st.frame_at("arap", 0.25).X.copy()
    st.enter_pose_mode()
    st.posing.add_vertex_handle(0)
    st.posing.add_vertex_handle(8)
    st.toggle_auto_key()
    st.playback.set_t(0.5)
    st.frame()
    pin_drag(st, 1, [0.0, 1.0])
    assert st.seq.times == (0.0, 0.5, 1.0)
    assert [k.easing.name for k in st.seq.keys[:2]] == ["hold", "hold"], "the new key takes its segment's easing"
    np.testing.assert_allclose(st.frame_at("arap", 0.25).X, held, atol=1e-9)  # before the new key: still held
    np.testing.assert_allclose(st.frame_at("arap", 0.75).X, st.seq.keys[1].pose, atol=1e-9)  # after it: its pose, held
    assert st.seq.with_key(2.0, held).keys[-1].easing.name == "linear", "after the last key: linear"


def test_the_selection_follows_its_keys_through_undo_and_redo_never_another_key(four, strip):
    drag(strip, 1.0, 2.5, CTRL)  # key 2 copied to 2.5 s: the copy (key 4 of 5) is selected
    assert four.seq.times == pytest.approx((0.0, 1.0, 2.0, 2.5, 3.0)) and four.selected_keys == {3}
    assert four.undo() and four.seq.times == (0.0, 1.0, 2.0, 3.0)
    assert four.selected_keys == frozenset(), "the copy is gone: not the key now at its index (3 s)"
    assert not four.delete_selected() and four.seq.times == (0.0, 1.0, 2.0, 3.0)
    assert "no key selected" in four.warning_line()
    assert four.redo() and four.selected_keys == {3}, "the redo brings the copy back, selected"
    assert four.undo()
    strip.click(px(2.0))
    drag(strip, 2.0, 2.5)  # key 3 moved: still selected, by identity
    four.select_keys({1, 2}, 2)
    assert four.undo() and four.selected_keys == {1, 2} and four.selected_key == 2
    assert four.delete_keys() and four.seq.times == (0.0, 3.0) and four.selected_keys == frozenset()
    assert four.undo() and four.selected_keys == {1, 2}, "the deleted keys come back selected"


def test_delete_in_a_scene_just_opened_deletes_nothing(small, tmp_path):
    from pathlib import Path
    scene = Path(__file__).resolve().parents[1] / "assets" / "wave.json"
    assert small.open_scene(str(scene))
    times = small.seq.times
    assert len(times) > 2 and small.selected_keys == frozenset() and small.selected_key == 0
    small.key_down("delete")
    assert small.seq.times == times and not small.history.can_undo and "no key selected" in small.warning_line()
    small.keyboard.key_up("delete")
    small.next_key(1)  # Page Down selects the key it goes to (its marker is filled)
    small.key_down("delete")
    assert small.seq.times == times[:1] + times[2:]


def test_dragging_an_unselected_marker_in_pose_mode_keeps_the_pose_not_keyed(four, strip):
    st = four
    st.playback.set_t(0.5)  # 1.5 s, between keys 2 and 3
    st.enter_pose_mode()
    st.posing.add_vertex_handle(0)
    st.posing.add_vertex_handle(8)
    pin_drag(st, 1, [0.0, 1.0])
    bent = st.frame().X.copy()
    assert st.pose_unkeyed()
    st.status_message = ""
    strip.press(px(2.0), LEFT)  # key 3, not selected: selected, the time stays
    assert st.selected_keys == {2} and st.time == pytest.approx(1.5)
    for x in np.linspace(px(2.0), px(2.4), 5)[1:]:
        strip.move(x)
    strip.release(px(2.4))
    assert st.seq.times == pytest.approx((0.0, 1.0, 2.4, 3.0)) and st.time == pytest.approx(1.5)
    np.testing.assert_array_equal(st.frame().X, bent)  # "editing the keys in the strip meanwhile keeps it"
    assert st.pose_unkeyed() and "dropped" not in st.warning_line()
    strip.click(px(1.0))  # a click goes to the key: the pose not keyed is dropped, saying so
    st.frame()
    assert st.time == pytest.approx(1.0) and not st.pose_unkeyed() and "dropped" in st.warning_line()


def test_a_pose_not_keyed_is_unsaved_work_q_and_opening_ask_and_save_keys_it(small, tmp_path):
    from shapeinterp.core import read_scene
    st = small
    assert st.save_scene(tmp_path / "grid.json") and not st.modified
    st.enter_pose_mode()
    st.posing.add_vertex_handle(0)
    st.posing.add_vertex_handle(8)
    st.playback.set_t(0.5)
    st.frame()
    assert not st.modified and "*" not in st.title(), "pins alone change no pose"
    pin_drag(st, 1, [0.0, 1.0])
    posed = st.posing.pose.copy()
    assert st.pose_unkeyed() and st.modified and " *" in st.title()
    assert not st.history.can_undo, "not the document's edit yet"
    for ask in (st.quit, lambda: st.request_open("scene")):
        assert ask() is False and st.prompt is not None
        assert "0.500 s is not keyed" in st.prompt.text(st.document_name())
        st.key_down("escape")
        st.keyboard.key_up("escape")
        assert st.prompt is None and st.pose_unkeyed() and not st.quit_requested
    st.key_down("q")
    st.key_down("return")  # Save: the pose keyed at its time, then saved, then quit
    assert st.quit_requested and not st.modified
    assert st.seq.times == (0.0, 0.5, 1.0)
    np.testing.assert_array_equal(st.seq.keys[1].pose, posed)
    assert [k.time for k in read_scene(tmp_path / "grid.json").keys] == [0.0, 0.5, 1.0]


def test_discard_drops_the_pose_not_keyed(small):
    st = small
    st.enter_pose_mode()
    st.posing.add_vertex_handle(0)
    st.posing.add_vertex_handle(8)
    pin_drag(st, 1, [0.0, 1.0])
    assert st.quit() is False and st.prompt.pose_at == 0.0
    assert st.answer_prompt("discard") and st.quit_requested and st.seq.times == (0.0, 1.0)


@pytest.mark.parametrize("modifiers", [Modifiers(), CTRL], ids=["move", "copy"])
def test_esc_during_a_strip_drag_cancels_it(four, strip, modifiers):
    four.status_message = "a notice"
    strip.press(px(1.0), LEFT, modifiers)
    strip.move(px(1.6))
    assert strip.dragged_times() == {1: pytest.approx(1.6)}
    assert four.key_down("ctrl+escape" if modifiers.ctrl else "escape") == "cancel_gesture"
    assert strip.drag is None and strip.dragged_times() is None, "the markers go back"
    assert four.status_message == "a notice", "Esc did only that"
    strip.move(px(1.8))
    strip.release(px(1.8))
    assert four.seq.times == (0.0, 1.0, 2.0, 3.0) and not four.history.can_undo
    four.keyboard.key_up("escape")
    assert four.key_down("escape") == "close_help", "no drag: Esc as before"


def test_a_new_document_cancels_a_strip_drag(four, strip):
    from pathlib import Path
    strip.press(px(2.0), LEFT)
    strip.move(px(2.5))
    assert strip.dragged_times() is not None
    assert four.open_scene(str(Path(__file__).resolve().parents[1] / "assets" / "wave.json"))
    assert strip.drag is None and strip.dragged_times() is None

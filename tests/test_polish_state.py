"""AppState: the export dialog's first method, the status line's auto-key, the undo hints in Pose mode."""

from __future__ import annotations


def test_the_export_starts_with_the_method_the_canvas_shows(state):
    assert state.export_method() == "arap"
    state.set_mode("linear")
    assert state.export_method() == "linear"
    state.display.set_side_by_side(True)
    assert state.export_method() == "both"
    job = state.export_job("a.gif", "gif", state.export_method(), 10, (64, 64), False)
    assert job.side_by_side
    state.display.set_side_by_side(False)
    state.set_mode("arap")
    assert state.export_method() == "arap"


def test_undo_and_redo_are_available_for_pose_mode_s_own_steps(state):
    assert not state.undo_available() and not state.redo_available()
    state.enter_pose_mode()
    assert not state.undo_available()
    state.posing.add_vertex_handle(0)  # a step of the pose editor, not of the document
    assert not state.history.can_undo
    assert state.undo_available() and state.undo_hint() == "undo: add handle"
    state.undo()
    assert not state.undo_available() and state.redo_available() and state.redo_hint() == "redo: add handle"
    state.redo()
    assert state.undo_available() and not state.redo_available()
    state.leave_pose_mode()
    assert state.undo_available() == state.history.can_undo


def test_the_status_line_says_auto_key_while_it_is_on(state):
    assert "auto-key" not in state.status_line(12.5)
    state.toggle_auto_key()
    line = state.status_line(12.5)
    assert line.split(" | ")[-2:] == ["auto-key", "12.5 ms/frame"], line
    state.enter_pose_mode()
    assert "auto-key" in state.status_line()
    state.toggle_auto_key()
    assert "auto-key" not in state.status_line() and "auto-key" not in state.status_line(3.0)

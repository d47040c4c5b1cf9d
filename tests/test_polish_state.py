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

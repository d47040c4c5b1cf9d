"""The real app keeps the user's work: Q asks with unsaved changes, a kill -9 is recovered at the next start.

Driven under Xvfb with xdotool like the other GUI tests; both runs share one
``XDG_STATE_HOME``, where the autosave goes.
"""

from __future__ import annotations

import subprocess

import pytest

from tests.support.gui import RunningApp, wait_for

pytestmark = [pytest.mark.gui, pytest.mark.timeout(120)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")


def window_name(app):
    out = subprocess.run(["xdotool", "getwindowname", app.window], env=app.display.env(), capture_output=True,
                         text=True, timeout=5)
    return out.stdout.strip()


def autosaves(state_home):
    return sorted((state_home / "shapeinterp" / "autosave").glob("*/scene.json"))


def test_unsaved_work_asks_before_quitting_and_survives_a_kill(display, tmp_path):
    state_home = tmp_path / "state"
    env = {"XDG_STATE_HOME": str(state_home)}
    with RunningApp(display, workdir=tmp_path / "first", environ=env) as first:
        assert not first.state()["modified"]
        first.command("anchor 12")
        first.wait_state(lambda s: s["modified"] and s["anchor"] == 12, what="an unsaved anchor")
        wait_for(lambda: window_name(first).endswith("keyframe.txt * - ARAP"), 5, "the title's unsaved mark")
        wait_for(lambda: autosaves(state_home), 15, "the autosave")  # the first change is written at once
        first.focus()
        first.key("q")
        first.wait_state(lambda s: s["prompt"] == "quit", what="the question before quitting")
        first.key("Escape")
        first.wait_state(lambda s: s["prompt"] is None, what="cancelled")
        assert first.proc.poll() is None  # still running, the change kept
        first.proc.kill()  # kill -9: no clean quit
        first.proc.wait(10)
    assert autosaves(state_home), "the autosave outlives the killed app"

    with RunningApp(display, workdir=tmp_path / "second", environ=env) as second:
        second.wait_state(lambda s: s["recovery_offered"], what="the offer to recover")
        assert second.state()["anchor"] == 0
        second.focus()
        second.key("r")
        second.wait_state(lambda s: not s["recovery_offered"] and s["anchor"] == 12 and s["modified"],
                          what="the recovered anchor, unsaved")
        second.wait_log("recovered man.obj")
        second.key("q")
        second.wait_state(lambda s: s["prompt"] == "quit", what="the question before quitting")
        second.key("d")
        assert second.wait_exit(10) == 0
    assert not autosaves(state_home), "a clean quit leaves no autosave"

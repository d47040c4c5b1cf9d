"""Starting the app where no window can be opened: one clear line, exit 1, never an abort."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from shapeinterp.app.gui.screen import no_display_reason


def test_no_display_reason(tmp_path):
    assert "DISPLAY is not set" in no_display_reason({}, "linux")
    assert no_display_reason({"WAYLAND_DISPLAY": "wayland-0"}, "linux") is None
    assert no_display_reason({}, "darwin") is None and no_display_reason({}, "win32") is None
    assert "no X server on display :5" in no_display_reason({"DISPLAY": ":5"}, "linux", str(tmp_path))
    (tmp_path / "X5").touch()
    assert no_display_reason({"DISPLAY": ":5.0"}, "linux", str(tmp_path)) is None
    assert no_display_reason({"DISPLAY": "remote:0"}, "linux", str(tmp_path)) is None  # not checked: a TCP display


@pytest.mark.parametrize("display", [None, ":987"])
def test_the_app_without_a_display_exits_1_with_one_line(display):
    pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    if display:
        env["DISPLAY"] = display
    result = subprocess.run([sys.executable, "-m", "shapeinterp"], env=env, capture_output=True, text=True,
                            timeout=120, stdin=subprocess.DEVNULL)
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 1, result.stderr
    assert len(lines) == 1 and lines[0].startswith("shapeinterp: error: ") and "there is no" in lines[0], lines
    assert "shapeinterp render" in lines[0] and "Traceback" not in result.stderr
    assert "NoDisplayError" not in lines[0] and "--log-level debug" not in lines[0], "worded as an expected case"

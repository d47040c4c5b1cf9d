"""The canvas takes its drawing constants from the app's one definition of each (not its own copies)."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytest.importorskip("dearpygui", reason="the canvas module imports Dear PyGui")


def test_the_canvas_ghost_opacity_is_the_one_the_exports_use():
    # another value of app.ghosts.GHOST_ALPHA, set before the canvas is imported, is the canvas's too
    code = ("import shapeinterp.app.ghosts as g; g.GHOST_ALPHA = 99; "
            "from shapeinterp.app.gui import canvas; print(canvas.GHOST[3])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.split() == ["99"], out

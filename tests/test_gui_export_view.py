"""End-to-end: an export from the app's dialog shows what the app shows (frames, onion skin ghosts, colours).

Drives the real window under Xvfb (E, the dialog's fields and its Export
button) and compares the pictures written with an export of the same view
made without a window (whose frames and ghosts tests/test_ghosts.py
compares with the canvas's), and checks the ghosts' colours in them.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shapeinterp.app.colors import GHOST_RGB
from shapeinterp.app.export import export_animation
from shapeinterp.app.ghosts import GHOST_ALPHA
from shapeinterp.app.loading import default_files
from shapeinterp.app.render import BACKGROUND
from shapeinterp.app.state import AppState
from tests.support.gui import RunningApp, after_all_input, type_into

pytestmark = [pytest.mark.gui, pytest.mark.timeout(180)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")

FRAMES = 21


@pytest.fixture
def short_tmp():
    """A temporary directory with a short path (typed into a text field at 25 characters/s)."""
    with tempfile.TemporaryDirectory(prefix="si", dir="/tmp") as path:
        yield Path(path)


def _frames(folder):
    files = sorted(Path(folder).glob("*.png"))
    return [np.asarray(Image.open(f).convert("RGB"), dtype=int) for f in files]


def _ghost_pixels(image, fade):
    """Pixels in a ghost's colour at opacity ``fade`` over the background (as the canvas blends it)."""
    alpha = GHOST_ALPHA * fade / 255
    want = np.array(GHOST_RGB) * alpha + np.array(BACKGROUND) * (1 - alpha)
    return int((np.abs(image - want).max(axis=2) <= 4).sum())


def test_an_export_from_the_dialog_has_the_app_s_frames_ghosts_and_colours(display, short_tmp, man):
    with RunningApp(display, workdir=short_tmp / "app") as app:
        app.wait_state(lambda s: s["summaries"], 60, "the summaries")  # the colour scale is complete
        app.command(f"frames {FRAMES}", "mode arap", "t 0.5", "onion 1", "color distortion", "measure deviation")
        app.wait_state(lambda s: s["frames"] == FRAMES and s["onion"] and s["ghosts_shown"] == 4, 10, "the view")
        app.key("s")  # side by side: the dialog starts with both methods, as the canvas shows them
        app.wait_state(lambda s: s["side_by_side"], what="side by side")
        app.key("e")
        s = app.wait_state(lambda s: s["export_window"]["shown"], what="the export dialog")
        assert s["export_window"]["method"] == "both"
        app.command("export_format png")
        out = short_tmp / "fr"
        type_into(app, "export_out", str(out))
        after_all_input(app, "the typed name")  # (toggles the onion skin: twice, so that it is on again)
        s = after_all_input(app, "the typed name")
        assert s["onion"] and s["export_window"]["out"] == str(out)
        app.click(*s["widgets"]["export_start"])
        app.wait_state(lambda s: (s["export"] or "").startswith("exported"), 120, "the export")
    shown = _frames(out)
    assert len(shown) == FRAMES, "one picture per frame of the app's timeline"

    # the same view without a window: the frames, in the timeline's order, with the canvas's ghosts
    state = AppState(man, *default_files(), frames=FRAMES)
    state.display.set_onion(True)
    state.display.set_side_by_side(True)
    job = state.export_job(short_tmp / "ref", "png", state.export_method(), 30, (640, 640), True)
    expected = _frames(export_animation(job))
    for index, (got, want) in enumerate(zip(shown, expected)):
        assert got.shape == want.shape == (640, 1280, 3), index
        differ = (np.abs(got - want).max(axis=2) > 24).mean()
        assert differ < 0.002, f"frame {index} is not the app's frame {index} ({differ:.2%} of its pixels differ)"

    ends, middle = [_ghost_pixels(shown[i], 1.0) for i in (0, FRAMES - 1)], _ghost_pixels(shown[FRAMES // 2], 1.0)
    assert min(ends) > 100 and middle > 1.5 * max(ends), (ends, middle)  # ghosts on one side at the ends, both between
    assert _ghost_pixels(shown[FRAMES // 2], 0.7) > 100, "the farther ghosts, fainter, as on the canvas"

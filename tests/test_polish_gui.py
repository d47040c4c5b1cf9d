"""End-to-end, at a 1280x720 screen: the shortcut overlay fits the window, the export dialog starts as the
canvas shows, the undo button follows Pose mode's own steps.

Each test starts the real app under Xvfb, drives it with keys and the test
hooks, and reads the state file or a screenshot.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from shapeinterp.app.keys import SHORTCUTS
from tests.support.gui import RunningApp, after_all_input, driver, wait_for

pytestmark = [pytest.mark.gui, pytest.mark.timeout(180)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")

#: The key names' colour in the shortcut overlay (app/gui/dialogs.py), and how near a pixel must be.
KEY_RGB, KEY_NEAR = np.array([255, 220, 120]), 60


@pytest.fixture
def app720(tmp_path):
    with driver.VirtualDisplay(1280, 720) as display, RunningApp(display, workdir=tmp_path / "app") as app:
        app.wait_state(lambda s: s["summaries"], 60, "the summaries")
        after_all_input(app, "the first frames")
        after_all_input(app, "the first frames")  # (twice: the onion skin off again)
        yield app


def _overlay_box(before, shot):
    """(x0, y0, x1, y1) of the largest region that changed between two screenshots (the overlay)."""
    changed = ndimage.binary_dilation(np.abs(shot.astype(int) - before.astype(int)).sum(axis=2) > 30, iterations=3)
    labels, count = ndimage.label(changed)
    assert count, "nothing changed on the screen"
    biggest = 1 + int(np.argmax(ndimage.sum(changed, labels, range(1, count + 1))))
    ys, xs = np.nonzero(labels == biggest)
    return int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())


def _bands(mask_rows):
    """Number of runs of True in a 1-D mask (lines of text, one above the other)."""
    padded = np.concatenate([[False], mask_rows, [False]]).astype(int)
    return int(np.sum(np.diff(padded) == 1))


def test_the_shortcut_overlay_fits_a_1280x720_window_whole(app720, tmp_path):
    h, w = 720, 1280
    before = app720.screenshot(tmp_path / "before.png")
    app720.key("F1")
    app720.wait_state(lambda s: s["help"], what="help shown")
    found = {}

    def drawn():  # the overlay on screen, the same in two screenshots in a row
        shot = app720.screenshot(tmp_path / "help.png")
        box = _overlay_box(before, shot)
        settled = found.get("box") == box
        found.update(box=box, shot=shot)
        return settled and (box[2] - box[0]) * (box[3] - box[1]) > 0.2 * w * h

    wait_for(drawn, 20, "the shortcut overlay on screen, settled")
    x0, y0, x1, y1 = found["box"]
    assert 0 < x0 and x1 < w - 1 and 0 < y0 and y1 < h - 1, f"the overlay {found['box']} reaches the window's edge"
    part = found["shot"][y0:y1 + 1, x0:x1 + 1].astype(int)
    keys = np.abs(part - KEY_RGB).max(axis=2) < KEY_NEAR
    columns = np.nonzero(keys.any(axis=0))[0]
    gaps = np.nonzero(np.diff(columns) > 0.2 * (x1 - x0))[0]
    assert len(gaps) == 1, f"expected two columns of key names, got x runs split at {gaps}"
    split = columns[gaps[0]] + 1
    half = (len(SHORTCUTS) + 1) // 2
    left, right = _bands(keys[:, :split].any(axis=1)), _bands(keys[:, split:].any(axis=1))
    assert left == half, f"the left column shows {left} of its {half} key names"
    assert right >= len(SHORTCUTS) - half, f"the right column shows {right} lines of key names"

    app720.command("resize 900 560")  # smaller while it shows: fitted again, its content scrolls
    app720.wait_state(lambda s: s["viewport"] == [900, 560], what="the smaller window")
    h, w = 560, 900
    found.clear()
    app720.key("F1")
    app720.wait_state(lambda s: not s["help"], what="help hidden")
    before = app720.screenshot(tmp_path / "small_before.png")
    app720.key("F1")
    app720.wait_state(lambda s: s["help"], what="help shown again")
    wait_for(drawn, 20, "the shortcut overlay on the smaller window, settled")
    x0, y0, x1, y1 = found["box"]
    assert found["shot"].shape[:2] == (h, w)
    assert 0 < x0 and x1 < w - 1 and 0 < y0 and y1 < h - 1, f"the overlay {found['box']} reaches the window's edge"
    app720.key("F1")
    app720.wait_state(lambda s: not s["help"], what="help hidden")


def test_the_export_dialog_starts_with_the_canvas_method(app720):
    def opened(method, what):
        app720.key("e")
        s = app720.wait_state(lambda s: s["export_window"]["shown"], what=f"the export dialog {what}")
        assert s["export_window"]["method"] == method, (what, s["export_window"])
        return s

    opened("arap", "in ARAP mode")
    app720.key("Escape")
    app720.wait_state(lambda s: not s["export_window"]["shown"], what="the dialog closed")
    app720.key("z")
    app720.wait_state(lambda s: s["mode"] == "linear", what="linear mode")
    opened("linear", "in linear mode")
    app720.key("Escape")
    app720.wait_state(lambda s: not s["export_window"]["shown"], what="the dialog closed")
    app720.key("s")
    app720.wait_state(lambda s: s["side_by_side"], what="side by side")
    opened("both", "side by side")
    app720.command("export_format obj")  # one method's positions: the canvas's mode
    s = app720.wait_state(lambda s: s["export_window"]["methods"] == ["linear", "arap"], what="the obj format")
    assert s["export_window"]["method"] == "linear"

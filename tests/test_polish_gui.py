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


def _outline_points(pose, loops, app):
    """Window pixels along the boundary of ``pose`` (its vertices and 3 points on each edge), as a (k, 2) array."""
    X = [pose[np.append(loop, loop[0])] for loop in loops]
    X = np.concatenate([a + f * (b - a) for P in X for a, b in [(P[:-1], P[1:])] for f in (0.0, 0.25, 0.5, 0.75)])
    return np.array([app.world_to_window(p) for p in X])


def test_the_canvas_onion_skin_outlines_every_key_as_the_export_does(app720, tmp_path, man):
    from shapeinterp.app.colors import END_RGB
    from shapeinterp.app.gui.canvas_math import boundary_loops
    from shapeinterp.app.loading import default_files
    from shapeinterp.app.state import AppState
    from tests.support.gui import BACKGROUND
    from tests.support.paths import ASSETS

    scene = ASSETS / "wave.json"
    state = AppState(man, *default_files())
    state.open_scene(scene)
    poses = state.onion_poses()
    assert len(poses) == len(state.seq.keys) > 2
    job = state.export_job(tmp_path / "x", "png", "arap", 30, (64, 64), True)
    assert job.onion and len(job.scene.poses) == len(poses)  # the export outlines the scene's poses: these
    assert all(np.array_equal(a, b) for a, b in zip(job.scene.poses, poses))

    app720.command(f"open_scene {scene}", "t 0", "onion 1")
    app720.wait_state(lambda s: len(s["keys"]) == len(poses) and s["onion"] and s["t"] == 0.0, 20, "the scene")
    after_all_input(app720, "the onion skin")
    after_all_input(app720, "the onion skin")  # (twice: on again)
    shot = app720.screenshot(tmp_path / "onion.png").astype(int)
    alpha = 110 / 255  # ONION_END's opacity over the background
    want = np.array(END_RGB) * alpha + BACKGROUND * (1 - alpha)
    near_end = np.abs(shot - want).max(axis=2) <= 40
    loops = boundary_loops(state.mesh.faces)
    ends = np.concatenate([_outline_points(poses[k], loops, app720) for k in (0, len(poses) - 1)])
    for k in range(1, len(poses) - 1):
        points = _outline_points(poses[k], loops, app720)
        apart = np.min(np.linalg.norm(points[:, None] - ends[None], axis=2), axis=1) > 12
        assert apart.sum() > 20, f"key {k}'s outline is too near the start's and the end's to tell"
        found = [near_end[int(y) - 2:int(y) + 3, int(x) - 2:int(x) + 3].any() for x, y in points[apart]]
        assert np.mean(found) > 0.6, f"key {k}'s outline: {np.mean(found):.0%} of its points drawn"

    # an edit changes the outlines: key 2 (the arm down, no other key's pose) deleted, its outline goes
    others = np.concatenate([_outline_points(poses[k], loops, app720) for k in range(len(poses)) if k != 2])
    points = _outline_points(poses[2], loops, app720)
    apart = np.min(np.linalg.norm(points[:, None] - others[None], axis=2), axis=1) > 12
    assert apart.sum() > 20
    app720.command("key pagedown", "key pagedown", "key delete")
    app720.wait_state(lambda s: len(s["keys"]) == len(poses) - 1, 10, "key 2 deleted")
    app720.command("t 0")  # the rest pose again, where key 2's outline showed before
    app720.wait_state(lambda s: s["t"] == 0.0, 10, "t = 0")  # (no O pressed: that would draw every outline anew)
    shot = app720.screenshot(tmp_path / "deleted.png").astype(int)
    near_end = np.abs(shot - want).max(axis=2) <= 40
    found = [near_end[int(y) - 2:int(y) + 3, int(x) - 2:int(x) + 3].any() for x, y in points[apart]]
    assert np.mean(found) < 0.2, f"the deleted key's outline: {np.mean(found):.0%} of its points still drawn"


def test_the_undo_button_follows_pose_mode_s_own_steps(app720):
    s = app720.state()
    assert s["side_panel"]["undo"] == [False, "nothing to undo"], s["side_panel"]["undo"]
    app720.key("p")
    app720.wait_state(lambda s: s["posing"], what="Pose mode")
    app720.click(*app720.world_to_window(_a_vertex()))  # pins it: a step of the pose editor
    s = app720.wait_state(lambda s: len(s["handles"]) == 1, what="a handle")
    assert not s["undo_enabled"], "the document has no edit: the step is the pose editor's own"
    s = app720.wait_state(lambda s: s["side_panel"]["undo"][0], what="the undo button enabled")
    assert s["side_panel"]["undo"] == [True, "undo: add handle"]
    app720.key("u")
    s = app720.wait_state(lambda s: not s["handles"], what="the handle undone")
    s = app720.wait_state(lambda s: not s["side_panel"]["undo"][0], what="the undo button disabled")
    assert s["side_panel"]["redo"] == [True, "redo: add handle"]


def _a_vertex():
    """World position of vertex 0 of the bundled man (the app opens on it)."""
    from shapeinterp.app.loading import default_files
    from shapeinterp.core import read_mesh
    return read_mesh(default_files()[0]).vertices[0]

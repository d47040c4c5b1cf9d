"""End-to-end tests of the real app window under Xvfb, driven with xdotool.

The app runs as ``python -m shapeinterp --log-level info`` with the test hooks of
:mod:`app.gui_testhooks`; effects are checked through its info log, its
state file, screenshots and its exit code. Skipped without Xvfb or
xdotool on a user's machine, failed in CI.
"""

from __future__ import annotations

import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from shapeinterp.app.loading import default_files
from tests.support.gui import HarnessError, RunningApp, after_all_input, canvas, mesh_pixels, type_into, wait_for
from tests.support.paths import ASSETS

pytestmark = [pytest.mark.gui, pytest.mark.timeout(60)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")


@pytest.fixture(scope="module")
def app(display, tmp_path_factory):
    with RunningApp(display, workdir=tmp_path_factory.mktemp("gui")) as running:
        yield running


@pytest.fixture
def fresh(app):
    """The shared app back at ARAP, t = 0, anchor 0, no onion, distortion color."""
    app.command("mode arap", "t 0", "onion 0", "color distortion", "measure deviation", "anchor 0")
    app.focus()
    return app


def error_drawn(app, path):
    """True once a screenshot shows the error dialog's message (its color, (255, 110, 110))."""
    img = app.screenshot(path).astype(int)
    return (np.abs(img - [255, 110, 110]).sum(axis=2) < 60).sum() > 100


def window_name(app):
    out = subprocess.run(["xdotool", "getwindowname", app.window], env=app.display.env(), capture_output=True,
                         text=True, timeout=5)
    return out.stdout.strip()


def test_title_shows_file_names_and_mode(fresh):
    assert window_name(fresh) == "shapeinterp - man.obj + keyframe.txt - ARAP"
    fresh.key("z")
    fresh.wait_state(lambda s: s["mode"] == "linear")
    wait_for(lambda: window_name(fresh).endswith("- linear"), 5, "the title of linear mode")


def test_z_x_r_set_mode_and_reset_t(fresh):
    fresh.command("t 0.5")
    fresh.key("z")
    fresh.wait_log("mode linear, t reset to 0")
    fresh.wait_state(lambda s: s["mode"] == "linear" and s["t"] == 0.0, what="linear at t=0")
    fresh.command("t 0.5")
    fresh.key("x")
    fresh.wait_state(lambda s: s["mode"] == "arap" and s["t"] == 0.0, what="arap at t=0")
    fresh.command("t 0.4")
    fresh.key("r")
    fresh.wait_log(r"info: t reset to 0")
    fresh.wait_state(lambda s: s["mode"] == "arap" and s["t"] == 0.0, what="t reset")


def test_press_steps_once_and_hold_scrubs(fresh):
    fresh.key("Right")
    assert after_all_input(fresh, "one press of Right")["frame"] == 1
    fresh.hold("Right", 1.2)  # past the hold delay: steps at the steady rate until released
    held = after_all_input(fresh, "holding Right")["frame"]
    assert held >= 3, f"holding Right for 1.2 s reached frame {held} only"
    assert after_all_input(fresh, "a check after the release")["frame"] == held, "kept scrubbing after the release"
    fresh.key("x")  # Z, X, R, Q still act once per press however long held
    fresh.wait_state(lambda s: s["mode"] == "arap", what="ARAP")
    before = fresh.log().count("info: mode linear")
    fresh.hold("z", 1.0)
    after_all_input(fresh, "holding Z")
    assert fresh.log().count("info: mode linear") == before + 1
    fresh.key("End")
    fresh.wait_state(lambda s: s["t"] == 1.0, what="End")
    fresh.key("Home")
    fresh.wait_state(lambda s: s["t"] == 0.0, what="Home")


def test_space_plays_and_pauses(fresh):
    fresh.key("space")
    fresh.wait_log(r"info: play$")
    fresh.wait_state(lambda s: s["playing"] and s["t"] > 0.05, what="playback")
    fresh.key("space")
    fresh.wait_log(r"info: pause at t=")
    t = fresh.wait_state(lambda s: not s["playing"], what="paused")["t"]
    assert after_all_input(fresh, "the pause")["t"] == t  # some frames later, t has not moved


def test_onion_key_draws_start_and_end_outlines(fresh, tmp_path):
    fresh.command("t 0.5")
    before = canvas(fresh, fresh.screenshot(tmp_path / "a.png")).astype(int)
    fresh.key("o")
    fresh.wait_log("onion on")
    fresh.wait_state(lambda s: s["onion"], what="onion on")
    after = canvas(fresh, fresh.screenshot(tmp_path / "b.png")).astype(int)

    def bluish(img):  # the start pose's outline is blue
        return int(np.sum((img[..., 2] - img[..., 0] > 60) & (img[..., 2] > 150)))

    assert bluish(after) > bluish(before) + 200


def test_mesh_is_drawn_with_distortion_colors(fresh, tmp_path):
    fresh.command("mode linear", "t 0.5")
    fresh.wait_state(lambda s: s["summaries"], 30, "the colour scale fitted over t")
    img = canvas(fresh, fresh.screenshot(tmp_path / "lin.png")).astype(int)
    assert mesh_pixels(img).mean() > 0.1
    # viridis greens / yellows appear where linear interpolation distorts the arm
    assert np.sum((img[..., 1] > 150) & (img[..., 0] < 200) & (img[..., 2] < 150)) > 50


def test_click_on_vertex_pins_anchor_and_far_click_does_not(fresh, man):
    x, y = fresh.world_to_window(man.mesh.vertices[150])
    fresh.click(x + 4, y - 3)
    fresh.wait_log("anchor vertex 150")
    fresh.wait_state(lambda s: s["anchor"] == 150, what="anchor 150")
    s = fresh.state()
    fresh.click(s["canvas_min"][0] + 3, s["canvas_min"][1] + 3)  # a canvas corner, far from the mesh
    assert after_all_input(fresh, "the far click")["anchor"] == 150
    fresh.key("u")
    fresh.wait_state(lambda s: s["anchor"] == 0, what="undo of the anchor")


def test_wheel_zooms_about_cursor_and_right_drag_pans(fresh, man):
    p = man.mesh.vertices[200]
    x, y = fresh.world_to_window(p)
    scale = fresh.state()["transform"]["scale"]
    fresh.move(x, y)
    time.sleep(0.1)
    fresh._xdotool("click", 4)
    fresh.wait_state(lambda s: s["transform"]["scale"] > scale * 1.1, what="zoom in")
    x2, y2 = fresh.world_to_window(p)
    assert abs(x2 - x) < 1.5 and abs(y2 - y) < 1.5  # the point under the cursor stays
    offset = fresh.state()["transform"]["offset"]
    fresh._xdotool("mousedown", 3)
    for step in range(1, 6):  # each move pans before the next (a slow app would see one jump, then the release)
        before = fresh.state()["transform"]["offset"][0]
        fresh.move(x + 10 * step, y + 6 * step)
        fresh.wait_state(lambda s: s["transform"]["offset"][0] > before, what=f"pan step {step}")
    fresh._xdotool("mouseup", 3)
    fresh.wait_state(lambda s: s["transform"]["offset"][0] > offset[0] + 30, what="pan")
    fresh.key("f")
    fresh.wait_state(lambda s: abs(s["transform"]["scale"] - scale) < 1e-6, what="fit")


def test_resize_refits_canvas(fresh):
    before = fresh.state()["canvas_size"]
    fresh.command("resize 1000 700")
    s = fresh.wait_state(lambda s: s["canvas_size"] != before, what="a new canvas size")
    assert s["canvas_size"][0] < before[0]
    fresh.command("resize 1280 820")
    fresh.wait_state(lambda s: s["canvas_size"] == before, what="the old canvas size")


def test_help_overlay(fresh, tmp_path):
    before = fresh.screenshot(tmp_path / "a.png").astype(int)
    fresh.key("F1")
    fresh.wait_state(lambda s: s["help"], what="help shown")

    def drawn():  # the overlay covers part of the window (from the frame after the state says shown)
        shown = fresh.screenshot(tmp_path / "b.png").astype(int)
        return np.mean(np.abs(shown - before).sum(axis=2) > 30) > 0.05

    wait_for(drawn, 5, "the help overlay on screen")
    fresh.key("question")
    fresh.wait_state(lambda s: not s["help"], what="help hidden")


def test_broken_file_shows_error_and_keeps_previous_mesh(fresh, tmp_path):
    fresh.command("mode linear", "t 0.25")
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 oops\n")
    fresh.command(f"open {broken} {default_files()[1]}")
    s = fresh.wait_state(lambda s: s["error"], what="the error")
    assert f"{broken}:4:" in s["error"]
    fresh.wait_log(f"error: {broken}:4:")
    assert (s["n_faces"], s["mode"], s["t"], s["anchor"]) == (642, "linear", 0.25, 0)
    assert s["mesh"].endswith("man.obj")
    wait_for(lambda: error_drawn(fresh, tmp_path / "error.png"), 5, "the error message on screen")
    fresh.key("Escape")
    fresh.wait_state(lambda s: s["error"] is None, what="the dialog closed")


def choose_in_file_dialog(app, which, name):
    """Type a file name into the open file dialog ``which`` and click its OK button.

    Dear PyGui centres the dialog in the viewport; its "File Name" field and
    OK button sit at fixed offsets from its bottom-left corner.
    """
    s = app.wait_state(lambda s: (s["file_dialog"] or {}).get("which") == which, what=f"the {which} dialog")
    (vw, vh), (w, h) = s["viewport"], s["file_dialog"]["size"]
    left, bottom = (vw - w) / 2, (vh + h) / 2
    time.sleep(0.3)
    app.click(left + w / 3, bottom - 43)  # the File Name field
    time.sleep(0.2)
    app.chord("ctrl", "a")
    app._xdotool("type", "--delay", 40, name)
    time.sleep(0.3)
    app.click(left + 18, bottom - 17)  # OK


def open_discarding(app, key="o"):
    """Ctrl+O (Ctrl+P); the anchor pinned is an unsaved change, so the app asks first: D discards, the dialog opens."""
    app.chord("ctrl", key)
    app.wait_state(lambda s: s["prompt"] or s["file_dialog"], what="the question or the dialog")
    if app.state()["prompt"]:
        app.key("d")
        app.wait_state(lambda s: s["prompt"] is None, what="the changes discarded")


def test_broken_file_opened_through_the_dialogs_shows_error_and_keeps_everything(display, tmp_path):
    for name in ("man.obj", "keyframe.txt"):
        (tmp_path / name).write_bytes((ASSETS / name).read_bytes())
    (tmp_path / "broken.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 oops\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "badnum.obj").write_text("v 0 0\nv 1 O.5\n")
    with RunningApp(display, args=[tmp_path / "man.obj", tmp_path / "keyframe.txt"],
                    workdir=tmp_path / "run") as app:
        app.command("mode linear", "t 0.25", "anchor 7")
        app.focus()
        time.sleep(0.5)  # a key sent just as the window gets the focus can be lost (GLFW)
        open_discarding(app)  # the dialogs open in the current mesh's folder
        choose_in_file_dialog(app, "mesh", "broken.obj")
        # the mesh is read before a pose is asked for: its error at once, and no pose dialog
        s = app.wait_state(lambda s: s["error"], what="the error")
        assert s["error"].startswith(f"{tmp_path / 'broken.obj'}:4: ")
        time.sleep(0.5)  # the message stays up (it used to close itself behind the file dialog)
        s = app.state()
        assert s["error"] and s["file_dialog"] is None
        assert (s["n_faces"], s["mode"], s["t"], s["anchor"]) == (642, "linear", 0.25, 7)
        assert s["mesh"] == str(tmp_path / "man.obj")
        wait_for(lambda: error_drawn(app, tmp_path / "error.png"), 5, "the error message on screen")
        app.key("Escape")
        app.wait_state(lambda s: s["error"] is None, what="the message closed")
        # a typed absolute path is used as it is, not glued onto the dialog's folder
        for _ in range(3):  # typing a long path into ImGui can lose keys on a busy machine: try again
            open_discarding(app)
            choose_in_file_dialog(app, "mesh", str(elsewhere / "badnum.obj"))
            # a loaded machine can take seconds to work through 40 typed characters
            error = app.wait_state(lambda s: s["error"], 30, "the error of the typed path")["error"]
            app.key("Escape")
            app.wait_state(lambda s: s["error"] is None, what="the message closed")
            if "elsewhere" in error and "badnum" in error:
                break
        assert error.startswith(f"{elsewhere / 'badnum.obj'}:2: "), error
        # the same through Ctrl+P with a pose of the wrong length; the dialog starts where a file was chosen last
        (elsewhere / "short.txt").write_text("0 0\n1 0\n")
        open_discarding(app, "p")
        choose_in_file_dialog(app, "pose", "short.txt")
        s = app.wait_state(lambda s: s["error"], what="the pose error")
        assert s["error"].startswith(f"{elsewhere / 'short.txt'}:") and "379" in s["error"]
        time.sleep(0.5)
        s = app.state()
        assert s["error"] and (s["pose"], s["n_faces"], s["t"]) == (str(tmp_path / "keyframe.txt"), 642, 0.25)


def test_a_good_mesh_then_its_pose_through_the_dialogs(display, tmp_path):
    for name in ("man.obj", "keyframe.txt", "bar.obj", "bar_bent.txt"):
        (tmp_path / name).write_bytes((ASSETS / name).read_bytes())
    with RunningApp(display, args=[tmp_path / "man.obj", tmp_path / "keyframe.txt"],
                    workdir=tmp_path / "run") as app:
        app.focus()
        time.sleep(0.5)
        app.chord("ctrl", "o")
        choose_in_file_dialog(app, "mesh", "bar.obj")
        s = app.wait_state(lambda s: (s["file_dialog"] or {}).get("which") == "pose", what="the pose dialog")
        assert "bar.obj" in s["file_dialog"]["label"]
        choose_in_file_dialog(app, "pose", "bar_bent.txt")
        s = app.wait_state(lambda s: s["mesh"] == str(tmp_path / "bar.obj"), what="the bar loaded")
        assert s["pose"] == str(tmp_path / "bar_bent.txt") and s["error"] is None


@pytest.fixture
def short_tmp():
    """A temporary directory with a short path (typed into a text field at 25 characters/s)."""
    with tempfile.TemporaryDirectory(prefix="si", dir="/tmp") as path:
        yield Path(path)


def test_export_dialog_writes_gif_and_cancel_leaves_nothing(fresh, short_tmp):
    tmp_path = short_tmp
    fresh.key("e")
    fresh.wait_log("export dialog")
    type_into(fresh, "frames", "4")
    fresh.wait_state(lambda s: s["frames"] == 4, what="4 frames")
    out = tmp_path / "zxq.gif"  # typing z, x and q into a text field must not act
    type_into(fresh, "export_out", str(out))  # it waits until the field shows every character typed
    s = fresh.state()
    assert (s["mode"], s["t"]) == ("arap", 0.0) and fresh.proc.poll() is None
    fresh.click(*s["widgets"]["export_start"])
    fresh.wait_log("exported", timeout=20)
    assert out.is_file() and out.stat().st_size > 0
    type_into(fresh, "frames", "3000")
    fresh.wait_state(lambda s: s["frames"] == 3000, what="3000 frames")
    cancelled = tmp_path / "cancelled.gif"
    type_into(fresh, "export_out", str(cancelled))
    fresh.click(*fresh.state()["widgets"]["export_start"])
    fresh.wait_log("export started.*cancelled.gif")
    fresh.click(*fresh.state()["widgets"]["export_cancel"])
    fresh.wait_log("export cancelled", timeout=20)
    assert not cancelled.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["zxq.gif"]
    type_into(fresh, "frames", "100")
    fresh.wait_state(lambda s: s["frames"] == 100, what="100 frames")


def test_export_dialog_stays_put_closes_on_esc_and_follows_the_format(fresh, short_tmp, tmp_path):
    fresh.key("e")
    s = fresh.wait_state(lambda s: s["export_window"]["shown"], what="the export dialog")
    box = s["export_window"]
    assert box["pos"][1] >= s["canvas_min"][1] - 4, f"the dialog covers the menu bar: {box}"
    fresh.screenshot(tmp_path / "export.png")
    type_into(fresh, "frames", "12")
    type_into(fresh, "export_out", str(short_tmp / "x.gif"))
    fresh.click(*fresh.state()["widgets"]["export_start"])
    sizes = []
    fresh.wait_state(lambda s: sizes.append(s["export_window"]["size"]) or (s["export"] or "").startswith("exported"),
                     30, "the export")
    assert {tuple(size) for size in sizes} == {tuple(box["size"])}, f"the dialog changed size: {sizes}"
    fresh.key("Escape")
    fresh.wait_state(lambda s: not s["export_window"]["shown"], what="Esc closing the dialog")
    fresh.key("e")
    fresh.wait_state(lambda s: s["export_window"]["shown"], what="the dialog again")
    fresh.command("export_format obj")
    w = fresh.wait_state(lambda s: not s["export_window"]["image_options"], what="OBJ options")["export_window"]
    assert w["methods"] == ["linear", "arap"] and not w["out"].endswith(".gif"), w  # no "both": one method per file
    fresh.command("export_format gif")
    type_into(fresh, "export_out", str(short_tmp / "y.xyz"))
    fresh.click(*fresh.state()["widgets"]["export_start"])
    s = fresh.wait_state(lambda s: "failed" in (s["export"] or ""), 10, "the refused name")
    assert "y.xyz: a gif export is written as a .gif file" in s["export"] and not (short_tmp / "y.xyz").exists()
    fresh.click(*fresh.state()["widgets"]["export_browse"])
    fresh.wait_state(lambda s: s["export_window"]["browsing"], what="the Browse file dialog")
    fresh.key("Escape")
    fresh.wait_state(lambda s: not s["export_window"]["browsing"], what="the file dialog closing")
    fresh.command("export_format gif")
    type_into(fresh, "frames", "100")
    fresh.key("Escape")
    fresh.wait_state(lambda s: not s["export_window"]["shown"], what="Esc closing the dialog")


def test_large_mesh_is_filled_without_freezing(fresh, tmp_path, assets_dir):
    fresh.command(f"open {assets_dir / 'large.obj'} {assets_dir / 'large_pose.txt'}", timeout=30)
    fresh.wait_state(lambda s: s["n_faces"] == 49405, 20, "the large mesh")
    fresh.command("mode linear", "t 0.5")
    assert fresh.state()["outline_only"]

    def filled():  # the texture shows a new fill a frame after it is painted, and a large mesh's frame is slow
        return mesh_pixels(canvas(fresh, fresh.screenshot(tmp_path / "large.png")).astype(int)).mean() > 0.1

    wait_for(filled, 20, "the large mesh filled, not only outlined")
    fresh.key("space")
    fresh.wait_state(lambda s: s["t"] > 0.6 or s["t"] < 0.4, 10, "playback of the large mesh")
    fresh.key("space")
    mesh_path, pose_path = default_files()
    fresh.command(f"open {mesh_path} {pose_path}")
    fresh.wait_state(lambda s: s["n_faces"] == 642, 10, "the gingerbread man again")


def test_over_t_plot_says_it_is_computing_until_its_curves_arrive(fresh, assets_dir):
    """A large mesh's summary takes seconds: meanwhile the plot says so, and shows no flat 0 line."""
    fresh.command(f"open {assets_dir / 'large.obj'} {assets_dir / 'large_pose.txt'}", timeout=30)
    seen = []

    def done(s):
        if s["n_faces"] == 49405:
            seen.append((s["summaries"], s["summary_title"], s["summary_points"]))
        return seen and seen[-1][0]

    fresh.wait_state(done, 60, "the large mesh's summaries")
    total = seen[-1][2]
    for ready, title, points in seen:
        if ready:
            assert title == "deviation over t (noise floor 1e-09)" and points == total
        elif points == 0:
            assert title == "deviation over t: computing...", title
        else:  # filled in as the samples come: the title counts them
            assert title == f"deviation over t (computing {points}/{total})", (title, points)
    assert not seen[0][0], "the summaries came before the first frame: nothing was shown while computing"
    partial = sorted({points for ready, _, points in seen if not ready and points})
    assert partial and partial[0] < total, f"no partial curve was shown before the full one: {seen}"
    mesh_path, pose_path = default_files()
    fresh.command(f"open {mesh_path} {pose_path}")
    fresh.wait_state(lambda s: s["n_faces"] == 642, 10, "the gingerbread man again")


def test_frame_time_in_status(fresh):
    fresh.key("space")
    fresh.wait_state(lambda s: s["playing"] and s["t"] > 0.1, what="some frames of playback")
    fresh.key("space")
    s = fresh.wait_state(lambda s: not s["playing"], what="paused")
    assert 0 < s["frame_ms"] < 1000  # milliseconds: a frame takes well under a second


def test_plain_colors_do_not_move_the_layout(fresh, tmp_path):
    before = fresh.wait_state(lambda s: s["color"] == "distortion" and "frames" in s["widgets"])["widgets"]
    fresh.screenshot(tmp_path / "distortion.png")
    fresh.key("c")
    s = fresh.wait_state(lambda s: s["color"] == "plain", what="plain colors")
    s = after_all_input(fresh, "C")  # a frame or more later, drawn in plain colors
    assert s["widgets"] == before, (s["widgets"], before)
    fresh.screenshot(tmp_path / "plain.png")
    fresh.key("c")
    s = fresh.wait_state(lambda s: s["color"] == "distortion", what="distortion colors again")
    assert after_all_input(fresh, "C again")["widgets"] == before


def test_hover_values_follow_t_and_clear_when_the_mouse_leaves(fresh, man):
    from shapeinterp import ARAPInterpolator

    P, Q, F = man.mesh.vertices, man.pose.positions, man.mesh.faces
    arap = ARAPInterpolator(P, Q, F)
    face = int(np.argmax(arap.distortion(arap.at(0.5), 0.5).deviation))  # one whose value changes with t
    fresh.command("t 0.5")
    fresh.wait_state(lambda s: s["t"] == 0.5, what="t = 0.5")
    fresh.move(*fresh.world_to_window(arap.at(0.5)[F[face]].mean(axis=0)))
    s = fresh.wait_state(lambda s: s["hover"] == face, what=f"hover on triangle {face}")
    text = s["hover_text"]
    assert text.startswith(f"triangle {face}: deviation ")
    fresh.command("t 0.25")  # the mesh moves under the still pointer: the line shows the new values
    s = fresh.wait_state(lambda s: s["t"] == 0.25 and s["hover_text"] != text, what="hover values at t = 0.25")
    assert s["hover_text"] == "hover a triangle for its values" or s["hover_text"].startswith("triangle ")
    fresh.move(2, 2)  # off the canvas (the menu bar)
    fresh.wait_state(lambda s: s["hover"] is None and s["hover_text"] == "hover a triangle for its values",
                     what="the hover line cleared")


def burst(app, modifier, key):
    """Modifier down, then the key down with the modifier's release in one burst of events."""
    w = ("--window", app.window)
    app._xdotool("keydown", *w, modifier, "sleep", "0.2", "keydown", *w, key, "keyup", *w, modifier, "keyup", *w, key)


def cancel_file_dialog(app, s, tries=5):
    """Click the open file dialog's Cancel button until it has closed (a click as it opens can be lost)."""
    (vw, vh), (w, h) = s["viewport"], s["file_dialog"]["size"]
    for _ in range(tries):
        app.click((vw - w) / 2 + 60, (vh + h) / 2 - 17)
        try:
            return app.wait_state(lambda s: s["file_dialog"] is None, 2.0, "the file dialog closed")
        except HarnessError:
            continue
    raise HarnessError("the file dialog did not close")


def test_a_chord_acts_as_a_chord_however_fast_its_keys_arrive(fresh):
    for _ in range(4):  # the old code read the modifier a frame late: Ctrl+O toggled the onion skin
        onion = fresh.state()["onion"]
        burst(fresh, "ctrl", "o")
        s = fresh.wait_state(lambda s: (s["file_dialog"] or {}).get("which") == "mesh", what="the mesh dialog")
        assert s["onion"] == onion
        cancel_file_dialog(fresh, s)
    fresh.command("anchor 5", "anchor 9", "anchor 12")
    fresh.wait_state(lambda s: s["anchor"] == 12, what="anchor 12")
    fresh.key("u")
    fresh.key("u")
    fresh.wait_state(lambda s: s["anchor"] == 5, what="two undos")
    burst(fresh, "shift", "u")  # redo, never undo
    fresh.wait_state(lambda s: s["anchor"] == 9, what="Shift+U redoes")
    burst(fresh, "shift", "u")
    fresh.wait_state(lambda s: s["anchor"] == 12, what="Shift+U redoes again")


def test_q_quits_with_exit_code_0(app):
    app.focus()
    modified = app.state()["modified"]  # the tests before pinned anchors: unsaved changes
    app.key("q")
    if modified:
        app.wait_state(lambda s: s["prompt"] == "quit", what="the question before quitting")
        app.key("d")
    assert app.wait_exit(10) == 0
    assert "info: quit" in app.log()


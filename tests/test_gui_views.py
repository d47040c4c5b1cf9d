"""End-to-end tests of the app's views under Xvfb: side by side, ghosts, the plots, inverted triangles, sizes.

Each test drives the real window (keys and clicks with xdotool, hook
commands for exact values) and checks the state file and screenshots.
Skipped without Xvfb or xdotool on a user's machine, failed in CI.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shapeinterp.app.gui.canvas_math import MIN_PLOT_LINES
from shapeinterp.app.gui.view import LINE_H, MIN_SIZE
from tests.support.gui import after_all_input, canvas, mesh_pixels, summarised_app, type_into
from tests.support.paths import ASSETS

pytestmark = [pytest.mark.gui, pytest.mark.timeout(90)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")


@pytest.fixture(scope="module")
def app(display, tmp_path_factory):
    with summarised_app(display, tmp_path_factory.mktemp("views")) as running:
        yield running


@pytest.fixture
def fresh(app):
    app.command("resize 1280 820", "mode arap", "t 0", "onion 0", "color distortion", "measure deviation",
                "anchor 0")
    if app.state()["side_by_side"]:
        app.key("s")
    app.wait_state(lambda s: not s["side_by_side"] and s["viewport"] == [1280, 820], what="the default view")
    app.focus()
    after_all_input(app, "the fixture's commands")  # the layout has settled (widget boxes are where drawn)
    app.command("onion 0")
    app.wait_state(lambda s: not s["onion"], what="the onion skin off again")
    return app


def _columns_with_mesh(img):
    return np.flatnonzero(mesh_pixels(img).any(axis=0))


def test_side_by_side_shows_both_methods_at_one_t(fresh, tmp_path):
    fresh.command("t 0.5")
    alone = _columns_with_mesh(canvas(fresh, fresh.screenshot(tmp_path / "alone.png")).astype(int))
    fresh.key("s")
    s = fresh.wait_state(lambda s: s["side_by_side"], what="side by side")
    img = canvas(fresh, fresh.screenshot(tmp_path / "both.png")).astype(int)
    cols = _columns_with_mesh(img)
    gaps = np.flatnonzero(np.diff(cols) > 5)
    assert len(gaps) >= 1, "no second mesh beside the first"
    left, right = cols[: gaps[0] + 1], cols[gaps[0] + 1:]
    assert len(left) > 0.3 * len(alone) and len(right) > 0.3 * len(alone)
    # hover the right-hand mesh: it is the other method (linear), at the same t
    x0, y0 = s["canvas_min"]
    ys = np.flatnonzero(mesh_pixels(img)[:, right[len(right) // 2]])
    fresh.move(x0 + right[len(right) // 2], y0 + ys[len(ys) // 2])
    hovered = fresh.wait_state(lambda s: s["hover"] is not None, what="a hovered triangle of the twin")
    assert hovered["t"] == 0.5 and hovered["mode"] == "arap"
    fresh.key("s")
    fresh.wait_state(lambda s: not s["side_by_side"], what="one method again")


def test_side_by_side_draws_the_texture_on_both_meshes(fresh, tmp_path):
    """The twin was drawn with clear triangles over a texture painted for the current method alone."""
    fresh.command(f"open_scene {ASSETS / 'man_textured.json'}", "t 0.5", "color texture")
    fresh.wait_state(lambda s: s["mesh"].endswith("man_textured.obj") and s["texture_shown"], 30, "the textured man")
    fresh.key("s")
    fresh.wait_state(lambda s: s["side_by_side"] and s["texture_shown"], what="side by side, textured")
    for drawing in ("items", "raster"):  # both ways of drawing a frame
        fresh.command(f"drawing {drawing}")
        fresh.wait_state(lambda s: s["rastered"] == (drawing == "raster"), what=f"drawn as {drawing}")
        img = canvas(fresh, fresh.screenshot(tmp_path / f"both_{drawing}.png")).astype(int)
        ginger = np.abs(img - [200, 120, 56]).max(axis=2) < 40  # the picture's main brown
        cols = np.flatnonzero(ginger.sum(axis=0) > 0)
        gaps = np.flatnonzero(np.diff(cols) > 5)
        assert len(gaps) >= 1, f"{drawing}: the texture on one mesh only"
        left, right = ginger[:, cols[: gaps[0] + 1]].sum(), ginger[:, cols[gaps[0] + 1:]].sum()
        assert min(left, right) > 0.5 * max(left, right), (drawing, left, right)
    fresh.command("drawing auto", "color distortion")
    fresh.key("s")
    fresh.wait_state(lambda s: not s["side_by_side"], what="one method again")
    mesh, pose = ASSETS / "man.obj", ASSETS / "keyframe.txt"
    fresh.command(f"open {mesh} {pose}")
    fresh.wait_state(lambda s: s["n_faces"] == 642, 20, "the man again")


def test_onion_ghosts_of_neighbouring_frames(fresh, tmp_path):
    fresh.command("onion 1")
    s = fresh.wait_state(lambda s: s["onion"], what="onion on")
    assert s["ghosts_shown"] == 2, "at t = 0 only the frames after t have ghosts"
    fresh.command("t 0.5")
    s = fresh.wait_state(lambda s: s["t"] == 0.5 and s["ghosts_shown"] == 4, what="two ghosts on each side")
    img = canvas(fresh, fresh.screenshot(tmp_path / "ghosts.png")).astype(int)
    grey = (np.abs(img - [120, 120, 130]).max(axis=2) < 40) | (np.abs(img - [180, 180, 185]).max(axis=2) < 25)
    assert grey.sum() > 100, "no ghost outline drawn"
    fresh.command("onion 0")
    fresh.wait_state(lambda s: s["ghosts_shown"] == 0, what="ghosts hidden with the onion skin")


def test_onion_ghosts_lie_under_the_mesh_drawn_either_way(fresh, tmp_path):
    """Items and the raster fill hide the ghosts' outlines where they cross the mesh (they were over the raster)."""
    fresh.command("onion 1", "t 0.5")
    fresh.wait_state(lambda s: s["t"] == 0.5 and s["ghosts_shown"] == 4, what="two ghosts on each side")
    shots = {}
    for drawing in ("items", "raster"):
        fresh.command(f"drawing {drawing}")
        fresh.wait_state(lambda s: s["rastered"] == (drawing == "raster"), what=f"drawn as {drawing}")
        after_all_input(fresh, f"drawing {drawing}")  # (toggles the onion skin: twice, so it is on again)
        after_all_input(fresh, f"drawing {drawing}")
        shots[drawing] = canvas(fresh, fresh.screenshot(tmp_path / f"ghosts_{drawing}.png")).astype(int)
    fresh.command("drawing auto", "onion 0")
    differ = np.abs(shots["items"] - shots["raster"]).max(axis=2) > 60
    covered = mesh_pixels(shots["items"].astype(np.uint8))
    assert differ.sum() < 0.01 * covered.sum(), (differ.sum(), covered.sum())


def test_clicking_the_plot_over_t_sets_t(fresh):
    box = fresh.state()["boxes"]["summary_plot"]
    x = box[0] + 0.55 * (box[2] - box[0])
    fresh.click(x, (box[1] + box[3]) / 2)
    s = fresh.wait_state(lambda s: s["t"] > 0.2, what="t set by the click")
    assert 0.3 < s["t"] < 0.8, s["t"]


def test_hovering_a_bar_outlines_its_triangle(fresh):
    box = fresh.state()["boxes"]["triangle_plot"]
    fresh.move(box[0] + 0.5 * (box[2] - box[0]), (box[1] + box[3]) / 2)
    s = fresh.wait_state(lambda s: s["hover"] is not None, what="the bar's triangle")
    assert 0 < s["hover"] < s["n_faces"]
    fresh.move(5, 5)
    fresh.wait_state(lambda s: s["hover"] is None, what="no triangle once the mouse left")


def test_layout_fits_small_and_large_windows(fresh, tmp_path):
    for w, h in ((1920, 1080), (1280, 800), (800, 560), (640, 420)):
        fresh.command(f"resize {w} {h}")
        want = [max(w, MIN_SIZE[0]), max(h, MIN_SIZE[1])]  # the window never gets smaller than the minimum
        s = fresh.wait_state(lambda s: s["viewport"] == want, 10, f"a {w}x{h} window")
        s = after_all_input(fresh, "the relayout")
        fresh.screenshot(tmp_path / f"window_{w}x{h}.png")
        boxes = s["boxes"]
        for name in ("quit", "status", "canvas", "legend"):
            x0, y0, x1, y1 = boxes[name]
            assert 0 <= x0 and x1 <= want[0] + 1 and 0 <= y0 and y1 <= want[1] + 1, (w, h, name, boxes[name])
        for plot in ("triangle_plot", "summary_plot"):
            assert boxes[plot][3] - boxes[plot][1] >= MIN_PLOT_LINES * LINE_H - 2, (w, h, plot)
        if want[1] >= 800:  # there the side panel holds both plots without scrolling
            assert boxes["summary_plot"][3] <= boxes["canvas"][3] + 1, (w, h, boxes)  # the side panel is as tall


@pytest.mark.seed
def test_seed_inverted_triangle_274(fresh, seed_dir, tmp_path):
    seed_app = fresh  # the one app of this module (a second window would take the keyboard focus)
    seed_app.command(f"open {seed_dir / 'man.obj'} {seed_dir / 'keyframe.txt'}")
    s = seed_app.wait_state(lambda s: "inverted" in s["warnings"], 20, "the inverted warning")
    assert "(triangle 274)" in s["warnings"]
    seed_app.command("measure area_ratio", "t 1")
    img = canvas(seed_app, seed_app.screenshot(tmp_path / "before.png")).astype(int)
    red_before = (np.abs(img - [230, 30, 60]).max(axis=2) < 6).sum()  # not the anchor's (220, 20, 60)
    seed_app.key("i")
    s = seed_app.wait_state(lambda s: s["focus"] == 274, what="the focus on triangle 274")
    assert s["t"] == 1.0 and s["hover"] == 274 and "area ratio -0.348" in s["hover_text"]
    img = canvas(seed_app, seed_app.screenshot(tmp_path / "inverted.png")).astype(int)
    red = (np.abs(img - [230, 30, 60]).max(axis=2) < 6).sum()  # not the anchor's (220, 20, 60)
    assert red > 100 and red > 4 * red_before, f"zoomed in, the inverted triangle shows in red ({red_before} -> {red} px)"
    seed_app.key("f")
    seed_app.wait_state(lambda s: s["focus"] is None, what="fit ends the focus")
    mesh, pose = ASSETS / "man.obj", ASSETS / "keyframe.txt"
    seed_app.command(f"open {mesh} {pose}", "measure deviation")
    seed_app.wait_state(lambda s: s["n_faces"] == 642, 20, "the man again")


def test_anchor_field_undo_greyed_and_the_menus(fresh, tmp_path):
    s = fresh.state()
    assert s["texts"]["anchor"] == "0" and not s["undo_enabled"] and s["undo_tip"] == "nothing to undo"
    type_into(fresh, "anchor", "centroid")
    s = fresh.wait_state(lambda s: s["anchor"] == "centroid", what="the centroid pinned")
    assert s["texts"]["anchor"] == "centroid" and s["undo_enabled"] and s["undo_tip"] == "undo: back to vertex 0"
    fresh.key("u")
    s = fresh.wait_state(lambda s: s["anchor"] == 0, what="undo")
    assert s["texts"]["anchor"] == "0"
    assert s["recent"] and s["recent"][0][0].endswith("man.obj"), "the opened files are in File > Open recent"
    fresh.click(140, 10)  # the Playback menu ...
    fresh.screenshot(tmp_path / "menu.png")
    fresh.click(170, 37)  # ... its first entry, Play / pause
    fresh.wait_state(lambda s: s["playing"], what="Play from the menu")
    x0, y0, x1, y1 = fresh.state()["boxes"]["status"]
    fresh.click(x1 + 40, (y0 + y1) / 2)  # empty window space: the menu bar lets go of the keyboard
    fresh.key("space")
    fresh.wait_state(lambda s: not s["playing"], what="paused")
    after_all_input(fresh, "keys after the menu")  # the shortcut keys act again


def test_scene_keys_edit_play_save_and_reopen(fresh, tmp_path):
    """Issue 12's round trip in the real app: open the bundled scene, add a key, change an easing, play, save, reopen."""
    fresh.command(f"open_scene {ASSETS / 'wave.json'}")
    s = fresh.wait_state(lambda s: len(s["keys"]) == 5 and s["scene"], 20, "the bundled scene")
    fresh.screenshot(tmp_path / "scene.png")
    fresh.key("Next")  # Page Down: the next key
    s = fresh.wait_state(lambda s: s["selected_key"] == 1, what="Page Down to key 2")
    assert s["t"] == pytest.approx((s["keys"][1][0] - s["keys"][0][0]) / (s["keys"][-1][0] - s["keys"][0][0]))
    fresh.command("t 0.1", f"key_file {ASSETS / 'keyframe.txt'}")
    s = fresh.wait_state(lambda s: len(s["keys"]) == 6, what="a key added from a pose file")
    assert s["selected_key"] == 1 and "keyframe.txt" not in s["warnings"]
    fresh.command("easing easeOutBack")
    s = fresh.wait_state(lambda s: s["keys"][1][1] == "easeOutBack", what="the new key's easing")
    fresh.key("space")
    fresh.wait_state(lambda s: s["playing"] and s["t"] > 0.15, 20, "playback of the scene")
    fresh.key("space")
    digests = {}
    for t in (0.05, 0.13, 0.5, 0.77):
        fresh.command(f"t {t}")
        digests[t] = fresh.wait_state(lambda s: s["t"] == t, what=f"t = {t}")["x_digest"]
    saved = tmp_path / "edited.json"
    fresh.command(f"save_scene {saved}")
    fresh.wait_state(lambda s: s["scene"] == str(saved), what="the saved scene")
    assert saved.is_file() and not list(tmp_path.glob("*.tmp*"))
    fresh.command(f"open_scene {ASSETS / 'wave.json'}")
    fresh.wait_state(lambda s: len(s["keys"]) == 5, what="the bundled scene again")
    fresh.command(f"open_scene {saved}")
    s = fresh.wait_state(lambda s: len(s["keys"]) == 6 and s["scene"] == str(saved), what="the edited scene reopened")
    assert s["keys"][1][1] == "easeOutBack"
    for t, digest in digests.items():
        fresh.command(f"t {t}")
        assert fresh.wait_state(lambda s: s["t"] == t, what=f"t = {t}")["x_digest"] == digest, f"frame at t = {t}"
    fresh.screenshot(tmp_path / "reopened.png")
    mesh, pose = ASSETS / "man.obj", ASSETS / "keyframe.txt"
    fresh.command(f"open {mesh} {pose}")
    fresh.wait_state(lambda s: len(s["keys"]) == 2 and not s["scene"], what="two poses again")


def test_pose_mode_bends_the_bar_sets_a_key_and_undoes(fresh, tmp_path):
    """Issue 13's test: handles at both ends of the bar, one dragged through 90 degrees, set as a key, played."""
    from shapeinterp.core import read_mesh, write_pose
    bar = read_mesh(ASSETS / "bar.obj")
    V = bar.vertices
    straight = tmp_path / "bar_straight.txt"  # an end pose that is the bar itself: straight at every t
    write_pose(straight, V)
    fresh.command(f"open {ASSETS / 'bar.obj'} {straight}", "t 0.5")
    s = fresh.wait_state(lambda s: s["n_faces"] == bar.n_faces and s["t"] == 0.5, 20, "the straight bar at t = 0.5")
    fitted = s["transform"]["scale"]
    fresh.command("zoom 0.5")  # room on the canvas for the bar turned upright
    fresh.wait_state(lambda s: s["transform"]["scale"] < 0.75 * fitted, what="zoomed out")
    fresh.key("p")  # Pose mode halfway, where there is no key: posing starts from the frame at t
    fresh.wait_state(lambda s: s["posing"], what="Pose mode")
    s = fresh.state()
    pose0 = s["x_digest"]
    mid = (V[:, 1].min() + V[:, 1].max()) / 2
    left = int(np.argmin(V[:, 0] + np.abs(V[:, 1] - mid)))
    right = int(np.argmax(V[:, 0] - np.abs(V[:, 1] - mid)))
    for vertex in (left, right):  # the frame is the rest bar
        fresh.click(*fresh.world_to_window(V[vertex]))
    s = fresh.wait_state(lambda s: len(s["handles"]) == 2, what="two handles")
    pin = np.array(s["pins"][1]) + s["canvas_min"]
    centre = np.array(s["pins"][0]) + s["canvas_min"]
    radius, start = pin - centre, np.arctan2(*(pin - centre)[::-1])
    fresh._xdotool("mousemove", "--window", fresh.window, int(pin[0]), int(pin[1]))
    fresh._xdotool("mousedown", "1")
    for step in range(1, 31):  # a quarter turn about the other end, counter-clockwise, in 3-degree steps
        a = start - np.radians(3 * step)  # (window y points down)
        x, y = centre + np.linalg.norm(radius) * np.array([np.cos(a), np.sin(a)])
        fresh._xdotool("mousemove", "--window", fresh.window, int(round(x)), int(round(y)))
        fresh.wait_state(lambda s: s["pins"] and np.hypot(*(np.array(s["pins"][1]) + s["canvas_min"] - [x, y])) < 3,
                         10, f"the pin at step {step}")
    fresh._xdotool("mouseup", "1")
    s = after_all_input(fresh, "the drag")
    fresh.screenshot(tmp_path / "posed.png")
    assert s["edge_error"] < 0.02, f"the posed bar's edges changed by {s['edge_error']:.1%}"
    bent = s["x_digest"]
    assert bent != pose0
    fresh.key("u")  # undo the drag: the pose before it comes back
    s = fresh.wait_state(lambda s: s["x_digest"] != bent, what="undo")
    fresh.chord("shift", "u")
    fresh.wait_state(lambda s: s["x_digest"] == bent, what="redo")
    keys = len(s["keys"])
    fresh.chord("shift", "k")  # Set key: the pose becomes a new key halfway
    s = fresh.wait_state(lambda s: len(s["keys"]) == keys + 1, what="the key set")
    assert s["keys"][1][0] == 0.5
    fresh.key("p")
    s = fresh.wait_state(lambda s: not s["posing"], what="playback again")
    assert s["x_digest"] == bent and s["edge_error"] < 0.02, "the new key is the posed bar"
    for t in (0.1, 0.2, 0.3, 0.4):  # from the straight bar to the new key: the bar turns, keeping its edges
        fresh.command(f"t {t}")
        s = fresh.wait_state(lambda s: s["t"] == t, what=f"t = {t}")
        assert s["edge_error"] < 0.02, (t, s["edge_error"])
    fresh.screenshot(tmp_path / "played.png")
    mesh, pose = ASSETS / "man.obj", ASSETS / "keyframe.txt"
    fresh.command(f"open {mesh} {pose}")
    fresh.wait_state(lambda s: s["n_faces"] == 642, 20, "the man again")


def test_a_pose_goes_on_converging_while_the_dragged_pin_rests(fresh, tmp_path):
    """A drag step runs a budget of iterations; with the pin held still the next frames run more, until settled."""
    from shapeinterp.core import write_obj, write_pose
    from tests.meshgen import grid_mesh

    V, F = grid_mesh(60, 20, width=6.0, height=1.0)  # 2,400 triangles: a drag step of 20 iterations
    write_obj(tmp_path / "long.obj", V, F)
    write_pose(tmp_path / "long_pose.txt", V + [0.0, 1.0])
    fresh.command(f"open {tmp_path / 'long.obj'} {tmp_path / 'long_pose.txt'}", "t 0")
    fresh.wait_state(lambda s: s["n_faces"] == len(F) and s["t"] == 0, 20, "the long bar")
    fresh.key("p")
    fresh.wait_state(lambda s: s["posing"], what="Pose mode")
    for vertex in (0, 60):  # both bottom corners
        fresh.click(*fresh.world_to_window(V[vertex]))
    s = fresh.wait_state(lambda s: len(s["handles"]) == 2, what="two handles")
    pin = np.array(s["pins"][1]) + s["canvas_min"]
    fresh._xdotool("mousemove", "--window", fresh.window, int(pin[0]), int(pin[1]))
    fresh._xdotool("mousedown", "1")
    try:
        fresh._xdotool("mousemove", "--window", fresh.window, int(pin[0] - 150), int(pin[1] - 250))
        s = fresh.wait_state(lambda s: s["pins"][1][1] + s["canvas_min"][1] < pin[1] - 200, 10, "the pin moved")
        seen = {s["x_digest"]}
        # no more motion: the pose still changes, frame after frame (each one a refinement)
        fresh.wait_state(lambda s: seen.add(s["x_digest"]) or len(seen) >= 4, 20, "the resting drag refined")
    finally:
        fresh._xdotool("mouseup", "1")
    after_all_input(fresh, "the release")
    fresh.key("p")
    fresh.wait_state(lambda s: not s["posing"], what="playback again")


def test_new_mesh_from_image_posed_played_and_exported(fresh, tmp_path):
    """Issue 14's test: a PNG made here, meshed in the app, shown textured, posed into a key, exported as a GIF."""
    from PIL import Image, ImageDraw
    art = tmp_path / "art.png"
    picture = Image.new("RGBA", (300, 120), (0, 0, 0, 0))
    draw = ImageDraw.Draw(picture)
    draw.rectangle((10, 40, 290, 80), fill=(230, 60, 40, 255))  # a red bar
    draw.rectangle((150, 40, 290, 80), fill=(40, 80, 230, 255))  # its right half blue
    picture.save(art)
    fresh.command(f"new_mesh {art}")
    s = fresh.wait_state(lambda s: s["mesh"].endswith("art_mesh.obj") and s["texture_shown"], 60, "the meshed drawing")
    img = canvas(fresh, fresh.screenshot(tmp_path / "textured.png")).astype(int)
    red = (np.abs(img - [230, 60, 40]).max(axis=2) < 25).sum()
    blue = (np.abs(img - [40, 80, 230]).max(axis=2) < 25).sum()
    assert red > 2000 and blue > 2000, "the picture is drawn on the mesh"
    fresh.key("w")  # without the wireframe: the picture alone (no triangle items drawn)
    fresh.wait_state(lambda s: not s["wireframe"], what="wireframe off")
    img = canvas(fresh, fresh.screenshot(tmp_path / "texture_only.png")).astype(int)
    assert (np.abs(img - [230, 60, 40]).max(axis=2) < 25).sum() > red, "more of the picture shows without edges"
    fresh.key("w")
    fresh.wait_state(lambda s: s["wireframe"], what="wireframe on")
    # pose: pin the left end, drag the right end up, make that the end key
    from shapeinterp.core import read_mesh
    V = read_mesh(tmp_path / "art_mesh.obj").vertices
    left, right = int(np.argmin(V[:, 0])), int(np.argmax(V[:, 0]))
    fresh.command("t 1")
    fresh.key("p")
    fresh.wait_state(lambda s: s["posing"], what="Pose mode")
    for vertex in (left, right):
        fresh.click(*fresh.world_to_window(V[vertex]))
    s = fresh.wait_state(lambda s: len(s["handles"]) == 2, what="two pins")
    x, y = np.array(s["pins"][1]) + s["canvas_min"]
    fresh._xdotool("mousemove", "--window", fresh.window, int(x), int(y))
    fresh._xdotool("mousedown", "1")
    for step in range(1, 11):
        fresh._xdotool("mousemove", "--window", fresh.window, int(x - 4 * step), int(y - 12 * step))
        fresh.wait_state(lambda s: s["pins"] and abs(s["pins"][1][1] + s["canvas_min"][1] - (y - 12 * step)) < 3,
                         10, f"the pin at step {step}")
    fresh._xdotool("mouseup", "1")
    after_all_input(fresh, "the drag")
    fresh.chord("shift", "k")  # Set key
    fresh.key("p")
    s = fresh.wait_state(lambda s: not s["posing"] and "set at" in s["warnings"], what="the key set")
    from shapeinterp.core import read_scene
    fresh.command(f"save_scene {tmp_path / 'art.json'}")  # the scene names the picture as the mesh does
    fresh.wait_state(lambda s: (tmp_path / "art.json").exists(), what="the scene saved")
    assert read_scene(tmp_path / "art.json").image == Path(read_mesh(tmp_path / "art_mesh.obj").image).resolve()
    gif = tmp_path / "art.gif"
    fresh.command(f"export {gif} gif arap")
    fresh.wait_state(lambda s: (s["export"] or "").startswith("exported"), 60, "the GIF")
    frames = []
    with Image.open(gif) as movie:
        for k in range(movie.n_frames):
            movie.seek(k)
            frames.append(np.asarray(movie.convert("RGB")).astype(int))
    assert len(frames) == s["frames"]
    for frame in (frames[0], frames[-1]):
        assert (np.abs(frame - [230, 60, 40]).max(axis=2) < 30).sum() > 300, "red texture in the GIF"
        assert (np.abs(frame - [40, 80, 230]).max(axis=2) < 30).sum() > 300, "blue texture in the GIF"
    assert not np.array_equal(frames[0], frames[-1]), "the picture moves"
    mesh, pose = ASSETS / "man.obj", ASSETS / "keyframe.txt"
    fresh.command(f"open {mesh} {pose}", "color distortion")
    fresh.wait_state(lambda s: s["n_faces"] == 642 and s["color"] == "distortion", 20, "the man again")



def test_a_drag_reads_the_pointer_where_it_is_now_in_the_frames_own_pixels(fresh):
    """The live pointer (GLFW, as the frame's work starts) and Dear PyGui's agree where the pointer rests."""
    s = fresh.state()
    x0, y0 = s["canvas_min"]
    w, h = s["canvas_size"]
    for fx, fy in ((0.3, 0.4), (0.7, 0.6)):
        x, y = x0 + fx * w, y0 + fy * h
        fresh.move(x, y)
        s = fresh.wait_state(lambda s: s["mouse"] is not None and abs(s["mouse"][0] - fx * w) < 1.5
                             and abs(s["mouse"][1] - fy * h) < 1.5, what="the hover there")
        assert s["pointer_now"] is not None, "no live pointer: drags follow a frame behind"
        np.testing.assert_allclose(s["pointer_now"], [x, y], atol=1.5)
        np.testing.assert_allclose(np.subtract(s["pointer_now"], s["canvas_min"]), s["mouse"], atol=1.5)

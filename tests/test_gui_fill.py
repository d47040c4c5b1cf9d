"""The fill of a large mesh in the real app (issue 11, bug 3): it lies under its outline, from a screenshot.

A mesh above the app's item budget is drawn as its outline over a fill,
both rasterised with numpy into one texture (``app/gui/canvas.py``
:class:`RasterFill`). The fill used to stick out 2-5 px right and down from
the outline, stair-stepped, and further while playing. Here, on
``assets/large.obj`` under Xvfb: no fill pixel lies outside the outline,
the inside of the outline is filled without gaps, and the outline is where
the mesh is (from the app's transform and the pose computed here) within
1 px, at rest, after stepping t, and while playing.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from shapeinterp import LinearInterpolator
from shapeinterp.app.loading import load_input
from shapeinterp.core.geometry import boundary_edges
from tests.support.gui import RunningApp, canvas, wait_for

pytestmark = [pytest.mark.gui, pytest.mark.timeout(120)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")

#: The app's plain fill (``app/gui/canvas_math.py`` PLAIN_FILL) and outline (``canvas.py`` OUTLINE) colors.
PLAIN_FILL = np.array([205, 150, 90])
OUTLINE_MAX = 3 * 120  # the outline is (40, 40, 40); its anti-aliased rim blends into the fill or background


@pytest.fixture(scope="module")
def large(display, tmp_path_factory, assets_dir):
    args = [assets_dir / "large.obj", assets_dir / "large_pose.txt"]
    with RunningApp(display, args, workdir=tmp_path_factory.mktemp("fill"), startup_timeout=60) as app:
        app.wait_state(lambda s: s["n_faces"] == 49405 and s["outline_only"], 30, "the large mesh")
        app.command("color plain", "onion 0", "mode linear", "t 0")
        loaded = load_input(*args)
        app.linear = LinearInterpolator(loaded.mesh.vertices, loaded.pose.positions, loaded.mesh.faces)
        app.outline_vertices = np.unique(boundary_edges(loaded.mesh.faces))
        yield app


def expected_box(app, t):
    """The mesh's extent at ``t`` in canvas pixels (x0, x1, y0, y1), from the app's transform."""
    tr = app.state()["transform"]
    X = app.linear.at(t)[app.outline_vertices]
    x = X[:, 0] * tr["scale"] + tr["offset"][0]
    y = -X[:, 1] * tr["scale"] + tr["offset"][1]
    return x.min(), x.max(), y.min(), y.max()


def settled(app, path, timeout=30.0):
    """The canvas once two screenshots in a row agree (a screenshot may show a frame drawn before the
    last command, and a large mesh's frame takes a while on a busy machine)."""
    shots = [canvas(app, app.screenshot(path))]

    def same():
        shots.append(canvas(app, app.screenshot(path)))
        return np.array_equal(shots[-1], shots[-2])

    wait_for(same, timeout, "a settled picture")
    return shots[-1]


def fill_and_outline(image):
    """Masks of the fill-colored and the outline-colored pixels of a canvas picture."""
    rgb = image.astype(int)
    fill = np.abs(rgb - PLAIN_FILL).sum(axis=2) < 60
    outline = rgb.sum(axis=2) < OUTLINE_MAX
    return fill, outline


def outside_of(outline, grow):
    """Pixels connected to the canvas border without crossing the outline grown by ``grow`` px."""
    wall = ndimage.binary_dilation(outline, iterations=grow) if grow else outline
    labels, _ = ndimage.label(~wall)
    border = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
    return np.isin(labels, border[border > 0])


def check_fill_follows_outline(image, expected=None):
    """The numbers of the issue (bounding boxes), and the pixel-exact conditions; returns a summary.

    ``expected`` is the mesh's box from :func:`expected_box`: the 2 px outline is centred on the
    mesh's edge, and its dark core (``OUTLINE_MAX``) lies within about 0.8 px of it.
    """
    fill, outline = fill_and_outline(image)
    assert fill.sum() > 50_000 and outline.sum() > 1_000, "the mesh is not on the canvas"
    ys, xs = np.nonzero(fill)
    oy, ox = np.nonzero(outline)
    fill_box = (xs.min(), xs.max(), ys.min(), ys.max())
    outline_box = (ox.min(), ox.max(), oy.min(), oy.max())
    summary = f"fill x {fill_box[0]}-{fill_box[1]}, y {fill_box[2]}-{fill_box[3]}; " \
              f"outline x {outline_box[0]}-{outline_box[1]}, y {outline_box[2]}-{outline_box[3]}"
    # the fill ends under the outline (2 px wide, plus its anti-aliased rim): its box lies inside the
    # outline's, at most 3 px in, and centred in it within 1 px (the old fill was shifted right and down)
    inset = np.array([fill_box[0] - outline_box[0], outline_box[1] - fill_box[1],
                      fill_box[2] - outline_box[2], outline_box[3] - fill_box[3]])
    assert ((inset >= 0) & (inset <= 3)).all(), summary
    assert abs(inset[0] - inset[1]) <= 2 and abs(inset[2] - inset[3]) <= 2, f"off centre by more than 1 px: {summary}"
    if expected is not None:  # the outermost dark pixels' centres (pixel i covers [i, i + 1)) are on the mesh's box
        centre = np.array(outline_box) + 0.5
        assert np.abs(centre - expected).max() <= 1.0, f"outline off the mesh's box {np.round(expected, 1)}: {summary}"
    # nowhere does the fill reach more than 1 px beyond the outline (also between the legs, under the arms)
    beyond = fill & outside_of(outline, grow=1)
    assert beyond.sum() == 0, f"{beyond.sum()} fill pixels outside the outline; {summary}"
    # and no fill pixel touches the background directly: the outline hides every stair step
    touching = fill & ndimage.binary_dilation(outside_of(outline, grow=0) & ~outline)
    assert touching.sum() == 0, f"{touching.sum()} fill pixels next to the background; {summary}"
    # inside the outline everything is filled: no gaps
    inside = ~outside_of(outline, grow=0) & ~ndimage.binary_dilation(outline)
    assert fill[inside].mean() > 0.999, f"gaps: {(~fill[inside]).sum()} pixels inside are not filled"
    return summary


def test_the_fill_lies_under_the_outline_at_rest(large, tmp_path):
    check_fill_follows_outline(settled(large, tmp_path / "rest.png"), expected_box(large, 0.0))


def test_the_fill_follows_the_outline_after_stepping_t(large, tmp_path):
    large.command("t 0.5")
    large.wait_state(lambda s: s["t"] == 0.5, 10, "t = 0.5")
    first = settled(large, tmp_path / "half.png")
    check_fill_follows_outline(first, expected_box(large, 0.5))
    before = large.state()["frame"]
    large.key("Right", "Right", "Right")
    large.wait_state(lambda s: s["frame"] == before + 3, 10, "three steps forward")
    stepped = settled(large, tmp_path / "stepped.png")
    check_fill_follows_outline(stepped, expected_box(large, large.state()["t"]))
    assert (fill_and_outline(first)[0] != fill_and_outline(stepped)[0]).sum() > 100  # the mesh moved


def test_the_fill_follows_the_outline_while_playing(large, tmp_path):
    large.command("t 0.2")
    large.key("space")
    try:
        large.wait_state(lambda s: s["playing"] and s["t"] > 0.25, 20, "playback")
        check_fill_follows_outline(canvas(large, large.screenshot(tmp_path / "playing.png")))
    finally:
        large.key("space")
        large.wait_state(lambda s: not s["playing"], 10, "paused")


# ---------------------------------------------------------------------- a rasterised mesh's wireframe

#: A dark pixel: the wireframe's lines or the outline (the fill, the background and the red anchor marker
#: have a brighter channel).
DARK_MAX = 120
#: Most connected dark pixels off the fill: a joint of lines at the outline, not a line.
MISPLACED_MAX = 4


@pytest.fixture(scope="module")
def bar(display, tmp_path_factory):
    """A 4 x 1 bar of 800 triangles bending through 90 degrees, drawn rasterised with its wireframe."""
    from shapeinterp.core import write_obj, write_pose
    from tests.meshgen import grid_mesh

    folder = tmp_path_factory.mktemp("wire")
    V, F = grid_mesh(40, 10, width=4.0, height=1.0, jitter=0.2, rng=3)
    turn = np.pi / 2
    radius = 4.0 / turn
    angle = V[:, 0] / radius
    Q = np.column_stack([(radius - V[:, 1]) * np.sin(angle), radius - (radius - V[:, 1]) * np.cos(angle)])
    write_obj(folder / "bar.obj", V, F)
    write_pose(folder / "bar_pose.txt", Q)
    with RunningApp(display, [folder / "bar.obj", folder / "bar_pose.txt"], workdir=folder) as app:
        app.wait_state(lambda s: s["n_faces"] == len(F), 30, "the bar")
        app.command("color plain", "onion 0", "drawing raster", "frames 12", "mode linear", "t 0")
        app.wait_state(lambda s: s["rastered"] and s["wireframe"], 20, "the rasterised bar")
        yield app


def misplaced_lines(image):
    """The longest run of dark pixels (lines) off the filled shape grown by 4 px (the outline over its edge and
    the lines' rims): a wireframe drawn where the fill is not. Where lines meet at the outline their
    joint may stick out by a pixel or two, never a run of pixels as a misplaced line would."""
    rgb = image.astype(int)
    fill = np.abs(rgb - PLAIN_FILL).sum(axis=2) < 60
    dark = rgb.max(axis=2) < DARK_MAX
    assert fill.sum() > 20_000 and dark.sum() > 2_000, "the bar and its wireframe are not on the canvas"
    shape = ndimage.binary_fill_holes(ndimage.binary_dilation(fill, iterations=4))  # the lines inside it too
    labels, count = ndimage.label(dark & ~shape, structure=np.ones((3, 3)))
    return int(np.bincount(labels.ravel())[1:].max(initial=0))


def test_a_rasterised_wireframe_shows_the_frame_its_fill_shows(bar, tmp_path):
    """The fill's texture reaches the screen a frame after draw items: the lines wait for it, also while playing.

    With 12 frames the bar's free end moves tens of pixels a frame, so lines a frame ahead of (or
    behind) the fill would lie well outside it.
    """
    at_rest = misplaced_lines(settled(bar, tmp_path / "rest.png"))
    assert at_rest <= MISPLACED_MAX, f"a line of {at_rest} pixels off the fill at rest"
    bar.key("space")
    try:
        for k in range(3):
            bar.wait_state(lambda s: s["playing"] and 0.2 < s["t"] < 0.8, 20, "playback in mid-bend")
            off = misplaced_lines(canvas(bar, bar.screenshot(tmp_path / f"playing{k}.png")))
            assert off <= MISPLACED_MAX, f"a line of {off} pixels off the fill while playing (screenshot {k})"
    finally:
        bar.key("space")
        bar.wait_state(lambda s: not s["playing"], 10, "paused")

"""The canvas's and the timeline's gestures (app/gestures/), driven by plain events: no window, no Xvfb.

A 5 x 5 grid of unit squares is drawn 100 pixels to the world unit, its
origin at canvas pixel (50, 450): vertex (i, j) of the grid is at world
(i, j) and canvas (50 + 100 i, 450 - 100 j), so every threshold in pixels
is a plain number here.
"""

from __future__ import annotations

import ast
import subprocess
import sys

import numpy as np
import pytest

from shapeinterp.app.gestures import (LEFT, MIDDLE, RIGHT, CanvasGestures, CanvasTransform, KeyStripGestures,
                                      Modifiers, PanZoom, StripAxis, TimeScrub, hover_at)
from shapeinterp.app.limits import DRAG_START_PX, MARKER_PICK_PX, PICK_RADIUS_PX, ZOOM_STEP
from shapeinterp.app.loading import loaded_from_arrays
from shapeinterp.app.picking import points_in_polygon
from shapeinterp.app.state import AppState
from shapeinterp.core import Mesh
from tests.support.paths import ROOT

N = 5  # vertices per side
SCALE, ORIGIN = 100.0, np.array([50.0, 450.0])
SHIFT, CTRL = Modifiers(shift=True), Modifiers(ctrl=True)


def grid(n=N):
    x, y = np.meshgrid(np.arange(n, dtype=float), np.arange(n, dtype=float))
    V = np.column_stack([x.ravel(), y.ravel()])  # vertex i + n j at (i, j)
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return Mesh.from_arrays(V, F), V * [1.5, 1.0] + [3.0, 0.0]


def vertex(i, j, n=N):
    return i + n * j


def screen(world):
    """Canvas pixels of world points, by the test's own arithmetic (not the transform's)."""
    w = np.asarray(world, dtype=np.float64)
    return np.stack([ORIGIN[0] + SCALE * w[..., 0], ORIGIN[1] - SCALE * w[..., 1]], -1)


@pytest.fixture
def state():
    mesh, Q = grid()
    return AppState(loaded_from_arrays(mesh, Q), "grid.obj", "grid.txt")


@pytest.fixture
def view():
    return PanZoom(CanvasTransform(SCALE, ORIGIN.copy()), 600, 500)


@pytest.fixture
def gestures(state, view):
    return CanvasGestures(state, view)


@pytest.fixture
def posing(state):
    """Pose mode on the rest grid, pinned at two opposite corners (handles 0 and 1)."""
    state.enter_pose_mode()
    editor = state.posing
    assert editor.add_vertex_handle(vertex(0, 0)) == 0 and editor.add_vertex_handle(vertex(4, 4)) == 1
    return editor


def drag(gestures, a, b, button=LEFT, modifiers=Modifiers(), steps=4):
    """Press at a, move to b in a few steps (a tick after each, as frames do), release at b."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    gestures.press(a, button, modifiers)
    for s in np.linspace(0, 1, steps + 1)[1:]:
        gestures.move(a + s * (b - a))
        gestures.tick()
    gestures.release(b, button)


def click(gestures, xy, button=LEFT, modifiers=Modifiers()):
    gestures.press(xy, button, modifiers)
    gestures.release(xy, button)


# ---------------------------------------------------------------------- pin drag

def test_a_drag_on_a_pin_moves_its_target_by_the_drag_in_world_units(gestures, posing, view):
    pin = screen([4.0, 4.0])
    before = view.transform.as_dict()
    drag(gestures, pin + [3.0, -2.0], pin + [3.0 + 40.0, -2.0 - 30.0])  # grabbed 3.6 px off its centre
    np.testing.assert_allclose(posing.targets[1], [4.4, 4.3], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(posing.targets[0], [0.0, 0.0])
    assert posing.dragging is None and view.transform.as_dict() == before, "released; nothing panned"
    assert np.linalg.norm(posing.pose[vertex(4, 4)] - [4.4, 4.3]) < 1e-6, "the settled pose follows its pin"
    assert posing.undo() and np.array_equal(posing.targets[1], [4.0, 4.0]), "the whole drag is one undo step"
    assert posing.undo() and posing.handles == (vertex(0, 0),), "the step before it: the second pin added"


def test_a_pin_dragged_past_the_canvas_edge_stays_on_the_canvas(gestures, posing, view):
    pin = screen([4.0, 4.0])
    drag(gestures, pin, [900.0, -300.0])  # far past the right and top edges of the 600 x 500 canvas
    np.testing.assert_allclose(screen(posing.targets[1]), [599.0, 0.0], atol=1e-9)
    drag(gestures, [599.0, 0.0], [300.0, 200.0])  # still reachable: grabbed where it stayed
    np.testing.assert_allclose(screen(posing.targets[1]), [300.0, 200.0], atol=1e-9)


@pytest.mark.parametrize("moved, follows", [(DRAG_START_PX - 0.1, False), (DRAG_START_PX + 0.1, True)])
def test_a_pin_moves_only_once_the_drag_passes_its_start_distance(gestures, posing, moved, follows):
    pin = screen([4.0, 4.0])
    gestures.press(pin, LEFT)
    assert posing.dragging == 1
    gestures.move(pin + [moved, 0.0])
    gestures.tick()
    target = posing.targets[1]
    gestures.release(pin + [moved, 0.0], LEFT)
    expected = [4.0 + moved / SCALE, 4.0] if follows else [4.0, 4.0]
    np.testing.assert_allclose(target, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(posing.targets[1], expected, rtol=0, atol=1e-12)
    posing.undo()  # the drag if there was one, else the second pin's addition
    assert len(posing.handles) == (2 if follows else 1), "a click on a pin is no undo step"


@pytest.mark.parametrize("kind", ["pin", "pan", "box"])
def test_only_a_drag_past_its_start_follows_the_pointer_where_it_is_now(gestures, posing, kind):
    """The window reads a drag's motion live (GLFW) once it follows; a press not yet moved past its start is
    judged on the frames' own positions, so a click whose release is seen after the pointer moved on stays a
    click (the bench's second pin)."""
    press = {"pin": screen([4.0, 4.0]), "pan": screen([2.0, 2.5]), "box": screen([2.0, 2.5])}[kind]
    gestures.press(press, LEFT, Modifiers(shift=kind == "box"))
    assert not gestures.following
    gestures.move(press + [DRAG_START_PX - 0.1, 0.0])
    assert not gestures.following
    gestures.move(press + [DRAG_START_PX + 0.1, 0.0])
    assert gestures.following == (kind != "box")  # a selection keeps the frames' positions throughout
    gestures.release(press + [DRAG_START_PX + 0.1, 0.0], LEFT)
    assert not gestures.following


@pytest.mark.parametrize("off, grabbed", [(PICK_RADIUS_PX - 0.1, True), (PICK_RADIUS_PX + 0.1, False)])
def test_a_press_grabs_a_pin_within_the_pick_radius(gestures, posing, view, off, grabbed):
    pin = screen([4.0, 4.0])
    start = pin + [0.0, -off]  # above the grid's corner: no vertex nearer than the pin's
    offset = view.transform.offset.copy()
    drag(gestures, start, start + [-50.0, 0.0])
    if grabbed:
        np.testing.assert_allclose(posing.targets[1], [3.5, 4.0], atol=1e-12)
        np.testing.assert_array_equal(view.transform.offset, offset)
    else:  # off every pin: the drag pans instead
        np.testing.assert_array_equal(posing.targets[1], [4.0, 4.0])
        np.testing.assert_allclose(view.transform.offset, offset + [-50.0, 0.0], atol=1e-12)


def test_a_resting_pin_refines_the_pose_each_tick_until_settled(gestures, posing, state):
    posing.drag_iterations = 1  # one iteration a step: the pose is far from settled after a move
    pin = screen([4.0, 4.0])
    gestures.press(pin, LEFT)
    gestures.move(pin + [-120.0, 80.0])
    gestures.tick()  # the frame of the move: no refinement on top of the step
    poses = [posing.pose]
    for _ in range(3):  # the pointer rests: each frame one more step
        gestures.tick()
        poses.append(posing.pose)
    assert all(not np.array_equal(a, b) for a, b in zip(poses, poses[1:])), "each resting frame refines"
    np.testing.assert_allclose(posing.targets[1], [2.8, 3.2], atol=1e-12)  # y down on screen
    for _ in range(400):  # until it settles (to the editor's tolerance)
        version = state.version
        gestures.tick()
        if state.version == version:
            break
    settled, version = posing.pose, state.version
    gestures.tick()
    assert np.array_equal(posing.pose, settled) and state.version == version, "settled: the ticks stop"
    gestures.release(pin + [-120.0, 80.0], LEFT)


def test_the_release_position_counts_without_a_move_to_it(gestures, posing, view):
    pin = screen([4.0, 4.0])
    gestures.press(pin, LEFT)
    gestures.move(pin + [-20.0, 0.0])
    gestures.release(pin + [-70.0, 10.0], LEFT)  # a frame's events: the last motion arrives with the release
    np.testing.assert_allclose(posing.targets[1], [3.3, 3.9], atol=1e-12)
    offset = view.transform.offset.copy()
    far = screen([2.0, 2.0]) + [50.0, 50.0]
    gestures.press(far, MIDDLE)
    gestures.release(far + [12.0, 0.0], MIDDLE)
    np.testing.assert_allclose(view.transform.offset, offset + [12.0, 0.0], atol=1e-12)


def test_a_drag_ends_quietly_when_pose_mode_is_left_during_it(gestures, posing, state):
    pin = screen([4.0, 4.0])
    gestures.press(pin, LEFT)
    gestures.move(pin + [-20.0, 0.0])
    state.leave_pose_mode()
    gestures.move(pin + [-60.0, 0.0])
    gestures.tick()
    gestures.release(pin + [-60.0, 0.0], LEFT)
    np.testing.assert_allclose(posing.targets[1], [3.8, 4.0], atol=1e-12)  # the last move seen in Pose mode
    assert gestures.active is None


# ---------------------------------------------------------------------- clicks: anchor, handles

@pytest.mark.parametrize("off, pinned", [(PICK_RADIUS_PX - 0.1, True), (PICK_RADIUS_PX + 0.1, False)])
def test_a_click_within_the_pick_radius_pins_the_anchor(gestures, state, off, pinned):
    assert state.anchor == 0
    click(gestures, screen([2.0, 2.0]) + [off * 0.6, off * 0.8])
    assert state.anchor == (vertex(2, 2) if pinned else 0)


@pytest.mark.parametrize("moved, pinned", [(DRAG_START_PX - 0.1, True), (DRAG_START_PX + 0.1, False)])
def test_a_press_moved_past_the_drag_start_pans_instead_of_picking(gestures, state, view, moved, pinned):
    offset = view.transform.offset.copy()
    at = screen([2.0, 2.0])
    drag(gestures, at, at + [0.0, moved], steps=1)
    assert state.anchor == (vertex(2, 2) if pinned else 0)
    np.testing.assert_allclose(view.transform.offset, offset + ([0.0, 0.0] if pinned else [0.0, moved]), atol=1e-12)


def test_in_pose_mode_a_click_pins_a_handle_and_a_right_click_on_a_pin_removes_it(gestures, posing, state):
    click(gestures, screen([2.0, 1.0]) + [4.0, 4.0])
    assert posing.handles == (vertex(0, 0), vertex(4, 4), vertex(2, 1))
    assert state.anchor == 0, "Pose mode's click is no anchor pick"
    click(gestures, screen([3.0, 3.0]) + [PICK_RADIUS_PX + 0.5, 0.0])  # nothing near: nothing added
    assert len(posing.handles) == 3
    click(gestures, screen([4.0, 4.0]) + [2.0, 2.0], RIGHT)
    assert posing.handles == (vertex(0, 0), vertex(2, 1))


def test_a_right_drag_from_a_pin_pans_and_keeps_the_pin(gestures, posing, view):
    offset = view.transform.offset.copy()
    drag(gestures, screen([4.0, 4.0]), screen([4.0, 4.0]) + [-25.0, 15.0], RIGHT)
    assert len(posing.handles) == 2
    np.testing.assert_allclose(view.transform.offset, offset + [-25.0, 15.0], atol=1e-12)


# ---------------------------------------------------------------------- pan and zoom

@pytest.mark.parametrize("button", [LEFT, RIGHT, MIDDLE])
def test_a_drag_that_starts_off_every_pin_pans_by_the_drag(gestures, posing, view, button):
    offset = view.transform.offset.copy()
    far = screen([2.0, 2.0]) + [50.0, 50.0]  # the middle of a square: 70 px from every vertex
    drag(gestures, far, far + [31.0, -17.0], button)
    np.testing.assert_allclose(view.transform.offset, offset + [31.0, -17.0], atol=1e-12)
    assert view.transform.scale == SCALE and len(posing.handles) == 2
    np.testing.assert_array_equal(posing.targets, [[0.0, 0.0], [4.0, 4.0]])
    assert view.consume() and not view.consume(), "the view is told once"


@pytest.mark.parametrize("delta", [1.0, -2.0, 3.0])
def test_the_wheel_zooms_about_the_cursor(gestures, view, delta):
    cursor = np.array([173.0, 211.0])
    under = view.transform.screen_to_world(cursor)
    gestures.wheel(cursor, delta)
    assert view.transform.scale == pytest.approx(SCALE * ZOOM_STEP ** delta, rel=1e-12)
    np.testing.assert_allclose(view.transform.world_to_screen(under), cursor, atol=1e-9)
    assert view.consume()


def test_fit_and_the_states_requests(state, view):
    assert view.follow(state), "a new state asks for a fit"
    lo, hi = state.bounds()
    S = view.transform.world_to_screen(np.array([lo, hi]))
    assert S[:, 0].min() >= 0 and S[:, 0].max() <= 600 and S[:, 1].min() >= 0 and S[:, 1].max() <= 500
    assert not view.follow(state), "asked once, fitted once"
    view.wheel([10.0, 10.0], 4)
    state.fit()
    assert view.follow(state) and view.transform.scale == pytest.approx(float(np.min(0.88 * np.array([600, 500]) / (hi - lo))))
    state.display.set_side_by_side(True)
    assert view.follow(state) and not view.follow(state), "side by side: refitted once"


def test_one_gesture_at_a_time(gestures, posing, view):
    pin = screen([4.0, 4.0])
    gestures.press(pin, LEFT)
    gestures.press(pin + [200.0, 0.0], RIGHT)  # ignored: the drag goes on
    gestures.move(pin + [-10.0, 0.0])
    gestures.release(pin + [-10.0, 0.0], RIGHT)  # not the drag's button
    assert posing.dragging == 1
    gestures.release(pin + [-10.0, 0.0], LEFT)
    assert posing.dragging is None and gestures.active is None
    np.testing.assert_allclose(posing.targets[1], [3.9, 4.0], atol=1e-12)


# ---------------------------------------------------------------------- regions: box and lasso

def test_a_shift_drag_box_holds_exactly_the_vertices_inside_it(gestures, posing):
    a, b = screen([0.5, 1.5]), screen([2.5, 3.5])  # vertices (1..2, 2..3)
    gestures.press(a, LEFT, SHIFT)
    gestures.move(b)
    shape, outline = gestures.selection()
    assert shape == "box" and outline.shape == (4, 2)
    gestures.release(b, LEFT)
    assert gestures.selection() is None
    assert posing.handles[-1] == tuple(vertex(i, j) for j in (2, 3) for i in (1, 2))


def test_a_ctrl_drag_lasso_holds_exactly_the_vertices_inside_its_path(gestures, posing):
    # a triangle around (1, 1), (2, 1) and (1, 2); (2, 2) is just outside its long edge (x + y = 3.6)
    corners = screen([[0.6, 0.6], [3.0, 0.6], [0.6, 3.0]])
    gestures.press(corners[0], LEFT, CTRL)
    for a, b in zip(corners, np.roll(corners, -1, axis=0)):
        for s in np.linspace(0, 1, 20)[1:]:
            gestures.move(a + s * (b - a))
    shape, outline = gestures.selection()
    assert shape == "lasso" and len(outline) > 10
    gestures.release(corners[0], LEFT)
    assert posing.handles[-1] == (vertex(1, 1), vertex(2, 1), vertex(1, 2))


def test_a_lasso_around_nothing_free_adds_no_region(gestures, posing, state):
    around = screen([[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]])  # only vertex 0, a pin already
    gestures.press(around[0], LEFT, CTRL)
    for p in around[1:]:
        gestures.move(p)
    gestures.release(around[0], LEFT)
    assert len(posing.handles) == 2
    assert "no free vertex" in state.warning_line()


def test_points_in_polygon_even_odd():
    L = [[0, 0], [4, 0], [4, 1], [1, 1], [1, 4], [0, 4]]  # an L: (2, 2) is in its notch
    points = [[0.5, 0.5], [3.5, 0.5], [0.5, 3.5], [2, 2], [5, 0.5], [-1, 2], [0.5, 4.5]]
    assert points_in_polygon(points, L).tolist() == [True, True, True, False, False, False, False]
    assert not points_in_polygon([[0.5, 0.5]], [[0, 0], [1, 1]]).any(), "two corners enclose nothing"


# ---------------------------------------------------------------------- timeline

def test_a_click_near_a_key_marker_selects_it(state):
    axis = StripAxis(200.0)
    strip = KeyStripGestures(state, axis)
    last = axis.x_of(1.0)
    assert float(axis.x_of(0.0)) == MARKER_PICK_PX and float(last) == 200.0 - MARKER_PICK_PX
    assert strip.click(last - MARKER_PICK_PX - 0.1) is None and state.selected_key == 0 and state.playback.t == 0
    assert strip.click(last - MARKER_PICK_PX + 0.1) == 1
    assert state.selected_key == 1 and state.playback.t == 1.0
    assert axis.fraction_at(axis.x_of(0.25)) == pytest.approx(0.25) and axis.fraction_at(-5) == 0.0


def test_the_plots_click_and_drag_set_the_time_within_the_keys(state):
    scrub = TimeScrub(state)
    scrub.click(0.25)
    assert state.playback.t == 0.25
    scrub.drag(0.75)
    assert state.playback.t == 0.75
    scrub.drag(7.0)
    assert state.playback.t == 1.0


# ---------------------------------------------------------------------- hover

def test_hover_finds_the_triangle_under_the_pointer(state, view):
    F = state.mesh.faces
    centre = state.mesh.vertices[F[5]].mean(axis=0)
    hover = hover_at(state, view.transform, screen(centre))
    assert hover.face == 5 and np.array_equal(hover.at, screen(centre))
    assert hover_at(state, view.transform, screen([-1.0, -1.0])).face is None
    assert hover_at(state, view.transform, screen(centre), pick=False).face is None
    named = hover_at(state, view.transform, None, face=5)
    assert named.face == 5
    np.testing.assert_allclose(named.at, screen(centre), atol=1e-9)


# ---------------------------------------------------------------------- no window

def test_the_gestures_import_no_gui_toolkit():
    for path in (ROOT / "app" / "gestures").glob("*.py"):
        tree = ast.parse(path.read_text())
        names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        names |= {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        assert not any("dearpygui" in name or name.startswith(("gui", "..gui")) for name in names), path
    code = "import sys, shapeinterp.app.gestures; print(sorted(m for m in sys.modules if 'dearpygui' in m))"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip() == "[]"

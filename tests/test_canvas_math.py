"""The canvas's plain maths: transform, layout, outlines, edge trails, picking triangles."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from shapeinterp.app.gui.canvas_math import TRAIL_MIN_ANGLE, CanvasTransform, Layout, boundary_loops, edge_trails
from shapeinterp.app.loading import load_input
from shapeinterp.app.picking import triangle_at
from shapeinterp.core.geometry import triangle_edges
from tests.support.states import square



# ---------------------------------------------------------------------- GUI math


def test_transform_fit_centres_and_flips_y():
    tr = CanvasTransform()
    tr.fit([0, 0], [2, 1], 400, 300, margin=0.0)
    np.testing.assert_allclose(tr.world_to_screen([[0, 0], [2, 1]]), [[0, 250], [400, 50]])
    np.testing.assert_allclose(tr.world_to_screen([1, 0.5]), [200, 150])


def test_transform_roundtrip_zoom_and_pan():
    tr = CanvasTransform()
    tr.fit([-1, -1], [1, 1], 500, 400)
    p = np.array([[0.3, -0.2], [1.0, 2.0]])
    np.testing.assert_allclose(tr.screen_to_world(tr.world_to_screen(p)), p)
    cursor = np.array([120.0, 80.0])
    under = tr.screen_to_world(cursor)
    tr.zoom_at(cursor, 1.5)
    np.testing.assert_allclose(tr.world_to_screen(under), cursor)
    before = tr.world_to_screen(p)
    tr.pan(10, -5)
    np.testing.assert_allclose(tr.world_to_screen(p), before + [10, -5])


def test_layout_fits_the_viewport():
    for w, h in ((1280, 820), (800, 600), (2560, 1440)):
        lay = Layout.from_viewport(w, h, 23)
        assert lay.canvas_w + lay.scale_w + lay.side_w < w and lay.canvas_h < h
        assert min(lay.canvas_w, lay.canvas_h, lay.plot_h) > 0


def test_boundary_loops_of_grid():
    mesh, _ = square(3)
    loops = boundary_loops(mesh.faces)
    assert len(loops) == 1 and loops[0][0] == loops[0][-1] and len(loops[0]) == 9


def test_boundary_loops_two_parts(assets_dir):
    loaded = load_input(assets_dir / "two_parts.obj", assets_dir / "two_parts_pose.txt")
    assert len(boundary_loops(loaded.mesh.faces)) == 2


def _walked(trails):
    """The edges the paths walk, as sorted vertex pairs with their counts."""
    pairs = np.sort(np.concatenate([np.stack([t[:-1], t[1:]], axis=1) for t in trails]), axis=1)
    return np.unique(pairs, axis=0, return_counts=True)


def _turn_cosines(P, trail):
    a, b = P[trail[:-2]] - P[trail[1:-1]], P[trail[2:]] - P[trail[1:-1]]
    return (a * b).sum(axis=1) / (np.hypot(*a.T) * np.hypot(*b.T))


@pytest.mark.parametrize("name", ["one triangle", "grid", "man", "two_parts"])
def test_edge_trails_walk_every_edge_once_or_twice_in_few_paths(name, man, assets_dir):
    if name == "one triangle":
        P, F = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 2]])
    elif name == "grid":
        mesh, _ = square(6)
        P, F = mesh.vertices, mesh.faces
    elif name == "man":
        P, F = man.mesh.vertices, man.mesh.faces
    else:
        loaded = load_input(assets_dir / "two_parts.obj", assets_dir / "two_parts_pose.txt")
        P, F = loaded.mesh.vertices, loaded.mesh.faces
    trails = edge_trails(F, P)
    edges = np.unique(triangle_edges(F), axis=0)
    walked, counts = _walked(trails)
    assert np.array_equal(walked, edges)  # every edge, and nothing else
    assert set(counts.tolist()) <= {1, 2}
    odd = int((np.bincount(edges.ravel()) % 2).sum())
    assert (counts == 2).sum() <= odd // 2  # an edge twice only to pair two odd vertices
    assert all(len(t) >= 2 and len(t) <= 4096 for t in trails)
    for t in trails:  # no joint going (nearly) straight back
        cos = _turn_cosines(P, t)
        assert np.all(cos <= np.cos(np.radians(TRAIL_MIN_ANGLE)) + 1e-12)
    if name == "one triangle":
        assert len(trails) == 1 and trails[0][0] == trails[0][-1]
    if name == "man":  # far fewer draw items than triangles (642)
        assert len(trails) < 60


def test_edge_trails_split_long_paths_and_the_empty_mesh():
    mesh, _ = square(12)
    trails = edge_trails(mesh.faces, mesh.vertices, max_points=10)
    assert max(len(t) for t in trails) == 10
    walked, counts = _walked(trails)
    assert np.array_equal(walked, np.unique(triangle_edges(mesh.faces), axis=0))
    assert edge_trails(np.zeros((0, 3), np.int64)) == []


def test_triangle_at():
    mesh, _ = square(2)
    assert triangle_at(mesh.vertices, mesh.faces, [0.8, 0.2]) == 0
    assert triangle_at(mesh.vertices, mesh.faces, [0.2, 0.8]) == 1
    assert triangle_at(mesh.vertices, mesh.faces, [3, 3]) is None


def test_no_module_outside_the_gui_package_loads_dear_pygui():
    """Import every module of the package but those of app/gui/ in a fresh interpreter."""
    import importlib
    import pkgutil

    packages = [importlib.import_module(f"shapeinterp{p}")
                for p in ("", ".core", ".app", ".app.export", ".assets", ".app.gui")]
    names = [p.__name__ for p in packages] + [m.name for p in packages[:-1]
                                              for m in pkgutil.iter_modules(p.__path__, p.__name__ + ".")]
    names += ["shapeinterp.app.gui.canvas_math"]
    assert "shapeinterp.app.state" in names and "shapeinterp.app.cli" in names
    code = ("import importlib, sys\n"
            f"for name in {names!r}:\n"
            "    importlib.import_module(name)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'dearpygui'))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_hover_prefers_the_inverted_sliver():
    # a big triangle and an inverted sliver folded over it
    X = np.array([[0, 0], [4, 0], [0, 4], [1, 1], [1.2, 1.1], [1.1, 1.3]], dtype=float)
    F = np.array([[0, 1, 2], [3, 5, 4]])
    assert triangle_at(X, F, (1.1, 1.12)) == 1, "the smaller triangle under the cursor"
    assert triangle_at(X, F, (1.1, 1.12), inverted=[False, True]) == 1
    assert triangle_at(X, F, (3.0, 0.5)) == 0 and triangle_at(X, F, (5.0, 5.0)) is None

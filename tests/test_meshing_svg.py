"""Meshing SVG drawings: filled shapes with holes, curves flattened, overlaps and shared edges, the painted texture."""

from __future__ import annotations

import sys
import warnings

import numpy as np
import pytest
from PIL import Image

from shapeinterp import core
from shapeinterp.core import read_mesh
from shapeinterp.core.drawing import DrawingMesher, mesh_drawing
from shapeinterp.core.outline import EmptyDrawingError
from tests.support.drawings import holes, mesh_quietly


SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" viewBox="0 0 400 200">
<path fill="#c84" fill-rule="evenodd" d="M 20 20 H 180 V 180 H 20 Z M 60 60 H 140 V 140 H 60 Z"/>
<circle cx="290" cy="100" r="80" fill="#48c"/>
<path d="M 0 0 L 400 200" stroke="black" fill="none"/>
</svg>
"""


def test_svg_filled_paths_become_parts_with_holes_and_flattened_curves(tmp_path):
    path = tmp_path / "shapes.svg"
    path.write_text(SVG)
    with pytest.warns(core.InputWarning, match=r"1 stroked shapes without a fill are ignored"):
        mesher = DrawingMesher(path, flatten=0.05)
    outline = mesher.outline
    assert (outline.width, outline.height) == (200.0, 100.0)
    circle = max(outline.rings, key=lambda r: r[:, 0].mean())  # the viewBox halves everything
    radius = np.hypot(circle[:, 0] - 145.0, circle[:, 1] - 50.0)
    assert np.all(np.abs(radius - 40.0) < 1e-6) and len(circle) > 30
    # the pieces between the points stay within the tolerance of the circle
    mid = (circle + np.roll(circle, -1, axis=0)) / 2
    assert (40.0 - np.hypot(mid[:, 0] - 145.0, mid[:, 1] - 50.0)).max() <= 0.05 + 1e-9
    mesh = mesher.mesh(max_area=10.0)
    assert mesh.components()[1] == 2 and holes(mesh) == 1
    assert mesh.image == str(path)
    area = core.geometry.signed_areas(mesh.vertices, mesh.faces).sum()
    assert abs(area - (80 * 80 - 40 * 40 + np.pi * 40 ** 2)) < 0.01 * area


def test_svg_without_a_filled_shape_is_a_clear_error(tmp_path):
    path = tmp_path / "lines.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">'
                    '<path d="M0 0 L 10 10" stroke="black" fill="none"/></svg>')
    with pytest.raises(EmptyDrawingError, match=r"lines.svg: the SVG has no filled shape to mesh"):
        mesh_drawing(path)
    bad = tmp_path / "bad.svg"
    bad.write_text("<svg")
    with pytest.raises(core.ParseError, match=r"bad.svg: cannot read the SVG"):
        mesh_drawing(bad)


def test_svg_overlapping_shapes_and_a_self_crossing_path_fill_their_union(tmp_path):
    path = tmp_path / "overlap.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="200" height="120">'
                    '<circle cx="60" cy="60" r="50" fill="red"/><circle cx="120" cy="60" r="50" fill="blue"/>'
                    '<path d="M 150 10 L 190 110 L 150 110 L 190 10 Z" fill="green"/></svg>')
    mesh = mesh_quietly(path, max_area=20.0, flatten=0.05)
    assert mesh.components()[1] == 1 and holes(mesh) == 0
    # the union on a fine grid (y down, as in the SVG): two discs and the bow tie's two triangles
    x, y = np.meshgrid(np.arange(0, 200, 0.25) + 0.125, np.arange(0, 120, 0.25) + 0.125)
    discs = ((x - 60) ** 2 + (y - 60) ** 2 < 2500) | ((x - 120) ** 2 + (y - 60) ** 2 < 2500)
    bow = (np.abs(x - 170) < 20 * np.abs(y - 60) / 50) & (np.abs(y - 60) < 50)
    expected = (discs | bow).sum() * 0.0625
    area = core.geometry.signed_areas(mesh.vertices, mesh.faces).sum()
    assert abs(area - expected) < 0.005 * expected


ABUTTING = ('<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100">'
            '<rect x="10" y="30" width="90" height="40" fill="#e63c28"/>'
            '<rect x="100" y="30" width="90" height="40" fill="#2850e6"/>'
            '<rect x="40" y="30" width="30" height="40" fill="#28c850" opacity="0.5"/></svg>')


def test_svg_shapes_sharing_edges_are_meshed_not_a_crash(tmp_path):
    """Abutting and stacked shapes share corners and edges: Triangle crashed the process on them."""
    import subprocess

    path = tmp_path / "abutting.svg"
    path.write_text(ABUTTING)
    out = tmp_path / "abutting_mesh.obj"
    run = subprocess.run([sys.executable, "-m", "shapeinterp", "mesh", str(path), "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    mesh = read_mesh(out)
    assert mesh.components()[1] == 1 and holes(mesh) == 0
    area = core.geometry.signed_areas(mesh.vertices, mesh.faces).sum()
    assert abs(area - 180 * 40) < 1e-6 * area  # the union of the three rectangles, exactly


def test_the_pslg_has_no_repeated_vertex_nor_overlapping_segment():
    from shapeinterp.core.triangulate import _pslg

    left = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    right = np.array([[1.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 2.0]])  # shares (1, 0) and runs along x = 1
    V, S = _pslg([left, right])
    assert len(np.unique(V, axis=0)) == len(V) == 7
    pieces = {tuple(sorted(map(tuple, V[s].tolist()))) for s in S}
    assert len(pieces) == len(S) == 8  # 4 + 4 edges, the shared one once: x = 1 from y 0 to 1, then 1 to 2
    assert ((1.0, 0.0), (1.0, 1.0)) in pieces and ((1.0, 1.0), (1.0, 2.0)) in pieces
    assert ((1.0, 0.0), (1.0, 2.0)) not in pieces


def test_an_svg_mesh_is_textured_with_its_painting(tmp_path, capsys):
    """The .mtl names a PNG painted from the SVG's shapes in their colors (Pillow cannot read an SVG)."""
    from shapeinterp.app.meshing import mesh_to_files
    from shapeinterp.core.svg_outline import PICTURE_SIDE, svg_picture

    path = tmp_path / "abutting.svg"
    path.write_text(ABUTTING)
    picture = svg_picture(path)
    assert picture.shape == (PICTURE_SIDE // 2, PICTURE_SIDE, 4)  # the viewport's aspect, 200 x 100
    px = PICTURE_SIDE / 200  # pixels per SVG unit

    def at(x, y):  # the pixel at SVG point (x, y), y down
        return picture[int(y * px), int(x * px)].astype(int)

    assert (at(20, 50) == [230, 60, 40, 255]).all() and (at(150, 50) == [40, 80, 230, 255]).all()
    assert np.abs(at(55, 50)[:3] - (np.array([230, 60, 40]) + np.array([40, 200, 80])) / 2).max() <= 1  # 50% over
    assert at(20, 10)[3] == 0 and at(195, 50)[3] == 0  # clear outside the shapes
    edge = picture[int(50 * px), int(10 * px) - 2:int(10 * px) + 2, 3]  # the left edge, anti-aliased
    assert edge[0] == 0 and edge[-1] == 255
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mesh, mtl = mesh_to_files(path, tmp_path / "art.obj", triangles=500)
    texture = tmp_path / "art.png"
    assert mesh.image == str(texture) and "map_Kd art.png" in mtl.read_text()
    with Image.open(texture) as saved:
        assert np.array_equal(np.asarray(saved.convert("RGBA")), picture)
    assert read_mesh(tmp_path / "art.obj").image == str(texture)

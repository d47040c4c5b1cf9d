"""Meshing drawings: outlines of synthetic Pillow images and SVGs, quality triangulation, texture coordinates.

The checks of issue 14 on pictures drawn here: every pixel at or above the
alpha threshold is covered by the mesh (its centre lies in a triangle), at
most 5% of the mesh's area lies over pixels below the threshold (measured
on a 4 x 4 grid of samples per pixel), the minimum angle holds, and holes
and separate parts are kept.
"""

from __future__ import annotations

import re
import sys
import warnings

import numpy as np
import pytest
from PIL import Image, ImageDraw

from shapeinterp import core
from shapeinterp.core import read_mesh, write_obj
from shapeinterp.core.drawing import DrawingMesher, mesh_drawing
from shapeinterp.core.image_outline import MIN_PART_PX, SIMPLIFY_PX, mask_outline
from shapeinterp.core.optional import MissingDependencyError
from shapeinterp.core.outline import EmptyDrawingError, signed_area
from shapeinterp.core.triangulate import COUNT_TOLERANCE, MIN_ANGLE_DEG
from tests.support.drawings import (CLEAR, H, PICTURES, W, area_over_background, canvas, disc_with_hole, holes,
                                    mesh_quietly, min_angles, opaque, s_curve, save, star, two_blobs, uncovered_pixels)


# --- the checks of the issue ------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(PICTURES))
def test_mesh_covers_the_drawing_keeps_its_topology_and_angles(name, tmp_path):
    draw, components, n_holes = PICTURES[name]
    image = draw()
    mesh = mesh_quietly(save(image, tmp_path), triangles=1500)
    mask = opaque(image)
    assert uncovered_pixels(mesh, mask) == 0
    assert area_over_background(mesh, mask) <= 0.05
    assert min_angles(mesh.vertices, mesh.faces).min() >= MIN_ANGLE_DEG - 1e-9
    assert mesh.components()[1] == components
    assert holes(mesh) == n_holes
    assert abs(mesh.n_faces - 1500) <= COUNT_TOLERANCE * 1500


def test_a_two_pixel_stroke_stays_one_covered_part(tmp_path):
    image = s_curve(2)
    mesh = mesh_quietly(save(image, tmp_path), max_area=4.0)
    assert uncovered_pixels(mesh, opaque(image)) == 0
    assert mesh.components()[1] == 1 and holes(mesh) == 0


@pytest.mark.parametrize("simplify", [0.0, SIMPLIFY_PX, 1.0, 3.0])
def test_simplifying_never_uncovers_a_pixel_and_stays_within_its_tolerance(simplify, tmp_path):
    image = star()
    path = save(image, tmp_path)
    traced = DrawingMesher(path, simplify=0.0).outline.rings
    mesher = DrawingMesher(path, simplify=simplify)
    rings = mesher.outline.rings
    assert len(rings) == len(traced) == 1
    # every corner kept is a traced corner, every traced corner within the tolerance of the simplified ring
    a, b = rings[0], np.roll(rings[0], -1, axis=0)
    p = traced[0][:, None, :]
    t = np.clip(((p - a) * (b - a)).sum(-1) / ((b - a) ** 2).sum(-1), 0, 1)
    dist = np.hypot(*(p - (a + t[..., None] * (b - a))).transpose(2, 0, 1)).min(axis=1)
    assert dist.max() <= simplify + 1e-9
    assert uncovered_pixels(mesher.mesh(max_area=30.0), opaque(image)) == 0
    if simplify >= 1.0:
        assert len(rings[0]) < len(traced[0]) / 4


def test_an_empty_image_is_a_clear_error(tmp_path):
    path = save(Image.new("RGBA", (50, 40), CLEAR), tmp_path, "empty.png")
    with pytest.raises(EmptyDrawingError, match=r"empty.png: the image has no drawing to mesh: no pixel is at or "
                       r"above the alpha threshold"):
        mesh_drawing(path)


def test_specks_are_dropped_with_a_note_and_kept_below_a_smaller_size(tmp_path):
    image = disc_with_hole()
    draw = ImageDraw.Draw(image)
    draw.rectangle((2, 2, 4, 4), fill=(0, 0, 0, 255))  # 3 x 3 pixels: a speck
    draw.rectangle((150, 160, 151, 161), fill=CLEAR)  # 2 x 2 pixels inside the disc: a pinhole
    path = save(image, tmp_path)
    with pytest.warns(core.InputWarning, match=rf"drawing.png: dropped 1 speck and filled 1 pinhole smaller than "
                      rf"{MIN_PART_PX:g} square pixels"):
        mesh = mesh_drawing(path, max_area=40.0)
    assert mesh.components()[1] == 1 and holes(mesh) == 1
    kept = mesh_quietly(path, max_area=40.0, min_part=1.0)
    assert kept.components()[1] == 2 and holes(kept) == 2


def test_only_specks_is_an_error(tmp_path):
    image, draw = canvas()
    draw.rectangle((10, 10, 12, 12), fill=(0, 0, 0, 255))
    with pytest.raises(EmptyDrawingError, match=r"no part of at least 16 square pixels to mesh"):
        mesh_drawing(save(image, tmp_path))


def test_alpha_threshold_decides_which_pixels_belong(tmp_path):
    image, draw = canvas()
    draw.rectangle((20, 20, 99, 99), fill=(0, 0, 0, 255))
    draw.rectangle((120, 20, 199, 99), fill=(0, 0, 0, 100))  # faint: alpha 100 of 255
    path = save(image, tmp_path)
    assert mesh_quietly(path, max_area=50.0).components()[1] == 1
    assert mesh_quietly(path, max_area=50.0, alpha_threshold=0.3).components()[1] == 2


@pytest.mark.parametrize("option, value, words", [
    ("alpha_threshold", 0, "alpha_threshold must be a finite number > 0 and <= 1; got 0"),
    ("alpha_threshold", 1.5, "alpha_threshold must be a finite number > 0 and <= 1; got 1.5"),
    ("simplify", -1, "simplify must be a finite number >= 0; got -1"),
    ("min_part", float("nan"), "min_part must be a finite number >= 0; got nan"),
    ("flatten", "0.5", "flatten must be a finite number >= 0; got '0.5'"),
    ("key_tolerance", 1, "key_tolerance must be a finite number >= 0 and < 1; got 1"),
    ("background", "#12345", "background must be 'auto' or a colour '#rrggbb'; got '#12345'"),
    ("background", None, "background must be 'auto' or a colour '#rrggbb'; got None"),
])
def test_bad_outline_options_are_named_before_the_file_is_read(option, value, words, tmp_path):
    with pytest.raises(core.OptionError, match=f"^{re.escape(words)}$"):
        DrawingMesher(tmp_path / "not there.png", **{option: value})


def test_an_image_without_alpha_is_keyed_by_its_border_colour(tmp_path):
    image = Image.new("RGB", (W, H), (255, 255, 255))
    ImageDraw.Draw(image).ellipse((40, 40, 160, 160), fill=(30, 30, 200))
    path = save(image, tmp_path, "flat.png")
    with pytest.warns(core.InputWarning, match=r"flat.png: no alpha channel: the background is the colour of the "
                      r"border, #ffffff"):
        mesh = mesh_drawing(path, max_area=50.0)
    mask = np.asarray(image)[..., 2] == 200
    assert uncovered_pixels(mesh, mask) == 0 and area_over_background(mesh, mask) <= 0.05


def test_texture_coordinates_map_each_vertex_to_its_place_in_the_image(tmp_path):
    image = two_blobs()
    path = save(image, tmp_path)
    mesh = mesh_quietly(path, triangles=800)
    assert mesh.image == str(path)
    assert np.array_equal(mesh.uv, mesh.vertices / [W, H])
    assert mesh.uv.min() >= 0 and mesh.uv.max() <= 1
    # the colour under each triangle's centroid, looked up through uv, is the blob's colour there
    centroid_uv = mesh.uv[mesh.faces].mean(axis=1)
    col = np.floor(centroid_uv[:, 0] * W).astype(int)
    row = np.floor((1 - centroid_uv[:, 1]) * H).astype(int)
    colours = np.asarray(image)[row, col, :3]
    left = mesh.vertices[mesh.faces].mean(axis=1)[:, 0] < 115
    assert (colours[left] == (255, 0, 0)).all() and (colours[~left] == (0, 0, 255)).all()


def test_a_meshed_drawing_round_trips_through_obj_with_its_image(tmp_path):
    path = save(star(), tmp_path)
    mesh = mesh_quietly(path, triangles=400)
    out = tmp_path / "out" / "star.obj"
    out.parent.mkdir()
    write_obj(out, mesh.vertices, mesh.faces, uv=mesh.uv, image=mesh.image)
    back = read_mesh(out)
    assert back.vertices.tobytes() == mesh.vertices.tobytes() and back.uv.tobytes() == mesh.uv.tobytes()
    assert np.array_equal(back.faces, mesh.faces)
    assert (out.parent / back.image).resolve() == path.resolve()


def test_area_and_angle_targets(tmp_path):
    path = save(disc_with_hole(), tmp_path)
    mesher = DrawingMesher(path)
    fine = mesher.mesh(max_area=20.0)
    assert np.abs(core.geometry.signed_areas(fine.vertices, fine.faces)).max() <= 20.0 + 1e-9
    assert (core.geometry.signed_areas(fine.vertices, fine.faces) > 0).all()  # counter-clockwise
    loose = mesher.mesh(max_area=20.0, min_angle=15.0)
    assert min_angles(loose.vertices, loose.faces).min() >= 15.0 - 1e-9
    assert loose.n_faces < fine.n_faces
    with pytest.raises(core.ArrayError, match=r"min_angle must be a finite number >= 0 and <= 33\.8; got 40\.0 \(degrees"):
        mesher.mesh(min_angle=40.0)
    with pytest.raises(core.ArrayError, match="not both"):
        mesher.mesh(triangles=100, max_area=5.0)
    for bad, words in [({"max_area": -1}, "max_area must be a finite number > 0; got -1"),
                       ({"triangles": 0}, r"triangles must be an integer >= 1 and <= \d+; got 0"),
                       ({"triangles": 2.5}, r"triangles must be an integer >= 1 and <= \d+; got 2\.5")]:
        with pytest.raises(core.OptionError, match=words):
            mesher.mesh(**bad)
    with pytest.raises(core.ArrayError, match=r"a largest triangle area of 1e-06 gives about [\d,]+ triangles for "
                       r"the [\d,]+ square units of the drawing, more than the limit of 5,000,000"):
        mesher.mesh(max_area=1e-6)  # refused at once, before Triangle would make 10^10 triangles


def test_too_few_triangles_for_the_outline_is_a_note(tmp_path):
    path = save(star(), tmp_path)
    with pytest.warns(core.InputWarning, match=r"asked for 5 triangles, but the outline alone needs \d+"):
        mesh = mesh_drawing(path, triangles=5, simplify=SIMPLIFY_PX)
    assert mesh.n_faces > 5


def test_automatic_simplification_coarsens_the_outline_only_as_far_as_a_triangle_count_needs(tmp_path):
    image = disc_with_hole()
    path = save(image, tmp_path)
    fixed = mesh_quietly(path, triangles=300, simplify=SIMPLIFY_PX)
    assert fixed.n_faces > 300 * (1 + COUNT_TOLERANCE)  # the finest outline alone needs more
    with pytest.warns(core.InputWarning, match=r"drawing.png: the outline was simplified to \d+ pixels? "
                      r"\(from 0.5\) to come near 300 triangles"):
        auto = mesh_drawing(path, triangles=300)
    assert abs(auto.n_faces - 300) <= COUNT_TOLERANCE * 300
    assert uncovered_pixels(auto, opaque(image)) == 0 and holes(auto) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a count the finest outline can meet: no coarsening, no note
        assert abs(mesh_drawing(path, triangles=3000).n_faces - 3000) <= COUNT_TOLERANCE * 3000


def test_mask_outline_orients_outer_rings_counter_clockwise_and_holes_clockwise():
    mask = np.zeros((30, 30), bool)
    mask[5:25, 5:25] = True
    mask[10:20, 10:20] = False
    outline = mask_outline(mask, simplify=0.0)
    # through the midpoints between pixel centres: each square loses an eighth of a pixel at each corner
    assert sorted(signed_area(r) for r in outline.rings) == [-99.5, 399.5]
    assert outline.inside(np.array([[15.0, 15.0], [7.0, 15.0], [1.0, 1.0]])).tolist() == [False, True, False]


def test_a_file_that_is_not_an_image_is_named(tmp_path):
    path = tmp_path / "notes.png"
    path.write_text("not a picture")
    with pytest.raises(core.ParseError, match=r"notes.png: cannot read the image: .*expected a PNG"):
        mesh_drawing(path)
    with pytest.raises(core.ParseError, match=r"gone.png: cannot read the image"):
        mesh_drawing(tmp_path / "gone.png")


def test_a_missing_optional_dependency_is_one_line_saying_how_to_install_it(tmp_path, monkeypatch):
    path = save(star(), tmp_path)
    monkeypatch.setitem(sys.modules, "triangle", None)  # import triangle now raises ImportError
    with pytest.raises(MissingDependencyError) as caught:
        mesh_quietly(path)
    message = str(caught.value)
    assert "\n" not in message and "triangle" in message and "pip install 'shapeinterp[mesh]'" in message
    monkeypatch.setitem(sys.modules, "skimage.measure", None)
    with pytest.raises(MissingDependencyError, match=r"scikit-image package"):
        mesh_quietly(path)


# --- the bundled drawing ----------------------------------------------------------------------

def test_the_bundled_drawing_is_what_the_generator_makes():
    from tests.support.scripts import load_script

    generate = load_script("generate_assets")
    assert generate.stale_textured(generate.ASSETS_DIR) == []


def test_the_bundled_textured_man_covers_its_drawing_and_has_key_poses():
    from shapeinterp.core import read_pose
    from shapeinterp.core.geometry import signed_areas
    from tests.support.paths import ASSETS

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mesh = read_mesh(ASSETS / "man_textured.obj")
    assert mesh.uv is not None and mesh.image is not None
    assert (ASSETS / mesh.image).resolve() == (ASSETS / "man_textured.png").resolve()
    with Image.open(ASSETS / "man_textured.png") as image:
        assert image.mode == "RGBA"
        rgba = np.asarray(image)
    h, w = rgba.shape[:2]
    assert np.allclose(mesh.uv, mesh.vertices / [w, h])
    mask = rgba[..., 3] >= 128
    assert rgba[0, 0, 3] == 0 and 0.3 < mask.mean() < 0.7  # transparent around the man
    colours = {tuple(c) for c in rgba[mask][:, :3].reshape(-1, 3)[::7]}
    for colour in ((214, 40, 52), (46, 160, 74), (40, 96, 200), (40, 22, 12), (255, 250, 240)):
        assert colour in colours, colour  # buttons, pupils, icing
    assert uncovered_pixels(mesh, mask) == 0 and area_over_background(mesh, mask, sub=2) <= 0.05
    assert min_angles(mesh.vertices, mesh.faces).min() >= MIN_ANGLE_DEG - 1e-9
    assert mesh.components()[1] == 1 and holes(mesh) == 0
    keys = sorted(ASSETS.glob("man_textured_key*.txt"))
    assert len(keys) >= 3
    rest = signed_areas(mesh.vertices, mesh.faces)
    for key in keys:
        Q = read_pose(key, mesh)
        assert (signed_areas(Q, mesh.faces) > 0.2 * rest).all()  # no triangle inverted or crushed
        assert np.abs(Q - mesh.vertices).max() > 50  # a limb moved by more than 50 pixels


def test_the_bundled_textured_scene_loads_with_its_texture():
    from shapeinterp.core import load_scene
    from shapeinterp.core.geometry import signed_areas
    from tests.support.paths import ASSETS

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        loaded = load_scene(ASSETS / "man_textured.json")
    assert loaded.mesh.uv is not None and loaded.mesh.image is not None
    assert len(loaded.scene.keys) >= 5 and len(loaded.poses) == len(loaded.scene.keys)
    arap = loaded.interpolator()
    rest = signed_areas(loaded.mesh.vertices, loaded.mesh.faces)
    for t in np.linspace(0, loaded.scene.keys[-1].time, 9):
        assert (signed_areas(arap.at(t), loaded.mesh.faces) > 0.2 * rest).all(), t

"""Meshing drawings: outlines of synthetic Pillow images and SVGs, quality triangulation, texture coordinates.

The checks of issue 14 on pictures drawn here: every pixel at or above the
alpha threshold is covered by the mesh (its centre lies in a triangle), at
most 5% of the mesh's area lies over pixels below the threshold (measured
on a 4 x 4 grid of samples per pixel), the minimum angle holds, and holes
and separate parts are kept.
"""

from __future__ import annotations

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

W, H = 240, 200
CLEAR = (0, 0, 0, 0)


# --- pictures -------------------------------------------------------------------------------

def canvas():
    image = Image.new("RGBA", (W, H), CLEAR)
    return image, ImageDraw.Draw(image)


def disc_with_hole():
    image, draw = canvas()
    draw.ellipse((30, 20, 210, 180), fill=(200, 120, 40, 255))
    draw.ellipse((90, 70, 150, 130), fill=CLEAR)
    return image


def two_blobs():
    image, draw = canvas()
    draw.ellipse((10, 30, 100, 150), fill=(255, 0, 0, 255))
    draw.rounded_rectangle((130, 40, 230, 180), radius=20, fill=(0, 0, 255, 255))
    return image


def star():
    image, draw = canvas()
    t = np.arange(10) * np.pi / 5 + np.pi / 2
    r = np.where(np.arange(10) % 2 == 0, 90, 38)
    draw.polygon(list(zip(120 + r * np.cos(t), 100 - r * np.sin(t))), fill=(250, 200, 0, 255))
    return image


def s_curve(width):
    image, draw = canvas()
    s = np.linspace(0, 1, 200)
    draw.line(list(zip(40 + 160 * s, 100 + 60 * np.sin(2 * np.pi * s))), fill=(0, 0, 0, 255), width=width,
              joint="curve")
    return image


#: name: (picture, components, holes)
PICTURES = {
    "disc with a hole": (disc_with_hole, 1, 1),
    "two separate blobs": (two_blobs, 2, 0),
    "star": (star, 1, 0),
    # one pixel wider than a 5-pixel stroke, the thinnest whose traced outline (through the midpoints
    # between pixel centres) stays below 5% over the background: at 3 px it is 5.4% before any simplification
    "thin S-curve": (lambda: s_curve(6), 1, 0),
}


def save(image, tmp_path, name="drawing.png"):
    path = tmp_path / name
    image.save(path)
    return path


def mesh_quietly(path, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        return mesh_drawing(path, **options)


# --- measures -------------------------------------------------------------------------------

def coverage(V, F, w, h, sub=1, eps=1e-9):
    """How many triangles cover each sample point: ``sub`` x ``sub`` samples per pixel, rows from the top."""
    count = np.zeros((h * sub, w * sub), np.int32)
    for a, b, c in V[F]:
        lo, hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
        c0, c1 = max(int(np.floor(lo[0] * sub - 0.5)), 0), min(int(np.ceil(hi[0] * sub - 0.5)), w * sub - 1)
        r0, r1 = max(int(np.floor((h - hi[1]) * sub - 0.5)), 0), min(int(np.ceil((h - lo[1]) * sub - 0.5)),
                                                                     h * sub - 1)
        if c1 < c0 or r1 < r0:
            continue
        cc, rr = np.meshgrid(np.arange(c0, c1 + 1), np.arange(r0, r1 + 1))
        px, py = (cc + 0.5) / sub, h - (rr + 0.5) / sub
        det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
        l1 = ((px - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (py - a[1])) / det
        l2 = ((b[0] - a[0]) * (py - a[1]) - (px - a[0]) * (b[1] - a[1])) / det
        inside = (l1 >= -eps) & (l2 >= -eps) & (1 - l1 - l2 >= -eps)
        count[rr[inside], cc[inside]] += 1
    return count


def uncovered_pixels(mesh, mask):
    return int((mask & (coverage(mesh.vertices, mesh.faces, mask.shape[1], mask.shape[0]) == 0)).sum())


def area_over_background(mesh, mask, sub=4):
    covered = coverage(mesh.vertices, mesh.faces, mask.shape[1], mask.shape[0], sub) > 0
    background = ~np.repeat(np.repeat(mask, sub, axis=0), sub, axis=1)
    return (covered & background).sum() / covered.sum()


def min_angles(V, F):
    def angle(p, q, r):
        u, v = q - p, r - p
        return np.degrees(np.arctan2(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]), (u * v).sum(axis=1)))
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.minimum(np.minimum(angle(a, b, c), angle(b, c, a)), angle(c, a, b))


def holes(mesh):
    """Boundary loops that are not a component's outer boundary (each component has one)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    edges = np.sort(mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    boundary = unique[counts == 1]
    n = mesh.n_vertices
    graph = coo_matrix((np.ones(len(boundary)), (boundary[:, 0], boundary[:, 1])), shape=(n, n))
    on = np.zeros(n, bool)
    on[boundary.ravel()] = True
    loops = connected_components(graph, directed=False)[1][on]
    return len(np.unique(loops)) - mesh.components()[1]


def opaque(image, threshold=128):
    return np.asarray(image)[..., 3] >= threshold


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
    with pytest.raises(core.ArrayError, match=r"min_angle must be 0..33.8 degrees"):
        mesher.mesh(min_angle=40.0)
    with pytest.raises(core.ArrayError, match="not both"):
        mesher.mesh(triangles=100, max_area=5.0)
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


# --- SVG ------------------------------------------------------------------------------------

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


# --- the command line -------------------------------------------------------------------------

def test_mesh_command_writes_a_textured_obj_and_its_mtl(tmp_path, capsys):
    from tests.support.cli import run

    image = disc_with_hole()
    ImageDraw.Draw(image).rectangle((2, 2, 4, 4), fill=(0, 0, 0, 255))  # a speck
    path = save(image, tmp_path, "disc.png")
    (tmp_path / "out").mkdir()
    out = tmp_path / "out" / "disc.obj"
    code, stdout, err = run(capsys, "mesh", path, "--out", out, "--triangles", "1200", "--min-angle", "25")
    assert code == 0, err
    assert stdout.startswith(f"shapeinterp: wrote {out} (") and "triangles, 1 part) and disc.mtl" in stdout
    assert err == [f"shapeinterp: warning: {path}: dropped 1 speck smaller than 16 square pixels (the largest "
                   f"8.5); a smaller minimum part size keeps them"]
    mesh = read_mesh(out)
    assert (out.parent / mesh.image).resolve() == path.resolve()
    assert abs(mesh.n_faces - 1200) <= COUNT_TOLERANCE * 1200
    assert min_angles(mesh.vertices, mesh.faces).min() >= 25 - 1e-9
    assert uncovered_pixels(mesh, opaque(image) & (np.arange(H)[:, None] > 10)) == 0
    assert np.allclose(mesh.uv, mesh.vertices / [W, H])
    assert sorted(p.name for p in out.parent.iterdir()) == ["disc.mtl", "disc.obj"]  # no temporaries left


@pytest.mark.parametrize("args, code, fragments", [
    (["--triangles", "10", "--max-area", "5"], 2, ["not allowed with argument"]),
    (["--alpha-threshold", "0"], 2, ["--alpha-threshold", "expected an opacity in (0, 1]"]),
    (["--min-angle", "40"], 2, ["expected degrees in 0..33.8"]),
    (["--triangles", "many"], 2, ["expected a whole number of triangles"]),
    (["--max-area", "1e-9"], 2, ["a largest triangle area of 1e-09 gives about", "more than the limit"]),
])
def test_mesh_command_refuses_bad_options_in_one_line(args, code, fragments, tmp_path, capsys):
    from tests.support.cli import one_error, run

    path = save(star(), tmp_path)
    got, _, err = run(capsys, "mesh", path, "--out", tmp_path / "m.obj", *args)
    assert got == code
    one_error(err, *fragments)
    assert not (tmp_path / "m.obj").exists()


def test_mesh_command_errors_name_the_file_and_leave_nothing(tmp_path, capsys):
    from tests.support.cli import one_error, run

    empty = save(Image.new("RGBA", (30, 30), CLEAR), tmp_path, "empty.png")
    code, _, err = run(capsys, "mesh", empty, "--out", tmp_path / "e.obj")
    assert code == 2
    one_error(err, f"{empty}: the image has no drawing to mesh")
    junk = tmp_path / "junk.png"
    junk.write_bytes(b"\x89PNG not really")
    code, _, err = run(capsys, "mesh", junk, "--out", tmp_path / "e.obj")
    assert code == 2
    one_error(err, f"{junk}: cannot read the image")
    code, _, err = run(capsys, "mesh", save(star(), tmp_path), "--out", tmp_path / "e.txt")
    assert code == 2
    one_error(err, "--out: expected a .obj file name")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["drawing.png", "empty.png", "junk.png"]


def test_mesh_command_without_the_mesh_extra_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    from tests.support.cli import one_error, run

    monkeypatch.setitem(sys.modules, "triangle", None)
    code, _, err = run(capsys, "mesh", save(star(), tmp_path), "--out", tmp_path / "m.obj")
    assert code == 1
    one_error(err, "needs the triangle package", "pip install 'shapeinterp[mesh]'")
    assert not (tmp_path / "m.obj").exists() and not (tmp_path / "m.mtl").exists()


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

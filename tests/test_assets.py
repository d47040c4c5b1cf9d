"""Tests of the shipped example meshes in ``assets/`` and of their generator.

Only numpy, scipy and the generator ``scripts/generate_assets.py`` are used
(not ``core``).
"""

from __future__ import annotations

import functools
import re

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from tests.support.scripts import load_script

generate = load_script("generate_assets")
ASSETS = generate.ASSETS_DIR

#: (mesh file, pose file, number of connected components)
PAIRS = (
    ("man.obj", "keyframe.txt", 1),
    ("bar.obj", "bar_bent.txt", 1),
    ("two_parts.obj", "two_parts_pose.txt", 2),
    ("large.obj", "large_pose.txt", 1),
)


@functools.lru_cache(maxsize=None)
def load_obj(name):
    """Parse an asset OBJ into (vertices (n, 3), 0-based faces, comment lines)."""
    verts, faces, comments = [], [], []
    for line in (ASSETS / name).read_text(encoding="ascii").splitlines():
        if line.startswith("#"):
            comments.append(line)
        elif line.startswith("v "):
            verts.append([float(t) for t in line.split()[1:]])
        elif line.startswith("f "):
            faces.append([int(t) for t in line.split()[1:]])
        else:
            raise AssertionError("unexpected OBJ line %r in %s" % (line, name))
    return np.array(verts), np.array(faces) - 1, tuple(comments)


@functools.lru_cache(maxsize=None)
def load_pose(name):
    """Parse a pose file into an (n, 2) array, checking its format."""
    text = (ASSETS / name).read_text(encoding="ascii")
    assert text.endswith("\n") and not text.endswith("\n\n")
    rows = [line.split() for line in text.splitlines()]
    assert all(len(r) == 2 for r in rows), "every pose line must be 'x y'"
    return np.array(rows, dtype=float)


def mesh_pair(obj, pose):
    """Return (start xy, faces, end xy) of an asset pair."""
    v, f, _ = load_obj(obj)
    return v[:, :2], f, load_pose(pose)


def signed_areas(xy, faces):
    """Signed area of each triangle (positive = counter-clockwise)."""
    a, b, c = (xy[faces[:, i]] for i in range(3))
    u, w = b - a, c - a
    return 0.5 * (u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0])


def min_angles(xy, faces):
    """Smallest interior angle (degrees) of each triangle."""
    p = [xy[faces[:, i]] for i in range(3)]
    lens = [np.linalg.norm(p[(i + 2) % 3] - p[(i + 1) % 3], axis=1) for i in range(3)]
    angs = []
    for i in range(3):
        a, b, c = lens[i], lens[(i + 1) % 3], lens[(i + 2) % 3]
        angs.append(np.degrees(np.arccos(np.clip((b * b + c * c - a * a) / (2 * b * c), -1, 1))))
    return np.min(angs, axis=0)


def edges_of(faces):
    """Unique undirected edges (sorted vertex pairs) and their multiplicity."""
    e = np.sort(np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0, return_counts=True)


def n_components(n, faces):
    """Number of connected components of the vertex graph."""
    e, _ = edges_of(faces)
    adj = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    return connected_components(adj, directed=False)[0]


def angle_deg(vec):
    """Polar angle of a 2D vector in degrees."""
    return np.degrees(np.arctan2(vec[1], vec[0]))


def turn_deg(before, after):
    """Counter-clockwise turn from vector ``before`` to ``after`` in (-180, 180]."""
    return -((180.0 - (angle_deg(after) - angle_deg(before))) % 360.0 - 180.0)


def man_landmarks():
    """(shoulder, tip) 0-based indices from the man.obj header."""
    header = " ".join(load_obj("man.obj")[2])
    m = re.search(r"shoulder pivot vertex (\d+), arm tip vertex (\d+)", header)
    assert m, "man.obj header must name the shoulder and tip vertices"
    return int(m.group(1)), int(m.group(2))


# --------------------------------------------------------------------------
# (a) committed files are what the generator makes (up to the mesher's choices)
# --------------------------------------------------------------------------


@functools.lru_cache(maxsize=None)
def fresh_assets():
    """The generator's meshes, made once (the fine man takes a few seconds)."""
    return tuple(generate.mesh_assets())


@functools.lru_cache(maxsize=None)
def fresh_man():
    """The generator's small gingerbread man alone."""
    return generate.man_asset("man.obj", "keyframe.txt", "gingerbread man", generate.MAN_EDGE, generate.MAN_MAX_AREA)


def committed(name):
    path = ASSETS / name
    return path.read_text(encoding="ascii") if path.is_file() else None


def test_committed_files_match_generator():
    """Every file keeps what the generator decides: boundary, header, counts, quality, the pose of its vertices.

    Not bytes: another Triangle, numpy or scipy places the interior points of
    a quality mesh differently (``assetgen/compare.py``).
    """
    problems = generate.committed_problems(committed, fresh_assets())
    scene = {"wave.json", "wave_up.txt", "wave_down.txt"}  # the waving scene (tested in test_scene.py)
    assert set(problems) == {name for pair in PAIRS for name in pair[:2]} | scene
    assert {name: found for name, found in problems.items() if found} == {}


def man_files(vertices, faces, asset=None):
    """The texts of ``man.obj``, its pose and the waving scene for a man meshed as given."""
    asset = asset or fresh_man()
    asset = asset._replace(vertices=vertices, faces=faces, pose=asset.pose_of(vertices, faces))
    return generate.asset_files([asset])


def test_another_triangulation_of_the_same_man_is_accepted():
    """A mesher that places other interior points (here: asked for 1% smaller triangles) makes a good man.obj."""
    asset = fresh_man()
    boundary = asset.boundaries[0]
    vertices, faces = generate.quality_mesh(boundary, 0.99 * asset.max_area)
    assert not (len(vertices) == len(asset.vertices) and np.array_equal(vertices, asset.vertices))
    files = man_files(vertices, faces)
    problems = generate.committed_problems(files.get, [asset])
    assert {name: found for name, found in problems.items() if found} == {}


def moved(text, line, dx):
    """``text`` with the first number of its ``line``-th line (0-based) changed by ``dx``."""
    lines = text.splitlines(keepends=True)
    words = lines[line].split(" ")
    index = 1 if words[0] == "v" else 0
    words[index] = "%.6f" % (float(words[index]) + dx)
    lines[line] = " ".join(words)
    return "".join(lines)


def first_vertex_line(text):
    return next(k for k, line in enumerate(text.splitlines()) if line.startswith("v "))


def interior_vertex_line(text, asset):
    return first_vertex_line(text) + len(asset.boundaries[0]) + 5


CHANGES = {
    "a boundary vertex moved by 1e-4": ("man.obj", lambda files, a: moved(files["man.obj"],
                                                                           first_vertex_line(files["man.obj"]) + 3, 1e-4)),
    "an interior vertex moved, its pose not": ("keyframe.txt", lambda files, a: moved(
        files["man.obj"], interior_vertex_line(files["man.obj"], a), 0.01)),
    "a pose position moved by 1e-4": ("keyframe.txt", lambda files, a: moved(files["keyframe.txt"], 7, 1e-4)),
    "a wave pose position moved by 1e-4": ("wave_up.txt", lambda files, a: moved(files["wave_up.txt"], 7, 1e-4)),
    "five decimals": ("man.obj", lambda files, a: re.sub(r"(\d\.\d{5})\d", r"\1", files["man.obj"])),
    "another header": ("man.obj", lambda files, a: files["man.obj"].replace("rotated 95 deg", "rotated 96 deg")),
    "a triangle removed": ("man.obj", lambda files, a: man_files(a.vertices, a.faces[1:])["man.obj"]),
    "triangles twice as large": ("man.obj", lambda files, a: man_files(
        *generate.quality_mesh(a.boundaries[0], 2 * a.max_area))["man.obj"]),
    "an angle under the minimum": ("man.obj", lambda files, a: man_files(
        *generate.quality_mesh(a.boundaries[0], a.max_area, 20.0))["man.obj"]),
    "the scene's fps": ("wave.json", lambda files, a: files["wave.json"].replace('"fps": 30.0', '"fps": 24.0')),
}


@pytest.mark.parametrize("change", CHANGES)
def test_a_real_change_of_a_committed_file_is_refused(change):
    """What the mesher does not decide is still compared: each change makes its file (only) out of date."""
    asset = fresh_man()
    files = generate.asset_files([asset])
    assert {n for n, found in generate.committed_problems(files.get, [asset]).items() if found} == set()
    name, change_of = CHANGES[change]
    text = change_of(files, asset)
    edited = "man.obj" if change == "an interior vertex moved, its pose not" else name
    assert text != files[edited]
    files[edited] = text
    problems = generate.committed_problems(files.get, [asset])
    assert problems[name], problems
    posed = {"keyframe.txt", "wave_up.txt", "wave_down.txt"} if edited == "man.obj" else set()  # poses of the mesh
    assert {n for n, found in problems.items() if found} <= {name, edited} | posed


def test_a_missing_file_is_out_of_date():
    asset = fresh_man()
    files = generate.asset_files([asset])
    del files["keyframe.txt"]
    assert generate.committed_problems(files.get, [asset])["keyframe.txt"] == ["missing"]


def test_generator_is_deterministic():
    assert generate.build_man(generate.MAN_EDGE, generate.MAN_MAX_AREA)[3] == {
        "shoulder": man_landmarks()[0], "tip": man_landmarks()[1]}
    first = generate.generate_all()["man.obj"]
    assert generate.generate_all()["man.obj"] == first


@pytest.mark.slow  # runs the generator
def test_check_mode(tmp_path):
    assert generate.main(["--out", str(tmp_path), "--check"]) == 1
    assert generate.main(["--out", str(tmp_path)]) == 0
    assert generate.main(["--out", str(tmp_path), "--check"]) == 0
    (tmp_path / "keyframe.txt").write_text("0 0\n")
    assert generate.main(["--out", str(tmp_path), "--check"]) == 1


# --------------------------------------------------------------------------
# (b) validity of every pair
# --------------------------------------------------------------------------


@pytest.mark.parametrize("obj, pose, components", PAIRS)
def test_pair_is_valid(obj, pose, components):
    v, faces, comments = load_obj(obj)
    xy, end = v[:, :2], load_pose(pose)
    assert len(comments) >= 2
    assert v.shape[1] == 3 and np.all(v[:, 2] == 0)
    assert faces.shape[1] == 3 and faces.min() == 0 and faces.max() == len(v) - 1
    assert len(np.unique(faces)) == len(v), "unused vertices"
    assert np.all((faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2]))
    assert end.shape == xy.shape
    assert signed_areas(xy, faces).min() > 0, "start triangles must be counter-clockwise"
    assert signed_areas(end, faces).min() > 0, "end-pose triangles must keep positive area"
    assert min_angles(xy, faces).min() >= 25.0
    _, counts = edges_of(faces)
    assert counts.max() <= 2, "non-manifold edge"
    assert n_components(len(v), faces) == components


def test_asset_sizes():
    sizes = {obj: (len(load_obj(obj)[0]), len(load_obj(obj)[1])) for obj, _, _ in PAIRS}
    assert 250 <= sizes["man.obj"][0] <= 450
    assert 300 <= sizes["bar.obj"][1] <= 2000
    assert 45_000 <= sizes["large.obj"][1] <= 55_000
    assert (ASSETS / "large.obj").stat().st_size < 3_000_000


# --------------------------------------------------------------------------
# (c) the gingerbread man and its end pose
# --------------------------------------------------------------------------


def test_man_proportions():
    xy, _, _ = mesh_pair("man.obj", "keyframe.txt")
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    assert 1.4 <= hi[0] - lo[0] <= 2.0
    assert 2.7 <= hi[1] - lo[1] <= 3.2
    assert np.all(np.abs(0.5 * (lo + hi)) < 0.1)


def test_man_raised_arm():
    xy, _, end = mesh_pair("man.obj", "keyframe.txt")
    shoulder, tip = man_landmarks()
    assert tip == int(np.argmax(xy[:, 0])), "tip is the outermost +x vertex"
    assert 0.3 < xy[shoulder, 0] < 0.6 and xy[shoulder, 1] > xy[tip, 1]
    start_vec, end_vec = xy[tip] - xy[shoulder], end[tip] - end[shoulder]
    assert end_vec[1] > 0.9 * np.linalg.norm(end_vec), "raised arm points up"
    turn = turn_deg(start_vec, end_vec)
    assert 90.0 <= turn <= 110.0
    assert abs(np.linalg.norm(end_vec) / np.linalg.norm(start_vec) - 1) < 0.05


def test_man_lowered_arm_and_legs():
    xy, _, end = mesh_pair("man.obj", "keyframe.txt")
    hand = int(np.argmin(xy[:, 0]))
    assert end[hand, 1] < xy[hand, 1] - 0.2, "-x arm moves down"
    pivot = np.array(generate.MAN_LIMBS[1].pivot)
    # counter-clockwise rotation of the -x arm = downward
    assert 30.0 <= turn_deg(xy[hand] - pivot, end[hand] - pivot) <= 50.0
    for side in (+1, -1):
        leg = np.flatnonzero(side * xy[:, 0] > 0.1)
        foot = leg[np.argmin(xy[leg, 1])]
        assert end[foot, 0] < xy[foot, 0] - 0.3, "feet move toward the lowered arm"
    body = np.abs(xy[:, 0]) < 0.3
    body &= (xy[:, 1] > -0.4) & (xy[:, 1] < 1.5)
    assert np.allclose(end[body], xy[body]), "torso and head stay still"


def test_linear_interpolation_shortens_raised_arm():
    xy, _, end = mesh_pair("man.obj", "keyframe.txt")
    shoulder, tip = man_landmarks()
    mid = 0.5 * (xy + end)
    lengths = [np.linalg.norm(p[tip] - p[shoulder]) for p in (xy, mid, end)]
    assert lengths[1] < 0.85 * lengths[0] and lengths[1] < 0.85 * lengths[2]


# --------------------------------------------------------------------------
# (d) the bent bar
# --------------------------------------------------------------------------


def test_bar_turns_270_degrees():
    xy, faces, end = mesh_pair("bar.obj", "bar_bent.txt")
    half_w = 0.5 * generate.BAR_WIDTH
    assert np.allclose(xy.min(axis=0), [-2.0, -half_w]) and np.allclose(xy.max(axis=0), [2.0, half_w])
    to_direction = np.array([[0.0, -1.0], [1.0, 0.0]])  # row vector turned by -90 deg
    caps = []
    for x in (-2.0, 2.0):
        cap = np.flatnonzero(np.isclose(xy[:, 0], x))
        lo, hi = cap[np.argmin(xy[cap, 1])], cap[np.argmax(xy[cap, 1])]
        assert np.allclose((xy[hi] - xy[lo]) @ to_direction, [half_w * 2, 0.0])
        caps.append((end[hi] - end[lo]) @ to_direction)
    # accumulate the bar direction: left cap, bottom rim edges, right cap
    bottom = np.flatnonzero(np.isclose(xy[:, 1], -half_w))
    bottom = bottom[np.argsort(xy[bottom, 0])]
    directions = [caps[0], *np.diff(end[bottom], axis=0), caps[1]]
    total = sum(turn_deg(a, b) for a, b in zip(directions[:-1], directions[1:]))
    assert abs(total - 270.0) < 1.0
    assert abs(turn_deg([1.0, 0.0], caps[0])) < 1e-3, "left end keeps its direction"


def test_bar_edge_lengths_preserved():
    xy, faces, end = mesh_pair("bar.obj", "bar_bent.txt")
    e, _ = edges_of(faces)
    ratio = np.linalg.norm(end[e[:, 0]] - end[e[:, 1]], axis=1) / np.linalg.norm(xy[e[:, 0]] - xy[e[:, 1]], axis=1)
    # The outer/inner rims of a bent strip stretch by +-(width/2)/radius
    # (14.7 % here); edges elsewhere change much less.
    assert np.abs(ratio - 1).max() < 0.15
    assert np.abs(ratio - 1).mean() < 0.06
    # the centre line keeps its length, so the rims lie on radii R -+ width/2
    radius = generate.BAR_LENGTH / np.radians(270.0)
    half_w = 0.5 * generate.BAR_WIDTH
    for y, r in ((-half_w, radius + half_w), (half_w, radius - half_w)):
        rim = np.flatnonzero(np.isclose(xy[:, 1], y))
        rim = rim[np.argsort(xy[rim, 0])]
        length = np.linalg.norm(np.diff(end[rim], axis=0), axis=1).sum()
        assert abs(length / (r * np.radians(270.0)) - 1) < 1e-3


# --------------------------------------------------------------------------
# two parts
# --------------------------------------------------------------------------


def test_two_parts_move_rigidly_and_differently():
    xy, faces, end = mesh_pair("two_parts.obj", "two_parts_pose.txt")
    e, _ = edges_of(faces)
    n = len(xy)
    labels = connected_components(coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n)),
                                  directed=False)[1]
    turns = []
    for part in range(2):
        idx = np.flatnonzero(labels == part)
        a = xy[idx] - xy[idx].mean(axis=0)
        b = end[idx] - end[idx].mean(axis=0)
        ang = np.arctan2(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]), np.sum(a * b))
        c, s = np.cos(ang), np.sin(ang)
        assert np.allclose(a @ np.array([[c, s], [-s, c]]), b, atol=2e-6), "rigid motion"
        turns.append(round(float(np.degrees(ang))))
    assert sorted(turns) == [-60, 120]


# --------------------------------------------------------------------------
# the textured man: meshed by `shapeinterp mesh`, compared as the others
# --------------------------------------------------------------------------

TEXTURED = ("man_textured.png", "man_textured.obj", "man_textured.mtl", "man_textured_key1.txt",
            "man_textured_key2.txt", "man_textured_key3.txt", "man_textured.json")


@functools.lru_cache(maxsize=None)
def fresh_textured():
    """The generator's textured man (drawn and meshed now), made once."""
    return generate.build_textured()


def committed_textured():
    return {name: (ASSETS / name).read_bytes() for name in TEXTURED}


def textured_problems(files):
    found = generate.textured_problems(files.get, fresh_textured())
    return {name: problems for name, problems in found.items() if problems}


def test_committed_textured_man_is_what_the_generator_makes():
    assert set(fresh_textured()[0]) == set(TEXTURED)
    assert textured_problems(committed_textured()) == {}


def test_the_textured_man_with_its_triangles_in_another_order_is_accepted():
    """Another numbering of the same triangles (as another mesher's) is no change."""
    files = committed_textured()
    lines = files["man_textured.obj"].decode().splitlines(keepends=True)
    faces = [k for k, line in enumerate(lines) if line.startswith("f ")]
    turned = [" ".join([line.split()[0], *line.split()[2:], line.split()[1]]) + "\n" for line in
              (lines[k] for k in faces)]
    for k, line in zip(faces, turned[::-1]):
        lines[k] = line
    files["man_textured.obj"] = "".join(lines).encode()
    assert files["man_textured.obj"] != committed_textured()["man_textured.obj"]
    assert textured_problems(files) == {}


def _edit(name, old, new, count=1):
    def edit(files):
        assert old in files[name]
        files[name] = files[name].replace(old, new, count)
    return edit


def _png_pixel(files):
    from io import BytesIO

    from PIL import Image

    with Image.open(BytesIO(files["man_textured.png"])) as image:
        image = image.copy()
    image.putpixel((200, 300), (0, 0, 0, 255))
    out = BytesIO()
    image.save(out, format="PNG")
    files["man_textured.png"] = out.getvalue()


TEXTURED_CHANGES = {
    "a boundary vertex moved by half a pixel": ("man_textured.obj", _edit("man_textured.obj", b"v 290.5 17.0 0",
                                                                          b"v 291.0 17.0 0")),
    "a texture coordinate changed": ("man_textured.obj", _edit("man_textured.obj", b"vt 0.70169082",
                                                               b"vt 0.71169082")),
    "another header count": ("man_textured.obj", _edit("man_textured.obj", b"1020 vertices", b"1021 vertices")),
    "a key pose moved by 1e-3 pixels": ("man_textured_key1.txt", _edit("man_textured_key1.txt", b"263.370515 ",
                                                                        b"263.371515 ")),
    "another material": ("man_textured.mtl", _edit("man_textured.mtl", b"Kd 1 1 1", b"Kd 1 1 0.9")),
    "the scene's fps": ("man_textured.json", _edit("man_textured.json", b'"fps": 30.0', b'"fps": 25.0')),
    "a pixel of the drawing": ("man_textured.png", _png_pixel),
}


@pytest.mark.parametrize("change", TEXTURED_CHANGES)
def test_a_real_change_of_the_textured_man_is_refused(change):
    name, edit = TEXTURED_CHANGES[change]
    files = committed_textured()
    edit(files)
    found = textured_problems(files)
    assert name in found, found
    assert set(found) <= {name, *(k for k in TEXTURED if k.endswith(".txt") and name.endswith(".obj"))}

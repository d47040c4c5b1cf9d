"""Reading OBJ meshes and end poses: every supported form, both parsers."""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import obj as objmod
from shapeinterp.core import parse_keyframe, parse_obj, read_mesh, read_pose

SQUARE = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"


def parse_quiet(text, path="<t>"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        return parse_obj(text, path)


def both_parsers(text, path="<t>"):
    """Parse with the fast path and with the exact fallback only."""
    fast = parse_quiet(text, path)
    original = objmod._parse_fast
    objmod._parse_fast = lambda buf: None
    try:
        slow = parse_quiet(text, path)
    finally:
        objmod._parse_fast = original
    return fast, slow


@pytest.mark.parametrize(
    "faces",
    ["f 1 2 3\nf 1 3 4\n", "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n", "f 1/1/1 2/2/2 3/3/3\nf 1/1/1 3/3/3 4/4/4\n",
     "f 1//1 2//2 3//3\nf 1//1 3//3 4//4\n", "f -4 -3 -2\nf -4 -2 -1\n"],
)
def test_face_index_forms(faces):
    fast, slow = both_parsers(SQUARE + faces)
    assert fast.faces.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert np.array_equal(fast.faces, slow.faces) and np.array_equal(fast.vertices, slow.vertices)
    assert fast.face_lines.tolist() == [5, 6]


def test_ignored_lines_crlf_and_no_final_newline():
    text = ("# comment\r\nmtllib a.mtl\r\no thing\r\ng grp\r\ns 1\r\nusemtl m\r\nvn 0 0 1\r\nvt 0 0\r\n"
            "\r\n" + SQUARE.replace("\n", "\r\n") + "f 1 2 3 # trailing comment\r\nf 1 3 4")
    fast, slow = both_parsers(text)
    assert fast.faces.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert fast.face_lines.tolist() == [14, 15]
    assert np.array_equal(fast.faces, slow.faces)


def test_vertex_forms_xy_xyz_xyzw():
    for v in ("v 0 0\nv 1 0\nv 0 1\n", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\n"):
        fast, slow = both_parsers(v + "f 1 2 3\n")
        assert fast.vertices.tolist() == [[0, 0], [1, 0], [0, 1]]
        assert np.array_equal(fast.vertices, slow.vertices)


def test_polygons_are_triangulated_with_a_warning():
    text = SQUARE + "v 2 0 0\nf 1 2 3 4\nf 2 5 3\n"
    with pytest.warns(core.InputWarning, match="triangulated 1 polygons"):
        mesh = parse_obj(text, "quad.obj")
    assert mesh.faces.tolist() == [[0, 1, 2], [0, 2, 3], [1, 4, 2]]
    assert mesh.face_lines.tolist() == [6, 6, 7]


def test_unused_vertices_are_kept_with_a_warning():
    with pytest.warns(core.InputWarning, match=r"u.obj:4: 1 vertices are used by no face"):
        mesh = parse_obj(SQUARE + "f 1 2 3\n", "u.obj")
    assert mesh.n_vertices == 4 and mesh.unused_vertices.tolist() == [3]


def test_z_not_flat_warns():
    with pytest.warns(core.InputWarning, match="z varies"):
        parse_obj("v 0 0 0\nv 1 0 0.1\nv 0 1 0\nf 1 2 3\n", "z.obj")


@pytest.mark.parametrize(
    "text, exc, line, words",
    [
        ("v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", core.ParseError, 2, "y coordinate, found 'x'"),
        ("v 0 0 0\nv 1\nv 0 1 0\nf 1 2 3\n", core.ParseError, 2, "at least 2"),
        ("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", core.ParseError, 2, "finite"),
        (SQUARE + "f 1 2 0\n", core.FaceIndexError, 5, "index 0"),
        (SQUARE + "f 1 2 9\n", core.FaceIndexError, 5, "vertex 9, but the file has 4"),
        (SQUARE + "f 1 -9 2\n", core.FaceIndexError, 5, "relative index -9"),
        (SQUARE + "f 1 2\n", core.FaceIndexError, 5, "2 corners, expected at least 3"),
        (SQUARE + "f 1 2 2\n", core.DegenerateTriangleError, 5, "zero area"),
        (SQUARE, core.EmptyFileError, None, "no faces"),
        ("", core.EmptyFileError, None, "empty"),
        ("# just a comment\n", core.EmptyFileError, None, "no vertices"),
        ("v 0 0 0\n\x00\x01\x02", core.BinaryFileError, 2, "binary"),
        ("v 0 0 0\n\xff", core.BinaryFileError, 2, "UTF-8"),
    ],
)
def test_errors_name_file_line_and_expectation(text, exc, line, words):
    data = text.encode("latin-1")
    with pytest.raises(exc) as info:
        parse_quiet(data, "m.obj")
    err = info.value
    assert err.path == "m.obj" and err.line == line
    assert str(err).startswith("m.obj:" + (f"{line}:" if line else " "))
    assert words in str(err)


def test_keyframe_forms_and_errors():
    pos, lines = parse_keyframe("# pose\n0 0\n\n1 0 5\n0 1", "k.txt")
    assert pos.tolist() == [[0, 0], [1, 0], [0, 1]] and lines.tolist() == [2, 4, 5]
    with pytest.raises(core.ParseError, match=r"k.txt:2: expected 2 numbers .* found 1"):
        parse_keyframe("0 0\n1\n", "k.txt")
    with pytest.raises(core.ParseError, match=r"k.txt:1: expected a number for the x coordinate"):
        parse_keyframe("a 0\n", "k.txt")


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_pose_count_mismatch_names_both_files(tmp_path):
    mesh = read_mesh(write(tmp_path, "m.obj", SQUARE + "f 1 2 3\nf 1 3 4\n"))
    short = write(tmp_path, "short.txt", "0 0\n1 0\n1 1\n")
    with pytest.raises(core.VertexCountError) as info:
        read_pose(short, mesh)
    msg = str(info.value)
    assert msg.startswith(f"{short}:3:") and "3 vertices" in msg and "m.obj has 4" in msg
    long = write(tmp_path, "long.txt", "0 0\n1 0\n1 1\n0 1\n5 5\n")
    with pytest.raises(core.VertexCountError, match=r"long.txt:5: .*vertex 5 on this line is one too many"):
        read_pose(long, mesh)


def test_pose_as_obj_with_and_without_matching_faces(tmp_path):
    mesh = read_mesh(write(tmp_path, "m.obj", SQUARE + "f 1 2 3\nf 1 3 4\n"))
    moved = SQUARE.replace("v 1 1 0", "v 2 2 0")
    Q = read_pose(write(tmp_path, "q.obj", moved + "f 1 2 3\nf 1 3 4\n"), mesh)
    assert Q[2].tolist() == [2, 2]
    assert read_pose(write(tmp_path, "q2.obj", moved), mesh)[2].tolist() == [2, 2]
    with pytest.raises(core.FaceMismatchError, match=r"q3.obj:6: .*faces differ"):
        read_pose(write(tmp_path, "q3.obj", moved + "f 1 2 3\nf 2 3 4\n"), mesh)


def test_mirror_options(tmp_path):
    mesh = read_mesh(write(tmp_path, "m.obj", SQUARE + "f 1 2 3\nf 1 3 4\n"))
    path = write(tmp_path, "down.txt", "0 0\n1 0\n1 -1\n0 -1\n")
    with pytest.warns(core.InputWarning, match="reflected y -> -y"):
        assert read_pose(path, mesh).tolist() == mesh.vertices.tolist()
    with pytest.warns(core.InputWarning, match="inverted"):
        assert read_pose(path, mesh, mirror="never")[2].tolist() == [1, -1]
    assert read_pose(path, mesh, mirror="flip-y").tolist() == mesh.vertices.tolist()
    with pytest.raises(core.ArrayError, match="mirror must be one of"):
        read_pose(path, mesh, mirror="sideways")


def test_missing_file_is_a_parse_error(tmp_path):
    with pytest.raises(core.ParseError, match="cannot read file"):
        read_mesh(tmp_path / "nope.obj")


def test_bundled_assets_load_without_warnings(assets_dir):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for mesh_name, pose_name in [("man.obj", "keyframe.txt"), ("bar.obj", "bar_bent.txt"),
                                     ("two_parts.obj", "two_parts_pose.txt"), ("large.obj", "large_pose.txt")]:
            mesh = read_mesh(assets_dir / mesh_name)
            assert read_pose(assets_dir / pose_name, mesh).shape == mesh.vertices.shape


@pytest.mark.parametrize("name", [b"two\nlines.obj", b"bad\xffbyte.obj", b"esc\x1b[31m.obj"])
def test_error_about_an_oddly_named_file_is_one_printable_line(tmp_path, name):
    path = os.path.join(os.fsencode(tmp_path), name)
    with open(path, "wb") as fh:
        fh.write(b"v 0 0\nv 1 x\n")
    with pytest.raises(core.ParseError) as info:
        read_mesh(os.fsdecode(path))
    message = str(info.value)
    assert len(message.splitlines()) == 1 and message.isprintable(), message
    assert message.encode("utf-8").endswith(b":2: expected a number for the y coordinate, found 'x'")
    assert core.errors.display_path(os.fsdecode(path)) in message


# --- every value of every line is checked, whatever the other lines look like -----------

MIXED_POSE = "0 0\n1.1 0.1 nan\n1 1.2\n-0.1 1\n0.5 0.6\n"


@pytest.mark.parametrize("text, line, found", [
    (MIXED_POSE, 2, "'1.1 0.1 nan' (a non-finite coordinate)"),
    ("0 0\n1 0\n1 1 1e200\n0 1\n", 3, "'1 1 1e200' (a coordinate beyond +-1e+150)"),
    ("0 0 0\n1 0\n1 1 inf\n", 3, "'1 1 inf' (a non-finite coordinate)"),
])
def test_pose_z_is_checked_when_lines_mix_two_and_three_values(text, line, found):
    with pytest.raises(core.ParseError) as info:
        parse_keyframe(text, "p.txt")
    assert info.value.line == line
    assert str(info.value) == (f"p.txt:{line}: expected finite numbers 'x y' of magnitude at most 1e+150, "
                               f"found {found}")


FACES_4 = "f 1 2 3\nf 1 3 4\n"


@pytest.mark.parametrize("vertices, line, row", [
    ("v 0 0\nv 1 0 nan\nv 1 1\nv 0 1\n", 2, "(1.0, 0.0, nan)"),
    ("v 0 0 0 nan\nv 1 0 0 1\nv 1 1 0 1\nv 0 1 0 1\n", 1, "(0.0, 0.0, 0.0, nan)"),
    ("v 0 0\nv 1 0 0\nv 1 1 0 1 1 inf\nv 0 1\n", 3, "(1.0, 1.0, 0.0, 1.0, 1.0, inf)"),
    ("v 0 0 0 1 0 0\nv 1 0 0 1 0 0\nv 1 1 0 1 0 0\nv 0 1 0 1 0 -inf\n", 4, "(0.0, 1.0, 0.0, 1.0, 0.0, -inf)"),
])
def test_obj_checks_every_value_of_every_v_line(vertices, line, row):
    for parse in (lambda text: parse_quiet(text, "m.obj"), _slow_only):
        with pytest.raises(core.ParseError) as info:
            parse(vertices + FACES_4)
        assert info.value.line == line
        assert f"has a non-finite coordinate {row}, expected finite numbers" in str(info.value)


def _slow_only(text):
    original = objmod._parse_fast
    objmod._parse_fast = lambda buf: None
    try:
        return parse_quiet(text, "m.obj")
    finally:
        objmod._parse_fast = original


def test_pose_file_mixing_columns_is_refused_by_read_pose(tmp_path):
    mesh = parse_quiet("v 0 0\nv 1 0\nv 1 1\nv 0 1\nv 0.5 0.5\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n", "m.obj")
    pose = write(tmp_path, "p.txt", MIXED_POSE)
    with pytest.raises(core.ParseError, match=r":2: expected finite numbers"):
        read_pose(pose, mesh)


# --- a path that is not a path ----------------------------------------------------------

@pytest.mark.parametrize("bad", [None, 3, 2.5, ["m.obj"]])
def test_a_path_that_is_not_a_path_is_an_array_error(bad):
    mesh = parse_quiet(SQUARE + FACES_4)
    for call in (lambda: read_mesh(bad), lambda: read_pose(bad, mesh), lambda: core.load_pose(bad, mesh)):
        with pytest.raises(core.ArrayError) as info:
            call()
        assert str(info.value) == (f"path must be a str, bytes or os.PathLike naming a file, "
                                   f"got {type(bad).__name__}")


def test_bytes_paths_are_read_and_named_as_text(tmp_path):
    path = os.path.join(os.fsencode(tmp_path), b"m.obj")
    with open(path, "wb") as fh:
        fh.write(b"v 0 0\nv 1 x\n")
    with pytest.raises(core.ParseError) as info:
        read_mesh(path)
    assert info.value.path == os.fsdecode(path)


# --- warnings about oddly named files ---------------------------------------------------

@pytest.mark.parametrize("name", [b"two\nlines.obj", b"bad\xffbyte.obj"])
def test_warnings_about_an_oddly_named_file_are_one_printable_line(tmp_path, name):
    path = os.fsdecode(os.path.join(os.fsencode(tmp_path), name))
    with open(path, "wb") as fh:  # a polygon, z not flat, an unused vertex: three warnings
        fh.write(b"v 0 0 0\nv 1 0 1\nv 1 1 0\nv 0 1 0\nv 5 5 0\nf 1 2 3 4\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mesh = read_mesh(path)
    messages = [str(w.message) for w in caught] + list(mesh.warnings)
    assert len(messages) == 6
    for message in messages:
        assert len(message.splitlines()) == 1 and message.isprintable(), message
        assert message.startswith(core.errors.display_path(path) + ":")


@pytest.mark.parametrize("name", [b"two\nlines.obj", b"bad\xffbyte.obj"])
@pytest.mark.parametrize("pose, error", [("0 0\n1 0\n1 1\n", core.VertexCountError),
                                         ("v 0 0\nv 1 0\nv 1 1\nv 0 1\nf 1 3 2\n", core.FaceMismatchError)])
def test_errors_naming_an_oddly_named_mesh_are_one_printable_line(tmp_path, name, pose, error):
    mesh_path = os.fsdecode(os.path.join(os.fsencode(tmp_path), name))
    with open(mesh_path, "wb") as fh:
        fh.write((SQUARE + FACES_4).encode())
    mesh = read_mesh(mesh_path)
    pose_path = write(tmp_path, "p.obj" if pose.startswith("v") else "p.txt", pose)
    with pytest.raises(error) as info:
        read_pose(pose_path, mesh)
    message = str(info.value)
    assert len(message.splitlines()) == 1 and message.isprintable(), message
    assert f"the mesh {core.errors.display_path(mesh_path)} " in message

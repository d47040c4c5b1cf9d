"""The malformed-input corpus in ``tests/corpus`` and the size limits.

Each corpus file is listed in :data:`EXPECTED` with what reading it must
give: ``LOADS`` or the exact :mod:`core.errors` class, the 1-based line the
error names (None for a problem with the whole file) and words the message
must contain, so that it says what was expected. ``mesh_*`` files are read
with :func:`core.read_mesh`; ``pose_*`` files with :func:`core.read_pose`
against ``mesh_good.obj`` (a unit square of 5 vertices and 4 triangles).
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import pytest

from shapeinterp import core
import shapeinterp.core.obj  # noqa: F401  (loads core.obj)
import shapeinterp.core.pose  # noqa: F401  (loads core.pose)
import shapeinterp.core.textio  # noqa: F401  (loads core.textio)
from shapeinterp.core import (
    BinaryFileError,
    DegenerateTriangleError,
    EmptyFileError,
    FaceIndexError,
    FaceMismatchError,
    LimitError,
    ParseError,
    VertexCountError,
)

CORPUS = Path(__file__).resolve().parent / "corpus"
LOADS = "loads"

#: file -> (expected result, line, words in the message)
EXPECTED = {
    # --- meshes: odd but valid ---------------------------------------------------------
    "mesh_good.obj": (LOADS, None, ""),
    "mesh_bom.obj": (LOADS, None, ""),
    "mesh_crlf.obj": (LOADS, None, ""),
    "mesh_cr_only.obj": (LOADS, None, ""),
    "mesh_tabs.obj": (LOADS, None, ""),
    "mesh_no_final_newline.obj": (LOADS, None, ""),
    "mesh_indented_comments.obj": (LOADS, None, ""),
    "mesh_mixed_polygons.obj": (LOADS, None, ""),
    "mesh_negative_indices.obj": (LOADS, None, ""),
    "mesh_slashes.obj": (LOADS, None, ""),
    "mesh_other_keywords.obj": (LOADS, None, ""),
    "mesh_xyzw_colors.obj": (LOADS, None, ""),
    # --- meshes: refused -----------------------------------------------------------------
    "mesh_empty.obj": (EmptyFileError, None, "file is empty"),
    "mesh_blank.obj": (EmptyFileError, None, "file is empty"),
    "mesh_only_comments.obj": (EmptyFileError, None, "no vertices: expected 'v x y [z]' lines"),
    "mesh_only_faces.obj": (EmptyFileError, None, "no vertices: expected 'v x y [z]' lines"),
    "mesh_keyframe_given_as_mesh.obj": (EmptyFileError, None, "no vertices: expected 'v x y [z]'"),
    "mesh_no_faces.obj": (EmptyFileError, None, "no faces: expected 'f' lines"),
    "mesh_binary_garbage.obj": (BinaryFileError, 3, "byte 0x89 is not valid UTF-8"),
    "mesh_nul_byte.obj": (BinaryFileError, 3, "byte 0x00 (NUL): the file is binary, expected text"),
    "mesh_utf16.obj": (BinaryFileError, 1, "UTF-16"),
    "mesh_latin1.obj": (BinaryFileError, 3, "byte 0xe9 is not valid UTF-8"),
    "mesh_truncated_vertex.obj": (ParseError, 10, "only 1 coordinate, expected at least 2"),
    "mesh_vertex_one_coord.obj": (ParseError, 2, "only 1 coordinate, expected at least 2"),
    "mesh_vertex_bare.obj": (ParseError, 3, "no coordinates, expected at least 2"),
    "mesh_letters_in_number.obj": (ParseError, 3, "expected a number for the y coordinate, found 'abc'"),
    "mesh_number_with_suffix.obj": (ParseError, 3, "expected a number for the y coordinate, found '1.0f'"),
    "mesh_comma_decimal.obj": (ParseError, 2, "expected a number for the x coordinate, found '1,5'"),
    "mesh_nan.obj": (ParseError, 3, "non-finite coordinate (nan, 1.0, 0.0), expected finite"),
    "mesh_inf.obj": (ParseError, 4, "non-finite coordinate (1.0, -inf, 0.0), expected finite"),
    "mesh_overflow_float.obj": (ParseError, 2, "non-finite coordinate (inf, 0.0, 0.0), expected finite"),
    "mesh_huge_coordinate.obj": (ParseError, 2, "vertex 2 has a coordinate beyond +-1e+150 (1e+200, 0.0, 0.0), "
                                 "expected finite numbers of magnitude at most 1e+150"),
    "mesh_index_zero.obj": (FaceIndexError, 7, "corner 1 has vertex index 0, expected 1..5"),
    "mesh_index_past_end.obj": (FaceIndexError, 10, "refers to vertex 6, but the file has 5 vertices (expected 1..5)"),
    "mesh_index_out_of_range.obj": (FaceIndexError, 7, "refers to vertex 50, but the file has 5 vertices"),
    "mesh_index_huge.obj": (FaceIndexError, 6, "refers to vertex 99999999999999999999999, beyond the limit"),
    "mesh_negative_out_of_range.obj": (FaceIndexError, 6, "relative index -6, but only 5 vertices precede this "
                                       "line (expected -1..-5)"),
    "mesh_negative_before_vertices.obj": (FaceIndexError, 1, "relative index -1, but only 0 vertices precede"),
    "mesh_face_two_corners.obj": (FaceIndexError, 7, "face has 2 corners, expected at least 3"),
    "mesh_face_no_corners.obj": (FaceIndexError, 7, "face has 0 corners, expected at least 3"),
    "mesh_face_comment_only.obj": (FaceIndexError, 7, "face has 0 corners, expected at least 3"),
    "mesh_face_text_corner.obj": (ParseError, 6, "expected an integer vertex index for corner 2"),
    "mesh_face_float_index.obj": (ParseError, 6, "expected an integer vertex index for corner 2 "
                                  "('f a b c' or 'f a/t/n ...'), found '2.0'"),
    "mesh_face_slash_first.obj": (ParseError, 6, "expected an integer vertex index for corner 1"),
    "mesh_face_slash_in_middle.obj": (ParseError, 7, "corner 3 ('f a b c' or 'f a/t/n ...'), found '/3'"),
    "mesh_face_continuation.obj": (ParseError, 6, "line continuations are not supported"),
    "mesh_degenerate_triangle.obj": (DegenerateTriangleError, 6, "triangle 2 (vertices 1, 2, 3) has zero area"),
    "mesh_repeated_corner.obj": (DegenerateTriangleError, 7, "(vertices 2, 2, 3) has zero area"),
    "mesh_duplicate_vertex.obj": (DegenerateTriangleError, 7, "(vertices 2, 3, 4) has zero area"),
    # --- poses for mesh_good.obj: odd but valid --------------------------------------------
    "pose_good.txt": (LOADS, None, ""),
    "pose_xyz.txt": (LOADS, None, ""),
    "pose_comments_blank_lines.txt": (LOADS, None, ""),
    "pose_bom_crlf.txt": (LOADS, None, ""),
    "pose_tabs.txt": (LOADS, None, ""),
    "pose_no_final_newline.txt": (LOADS, None, ""),
    "pose_inverted.txt": (LOADS, None, ""),
    "pose_obj_vertices_only.obj": (LOADS, None, ""),
    "pose_obj_same_faces.obj": (LOADS, None, ""),
    "pose_obj_bom_named_txt.txt": (LOADS, None, ""),
    # --- poses: refused ------------------------------------------------------------------------
    "pose_empty.txt": (EmptyFileError, None, "file is empty"),
    "pose_only_comments.txt": (EmptyFileError, None, "no positions: expected lines 'x y'"),
    "pose_binary.txt": (BinaryFileError, 1, "byte 0x00 (NUL): the file is binary"),
    "pose_one_too_few.txt": (VertexCountError, 4, "pose has 4 vertices but the mesh mesh_good.obj has 5: "
                             "expected one 'x y' line per mesh vertex"),
    "pose_one_too_many.txt": (VertexCountError, 7, "pose has 6 vertices but the mesh mesh_good.obj has 5: "
                              "expected one 'x y' line per mesh vertex; vertex 6 on this line is one too many"),
    "pose_other_mesh.txt": (VertexCountError, 6, "12 vertices but the mesh mesh_good.obj has 5: expected one "
                            "'x y' line per mesh vertex; vertex 6 on this line is the first of 7 extra"),
    "pose_obj_too_few.obj": (VertexCountError, 4, "pose has 4 vertices but the mesh mesh_good.obj has 5"),
    "pose_letters.txt": (ParseError, 3, "expected a number for the y coordinate, found 'one'"),
    "pose_one_value.txt": (ParseError, 3, "expected 2 numbers 'x y' (or 3, 'x y z'), found 1 value: '1'"),
    "pose_four_values.txt": (ParseError, 3, "expected 2 numbers 'x y' (or 3, 'x y z'), found 4 values"),
    "pose_truncated.txt": (ParseError, 5, "expected 2 numbers 'x y' (or 3, 'x y z'), found 1 value: '0.'"),
    "pose_nan.txt": (ParseError, 4, "expected finite numbers 'x y' of magnitude at most 1e+150, found 'nan 1' "
                     "(a non-finite coordinate)"),
    "pose_inf.txt": (ParseError, 5, "found '0.5 1e999' (a non-finite coordinate)"),
    "pose_huge_coordinate.txt": (ParseError, 4, "found '-3e160 1' (a coordinate beyond +-1e+150)"),
    "pose_obj_other_faces.obj": (FaceMismatchError, 9, "triangle 4 is 1 4 5 here but 4 1 5 in the mesh"),
    "pose_obj_fewer_faces.obj": (FaceMismatchError, 7, "(2 vs 4 triangles; the pose ends after triangle 2); "
                                 "expected the same faces"),
    "pose_obj_bad_index.obj": (FaceIndexError, 6, "refers to vertex 6, but the file has 5 vertices"),
}

SQUARE_V = [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]
SQUARE_F = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
POSE = [[0, 0], [1.1, 0.1], [1.0, 1.2], [-0.1, 1.0], [0.5, 0.6]]

#: what the odd-but-valid files must give: (vertices, faces) or pose positions
CONTENT = {
    **{name: (SQUARE_V, SQUARE_F) for name in (
        "mesh_good.obj", "mesh_bom.obj", "mesh_crlf.obj", "mesh_cr_only.obj", "mesh_tabs.obj",
        "mesh_no_final_newline.obj", "mesh_indented_comments.obj", "mesh_other_keywords.obj")},
    "mesh_mixed_polygons.obj": (
        [[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [0, 1], [1, 2], [0.5, 2.5]],
        [[0, 1, 4], [0, 4, 5], [1, 2, 3], [1, 3, 4], [5, 4, 6], [5, 6, 7]],
    ),
    "mesh_negative_indices.obj": ([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3]]),
    "mesh_slashes.obj": ([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3], [1, 2, 3]]),
    "mesh_xyzw_colors.obj": ([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3]]),
    **{name: POSE for name in ("pose_good.txt", "pose_bom_crlf.txt", "pose_no_final_newline.txt")},
    **{name: SQUARE_V for name in ("pose_xyz.txt", "pose_comments_blank_lines.txt", "pose_tabs.txt")},
    "pose_inverted.txt": [[0, 0], [1, 0], [1, 1], [0, 1], [1.5, 1.5]],
    **{name: SQUARE_V[:4] + [[0.5, 0.6]] for name in (
        "pose_obj_vertices_only.obj", "pose_obj_same_faces.obj", "pose_obj_bom_named_txt.txt")},
}


@pytest.fixture(scope="module")
def square():
    """mesh_good.obj, read by its relative name (as the messages then name it)."""
    old = os.getcwd()
    os.chdir(CORPUS)
    try:
        return core.read_mesh("mesh_good.obj")
    finally:
        os.chdir(old)


def read(name, mesh):
    """Read a corpus file by its name relative to the corpus (run in CORPUS)."""
    path = name
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        if name.startswith("mesh_"):
            return core.read_mesh(path)
        return core.read_pose(path, mesh)


def test_corpus_and_table_agree():
    files = {p.name for p in CORPUS.iterdir() if p.name != "README.md"}
    assert files == set(EXPECTED), (files ^ set(EXPECTED))
    broken = [name for name, (result, _, _) in EXPECTED.items() if result != LOADS]
    assert len(broken) >= 30
    assert set(CONTENT) == {name for name, (result, _, _) in EXPECTED.items() if result == LOADS}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_corpus_file(name, square, monkeypatch):
    monkeypatch.chdir(CORPUS)
    result, line, words = EXPECTED[name]
    path = name
    if result == LOADS:
        out = read(name, square)
        if name.startswith("mesh_"):
            V, F = CONTENT[name]
            assert np.array_equal(out.vertices, V) and np.array_equal(out.faces, F)
        else:
            assert np.allclose(out, CONTENT[name], rtol=0, atol=1e-15)
        return
    with pytest.raises(core.ShapeInterpError) as info:
        read(name, square)
    err = info.value
    assert type(err) is result, f"{type(err).__name__}: {err}"
    assert err.path == path
    assert err.line == line
    assert str(err).startswith(f"{path}:{line}: " if line is not None else f"{path}: ")
    assert words in str(err), str(err)
    assert "expected" in err.reason, err.reason
    assert path not in err.reason  # the file is named once, at the start


@pytest.mark.parametrize("name", sorted(n for n in EXPECTED if n.startswith("mesh_")))
def test_exact_parser_agrees_with_the_fast_one(name, monkeypatch):
    """The line-by-line fallback gives the same mesh or the same error."""
    data = (CORPUS / name).read_bytes()

    def outcome():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", core.InputWarning)
                mesh = core.parse_obj(data, name)
            return mesh.vertices.tolist(), mesh.faces.tolist(), mesh.face_lines.tolist()
        except core.ShapeInterpError as exc:
            return type(exc), exc.line, str(exc)

    fast = outcome()
    monkeypatch.setattr(core.obj, "_parse_fast", lambda buf: None)
    assert outcome() == fast


# --- limits --------------------------------------------------------------------------------

def _forbid(monkeypatch, module, name):
    def fail(*args, **kwargs):
        raise AssertionError(f"{module.__name__}.{name} was called before the limit was checked")
    monkeypatch.setattr(module, name, fail, raising=False)


def test_file_size_limit_is_checked_before_reading(tmp_path, monkeypatch, square):
    big = tmp_path / "big.obj"
    big.write_bytes((CORPUS / "mesh_good.obj").read_bytes() * 20)
    monkeypatch.setattr(core.textio, "MAX_FILE_BYTES", 1000)
    _forbid(monkeypatch, core.textio, "open")  # the module's open(): the file is never opened
    with pytest.raises(LimitError) as info:
        core.read_mesh(big)
    assert str(info.value).startswith(f"{big}: file is ")
    assert "larger than the limit of 1000 bytes; refused without reading it" in str(info.value)
    with pytest.raises(LimitError, match="larger than the limit"):
        core.read_pose(big, square)


def test_file_size_limit_holds_for_files_without_a_size():
    if not os.path.exists("/dev/zero"):
        pytest.skip("no /dev/zero")
    # /dev/zero reports size 0 and never ends: read one byte past the limit, then refuse
    old = core.textio.MAX_FILE_BYTES
    try:
        core.textio.MAX_FILE_BYTES = 4096
        with pytest.raises(LimitError, match=r"^/dev/zero: file is larger than the limit of 4 KiB"):
            core.read_mesh("/dev/zero")
    finally:
        core.textio.MAX_FILE_BYTES = old


def _obj(n_vertices, n_faces, indent=""):
    v = "".join(f"{indent}v {i} {i * i % 7}\n" for i in range(n_vertices))
    f = "".join(f"{indent}f 1 2 3\n" for _ in range(n_faces))
    return (v + f).encode()


def test_vertex_limit_is_checked_before_converting_numbers(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 10)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)  # 7 unused vertices
        assert core.parse_obj(_obj(10, 1), "ok.obj").n_vertices == 10
    _forbid(monkeypatch, core.obj, "_load_block")
    _forbid(monkeypatch, core.obj, "_parse_slow")
    with pytest.raises(LimitError) as info:
        core.parse_obj(_obj(11, 1), "m.obj")
    assert str(info.value) == (
        "m.obj: 11 'v' lines, more than the limit of 10 vertices; refused before reading the numbers")


def test_face_limit_is_checked_before_converting_numbers(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_FACES", 5)
    _forbid(monkeypatch, core.obj, "_load_block")
    with pytest.raises(LimitError, match=r"^m.obj: 6 'f' lines, more than the limit of 5 triangles"):
        core.parse_obj(_obj(3, 6), "m.obj")


def test_limits_after_splitting_polygons_and_in_the_exact_parser(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_FACES", 5)
    hexagons = b"v 0 0\nv 1 0\nv 2 1\nv 1 2\nv 0 2\nv -1 1\nf 1 2 3 4 5 6\nf 1 2 3 4 5 6\n"
    with pytest.raises(LimitError, match="^m.obj: 8 triangles, more than the limit of 5"):
        core.parse_obj(hexagons, "m.obj")
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 10)
    # indented lines are left to the line-by-line parser, which stops at the first vertex too many
    with pytest.raises(LimitError) as info:
        core.parse_obj(_obj(50, 1, indent=" "), "m.obj")
    assert info.value.line == 11
    assert str(info.value).startswith("m.obj:11: more than the limit of 10 vertices")


def test_pose_limit_is_checked_before_any_per_line_work(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 10)
    lines = "".join(f"{i} {i}.5\n" for i in range(11))
    assert len(core.parse_keyframe(lines.split("\n", 1)[1], "ok.txt")[0]) == 10
    _forbid(monkeypatch, core.pose, "_data_lines")
    _forbid(monkeypatch, core.pose, "_load_fast")
    with pytest.raises(LimitError, match=r"^k.txt: at least 11 positions, more than the limit of 10"):
        core.parse_keyframe(lines, "k.txt")


def test_pose_limit_with_indented_lines(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 10)
    _forbid(monkeypatch, core.pose, "_load_fast")
    lines = "# comment\n" + "".join(f"  {i} {i}\n" for i in range(11))
    with pytest.raises(LimitError, match=r"^k.txt: 11 positions, more than the limit of 10"):
        core.parse_keyframe(lines, "k.txt")


def test_limits_are_documented():
    doc = core.textio.__doc__
    for name in ("MAX_FILE_BYTES", "MAX_VERTICES", "MAX_FACES"):
        assert name in doc
    readme = (CORPUS / "README.md").read_text(encoding="utf-8")
    assert "## Accepted input, refused input and limits" in readme
    for name in ("MAX_FILE_BYTES", "MAX_VERTICES", "MAX_FACES"):
        assert name in readme


def test_unreadable_paths_are_input_errors(tmp_path):
    for path in (tmp_path / "missing.obj", tmp_path, str(tmp_path / "nul\0.obj")):
        with pytest.raises(ParseError) as info:
            core.read_mesh(path)
        assert "expected a file" in str(info.value) or "cannot read file" in str(info.value)

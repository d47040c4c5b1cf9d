"""Texture coordinates in OBJ files (``vt``, ``f v/vt``) and the image named by ``mtllib``/``usemtl``.

Every reading test runs the fast whole-file parser and the exact
line-by-line one (``both``) and checks that they agree.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import Mesh, format_obj, parse_obj, read_mesh, write_mesh, write_obj
from shapeinterp.core import obj as objmod
from shapeinterp.core.mtl import MATERIAL, format_mtl, mtl_path_for

SQUARE = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
#: vt lines in another order than the vertices: vertex i has texture coordinate UV_OF[i]
VT = "vt 0.5 0.75\nvt 0.25 0.0\nvt 1.0 1.0\nvt 0.0 0.125\n"
UV_OF = np.array([[0.25, 0.0], [0.0, 0.125], [1.0, 1.0], [0.5, 0.75]])  # vertex 1..4 use vt 2, 4, 3, 1


def parse(text, path="t.obj"):
    """(mesh, warning messages) of the fast parser and of the exact one; both must agree."""
    results = []
    for fast in (True, False):
        original = objmod._parse_fast
        if not fast:
            objmod._parse_fast = lambda buf: None
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                mesh = parse_obj(text, path)
        finally:
            objmod._parse_fast = original
        results.append((mesh, [str(w.message) for w in caught if issubclass(w.category, core.InputWarning)]))
    (fast, fast_notes), (slow, slow_notes) = results
    assert np.array_equal(fast.vertices, slow.vertices) and np.array_equal(fast.faces, slow.faces)
    if fast.uv is None or slow.uv is None:
        assert fast.uv is None and slow.uv is None
    else:
        assert fast.uv.tobytes() == slow.uv.tobytes()
    assert fast_notes == slow_notes and fast.warnings == slow.warnings and fast.image == slow.image
    return fast, fast_notes


@pytest.mark.parametrize("faces", [
    "f 1/2 2/4 3/3\nf 1/2 3/3 4/1\n",
    "f 1/2/1 2/4/1 3/3/1\nf 1/2/1 3/3/1 4/1/1\n",
    "f 1/2 2/4 3/3 4/1\n",  # a quad: fan-triangulated, texture indices with it
    "f 1/-3 2/-1 3/-2\nf 1/-3 3/-2 4/-4\n",  # relative texture indices (the exact parser)
    "f 1/2 2/4 3/3 # a/b 1/1\nf\t1/2   3/3 4/1\n",  # a comment with slashes, tabs and runs of blanks
])
def test_texture_index_may_differ_from_the_position_index(faces):
    mesh, notes = parse(SQUARE + VT + faces)
    assert mesh.uv is not None and mesh.uv.dtype == np.float64 and mesh.uv.shape == (4, 2)
    assert np.array_equal(mesh.uv, UV_OF)
    assert mesh.image is None
    assert not [n for n in notes if "texture" in n]


def test_vt_lines_after_the_faces_and_vt_with_w():
    mesh, _ = parse(SQUARE + "f 1/2 2/4 3/3\nf 1/2 3/3 4/1\n" + VT.replace("\n", " 0\n"))
    assert np.array_equal(mesh.uv, UV_OF)


def test_one_vertex_two_vt_with_the_same_value_is_not_a_seam():
    mesh, notes = parse(SQUARE + VT + "vt 0.25 0.0\nf 1/2 2/4 3/3\nf 1/5 3/3 4/1\n")
    assert np.array_equal(mesh.uv, UV_OF) and not notes


def test_a_seam_drops_the_texture_coordinates_with_a_warning_naming_both_lines():
    text = SQUARE + VT + "f 1/2 2/4 3/3\nf 1/1 3/3 4/1\n"  # vertex 1: vt 2 on line 9, vt 1 on line 10
    mesh, notes = parse(text, "seam.obj")
    assert mesh.uv is None
    assert mesh.faces.tolist() == [[0, 1, 2], [0, 2, 3]]  # the geometry is read as always
    (note,) = notes
    assert note.startswith("seam.obj:10: vertex 1 has texture coordinate 1 (0.5, 0.75) here but 2 (0.25, 0) "
                           "at line 9 (a texture seam)")
    assert "texture coordinates are dropped" in note and note in mesh.warnings


@pytest.mark.parametrize("faces, where, what", [
    ("f 1/2 2/4 3/3\nf 1 3/3 4/1\n", "t.obj:10:", "corner 1 has no texture index"),
    ("f 1/2 2/4 3/3\nf 1//1 3/3 4/1\n", "t.obj:10:", "corner 1 has no texture index"),
    ("f 1/2 2/9 3/3\nf 1/2 3/3 4/1\n", "t.obj:9:", "corner 2 refers to texture coordinate 9, but 4 'vt' lines"),
    ("f 1/2 2/0 3/3\nf 1/2 3/3 4/1\n", "t.obj:9:", "corner 2 has texture index 0"),
    ("f 1/2 2/-7 3/3\nf 1/2 3/3 4/1\n", "t.obj:9:", "corner 2 refers to texture coordinate -7, but only 4"),
    ("f 1/2 2/x 3/3\nf 1/2 3/3 4/1\n", "t.obj:9:", "expected an integer texture index for corner 2"),
])
def test_bad_texture_indices_drop_the_texture_coordinates(faces, where, what):
    mesh, notes = parse(SQUARE + VT + faces)
    assert mesh.uv is None and mesh.n_faces == 2
    (note,) = notes
    assert note.startswith(f"{where} {what}"), note
    assert note.endswith("the texture coordinates are dropped (the mesh is read without them)")


@pytest.mark.parametrize("vt, what", [
    ("vt 0 zero\n", "t.obj:5: expected a number in 'vt u v', found 'zero'"),
    ("vt\n", "t.obj:5: 'vt' without coordinates"),
    ("vt nan 0\n", "t.obj:5: texture coordinate 1 is (nan, 0), expected finite numbers"),
])
def test_bad_vt_lines_drop_the_texture_coordinates(vt, what):
    text = SQUARE + vt + "vt 1 0\nvt 1 1\nf 1/1 2/2 3/3\n"
    mesh, notes = parse(text)
    assert mesh.uv is None and mesh.n_faces == 1
    assert notes[-1].startswith(what), notes


def test_vt_u_alone_has_v_zero():
    mesh, _ = parse(SQUARE + "vt 0.5\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\n")
    assert mesh.uv[:3].tolist() == [[0.5, 0.0], [1.0, 0.0], [1.0, 1.0]]


def test_texture_indices_without_vt_lines_and_vt_lines_no_face_uses_are_ignored_silently():
    for text in (SQUARE + "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n", SQUARE + VT + "f 1 2 3\nf 1 3 4\n"):
        mesh, notes = parse(text)
        assert mesh.uv is None and not notes


def test_unused_vertices_get_zero_texture_coordinates():
    mesh, _ = parse(SQUARE + "v 5 5 0\n" + VT + "f 1/2 2/4 3/3\nf 1/2 3/3 4/1\n")
    assert mesh.uv.shape == (5, 2) and mesh.uv[4].tolist() == [0.0, 0.0]
    assert np.array_equal(mesh.uv[:4], UV_OF)


def test_format_and_read_round_trip_bit_for_bit():
    rng = np.random.default_rng(3)
    V = rng.normal(size=(30, 2))
    F = np.array([[0, i, i + 1] for i in range(1, 29)])
    uv = rng.random((30, 2)) * np.array([1, 1e-7])  # values that need all their digits
    text = format_obj(V, F, "round trip", uv=uv)
    assert "vt " in text and "f 1/1 2/2 3/3" in text
    mesh, notes = parse(text)
    assert mesh.uv.tobytes() == uv.tobytes() and mesh.vertices.tobytes() == V.tobytes()
    # fixed decimals round the texture coordinates too
    assert parse(format_obj(V, F, uv=uv, precision=3))[0].uv.tolist() == np.round(uv, 3).tolist()


def test_fast_and_exact_parsers_agree_on_shuffled_texture_indices():
    rng = np.random.default_rng(11)
    for trial in range(20):
        n = int(rng.integers(3, 40))
        V = rng.normal(size=(n, 2))
        F = np.array([[0, i, i + 1] for i in range(1, n - 1)])
        uv = rng.random((n, 2))
        order = rng.permutation(n)  # vt line j holds vertex order[j]'s coordinate
        lines = [f"v {x!r} {y!r}" for x, y in V.tolist()] + [f"vt {u!r} {v!r}" for u, v in uv[order].tolist()]
        slot = np.argsort(order) + 1
        normal = "/1" if trial % 2 else ""
        lines += [f"f {a + 1}/{slot[a]}{normal} {b + 1}/{slot[b]}{normal} {c + 1}/{slot[c]}{normal}"
                  for a, b, c in F]
        mesh, _ = parse("\n".join(lines) + "\n")
        assert mesh.uv.tobytes() == uv.tobytes()


def test_the_fast_parser_handles_texture_coordinates_itself():
    """A plain textured file is not left to the exact parser (that would lose the fast path's speed)."""
    buf = core.textio.to_text(SQUARE + VT + "f 1/2/1 2/4/1 3/3/1\nf 1/2/1 3/3/1 4/1/1\n", "t.obj")
    fast = objmod._parse_fast(buf)
    assert fast is not None and fast[6] is not None
    uvt, lines, tex, before, note = fast[6]
    assert tex.tolist() == [2, 4, 3, 2, 3, 1] and lines.tolist() == [5, 6, 7, 8] and note is None
    assert objmod._parse_fast(core.textio.to_text(SQUARE + "f 1 2 3\n", "t.obj"))[6] is None


# --- the image: mtllib / usemtl / map_Kd ---------------------------------------------------

def quad_with_uv():
    V = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])
    return V, np.array([[0, 1, 2], [0, 2, 3]]), V / [2.0, 1.0]


def test_write_obj_with_an_image_writes_the_mtl_beside_and_read_mesh_finds_the_image(tmp_path):
    (tmp_path / "art").mkdir()
    image = tmp_path / "art" / "drawing.png"
    image.write_bytes(b"not read by the mesh reader")
    V, F, uv = quad_with_uv()
    out = tmp_path / "out" / "quad.obj"
    out.parent.mkdir()
    write_obj(out, V, F, "textured", uv=uv, image=image)
    mtl = mtl_path_for(out)
    assert mtl == tmp_path / "out" / "quad.mtl"
    assert "map_Kd ../art/drawing.png" in mtl.read_text()
    text = out.read_text()
    assert "mtllib quad.mtl\n" in text and f"usemtl {MATERIAL}\n" in text
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a complete textured mesh reads without a warning
        mesh = read_mesh(out)
    assert mesh.image is not None and (tmp_path / "out" / mesh.image).resolve() == image.resolve()
    assert np.array_equal(mesh.uv, uv)


def test_write_mesh_is_the_pair_of_read_mesh(tmp_path):
    image = tmp_path / "drawing.png"
    image.write_bytes(b"not read by the mesh reader")
    V, F, uv = quad_with_uv()
    V = V + np.array([1 / 3, -2 / 7])  # digits that a rounded writer would lose
    write_obj(tmp_path / "a.obj", V, F, uv=uv, image=image)
    first = read_mesh(tmp_path / "a.obj")
    (tmp_path / "copy").mkdir()
    write_mesh(tmp_path / "copy" / "b.obj", first, "a copy")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        second = read_mesh(tmp_path / "copy" / "b.obj")
    assert np.array_equal(second.vertices, V) and np.array_equal(second.faces, F)
    assert np.array_equal(second.uv, uv) and Path(second.image).resolve() == image.resolve()
    assert (tmp_path / "copy" / "b.obj").read_text().startswith("# a copy\n")
    plain = Mesh.from_arrays(V, F)
    write_mesh(tmp_path / "plain.obj", plain)
    assert read_mesh(tmp_path / "plain.obj").uv is None and not (tmp_path / "plain.mtl").exists()
    with pytest.raises(core.ArrayError, match="mesh must be a Mesh"):
        write_mesh(tmp_path / "never.obj", (V, F))
    assert not (tmp_path / "never.obj").exists()


def test_both_parsers_find_the_material_lines(tmp_path):
    (tmp_path / "a.png").write_bytes(b"")
    (tmp_path / "m.mtl").write_text(f"newmtl {MATERIAL}\nmap_Kd a.png\n")
    V, F, uv = quad_with_uv()
    body = format_obj(V, F, uv=uv)
    for head in ("mtllib m.mtl\nusemtl image\n", "mtllib   m.mtl  # the library\nusemtl\timage\n"):
        mesh, notes = parse(head + body, str(tmp_path / "q.obj"))
        assert mesh.image == str(tmp_path / "a.png") and not notes
    mesh, notes = parse("usemtl image\n" + body, str(tmp_path / "q.obj"))
    assert mesh.image is None and notes == [f"{tmp_path / 'q.obj'}:1: material 'image' is used but no 'mtllib' "
                                            f"names its file: no image"]


def test_image_needs_uv():
    V, F, _ = quad_with_uv()
    with pytest.raises(core.ArrayError, match="give uv too"):
        write_obj("never.obj", V, F, image="a.png")


def test_map_kd_with_options_and_a_second_material(tmp_path):
    (tmp_path / "skin.png").write_bytes(b"")
    (tmp_path / "m.mtl").write_text("newmtl plain\nKd 1 0 0\nnewmtl skin\nmap_Kd -s 1 1 1 skin.png\n")
    V, F, uv = quad_with_uv()
    body = format_obj(V, F, uv=uv).replace("f 1/1 2/2 3/3\n", "usemtl skin\nf 1/1 2/2 3/3\nusemtl plain\n")
    (tmp_path / "q.obj").write_text("mtllib m.mtl\n" + body)
    with pytest.warns(core.InputWarning, match="the faces use 2 materials; all are drawn with the image of the "
                      "first, 'skin'"):
        mesh = read_mesh(tmp_path / "q.obj")
    assert mesh.image == str(tmp_path / "skin.png")


@pytest.mark.parametrize("mtl, usemtl, match", [
    (None, "image", r"q.obj:1: material library 'm.mtl' not found in "),
    ("newmtl image\nKd 1 1 1\n", "image", r"q.obj:2: material 'image' has no 'map_Kd' image: no image"),
    ("newmtl other\nmap_Kd a.png\n", "image", r"q.obj:2: material 'image' is not defined: no image"),
    ("newmtl image\nmap_Kd gone.png\n", "image", r"q.obj:2: image .*gone.png of material 'image' not found"),
    ("newmtl image\nmap_Kd a.png\n\0", "image", r"q.obj:1: material library unreadable \(.*m.mtl:3: byte 0x00"),
])
def test_a_missing_material_or_image_is_a_warning_for_a_textured_mesh(tmp_path, mtl, usemtl, match):
    if mtl is not None:
        (tmp_path / "m.mtl").write_text(mtl)
    V, F, uv = quad_with_uv()
    (tmp_path / "q.obj").write_text(f"mtllib m.mtl\nusemtl {usemtl}\n" + format_obj(V, F, uv=uv))
    with pytest.warns(core.InputWarning, match=match):
        mesh = read_mesh(tmp_path / "q.obj")
    assert mesh.image is None and mesh.uv is not None and mesh.n_faces == 2


def test_a_missing_material_of_a_mesh_without_texture_coordinates_is_not_mentioned(tmp_path):
    (tmp_path / "q.obj").write_text("mtllib gone.mtl\nusemtl skin\n" + SQUARE + "f 1 2 3\nf 1 3 4\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mesh = read_mesh(tmp_path / "q.obj")
    assert mesh.image is None and mesh.uv is None


def test_format_mtl_names_the_image_relative_to_the_mtl(tmp_path):
    text = format_mtl(tmp_path / "a" / "b.png", tmp_path / "c" / "m.mtl")
    assert f"newmtl {MATERIAL}\n" in text and "map_Kd ../a/b.png\n" in text


# --- the Mesh object -----------------------------------------------------------------------

def test_mesh_from_arrays_keeps_uv_and_image_and_checks_uv():
    V, F, uv = quad_with_uv()
    mesh = Mesh.from_arrays(V, F, uv=uv, image="x.png")
    assert mesh.uv.tolist() == uv.tolist() and mesh.image == "x.png"
    assert Mesh.from_arrays(V, F).uv is None  # the old call is unchanged
    with pytest.raises(core.ArrayError, match=r"uv must have shape \(4, 2\)"):
        Mesh.from_arrays(V, F, uv=uv[:3])


def test_obj_frames_with_uv_write_the_same_texture_coordinates_each_frame():
    V, F, uv = quad_with_uv()
    frames = objmod.ObjFrames(F, 4, uv=uv)
    for X in (V, V * 2):
        mesh, _ = parse(frames.format(X))
        assert np.array_equal(mesh.vertices, X) and np.array_equal(mesh.uv, uv)
    with pytest.raises(core.ArrayError, match="mtllib must be a file name"):
        objmod.ObjFrames(F, 4, uv=uv, mtllib="a\nb")


def test_fast_and_exact_parsers_agree_on_mutated_textured_files():
    """Random small edits of a textured file: where either parser reads a mesh, both read the same mesh,
    texture coordinates and notes."""
    import random

    from tests.test_fuzz import mutate, random_ops

    rng = np.random.default_rng(5)
    V = np.array([[x, y] for y in range(4) for x in range(4)], dtype=float)
    F = np.array([[a, a + 1, a + 5] for a in (0, 1, 2, 4, 5, 6, 8, 9, 10)]
                 + [[a, a + 5, a + 4] for a in (0, 1, 2, 4, 5, 6, 8, 9, 10)])
    text = format_obj(V, F, uv=rng.random((16, 2)).round(3))
    # a second vt with the value of vertex 1's, used by one more face: no seam
    first = text.split("vt ", 1)[1].split("\n", 1)[0]
    seed = (text + f"vt {first}\nf 1/17 2/2 6/6\n").encode()
    tokens = [b"/", b"//", b"vt ", b"-1", b"0", b"7", b" ", b"\n", b"#", b"1/1", b"2/-2/2", b"nan", b"f 1/1 2/2 6/6",
              b"/17", b"/3/"]
    rng = random.Random(14)
    kept = 0
    for trial in range(400):
        ops = random_ops(rng)[:2]
        ops = [(kind, where, rng.choice(tokens) if rng.random() < 0.7 else payload) for kind, where, payload in ops]
        data = mutate(seed, ops)
        outcomes = []
        for fast in (True, False):
            original = objmod._parse_fast
            if not fast:
                objmod._parse_fast = lambda buf: None
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    mesh = parse_obj(data, "m.obj")
                outcomes.append((mesh.vertices.tobytes(), mesh.faces.tobytes(),
                                 None if mesh.uv is None else mesh.uv.tobytes(), mesh.warnings))
            except core.ShapeInterpError as exc:
                outcomes.append((type(exc), str(exc)))
            finally:
                objmod._parse_fast = original
        if isinstance(outcomes[0][0], type) and isinstance(outcomes[1][0], type):
            continue  # both refuse the file (which problem is named first may differ: see test_fuzz)
        assert outcomes[0] == outcomes[1], (trial, data)
        kept += outcomes[0][2] is not None
    assert kept >= 50  # many of the edited files keep their texture coordinates (67 with this seed)


@pytest.mark.parametrize("faces, one_pass", [
    ("f 1/2 2/4 3/3\nf 1/2 3/3 4/1\n", True),
    ("f 1/2/1 2/4/1 3/3/1\nf 1/2/1 3/3/1 4/1/1\n", True),
    ("f 1/2 2/4/1 3/3\nf 1/2 3/3 4/1\n", False),  # corners with 1 and 2 slashes
    ("f 1 2/4/1 3/3\nf 1/2 3/3 4/1\n", False),  # 3 slashes for 3 corners, but not one each
    ("f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n", False),
    ("f 1/2 2/4 3/3 # c/d\nf 1/2 3/3 4/1\n", False),
])
def test_one_pass_over_textured_faces_only_for_a_regular_layout(faces, one_pass):
    buf = core.textio.to_text(SQUARE + VT + faces, "t.obj")
    arr, starts, ends, first, second = objmod._line_table(buf)
    is_f = (first == ord("f")) & ((second == 32) | (second == 9))
    both = objmod._faces_with_texture(arr, starts, ends, is_f)
    assert (both is not None) == one_pass
    if one_pass:
        assert both[0].tolist() == [[1, 2, 3], [1, 3, 4]] and both[1].tolist() == [[2, 4, 3], [2, 3, 1]]
    parse(SQUARE + VT + faces)  # and whichever way is taken, both parsers agree

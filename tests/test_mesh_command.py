"""``shapeinterp mesh``: the command line of meshing a drawing (its files, its one-line errors)."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from PIL import Image, ImageDraw

from shapeinterp.core import read_mesh
from shapeinterp.core.triangulate import COUNT_TOLERANCE
from tests.support.drawings import CLEAR, H, W, disc_with_hole, min_angles, opaque, save, star, uncovered_pixels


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
    (["--background", "#12345"], 2, ["argument --background: expected auto or a colour #rrggbb, got '#12345'"]),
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

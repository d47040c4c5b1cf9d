"""The malformed-input corpus in ``tests/corpus`` and the size limits.

Each corpus file is listed in :data:`tests.support.corpus.EXPECTED` with
what reading it must give (see that module); ``mesh_*`` files are read with
:func:`core.read_mesh`, ``pose_*`` files with :func:`core.read_pose` against
``mesh_good.obj`` (a unit square of 5 vertices and 4 triangles).
"""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest

from shapeinterp import core
import shapeinterp.core.obj  # noqa: F401  (loads core.obj)
import shapeinterp.core.pose  # noqa: F401  (loads core.pose)
import shapeinterp.core.textio  # noqa: F401  (loads core.textio)
from shapeinterp.core import LimitError, ParseError
from shapeinterp.app import cli
from shapeinterp.core.errors import display_path
from tests.support.corpus import CONTENT, CORPUS, EXPECTED, LIMITED, LIMITS_DIR, LOADS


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
    files = {p.name for p in CORPUS.iterdir() if p.name != "README.md" and p not in (LIMITS_DIR, CORPUS / "scenes")}
    assert files == set(EXPECTED), (files ^ set(EXPECTED))
    limited = {p.name for p in LIMITS_DIR.iterdir()}
    assert limited == set(LIMITED), (limited ^ set(LIMITED))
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


# --- files refused under small limits (tests/corpus/limits) ------------------------------

def _set_limits(monkeypatch, limits):
    for name, value in limits.items():
        assert hasattr(core.textio, name), name
        monkeypatch.setattr(core.textio, name, value)


@pytest.mark.parametrize("name", sorted(LIMITED))
def test_limited_corpus_file(name, square, monkeypatch):
    monkeypatch.chdir(LIMITS_DIR)
    limits, result, line, reason = LIMITED[name]
    try:
        read(name, square)  # under the real limits: loads, or another error
    except LimitError as exc:
        raise AssertionError(f"refused under the real limits: {exc}") from None
    except core.InputError:
        pass
    _set_limits(monkeypatch, limits)
    with pytest.raises(core.ShapeInterpError) as info:
        read(name, square)
    err = info.value
    assert type(err) is result, f"{type(err).__name__}: {err}"
    assert (err.path, err.line, err.reason) == (name, line, reason)
    assert str(err) == f"{name}:{line}: {reason}" if line is not None else f"{name}: {reason}"


@pytest.mark.parametrize("name", sorted(LIMITED))
def test_limited_corpus_file_on_the_command_line(name, capsys, monkeypatch):
    limits, _, line, reason = LIMITED[name]
    _set_limits(monkeypatch, limits)
    path = LIMITS_DIR / name
    mesh, pose = (path, CORPUS / "pose_good.txt") if name.startswith("mesh_") else (CORPUS / "mesh_good.obj", path)
    assert cli.main(["info", str(mesh), str(pose)]) == 2
    out, err = capsys.readouterr()
    where = f"{path}:{line}:" if line is not None else f"{path}:"
    assert err.strip() == f"shapeinterp: error: {where} {reason}" and out == ""


# --- files with a newline or a byte that is not UTF-8 in their name --------------------------

ODD_NAMES = [b"two\nlines", b"bad\xffbyte"]


def _odd_copy(tmp_path, odd, source):
    """A copy of ``source`` named ``odd`` + its name, as a str path (surrogates for non-UTF-8 bytes)."""
    path = os.path.join(os.fsencode(tmp_path), odd + os.fsencode(source.name))
    with open(path, "wb") as fh:
        fh.write(source.read_bytes())
    return os.fsdecode(path)


def _assert_names_it_on_one_line(message, path, line):
    assert len(message.splitlines()) == 1 and message.isprintable(), message
    where = display_path(path) if line is None else f"{display_path(path)}:{line}"
    assert message.startswith(where + ": "), message
    message.encode("utf-8")  # printable to any UTF-8 stream


@pytest.mark.parametrize("odd", ODD_NAMES)
@pytest.mark.parametrize("name", sorted(n for n, e in EXPECTED.items() if e[0] != LOADS))
def test_refused_corpus_file_with_an_odd_name(name, odd, tmp_path, square):
    result, line, words = EXPECTED[name]
    path = _odd_copy(tmp_path, odd, CORPUS / name)
    with pytest.raises(core.ShapeInterpError) as info:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", core.InputWarning)
            core.read_mesh(path) if name.startswith("mesh_") else core.read_pose(path, square)
    assert type(info.value) is result and info.value.path == path and info.value.line == line
    assert words in str(info.value)
    _assert_names_it_on_one_line(str(info.value), path, line)


@pytest.mark.parametrize("odd", ODD_NAMES)
@pytest.mark.parametrize("name", sorted(LIMITED))
def test_limited_corpus_file_with_an_odd_name(name, odd, tmp_path, square, monkeypatch):
    limits, result, line, reason = LIMITED[name]
    _set_limits(monkeypatch, limits)
    path = _odd_copy(tmp_path, odd, LIMITS_DIR / name)
    with pytest.raises(result) as info:
        core.read_mesh(path) if name.startswith("mesh_") else core.read_pose(path, square)
    assert info.value.reason == reason
    _assert_names_it_on_one_line(str(info.value), path, line)


@pytest.mark.timeout(20)
@pytest.mark.parametrize("odd", ODD_NAMES)
def test_unreadable_and_special_files_with_an_odd_name(odd, tmp_path, monkeypatch):
    base = os.fsencode(tmp_path)
    missing = os.fsdecode(os.path.join(base, odd + b".obj"))
    folder = os.fsdecode(os.path.join(base, odd + b"-dir.obj"))
    os.mkdir(folder)
    fifo = os.fsdecode(os.path.join(base, odd + b"-fifo.obj"))
    os.mkfifo(fifo)
    big = _odd_copy(tmp_path, odd, CORPUS / "mesh_good.obj")
    cases = [(missing, "cannot read file"), (folder, "is a directory, not a regular file"),
             (fifo, "is a FIFO (named pipe), not a regular file"), (big, "larger than the limit of 100 bytes")]
    monkeypatch.setattr(core.textio, "MAX_FILE_BYTES", 100)
    for path, words in cases:
        with pytest.raises(core.InputError) as info:
            core.read_mesh(path)
        assert words in str(info.value)
        _assert_names_it_on_one_line(str(info.value), path, None)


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
    # the line-by-line parser stops at the first vertex too many
    lines = _obj(50, 1).split(b"\n")
    with pytest.raises(LimitError) as info:
        core.obj._parse_slow(lines, "m.obj")
    assert info.value.line == 11
    assert str(info.value).startswith("m.obj:11: more than the limit of 10 vertices")


def test_pose_limit_is_checked_before_any_per_line_work(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 10)
    lines = "".join(f"{i} {i}.5\n" for i in range(11))
    assert len(core.parse_keyframe(lines.split("\n", 1)[1], "ok.txt")[0]) == 10
    _forbid(monkeypatch, core.pose, "_data_lines")
    _forbid(monkeypatch, core.pose, "_load_fast")
    with pytest.raises(LimitError, match=r"^k.txt: 11 positions, more than the limit of 10; refused before reading the numbers$"):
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

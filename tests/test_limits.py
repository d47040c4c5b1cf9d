"""Limits are checked before their cost: over-long lines and indented lines.

Every limit is a module constant of :mod:`core.textio` read at call time,
so the tests patch small limits instead of writing gigabytes; one real
over-long line of a few MB checks that the refusal comes before the line
is split (the error names the line, and the peak of memory traced stays a
small multiple of the file's size).
"""

from __future__ import annotations

import tracemalloc
import warnings

import pytest

from shapeinterp import core
import shapeinterp.core.obj  # noqa: F401  (loads core.obj)
import shapeinterp.core.pose  # noqa: F401  (loads core.pose)
import shapeinterp.core.textio  # noqa: F401  (loads core.textio)
from shapeinterp.core import LimitError
from tests.support.corpus import CORPUS

pytestmark = pytest.mark.timeout(120)

SQUARE = "v 0 0\nv 1 0\nv 1 1\nv 0 1\nv 0.5 0.5\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n"


def _forbid(monkeypatch, module, *names):
    for name in names:
        def fail(*args, _name=name, **kwargs):
            raise AssertionError(f"{module.__name__}.{_name} was called before the limit was checked")
        monkeypatch.setattr(module, name, fail, raising=False)


def quiet(parse, *args):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        return parse(*args)


def test_line_limit_is_one_documented_constant():
    assert core.textio.MAX_LINE_BYTES == 1 << 20
    assert "MAX_LINE_BYTES" in core.textio.__all__ and "MAX_LINE_BYTES" in core.textio.__doc__
    readme = (CORPUS / "README.md").read_text(encoding="utf-8")
    assert "MAX_LINE_BYTES" in readme


# --- over-long lines: refused with their line, before any line is split -------------------

def _long_v(limit, extra):
    """A ``v`` line of ``limit + extra`` bytes (without its line end)."""
    line = b"v 1 1"
    return line + b" 0" * ((limit + extra - len(line)) // 2) + (b" " if (limit + extra - len(line)) % 2 else b"")


@pytest.mark.parametrize("end", [b"\n", b"\r\n", b"\r"])
def test_a_line_over_the_limit_is_refused_with_its_line(end, monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_LINE_BYTES", 1000)
    lines = SQUARE.encode().split(b"\n")
    at_limit = lines[:9] + [_long_v(1000, 0)] + lines[9:]
    assert len(at_limit[9]) == 1000
    assert quiet(core.parse_obj, end.join(at_limit), "m.obj").n_vertices == 6
    over = lines[:9] + [_long_v(1000, 1)] + lines[9:]
    _forbid(monkeypatch, core.obj, "_parse_fast", "_parse_slow", "_line_table")
    with pytest.raises(LimitError) as info:
        core.parse_obj(end.join(over), "m.obj")
    assert info.value.line == 10
    assert str(info.value) == ("m.obj:10: line is 1,001 bytes long, more than the limit of 1,000 bytes (MAX_LINE_BYTES); "
                               "expected one vertex, face or position per line; refused before reading its values")


@pytest.mark.parametrize("where", [0, 1, 5])
def test_pose_line_over_the_limit(where, monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_LINE_BYTES", 100)
    lines = ["0 0", "1 0", "1 1", "0 1", "# comment", "0.5 0.5"]
    lines[where] = "0 0" + " " * 98
    _forbid(monkeypatch, core.pose, "_data_lines", "_load_fast", "_load_slow")
    with pytest.raises(LimitError) as info:
        core.parse_keyframe("\n".join(lines) + "\n", "p.txt")
    assert info.value.line == where + 1
    assert str(info.value).startswith(f"p.txt:{where + 1}: line is 101 bytes long, more than the limit of 100 bytes")


def test_long_face_line_with_many_corners_is_refused_before_it_is_split(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_LINE_BYTES", 4096)
    face = b"f " + b" ".join(b"%d/%d/%d" % (i % 5 + 1, i, i) for i in range(1, 1000))
    _forbid(monkeypatch, core.obj, "_parse_fast", "_parse_slow")
    with pytest.raises(LimitError, match=r"^m\.obj:10: line is [0-9,]+ bytes long, more than the limit of 4,096 bytes"):
        core.parse_obj(SQUARE.encode() + face + b"\n", "m.obj")


@pytest.mark.parametrize("reader", ["mesh", "pose"])
def test_a_real_line_of_some_megabytes_is_refused_before_it_is_split(reader, tmp_path):
    """At the real limit: memory stays a small multiple of the file (splitting would take ~20 times it)."""
    long_line = b"v 1 1" + b" 0" * 2_000_000 if reader == "mesh" else b"0.5 0.5" + b" 0" * 2_000_000
    good = (CORPUS / ("mesh_good.obj" if reader == "mesh" else "pose_good.txt")).read_bytes()
    path = tmp_path / ("m.obj" if reader == "mesh" else "p.txt")
    path.write_bytes(good + long_line + b"\n" + good)
    mesh = quiet(core.parse_obj, SQUARE, "square.obj")
    tracemalloc.start()
    try:
        with pytest.raises(LimitError) as info:
            core.read_mesh(path) if reader == "mesh" else core.read_pose(path, mesh)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert info.value.line == good.count(b"\n") + 1
    length = len(long_line)
    assert f"line is {length:,} bytes long, more than the limit of 1,048,576 bytes (MAX_LINE_BYTES);" in str(info.value)
    size = path.stat().st_size
    assert peak < 4 * size, (peak, size)


# --- counting lines: indented lines count as others do -----------------------------------------

INDENTS = ["", " ", "\t", "  \t ", "\x0b", "\x0c "]


def _obj(n_vertices, n_faces, indent):
    v = "".join(f"{indent}v {i} {i * i % 7}\n" for i in range(n_vertices))
    f = "".join(f"{indent}f 1 2 3\n" for _ in range(n_faces))
    return ("# header\n\n" + v + f).encode()


@pytest.mark.parametrize("indent", INDENTS)
def test_indented_v_and_f_lines_are_counted_before_any_line_is_split(indent, monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 10)
    monkeypatch.setattr(core.textio, "MAX_FACES", 10)
    assert quiet(core.parse_obj, _obj(10, 10, indent), "ok.obj").n_vertices == 10
    _forbid(monkeypatch, core.obj, "_parse_fast", "_parse_slow")
    with pytest.raises(LimitError) as info:
        core.parse_obj(_obj(11, 1, indent), "m.obj")
    assert str(info.value) == "m.obj: 11 'v' lines, more than the limit of 10 vertices; refused before reading the numbers"
    with pytest.raises(LimitError) as info:
        core.parse_obj(_obj(3, 11, indent), "m.obj")
    assert str(info.value) == "m.obj: 11 'f' lines, more than the limit of 10 triangles; refused before reading the numbers"


@pytest.mark.parametrize("indent", INDENTS)
def test_indented_pose_lines_are_counted_before_any_line_is_split(indent, monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 10)
    noise = f"# comment\n\n{indent}\n{indent}# indented comment\n"
    ten = noise + "".join(f"{indent}{i} {i}.5\n" for i in range(10)) + noise
    assert len(core.parse_keyframe(ten, "ok.txt")[0]) == 10
    _forbid(monkeypatch, core.pose, "_data_lines", "_load_fast", "_load_slow")
    with pytest.raises(LimitError) as info:
        core.parse_keyframe(ten + f"{indent}10 10\n", "p.txt")
    assert str(info.value) == "p.txt: 11 positions, more than the limit of 10; refused before reading the numbers"


@pytest.mark.parametrize("reader", ["mesh", "pose"])
def test_counting_indented_lines_takes_memory_of_one_block(reader, monkeypatch):
    """Counted by blocks of CHUNK_BYTES: memory does not grow with the number of lines."""
    monkeypatch.setattr(core.textio, "MAX_VERTICES", 100_000)
    monkeypatch.setattr(core.textio, "CHUNK_BYTES", 1 << 16)
    data = (b" v 0 0\n" if reader == "mesh" else b"\t0 0\n") * 200_001
    parse = core.parse_obj if reader == "mesh" else core.parse_keyframe
    tracemalloc.start()
    try:
        with pytest.raises(LimitError, match="200001 .*more than the limit of 100000"):
            parse(data, "m")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2 * len(data), (peak, len(data))


def test_triangles_of_polygons_are_counted_before_their_arrays_are_made(monkeypatch):
    monkeypatch.setattr(core.textio, "MAX_FACES", 5)
    _forbid(monkeypatch, core.obj, "_resolve", "_triangulate")
    hexagons = b"v 0 0\nv 1 0\nv 2 1\nv 1 2\nv 0 2\nv -1 1\nf 1 2 3 4 5 6\nf 1 2 3 4 5 6\n"
    for parse in (core.parse_obj, lambda data, path: _slow(data, path, monkeypatch)):
        with pytest.raises(LimitError) as info:
            parse(hexagons, "m.obj")
        assert str(info.value) == "m.obj: 8 triangles, more than the limit of 5"


def _slow(data, path, monkeypatch):
    monkeypatch.setattr(core.obj, "_parse_fast", lambda buf: None)
    return core.parse_obj(data, path)


@pytest.mark.parametrize("chunk", [4, 16, 1 << 24])
def test_line_heads_are_the_first_byte_after_the_indentation(chunk, monkeypatch):
    import random

    monkeypatch.setattr(core.textio, "CHUNK_BYTES", chunk)
    rng = random.Random(chunk)
    for _ in range(200):
        lines = [rng.choice([b"", b" ", b"\t" * rng.randint(0, 20), b" \x0b\x0c"])
                 + rng.choice([b"", b"v 1", b"#", b"f\t2", b"x"]) for _ in range(rng.randint(1, 50))]
        buf = b"\n".join(lines) + b"\n"
        heads = [int(b) for head, _ in core.textio.line_heads(buf) for b in head]
        assert heads == [(line.lstrip(b" \t\x0b\x0c") + b"\n")[0] for line in lines], buf

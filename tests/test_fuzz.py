"""Fuzzing the readers: random bytes and mutated valid files.

Whatever the input, :func:`core.parse_obj` / :func:`core.read_mesh` and
:func:`core.parse_keyframe` / :func:`core.read_pose` either return or raise
a :class:`core.ShapeInterpError` subclass (never IndexError, a bare
ValueError from numpy, OverflowError, UnicodeError, ...), and every call
returns quickly. The fast numpy readers must also agree with the exact
line-by-line ones whenever they accept an input.

Hypothesis runs a bounded number of derandomized examples (see
``meshgen.PROFILE``); a seeded loop adds a few thousand mutations.
"""

from __future__ import annotations

import contextlib
import random
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from shapeinterp import core
import shapeinterp.core.obj  # noqa: F401  (loads core.obj)
import shapeinterp.core.pose  # noqa: F401  (loads core.pose)
import shapeinterp.core.textio  # noqa: F401  (loads core.textio)
from tests import meshgen as mg

pytestmark = [pytest.mark.timeout(120), pytest.mark.slow]  # hypothesis runs: many cases each

CORPUS = Path(__file__).resolve().parent / "corpus"
#: CPU seconds of one call (process time: other processes running beside the tests do not count);
#: one call on these small inputs takes milliseconds, more means runaway work (hangs: pytest-timeout)
CALL_SECONDS = 2.0


def _grid_obj():
    V, F = mg.grid_mesh(3, 2, jitter=0.2, rng=7)
    lines = ["# grid", "o grid"] + [f"v {x:.6g} {y:.6g} 0" for x, y in V]
    lines += ["vt 0 0", "vn 0 0 1"] + [f"f {a + 1}/1/1 {b + 1}/1/1 {c + 1}/1/1" for a, b, c in F]
    return ("\n".join(lines) + "\n").encode()


SEED_OBJ = [
    (CORPUS / name).read_bytes()
    for name in ("mesh_good.obj", "mesh_mixed_polygons.obj", "mesh_negative_indices.obj", "mesh_slashes.obj",
                 "mesh_indented_comments.obj", "mesh_crlf.obj", "mesh_xyzw_colors.obj")
] + [_grid_obj()]
SEED_POSE = [
    (CORPUS / name).read_bytes()
    for name in ("pose_good.txt", "pose_xyz.txt", "pose_comments_blank_lines.txt", "pose_bom_crlf.txt",
                 "pose_tabs.txt", "pose_obj_same_faces.obj")
]

#: bytes and tokens that tend to break parsers
TOKENS = [
    b" ", b"\t", b"\n", b"\r", b"\r\n", b"\x0b", b"\x0c", b"#", b"/", b"//", b"\\", b"-", b"+", b".", b"e",
    b"0", b"-0", b"1", b"-1", b"9", b"nan", b"inf", b"-inf", b"1e999", b"1e-999", b"1_0", b"0x1f", b"v", b"f",
    b"v ", b"f ", b"vt", b"99999999999999999999", b"-99999999999999999999", b"2147483648", b"9223372036854775808",
    b"\x00", b"\xff", b"\xef\xbb\xbf", b"\xc3\xa9", b"\xe2\x80\xa8", b"\xc2\xa0", b"\xd9\xa1",
]

# --- mutations --------------------------------------------------------------------------

OPS = ("flip", "set", "insert", "delete", "truncate", "duplicate_line", "delete_line", "swap_lines")


def mutate(data, ops):
    """Apply mutations ``(kind, where in [0, 1], payload)`` to data."""
    data = bytearray(data)
    for kind, where, payload in ops:
        i = min(int(where * len(data)), max(len(data) - 1, 0))
        if kind == "flip" and data:
            data[i] ^= 1 << (payload[0] % 8 if payload else 0)
        elif kind == "set" and data:
            data[i:i + 1] = payload[:1] or b"\0"
        elif kind == "insert":
            data[i:i] = payload
        elif kind == "delete":
            del data[i:i + 1 + (payload[0] % 8 if payload else 0)]
        elif kind == "truncate":
            del data[i:]
        else:
            lines = bytes(data).split(b"\n")
            j = min(int(where * len(lines)), len(lines) - 1)
            k = (j + 1 + (payload[0] if payload else 0)) % len(lines)
            if kind == "duplicate_line":
                lines.insert(j, lines[j])
            elif kind == "delete_line" and len(lines) > 1:
                del lines[j]
            elif kind == "swap_lines":
                lines[j], lines[k] = lines[k], lines[j]
            data = bytearray(b"\n".join(lines))
    return bytes(data)


payloads = st.one_of(st.sampled_from(TOKENS), st.binary(min_size=1, max_size=4))
ops_strategy = st.lists(
    st.tuples(st.sampled_from(OPS), st.floats(0, 1, allow_nan=False), payloads), min_size=1, max_size=6)


def random_ops(rng):
    out = []
    for _ in range(rng.randint(1, 6)):
        payload = rng.choice(TOKENS) if rng.random() < 0.6 else bytes(rng.randrange(256) for _ in range(rng.randint(1, 4)))
        out.append((rng.choice(OPS), rng.random(), payload))
    return out


# --- calling the readers -----------------------------------------------------------------

def timed(fn, *args):
    """Call fn; return its result or the ShapeInterpError it raised. Anything else fails."""
    start = time.process_time()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", core.InputWarning)
            result = fn(*args)
    except core.ShapeInterpError as exc:
        result = exc
        assert isinstance(exc.path, (str, type(None)))
        assert exc.line is None or (isinstance(exc.line, int) and exc.line >= 1)
        if isinstance(exc, core.InputError) and exc.path is not None:
            assert str(exc).startswith(f"{exc.path}:")
    elapsed = time.process_time() - start
    assert elapsed < CALL_SECONDS, f"{fn.__name__} took {elapsed:.2f} s of CPU on {args[0][:200]!r}"
    return result


@pytest.fixture(scope="module")
def square():
    return core.read_mesh(CORPUS / "mesh_good.obj")


@pytest.fixture(scope="module")
def fuzzdir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@contextlib.contextmanager
def small_limits(vertices, faces):
    """Temporarily lower core.textio's limits (hypothesis cannot use monkeypatch)."""
    old = core.textio.MAX_VERTICES, core.textio.MAX_FACES
    core.textio.MAX_VERTICES, core.textio.MAX_FACES = vertices, faces
    try:
        yield
    finally:
        core.textio.MAX_VERTICES, core.textio.MAX_FACES = old


def check_obj(data):
    """parse_obj raises only ShapeInterpError, and the fast parser agrees with the exact one."""
    result = timed(core.parse_obj, data, "fuzz.obj")
    check_mesh(result)
    check_obj_parsers_agree(data)
    return result


def check_mesh(result):
    """A Mesh that a reader returned is well formed."""
    if isinstance(result, core.Mesh):
        assert result.vertices.shape[1] == 2 and np.isfinite(result.vertices).all()
        assert result.faces.min() >= 0 and result.faces.max() < result.n_vertices
        assert len(result.face_lines) == result.n_faces


def assert_same_outcome(got, expected, data):
    """Two reader results are the same Mesh (bit for bit) or the same error (type and message)."""
    if isinstance(expected, core.Mesh):
        assert isinstance(got, core.Mesh), f"{got!r} instead of a mesh: {data!r}"
        assert got.vertices.tobytes() == expected.vertices.tobytes(), f"vertices differ: {data!r}"
        assert np.array_equal(got.faces, expected.faces), f"faces differ: {data!r}"
        assert np.array_equal(got.face_lines, expected.face_lines), f"face lines differ: {data!r}"
        assert (got.path, got.warnings) == (expected.path, expected.warnings), data
    else:
        assert (type(got), str(got)) == (type(expected), str(expected)), f"{got!r} instead of {expected!r}: {data!r}"


def check_obj_parsers_agree(data):
    try:
        buf = core.textio.to_text(data, "fuzz.obj")
    except core.ShapeInterpError:
        return
    try:
        core.obj._check_counts(buf, "fuzz.obj")
    except core.LimitError:
        return
    fast = core.obj._parse_fast(buf)
    if fast is None:
        return
    lines = buf[:-1].split(b"\n")
    try:
        slow = core.obj._parse_slow(lines, "fuzz.obj")
    except core.ShapeInterpError as exc:
        # the exact parser checks each vertex as it reads it; the fast one checks them all after
        try:
            core.obj._check_finite(fast[0], fast[1], "fuzz.obj")
        except core.ParseError as later:
            assert str(later) == str(exc), f"fast and exact parsers differ: {data!r}"
            return
        pytest.fail(f"the fast parser accepted what the exact one refuses ({exc}): {data!r}")
    for a, b, what in zip(fast, slow, ("coords", "vertex lines", "corners", "counts", "face lines")):
        assert np.array_equal(a, b, equal_nan=True), f"fast and exact parsers differ in {what}: {data!r}"


def check_keyframe(data):
    result = timed(core.parse_keyframe, data, "fuzz.txt")
    if not isinstance(result, core.ShapeInterpError):
        pos, lines = result
        assert pos.shape == (len(lines), 2) and np.isfinite(pos).all()
        assert np.all(np.diff(lines) > 0)
    check_keyframe_parsers_agree(data)
    return result


def check_keyframe_parsers_agree(data):
    try:
        buf = core.textio.to_text(data, "fuzz.txt")
    except core.ShapeInterpError:
        return
    lines = buf[:-1].split(b"\n")
    reference = [i for i, line in enumerate(lines) if line.split(b"#", 1)[0].strip()]
    keep, _ = core.pose._data_lines(buf)
    assert keep.tolist() == reference, f"data lines differ: {data!r}"
    if not reference:
        return
    fast = core.pose._load_fast(buf, keep)
    if fast is None:
        return
    try:
        slow = core.pose._load_slow(lines, keep, "fuzz.txt")
    except core.ShapeInterpError as exc:
        pytest.fail(f"the fast keyframe reader accepted what the exact one refuses ({exc}): {data!r}")
    # the exact reader keeps z (0 where a line has none): every value is checked
    assert np.array_equal(fast, slow[:, :fast.shape[1]], equal_nan=True), (
        f"fast and exact keyframe readers differ: {data!r}")
    assert not slow[:, fast.shape[1]:].any(), data


def check_files(tmp, data, mesh):
    """read_mesh and read_pose (keyframe and OBJ branch) on a file holding data."""
    for name in ("fuzz.obj", "fuzz.txt"):
        path = tmp / name
        path.write_bytes(data)
        if name.endswith(".obj"):
            # reading the file gives what parsing its bytes gives, with errors naming the file
            result = timed(core.read_mesh, path)
            check_mesh(result)
            assert_same_outcome(result, timed(core.parse_obj, data, str(path)), data)
        result = timed(core.read_pose, path, mesh)
        if not isinstance(result, core.ShapeInterpError):
            assert result.shape == (mesh.n_vertices, 2) and np.isfinite(result).all()


# --- hypothesis -----------------------------------------------------------------------------

@mg.profile(800)
@given(data=st.binary(max_size=300))
def test_random_bytes(data):
    check_obj(data)
    check_keyframe(data)


@mg.profile(400)
@given(text=st.text(max_size=120))
def test_random_text_strings(text):
    check_obj(text)
    check_keyframe(text)


@mg.profile(800)
@given(index=st.integers(0, len(SEED_OBJ) - 1), ops=ops_strategy)
def test_mutated_meshes(index, ops):
    check_obj(mutate(SEED_OBJ[index], ops))


@mg.profile(800)
@given(index=st.integers(0, len(SEED_POSE) - 1), ops=ops_strategy)
def test_mutated_poses(index, ops):
    data = mutate(SEED_POSE[index], ops)
    check_keyframe(data)
    check_obj(data)


@mg.profile(250)
@given(index=st.integers(0, len(SEED_POSE) + len(SEED_OBJ) - 1), ops=ops_strategy)
def test_mutated_files_through_read_mesh_and_read_pose(index, ops, square, fuzzdir):
    seed = (SEED_POSE + SEED_OBJ)[index]
    check_files(fuzzdir, mutate(seed, ops), square)


@mg.profile(400)
@given(index=st.integers(0, len(SEED_POSE) + len(SEED_OBJ) - 1), ops=ops_strategy,
       limits=st.tuples(st.integers(1, 8), st.integers(1, 8)))
def test_mutated_files_under_small_limits(index, ops, limits):
    data = mutate((SEED_POSE + SEED_OBJ)[index], ops)
    with small_limits(*limits):
        for result in (check_obj(data), check_keyframe(data)):
            if isinstance(result, core.Mesh):
                assert result.n_vertices <= limits[0] and result.n_faces <= limits[1]
            elif isinstance(result, tuple):
                assert len(result[0]) <= limits[0]


# --- a deterministic seeded loop ---------------------------------------------------------------

def test_seeded_mutation_loop(square, tmp_path):
    rng = random.Random(20240613)
    outcomes = {}
    start = time.process_time()
    for k in range(3000):
        seed = rng.choice(SEED_OBJ + SEED_POSE)
        data = mutate(seed, random_ops(rng))
        for result in (check_obj(data), check_keyframe(data)):
            outcomes[type(result).__name__] = outcomes.get(type(result).__name__, 0) + 1
        if k % 10 == 0:
            check_files(tmp_path, data, square)
    elapsed = time.process_time() - start
    # the mutations reach both valid results and most kinds of error
    for kind in ("Mesh", "tuple", "ParseError", "FaceIndexError", "EmptyFileError", "BinaryFileError"):
        assert outcomes.get(kind, 0) > 0, outcomes
    assert elapsed < 60, f"3000 mutations took {elapsed:.1f} s of CPU"


def test_known_crashers_stay_fixed(square, tmp_path):
    """Inputs that once escaped as a bare exception or fooled the fast parser."""
    base = b"v 0 0\nv 1 0\nv 0 1\nv 1 1\n"
    cases = [
        base + b"f 99999999999999999999 2 3\n",  # OverflowError from np.array(corners)
        base + b"f 1 2 -99999999999999999999\n",
        base + b"f /1 2 3 4\n",  # the fast parser read it as 'f 2 3 4'
        b"\x0cv 5 5\n" + base + b"f 1 2 3\n",  # the fast parser skipped the form-fed vertex
        "v 0 0\ud800\n",  # a lone surrogate: UnicodeEncodeError
    ]
    for data in cases:
        check_obj(data)
        check_keyframe(data)
    with pytest.raises(core.FaceIndexError):
        core.parse_obj(cases[0], "m.obj")
    with pytest.raises(core.ParseError, match="corner 1"):
        core.parse_obj(cases[2], "m.obj")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        assert core.parse_obj(cases[3], "m.obj").vertices[0].tolist() == [5, 5]
    with pytest.raises(core.ParseError):
        core.read_mesh("bad\0name.obj")

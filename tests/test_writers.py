"""Writing meshes and poses: what the core's writers emit reads back bit for bit."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from shapeinterp import core
from shapeinterp.core import (
    ArrayError,
    format_obj,
    format_pose,
    parse_keyframe,
    parse_obj,
    read_mesh,
    read_pose,
    write_obj,
    write_pose,
)
from tests import meshgen as mg

#: Values whose text is easy to get wrong: signed zeros, extremes of the
#: accepted range, subnormals, decimals with no exact binary value.
AWKWARD = [0.321403, -0.0, 0.0, 1e-140, -1e-140, 1e140, -1e140, 5e-324, -2.2250738585072014e-308, 0.1, 1 / 3,
           -2 / 3, 1e150, -1e150, 123456789.12345678, 2.0**-1074 * 3, 1 - 2**-53]

TRIANGLE = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])


def bits(a):
    """The bytes of a float64 array: equal only if every value is the same float (-0.0 differs from 0.0)."""
    a = np.asarray(a, dtype=np.float64)
    return a.shape, a.tobytes()


def many_magnitudes(n, seed):
    """n x 2 random floats from 1e-150 to 1e150, both signs, plus the AWKWARD values."""
    rng = np.random.default_rng(seed)
    values = rng.uniform(-1, 1, 2 * n) * 10.0 ** rng.integers(-150, 150, 2 * n)
    return np.concatenate([np.array(AWKWARD + AWKWARD[:1]).reshape(-1, 2), values.reshape(-1, 2)])


def big_grid():
    """A grid mesh spanning the accepted coordinate range, so that any extra vertex keeps its triangles valid."""
    return mg.grid_mesh(3, 2, width=1e150, height=1e150, jitter=0.2, rng=3, origin=(-5e149, -5e149))


def read_quiet(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)  # the extra vertices are used by no face
        return read_mesh(path)


# --- tiny analytic cases -------------------------------------------------------------------------

def test_format_obj_text():
    assert format_obj(TRIANGLE, [[0, 1, 2]]) == "v 0.0 0.0 0\nv 1.0 0.0 0\nv 0.0 1.0 0\nf 1 2 3\n"
    assert format_obj([[0.5, -0.25], [2, 0], [0, 3]], np.array([[2, 1, 0]], np.int32), "a mesh") == (
        "# a mesh\nv 0.5 -0.25 0\nv 2.0 0.0 0\nv 0.0 3.0 0\nf 3 2 1\n")


def test_format_pose_text():
    assert format_pose([[0.321403, -0.0], [1e140, 1e-140]]) == "0.321403 -0.0\n1e+140 1e-140\n"
    assert format_pose([[1, 2]], ["pose", "of one vertex"]) == "# pose\n# of one vertex\n1.0 2.0\n"


def test_fixed_decimals():
    """An int precision writes %.Nf of the value rounded by numpy; a value that rounds to zero is unsigned."""
    X = [[0.3214034, -1e-9], [-0.0, 2.5], [12345.0625, -7]]
    assert format_pose(X, precision=6) == "0.321403 0.000000\n0.000000 2.500000\n12345.062500 -7.000000\n"
    assert format_pose([[1.25, -1.75]], precision=0) == "1 -2\n"
    assert format_obj(TRIANGLE, [[0, 1, 2]], precision=2).splitlines()[1] == "v 1.00 0.00 0"


def test_write_then_read_mesh_is_exact(tmp_path):
    V, F = big_grid()
    V = np.concatenate([V, many_magnitudes(200, 1)])
    path = tmp_path / "m.obj"
    assert write_obj(path, V, F) is None
    assert path.read_bytes() == format_obj(V, F).encode("ascii")  # LF line ends, nothing added
    mesh = read_quiet(path)
    assert bits(mesh.vertices) == bits(V)
    assert mesh.faces.dtype == np.int64 and np.array_equal(mesh.faces, F)


def test_write_then_read_pose_is_exact(tmp_path):
    X = many_magnitudes(100, 2)
    positions, lines = parse_keyframe(format_pose(X, ["a comment"]))
    assert bits(positions) == bits(X)
    assert lines.tolist() == list(range(2, len(X) + 2))
    # through a file and read_pose, for a mesh with as many vertices
    P, F = big_grid()
    Q = np.concatenate([P[::-1], X])[: len(P)]
    mesh = core.Mesh.from_arrays(P, F)
    path = tmp_path / "pose.txt"
    assert write_pose(path, Q, "end pose") is None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)  # inverted triangles
        warnings.simplefilter("error", RuntimeWarning)  # areas near 1e300: no overflow counting inverted ones
        assert bits(read_pose(path, mesh, mirror="never")) == bits(Q)


def test_comments_stay_comments(tmp_path):
    """Comments, even ones that look like data or span lines, are written as # lines and read as nothing."""
    comments = ["v 9 9 9", "f 1 2 3\nsecond line", "", "caf\u00e9 \u2013 UTF-8"]
    text = format_obj(TRIANGLE, [[0, 1, 2]], comments)
    assert text.startswith("# v 9 9 9\n# f 1 2 3\n# second line\n#\n# caf\u00e9 \u2013 UTF-8\nv ")
    path = tmp_path / "c.obj"
    write_obj(path, TRIANGLE, [[0, 1, 2]], comments)
    assert path.read_bytes() == text.encode("utf-8")
    mesh = read_mesh(path)
    assert bits(mesh.vertices) == bits(TRIANGLE) and mesh.faces.tolist() == [[0, 1, 2]]
    pose_text = format_pose(TRIANGLE, comments)
    assert pose_text.splitlines()[:5] == text.splitlines()[:5]
    assert bits(parse_keyframe(pose_text)[0]) == bits(TRIANGLE)
    write_pose(tmp_path / "c.txt", TRIANGLE, comments)
    assert bits(read_pose(tmp_path / "c.txt", mesh)) == bits(TRIANGLE)


# --- refusals -------------------------------------------------------------------------------

@pytest.mark.parametrize("V, F", [
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]),  # (n, 3) vertices
    ([[0, 0], [1, np.nan], [0, 1]], [[0, 1, 2]]),
    ([[0, 0], [1, np.inf], [0, 1]], [[0, 1, 2]]),
    ([[0, 0], [1, 1e200], [0, 1]], [[0, 1, 2]]),  # beyond MAX_COORDINATE: the reader would refuse it
    ([[0, 0], ["a", 0], [0, 1]], [[0, 1, 2]]),
    (TRIANGLE, [[0, 1, 3]]),  # index past the end
    (TRIANGLE, [[-1, 1, 2]]),
    (TRIANGLE, [[0, 1.5, 2]]),
    (TRIANGLE, [[0, 1]]),
    (TRIANGLE, np.zeros((0, 3), int)),
])
def test_bad_mesh_arrays_raise(V, F, tmp_path):
    with pytest.raises(ArrayError):
        format_obj(V, F)
    with pytest.raises(ArrayError):
        write_obj(tmp_path / "bad.obj", V, F)
    assert not (tmp_path / "bad.obj").exists()


@pytest.mark.parametrize("X", [[[0, 0, 0]], [[np.nan, 0]], [[0, -np.inf]], [[1e151, 0]], [0, 1], np.zeros((0, 2))])
def test_bad_pose_arrays_raise(X, tmp_path):
    with pytest.raises(ArrayError):
        format_pose(X)
    with pytest.raises(ArrayError):
        write_pose(tmp_path / "bad.txt", X)
    assert not (tmp_path / "bad.txt").exists()


@pytest.mark.parametrize("kwargs", [{"precision": -1}, {"precision": 1.5}, {"precision": True}, {"precision": "6"},
                                    {"comments": [3]}, {"comments": ["nul \0 byte"]}, {"comments": ["\ud800"]}])
def test_bad_options_raise(kwargs):
    with pytest.raises(ArrayError):
        format_obj(TRIANGLE, [[0, 1, 2]], **kwargs)
    with pytest.raises(ArrayError):
        format_pose(TRIANGLE, **kwargs)


@pytest.mark.parametrize("precision, got", [(-1, "-1"), (1.5, "1.5"), (True, "True"), ("6", "'6'")])
def test_a_bad_precision_is_named_with_its_value_and_what_is_allowed(precision, got):
    with pytest.raises(core.OptionError, match=f"^precision must be an integer >= 0; got {got}$"):
        format_obj(TRIANGLE, [[0, 1, 2]], precision=precision)


# --- properties ------------------------------------------------------------------------------

coordinate = st.floats(-core.mesh.MAX_COORDINATE, core.mesh.MAX_COORDINATE, allow_nan=False)
points = st.lists(st.tuples(coordinate, coordinate), min_size=1, max_size=30)
GRID_V, GRID_F = big_grid()


@mg.profile(150)
@given(extra=points, order=st.permutations(range(len(GRID_F))), turn=st.integers(0, 2),
       comments=st.lists(st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\0"), max_size=20),
                         max_size=3))
def test_obj_round_trip_property(extra, order, turn, comments):
    """Any valid mesh (and any extra vertices, any comments) reads back exactly from its OBJ text."""
    V = np.concatenate([GRID_V, np.array(extra)])
    F = np.roll(GRID_F[list(order)], turn, axis=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        mesh = parse_obj(format_obj(V, F, comments))
    assert bits(mesh.vertices) == bits(V)
    assert np.array_equal(mesh.faces, F)


@mg.profile(150)
@given(X=points, digits=st.none() | st.integers(0, 8))
def test_pose_round_trip_property(X, digits):
    """None reads back exactly; N decimals read back as the values rounded to N decimals."""
    X = np.array(X)
    positions, lines = parse_keyframe(format_pose(X, "pose", precision=digits))
    if digits is None:
        assert bits(positions) == bits(X)
    else:
        text = format_pose(X, precision=digits)
        decimals = {len(token.partition(".")[2]) for token in text.split()}
        assert decimals == {digits}
        assert np.all(np.abs(positions - X) <= 0.5 * 10.0**-digits * (1 + 1e-9) + 1e-15 * np.abs(X))
    assert lines.tolist() == list(range(2, len(X) + 2))

"""End-pose reading: the report's ``keyframe.txt`` format or an OBJ file,
checked against the mesh, with detection and correction of mirrored poses.

Keyframe format: one vertex per line in the mesh's vertex order, ``x y`` or
``x y z`` (z ignored); blank lines and ``#`` comments are ignored.
"""

from __future__ import annotations

import io
import os
import warnings
from dataclasses import dataclass

import numpy as np

from .errors import (
    ArrayError,
    EmptyFileError,
    FaceMismatchError,
    InputWarning,
    LimitError,
    ParseError,
    VertexCountError,
)
from .geometry import polar_2x2, signed_areas, triangle_maps
from .obj import parse_obj_data
from .textio import MAX_VERTICES, read_bytes, to_lines

__all__ = ["read_pose", "load_pose", "parse_keyframe", "Pose", "MIRROR_CHOICES", "detect_mirror"]

MIRROR_CHOICES = ("auto", "never", "flip-y", "flip-x")
_FLIPS = {"flip-y": np.array([1.0, -1.0]), "flip-x": np.array([-1.0, 1.0])}


@dataclass(frozen=True)
class Pose:
    """An end pose read from a file.

    Attributes
    ----------
    positions : (n, 2) float64 array
        End positions, after any mirror correction.
    path : str
    mirrored : str or None
        ``"flip-y"`` or ``"flip-x"`` if a reflection was applied, else None.
    inverted : int
        Number of end-pose triangles still inverted (negative area relative
        to the start) after correction.
    warnings : tuple of str
    """

    positions: np.ndarray
    path: str
    mirrored: str | None
    inverted: int
    warnings: tuple


def read_pose(path, mesh, mirror="auto"):
    """Read an end pose for ``mesh``.

    Parameters
    ----------
    path : str or os.PathLike
        A keyframe text file (``x y`` per line) or an OBJ file with the same
        number of vertices (and, if it has faces, the same faces).
    mesh : Mesh
        The start mesh the pose belongs to.
    mirror : {"auto", "never", "flip-y", "flip-x"}
        ``"auto"`` reflects the pose back when most of its triangles are
        inverted relative to the start (a y-down file), choosing the axis
        that leaves the smaller rotation; ``"flip-y"`` maps y to -y,
        ``"flip-x"`` maps x to -x, ``"never"`` keeps the file as it is.

    Returns
    -------
    (n, 2) float64 array

    Raises
    ------
    InputError
    """
    return load_pose(path, mesh, mirror).positions


def load_pose(path, mesh, mirror="auto"):
    """Like :func:`read_pose`, but returns a :class:`Pose` with what was done.

    Parameters
    ----------
    path : str or os.PathLike
    mesh : Mesh
    mirror : {"auto", "never", "flip-y", "flip-x"}

    Returns
    -------
    Pose
    """
    path = os.fspath(path)
    if mirror not in MIRROR_CHOICES:
        raise ArrayError(f"mirror must be one of {', '.join(MIRROR_CHOICES)}, got {mirror!r}")
    data = read_bytes(path)
    if path.lower().endswith(".obj") or _looks_like_obj(data):
        Q = _pose_from_obj(data, path, mesh)
    else:
        Q, lines = parse_keyframe(data, path)
        _check_count(len(Q), lines, path, mesh)
    return _apply_mirror(Q, mesh, path, mirror)


def _looks_like_obj(data):
    for line in data[:65536].splitlines():
        parts = line.split(b"#", 1)[0].split()
        if parts:
            return parts[0] in (b"v", b"f", b"vn", b"vt", b"o", b"g", b"mtllib")
    return False


def parse_keyframe(data, path="<string>"):
    """Parse keyframe text: ``x y [z]`` per line.

    Parameters
    ----------
    data : bytes or str
    path : str

    Returns
    -------
    positions : (k, 2) float64 array
    lines : (k,) int64 array
        1-based line of each position.

    Raises
    ------
    ParseError, EmptyFileError, LimitError
    """
    lines = to_lines(data, path)
    keep = [i for i, line in enumerate(lines) if line.split(b"#", 1)[0].strip()]
    if not keep:
        raise EmptyFileError("no positions: expected lines 'x y' (only blank lines or comments)", path)
    if len(keep) > MAX_VERTICES:
        raise LimitError(f"{len(keep)} positions, more than the limit of {MAX_VERTICES}", path)
    numbers = np.array(keep, dtype=np.int64) + 1
    table = _load_fast(lines, keep)
    if table is None:
        table = _load_slow(lines, keep, path)
    bad = ~np.isfinite(table).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ParseError(
            f"expected finite numbers 'x y', found {_text(lines[keep[i]])}", path, int(numbers[i])
        )
    return np.ascontiguousarray(table[:, :2]), numbers


def _load_fast(lines, keep):
    block = b"\n".join(lines[i] for i in keep)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = np.loadtxt(io.BytesIO(block), dtype=np.float64, ndmin=2, comments="#")
    except ValueError:
        return None
    if len(table) != len(keep) or table.shape[1] not in (2, 3):
        return None
    return table


def _load_slow(lines, keep, path):
    rows = []
    for i in keep:
        parts = lines[i].split(b"#", 1)[0].split()
        if len(parts) not in (2, 3):
            raise ParseError(
                f"expected 2 numbers 'x y' (or 3, 'x y z'), found {len(parts)} values: "
                f"{_text(lines[i])}",
                path,
                i + 1,
            )
        row = []
        for axis, tok in zip("xyz", parts):
            try:
                if b"_" in tok:
                    raise ValueError
                row.append(float(tok))
            except ValueError:
                raise ParseError(
                    f"expected a number for the {axis} coordinate, found {_text(tok)}", path, i + 1
                ) from None
        rows.append(row[:2])
    return np.array(rows, dtype=np.float64)


def _text(raw):
    text = raw.decode("utf-8", "replace").strip()
    return repr(text if len(text) <= 60 else text[:57] + "...")


def _check_count(k, lines, path, mesh):
    n = mesh.n_vertices
    where = mesh.path or "the mesh"
    if k < n:
        raise VertexCountError(
            f"pose has {k} vertices but the mesh {where} has {n}: expected one 'x y' line per "
            f"mesh vertex (the file ends after vertex {k})",
            path,
            int(lines[-1]),
        )
    if k > n:
        raise VertexCountError(
            f"pose has {k} vertices but the mesh {where} has {n}: vertex {n + 1} on this line is "
            f"one too many",
            path,
            int(lines[n]),
        )


def _pose_from_obj(data, path, mesh):
    raw = parse_obj_data(data, path)
    _check_count(len(raw.coords), raw.vertex_lines, path, mesh)
    if len(raw.faces):
        same = raw.faces.shape == mesh.faces.shape and np.array_equal(raw.faces, mesh.faces)
        if not same:
            k = min(len(raw.faces), len(mesh.faces))
            diff = np.flatnonzero(np.any(raw.faces[:k] != mesh.faces[:k], axis=1))
            f = int(diff[0]) if len(diff) else k
            line = int(raw.face_lines[min(f, len(raw.faces) - 1)])
            raise FaceMismatchError(
                f"the pose's faces differ from those of the mesh {mesh.path or ''} "
                f"({len(raw.faces)} vs {len(mesh.faces)} triangles, first difference at triangle "
                f"{f + 1}); expected the same faces, or none",
                path,
                line,
            )
    return np.ascontiguousarray(raw.coords[:, :2])


def detect_mirror(P, Q, F):
    """Decide whether an end pose is a mirror image of the start.

    Parameters
    ----------
    P, Q : (n, 2) float64 arrays
    F : (m, 3) int64 array

    Returns
    -------
    flip : str or None
        ``"flip-y"`` or ``"flip-x"`` if more than half of the start area
        maps with negative determinant (the reflection that leaves the
        smaller area-weighted rotation), else None.
    inverted_fraction : float
        Area-weighted fraction of inverted triangles before correction.
    """
    area = np.abs(signed_areas(P, F))
    sign = np.sign(signed_areas(P, F)) * np.sign(signed_areas(Q, F))
    fraction = float(area[sign < 0].sum() / area.sum())
    if fraction <= 0.5:
        return None, fraction
    turn = {
        name: float(np.sum(area * np.abs(polar_2x2(triangle_maps(P, Q * s, F))[0])))
        for name, s in _FLIPS.items()
    }
    return min(turn, key=lambda k: (turn[k], k != "flip-y")), fraction


def _apply_mirror(Q, mesh, path, mirror):
    P, F = mesh.vertices, mesh.faces
    notes = []
    applied = None
    if mirror == "auto":
        applied, fraction = detect_mirror(P, Q, F)
        if applied:
            notes.append(
                f"{path}: the end pose is mirrored relative to {mesh.path or 'the mesh'} "
                f"({100 * fraction:.0f}% of the area has a negative determinant, e.g. a y-down "
                f"file); reflected {'y -> -y' if applied == 'flip-y' else 'x -> -x'} "
                f"(use mirror='never' to keep it as it is)"
            )
    elif mirror != "never":
        applied = mirror
    if applied:
        Q = Q * _FLIPS[applied]
    inverted = int(np.count_nonzero(signed_areas(P, F) * signed_areas(Q, F) <= 0))
    if inverted:
        notes.append(f"{path}: {inverted} of {len(F)} end-pose triangles are inverted or degenerate")
    for note in notes:
        warnings.warn(note, InputWarning, stacklevel=4)
    return Pose(np.ascontiguousarray(Q), path, applied, inverted, tuple(notes))

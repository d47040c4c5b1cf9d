"""End-pose reading: the report's ``keyframe.txt`` format or an OBJ file,
checked against the mesh, with detection and correction of mirrored poses;
and writing of the keyframe format.

Keyframe format: one vertex per line in the mesh's vertex order, ``x y`` or
``x y z`` (z ignored); blank lines and ``#`` comments are ignored.
:func:`format_pose` / :func:`write_pose` write ``#`` comment lines first,
then one ``x y`` line per vertex.
"""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .errors import (
    ArrayError,
    EmptyFileError,
    FaceMismatchError,
    InputWarning,
    LimitError,
    MirrorWarning,
    ParseError,
    VertexCountError,
    display_path,
)
from .geometry import flipped_triangles, polar_2x2, signed_areas, triangle_maps
from .mesh import MAX_COORDINATE, Mesh, as_vertices, coordinate_problem, first_bad_row
from .obj import LOADTXT_ONLY_BLANKS, parse_obj_data
from .options import check_choice
from . import textio
from .arraytypes import FloatArray, IntArray
from .textio import as_path, comment_lines, join_lines, read_bytes, to_text, write_text, xy_lines

__all__ = ["read_pose", "load_pose", "parse_keyframe", "format_pose", "write_pose", "Pose", "MIRROR_CHOICES",
           "MIRROR_FRACTION", "detect_mirror"]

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
    warnings: tuple[str, ...]


def read_pose(path: str | os.PathLike[str], mesh: Mesh, mirror: str = "auto") -> np.ndarray:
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


def load_pose(path: str | os.PathLike[str], mesh: Mesh, mirror: str = "auto") -> Pose:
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
    path = as_path(path)
    check_choice("mirror", mirror, MIRROR_CHOICES)
    data = read_bytes(path)
    if path.lower().endswith(".obj") or _looks_like_obj(data):
        Q = _pose_from_obj(data, path, mesh)
    else:
        Q, lines = parse_keyframe(data, path)
        _check_count(len(Q), lines, path, mesh)
    return _apply_mirror(Q, mesh, path, mirror)


def _looks_like_obj(data: bytes) -> bool:
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    for line in data[:65536].splitlines():
        parts = line.split(b"#", 1)[0].split()
        if parts:
            return parts[0] in (b"v", b"f", b"vn", b"vt", b"o", b"g", b"mtllib")
    return False


def parse_keyframe(data: bytes | str, path: str = "<string>") -> tuple[np.ndarray, np.ndarray]:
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
    buf = to_text(data, path)
    _check_count_early(buf, path)
    keep, lines = _data_lines(buf)
    if not len(keep):
        raise EmptyFileError("no positions: expected lines 'x y' (only blank lines or comments)", path)
    if len(keep) > textio.MAX_VERTICES:
        raise LimitError(
            f"{len(keep)} positions, more than the limit of {textio.MAX_VERTICES}; refused before "
            f"reading the numbers",
            path,
        )
    numbers = keep + 1
    table = _load_fast(buf, keep)
    if table is None:
        table = _load_slow(lines if lines is not None else buf[:-1].split(b"\n"), keep, path)
    i = first_bad_row(table)
    if i is not None:
        line = (lines if lines is not None else buf[:-1].split(b"\n"))[keep[i]]
        raise ParseError(f"expected finite numbers 'x y' of magnitude at most {MAX_COORDINATE:g}, found "
                         f"{_text(line)} ({coordinate_problem(table[i])})", path, int(numbers[i]))
    return np.ascontiguousarray(table[:, :2]), numbers


def format_pose(X: ArrayLike, comments: str | Iterable[str] = (), precision: int | None = None) -> str:
    """The keyframe text of a pose, as :func:`parse_keyframe` reads it.

    Parameters
    ----------
    X : (n, 2) float64 array_like
        Positions in the mesh's vertex order, one ``x y`` line each.
    comments : str or iterable of str
        Header lines, written first as ``# text``.
    precision : int, optional
        None: reading the text gives ``X`` bit for bit; N: N fixed decimals
        (see :func:`core.textio.xy_lines`).

    Returns
    -------
    str
        The file's text, every line ended by LF.

    Raises
    ------
    ArrayError
        ``X`` invalid (see :func:`core.mesh.as_vertices`) or empty, a
        comment that is not text, or a bad ``precision``.
    """
    X = as_vertices(X, "X")
    if not len(X):
        raise ArrayError("X has no rows, expected at least one position")
    return join_lines(comment_lines(comments) + xy_lines(X, precision))


def write_pose(path: str | os.PathLike[str], X: ArrayLike, comments: str | Iterable[str] = (),
               precision: int | None = None) -> None:
    """Write a pose as a keyframe text file (UTF-8, LF line ends).

    Not atomic (see :func:`core.textio.write_text`): replacing a file
    safely is the caller's job (the app uses ``app/atomic.py``).

    Parameters
    ----------
    path : str or os.PathLike
    X : (n, 2) float64 array_like
    comments : str or iterable of str
    precision : int, optional
        See :func:`format_pose`.

    Raises
    ------
    ArrayError
        As :func:`format_pose`; nothing is written then.
    OSError
        The file cannot be written.
    """
    write_text(path, format_pose(X, comments, precision))


def _check_count_early(buf: bytes, path: str) -> None:
    """Refuse a file with too many positions before any per-line work.

    Only when the file has more lines than the limit, its data lines are
    counted exactly, indented or not: the lines whose first byte that is
    not a blank is neither a line end nor ``#`` (see
    :func:`core.textio.line_heads`).
    """
    limit = textio.MAX_VERTICES
    if buf.count(b"\n") <= limit:
        return
    count = sum(int(np.count_nonzero((head != 10) & (head != 35))) for head, _ in textio.line_heads(buf))
    if count > limit:
        raise LimitError(
            f"{count} positions, more than the limit of {limit}; refused before reading the numbers",
            path,
        )


def _data_lines(buf: bytes) -> tuple[IntArray, None]:
    """0-based indices of the lines with something before any ``#``.

    Decided from each line's first byte, or for indented lines from their
    first byte that is not a blank (:func:`core.textio.line_heads`,
    without splitting the text into lines).

    Returns
    -------
    keep : int64 array
    lines : None
        The lines are not split here (kept for the callers' fallback).
    """
    arr = np.frombuffer(buf, np.uint8)
    ends = np.flatnonzero(arr == 10)
    first = arr[np.concatenate([[0], ends[:-1] + 1])]
    if textio.BLANK[first].any():
        first = np.concatenate([head for head, _ in textio.line_heads(buf)])
    return np.flatnonzero((first != 10) & (first != 35)), None


def _load_fast(buf: bytes, keep: IntArray) -> FloatArray | None:
    if any(c in buf for c in LOADTXT_ONLY_BLANKS):
        return None  # np.loadtxt would take them for blanks
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = np.loadtxt(io.BytesIO(buf), dtype=np.float64, ndmin=2, comments="#")
    except ValueError:
        return None
    if len(table) != len(keep) or table.shape[1] not in (2, 3):
        return None
    return table


def _load_slow(lines: list[bytes], keep: IntArray, path: str) -> FloatArray:
    rows: list[list[float]] = []
    for i in keep.tolist():
        parts = lines[i].split(b"#", 1)[0].split()
        if len(parts) not in (2, 3):
            raise ParseError(
                f"expected 2 numbers 'x y' (or 3, 'x y z'), found {len(parts)} "
                f"value{'s' if len(parts) != 1 else ''}: "
                f"{_text(lines[i])}",
                path,
                i + 1,
            )
        row: list[float] = []
        for axis, tok in zip("xyz", parts):
            try:
                if b"_" in tok:
                    raise ValueError
                row.append(float(tok))
            except ValueError:
                raise ParseError(
                    f"expected a number for the {axis} coordinate, found {_text(tok)}", path, i + 1
                ) from None
        rows.append((row + [0.0])[:3])  # z too: every value is checked, whatever the other lines hold
    return np.array(rows, dtype=np.float64)


def _text(raw: bytes) -> str:
    text = raw.decode("utf-8", "replace").strip()
    return repr(text if len(text) <= 60 else text[:57] + "...")


def _check_count(k: int, lines: IntArray, path: str, mesh: Mesh) -> None:
    n = mesh.n_vertices
    where = display_path(mesh.path) if mesh.path else "the mesh"
    if k < n:
        raise VertexCountError(
            f"pose has {k} vertices but the mesh {where} has {n}: expected one 'x y' line per "
            f"mesh vertex (the file ends after vertex {k})",
            path,
            int(lines[-1]),
        )
    if k > n:
        extra = "one too many" if k == n + 1 else f"the first of {k - n} extra"
        raise VertexCountError(
            f"pose has {k} vertices but the mesh {where} has {n}: expected one 'x y' line per "
            f"mesh vertex; vertex {n + 1} on this line is {extra}",
            path,
            int(lines[n]),
        )


def _pose_from_obj(data: bytes, path: str, mesh: Mesh) -> FloatArray:
    raw = parse_obj_data(data, path)
    _check_count(len(raw.coords), raw.vertex_lines, path, mesh)
    if len(raw.faces):
        same = raw.faces.shape == mesh.faces.shape and np.array_equal(raw.faces, mesh.faces)
        if not same:
            k = min(len(raw.faces), len(mesh.faces))
            diff = np.flatnonzero(np.any(raw.faces[:k] != mesh.faces[:k], axis=1))
            f = int(diff[0]) if len(diff) else k
            line = int(raw.face_lines[min(f, len(raw.faces) - 1)])
            if f < k:
                corners = (" ".join(str(i + 1) for i in F[f]) for F in (raw.faces, mesh.faces))
                detail = "triangle {} is {} here but {} in the mesh".format(f + 1, *corners)
            elif f >= len(raw.faces):
                detail = f"the pose ends after triangle {f}"
            else:
                detail = f"triangle {f + 1} and those after it are not in the mesh"
            raise FaceMismatchError(
                f"the pose's faces differ from those of the mesh{' ' + display_path(mesh.path) if mesh.path else ''} "
                f"({len(raw.faces)} vs {len(mesh.faces)} triangles; {detail}); expected the same "
                f"faces in the same order, or no faces",
                path,
                line,
            )
    return np.ascontiguousarray(raw.coords[:, :2])


#: Area-weighted fraction of inverted triangles above which a pose is taken for
#: a mirror image (:func:`detect_mirror`): exactly half is not a mirror.
MIRROR_FRACTION = 0.5


def detect_mirror(P: FloatArray, Q: FloatArray, F: IntArray,
                  rest_areas: FloatArray | None = None) -> tuple[str | None, float]:
    """Decide whether an end pose is a mirror image of the start.

    Parameters
    ----------
    P, Q : (n, 2) float64 arrays
    F : (m, 3) int64 array
    rest_areas : (m,) float64 array, optional
        ``signed_areas(P, F)`` if the caller has them (e.g. ``Mesh.areas``
        when P is in the unit box): only their signs and ratios are used.

    Returns
    -------
    flip : str or None
        ``"flip-y"`` or ``"flip-x"`` if more than ``MIRROR_FRACTION`` (half)
        of the start area maps with negative determinant (the reflection
        that leaves the smaller area-weighted rotation), else None.
    inverted_fraction : float
        Area-weighted fraction of inverted triangles before correction.
    """
    signed = signed_areas(P, F) if rest_areas is None else rest_areas
    area = np.abs(signed)
    sign = np.sign(signed) * np.sign(signed_areas(Q, F))
    fraction = float(area[sign < 0].sum() / area.sum())
    if fraction <= MIRROR_FRACTION:
        return None, fraction
    turn = {
        name: float(np.sum(area * np.abs(polar_2x2(triangle_maps(P, Q * s, F))[0])))
        for name, s in _FLIPS.items()
    }
    return min(turn, key=lambda k: (turn[k], k != "flip-y")), fraction


#: Inverted end-pose triangles named in the warning; more are counted.
_NAMED_INVERTED = 10


def _apply_mirror(Q: FloatArray, mesh: Mesh, path: str, mirror: str) -> Pose:
    P, F = mesh.vertices, mesh.faces
    notes: list[InputWarning] = []
    applied = None
    if mirror == "auto":
        applied, fraction = detect_mirror(P, Q, F)
        if applied:
            notes.append(MirrorWarning(
                f"{display_path(path)}: the end pose is mirrored relative to "
                f"{display_path(mesh.path) if mesh.path else 'the mesh'} "
                f"({100 * fraction:.0f}% of the area has a negative determinant, e.g. a y-down "
                f"file); reflected {'y -> -y' if applied == 'flip-y' else 'x -> -x'} "
                f"(use {{mirror:never}} to keep it as it is)"
            ))
    elif mirror != "never":
        applied = mirror
    if applied:
        Q = Q * _FLIPS[applied]
    flipped = flipped_triangles(P, Q, F)
    inverted = len(flipped)
    if inverted:
        shown = ", ".join(map(str, flipped[:_NAMED_INVERTED].tolist())) + (", ..." if inverted > _NAMED_INVERTED else "")
        notes.append(InputWarning(f"{display_path(path)}: {inverted} of {len(F)} end-pose triangles are inverted "
                                  f"or degenerate (triangle{'s' if inverted > 1 else ''} {shown})"))
    for note in notes:
        warnings.warn(note, stacklevel=4)
    return Pose(np.ascontiguousarray(Q), path, applied, inverted, tuple(str(note) for note in notes))

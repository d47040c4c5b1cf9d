"""The exact line-by-line OBJ parser, and the steps both parsers share once the lines are read.

:func:`parse_lines` reads what the fast parser of :mod:`core.obj` does not
handle (mixed polygon sizes, relative indices, a line it cannot convert),
so every error names its line; :func:`resolve_corners`,
:func:`triangulate_corners` and :func:`vertex_uv` turn the corners either
parser found into triangles and per-vertex texture coordinates.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import NoReturn, Union

import numpy as np

from . import textio
from .arraytypes import FloatArray, IntArray
from .errors import FaceIndexError, LimitError, ParseError, display_path
from .mesh import MAX_COORDINATE, coordinate_problem
from .mtl import MaterialRefs

__all__ = ["parse_lines", "LineTexture", "vertex_uv", "bad_vertex", "resolve_corners", "triangulate_corners",
           "TextureLines", "ParsedObj"]

#: Texture coordinates as parsed: ``(uvt, vt lines, texture corners, texture coordinates before each face
#: or None, note or None)`` (:meth:`LineTexture.result`).
TextureLines = tuple[FloatArray, IntArray, IntArray, Union[IntArray, None], Union[str, None]]
#: An OBJ file as parsed: ``(coords, vertex lines, corners, corner counts, face lines, vertices before
#: each face or None, texture or None, materials or None)`` (:func:`parse_lines`).
ParsedObj = tuple[FloatArray, IntArray, IntArray, IntArray, IntArray, Union[IntArray, None],
                  Union[TextureLines, None], Union[MaterialRefs, None]]


def parse_lines(lines: Iterable[bytes], path: str) -> ParsedObj:
    """Exact line-by-line parser: every problem is reported with its line."""
    coords: list[list[float]] = []
    vlines: list[int] = []
    corners: list[int] = []
    counts: list[int] = []
    flines: list[int] = []
    nv_before: list[int] = []
    tex = LineTexture(path)
    materials: list[tuple[str, int, str]] = []
    for number, line in enumerate(lines, 1):
        parts = line.split(b"#", 1)[0].split()
        if not parts:
            continue
        key = parts[0]
        if key == b"vt":
            tex.add_vt(parts, number)
        elif key in (b"mtllib", b"usemtl"):
            value = line.split(b"#", 1)[0].strip()[len(key):].strip()
            materials.append((key.decode(), number, value.decode("utf-8", "replace")))
        elif key == b"v":
            coords.append(_vertex(parts, path, number, len(coords) + 1))
            vlines.append(number)
            if len(coords) > textio.MAX_VERTICES:
                raise LimitError(f"more than the limit of {textio.MAX_VERTICES} vertices", path, number)
        elif key == b"f":
            if len(parts) < 4:
                raise FaceIndexError(
                    f"face has {len(parts) - 1} corners, expected at least 3 vertex indices", path, number
                )
            corners.extend(_corner(tok, path, number, i) for i, tok in enumerate(parts[1:], 1))
            tex.add_face(parts, number)
            counts.append(len(parts) - 1)
            flines.append(number)
            nv_before.append(len(coords))
            if len(corners) > 3 * textio.MAX_FACES:
                raise LimitError(f"more than the limit of {textio.MAX_FACES} triangles", path, number)
    return (
        np.array(coords, dtype=np.float64).reshape(-1, 3),
        np.array(vlines, dtype=np.int64),
        np.array(corners, dtype=np.int64),
        np.array(counts, dtype=np.int64),
        np.array(flines, dtype=np.int64),
        np.array(nv_before, dtype=np.int64),
        tex.result(),
        MaterialRefs.from_lines(materials),
    )


class LineTexture:
    """The texture coordinates that the exact parser collects line by line.

    Problems are not errors: the first one is kept as a note, and the
    texture coordinates are then dropped (see the module's text).
    """

    def __init__(self, path: str) -> None:
        self.path = path
        self.uvt: list[list[float]] = []
        self.lines: list[int] = []
        self.corners: list[int] = []
        self.before: list[int] = []
        self.note: str | None = None

    def _problem(self, number: int, what: str) -> None:
        if self.note is None:
            self.note = f"{display_path(self.path)}:{number}: {what}; {_DROPPED}"

    def add_vt(self, parts: list[bytes], number: int) -> None:
        row = [float("nan"), float("nan")]
        values: list[float] = []
        for tok in parts[1:3]:
            try:
                if b"_" in tok:
                    raise ValueError
                values.append(float(tok))
            except ValueError:
                self._problem(number, f"expected a number in 'vt u v', found {_show(tok)}")
                break
        else:
            if values:
                row = values + [0.0] * (2 - len(values))  # 'vt u': v is 0
            else:
                self._problem(number, "'vt' without coordinates, expected 'vt u v'")
        self.uvt.append(row)
        self.lines.append(number)
        if len(self.uvt) > textio.MAX_VERTICES:
            raise LimitError(f"more than the limit of {textio.MAX_VERTICES} texture coordinates", self.path,
                             number)

    def add_face(self, parts: list[bytes], number: int) -> None:
        self.before.append(len(self.uvt))
        for i, tok in enumerate(parts[1:], 1):
            fields = tok.split(b"/")
            index = 0  # none
            if len(fields) > 1 and fields[1]:
                try:
                    if b"_" in fields[1]:
                        raise ValueError
                    index = int(fields[1])
                except ValueError:
                    self._problem(number, f"expected an integer texture index for corner {i} ('f a/t ...'), "
                                          f"found {_show(tok)}")
                if index == 0 or not -(2**62) < index < 2**62:
                    self._problem(number, f"corner {i} has texture index {fields[1].decode(errors='replace')}, "
                                          f"expected 1..{max(1, len(self.uvt))} (a 'vt' line) or a negative "
                                          f"index counting back")
                    index = 0
            self.corners.append(index)

    def result(self) -> TextureLines | None:
        """``(uvt, vt lines, texture corners, texture coordinates before each face, note)``, or None."""
        if not self.uvt:
            return None
        return (np.array(self.uvt, dtype=np.float64).reshape(-1, 2), np.array(self.lines, dtype=np.int64),
                np.array(self.corners, dtype=np.int64), np.array(self.before, dtype=np.int64), self.note)


_DROPPED = "the texture coordinates are dropped (the mesh is read without them)"


def vertex_uv(texture: TextureLines, faces: IntArray, face_lines: IntArray, counts: IntArray, flines: IntArray,
              n: int, path: str) -> tuple[FloatArray | None, str | None]:
    """One texture coordinate per vertex from the corners' texture indices.

    Parameters
    ----------
    texture : tuple
        ``(uvt (k, 2), vt lines (k,), texture index per corner (0: none),
        vt count before each face line or None, note or None)``.
    faces : (m, 3) int64 array
        The resolved, fan-triangulated vertex corners.
    face_lines : (m,) int64 array
        Line of each triangle.
    counts, flines : (p,) int64 arrays
        Corners and line of each ``f`` line.
    n : int
        Number of vertices.
    path : str

    Returns
    -------
    uv : (n, 2) float64 array or None
        (0, 0) for vertices that no face uses.
    note : str or None
        Why there are none, if the file has texture coordinates.
    """
    uvt, vt_lines, tex, before, note = texture
    if note is not None:
        return None, note
    if not tex.any():
        return None, None  # 'vt' lines that no face uses: nothing to keep, nothing lost
    where = display_path(path)
    line_of = np.repeat(flines, counts)
    corner_no = np.arange(len(tex)) - np.repeat(np.cumsum(counts) - counts, counts) + 1
    if not tex.all():
        k = int(np.flatnonzero(tex == 0)[0])
        return None, (f"{where}:{line_of[k]}: corner {corner_no[k]} has no texture index ('f a/t ...') while "
                      f"other corners have one; {_DROPPED}")
    limit = np.full(len(tex), len(uvt)) if before is None else np.where(tex < 0, np.repeat(before, counts),
                                                                         len(uvt))
    resolved = np.where(tex < 0, limit + tex, tex - 1)
    bad = (resolved < 0) | (resolved >= limit)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        return None, (f"{where}:{line_of[k]}: corner {corner_no[k]} refers to texture coordinate {tex[k]}, "
                      f"but {'only ' * bool(tex[k] < 0)}{limit[k]} 'vt' lines "
                      f"{'precede it' if tex[k] < 0 else 'are in the file'}; {_DROPPED}")
    tex_faces, _ = triangulate_corners(resolved, counts, flines)
    tex = tex_faces.ravel()
    used_vt = np.zeros(len(uvt), bool)
    used_vt[tex] = True
    bad = used_vt & ~(np.abs(uvt) <= MAX_COORDINATE).all(axis=1)  # NaN compares False
    if bad.any():
        t = int(np.flatnonzero(bad)[0])
        return None, (f"{where}:{vt_lines[t]}: texture coordinate {t + 1} is ({uvt[t, 0]:g}, {uvt[t, 1]:g}), "
                      f"expected finite numbers; {_DROPPED}")
    vertex = faces.ravel()
    chosen = np.zeros(n, np.int64)
    chosen[vertex] = tex  # one of each vertex's texture indices: their values agree unless there is a seam
    differ = np.flatnonzero(chosen[vertex] != tex)
    used = np.zeros(n, bool)
    used[vertex] = True
    uv = np.zeros((n, 2))
    uv[used] = uvt[chosen[used]]
    if len(differ) and (uvt[chosen[vertex[differ]]] != uvt[tex[differ]]).any():
        values = uvt[tex]
        used, first = np.unique(vertex, return_index=True)
        uv[used] = values[first]
        seam = np.flatnonzero((uv[vertex] != values).any(axis=1))
        k = int(seam[0])  # the first corner, in the file's order, that disagrees with an earlier one
        v = int(vertex[k])
        j = int(first[np.searchsorted(used, v)])
        a, b = tex_faces.ravel()[j], tex_faces.ravel()[k]
        return None, (f"{where}:{face_lines[k // 3]}: vertex {v + 1} has texture coordinate {b + 1} "
                      f"({uvt[b, 0]:g}, {uvt[b, 1]:g}) here but {a + 1} ({uvt[a, 0]:g}, {uvt[a, 1]:g}) at line "
                      f"{face_lines[j // 3]} (a texture seam): one texture coordinate per vertex is needed, since "
                      f"poses move vertices; {_DROPPED}")
    return uv, None


_AXES = ("x", "y", "z", "w")


def _vertex(parts: list[bytes], path: str, number: int, vertex: int) -> list[float]:
    values: list[float] = []
    for i, tok in enumerate(parts[1:]):
        axis = _AXES[i] if i < len(_AXES) else f"value {i + 1}"
        values.append(_number(tok, path, number, f"a number for the {axis} coordinate"))
    if len(values) < 2:
        found = "only 1 coordinate" if values else "no coordinates"
        raise ParseError(f"vertex has {found}, expected at least 2 numbers ('v x y [z]')", path, number)
    row = values + [0.0] * (3 - len(values))
    if not all(abs(value) <= MAX_COORDINATE for value in row):  # NaN compares False; w, colours too
        bad_vertex(row, vertex, path, number)
    return row[:3]


def _number(tok: bytes, path: str, number: int, what: str) -> float:
    try:
        if b"_" in tok:
            raise ValueError
        return float(tok)
    except ValueError:
        raise ParseError(f"expected {what}, found {_show(tok)}", path, number) from None


def _corner(tok: bytes, path: str, number: int, i: int) -> int:
    head = tok.split(b"/", 1)[0]
    if tok == b"\\":
        raise ParseError(
            f"found '\\' at corner {i}: line continuations are not supported, expected all the "
            f"face's vertex indices on one line",
            path,
            number,
        )
    try:
        if b"_" in head:
            raise ValueError
        index = int(head)
    except ValueError:
        raise ParseError(
            f"expected an integer vertex index for corner {i} ('f a b c' or 'f a/t/n ...'), "
            f"found {_show(tok)}",
            path,
            number,
        ) from None
    if not -(2**63) < index < 2**63:  # smaller ones are range-checked with the others
        raise FaceIndexError(
            f"corner {i} refers to vertex {head.decode()}, beyond the limit of "
            f"{textio.MAX_VERTICES} vertices (expected 1..n or -n..-1, n the number of vertices)",
            path,
            number,
        )
    return index


def _show(tok: bytes) -> str:
    text = tok.decode("utf-8", "replace")
    return repr(text if len(text) <= 40 else text[:37] + "...")


def bad_vertex(row: list[float], vertex: int, path: str, number: int) -> NoReturn:
    """Raise the :class:`ParseError` of vertex ``vertex`` (1-based), whose ``row`` is not finite or too large."""
    raise ParseError(
        f"vertex {vertex} has {coordinate_problem(row)} ({', '.join(map(str, row))}), "
        f"expected finite numbers of magnitude at most {MAX_COORDINATE:g}",
        path,
        number,
    )


def resolve_corners(corners: IntArray, counts: IntArray, flines: IntArray, nv_before: IntArray | None, n: int,
                    path: str) -> IntArray:
    """0-based vertex indices from OBJ's 1-based and negative (relative) ones."""
    line_of = np.repeat(flines, counts)
    corner_no = np.arange(len(corners)) - np.repeat(np.cumsum(counts) - counts, counts) + 1
    if nv_before is None:
        resolved = corners - 1
        limit = np.full(len(corners), n)
    else:
        before = np.repeat(nv_before, counts)
        resolved = np.where(corners < 0, before + corners, corners - 1)
        limit = np.where(corners < 0, before, n)
    bad = (corners == 0) | (resolved < 0) | (resolved >= limit)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])  # the first problem in the file
        if corners[k] == 0:
            msg = (
                f"corner {corner_no[k]} has vertex index 0, expected 1..{n} (or -1 and below, "
                f"counting back from the last vertex): OBJ indices start at 1"
            )
        elif corners[k] < 0:
            expect = f"expected -1..-{limit[k]}" if limit[k] else "expected 'v' lines before it"
            msg = (
                f"corner {corner_no[k]} has relative index {corners[k]}, but only {limit[k]} "
                f"vertices precede this line ({expect})"
            )
        else:
            msg = (
                f"corner {corner_no[k]} refers to vertex {corners[k]}, but the file has {n} "
                f"vertices (expected 1..{n})"
            )
        raise FaceIndexError(msg, path, int(line_of[k]))
    return resolved


def triangulate_corners(corners: IntArray, counts: IntArray, flines: IntArray) -> tuple[IntArray, IntArray]:
    """Fan-triangulate polygons; triangles keep the order of their lines."""
    if len(counts) == 0:
        return np.zeros((0, 3), np.int64), np.zeros(0, np.int64)
    offsets = np.cumsum(counts) - counts
    fans = counts - 2
    owner = np.repeat(np.arange(len(counts)), fans)
    k = np.arange(len(owner)) - np.repeat(np.cumsum(fans) - fans, fans)
    base = offsets[owner]
    faces = np.stack([corners[base], corners[base + k + 1], corners[base + k + 2]], axis=1)
    return np.ascontiguousarray(faces), flines[owner]

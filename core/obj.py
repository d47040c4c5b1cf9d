"""Wavefront OBJ reading and writing for 2D triangle meshes.

``v`` and ``f`` lines carry the mesh; ``vt`` lines and the texture index of
``f v/vt`` and ``f v/vt/vn`` corners carry texture coordinates; ``mtllib``
and ``usemtl`` name the image (the material's ``map_Kd`` in the ``.mtl``
file, see :mod:`core.mtl`). Every other line (``vn``, ``o``, ``g``, ``s``,
comments, blank lines, unknown keywords) is ignored, as in the report's
section 2. ``#`` starts a comment anywhere on a line.

Texture coordinates are optional and never stop a mesh from loading: the
mesh keeps one texture coordinate per vertex (``Mesh.uv``), taken from the
corners that use the vertex (the position index is the vertex; the texture
index may differ). Anything that makes them unusable, a vertex given two
different ``vt`` (a texture seam), a texture index that is missing on some
corners, out of range or not a number, a ``vt`` that is not two finite
numbers, drops them all with an :class:`InputWarning` naming ``path:line``
and what was wrong; the geometry is read as always. A seam cannot be kept
because poses and animations give one position per vertex: splitting the
vertex would change the mesh that the poses refer to.

Two parsers give the same result. The fast one classifies lines and
converts numbers with numpy on the whole file at once; whenever it meets
anything it does not handle (mixed polygon sizes, relative indices, a line
it cannot convert), the exact line-by-line parser takes over, so every error
still names its line.

This module reads, with the fast parser; the line-by-line parser is
:mod:`core.objlines`, the writing :mod:`core.objwrite` (:func:`format_obj`,
:func:`write_obj`, :func:`write_mesh`, :class:`ObjFrames`, importable from
here too) and the materials :mod:`core.mtl`.
"""

from __future__ import annotations

import io
import os
import warnings
from typing import Literal, cast, overload

import numpy as np

from . import textio
from .arraytypes import AnyArray, BoolArray, FloatArray, IntArray
from .errors import EmptyFileError, InputWarning, LimitError, display_path
from .mesh import Mesh, check_start_triangles, first_bad_row, mesh_scale
from .mtl import MaterialRefs, image_of, material_refs
from .objlines import (ParsedObj, TextureLines, bad_vertex, parse_lines, resolve_corners, triangulate_corners,
                       vertex_uv)
from .objwrite import ObjFrames, format_obj, write_mesh, write_obj
from .textio import UInt8Array, as_path, read_bytes, to_text

__all__ = ["read_mesh", "parse_obj", "parse_obj_data", "ObjData", "format_obj", "write_obj", "write_mesh", "ObjFrames",
           "LOADTXT_ONLY_BLANKS"]

_SPACE, _TAB, _NL, _HASH, _SLASH = 32, 9, 10, 35, 47
_VT, _FF = 11, 12  # vertical tab, form feed: whitespace to bytes.split() (9..12 are TAB, LF, VT, FF)


class ObjData:
    """Raw content of an OBJ file before it becomes a :class:`Mesh`.

    Attributes
    ----------
    coords : (n, 3) float64 array
        x, y, z of every ``v`` line (z = 0 where absent).
    vertex_lines : (n,) int64 array
        1-based line of each vertex.
    faces : (m, 3) int64 array
        0-based, resolved and range-checked triangle corners.
    face_lines : (m,) int64 array
        1-based line of each triangle's ``f`` line.
    n_polygons : int
        How many ``f`` lines had more than three corners (fan-triangulated).
    uv : (n, 2) float64 array or None
        Texture coordinates per vertex, None without usable ones.
    uv_note : str or None
        Why the file's texture coordinates were dropped (``path:line: ...``).
    materials : MaterialRefs or None
        The file's ``mtllib`` and ``usemtl`` lines.
    """

    def __init__(self, coords: FloatArray, vertex_lines: IntArray, faces: IntArray, face_lines: IntArray,
                 n_polygons: int, uv: FloatArray | None = None, uv_note: str | None = None,
                 materials: MaterialRefs | None = None) -> None:
        self.coords = coords
        self.vertex_lines = vertex_lines
        self.faces = faces
        self.face_lines = face_lines
        self.n_polygons = n_polygons
        self.uv = uv
        self.uv_note = uv_note
        self.materials = materials


def read_mesh(path: str | os.PathLike[str]) -> Mesh:
    """Read a triangle mesh from an OBJ file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    Mesh
        ``vertices`` (n, 2) float64 (z dropped), ``faces`` (m, 3) int64;
        ``uv`` (n, 2) float64 or None, ``image`` (the ``map_Kd`` of the
        material the faces use, resolved against the ``.mtl`` file's folder)
        or None.

    Raises
    ------
    InputError
        Any problem with the file; the message starts with ``path:line:``.

    Warns
    -----
    InputWarning
        Polygons triangulated, z not flat, vertices used by no face,
        texture coordinates dropped (see the module's text), a material or
        image of a textured mesh that cannot be found.
    """
    path = as_path(path)
    return parse_obj(read_bytes(path), path)


@overload
def parse_obj(data: bytes | str, path: str = ..., require_faces: Literal[True] = ...) -> Mesh: ...
@overload
def parse_obj(data: bytes | str, path: str, require_faces: Literal[False]) -> ObjData: ...
@overload
def parse_obj(data: bytes | str, path: str = ..., *, require_faces: Literal[False]) -> ObjData: ...
@overload
def parse_obj(data: bytes | str, path: str = ..., require_faces: bool = ...) -> Mesh | ObjData: ...
def parse_obj(data: bytes | str, path: str = "<string>", require_faces: bool = True) -> Mesh | ObjData:
    """Parse OBJ text into a :class:`Mesh`.

    Parameters
    ----------
    data : bytes or str
        The file's content.
    path : str
        Name used in messages.
    require_faces : bool
        If False, a file with vertices only is accepted (for poses) and an
        :class:`ObjData` is returned instead of a mesh.

    Returns
    -------
    Mesh, or ObjData if ``require_faces`` is False
        ``.mtl`` files are looked for beside ``path``.
    """
    raw = parse_obj_data(data, path)
    if not require_faces:
        return raw
    if len(raw.faces) == 0:
        raise EmptyFileError(
            f"no faces: expected 'f' lines with three or more vertex indices "
            f"(found {len(raw.coords)} vertices and no faces)",
            path,
        )
    notes: list[str] = []
    where = display_path(path)
    if raw.n_polygons:
        notes.append(f"{where}: triangulated {raw.n_polygons} polygons with more than three corners")
    V = np.ascontiguousarray(raw.coords[:, :2])
    z = raw.coords[:, 2]
    if np.ptp(z) > 1e-6 * mesh_scale(V):
        notes.append(
            f"{where}: z varies by {np.ptp(z):.3g} ({100 * np.ptp(z) / mesh_scale(V):.2g}% of the "
            f"mesh size); the mesh is projected onto the xy plane"
        )
    check_start_triangles(V, raw.faces, path, raw.face_lines)
    used = np.zeros(len(V), bool)
    used[raw.faces.ravel()] = True
    if not used.all():
        first = int(np.flatnonzero(~used)[0])
        notes.append(
            f"{where}:{raw.vertex_lines[first]}: {int((~used).sum())} vertices are used by no face "
            f"(first: vertex {first + 1}); they follow the linear path"
        )
    if raw.uv_note is not None:
        notes.append(raw.uv_note)
    image = None
    if raw.uv is not None and raw.materials is not None:
        image, note = image_of(raw.materials, path)
        if note is not None:
            notes.append(note)
    for note in notes:
        warnings.warn(note, InputWarning, stacklevel=3)
    return Mesh(V, raw.faces, path, raw.face_lines, tuple(notes), uv=raw.uv, image=image)


def parse_obj_data(data: bytes | str, path: str = "<string>") -> ObjData:
    """Parse the ``v`` and ``f`` lines of OBJ text.

    Parameters
    ----------
    data : bytes or str
    path : str

    Returns
    -------
    ObjData

    Raises
    ------
    InputError
    """
    buf = to_text(data, path)
    _check_counts(buf, path)
    fast = _parse_fast(buf)
    if fast is None:
        fast = _parse_slow(buf[:-1].split(b"\n"), path)
    coords, vlines, corners, counts, flines, nv_before, texture, materials = fast
    if len(coords) == 0:
        raise EmptyFileError("no vertices: expected 'v x y [z]' lines", path)
    if len(coords) > textio.MAX_VERTICES:
        raise LimitError(f"{len(coords)} vertices, more than the limit of {textio.MAX_VERTICES}", path)
    triangles = int(np.sum(counts - 2))  # before the arrays of every corner and triangle are made
    if triangles > textio.MAX_FACES:
        raise LimitError(f"{triangles} triangles, more than the limit of {textio.MAX_FACES}", path)
    _check_finite(coords, vlines, path)
    corners = resolve_corners(corners, counts, flines, nv_before, len(coords), path)
    faces, face_lines = triangulate_corners(corners, counts, flines)
    uv, uv_note = (None, None) if texture is None else vertex_uv(texture, faces, face_lines, counts, flines,
                                                                              len(coords), path)
    return ObjData(coords, vlines, faces, face_lines, int(np.count_nonzero(counts > 3)), uv, uv_note, materials)



def _parse_slow(lines: list[bytes], path: str) -> ParsedObj:
    """The exact line-by-line parser, for what the fast one does not handle (:func:`core.objlines.parse_lines`)."""
    return parse_lines(lines, path)


def _check_counts(buf: bytes, path: str) -> None:
    """Refuse too many ``v`` or ``f`` lines before converting any number.

    Counts the lines that start with the keyword and a blank, indented or
    not (see :func:`core.textio.line_heads`), only if the file has more
    lines than a limit; each such ``f`` line gives at least one triangle.
    """
    lines = buf.count(b"\n")  # one fast pass; most files stop here
    if lines <= min(textio.MAX_VERTICES, textio.MAX_FACES):
        return
    counts = {b"v": 0, b"f": 0}
    for head, after in textio.line_heads(buf):
        keyword = textio.BLANK[after]
        for key in counts:
            counts[key] += int(np.count_nonzero((head == key[0]) & keyword))
    for key, limit, what in ((b"v", textio.MAX_VERTICES, "vertices"), (b"f", textio.MAX_FACES, "triangles")):
        if counts[key] > limit:
            raise LimitError(
                f"{counts[key]} '{key.decode()}' lines, more than the limit of {limit} {what}; "
                f"refused before reading the numbers",
                path,
            )


def _line_table(buf: bytes) -> tuple[UInt8Array, IntArray, IntArray, UInt8Array, UInt8Array]:
    """Start, end and the first two bytes of every line of ``buf``."""
    arr = np.frombuffer(buf, np.uint8)
    ends = np.flatnonzero(arr == _NL)
    starts = np.concatenate([[0], ends[:-1] + 1])
    return arr, starts, ends, arr[starts], arr[np.minimum(starts + 1, len(arr) - 1)]


#: Bytes that np.loadtxt splits on but bytes.split() does not (file, group,
#: record and unit separators); a file with any of them is left to the
#: exact parser, which refuses them inside numbers.
LOADTXT_ONLY_BLANKS = (b"\x1c", b"\x1d", b"\x1e", b"\x1f")


def _parse_fast(buf: bytes) -> ParsedObj | None:
    """Whole-file numpy parser; None where the exact parser must decide."""
    if any(c in buf for c in LOADTXT_ONLY_BLANKS):
        return None
    arr, starts, ends, first, second = _line_table(buf)
    sep = (second == _SPACE) | (second == _TAB)
    is_v = (first == ord("v")) & sep
    is_f = (first == ord("f")) & sep
    bare = ((first == ord("v")) | (first == ord("f"))) & ~sep & ~_is_word(second)
    indented = ((first == _SPACE) | (first == _TAB) | (first == _VT) | (first == _FF)) & (ends - starts > 1)
    if bare.any() or indented.any():
        return None
    line_no = np.arange(1, len(starts) + 1)
    is_vt = (first == ord("v")) & (second == ord("t"))
    has_vt = bool(is_vt.any())  # files without texture coordinates pay for this test only
    try:
        coords = _load_block(arr, starts, ends, is_v, np.float64)
        both = _faces_with_texture(arr, starts, ends, is_f) if has_vt else None
        table = both[0] if both is not None else _load_block(arr, starts, ends, is_f, np.int64, slashes=True)
    except ValueError:
        return None
    if coords is None or table is None:
        return None
    if coords.shape[1] < 2 or (table.size and table.shape[1] < 3):
        return None
    if table.size and table.min() < 0:
        return None  # relative indices: resolved line by line
    if coords.shape[1] > 3 and first_bad_row(coords) is not None:
        return None  # a bad w or colour: named with its line by the exact parser
    texture = None
    if has_vt:
        texture = _texture_fast(arr, starts, ends, is_vt, is_f, line_no, table.shape,
                                None if both is None else both[1])
        if texture is None:
            return None
    coords = _xyz(coords)
    vlines = line_no[is_v]
    flines = line_no[is_f]
    counts = np.full(len(flines), table.shape[1] if table.size else 3, dtype=np.int64)
    # mtllib and usemtl lines: looked for only if some line starts with their first letter
    materials = material_refs(buf) if np.any((first == ord("m")) | (first == ord("u"))) else None
    return coords, vlines, table.ravel(), counts, flines, None, texture, materials


#: Bytes that separate corners: TAB, LF, VT, FF and space.
_BLANK_OR_LF = np.zeros(256, bool)
_BLANK_OR_LF[[_TAB, _NL, _VT, _FF, _SPACE]] = True


def _faces_with_texture(arr: UInt8Array, starts: IntArray, ends: IntArray,
                        keep: BoolArray) -> tuple[IntArray, IntArray] | None:
    """Vertex and texture indices of face lines whose every corner is ``a/b`` (or every one ``a/b/c``).

    One pass for both: the slashes become blanks and the lines are read as
    one table, once the layout is checked (no comment, no empty field,
    the same number of slashes in every corner, a slash in every corner).

    Returns
    -------
    (positions, texture) : two (m, k) int64 arrays, or None
        None for any other layout (each field is then read on its own).
    """
    if not keep.any():
        return None
    block = arr[np.repeat(keep, ends - starts + 1)]
    block[np.cumsum(np.concatenate([[0], (ends - starts + 1)[keep][:-1]]))] = _SPACE
    slash = np.flatnonzero(block == _SLASH)
    if not len(slash) or np.any(block == _HASH):
        return None
    blank = _BLANK_OR_LF[block]
    around = np.concatenate([slash - 1, slash + 1])  # inside the block: it starts with a blank, ends with LF
    if np.any(blank[around] | (block[around] == _SLASH)):
        return None  # an empty field: 'a//c', 'a/', '/b'
    ws = np.flatnonzero(blank)
    _, first = _runs(np.searchsorted(ws, slash))  # the blank after a slash names its corner
    per = np.diff(np.append(first, len(slash)))
    k = int(per[0])
    if k not in (1, 2) or np.any(per != k):
        return None
    block[slash] = _SPACE
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = np.loadtxt(io.BytesIO(block.tobytes()), dtype=np.int64, ndmin=2)
    except (ValueError, OverflowError):
        return None
    rows = int(keep.sum())
    if len(table) != rows or table.shape[1] % (k + 1) or len(first) != rows * (table.shape[1] // (k + 1)):
        return None  # a corner without a slash
    return np.ascontiguousarray(table[:, 0::k + 1]), np.ascontiguousarray(table[:, 1::k + 1])


def _texture_fast(arr: UInt8Array, starts: IntArray, ends: IntArray, is_vt: BoolArray, is_f: BoolArray,
                  line_no: IntArray, shape: tuple[int, ...], tex: IntArray | None = None) -> TextureLines | None:
    """``(uvt, vt lines, texture corners, None, None)`` of whole-file numpy parsing, or None.

    None (the exact parser decides) for anything but ``vt u v [w]`` lines
    and faces whose every corner has a positive texture index. ``tex``:
    the texture indices if already read (:func:`_faces_with_texture`).
    """
    third = arr[np.minimum(starts + 2, len(arr) - 1)]
    sep = (third == _SPACE) | (third == _TAB)
    if np.any(is_vt & ~sep & ~_is_word(third)):
        return None  # 'vt' alone, or followed by another blank
    is_vt = is_vt & sep
    if int(is_vt.sum()) > textio.MAX_VERTICES:
        return None
    try:
        uvt = _load_block(arr, starts, ends, is_vt, np.float64, keyword=2)
        if tex is None:
            tex = _load_block(arr, starts, ends, is_f, np.int64, texture=True)
    except (ValueError, OverflowError):
        return None
    if uvt is None or tex is None or uvt.shape[1] < 2 or tex.shape != shape:
        return None
    if tex.size and tex.min() <= 0:
        return None  # relative indices or 0: line by line
    return uvt[:, :2].copy(), line_no[is_vt], tex.ravel(), None, None


def _is_word(b: UInt8Array) -> BoolArray:
    return cast(BoolArray, ((b >= ord("a")) & (b <= ord("z"))) | ((b >= ord("A")) & (b <= ord("Z"))) | (
        (b >= ord("0")) & (b <= ord("9"))) | (b == ord("_")))


def _load_block(arr: UInt8Array, starts: IntArray, ends: IntArray, keep: BoolArray, dtype: type[np.generic],
                slashes: bool = False, keyword: int = 1, texture: bool = False) -> AnyArray | None:
    """Numbers of the selected lines (keyword of ``keyword`` bytes blanked) as a 2D array.

    ``slashes``: each corner's vertex index (``a`` of ``a/b/c``);
    ``texture``: each corner's texture index (``b``) instead.
    """
    if not keep.any():
        return np.zeros((0, 3), dtype)
    block = arr[np.repeat(keep, ends - starts + 1)]
    kw = np.cumsum(np.concatenate([[0], (ends - starts + 1)[keep][:-1]]))
    block[kw] = _SPACE
    if keyword == 2:
        block[kw + 1] = _SPACE
    if texture:
        _keep_texture_index(block)
    elif slashes and not _blank_after_slash(block):
        return None  # a corner without its vertex index ('f /1 ...'): an error
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        table = np.loadtxt(io.BytesIO(block.tobytes()), dtype=dtype, ndmin=2, comments="#")
    if len(table) != int(keep.sum()):
        return None  # a line that was only a comment after its keyword
    return table


def _blank_after_slash(block: UInt8Array) -> bool:
    """Replace ``/b/c`` after each face index by spaces, in place.

    Returns False, leaving the block as it is, if a token starts with a
    slash (a corner without its vertex index).
    """
    slash = np.flatnonzero(block == _SLASH)
    if not len(slash):
        return True
    before = block[slash - 1]  # never negative: a keyword byte starts the block
    if np.any(((before >= _TAB) & (before <= _FF)) | (before == _SPACE)):
        return False
    ws = np.flatnonzero(((block >= _TAB) & (block <= _FF)) | (block == _SPACE) | (block == _HASH))
    stop, first = _runs(ws[np.searchsorted(ws, slash)])
    edges = np.zeros(len(block), np.int8)  # +1 at a token's first slash, -1 at its end
    edges[slash[first]] = 1
    edges[stop] = -1
    block[np.cumsum(edges, dtype=np.int8) > 0] = _SPACE
    return True


def _runs(values: IntArray) -> tuple[IntArray, IntArray]:
    """The distinct values of a sorted array and where each first occurs (``np.unique`` without its sort)."""
    first = np.flatnonzero(np.concatenate([[True], values[1:] != values[:-1]]))
    return values[first], first


def _keep_texture_index(block: UInt8Array) -> None:
    """Blank everything of each corner but its texture index (``b`` of ``a/b`` or ``a/b/c``), in place.

    A corner without one (``a``, ``a//c``) is left empty, so its line has
    fewer numbers than corners.
    """
    sep = ((block >= _TAB) & (block <= _FF)) | (block == _SPACE) | (block == _HASH)
    slash = np.flatnonzero(block == _SLASH)
    if len(slash):
        ws = np.flatnonzero(sep)
        end = ws[np.searchsorted(ws, slash)]  # the blank after each slash's corner (every line ends with LF)
        stop, first = _runs(end)  # per corner with a slash: its end, its first slash
        upto = stop.copy()
        nxt = first + 1
        second = nxt < len(slash)
        second[second] = end[nxt[second]] == stop[second]
        upto[second] = slash[nxt[second]]
        edges = np.zeros(len(block) + 1, np.int8)  # +1 after the first slash, -1 at the second or the end
        edges[slash[first] + 1] += 1
        edges[upto] -= 1
        sep |= np.cumsum(edges[:-1], dtype=np.int8) > 0
    block[~sep] = _SPACE


def _xyz(table: FloatArray) -> FloatArray:
    out = np.zeros((len(table), 3))
    k = min(table.shape[1], 3)
    out[:, :k] = table[:, :k]
    return out


def _check_finite(coords: FloatArray, vlines: IntArray, path: str) -> None:
    i = first_bad_row(coords)
    if i is not None:
        bad_vertex(coords[i].tolist(), i + 1, path, int(vlines[i]))

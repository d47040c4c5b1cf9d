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

:func:`format_obj` / :func:`write_obj` write what :func:`read_mesh` reads:
``#`` comment lines, then ``v x y 0`` per vertex, then ``f a b c``
(1-based) per triangle.
"""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from .errors import ArrayError, EmptyFileError, FaceIndexError, InputWarning, LimitError, ParseError, display_path
from .mesh import (
    MAX_COORDINATE,
    Mesh,
    as_faces,
    as_vertices,
    check_start_triangles,
    coordinate_problem,
    first_bad_row,
    mesh_scale,
)
from . import textio
from .mtl import MATERIAL, MaterialRefs, format_mtl, image_of, material_refs, mtl_path_for
from .textio import as_path, comment_lines, join_lines, read_bytes, to_text, write_text, xy_lines

__all__ = ["read_mesh", "parse_obj", "format_obj", "write_obj", "ObjFrames", "ObjData"]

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

    def __init__(self, coords, vertex_lines, faces, face_lines, n_polygons, uv=None, uv_note=None,
                 materials=None):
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
    notes = []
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
    corners = _resolve(corners, counts, flines, nv_before, len(coords), path)
    faces, face_lines = _triangulate(corners, counts, flines)
    uv, uv_note = (None, None) if texture is None else _vertex_uv(texture, faces, face_lines, counts, flines,
                                                                              len(coords), path)
    return ObjData(coords, vlines, faces, face_lines, int(np.count_nonzero(counts > 3)), uv, uv_note, materials)


class ObjFrames:
    """OBJ text of many poses of one mesh: the faces are checked and formatted once.

    Parameters
    ----------
    F : (m, 3) int array_like
        0-based triangle corners, written 1-based as ``f a b c``.
    n : int
        Number of vertices of every pose.
    uv : (n, 2) float64 array_like, optional
        Texture coordinates per vertex, written as ``vt u v`` (one per
        vertex, in vertex order) with faces ``f a/a b/b c/c``.
    mtllib : str, optional
        An MTL file name (see :mod:`core.mtl`) written as ``mtllib NAME``,
        with ``usemtl`` of its material before the faces.

    Raises
    ------
    ArrayError
        ``F`` or ``uv`` invalid (see :func:`core.mesh.as_faces`,
        :func:`core.mesh.as_vertices`), an ``mtllib`` that is not one line.

    Examples
    --------
    >>> frames = ObjFrames(mesh.faces, mesh.n_vertices)    # doctest: +SKIP
    >>> text = frames.format(X, comments="frame 3")         # doctest: +SKIP
    """

    def __init__(self, F: ArrayLike, n: int, uv: ArrayLike | None = None, mtllib: str | None = None):
        self.n = int(n)
        F1 = (as_faces(F, self.n) + 1).tolist()
        self.uv = None if uv is None else as_vertices(uv, "uv", n=self.n)
        if mtllib is not None and (not isinstance(mtllib, str) or not mtllib.strip()
                                   or any(c in mtllib for c in "#\n\r\0")):
            raise ArrayError(f"mtllib must be a file name on one line without '#', got {mtllib!r}")
        self._head = [] if mtllib is None else [f"mtllib {mtllib}"]
        self._use = [] if mtllib is None else [f"usemtl {MATERIAL}"]
        if self.uv is None:
            faces = [f"f {a} {b} {c}" for a, b, c in F1]
        else:
            faces = [f"f {a}/{a} {b}/{b} {c}/{c}" for a, b, c in F1]
        self._faces = join_lines(self._use + faces)

    def format(self, V: ArrayLike, comments: str | Iterable[str] = (), precision: int | None = None) -> str:
        """The OBJ text of pose V (see :func:`format_obj`)."""
        V = as_vertices(V, n=self.n)
        lines = comment_lines(comments) + self._head + [f"v {xy} 0" for xy in xy_lines(V, precision)]
        if self.uv is not None:
            lines += [f"vt {uv}" for uv in xy_lines(self.uv, precision)]
        return join_lines(lines) + self._faces

    def write(self, path: str | os.PathLike[str], V: ArrayLike, comments: str | Iterable[str] = (),
              precision: int | None = None) -> None:
        """Write pose V as an OBJ file (see :func:`write_obj`)."""
        write_text(path, self.format(V, comments, precision))


def format_obj(V: ArrayLike, F: ArrayLike, comments: str | Iterable[str] = (),
               precision: int | None = None, uv: ArrayLike | None = None, mtllib: str | None = None) -> str:
    """The OBJ text of a 2D triangle mesh, as :func:`read_mesh` reads it.

    Parameters
    ----------
    V : (n, 2) float64 array_like
        Vertex positions, written as ``v x y 0``.
    F : (m, 3) int array_like
        0-based triangle corners, written 1-based as ``f a b c``.
    comments : str or iterable of str
        Header lines, written first as ``# text``.
    precision : int, optional
        None: reading the text gives ``V`` (and ``uv``) bit for bit; N: N
        fixed decimals (see :func:`core.textio.xy_lines`).
    uv : (n, 2) float64 array_like, optional
        Texture coordinates per vertex: ``vt u v`` lines (the i-th is vertex
        i's) and faces ``f a/a b/b c/c``.
    mtllib : str, optional
        Material library to name (``mtllib NAME`` and ``usemtl image``); the
        file itself is :func:`core.mtl.format_mtl`'s.

    Returns
    -------
    str
        The file's text, every line ended by LF.

    Raises
    ------
    ArrayError
        ``V``, ``F`` or ``uv`` invalid (see :func:`core.mesh.as_vertices`,
        :func:`core.mesh.as_faces`), a comment that is not text, or a bad
        ``precision`` or ``mtllib``.
    """
    V = as_vertices(V)
    return ObjFrames(F, len(V), uv, mtllib).format(V, comments, precision)


def write_obj(path: str | os.PathLike[str], V: ArrayLike, F: ArrayLike,
              comments: str | Iterable[str] = (), precision: int | None = None, uv: ArrayLike | None = None,
              image: str | os.PathLike[str] | None = None) -> None:
    """Write a 2D triangle mesh as an OBJ file (UTF-8, LF line ends).

    Not atomic (see :func:`core.textio.write_text`): replacing a file
    safely is the caller's job (the app uses ``app/atomic.py``).

    Parameters
    ----------
    path : str or os.PathLike
    V : (n, 2) float64 array_like
    F : (m, 3) int array_like
        0-based.
    comments : str or iterable of str
    precision : int, optional
        See :func:`format_obj`.
    uv : (n, 2) float64 array_like, optional
        Texture coordinates per vertex (see :func:`format_obj`).
    image : str or os.PathLike, optional
        The image ``uv`` refers to: an MTL file naming it is written beside
        (``path`` with suffix ``.mtl``, see :func:`core.mtl.mtl_path_for`)
        and named by the OBJ. Needs ``uv``.

    Raises
    ------
    ArrayError
        As :func:`format_obj`, or ``image`` without ``uv``; nothing is
        written then.
    OSError
        The file cannot be written.
    """
    if image is not None and uv is None:
        raise ArrayError("an image needs texture coordinates: give uv too")
    mtl = None if image is None else mtl_path_for(path)
    text = format_obj(V, F, comments, precision, uv, None if mtl is None else mtl.name)
    if mtl is not None:
        write_text(mtl, format_mtl(image, mtl))
    write_text(path, text)


def _check_counts(buf, path):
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


def _line_table(buf):
    """Start, end and the first two bytes of every line of ``buf``."""
    arr = np.frombuffer(buf, np.uint8)
    ends = np.flatnonzero(arr == _NL)
    starts = np.concatenate([[0], ends[:-1] + 1])
    return arr, starts, ends, arr[starts], arr[np.minimum(starts + 1, len(arr) - 1)]


#: Bytes that np.loadtxt splits on but bytes.split() does not (file, group,
#: record and unit separators); a file with any of them is left to the
#: exact parser, which refuses them inside numbers.
LOADTXT_ONLY_BLANKS = (b"\x1c", b"\x1d", b"\x1e", b"\x1f")


def _parse_fast(buf):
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


def _faces_with_texture(arr, starts, ends, keep):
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


def _texture_fast(arr, starts, ends, is_vt, is_f, line_no, shape, tex=None):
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


def _is_word(b):
    return ((b >= ord("a")) & (b <= ord("z"))) | ((b >= ord("A")) & (b <= ord("Z"))) | (
        (b >= ord("0")) & (b <= ord("9"))) | (b == ord("_"))


def _load_block(arr, starts, ends, keep, dtype, slashes=False, keyword=1, texture=False):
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


def _blank_after_slash(block):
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


def _runs(values):
    """The distinct values of a sorted array and where each first occurs (``np.unique`` without its sort)."""
    first = np.flatnonzero(np.concatenate([[True], values[1:] != values[:-1]]))
    return values[first], first


def _keep_texture_index(block):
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


def _xyz(table):
    out = np.zeros((len(table), 3))
    k = min(table.shape[1], 3)
    out[:, :k] = table[:, :k]
    return out


def _parse_slow(lines, path):
    """Exact line-by-line parser: every problem is reported with its line."""
    coords, vlines = [], []
    corners, counts, flines, nv_before = [], [], [], []
    tex = _SlowTexture(path)
    materials = []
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


class _SlowTexture:
    """The texture coordinates that the exact parser collects line by line.

    Problems are not errors: the first one is kept as a note, and the
    texture coordinates are then dropped (see the module's text).
    """

    def __init__(self, path):
        self.path = path
        self.uvt, self.lines, self.corners, self.before = [], [], [], []
        self.note = None

    def _problem(self, number, what):
        if self.note is None:
            self.note = f"{display_path(self.path)}:{number}: {what}; {_DROPPED}"

    def add_vt(self, parts, number):
        row = [float("nan"), float("nan")]
        values = []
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

    def add_face(self, parts, number):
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

    def result(self):
        """``(uvt, vt lines, texture corners, texture coordinates before each face, note)``, or None."""
        if not self.uvt:
            return None
        return (np.array(self.uvt, dtype=np.float64).reshape(-1, 2), np.array(self.lines, dtype=np.int64),
                np.array(self.corners, dtype=np.int64), np.array(self.before, dtype=np.int64), self.note)


_DROPPED = "the texture coordinates are dropped (the mesh is read without them)"


def _vertex_uv(texture, faces, face_lines, counts, flines, n, path):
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
    tex_faces, _ = _triangulate(resolved, counts, flines)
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


def _vertex(parts, path, number, vertex):
    values = []
    for i, tok in enumerate(parts[1:]):
        axis = _AXES[i] if i < len(_AXES) else f"value {i + 1}"
        values.append(_number(tok, path, number, f"a number for the {axis} coordinate"))
    if len(values) < 2:
        found = "only 1 coordinate" if values else "no coordinates"
        raise ParseError(f"vertex has {found}, expected at least 2 numbers ('v x y [z]')", path, number)
    row = values + [0.0] * (3 - len(values))
    if not all(abs(value) <= MAX_COORDINATE for value in row):  # NaN compares False; w, colours too
        _bad_vertex(row, vertex, path, number)
    return row[:3]


def _number(tok, path, number, what):
    try:
        if b"_" in tok:
            raise ValueError
        return float(tok)
    except ValueError:
        raise ParseError(f"expected {what}, found {_show(tok)}", path, number) from None


def _corner(tok, path, number, i):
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


def _show(tok):
    text = tok.decode("utf-8", "replace")
    return repr(text if len(text) <= 40 else text[:37] + "...")


def _check_finite(coords, vlines, path):
    i = first_bad_row(coords)
    if i is not None:
        _bad_vertex(coords[i].tolist(), i + 1, path, int(vlines[i]))


def _bad_vertex(row, vertex, path, number):
    raise ParseError(
        f"vertex {vertex} has {coordinate_problem(row)} ({', '.join(map(str, row))}), "
        f"expected finite numbers of magnitude at most {MAX_COORDINATE:g}",
        path,
        number,
    )


def _resolve(corners, counts, flines, nv_before, n, path):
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


def _triangulate(corners, counts, flines):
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

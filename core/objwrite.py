"""Wavefront OBJ writing for 2D triangle meshes: what :func:`core.obj.read_mesh` reads.

``#`` comment lines, then ``v x y 0`` per vertex (and ``vt u v`` per
vertex with texture coordinates), then ``f a b c`` (1-based) per triangle.
:func:`write_mesh` writes a :class:`core.Mesh` as :func:`core.obj.read_mesh`
gives it; :class:`ObjFrames` formats many poses of one mesh.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

from numpy.typing import ArrayLike

from .errors import ArrayError
from .mesh import Mesh, as_faces, as_vertices
from .mtl import MATERIAL, format_mtl, mtl_path_for
from .textio import comment_lines, join_lines, write_text, xy_lines

__all__ = ["ObjFrames", "format_obj", "write_obj", "write_mesh"]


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
    if mtl is not None and image is not None:  # both or neither
        write_text(mtl, format_mtl(image, mtl))
    write_text(path, text)


def write_mesh(path: str | os.PathLike[str], mesh: Mesh, comments: str | Iterable[str] = (),
               precision: int | None = None) -> None:
    """Write a mesh as an OBJ file: the pair of :func:`core.obj.read_mesh`.

    ``write_mesh(path, read_mesh(other))`` writes a file that reads back as
    the same vertices, faces and texture coordinates (bit for bit with the
    default ``precision``), and, where the mesh names an image, an MTL file
    beside it naming that image (see :func:`write_obj`).

    Parameters
    ----------
    path : str or os.PathLike
    mesh : core.Mesh
        ``vertices`` (n, 2) float64, ``faces`` (m, 3) int64, optional ``uv``
        (n, 2) float64 and ``image``.
    comments : str or iterable of str
        Header lines, written first as ``# text``.
    precision : int, optional
        See :func:`format_obj`.

    Raises
    ------
    ArrayError
        ``mesh`` is not a :class:`core.Mesh`, or as :func:`write_obj`.
    OSError
        The file cannot be written.
    """
    if not isinstance(mesh, Mesh):
        raise ArrayError(f"mesh must be a Mesh (as read_mesh returns it), got {type(mesh).__name__}")
    image = mesh.image if mesh.uv is not None else None
    write_obj(path, mesh.vertices, mesh.faces, comments, precision, uv=mesh.uv, image=image)

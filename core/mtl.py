"""Wavefront MTL: which image a textured OBJ mesh is drawn with.

An OBJ names its material library with ``mtllib FILE.mtl`` and the
material of the faces that follow with ``usemtl NAME``; the ``.mtl`` file
defines ``newmtl NAME`` with the image in ``map_Kd FILE`` (relative to the
``.mtl`` file's folder). This is the convention every OBJ viewer and editor
reads, so a mesh written by ``shapeinterp mesh`` opens textured elsewhere
too. Only ``newmtl`` and ``map_Kd`` are read; colours and other maps are
ignored.

A material that cannot be found never stops a mesh from loading: the mesh
then has no image, and a note says why (issued by the OBJ reader as an
:class:`~core.errors.InputWarning`, only for meshes with texture
coordinates).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

from .errors import InputError, display_path
from .textio import read_bytes, to_text

__all__ = ["MATERIAL", "MaterialRefs", "material_refs", "image_of", "format_mtl", "mtl_path_for", "read_mtl"]

#: Name of the one material that :func:`format_mtl` writes and ``format_obj`` uses.
MATERIAL = "image"

_REF = re.compile(rb"^[ \t]*(mtllib|usemtl)[ \t]+([^#\n]*)", re.MULTILINE)
_MTL = re.compile(rb"^[ \t]*(newmtl|map_Kd)[ \t]+([^#\n]*)", re.MULTILINE)


@dataclass(frozen=True)
class MaterialRefs:
    """The ``mtllib`` and ``usemtl`` lines of an OBJ file.

    Attributes
    ----------
    libraries : tuple of (int, str)
        1-based line and file name of each ``mtllib``.
    used : tuple of (int, str)
        1-based line and material name of each ``usemtl``, in order.
    """

    libraries: tuple[tuple[int, str], ...]
    used: tuple[tuple[int, str], ...]

    @classmethod
    def from_lines(cls, found: list[tuple[str, int, str]]) -> MaterialRefs | None:
        """From ``(keyword, line, value)`` triples; None if there are none with a value."""
        libraries = tuple((line, value) for key, line, value in found if key == "mtllib" and value)
        used = tuple((line, value) for key, line, value in found if key == "usemtl" and value)
        return cls(libraries, used) if libraries or used else None


def _lines(buf: bytes, pattern: re.Pattern[bytes]) -> list[tuple[str, int, str]]:
    """``(keyword, line, value)`` of the lines of ``buf`` that ``pattern`` matches."""
    found = [(m.start(), m.group(1).decode(), m.group(2).decode("utf-8", "replace").strip())
             for m in pattern.finditer(buf)]
    if not found:
        return []
    ends = np.flatnonzero(np.frombuffer(buf, np.uint8) == 10)
    lines = np.searchsorted(ends, [start for start, _, _ in found]) + 1
    return [(key, int(line), value) for (_, key, value), line in zip(found, lines) if value]


def material_refs(buf: bytes) -> MaterialRefs | None:
    """The material lines of OBJ text (LF line ends, see :func:`core.textio.to_text`).

    Parameters
    ----------
    buf : bytes

    Returns
    -------
    MaterialRefs or None
        None if the text has neither ``mtllib`` nor ``usemtl`` (one fast
        search each, so files without materials pay nothing more).
    """
    if b"mtllib" not in buf and b"usemtl" not in buf:
        return None
    return MaterialRefs.from_lines(_lines(buf, _REF))


def read_mtl(path: str | os.PathLike[str]) -> dict[str, str | None]:
    """The image file of each material of an MTL file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    dict of str to (str or None)
        Material name to its ``map_Kd`` as written (relative to the file's
        folder), or None for a material without one; in file order.

    Raises
    ------
    InputError
        The file cannot be read or is not text.
    """
    buf = to_text(read_bytes(path), os.fspath(path))
    images: dict[str, str | None] = {}
    current: str | None = None
    for key, _, value in _lines(buf, _MTL):
        if key == "newmtl":
            current = value
            images.setdefault(current, None)
        elif current is not None and images[current] is None:
            images[current] = _map_file(value)
    return images


def _map_file(value: str) -> str:
    """The file of a ``map_Kd`` value: the last word after options (``-s 1 1 1 file``), else all of it."""
    return value.split()[-1] if value.startswith("-") else value


def _library_path(base: str, name: str) -> str | None:
    """The existing file an ``mtllib`` value names (one name with blanks, or the first of several), or None."""
    for candidate in (name, *name.split()):
        path = os.path.join(base, candidate)
        if os.path.isfile(path):
            return path
    return None


def image_of(refs: MaterialRefs, obj_path: str) -> tuple[str | None, str | None]:
    """The image that a textured OBJ's faces are drawn with.

    Parameters
    ----------
    refs : MaterialRefs
    obj_path : str
        The OBJ file; its libraries are looked for in its folder.

    Returns
    -------
    image : str or None
        The ``map_Kd`` file of the first material the faces use (of the
        first material defined without ``usemtl``), joined to the ``.mtl``
        file's folder.
    note : str or None
        Why there is no image, or that other materials are ignored, as
        ``path:line: ...``.
    """
    where = display_path(obj_path)
    base = os.path.dirname(obj_path) if obj_path != "<string>" else ""
    if not refs.libraries:
        line, name = refs.used[0]
        return None, f"{where}:{line}: material {name!r} is used but no 'mtllib' names its file: no image"
    materials: dict[str, tuple[str, str | None]] = {}
    for line, name in refs.libraries:
        lib = _library_path(base, name)
        if lib is None:
            return None, (f"{where}:{line}: material library {name!r} not found in "
                          f"{display_path(os.path.abspath(base or '.'))}: the mesh has texture coordinates "
                          f"but no image")
        try:
            for material, image in read_mtl(lib).items():
                materials.setdefault(material, (lib, image))
        except InputError as exc:
            return None, f"{where}:{line}: material library unreadable ({exc}): no image"
    names = list(dict.fromkeys(name for _, name in refs.used))
    if not names:
        names = list(materials)[:1]
    if not names:
        return None, f"{where}:{refs.libraries[0][0]}: the material library defines no material: no image"
    line = refs.used[0][0] if refs.used else refs.libraries[0][0]
    if names[0] not in materials or materials[names[0]][1] is None:
        what = "is not defined" if names[0] not in materials else "has no 'map_Kd' image"
        return None, f"{where}:{line}: material {names[0]!r} {what}: no image"
    lib, image = materials[names[0]]
    path = os.path.join(os.path.dirname(lib), cast(str, image))  # not None: refused above
    if not os.path.isfile(path):
        return None, f"{where}:{line}: image {display_path(path)} of material {names[0]!r} not found: no image"
    if len(names) > 1:
        return path, (f"{where}: the faces use {len(names)} materials; all are drawn with the image of the "
                      f"first, {names[0]!r}")
    return path, None


def mtl_path_for(obj_path: str | os.PathLike[str]) -> Path:
    """The ``.mtl`` file written beside an OBJ file: same name, suffix ``.mtl``."""
    return Path(obj_path).with_suffix(".mtl")


def format_mtl(image: str | os.PathLike[str], mtl_path: str | os.PathLike[str]) -> str:
    """The text of an MTL file with one material, :data:`MATERIAL`, drawn with ``image``.

    Parameters
    ----------
    image : str or os.PathLike
        The image file; written relative to the MTL file's folder (``/``
        separators), or absolute where no relative path exists.
    mtl_path : str or os.PathLike
        Where the MTL file will be.

    Returns
    -------
    str
    """
    try:
        rel = os.path.relpath(os.path.abspath(image), os.path.dirname(os.path.abspath(mtl_path)))
    except ValueError:  # another drive
        rel = os.path.abspath(image)
    rel = Path(rel).as_posix()
    return (f"# shapeinterp material: the image of the mesh's texture coordinates (vt)\n"
            f"newmtl {MATERIAL}\nKa 1 1 1\nKd 1 1 1\nmap_Kd {rel}\n")

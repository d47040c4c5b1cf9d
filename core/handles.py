"""The handles of a posing deformer (:mod:`core.deform`): pins and rigid regions, checked.

A handle is a vertex index (a pin) or a sequence of vertex indices (a
region held rigid). Every handle vertex must be used by a triangle and be in
one handle only; a region lies in one component, and two regions may not
share a triangle. Each check names the first bad entry.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Union, cast

import numpy as np

from .arraytypes import BoolArray, IntArray
from .errors import ArrayError
from .options import is_integer

__all__ = ["Handle", "handle_members", "parse_handles", "check_regions_apart"]

#: A handle: a pinned vertex index, or the vertex indices of a region held rigid.
Handle = Union[int, Sequence[int]]


def handle_members(handle: Handle) -> tuple[int, ...]:
    """The vertices of one handle: ``(v,)`` for a pin ``v``, a region's own vertices as they are.

    Parameters
    ----------
    handle : int or sequence of int

    Returns
    -------
    tuple of int
    """
    if is_integer(handle):
        return (cast(int, handle),)
    return tuple(cast("Iterable[int]", handle))


def parse_handles(handles: object, labels: np.ndarray) -> tuple[tuple[Handle, ...], list[IntArray]]:
    """Check the handles of a deformer against its mesh's components.

    Parameters
    ----------
    handles : sequence of int or of sequences of int
        As :class:`core.deform.ARAPDeformer` takes them.
    labels : (n,) int64 array
        Component of each vertex (-1: used by no triangle).

    Returns
    -------
    handles : tuple of (int or tuple of int)
        As given, regions as tuples.
    members : list of (k,) int64 arrays
        Each handle's vertices.

    Raises
    ------
    ArrayError
        Naming the first bad handle or entry and what was expected.
    """
    if isinstance(handles, (str, bytes)) or not isinstance(handles, (Sequence, np.ndarray)):
        raise ArrayError(f"handles must be a sequence of vertex indices or of vertex sets, got {handles!r}")
    n, used = len(labels), labels >= 0
    parsed: list[Handle] = []
    members: list[IntArray] = []
    owner = np.full(n, -1, np.int64)
    if len(handles) == 0:
        raise ArrayError("handles is empty: expected at least one handle (a vertex index, or a sequence of "
                         "vertex indices held rigid)")
    for k, handle in enumerate(handles):
        region = not is_integer(handle)
        if region and (isinstance(handle, (str, bytes)) or not isinstance(handle, (Sequence, np.ndarray))):
            raise ArrayError(f"handles[{k}] must be a vertex index (an integer) or a sequence of them, "
                             f"got {handle!r}")
        items: list[object] = list(cast("Iterable[object]", handle)) if region else [handle]
        if region and not items:
            raise ArrayError(f"handles[{k}] is an empty region: expected at least one vertex index")
        verts = _valid_region(handle, items, used, owner) if region else None
        if verts is None:  # a pin, or a region with a bad entry to name
            verts = _checked_vertices(k, items, region, used, owner)
        owner[verts] = k
        pieces = np.unique(labels[verts])
        if len(pieces) > 1:
            raise ArrayError(f"handles[{k}] is a region across {len(pieces)} components (vertices "
                             f"{verts[0]} and {verts[int(np.argmax(labels[verts] != labels[verts[0]]))]}"
                             f"): a region must lie in one component")
        parsed.append(tuple(verts.tolist()) if region else int(verts[0]))
        members.append(verts)
    return tuple(parsed), members

def _checked_vertices(k: int, items: list[object], region: bool, used: BoolArray, owner: IntArray) -> IntArray:
    """handles[k]'s vertices, checked one by one: the first bad one raises, by name."""
    n = len(used)
    verts: list[int] = []
    for j, item in enumerate(items):
        where = f"handles[{k}][{j}]" if region else f"handles[{k}]"
        if not is_integer(item):
            raise ArrayError(f"{where} must be a vertex index (an integer), got {item!r}")
        v = int(item)
        if not 0 <= v < n:
            raise ArrayError(f"{where} = {v} is not a vertex: expected 0..{n - 1}")
        if not used[v]:
            raise ArrayError(f"{where} = {v} is a vertex that no triangle uses: it cannot hold the mesh")
        if owner[v] >= 0:
            first = "an earlier entry of the same region" if owner[v] == k else f"handles[{owner[v]}]"
            raise ArrayError(f"{where} = {v} repeats vertex {v} of {first}: each vertex may be in "
                             f"one handle, once")
        owner[v] = k
        verts.append(v)
    return np.array(verts, np.int64)


def _valid_region(handle: object, items: list[object], used: BoolArray, owner: IntArray) -> IntArray | None:
    """A region's vertices as an int64 array, checked all at once, if every one is valid; else None.

    Valid: integers (not bools), vertices that a triangle uses (``used``),
    in no earlier handle (``owner`` -1) and not repeated. None leaves it to
    the per-vertex checks, which name the first bad entry. Equivalent to
    those checks, without a Python step per vertex of a large region.
    """
    if isinstance(handle, np.ndarray):
        if handle.ndim != 1 or handle.dtype.kind not in "iu":
            return None
    elif not all(type(v) is int for v in items):  # bools (an int subclass), floats, numpy scalars: checked one by one
        return None
    verts = handle.astype(np.int64) if isinstance(handle, np.ndarray) else np.array(items, dtype=np.int64)
    if verts.min() < 0 or verts.max() >= len(used) or not used[verts].all() or (owner[verts] >= 0).any():
        return None
    return verts if len(np.unique(verts)) == len(verts) else None


def check_regions_apart(F: np.ndarray, n: int, vertices: np.ndarray, owners: np.ndarray) -> None:
    """Refuse two regions that share a triangle (their rigid motions would fight over it).

    Parameters
    ----------
    F : (m, 3) int64 array
    n : int
        Number of vertices.
    vertices, owners : (k,) int64 arrays
        Region vertices and the handle each belongs to.

    Raises
    ------
    ArrayError
        Naming the two handles and the triangle.
    """
    rid = np.full(n, -1, np.int64)
    rid[vertices] = owners
    r = rid[F]
    for a, b in ((0, 1), (1, 2), (0, 2)):
        clash = (r[:, a] >= 0) & (r[:, b] >= 0) & (r[:, a] != r[:, b])
        if clash.any():
            f = int(np.flatnonzero(clash)[0])
            j, k = sorted((int(r[f, a]), int(r[f, b])))
            raise ArrayError(f"handles[{j}] and handles[{k}] are regions that share triangle {f} (0-based): "
                             f"merge them into one region, or leave a vertex between them")

"""Quality triangulation of a filled outline: the only module that uses Shewchuk's Triangle.

Constrained Delaunay triangulation of the outline's rings with Delaunay
refinement (Ruppert / Shewchuk): every triangle has angles of at least
``min_angle`` degrees, except where the outline itself has a sharper corner,
and an area of at most ``max_area``. Triangle keeps one scale for x and y,
so the mesh is isotropic.

Licence: the ``triangle`` package wraps Jonathan Shewchuk's Triangle, which
may be used freely for research and non-commercial purposes but not sold or
built into a commercial product without the author's permission. That is
why it stays in this one module behind :func:`triangulate_outline`, is
imported only when a drawing is meshed, and comes with the optional
``mesh`` extra: replacing it means replacing this file.

How the filled region is found: the rings are first triangulated without
refinement; each region of triangles bounded by ring edges is inside or
outside, which one point of it decides (``Outline.inside``); the outside
regions then become Triangle's holes for the refined triangulation.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from types import ModuleType

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .arraytypes import BoolArray, FloatArray, IntArray
from .errors import ArrayError, OptionError
from .geometry import signed_areas
from .optional import require
from .options import check_integer, check_number
from .outline import Outline

__all__ = ["triangulate_outline", "MIN_ANGLE_DEG", "MAX_MIN_ANGLE_DEG", "COUNT_TOLERANCE", "MAX_TRIANGLES",
           "Triangulation"]

#: Default smallest angle of a triangle, in degrees.
MIN_ANGLE_DEG = 28.0
#: Largest minimum angle accepted: Triangle's refinement is proven to finish up to about 33.8 degrees.
MAX_MIN_ANGLE_DEG = 33.8
#: ``triangles=N`` is met within this fraction (unless the outline alone needs more).
COUNT_TOLERANCE = 0.1
#: Most triangles a target may ask for: ``triangles``, or the filled area over ``max_area``.
MAX_TRIANGLES = 5_000_000
#: Tries of the area bound when aiming at a triangle count.
COUNT_TRIES = 8


class Triangulation:
    """The result of :func:`triangulate_outline`.

    Attributes
    ----------
    vertices : (n, 2) float64 array
    faces : (m, 3) int64 array
        Counter-clockwise.
    max_area : float or None
        The area bound used (None: none).
    notes : tuple of str
    """

    def __init__(self, vertices: FloatArray, faces: IntArray, max_area: float | None,
                 notes: Iterable[str] = ()) -> None:
        self.vertices = vertices
        self.faces = faces
        self.max_area = max_area
        self.notes = tuple(notes)


def _triangle() -> ModuleType:
    return require("triangle", "triangle", "meshing drawings (quality triangulation)")


def _pslg(rings: Sequence[FloatArray]) -> tuple[FloatArray, IntArray]:
    """Vertices and segments of closed rings, cleaned for Triangle (:func:`_cleaned`)."""
    vertices = np.vstack(rings)
    sizes = np.array([len(r) for r in rings])
    start = np.repeat(np.cumsum(sizes) - sizes, sizes)
    local = np.arange(len(vertices)) - start
    nxt = start + (local + 1) % np.repeat(sizes, sizes)
    return _cleaned(vertices, np.column_stack([np.arange(len(vertices)), nxt]))


def _cleaned(vertices: FloatArray, segments: IntArray) -> tuple[FloatArray, IntArray]:
    """A planar straight-line graph without repeated vertices or overlapping segments.

    Rings of different shapes (SVG paths side by side) share corners and
    run along each other's edges; Triangle crashes the process on such
    input (a segmentation fault, seen with two abutting rectangles). Here
    equal vertices become one, each segment is cut at every vertex lying
    on it (within 1e-9 of the drawing's size), so that overlapping pieces
    become equal, and equal or zero-length segments are dropped. Crossing
    segments are left to Triangle, which cuts them itself.
    """
    given = vertices, segments
    vertices, inverse = np.unique(vertices, axis=0, return_inverse=True)  # sorted by x, then y
    segments = inverse.reshape(-1)[segments]
    clean = len(vertices) == len(given[0])
    segments = segments[segments[:, 0] != segments[:, 1]]
    eps = 1e-9 * max(float(np.ptp(vertices, axis=0).max(initial=0.0)), 1e-300)
    a, b = vertices[segments[:, 0]], vertices[segments[:, 1]]
    # candidates: the vertices within each segment's x range (vertices are sorted by x)
    first = np.searchsorted(vertices[:, 0], np.minimum(a[:, 0], b[:, 0]) - eps, "left")
    count = np.searchsorted(vertices[:, 0], np.maximum(a[:, 0], b[:, 0]) + eps, "right") - first
    seg = np.repeat(np.arange(len(segments)), count)
    vert = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count - first, count)
    d = (b - a)[seg]
    rel = vertices[vert] - a[seg]
    length2 = (d * d).sum(axis=1)
    t = (rel * d).sum(axis=1) / length2
    off = np.abs(rel[:, 0] * d[:, 1] - rel[:, 1] * d[:, 0]) / np.sqrt(length2)
    on = (off <= eps) & (t > 0) & (t < 1)
    seg, vert, t = seg[on], vert[on], t[on]
    if clean and not len(seg):
        return given  # nothing to clean: the rings as they are (the meshes made from them stay the same)
    cut = np.zeros(len(segments), dtype=bool)
    cut[seg] = True
    pieces = [segments[~cut]]
    order = np.lexsort((t, seg))
    seg, vert = seg[order], vert[order]
    starts = np.flatnonzero(np.r_[True, seg[1:] != seg[:-1]]) if len(seg) else np.zeros(0, np.int64)
    for lo, hi in zip(starts.tolist(), [*starts[1:].tolist(), len(seg)]):
        k = int(seg[lo])
        path = [segments[k, 0], *vert[lo:hi].tolist(), segments[k, 1]]
        pieces.append(np.column_stack([path[:-1], path[1:]]))
    segments = np.unique(np.sort(np.concatenate(pieces), axis=1), axis=0)
    return vertices, segments


def _hole_points(tri: ModuleType, vertices: FloatArray, segments: IntArray,
                 inside: Callable[[FloatArray], BoolArray]) -> tuple[FloatArray, float]:
    """One point in each region outside the filled outline, and the filled area.

    From a triangulation of the rings without refinement: its triangles
    fall into regions bounded by ring edges, each inside or outside.
    """
    result = tri.triangulate({"vertices": vertices, "segments": segments}, "pQ")
    T = np.asarray(result["triangles"], np.int64)
    if len(T) == 0:
        return np.zeros((0, 2)), 0.0
    V = np.asarray(result["vertices"], np.float64)
    seg = np.sort(np.asarray(result.get("segments", segments), np.int64), axis=1)
    edges = np.sort(np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]]), axis=1)
    owner = np.tile(np.arange(len(T)), 3)
    n = len(V)
    key = edges[:, 0] * n + edges[:, 1]
    blocked = np.isin(key, seg[:, 0] * n + seg[:, 1])
    order = np.argsort(key, kind="stable")
    k = key[order]
    pair = np.flatnonzero((k[1:] == k[:-1]) & ~blocked[order][1:])
    a, b = owner[order][pair], owner[order][pair + 1]
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(len(T), len(T)))
    count, label = connected_components(graph, directed=False)
    first = np.unique(label, return_index=True)[1]
    centroids = V[T[first]].mean(axis=1)
    filled = inside(centroids)
    area = float(np.abs(signed_areas(V, T))[filled[label]].sum())
    return centroids[~filled], area


def _refine(tri: ModuleType, vertices: FloatArray, segments: IntArray, holes: FloatArray, min_angle: float,
            max_area: float | None) -> tuple[FloatArray, IntArray]:
    opts = f"pq{min_angle:.6g}jQ" + ("" if max_area is None else f"a{max_area:.17g}")
    data = {"vertices": vertices, "segments": segments}
    if len(holes):
        data["holes"] = holes
    result = tri.triangulate(data, opts)
    V = np.ascontiguousarray(result["vertices"], dtype=np.float64)
    F = np.ascontiguousarray(result.get("triangles", np.zeros((0, 3))), dtype=np.int64)
    flip = signed_areas(V, F) < 0
    F[flip] = F[flip][:, ::-1]
    return V, F


def triangulate_outline(outline: Outline, triangles: int | None = None, max_area: float | None = None,
                        min_angle: float = MIN_ANGLE_DEG) -> Triangulation:
    """Quality-triangulate the filled region of an outline.

    Parameters
    ----------
    outline : Outline
        See :mod:`core.outline`.
    triangles : int, optional
        Aim at this many triangles (within ``COUNT_TOLERANCE``) by choosing
        the area bound; exclusive with ``max_area``.
    max_area : float, optional
        Largest triangle area, in the outline's units squared.
    min_angle : float
        Smallest angle in degrees, 0..``MAX_MIN_ANGLE_DEG``.

    Returns
    -------
    Triangulation

    Raises
    ------
    ArrayError
        Bad or conflicting targets.
    MissingDependencyError
        The triangle package is not installed.
    """
    if triangles is not None and max_area is not None:
        raise ArrayError("give a triangle count or a largest triangle area, not both")
    try:  # degrees; Triangle's refinement is proven to finish up to about 33.8
        min_angle = check_number("min_angle", min_angle, minimum=0, maximum=MAX_MIN_ANGLE_DEG)
    except OptionError as exc:
        raise OptionError(f"{exc} (degrees; Triangle's refinement is proven to finish up to about 33.8)") from None
    if max_area is not None:
        max_area = check_number("max_area", max_area, above=0)
    if triangles is not None:
        triangles = check_integer("triangles", triangles, minimum=1, maximum=MAX_TRIANGLES)
    tri = _triangle()
    vertices, segments = _pslg(outline.rings)
    holes, area = _hole_points(tri, vertices, segments, outline.inside)
    if max_area is not None and area / max_area > MAX_TRIANGLES:
        raise ArrayError(f"a largest triangle area of {max_area:g} gives about {area / max_area:,.0f} triangles "
                         f"for the {area:,.0f} square units of the drawing, more than the limit of "
                         f"{MAX_TRIANGLES:,}: give a larger area")
    if triangles is None:
        V, F = _refine(tri, vertices, segments, holes, min_angle, max_area)
        return Triangulation(V, F, max_area)
    return _aim_at_count(tri, vertices, segments, holes, min_angle, triangles)


def _aim_at_count(tri: ModuleType, vertices: FloatArray, segments: IntArray, holes: FloatArray, min_angle: float,
                  target: int) -> Triangulation:
    """Refine with area bounds chosen so that the count comes within ``COUNT_TOLERANCE`` of ``target``."""
    V, F = _refine(tri, vertices, segments, holes, min_angle, None)
    coarsest = len(F)
    if coarsest >= target * (1 - COUNT_TOLERANCE):
        note = () if coarsest <= target * (1 + COUNT_TOLERANCE) else (
            f"asked for {target} triangles, but the outline alone needs {coarsest}: simplify it more "
            f"for fewer",)
        return Triangulation(V, F, None, note)
    total = float(np.abs(signed_areas(V, F)).sum())
    area = total / target * 1.6  # refined triangles average about 0.6 of the bound
    best: tuple[int, FloatArray, IntArray, float | None] = (abs(len(F) - target), V, F, None)
    low: float | None = None
    high: float | None = None  # area bounds known to give too many / too few triangles
    for _ in range(COUNT_TRIES):
        V, F = _refine(tri, vertices, segments, holes, min_angle, area)
        miss = abs(len(F) - target)
        if miss < best[0]:
            best = (miss, V, F, area)
        if miss <= COUNT_TOLERANCE * target:
            break
        if len(F) > target:
            low = area
        else:
            high = area
        guess = area * len(F) / target
        if low is not None and high is not None:  # keep inside the bracket
            guess = min(max(guess, low), high)
            if not low < guess < high:
                guess = math.sqrt(low * high)
        area = guess
    _, V, F, best_area = best
    return Triangulation(V, F, best_area)

"""Pure-numpy helpers of the GUI: colors, outlines, layout (and, from :mod:`app.gestures.transform`,
the canvas transform and the focus box).

Nothing here imports Dear PyGui, so it is all unit-tested without a
display. Screen coordinates are canvas pixels with y down; world
coordinates are the mesh's, with y up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...core.geometry import boundary_edges, unique_edges
from ..gestures.transform import CanvasTransform, focus_box

__all__ = [
    "CanvasTransform",
    "Layout",
    "boundary_loops",
    "denoised",
    "edge_trails",
    "wire_trails",
    "focus_box",
]

#: Lines below the canvas: the key strip, the timeline, the status line and two of warnings.
BOTTOM_LINES = 5
#: Smallest height of a plot, in lines.
MIN_PLOT_LINES = 6
#: Number of color levels; a triangle's fill is only resent when its level changes.
LEVELS = 64
#: Longest wireframe polyline, in points (one draw item each: few and long, but bounded).
TRAIL_POINTS = 4096
#: A wireframe polyline is split where it turns back sharper than this, the angle between the two edges
#: at the joint in degrees: Dear PyGui draws a thin line going straight back fading out towards the
#: joint (seen under Xvfb), while joints of 20 degrees and more look like two lines.
TRAIL_MIN_ANGLE = 15.0


@dataclass(frozen=True)
class Layout:
    """Sizes of the window's parts, derived from the viewport size.

    Attributes
    ----------
    canvas_w, canvas_h : int
        Mesh canvas.
    scale_w : int
        Color scale beside the canvas.
    side_w : int
        Control and plot panel on the right.
    plot_h : int
        Height of each of the two plots.
    """

    canvas_w: int
    canvas_h: int
    scale_w: int
    side_w: int
    plot_h: int

    @classmethod
    def from_viewport(cls, width, height, line_h, controls_h=None):
        """Split a viewport of ``width`` x ``height`` pixels.

        The canvas takes what the side panel, the legend and the bottom
        lines (timeline, status, two lines of warnings) leave; the two plots
        share the side panel's height below its controls, each at least
        :data:`MIN_PLOT_LINES` lines tall (the panel scrolls if they do not fit).

        Parameters
        ----------
        width, height : int
            Client size of the viewport.
        line_h : int
            Height of one line of widgets (font size plus padding).
        controls_h : int, optional
            Measured height of the controls above the plots (default: an estimate).

        Returns
        -------
        Layout
        """
        side_w = int(np.clip(0.3 * width, 16 * line_h, 0.45 * width))
        scale_w = int(5.5 * line_h)
        menu_and_bottom = int((BOTTOM_LINES + 1.5) * line_h)  # menu bar, bottom lines, paddings
        canvas_w = max(width - side_w - scale_w - 2 * line_h, 4 * line_h)
        canvas_h = max(height - menu_and_bottom, 4 * line_h)
        controls = 12 * line_h if controls_h is None else int(controls_h) + 2 * line_h  # + the y-axis row, spacing
        plot_h = max((canvas_h - controls) // 2, MIN_PLOT_LINES * line_h)
        return cls(int(canvas_w), int(canvas_h), int(scale_w), int(side_w), int(plot_h))


def boundary_loops(F, boundary=None):
    """Boundary edges of a triangle mesh chained into vertex loops.

    Parameters
    ----------
    F : (m, 3) int array
    boundary : (b, 2) int64 array, optional
        Its outline edges, if known (``Mesh.edge_table.boundary``).

    Returns
    -------
    list of (k,) int64 arrays
        Each loop's vertices; the first vertex is repeated at the end of a
        closed loop.
    """
    neighbours = {}
    for a, b in (boundary_edges(F) if boundary is None else boundary).tolist():
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    loops, seen = [], set()
    for start in sorted(neighbours):
        if start in seen:
            continue
        loop, previous, current = [start], None, start
        seen.add(start)
        while True:
            options = [v for v in neighbours[current] if v != previous and (v not in seen or v == start)]
            if not options:
                break
            previous, current = current, options[0]
            loop.append(current)
            if current == start:
                break
            seen.add(current)
        loops.append(np.array(loop, dtype=np.int64))
    return loops


def edge_trails(F, P=None, max_points=TRAIL_POINTS, min_angle=TRAIL_MIN_ANGLE, edges=None):
    """Every edge of a triangle mesh chained into few vertex paths (wireframe polylines).

    An Euler decomposition (Hierholzer's algorithm) of the edge graph
    made even: edges between two odd-degree vertices, greedily matched,
    are walked twice (drawn over themselves), the odd vertices left are
    paired by virtual edges, where paths end. Paths are split further at
    joints sharper than ``min_angle`` in the rest positions ``P`` (also
    straight back along an edge walked twice, which a thin line draws
    fading out) and into pieces of at most ``max_points``.

    Parameters
    ----------
    F : (m, 3) int array
    P : (n, 2) float array, optional
        Rest positions; None splits at no joint.
    max_points : int
    min_angle : float
        Degrees.
    edges : (k, 2) int64 array, optional
        Every edge of F once, if known (``Mesh.edge_table.edges``).

    Returns
    -------
    list of (k,) int64 arrays
        Vertex indices of each path, k >= 2; consecutive vertices share an
        edge. Every edge is in them once, or twice where it was matched.
    """
    edges = unique_edges(F).edges if edges is None else edges
    if not len(edges):
        return []
    n = int(edges.max()) + 1
    odd = np.bincount(edges.ravel(), minlength=n) % 2 == 1
    # an edge between two odd vertices, drawn twice, makes both even: a greedy matching of such edges
    matched, twice = np.zeros(n, dtype=bool), []
    for a, b in edges[odd[edges[:, 0]] & odd[edges[:, 1]]].tolist():
        if not (matched[a] or matched[b]):
            matched[a] = matched[b] = True
            twice.append((a, b))
    unmatched = np.flatnonzero(odd & ~matched)
    links = np.concatenate([edges, np.array(twice, np.int64).reshape(-1, 2), unmatched.reshape(-1, 2)])
    real = len(links) - len(unmatched) // 2  # the rows after are virtual: a path ends there
    ends = np.concatenate([links, links[:, ::-1]])
    order = np.argsort(ends[:, 0], kind="stable")
    start = np.searchsorted(ends[order, 0], np.arange(n + 1)).tolist()
    incident = (order % len(links)).tolist()  # edge ids around each vertex, in CSR order
    other = ends[order, 1].tolist()
    used, cursor = bytearray(len(links)), start[:-1]
    paths = []
    for first in range(n):
        if cursor[first] == start[first + 1]:
            continue
        stack, circuit = [(first, -1)], []
        while stack:  # Hierholzer: walk until stuck, back up while emitting the circuit
            v, arrived = stack[-1]
            k = cursor[v]
            while k < start[v + 1] and used[incident[k]]:
                k += 1
            cursor[v] = k
            if k == start[v + 1]:
                circuit.append((v, arrived))
                stack.pop()
                continue
            used[incident[k]] = 1
            stack.append((other[k], incident[k]))
        path = [circuit[0][0]]
        for (_, edge), (w, _) in zip(circuit[:-1], circuit[1:]):
            if edge >= real:  # a virtual edge: the path ends here, the next begins at w
                paths.append(path)
                path = [w]
            else:
                path.append(w)
        paths.append(path)
    out = []
    for path in paths:
        if len(path) < 2:
            continue
        path = np.array(path, dtype=np.int64)
        cuts = [0, len(path) - 1]
        if P is not None and len(path) > 2:
            a, b = P[path[:-2]] - P[path[1:-1]], P[path[2:]] - P[path[1:-1]]
            cos = (a * b).sum(axis=1) / np.maximum(np.hypot(*a.T) * np.hypot(*b.T), 1e-300)
            cuts[1:1] = (np.flatnonzero(cos > np.cos(np.radians(min_angle))) + 1).tolist()
        for lo, hi in zip(cuts[:-1], cuts[1:]):
            for piece in range(lo, hi, max_points - 1):
                out.append(path[piece:min(piece + max_points, hi + 1)])
    return out


def denoised(values, ideal, floor):
    """Values within ``floor`` of ``ideal`` replaced by ``ideal`` (round-off shown as none).

    Parameters
    ----------
    values : (k,) array_like
    ideal : float
        The measure's undistorted value (0 or 1).
    floor : float
        The noise floor (:data:`app.limits.NOISE_FLOOR`).

    Returns
    -------
    (k,) float64 array
        A new array.

    Examples
    --------
    >>> denoised([8e-11, 0.5], 0.0, 1e-9).tolist()
    [0.0, 0.5]
    """
    v = np.array(values, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        v[np.abs(v - ideal) < floor] = ideal
    return v


def wire_trails(mesh):
    """list of (k,) int64 arrays : the wireframe polylines of a :class:`core.Mesh` (:func:`edge_trails` of its
    faces, split at joints of its rest shape, from its kept ``edge_table``)."""
    return edge_trails(mesh.faces, mesh.vertices, edges=mesh.edge_table.edges)

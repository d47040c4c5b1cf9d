"""Picking: which vertex or triangle of a frame lies under a point, which points a lasso holds.

Used by the app state (a click pins the nearest vertex), the gesture
controllers (:mod:`app.gestures`: a lasso of vertices) and the hover
(the triangle under the cursor). Plain numpy.
"""

from __future__ import annotations

import numpy as np

__all__ = ["nearest_vertex", "triangle_at", "points_in_polygon"]


def nearest_vertex(screen_points, xy, radius_px, mask=None):
    """Index of the point nearest ``xy`` within ``radius_px``, or None.

    Parameters
    ----------
    screen_points : (n, 2) float array
    xy : (2,) array_like
    radius_px : float
    mask : (n,) bool array, optional
        Only these points may be picked.

    Returns
    -------
    int or None
    """
    d2 = np.sum((np.asarray(screen_points, dtype=np.float64) - np.asarray(xy, dtype=np.float64)) ** 2, axis=1)
    if mask is not None:
        d2 = np.where(mask, d2, np.inf)
    k = int(np.argmin(d2))
    return k if d2[k] <= radius_px ** 2 else None


def triangle_at(X, F, point, inverted=None):
    """The triangle containing a world point, or None.

    Parameters
    ----------
    X : (n, 2) float array
        Vertex positions.
    F : (m, 3) int array
    point : (2,) array_like
    inverted : (m,) bool array, optional
        The frame's inverted triangles (preferred where triangles overlap).

    Returns
    -------
    int or None
        The triangle containing the point; where several overlap (an
        inverted triangle folds over its neighbours), an inverted one, and
        among those the smallest, so a sliver can be picked.
    """
    p = np.asarray(point, dtype=np.float64)
    a, b, c = X[F[:, 0]], X[F[:, 1]], X[F[:, 2]]

    def side(u, v):
        return (v[:, 0] - u[:, 0]) * (p[1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (p[0] - u[:, 0])

    s1, s2, s3 = side(a, b), side(b, c), side(c, a)
    inside = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))
    hits = np.flatnonzero(inside)
    if len(hits) <= 1:
        return int(hits[0]) if len(hits) else None
    area = np.abs((b - a)[hits, 0] * (c - a)[hits, 1] - (b - a)[hits, 1] * (c - a)[hits, 0])
    flipped = np.zeros(len(hits), dtype=bool) if inverted is None else np.asarray(inverted, dtype=bool)[hits]
    return int(hits[np.lexsort((area, ~flipped))[0]])


def points_in_polygon(points, polygon):
    """Which points lie inside a closed polygon (even-odd rule; it may cross itself).

    A point exactly on an edge may count either way; a lasso drawn by hand
    does not meet a vertex's pixel exactly.

    Parameters
    ----------
    points : (n, 2) array_like
    polygon : (k, 2) array_like
        Its corners in order; the last joins the first. Fewer than three
        corners enclose nothing.

    Returns
    -------
    (n,) bool array
    """
    P = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    C = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    inside = np.zeros(len(P), dtype=bool)
    if len(C) < 3:
        return inside
    x, y = P[:, 0], P[:, 1]
    for (ax, ay), (bx, by) in zip(C, np.roll(C, -1, axis=0)):  # a loop over the lasso's few corners
        if ay == by:
            continue  # a horizontal edge crosses no ray along x
        crosses = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            at = ax + (y - ay) * (bx - ax) / (by - ay)
        inside ^= crosses & (x < at)
    return inside

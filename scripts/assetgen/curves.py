"""Curves: splines, arc-length resampling and the gingerbread man's outline."""

from __future__ import annotations

import numpy as np

from .params import MAN_HALF_OUTLINE, MAN_LIMBS, SPLINE_SAMPLES


def catmull_rom_closed(points, samples):
    """Sample a closed centripetal Catmull-Rom spline.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Control points; the spline passes through each of them.
    samples : int
        Number of samples per control-point interval.

    Returns
    -------
    numpy.ndarray, shape (n * samples, 2)
        Samples along the closed curve, starting at ``points[0]``; the start
        point is not repeated at the end.
    """
    pts = np.asarray(points, dtype=float)
    n = len(pts)
    out = []
    for i in range(n):
        p0, p1, p2, p3 = (pts[(i + k) % n] for k in (-1, 0, 1, 2))
        t0 = 0.0
        t1 = t0 + np.linalg.norm(p1 - p0) ** 0.5
        t2 = t1 + np.linalg.norm(p2 - p1) ** 0.5
        t3 = t2 + np.linalg.norm(p3 - p2) ** 0.5
        t = (t1 + (t2 - t1) * np.arange(samples) / samples)[:, None]
        a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0)
        a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1)
        a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2)
        b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0)
        b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1)
        out.append(((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1))
    return np.concatenate(out)


def resample_closed(curve, spacing):
    """Resample a closed polyline at equal arc-length steps.

    Parameters
    ----------
    curve : numpy.ndarray, shape (n, 2)
        Closed polyline (last point connects back to the first).
    spacing : float
        Target distance between samples.

    Returns
    -------
    numpy.ndarray, shape (m, 2)
        ``m = round(perimeter / spacing)`` samples, the first one being
        ``curve[0]``.
    """
    loop = np.vstack([curve, curve[:1]])
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(loop, axis=0), axis=1))])
    m = max(3, int(round(cum[-1] / spacing)))
    s = cum[-1] * np.arange(m) / m
    return np.column_stack([np.interp(s, cum, loop[:, 0]), np.interp(s, cum, loop[:, 1])])


def subdivide_polygon(corners, spacing):
    """Split every edge of a polygon into pieces no longer than ``spacing``.

    Parameters
    ----------
    corners : array_like, shape (n, 2)
        Polygon corners in order.
    spacing : float
        Maximum piece length.

    Returns
    -------
    numpy.ndarray, shape (m, 2)
        Boundary points; all corners are kept.
    """
    pts = np.asarray(corners, dtype=float)
    out = []
    for a, b in zip(pts, np.roll(pts, -1, axis=0)):
        k = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing - 1e-9)))
        out.append(a + (b - a) * (np.arange(k) / k)[:, None])
    return np.concatenate(out)


def signed_area(loop):
    """Return the signed area of a closed polygon (positive if CCW).

    Parameters
    ----------
    loop : numpy.ndarray, shape (n, 2)
        Polygon vertices.

    Returns
    -------
    float
        Shoelace area.
    """
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def man_outline_dense():
    """Return the densely sampled, counter-clockwise gingerbread man outline.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        Spline samples of the mirrored control outline.
    """
    half = np.asarray(MAN_HALF_OUTLINE, dtype=float)
    left = half[-2:0:-1] * [-1.0, 1.0]
    ctrl = np.vstack([half, left])
    if signed_area(ctrl) < 0:
        ctrl = ctrl[::-1]
    return catmull_rom_closed(ctrl, SPLINE_SAMPLES)


def snapped_limbs(dense):
    """Snap the pivots of limbs marked ``snap`` onto the outline.

    Parameters
    ----------
    dense : numpy.ndarray, shape (n, 2)
        Dense outline samples.

    Returns
    -------
    tuple of Limb
        ``MAN_LIMBS`` with snapped pivots.
    """
    limbs = []
    for limb in MAN_LIMBS:
        if limb.snap:
            k = int(np.argmin(np.linalg.norm(dense - limb.pivot, axis=1)))
            limb = limb._replace(pivot=(float(dense[k, 0]), float(dense[k, 1])))
        limbs.append(limb)
    return tuple(limbs)


def man_boundary(spacing):
    """Resample the man outline so that its first point is the snapped pivot.

    Parameters
    ----------
    spacing : float
        Target boundary edge length.

    Returns
    -------
    boundary : numpy.ndarray, shape (m, 2)
        Counter-clockwise boundary points, ``boundary[0]`` is the pivot.
    limbs : tuple of Limb
        Limbs with snapped pivots.
    """
    dense = man_outline_dense()
    limbs = snapped_limbs(dense)
    start = next(limb.pivot for limb in limbs if limb.snap)
    k = int(np.argmin(np.linalg.norm(dense - start, axis=1)))
    return resample_closed(np.roll(dense, -k, axis=0), spacing), limbs

"""Posing: limbs rotated about their joints, rigid motions, a bar bent onto an arc."""

from __future__ import annotations

import numpy as np


def rotation(angle):
    """Return the 2 x 2 counter-clockwise rotation matrix.

    Parameters
    ----------
    angle : float
        Angle in radians.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        Rotation matrix.
    """
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def smoothstep(x):
    """Evaluate the cubic smoothstep ``3x^2 - 2x^3`` clamped to [0, 1].

    Parameters
    ----------
    x : numpy.ndarray
        Arguments.

    Returns
    -------
    numpy.ndarray
        Values in [0, 1] with zero slope at both ends.
    """
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def limb_weights(vertices, limb):
    """Blend weight of a limb for every vertex.

    The weight is 0 at and behind the pivot, rises smoothly to 1 over
    ``limb.ramp`` along the limb axis, and is 0 outside the limb's band and
    side.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Start-pose positions.
    limb : Limb
        Limb description.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Weights in [0, 1].
    """
    a = np.radians(limb.axis_deg)
    axis = np.array([np.cos(a), np.sin(a)])
    normal = np.array([-axis[1], axis[0]])
    rel = vertices - np.asarray(limb.pivot)
    along, offset = rel @ axis, rel @ normal
    inside = (limb.side * vertices[:, 0] > 0) & (offset >= limb.band[0]) & (offset <= limb.band[1])
    return np.where(inside, smoothstep(along / limb.ramp), 0.0)


def pose_limbs(vertices, limbs):
    """Rotate every limb about its pivot by its blended angle.

    Each vertex moves to ``pivot + R(w * angle) (v - pivot)``, so the limb is
    rotated rigidly where ``w = 1`` and the joint bends smoothly.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Start-pose positions.
    limbs : sequence of Limb
        Limbs to rotate; their supports must not overlap.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        End-pose positions.
    """
    out = vertices.copy()
    moved = np.zeros(len(vertices), dtype=bool)
    for limb in limbs:
        w = limb_weights(vertices, limb)
        active = w > 0
        if np.any(moved & active):
            raise ValueError("limb %r overlaps another limb" % limb.name)
        moved |= active
        pivot = np.asarray(limb.pivot)
        ang = np.radians(limb.rotation_deg) * w[active]
        rel = vertices[active] - pivot
        c, s = np.cos(ang), np.sin(ang)
        out[active, 0] = pivot[0] + c * rel[:, 0] - s * rel[:, 1]
        out[active, 1] = pivot[1] + s * rel[:, 0] + c * rel[:, 1]
    return out


def rigid_motion(vertices, pivot, angle_deg, translation):
    """Rotate points about a pivot and translate them.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Points.
    pivot : tuple of float
        Centre of rotation.
    angle_deg : float
        Counter-clockwise rotation in degrees.
    translation : tuple of float
        Translation applied after the rotation.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        Moved points.
    """
    p = np.asarray(pivot, dtype=float)
    return (vertices - p) @ rotation(np.radians(angle_deg)).T + p + np.asarray(translation)


def bend_bar(vertices, length, turn_deg):
    """Wrap a straight bar onto a circular arc.

    The bar lies along x in ``[-length/2, length/2]``.  Its centre line is
    mapped onto an arc of the same length that turns counter-clockwise by
    ``turn_deg``; the offset y is mapped along the arc's left normal.  The
    left end stays in place.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Start-pose positions.
    length : float
        Bar length.
    turn_deg : float
        Total turning angle of the bar direction in degrees.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        Bent positions.
    """
    turn = np.radians(turn_deg)
    radius = length / turn
    phi = (vertices[:, 0] + 0.5 * length) / radius
    r = radius - vertices[:, 1]
    centre = np.array([-0.5 * length, radius])
    return np.column_stack([centre[0] + r * np.sin(phi), centre[1] - r * np.cos(phi)])

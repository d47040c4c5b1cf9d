"""Deterministic benchmark meshes: a quality-meshed bar and its bent end pose.

The start pose is a ``LENGTH x WIDTH`` rectangle meshed by Shewchuk's Triangle
(the ``triangle`` package, as in ``assets/generate.py``) with a maximum
triangle area chosen for the requested count; the end pose wraps the bar
onto a circular arc turning through ``TURN_DEG`` degrees, so the per-triangle
rotations run from 0 to 240 degrees (past 180, where raw ``atan2`` angles
would jump) and every triangle is stretched on the outside of the bend and
squeezed on the inside. Nothing is random: the same size gives the same
arrays on every run. Meshes are built in memory; nothing is written to the
repository.
"""

from __future__ import annotations

import re

import numpy as np

__all__ = ["LENGTH", "WIDTH", "TURN_DEG", "parse_size", "parse_sizes", "size_label", "bent_bar"]

LENGTH, WIDTH, TURN_DEG = 4.0, 1.0, 240.0
#: Triangle's "q" meshes have about this many triangles per (area / max_area).
_FILL = 1.55


def parse_size(text):
    """``"1k"`` -> 1000, ``"1m"`` -> 1000000, ``"2500"`` -> 2500."""
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([kKmM]?)\s*", text)
    if not match:
        raise ValueError(f"bad size {text!r}: expected e.g. 1k, 10k, 1m or 2500")
    scale = {"": 1, "k": 1_000, "m": 1_000_000}[match.group(2).lower()]
    return int(round(float(match.group(1)) * scale))


def parse_sizes(text):
    """Comma-separated sizes, e.g. ``"1k,10k,100k,1m"``."""
    return [parse_size(part) for part in text.split(",") if part.strip()]


def add_size_options(parser, sizes, rounds):
    """Add ``--sizes`` (default ``sizes``), ``--rounds`` (default ``rounds``) and ``--quick`` to ``parser``."""
    parser.add_argument("--sizes", default=sizes, help="triangle counts, e.g. 10k,100k")
    parser.add_argument("--rounds", type=int, default=rounds)
    parser.add_argument("--quick", action="store_true", help="10k triangles, one round")


def chosen_sizes(args):
    """(list of int, int) : the triangle counts and rounds of :func:`add_size_options`' options."""
    return (parse_sizes("10k"), 1) if args.quick else (parse_sizes(args.sizes), max(args.rounds, 1))


def size_label(m):
    """1000 -> "1k", 1000000 -> "1M"."""
    for unit, value in (("M", 1_000_000), ("k", 1_000)):
        if m >= value and m % value == 0:
            return f"{m // value}{unit}"
    return str(m)


def bent_bar(triangles, turn_deg=TURN_DEG):
    """Bar meshed with about ``triangles`` triangles, and its bent end pose.

    Parameters
    ----------
    triangles : int
        Target triangle count (the result is within a few percent of it).
    turn_deg : float
        Angle through which the bar is bent.

    Returns
    -------
    P, Q : (n, 2) float64 arrays
        Start and end pose.
    F : (m, 3) int64 array
        Counter-clockwise triangles.
    """
    import triangle

    corners = np.array([[0.0, 0.0], [LENGTH, 0.0], [LENGTH, WIDTH], [0.0, WIDTH]])
    segments = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    max_area = _FILL * LENGTH * WIDTH / max(int(triangles), 2)
    mesh = triangle.triangulate({"vertices": corners, "segments": segments}, f"pqa{max_area:.12f}")
    P = np.ascontiguousarray(mesh["vertices"], dtype=np.float64)
    F = np.ascontiguousarray(mesh["triangles"], dtype=np.int64)
    e1, e2 = P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]
    flip = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] < 0
    F[flip] = F[flip][:, [0, 2, 1]]
    # Wrap onto an arc: the centre line (y = WIDTH/2) keeps its length, the
    # point at x turns by x/LENGTH of the full angle about the arc's centre.
    turn = np.radians(turn_deg)
    radius = LENGTH / turn
    phi = P[:, 0] / LENGTH * turn
    r = radius - (P[:, 1] - WIDTH / 2)
    Q = np.stack([r * np.sin(phi), radius - r * np.cos(phi)], axis=1)
    return P, Q, F


"""What the adaptive samples (:mod:`.sampling`) learn from the interpolator before any frame is computed.

- :func:`segment_steps`: the fewest equal parts of each key segment such that
  no triangle turns more than :data:`MAX_ROTATION` within one, from the
  rotation angles the interpolator blends (with its ``turns``) and how fast
  the segment's easing runs. A spin whose frames at the key times, and at any
  few times between, are the same pose is cut finely enough to be seen.
- :func:`easing_kinks`: the times where an easing turns a corner (the bounces
  of ``easeOutBounce``, ...), found on the easing curve itself, which costs no
  frame: they become samples, so that no blend straddles a kink.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ...core.ideal import RestTriangles
from ...core.key_values import key_values
from .sampling import RESOLUTION_ULPS

__all__ = ["MAX_ROTATION", "EASING_GRID", "segment_steps", "easing_kinks"]

#: Largest rotation of a triangle (radians) within one of the first equal parts of a key segment.
MAX_ROTATION = math.pi / 4
#: Cells of the grid on which an easing's slope and kinks are found.
EASING_GRID = 4096
#: A change of slope (of s per u) between neighbouring grid cells larger than this, and than four times the
#: changes around it, is a kink; smooth easings change their slope by far less per cell.
KINK_JUMP = 0.25
#: Rounds of refining a kink's place (each narrows it to a quarter).
KINK_ROUNDS = 30
#: An easing whose parameter is this far from its end value this near (local time) an end jumps there.
JUMP_PROBE, JUMP_SIZE = 1e-9, 1e-6
#: A kink's place is refined until it is known within this (local time).
KINK_WIDTH = 1e-12
#: How much more a smooth sequence's (Hermite) angle may run over a segment than the key angles' change.
SMOOTH_FACTOR = 1.5


def _easings(interpolator):
    """Each key segment's easing (None for a two-pose interpolator)."""
    keys = getattr(interpolator, "keys", None)
    if keys is None:
        return None
    return [key.easing for key in keys[:-1]]


def _parts(easing, turn: float) -> int:
    """The fewest equal parts of a segment such that its easing runs through at most ``MAX_ROTATION / turn``
    of its parameter (its variation, on the grid) within each part; a step (hold) is one part."""
    if not turn > 0:
        return 1
    if easing is None or easing.name in ("linear", "hold"):
        return max(1, math.ceil(turn / MAX_ROTATION))
    u = np.linspace(0.0, 1.0, EASING_GRID + 1)
    run = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(np.asarray(easing(u), dtype=np.float64))))])
    allowed = MAX_ROTATION / turn
    n = max(1, math.ceil(run[-1] / allowed))
    while n < EASING_GRID:
        ends = run[np.round(np.arange(n + 1) * (EASING_GRID / n)).astype(np.int64)]
        if np.diff(ends).max() <= allowed:
            return n
        n = math.ceil(n * 1.1)
    return EASING_GRID


def _angles(interpolator, method: str) -> np.ndarray | None:
    """(K, m) rotation angles of the keys (two poses: 0 and the end's), None for linear vertex blends."""
    if method == "linear":
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if getattr(interpolator, "keys", None) is not None:
            seq = interpolator
            rest = RestTriangles(seq.P, seq.F, scale=seq.mesh.unit_scale)
            values = key_values(seq.P, seq.F, [key.pose for key in seq.keys], rest, seq.mesh.angle_forest,
                                seq.turns, seq.stretch)
            return np.asarray(values[:, :len(seq.F)])
        theta = np.asarray(interpolator.ideal.theta, dtype=np.float64)
        return np.stack([np.zeros_like(theta), theta])


def segment_steps(interpolator, method: str) -> list[int]:
    """The fewest equal parts of each key segment (see the module).

    Parameters
    ----------
    interpolator : object
        A core two-pose interpolator (``ideal.theta``) or keyframe sequence (``keys``, ``turns``).
    method : {"linear", "arap"}
        Linear vertex blends turn nothing.

    Returns
    -------
    list of int, one per key segment, each >= 1
    """
    easings = _easings(interpolator)
    count = 1 if easings is None else len(easings)
    try:
        angles = _angles(interpolator, method)
    except (AttributeError, ValueError, TypeError):  # no angles to be had: no bound from them
        angles = None
    if angles is None:
        return [1] * count
    change = np.abs(np.diff(angles, axis=0)).max(axis=1, initial=0.0)
    smooth = getattr(interpolator, "interpolation", "piecewise") == "smooth"
    steps = []
    for k in range(count):
        turn = change[k]
        if smooth:
            turn = SMOOTH_FACTOR * change[max(k - 1, 0):k + 2].max()
        steps.append(_parts(None if easings is None else easings[k], float(turn)))
    return steps


def easing_kinks(interpolator) -> list[float]:
    """Times inside key segments where the segment's easing turns a corner, and where it jumps at a key (a
    ``hold``, an Expo easing's 2^-10): there a time within :data:`~.sampling.RESOLUTION_ULPS` float32 steps of
    the key, so that the jump lies between two samples, increasing."""
    easings = _easings(interpolator)
    if easings is None:
        return []
    times = [float(t) for t in interpolator.times]
    found = []
    for k, easing in enumerate(easings):
        a, b = times[k], times[k + 1]
        if easing.name != "linear":
            found += [a + (b - a) * u for u in _kinks(easing)] if easing.name != "hold" else []
            ends = np.asarray(easing(np.array([JUMP_PROBE, 1.0 - JUMP_PROBE])), dtype=np.float64)
            if abs(ends[0]) > JUMP_SIZE:
                found.append(a + RESOLUTION_ULPS * float(np.spacing(np.float32(max(abs(a), abs(b))))))
            if abs(1.0 - ends[1]) > JUMP_SIZE:
                found.append(b - RESOLUTION_ULPS * float(np.spacing(np.float32(max(abs(a), abs(b))))))
    return sorted(found)


def _kinks(easing) -> list[float]:
    """Local times in (0, 1) where the easing's slope jumps."""
    u = np.linspace(0.0, 1.0, EASING_GRID + 1)
    slope = np.diff(np.asarray(easing(u), dtype=np.float64)) * EASING_GRID
    jump = np.abs(np.diff(slope))  # jump[i]: between cells i and i + 1, at u[i + 1]
    around = np.maximum(np.concatenate([[0, 0], jump[:-2]]), np.concatenate([jump[2:], [0, 0]]))
    found: list[float] = []
    for i in np.flatnonzero((jump > KINK_JUMP) & (jump > 4 * around)):
        if 2 <= i < EASING_GRID - 3:
            u_kink = _refine(easing, float(u[i]), float(u[i + 2]))
            if not found or u_kink - found[-1] > 2.0 / EASING_GRID:  # one kink seen from two neighbouring cells
                found.append(u_kink)
    return found


def _refine(easing, lo: float, hi: float) -> float:
    """The kink within ``[lo, hi]``: where the slope changes most, narrowed round by round."""
    for _ in range(KINK_ROUNDS):
        if hi - lo < KINK_WIDTH:
            break
        u = np.linspace(lo, hi, 9)
        slope = np.diff(np.asarray(easing(u), dtype=np.float64)) / (u[1] - u[0])
        i = int(np.argmax(np.abs(np.diff(slope))))  # between cells i and i + 1: at u[i + 1]
        lo, hi = float(u[i]), float(u[i + 2])
    return (lo + hi) / 2

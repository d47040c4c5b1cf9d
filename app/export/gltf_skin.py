"""Bones for the glTF export: a linear blend skin fitted to the frames with Dem Bones, and its error.

``--bones N`` replaces the morph targets by N bones (glTF joints) and a
weight per vertex and bone (at most :data:`MAX_INFLUENCES` bones a vertex,
summing to 1). Dem Bones (the optional package ``py-dem-bones``, "Smooth
Skinning Decomposition with Rigid Bones", Le and Deng 2012) fits them to the
frames at the sample times: ``X_f ~ sum_j w_j M_fj X_0``, ``X_0`` the first
sample's frame (the rest pose). Its transforms are 3D and rigid; this module
keeps their in-plane part, a rotation about z (the angle of the nearest
rotation to their 2x2 block) and a translation in the plane (z = 0), so a
joint is a glTF TRS without scale. The error is measured with what the file
holds, as a glTF player plays it (:func:`skin_positions`): rotations by the
shortest way between samples, translations linearly.

Each joint turns about its pivot, the weighted centre of its vertices at
rest: its node sits there at rest, its inverse bind matrix moves the pivot
back to the origin, and its animation carries the pivot (``R c + t``), so a
player's linear blend of the translation between samples stays close to the
motion. Pure numpy apart from the solver: no file, no GUI.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["MAX_INFLUENCES", "ITERATIONS", "PACKAGE", "PROBES", "Skin", "SkinSummary", "bones_available",
           "bones_problem", "fit_skin", "skin_positions", "probe_times", "measure_skin"]

#: Bones a vertex follows (glTF's JOINTS_0 / WEIGHTS_0 hold four).
MAX_INFLUENCES = 4
#: Dem Bones' iterations (its own default).
ITERATIONS = 30
#: What to install for ``--bones``.
PACKAGE = "py-dem-bones"
#: Interior times measured between consecutive samples (at ``j / (PROBES + 1)`` of each interval).
PROBES = 3
#: Times whose skinned frames are computed at once (bounds the memory of :func:`skin_positions`).
CHUNK = 32


@dataclass(frozen=True)
class Skin:
    """A linear blend skin of a 2D mesh animation, as the glTF file stores it.

    Attributes
    ----------
    rest : (n, 2) float64 array
        The rest pose (the first sample's frame).
    joints : (n, 4) int64 array
        The bones of each vertex (unused slots: 0, with weight 0).
    weights : (n, 4) float32 array
        Their weights, each row summing to 1 (within 2^-25, what float32 allows).
    pivots : (b, 2) float64 array
        Each bone's pivot at rest (its joint node's translation).
    times : (k,) float64 array
        Sample times.
    angles : (k, b) float64 array
        Each bone's rotation about z at each sample, in radians.
    positions : (k, b, 2) float64 array
        Where each bone's pivot is at each sample (its joint's translation).
    """

    rest: np.ndarray
    joints: np.ndarray
    weights: np.ndarray
    pivots: np.ndarray
    times: np.ndarray
    angles: np.ndarray
    positions: np.ndarray

    @property
    def bones(self) -> int:
        return int(self.pivots.shape[0])

    def quaternions(self) -> np.ndarray:
        """(k, b, 4) float64: the rotations as glTF quaternions (x, y, z, w), consecutive ones on one side."""
        half = np.unwrap(self.angles, axis=0) / 2.0
        zero = np.zeros_like(half)
        return np.stack([zero, zero, np.sin(half), np.cos(half)], axis=-1)


@dataclass(frozen=True)
class SkinSummary:
    """What a skinned glTF export wrote, and how far the skin strays from the frames.

    Attributes
    ----------
    path : pathlib.Path
    samples : int
    bones : int
        Bones in the file (Dem Bones may find fewer than asked).
    asked : int
    deviation : float
        Largest vertex distance between the skinned mesh and the project's frames, as a fraction of the
        start pose's bounding-box diagonal, at the samples and between them.
    rms : float
        The root mean square of those distances (over every vertex and time measured), same unit.
    checked : int
        Times between samples where it was measured.
    uniform : bool
        Always true: the samples are the job's frame times and the key times.
    """

    path: Path
    samples: int
    bones: int
    asked: int
    deviation: float
    rms: float
    checked: int
    uniform: bool = True

    def describe(self) -> str:
        """One line: samples, bones and the fitting error."""
        found = f"{self.bones} bone" + ("" if self.bones == 1 else "s")
        if self.bones != self.asked:
            found += f" (Dem Bones found {self.bones} of the {self.asked} asked)"
        return (f"{self.samples} samples, {found}, largest deviation {self.deviation:.3g} and RMS {self.rms:.3g} "
                f"of the bounding-box diagonal, measured at the samples and {self.checked} times between them")


def bones_available() -> bool:
    """Whether Dem Bones (``py-dem-bones``) is installed."""
    return importlib.util.find_spec("py_dem_bones") is not None


def bones_problem(bones, n_vertices: int) -> str | None:
    """What is wrong with asking for ``bones`` bones on a mesh of ``n_vertices`` vertices, or None.

    A number of bones must be a whole number from 1 to the number of vertices, and Dem Bones must be installed.
    """
    if isinstance(bones, bool) or not isinstance(bones, (int, np.integer)) or bones < 1:
        return f"expected a positive whole number of bones, got {bones!r}"
    if bones > n_vertices:
        return f"{bones} bones for a mesh of {n_vertices} vertices: at most one bone a vertex"
    if not bones_available():
        return f"fitting bones needs Dem Bones: pip install {PACKAGE} (or the project's [bones] extra)"
    return None


def fit_skin(times, frames, faces, bones: int) -> Skin:
    """Fit ``bones`` rigid bones with linear blend skinning to the frames (Dem Bones).

    Parameters
    ----------
    times : (k,) float64 array
        Sample times.
    frames : (k, n, 2) float64 array
        The frame at each; the first is the rest pose.
    faces : (m, 3) int64 array
    bones : int
        1 <= bones <= n.

    Returns
    -------
    Skin
    """
    from py_dem_bones import solve_skinning

    frames = np.asarray(frames, dtype=np.float64)
    k, n, _ = frames.shape
    lift = np.concatenate([frames, np.zeros((k, n, 1))], axis=2)
    result = solve_skinning(lift[0], lift, int(bones), faces=np.asarray(faces, dtype=np.int64),
                            max_influences=MAX_INFLUENCES, iterations=ITERATIONS)
    full = np.clip(np.asarray(result.weights, dtype=np.float64), 0.0, None)  # (b, n)
    M = np.asarray(result.transforms, dtype=np.float64)  # (k, b, 4, 4), column vectors
    rest = frames[0]
    joints, weights = _influences(full)
    mass = full.sum(axis=1)
    centre = (rest.max(axis=0) + rest.min(axis=0)) / 2
    pivots = np.where(mass[:, None] > 0, (full @ rest) / np.where(mass > 0, mass, 1.0)[:, None], centre)
    A = M[:, :, :2, :2]
    angles = np.arctan2(A[..., 1, 0] - A[..., 0, 1], A[..., 0, 0] + A[..., 1, 1])  # the nearest rotation's
    cos, sin = np.cos(angles), np.sin(angles)
    R = np.stack([np.stack([cos, -sin], -1), np.stack([sin, cos], -1)], -2)  # (k, b, 2, 2)
    positions = np.einsum("fbij,bj->fbi", R, pivots) + M[:, :, :2, 3]
    return Skin(rest=rest, joints=joints, weights=weights, pivots=pivots, times=np.asarray(times, np.float64),
                angles=angles, positions=positions)


def _influences(full: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each vertex's :data:`MAX_INFLUENCES` heaviest bones and their weights, summing to 1 in float32."""
    b, n = full.shape
    slots = min(MAX_INFLUENCES, b)
    order = np.argsort(-full, axis=0, kind="stable")[:slots].T  # (n, slots)
    w = np.take_along_axis(full.T, order, axis=1)
    total = w.sum(axis=1, keepdims=True)
    w = np.where(total > 0, w / np.where(total > 0, total, 1.0), np.eye(1, slots))
    joints = np.zeros((n, MAX_INFLUENCES), dtype=np.int64)
    weights = np.zeros((n, MAX_INFLUENCES), dtype=np.float32)
    joints[:, :slots] = np.where(w > 0, order, 0)
    w32 = w.astype(np.float32)
    # the heaviest takes what float32 rounding leaves over: the exact sum of the stored weights is then 1
    # within half a unit in the last place of the heaviest (at most 2^-25, as it is at least 1/4)
    w32[:, 0] = (1.0 - w32[:, 1:].astype(np.float64).sum(axis=1)).astype(np.float32)
    weights[:, :slots] = w32
    return joints, weights


def probe_times(times) -> np.ndarray:
    """(PROBES * (k - 1),) float64: the times measured between consecutive samples."""
    t = np.asarray(times, dtype=np.float64)
    u = np.arange(1, PROBES + 1) / (PROBES + 1)
    return (t[:-1, None] + u[None, :] * np.diff(t)[:, None]).reshape(-1)


def skin_positions(skin: Skin, times) -> np.ndarray:
    """The skinned mesh at some times, as a glTF player computes it from the file's float32 values.

    Between samples, each bone's rotation turns the shortest way (a slerp about z) and its pivot moves on
    a straight line; before the first sample and after the last the ends hold.

    Parameters
    ----------
    skin : Skin
    times : (p,) array_like of float

    Returns
    -------
    (p, n, 2) float64 array
    """
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    samples = skin.times.astype(np.float32).astype(np.float64)
    q = skin.quaternions().astype(np.float32).astype(np.float64)
    angle = 2.0 * np.arctan2(q[..., 2], q[..., 3])  # (k, b)
    position = skin.positions.astype(np.float32).astype(np.float64)
    rest = skin.rest.astype(np.float32).astype(np.float64)
    pivots = skin.pivots.astype(np.float32).astype(np.float64)
    w = skin.weights.astype(np.float64)
    out = np.empty((len(t), len(rest), 2))
    if len(samples) == 1:
        i, u = np.zeros(len(t), dtype=np.int64), np.zeros(len(t))
    else:
        i = np.clip(np.searchsorted(samples, t, side="right") - 1, 0, len(samples) - 2)
        u = np.clip((t - samples[i]) / (samples[i + 1] - samples[i]), 0.0, 1.0)
    j = np.minimum(i + 1, len(samples) - 1)
    step = np.angle(np.exp(1j * (angle[j] - angle[i])))  # the shortest way, in (-pi, pi]
    theta = angle[i] + u[:, None] * step  # (p, b)
    pos = position[i] + u[:, None, None] * (position[j] - position[i])  # (p, b, 2)
    local = rest[:, None, :] - pivots[skin.joints]  # (n, 4, 2)
    for start in range(0, len(t), CHUNK):
        th = theta[start:start + CHUNK][:, skin.joints]  # (c, n, 4)
        c, s = np.cos(th), np.sin(th)
        x = c * local[None, ..., 0] - s * local[None, ..., 1] + pos[start:start + CHUNK][:, skin.joints, 0]
        y = s * local[None, ..., 0] + c * local[None, ..., 1] + pos[start:start + CHUNK][:, skin.joints, 1]
        out[start:start + CHUNK, :, 0] = (w * x).sum(axis=2)
        out[start:start + CHUNK, :, 1] = (w * y).sum(axis=2)
    return out


def measure_skin(skin: Skin, frames, between, scale: float, check: Callable[[], None] | None = None):
    """Largest and RMS vertex distance of the skin from the frames, at the samples and between them.

    Parameters
    ----------
    skin : Skin
    frames : (k, n, 2) array
        The project's frames at the sample times.
    between : (PROBES * (k - 1), n, 2) array
        Its frames at :func:`probe_times`.
    scale : float
        The start pose's bounding-box diagonal.
    check : callable, optional
        Called between chunks (raises if the export was cancelled).

    Returns
    -------
    (largest, rms) : tuple of float
        Fractions of ``scale``.
    """
    largest, squares, count = 0.0, 0.0, 0
    for times, project in ((skin.times, np.asarray(frames)), (probe_times(skin.times), np.asarray(between))):
        for start in range(0, len(times), CHUNK):
            d2 = ((skin_positions(skin, times[start:start + CHUNK]) - project[start:start + CHUNK]) ** 2).sum(axis=2)
            largest = max(largest, float(np.sqrt(d2.max()))) if d2.size else largest
            squares += float(d2.sum())
            count += d2.size
            if check is not None:
                check()
    return largest / scale, float(np.sqrt(squares / max(count, 1))) / scale

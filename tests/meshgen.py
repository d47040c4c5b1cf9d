"""Random valid meshes and poses shared by the property and fuzz tests.

Everything here is plain numpy/scipy (no ``core``), so a bug in ``core``
cannot hide in the generators. Meshes are counter-clockwise, free of
slivers and have no zero-area triangle; poses are (n, 2) float64 arrays.

The hypothesis strategies draw a handful of parameters and a seed, and
build the arrays with numpy from that seed: examples stay small and
shrinking stays meaningful (fewer vertices, smaller seed).
"""

from __future__ import annotations

import math
import os

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from scipy.spatial import Delaunay

__all__ = [
    "PROFILE",
    "profile",
    "scale",
    "rotation",
    "wrapped",
    "signed_areas",
    "edges",
    "edge_lengths",
    "grid_mesh",
    "delaunay_mesh",
    "compact",
    "union",
    "bent_bar",
    "triangle_maps",
    "rotation_angles",
    "rigid_pose",
    "smooth_pose",
    "noisy_pose",
    "meshes",
    "mesh_and_pose",
]

# --- hypothesis settings ----------------------------------------------------------

#: Settings of every hypothesis test in the fuzz/property files: derandomized
#: (the same examples on every run, so CI is reproducible; note that
#: hypothesis also mixes in numeric constants found in the imported local
#: modules, so running other test files first can change some examples), no
#: example database, no deadline (the first ARAP factorization imports
#: cholespy). SHAPEINTERP_FUZZ=random explores new examples instead, and
#: SHAPEINTERP_FUZZ_FACTOR multiplies the number of examples.
_RANDOM = os.environ.get("SHAPEINTERP_FUZZ", "").lower() == "random"
_FACTOR = max(1, int(os.environ.get("SHAPEINTERP_FUZZ_FACTOR", "1") or 1))
PROFILE = settings(
    derandomize=not _RANDOM,
    database=None,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
)
settings.register_profile("shapeinterp-ci", PROFILE)


def profile(max_examples):
    """PROFILE with a bounded number of examples (times SHAPEINTERP_FUZZ_FACTOR)."""
    return settings(PROFILE, max_examples=max_examples * _FACTOR)


# --- small geometry helpers (independent of core) -------------------------------------

def scale(*poses):
    """Bounding-box diagonal of the union of the poses (the 'mesh size')."""
    V = np.concatenate(poses)
    return float(np.hypot(*(V.max(0) - V.min(0)))) or 1.0


def extent(V):
    """Largest side of the bounding box of V (tolerances scaled to the mesh)."""
    return float(np.ptp(V, axis=0).max())


def rotation(angle):
    """2x2 counter-clockwise rotation matrix (exact for multiples of 90 degrees)."""
    quarter = angle / (math.pi / 2)
    if abs(quarter - round(quarter)) < 1e-12:
        c, s = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[round(quarter) % 4]
    else:
        c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def wrapped(angle):
    """The same rotation as ``angle`` (radians), taken in (-pi, pi]."""
    return math.pi - (math.pi - angle) % (2 * math.pi)


def signed_areas(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    u, w = b - a, c - a
    return 0.5 * (u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0])


def edges(F):
    """Unique undirected edges (k, 2) of the triangles."""
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0)


def edge_lengths(V, E):
    return np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)


def _min_angles(V, F):
    p = [V[F[:, i]] for i in range(3)]
    out = np.full(len(F), np.inf)
    for i in range(3):
        u, w = p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]
        cos = (u * w).sum(1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        out = np.minimum(out, np.degrees(np.arccos(np.clip(cos, -1, 1))))
    return out


def _ccw(V, F):
    F = np.array(F, dtype=np.int64)
    flip = signed_areas(V, F) < 0
    F[flip] = F[flip][:, [0, 2, 1]]
    return F


# --- meshes ----------------------------------------------------------------------------

def grid_mesh(nx, ny, width=1.0, height=1.0, jitter=0.0, rng=None, origin=(0.0, 0.0)):
    """Structured (nx x ny cells) grid of a rectangle, each cell split in two.

    Diagonals alternate like a checkerboard; ``jitter`` (a fraction of the
    cell size, < 0.3 keeps every triangle valid) moves interior vertices.
    Vertex ``i + (nx + 1) * j`` is at column i, row j.
    """
    xs = np.linspace(0.0, width, nx + 1)
    ys = np.linspace(0.0, height, ny + 1)
    X, Y = np.meshgrid(xs, ys)
    V = np.stack([X.ravel(), Y.ravel()], 1) + np.asarray(origin, float)
    if jitter:
        rng = np.random.default_rng(rng)
        inner = np.zeros((ny + 1, nx + 1), bool)
        inner[1:-1, 1:-1] = True
        d = rng.uniform(-jitter, jitter, size=(int(inner.sum()), 2)) * [width / nx, height / ny]
        V[inner.ravel()] += d
    idx = np.arange((nx + 1) * (ny + 1)).reshape(ny + 1, nx + 1)
    a, b = idx[:-1, :-1], idx[:-1, 1:]
    c, d = idx[1:, 1:], idx[1:, :-1]
    even = ((np.arange(ny)[:, None] + np.arange(nx)[None, :]) % 2 == 0)
    t1 = np.where(even[..., None], np.stack([a, b, c], -1), np.stack([a, b, d], -1))
    t2 = np.where(even[..., None], np.stack([a, c, d], -1), np.stack([b, c, d], -1))
    F = np.concatenate([t1.reshape(-1, 3), t2.reshape(-1, 3)])
    return V, _ccw(V, F)


def compact(V, F):
    """Drop vertices used by no triangle, renumbering the faces."""
    used = np.unique(F)
    new = np.full(len(V), -1, dtype=np.int64)
    new[used] = np.arange(len(used))
    return V[used], new[F]


def delaunay_mesh(points, min_angle=15.0):
    """Delaunay triangulation of points without slivers (min angle in degrees)."""
    points = np.asarray(points, float)
    F = Delaunay(points).simplices.astype(np.int64)
    F = _ccw(points, F)
    F = F[_min_angles(points, F) >= min_angle]
    if len(F) == 0:
        return None
    return compact(points, F)


def union(*parts, unused=()):
    """Several meshes side by side as one mesh, plus extra unused vertices."""
    Vs, Fs, n = [], [], 0
    for V, F in parts:
        Vs.append(V)
        Fs.append(F + n)
        n += len(V)
    if len(unused):
        Vs.append(np.asarray(unused, float).reshape(-1, 2))
    return np.concatenate(Vs), np.concatenate(Fs)


def bent_bar(nx=160, ny=10, length=4.0, width=0.25, turn=1.5 * math.pi):
    """A length x width bar and the same bar bent through ``turn`` radians.

    The start is a structured grid of [0, length] x [-width/2, width/2]. In
    the end pose the centre line is wrapped, at unit speed, onto an arc of
    the same length turning by ``turn`` (counter-clockwise), and the width
    is laid out along the arc's normal. The centre line keeps its length;
    a fibre at height y is scaled by ``1 - y / R`` (R = length / turn), so
    inner and outer edges change length by about +-width / (2 R).

    Returns
    -------
    P, Q : (n, 2) float64 arrays
    F : (m, 3) int64 array
    """
    P, F = grid_mesh(nx, ny, length, width, origin=(0.0, -width / 2))
    R = length / turn
    phi = P[:, 0] / R
    y = P[:, 1]
    Q = np.stack([R * np.sin(phi) - y * np.sin(phi), R * (1 - np.cos(phi)) + y * np.cos(phi)], 1)
    return P, Q, F


# --- poses -----------------------------------------------------------------------------

def keyed_grid():
    """A jittered 8 x 5 grid and three smooth poses of it: (P, F, [Q1, Q2, Q3]) for keyframe tests."""
    P, F = grid_mesh(8, 5, 2.0, 1.0, jitter=0.2, rng=3)
    keys = [smooth_pose(P, rng, angle=a, bend=0.6, shift=(a, -a)) for rng, a in ((1, 0.4), (2, 1.3), (3, 2.4))]
    return P, F, keys


def rigid_pose(V, angle, shift=(0.0, 0.0)):
    """V rotated by ``angle`` radians about the origin, then translated."""
    return V @ rotation(angle).T + np.asarray(shift, float)


def smooth_pose(V, rng, angle=0.0, stretch=0.2, bend=0.5, shift=(0.0, 0.0)):
    """A smooth deformation: linear stretch, a bend that varies along x, a rigid motion.

    Neighbouring triangles rotate by similar amounts (the rotation varies
    by at most ``bend`` radians over the mesh), so the interpolation is
    well posed: its angles do not depend on the order of the triangles.
    """
    rng = np.random.default_rng(rng)
    c = V.mean(0)
    size = scale(V)
    X = (V - c) / size
    S = np.eye(2) + rng.uniform(-stretch, stretch, size=(2, 2))
    S = (S + S.T) / 2
    X = X @ S.T
    # rotate each point about the centre by an angle growing with x
    a = bend * (X[:, 0] + rng.uniform(-0.2, 0.2) * X[:, 1])
    cos, sin = np.cos(a), np.sin(a)
    X = np.stack([cos * X[:, 0] - sin * X[:, 1], sin * X[:, 0] + cos * X[:, 1]], 1)
    return rigid_pose(X * size + c, angle, shift)


def noisy_pose(V, rng, amount=0.3):
    """Independent random moves of every vertex (``amount`` of the size).

    May invert or collapse triangles.
    """
    rng = np.random.default_rng(rng)
    return V + rng.normal(scale=amount * scale(V), size=V.shape)


def triangle_maps(P, Q, F):
    """Linear part of the affine map of each triangle from P to Q."""
    def E(V):
        return np.stack([V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]], axis=2)
    return E(Q) @ np.linalg.inv(E(P))


def rotation_angles(A):
    """Angle of the rotation closest to each 2x2 map, in (-pi, pi]."""
    return np.arctan2(A[:, 1, 0] - A[:, 0, 1], A[:, 0, 0] + A[:, 1, 1])


def mean_rotation(P, Q, F, near):
    """Area-weighted mean rotation of a smooth pose, each angle unwrapped near ``near``,
    then wrapped into (-pi, pi]."""
    theta = rotation_angles(triangle_maps(P, Q, F))
    theta = near + (theta - near + math.pi) % (2 * math.pi) - math.pi
    w = np.abs(signed_areas(P, F))
    mean = float((w * theta).sum() / w.sum())
    return math.pi - (math.pi - mean) % (2 * math.pi)


# --- hypothesis strategies -------------------------------------------------------------

@st.composite
def meshes(draw, max_side=6):
    """A small valid mesh (V, F): jittered grid or sliver-free Delaunay."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    kind = draw(st.sampled_from(["grid", "delaunay"]))
    size = draw(st.sampled_from([1.0, 1e-3, 1e3]))
    if kind == "grid":
        nx, ny = draw(st.integers(1, max_side)), draw(st.integers(1, max_side))
        V, F = grid_mesh(nx, ny, size * nx / max(nx, ny), size * ny / max(nx, ny),
                         jitter=draw(st.sampled_from([0.0, 0.25])), rng=rng)
    else:
        k = draw(st.integers(4, 6 * max_side))
        mesh = None
        while mesh is None:
            mesh = delaunay_mesh(rng.uniform(0.0, size, size=(k, 2)))
        V, F = mesh
    offset = draw(st.sampled_from([0.0, 1.0, -50.0])) * size
    return V + offset, F


def _angle_deg():
    return st.one_of(
        st.sampled_from([0.0, 90.0, -90.0, 179.0, -179.0, 181.0, 270.0, 359.0, 450.0, -700.0]),
        st.floats(-720.0, 720.0, allow_nan=False),
    )


@st.composite
def mesh_and_pose(draw, kind=None, max_side=6):
    """(P, Q, F, description) with Q from a chosen family of poses.

    kind : None (any), "smooth" (well posed: no angle ambiguity), "rigid" or "noisy".
    """
    P, F = draw(meshes(max_side=max_side))
    kind = kind or draw(st.sampled_from(["smooth", "rigid", "noisy"]))
    seed = draw(st.integers(0, 2**32 - 1))
    size = scale(P)
    shift = np.array(draw(st.tuples(st.floats(-3, 3), st.floats(-3, 3)))) * size
    if kind == "noisy":
        Q = noisy_pose(P, seed, draw(st.sampled_from([0.01, 0.3, 2.0])))
        what = "noisy"
    else:
        deg = draw(_angle_deg())
        if kind == "smooth":
            # keep the mean rotation away from the 180-degree branch cut, where
            # the angle taken in (-180, 180] jumps and every frame legitimately
            # changes with the last bit of rounding
            while True:
                Q = smooth_pose(P, seed, math.radians(deg), shift=shift)
                mean = mean_rotation(P, Q, F, math.radians(deg))
                if abs(abs(mean) - math.pi) > math.radians(5.0):
                    break
                deg += 20.0
        else:
            Q = rigid_pose(P, math.radians(deg), shift)
        what = f"{kind} {deg!r} deg"
    return P, Q, F, what

"""Vectorized per-triangle geometry: edge matrices, affine maps, 2x2 polar
decomposition and singular values, triangle adjacency and components.

Every function works on all triangles at once; none loops in Python.
"""

from __future__ import annotations

from typing import NamedTuple, cast

import numpy as np
from numpy.typing import ArrayLike
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from .arraytypes import ComplexArray, FloatArray, IntArray

__all__ = [
    "edge_matrices",
    "signed_areas",
    "flipped_triangles",
    "edge_areas",
    "inverse_2x2",
    "triangle_maps",
    "polar_2x2",
    "rotation_matrices",
    "unit_complex",
    "singular_values_2x2",
    "triangle_edges",
    "EdgeTable",
    "unique_edges",
    "boundary_edges",
    "face_adjacency",
    "vertex_components",
    "wrap_angle",
]


def edge_matrices(V: FloatArray, F: IntArray) -> FloatArray:
    """Edge matrices ``E = [v1 - v0, v2 - v0]`` (edges as columns).

    Parameters
    ----------
    V : (n, 2) float64 array
        Vertex positions.
    F : (m, 3) int64 array
        Triangles as vertex indices.

    Returns
    -------
    E : (m, 2, 2) float64 array
    """
    # Coordinate by coordinate: gathering from a column is several times faster
    # than gathering (m, 2) rows through a strided index column.
    E = np.empty((len(F), 2, 2))
    for k in range(2):
        col = V[:, k]
        c0 = col[F[:, 0]]
        np.subtract(col[F[:, 1]], c0, out=E[:, k, 0])
        np.subtract(col[F[:, 2]], c0, out=E[:, k, 1])
    return E


def signed_areas(V: FloatArray, F: IntArray) -> FloatArray:
    """Signed triangle areas, positive for counter-clockwise corners.

    Parameters
    ----------
    V : (n, 2) float64 array
    F : (m, 3) int64 array

    Returns
    -------
    areas : (m,) float64 array
    """
    return edge_areas(edge_matrices(V, F))


def flipped_triangles(P: FloatArray, Q: FloatArray, F: IntArray) -> IntArray:
    """Triangles of pose Q inverted or degenerate against pose P (their areas' signs differ, or one is 0).

    Parameters
    ----------
    P, Q : (n, 2) float64 arrays
    F : (m, 3) int64 array

    Returns
    -------
    (k,) int64 array
        Their indices, ascending.
    """
    return np.flatnonzero(np.sign(signed_areas(P, F)) * np.sign(signed_areas(Q, F)) <= 0)


def edge_areas(E: FloatArray) -> FloatArray:
    """Signed areas of the triangles with edge matrices E (half their determinants).

    Parameters
    ----------
    E : (m, 2, 2) float64 array
        From ``edge_matrices``.

    Returns
    -------
    areas : (m,) float64 array
    """
    return 0.5 * (E[:, 0, 0] * E[:, 1, 1] - E[:, 0, 1] * E[:, 1, 0])


def inverse_2x2(M: FloatArray) -> FloatArray:
    """Closed-form inverse of a stack of invertible 2x2 matrices.

    Parameters
    ----------
    M : (m, 2, 2) float64 array

    Returns
    -------
    inv : (m, 2, 2) float64 array
    """
    a, b, c, d = M[:, 0, 0], M[:, 0, 1], M[:, 1, 0], M[:, 1, 1]
    det = a * d - b * c
    return np.stack([np.stack([d, -b], -1), np.stack([-c, a], -1)], 1) / det[:, None, None]


def triangle_maps(P: FloatArray, Q: FloatArray, F: IntArray) -> FloatArray:
    """Linear part ``A`` of the affine map taking each triangle of P onto Q.

    ``A @ (p_j - p_0) = q_j - q_0`` for the corners j = 1, 2. The translation
    part is dropped, as in Alexa et al. (2000).

    Parameters
    ----------
    P : (n, 2) float64 array
        Start pose; no triangle may have zero area.
    Q : (n, 2) float64 array
        End pose; any triangle may be degenerate or inverted.
    F : (m, 3) int64 array

    Returns
    -------
    A : (m, 2, 2) float64 array
    """
    return edge_matrices(Q, F) @ inverse_2x2(edge_matrices(P, F))


def rotation_matrices(theta: FloatArray) -> FloatArray:
    """Rotation matrices ``R(theta)``.

    Parameters
    ----------
    theta : (m,) float64 array
        Angles in radians, counter-clockwise.

    Returns
    -------
    R : (m, 2, 2) float64 array
    """
    z = unit_complex(theta)
    c, s = z.real, z.imag
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], 1)


def unit_complex(theta: FloatArray, t: float = 1.0, out: ComplexArray | None = None) -> ComplexArray:
    """``exp(i t theta)``: cosine and sine of every angle, as complex numbers.

    Computed from ``u = tan(t theta / 2)`` as ``cos = (1 - u^2) / (1 + u^2)``
    and ``sin = 2 u / (1 + u^2)``: numpy vectorizes float64 ``tan`` but, on
    many CPUs, not ``sin`` and ``cos``, so one tangent and a few products
    cost less than a cosine and a sine (``benchmarks/bench_rotations.py``).
    The result is within a few units in the last place of ``cos`` and ``sin``.

    Parameters
    ----------
    theta : (m,) float64 array
        Angles in radians.
    t : float
        Scale of every angle.
    out : (m,) complex128 array, optional
        Where to write the result.

    Returns
    -------
    (m,) complex128 array
    """
    u = np.multiply(theta, 0.5 * t)
    np.tan(u, out=u)
    d = np.multiply(u, u)
    d += 1.0
    np.divide(2.0, d, out=d)  # 2 / (1 + u^2) = 1 + cos
    z = np.empty(u.shape, dtype=np.complex128) if out is None else out
    np.subtract(d, 1.0, out=z.real)
    np.multiply(u, d, out=z.imag)
    return z


def polar_2x2(A: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Closed-form polar decomposition ``A = R(theta) S`` of 2x2 matrices.

    ``theta = atan2(c - b, a + d)`` is the angle of the rotation closest to A
    and ``S = R(theta)^T A``, symmetric for every A (to rounding): positive
    definite when det A > 0, indefinite for an inverted map. ``R(theta) S == A``
    holds exactly for every A (unlike the SVD polar, which turns an inverted
    map into a reflection).

    Parameters
    ----------
    A : (m, 2, 2) float64 array

    Returns
    -------
    theta : (m,) float64 array
        Angles in (-pi, pi].
    S : (m, 2, 2) float64 array
    """
    theta = np.arctan2(A[:, 1, 0] - A[:, 0, 1], A[:, 0, 0] + A[:, 1, 1])
    S = np.swapaxes(rotation_matrices(theta), 1, 2) @ A
    return theta, S


def singular_values_2x2(J: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Closed-form singular values of 2x2 matrices.

    Parameters
    ----------
    J : (m, 2, 2) float64 array

    Returns
    -------
    s1, s2 : (m,) float64 arrays
        Largest and smallest singular value, ``s1 >= s2 >= 0``.
    """
    a, b, c, d = J[:, 0, 0], J[:, 0, 1], J[:, 1, 0], J[:, 1, 1]
    q = np.hypot(a + d, c - b) / 2
    r = np.hypot(a - d, c + b) / 2
    return q + r, np.abs(q - r)


def wrap_angle(x: FloatArray) -> FloatArray:
    """Angles shifted by a multiple of 2*pi into [-pi, pi].

    Parameters
    ----------
    x : float64 array

    Returns
    -------
    float64 array of the same shape
    """
    return x - 2 * np.pi * np.round(x / (2 * np.pi))


def triangle_edges(F: ArrayLike) -> IntArray:
    """The three edges of every triangle, each as a sorted vertex pair.

    Parameters
    ----------
    F : (m, 3) int64 array

    Returns
    -------
    (3 m, 2) int64 array
        Edges (0, 1) of all triangles, then (1, 2), then (2, 0).
    """
    F = np.asarray(F, dtype=np.int64)
    a, b = F.T.ravel(), F[:, [1, 2, 0]].T.ravel()  # corner pairs (0, 1), (1, 2), (2, 0)
    return np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1)


class EdgeTable(NamedTuple):
    """Every edge of a mesh once (:func:`unique_edges`; kept by :attr:`core.mesh.Mesh.edge_table`)."""

    edges: IntArray
    first: IntArray
    counts: IntArray

    @property
    def boundary(self) -> IntArray:
        """(b, 2) int64 array : the edges used by exactly one triangle, in lexicographic order."""
        return cast(IntArray, self.edges[self.counts == 1])


def unique_edges(F: ArrayLike) -> EdgeTable:
    """Every edge of the triangles once, where it first occurs and how many triangles use it.

    One integer per edge, sorted in one dimension: the same as
    ``np.unique(triangle_edges(F), axis=0, return_index=True, return_counts=True)``,
    tens of times faster (that sorts rows as structured records).

    Parameters
    ----------
    F : (m, 3) int64 array

    Returns
    -------
    EdgeTable
        ``(edges, first, counts)``:
    edges : (k, 2) int64 array
        Sorted vertex pairs, in lexicographic order.
    first : (k,) int64 array
        Each edge's first row in :func:`triangle_edges` (edge ``(first // m)`` of triangle ``first % m``).
    counts : (k,) int64 array
        Triangles using each edge.
    """
    E = triangle_edges(F)
    if not len(E):
        empty = np.zeros(0, np.int64)
        return EdgeTable(np.zeros((0, 2), np.int64), empty, empty)
    n = int(E[:, 1].max()) + 1  # E[:, 0] <= E[:, 1]: a key below n * n, far inside int64 for any mesh in memory
    key, first, counts = np.unique(E[:, 0] * n + E[:, 1], return_index=True, return_counts=True)
    return EdgeTable(np.stack(np.divmod(key, n), axis=1), first.astype(np.int64), counts.astype(np.int64))


def boundary_edges(F: ArrayLike) -> IntArray:
    """Edges used by exactly one triangle: the outline of the mesh.

    Parameters
    ----------
    F : (m, 3) int64 array

    Returns
    -------
    (k, 2) int64 array
        Sorted vertex pairs, in lexicographic order.
    """
    return unique_edges(F).boundary


def face_adjacency(F: IntArray) -> IntArray:
    """Pairs of triangles that share an edge.

    Parameters
    ----------
    F : (m, 3) int64 array

    Returns
    -------
    pairs : (k, 2) int64 array
        Each row is two face indices; where more than two faces share an
        edge (non-manifold), consecutive ones are paired.
    """
    m = len(F)
    edges = triangle_edges(F)
    key = edges[:, 0] * (int(edges.max()) + 1 if m else 1) + edges[:, 1]  # one integer per edge
    order = np.argsort(key)  # the order among an edge's faces does not matter
    key, owner = key[order], np.tile(np.arange(m, dtype=np.int64), 3)[order]
    same = key[1:] == key[:-1]
    pairs = np.stack([owner[:-1][same], owner[1:][same]], axis=1)
    return cast(IntArray, pairs[pairs[:, 0] != pairs[:, 1]])


def vertex_components(n: int, F: IntArray, face_labels: IntArray | None = None) -> tuple[IntArray, int]:
    """Connected components of the vertices through the triangles.

    Parameters
    ----------
    n : int
        Number of vertices.
    F : (m, 3) int64 array
    face_labels : (m,) int64 array, optional
        Component of each face, numbered from 0, where faces sharing a vertex
        share a component (as ``consistent_angles`` returns them); saves
        walking the mesh again.

    Returns
    -------
    labels : (n,) int64 array
        Component of each vertex, numbered 0..c-1 in order of first vertex;
        -1 for vertices used by no triangle.
    count : int
        Number of components c.
    """
    used = np.zeros(n, bool)
    used[F.ravel()] = True
    if face_labels is None:
        rows = F[:, [0, 1, 2]].ravel()
        cols = F[:, [1, 2, 0]].ravel()
        graph = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
        _, raw = connected_components(graph, directed=False)
    else:
        raw = np.zeros(n, np.int64)
        raw[F.ravel()] = np.repeat(face_labels, 3)
    # Renumber so that components are ordered by their smallest vertex and
    # unused vertices (each a singleton component) get -1.
    first = np.full(raw.max() + 1 if n else 0, n, dtype=np.int64)
    np.minimum.at(first, raw[used], np.flatnonzero(used))
    valid = np.flatnonzero(first < n)
    rank = np.full(len(first), -1, dtype=np.int64)
    rank[valid[np.argsort(first[valid])]] = np.arange(len(valid))
    labels = rank[raw]
    labels[~used] = -1
    return labels.astype(np.int64), len(valid)

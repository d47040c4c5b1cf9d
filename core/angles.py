"""Rotation angles made consistent across neighbouring triangles.

``atan2`` gives each triangle's rotation only up to a multiple of 2*pi. A part
of the shape that turns by more than 180 degrees then gets angles that jump
by 2*pi between neighbours, and the interpolation folds there. We walk a
spanning tree of the triangle adjacency and give each triangle the angle of
its parent plus the (wrapped) difference between them, which removes every
jump; the tree sums are computed by pointer jumping, so there is no Python
loop over triangles.
"""

from __future__ import annotations

from typing import Literal, cast, overload

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components

from .arraytypes import FloatArray, IntArray
from .geometry import face_adjacency, wrap_angle

__all__ = ["consistent_angles", "angle_forest", "AngleForest"]

#: What :func:`angle_forest` returns: the parent, component and root arrays of a BFS forest of the faces.
AngleForest = tuple[IntArray, IntArray, IntArray]


def _links(F: IntArray) -> tuple[IntArray, IntArray | None]:
    """Pairs of faces to walk: shared edges, plus shared vertices between pieces.

    Faces that touch only at a vertex (a bow-tie) belong to one vertex
    component and one anchor, so their angles must agree too; they are
    linked at a shared vertex, but only where no edge path joins them.

    Returns the links, (k, 2) int64, and the component of each face under
    them if it is already known (one edge-connected piece), else None.
    """
    m = len(F)
    pairs = face_adjacency(F)
    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(m, m))
    count, piece = connected_components(graph, directed=False)
    if count == 1:
        return pairs, piece  # one edge-connected piece: nothing to join at vertices
    vertex = F.ravel()
    order = np.argsort(vertex, kind="stable")
    face = np.repeat(np.arange(m), 3)[order]
    starts = np.unique(vertex[order], return_index=True)[1]
    first = np.repeat(face[starts], np.diff(np.append(starts, len(face))))
    joint = piece[first] != piece[face]
    return np.concatenate([pairs, np.stack([first[joint], face[joint]], axis=1)]), None


def _spanning_forest(m: int, pairs: IntArray, labels: IntArray | None = None) -> AngleForest:
    """Parent of each face in a BFS forest of the face links.

    A virtual node ``m`` is joined to one face of every component, so one
    breadth-first search covers them all; roots have parent ``m``.
    ``labels``, the components of the links, are computed if not given.
    """
    if labels is None:
        graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(m, m))
        _, labels = connected_components(graph, directed=False)
    roots = np.unique(labels, return_index=True)[1]
    rows = np.concatenate([pairs[:, 0], np.full(len(roots), m)])
    cols = np.concatenate([pairs[:, 1], roots])
    forest = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(m + 1, m + 1)).tocsr()
    _, parent = breadth_first_order(forest, m, directed=False, return_predecessors=True)
    parent[m] = m
    return parent.astype(np.int64), cast(IntArray, labels), roots


def angle_forest(F: IntArray) -> AngleForest:
    """The spanning forest :func:`consistent_angles` walks, to reuse for many angle sets of one mesh.

    Parameters
    ----------
    F : (m, 3) int64 array

    Returns
    -------
    tuple
        Pass it as ``forest`` (e.g. for every key of a sequence).
    """
    return _spanning_forest(len(F), *_links(F))


@overload
def consistent_angles(theta: FloatArray, F: IntArray, weights: FloatArray | None = ..., turns: int = ...,
                      return_labels: Literal[False] = ..., forest: AngleForest | None = ...) -> FloatArray: ...
@overload
def consistent_angles(theta: FloatArray, F: IntArray, weights: FloatArray | None, turns: int,
                      return_labels: Literal[True],
                      forest: AngleForest | None = ...) -> tuple[FloatArray, IntArray]: ...
@overload
def consistent_angles(theta: FloatArray, F: IntArray, weights: FloatArray | None = ..., turns: int = ..., *,
                      return_labels: Literal[True],
                      forest: AngleForest | None = ...) -> tuple[FloatArray, IntArray]: ...
def consistent_angles(theta: FloatArray, F: IntArray, weights: FloatArray | None = None, turns: int = 0,
                      return_labels: bool = False,
                      forest: AngleForest | None = None) -> FloatArray | tuple[FloatArray, IntArray]:
    """Unwrap per-triangle angles so that neighbours differ by less than pi.

    Neighbours are faces sharing an edge; pieces of one vertex component that
    touch only at a vertex are linked there as well.

    Parameters
    ----------
    theta : (m,) float64 array
        Raw angles, each known only modulo 2*pi (e.g. from ``atan2``).
    F : (m, 3) int64 array
        Triangles; faces that share an edge are neighbours.
    weights : (m,) float64 array, optional
        Weights (e.g. start areas) of the per-component mean angle.
    turns : int, optional
        Extra whole turns added to every triangle.
    return_labels : bool, optional
        Also return the component of each face.
    forest : tuple, optional
        ``angle_forest(F)``, if it is already known.

    Returns
    -------
    angles : (m,) float64 array
        Angles equal to ``theta`` modulo 2*pi, with the weighted mean over
        each component in (-pi, pi] plus ``2*pi*turns``.
    labels : (m,) int64 array
        Only with ``return_labels``: the component of each face, numbered
        from 0. Faces are linked through shared edges and, between pieces,
        shared vertices, so these are the mesh's vertex-connected components.
    """
    m = len(theta)
    if m == 0:
        return (theta.copy(), np.zeros(0, np.int64)) if return_labels else theta.copy()
    parent, labels, roots = _spanning_forest(m, *_links(F)) if forest is None else forest
    step = np.append(theta, 0.0)
    inner = parent[:m] != m
    step[:m][inner] = wrap_angle(theta[inner] - theta[parent[:m][inner]])
    # Pointer jumping: after k rounds each face holds the sum of the steps
    # on the 2**k nearest links of its path to the root.
    total, up = step, parent
    while np.any(up != m):
        total = total + total[up]
        up = up[up]
    total = total[:m]
    w = np.ones(m) if weights is None else np.abs(weights)
    # The mean is taken about each root's own angle, which atan2 put in
    # (-pi, pi]: a shape turned by exactly pi then stays at +pi.
    root = total[roots]
    spread = np.bincount(labels, w * (total - root[labels])) / np.maximum(np.bincount(labels, w), 1e-300)
    mean = root + spread
    shift = -2 * np.pi * np.ceil((mean - np.pi) / (2 * np.pi) - 1e-12)
    angles = total + shift[labels] + 2 * np.pi * turns
    return (angles, labels.astype(np.int64)) if return_labels else angles

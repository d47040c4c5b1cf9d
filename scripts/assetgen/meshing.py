"""Meshing with Shewchuk's Triangle (the ``triangle`` package)."""

from __future__ import annotations

import numpy as np
import triangle

from .params import MIN_ANGLE_DEG


def quality_mesh(boundary, max_area, min_angle=MIN_ANGLE_DEG):
    """Quality-triangulate the interior of one closed boundary.

    Parameters
    ----------
    boundary : numpy.ndarray, shape (n, 2)
        Counter-clockwise boundary points (simple polygon).
    max_area : float
        Maximum triangle area.
    min_angle : float
        Minimum angle (degrees) asked of the quality refinement.

    Returns
    -------
    vertices : numpy.ndarray, shape (m, 2)
        Mesh vertices; the first ``n`` are the boundary points in order.
    faces : numpy.ndarray, shape (k, 3)
        Counter-clockwise triangles (0-based).
    """
    n = len(boundary)
    segments = np.column_stack([np.arange(n), (np.arange(n) + 1) % n])
    opts = "pq%.1fa%.8fQ" % (min_angle, max_area)
    mesh = triangle.triangulate({"vertices": boundary, "segments": segments}, opts)
    vertices = np.asarray(mesh["vertices"], dtype=float)
    faces = np.asarray(mesh["triangles"], dtype=np.int64)
    return vertices, orient_ccw(vertices, faces)


def triangle_areas(vertices, faces):
    """Return the signed area of every triangle.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Vertex positions.
    faces : numpy.ndarray, shape (k, 3)
        Triangles (0-based).

    Returns
    -------
    numpy.ndarray, shape (k,)
        Signed areas, positive for counter-clockwise triangles.
    """
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    e1, e2 = b - a, c - a
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def orient_ccw(vertices, faces):
    """Flip clockwise triangles so that every face is counter-clockwise.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Vertex positions.
    faces : numpy.ndarray, shape (k, 3)
        Triangles (0-based).

    Returns
    -------
    numpy.ndarray, shape (k, 3)
        Counter-clockwise triangles.
    """
    faces = faces.copy()
    flip = triangle_areas(vertices, faces) < 0
    faces[flip] = faces[flip][:, ::-1]
    return faces


def merge_meshes(parts):
    """Concatenate several meshes into one with shifted face indices.

    Parameters
    ----------
    parts : sequence of (vertices, faces)
        Meshes to merge.

    Returns
    -------
    vertices : numpy.ndarray
        Stacked vertices.
    faces : numpy.ndarray
        Stacked faces, indices offset per part.
    """
    offsets = np.cumsum([0] + [len(v) for v, _ in parts])
    vertices = np.vstack([v for v, _ in parts])
    faces = np.vstack([f + off for (_, f), off in zip(parts, offsets)])
    return vertices, faces


def components(n, faces):
    """The connected components of a mesh's vertex graph, in the order of their first vertex.

    Parameters
    ----------
    n : int
        Number of vertices.
    faces : numpy.ndarray, shape (k, 3)
        Triangles (0-based).

    Returns
    -------
    list of numpy.ndarray
        Sorted vertex indices of each component (a vertex in no face is one on its own).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    faces = np.asarray(faces, dtype=np.int64)
    rows = faces[:, [0, 1, 2]].ravel()
    cols = faces[:, [1, 2, 0]].ravel()
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    parts = [np.flatnonzero(labels == label) for label in np.unique(labels)]
    return sorted(parts, key=lambda part: part[0])

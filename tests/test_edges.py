"""Every edge of a mesh once: :func:`core.geometry.unique_edges` and the mesh's kept ``edge_table``.

The outline and the wireframe of the canvas, the raster's anti-aliased
outline and the test hooks' edge error all read it; it must say what
``np.unique`` over the edge rows says, in the same order.
"""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.core import Mesh
from shapeinterp.core.geometry import boundary_edges, triangle_edges, unique_edges


def test_two_triangles_share_one_edge():
    # 0--1
    # | /|
    # |/ |
    # 2--3
    F = np.array([[0, 2, 1], [1, 2, 3]])
    edges, first, counts = unique_edges(F)
    assert edges.tolist() == [[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]
    assert counts.tolist() == [1, 1, 2, 1, 1]
    # rows of triangle_edges: corners (0, 1) of both faces, then (1, 2), then (2, 0); the shared edge is first
    # face 1's corners (0, 1), row 1 (face 0's corners (1, 2) are row 2)
    assert first.tolist() == [4, 0, 1, 5, 3]
    assert boundary_edges(F).tolist() == [[0, 1], [0, 2], [1, 3], [2, 3]]


@pytest.mark.parametrize("seed", range(40))
def test_the_same_as_unique_over_the_edge_rows(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 40))
    F = rng.integers(0, n, size=(int(rng.integers(1, 60)), 3))
    table = unique_edges(F)
    expected = np.unique(triangle_edges(F), axis=0, return_index=True, return_counts=True)
    for mine, theirs in zip(table, expected):
        np.testing.assert_array_equal(mine, theirs)
        assert mine.dtype == np.int64
    np.testing.assert_array_equal(table.boundary, expected[0][expected[2] == 1])


def test_vertex_numbers_beyond_32_bits_keep_their_pairs_apart():
    big = 3_000_000_000  # the key is a * n + b: far past int32, inside int64
    F = np.array([[0, big, big - 1], [big - 1, big, 1]])
    edges, _, counts = unique_edges(F)
    assert edges.tolist() == [[0, big - 1], [0, big], [1, big - 1], [1, big], [big - 1, big]]
    assert counts.tolist() == [1, 1, 1, 1, 2]


def test_no_faces_no_edges():
    edges, first, counts = unique_edges(np.zeros((0, 3), np.int64))
    assert edges.shape == (0, 2) and first.shape == counts.shape == (0,)


def test_a_mesh_keeps_its_table_read_only():
    mesh = Mesh.from_arrays([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]], [[0, 1, 2], [1, 3, 2]])
    table = mesh.edge_table
    assert mesh.edge_table is table  # computed once
    assert table.boundary.tolist() == [[0, 1], [0, 2], [1, 3], [2, 3]]
    for array in table:
        with pytest.raises(ValueError):
            array[...] = 0

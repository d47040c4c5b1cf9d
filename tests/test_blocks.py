"""Frames in blocks: ``frames(times)`` of every interpolator equals ``at(t)`` frame by frame.

With cholespy, ARAP frames are solved FRAME_BLOCK at a time in one
multi-column solve, so they may differ from the one-frame path by rounding
(1e-12 of the mesh size allowed); SuperLU solves them one at a time, bit for
bit those of ``at``; at t = 0, t = 1 and key times they are the input poses
exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp

from shapeinterp.core import ARAPInterpolator, ArrayError, LinearInterpolator
from shapeinterp.core.arap_system import FRAME_BLOCK, solves_in_blocks
from shapeinterp.core.solvers import AUTO_CHOLESPY_MIN, factor
from shapeinterp.core.keyframes import KeyframeInterpolator

from .meshgen import extent, grid_mesh, keyed_grid, smooth_pose, union

#: More times than two blocks, with the ends, repeats and extrapolation among them.
TIMES = [0.0, 0.05, 1.0, 0.5, 0.5, -0.3, 1.4] + list(np.linspace(0.01, 0.99, 2 * FRAME_BLOCK + 2))


@pytest.fixture(scope="module")
def grid():
    return keyed_grid()


@pytest.fixture(scope="module")
def pieces():
    """Two grids apart and one unused vertex: several components, translated apart, an unused path."""
    P, F = union(grid_mesh(4, 3, 1.0, 1.0, jitter=0.2, rng=5), grid_mesh(3, 3, 1.0, 1.0, rng=6, origin=(3.0, 0.0)),
                 unused=[(9.0, 9.0)])
    return P, F, smooth_pose(P, 7, angle=1.1, bend=0.5, shift=(0.3, 0.8))


class _Counting:
    """A factorization that counts its solves and the columns of each."""

    def __init__(self, factor):
        self._factor, self.columns = factor, []
        self.n = factor.n

    def solve(self, b):
        self.columns.append(b.shape[1] if b.ndim == 2 else 1)
        return self._factor.solve(b)


def _check_equal(frames, at, times, P, exact):
    assert frames.shape == (len(times), len(P), 2) and frames.dtype == np.float64
    for X, t in zip(frames, times):
        Y = at(t)
        if t in exact:
            assert np.array_equal(X, exact[t]), t
        assert np.abs(X - Y).max() <= 1e-12 * extent(P), t


@pytest.mark.parametrize("solver", ["splu", "cholespy"])
@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("anchor", [0, "centroid", 17])
def test_arap_frames_are_its_frames(grid, solver, threads, anchor):
    P, F, (Q, _, _) = grid
    arap = ARAPInterpolator(P, Q, F, anchor=anchor, solver=solver, threads=threads)
    _check_equal(arap.frames(TIMES), arap.at, TIMES, P, {0.0: P, 1.0: Q})


@pytest.mark.parametrize("anchor", [(0, 25), "centroid"])
def test_arap_frames_of_pieces_follow_each_anchor(pieces, anchor):
    P, F, Q = pieces
    arap = ARAPInterpolator(P, Q, F, anchor=0)
    frames = arap.frames(TIMES, anchor=anchor)
    _check_equal(frames, lambda t: arap.at(t, anchor=anchor), TIMES, P, {0.0: P, 1.0: Q})
    probe = ARAPInterpolator(P, Q, F, anchor=anchor)  # the anchor of these frames alone, not the interpolator's
    assert arap.anchor == 0
    W = probe._anchoring.weights[:, None]
    for X, t in zip(frames, TIMES):  # the anchor's path: where its points are in the frame
        np.testing.assert_allclose(probe._component_sum(W * X), probe.anchor_points(t), rtol=0,
                                   atol=1e-12 * extent(P))
    line = P[-1] + np.array(TIMES)[:, None] * (Q[-1] - P[-1])  # the unused vertex: on its line
    np.testing.assert_allclose(frames[:, -1], line, rtol=0, atol=1e-12 * extent(P))


def test_one_multi_column_solve_per_block(grid):
    P, F, (Q, _, _) = grid
    arap = ARAPInterpolator(P, Q, F, solver="cholespy")
    arap._factor = counting = _Counting(arap._factor)
    arap.frames(TIMES)
    inner = sum(t not in (0.0, 1.0) for t in TIMES)
    assert inner % FRAME_BLOCK  # a last, shorter block
    assert counting.columns == [2 * FRAME_BLOCK] * (inner // FRAME_BLOCK) + [2 * (inner % FRAME_BLOCK)]
    assert len(counting.columns) == math.ceil(inner / FRAME_BLOCK)


@pytest.mark.parametrize("solver", ["splu", "auto"])
def test_superlu_solves_one_frame_at_a_time_bit_for_bit(grid, solver):
    P, F, (Q, _, _) = grid
    arap = ARAPInterpolator(P, Q, F, solver=solver, anchor="centroid")
    assert not solves_in_blocks(solver, len(P)) and type(arap._factor).__name__ == "_Splu"
    arap._factor = counting = _Counting(arap._factor)
    frames = arap.frames(TIMES)
    assert counting.columns == [2] * sum(t not in (0.0, 1.0) for t in TIMES)
    for X, t in zip(frames, TIMES):
        assert np.array_equal(X, arap.at(t)), t


def test_solves_in_blocks_names_the_factorization_auto_makes():
    assert solves_in_blocks("cholespy", 10) and not solves_in_blocks("splu", 10 ** 6)
    assert solves_in_blocks("auto", AUTO_CHOLESPY_MIN) and not solves_in_blocks("auto", AUTO_CHOLESPY_MIN - 1)
    assert factor(sp.eye(AUTO_CHOLESPY_MIN, format="coo"), "auto").__class__.__name__ == "_Cholespy"
    assert factor(sp.eye(AUTO_CHOLESPY_MIN - 1, format="coo"), "auto").__class__.__name__ == "_Splu"


def test_linear_frames_are_its_frames_bit_for_bit(grid):
    P, F, (Q, _, _) = grid
    lin = LinearInterpolator(P, Q, F)
    frames = lin.frames(TIMES)
    for X, t in zip(frames, TIMES):
        assert np.array_equal(X, lin.at(t)), t


@pytest.mark.parametrize("method", ["arap", "linear"])
@pytest.mark.parametrize("interpolation", ["piecewise", "smooth"])
def test_sequence_frames_are_its_frames(grid, method, interpolation):
    P, F, keys = grid
    key_times = (0.0, 0.7, 1.5, 3.0)
    seq = KeyframeInterpolator(P, F, list(zip(key_times, [P, *keys], ["linear", "easeInOutSine", "linear", "linear"])),
                               method=method, interpolation=interpolation, anchor=3)
    times = list(key_times) + [-0.5, 3.4] + list(np.linspace(0.02, 2.98, 2 * FRAME_BLOCK + 1))
    exact = dict(zip(key_times, [P, *keys]))
    _check_equal(seq.frames(times), seq.at, times, P, exact)
    _check_equal(seq.frames(times, anchor="centroid") if method == "arap" else seq.frames(times),
                 (lambda t: seq.at(t, anchor="centroid")) if method == "arap" else seq.at, times, P, exact)


def test_sequence_frames_of_pieces(pieces):
    P, F, Q = pieces
    seq = KeyframeInterpolator(P, F, [(0.0, P), (1.0, Q), (2.0, P)], anchor="centroid")
    times = list(np.linspace(-0.2, 2.2, FRAME_BLOCK + 5))
    _check_equal(seq.frames(times), seq.at, times, P, {})


def test_frames_refuse_bad_times(grid):
    P, F, (Q, _, _) = grid
    arap = ARAPInterpolator(P, Q, F)
    seq = KeyframeInterpolator(P, F, [(0.0, P), (1.0, Q)])
    for interp in (arap, LinearInterpolator(P, Q, F), seq):
        assert interp.frames([]).shape == (0, len(P), 2)
        assert interp.frames(np.array([0.25])).shape == (1, len(P), 2)
        with pytest.raises(ArrayError, match="1-D"):
            interp.frames(0.5)
        with pytest.raises(ArrayError, match="1-D"):
            interp.frames(np.zeros((2, 2)))
        with pytest.raises(ArrayError, match="finite"):
            interp.frames([0.5, float("nan")])
        with pytest.raises(ArrayError, match="real number"):
            interp.frames([0.5, "1"])

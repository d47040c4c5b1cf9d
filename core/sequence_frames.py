"""The frames of a keyframe sequence: one at a time (``at``) or several at once (``frames``).

A mixin of :class:`core.keyframes.KeyframeInterpolator`. ``frames(times)``
computes each frame's right-hand side as ``at`` does and solves the systems
of ``FRAME_BLOCK`` frames in one multi-column solve where the solver gains
from it
(:meth:`core.arap_system.ARAPSystem._solve_blocks`); at a key's time a frame
is that key's pose, bit for bit, in both.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .anchor import Anchor
from .arap_system import as_times
from .arraytypes import ComplexArray, FloatArray
from .sequence_anchor import SequenceAnchor
from .sequence_keys import Key

__all__ = ["SequenceFrames"]


class SequenceFrames:
    """The frames of :class:`core.keyframes.KeyframeInterpolator` (a mixin).

    The sequence has ``method``, ``keys``, ``P``, ``_poses`` (K, 2 n), and
    the methods ``_time``, ``key_index``, ``_basis`` and ``_rhs``; from
    :class:`core.arap_system.ARAPSystem` it has ``_anchoring_for``,
    ``_solve_system``, ``_solve_blocks``, ``_translate``, ``_one_piece`` and
    ``_used``.
    """

    # What the sequence provides (annotations only: no class attributes).
    method: str
    keys: tuple[Key, ...]
    P: FloatArray
    _poses: FloatArray
    _one_piece: bool
    _used: np.ndarray
    _time: Callable[[float], float]
    key_index: Callable[[float], int | None]
    _basis: Callable[[float], tuple[int, FloatArray]]
    _rhs: Callable[[int, FloatArray], ComplexArray]
    _anchoring_for: Callable[[Anchor | Sequence[int] | None], SequenceAnchor]
    _solve_system: Callable[[ComplexArray], FloatArray]
    _solve_blocks: Callable[..., None]
    _translate: Callable[[FloatArray, SequenceAnchor, FloatArray], FloatArray]

    def at(self, time: float, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Vertex positions at a time.

        Parameters
        ----------
        time : float
            Seconds, as the keys' times; outside them the end segments
            continue on straight lines.
        anchor : int, "centroid", sequence of int, or None
            The anchor of this frame alone (ARAP; O(K n) more work).

        Returns
        -------
        (n, 2) float64 array
            A new array; at a key's time a copy of its pose.

        Raises
        ------
        ArrayError
            A time that is not a finite real number, or too far outside
            the keys' times; a refused anchor (``AnchorError``).
        """
        time = self._time(time)
        a = self._anchoring_for(anchor) if self.method == "arap" else None
        k = self.key_index(time)
        if k is not None:
            return np.array(self.keys[k].pose)
        first, w = self._basis(time)
        if self.method == "linear":
            return self._blend_poses(first, w)
        return self._finish(self._solve_system(self._rhs(first, w)), (first, w), cast(SequenceAnchor, a))

    def frames(self, times: ArrayLike, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Vertex positions at several times: ``frames(times)[j]`` equals ``at(times[j], anchor)``.

        With cholespy, ARAP frames are solved ``FRAME_BLOCK`` at a time in one
        multi-column solve, so they may differ from :meth:`at`'s by rounding
        (about 1e-16 of the mesh size); with SuperLU they are solved one at a
        time, bit for bit :meth:`at`'s. At a key's time a frame is its pose
        exactly.

        Parameters
        ----------
        times : (k,) array_like of float
        anchor : int, "centroid", sequence of int, or None
            As in :meth:`at`.

        Returns
        -------
        (k, n, 2) float64 array

        Raises
        ------
        ArrayError
            ``times`` not a 1-D sequence; what :meth:`at` raises.
        """
        ts = [self._time(cast(float, t)) for t in as_times(times)]
        a = self._anchoring_for(anchor) if self.method == "arap" else None
        out = np.empty((len(ts), len(self.P), 2))
        solved = []
        for j, time in enumerate(ts):
            k = self.key_index(time)
            if k is not None:
                out[j] = self.keys[k].pose
                continue
            basis = self._basis(time)
            if self.method == "linear":
                out[j] = self._blend_poses(*basis)
            else:
                solved.append((j, basis))
        if solved:
            self._solve_blocks(out, solved, lambda basis: self._rhs(*basis),
                               lambda X, basis: self._finish(X, basis, cast(SequenceAnchor, a)))
        return out

    def _finish(self, X: FloatArray, basis: tuple[int, FloatArray], a: SequenceAnchor) -> FloatArray:
        """A solved frame X moved to its anchor's points, unused vertices blended (X is changed)."""
        X = self._translate(X, a, a.points(*basis))
        if not self._one_piece:
            unused = ~self._used
            X[unused] = self._blend_poses(*basis)[unused]
        return X

    def _blend_poses(self, first: int, w: FloatArray) -> FloatArray:
        return (w @ self._poses[first:first + len(w)]).reshape(-1, 2)

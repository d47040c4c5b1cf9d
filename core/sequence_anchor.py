"""The anchor of a keyframe sequence: what follows the keys' anchor points (ARAP).

As in the two-pose :class:`~core.interpolate.ARAPInterpolator`, each
component's anchor point (a pinned vertex or its area-weighted centroid)
moves on a path of its own, here the same blend of the keys' anchor points
as the frame's of the keys' values; the solved frame is translated onto it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from .anchor import Anchor
from .arraytypes import FloatArray
from .errors import ArrayError
from .sequence_keys import Key

__all__ = ["SequenceAnchor", "SequenceAnchoring"]


@dataclass(frozen=True, eq=False)
class SequenceAnchor:
    """An anchor resolved against a sequence (cf. :class:`core.anchor.AnchorSnapshot`).

    Attributes
    ----------
    anchor, pinned, weights, pin
        As in :class:`~core.anchor.AnchorSnapshot`.
    keys : (K, c, 2) float64 array
        Each component's anchor point in each key.
    """

    anchor: Anchor
    pinned: tuple[int, ...]
    weights: FloatArray
    pin: int | None
    keys: FloatArray

    def __post_init__(self) -> None:
        for array in (self.weights, self.keys):
            array.setflags(write=False)

    def points(self, first: int, w: np.ndarray) -> np.ndarray:
        """(c, 2): the anchor points blended by weights ``w`` of keys ``first, first + 1, ...``."""
        keys = self.keys[first:first + len(w)]
        return cast(FloatArray, (w @ keys.reshape(len(w), -1)).reshape(keys.shape[1:]))


class SequenceAnchoring:
    """The anchor part of :class:`core.keyframes.KeyframeInterpolator` (a mixin).

    The sequence has ``method``, ``keys``, ``_poses`` (K, 2 n), ``_anchoring``
    and, from :class:`core.arap_system.ARAPSystem`, ``_anchor_weights``,
    ``_anchoring_for`` and ``_component_sum``; ``_basis(time)`` and
    ``_time(time)`` come from the sequence.
    """

    # What the sequence provides (annotations only: no class attributes).
    method: str
    keys: tuple[Key, ...]
    _poses: FloatArray
    _anchoring: SequenceAnchor | None  # None for method="linear"
    _anchor_weights: Callable[[Anchor | Sequence[int] | None],
                              tuple[Anchor, tuple[int, ...], FloatArray, int | None]]
    _anchoring_for: Callable[[Anchor | Sequence[int] | None], SequenceAnchor]
    _component_sum: Callable[[FloatArray], FloatArray]
    _time: Callable[[float], float]
    _basis: Callable[[float], tuple[int, FloatArray]]

    @property
    def anchor(self) -> Anchor | None:
        """int, "centroid", tuple of int, or None : the anchor (None for ``method="linear"``)."""
        return None if self._anchoring is None else self._anchoring.anchor

    def set_anchor(self, anchor: Anchor | Sequence[int] | None) -> None:
        """Choose what follows the keys' anchor points; O(K n), no new factorization (ARAP).

        The new anchor is checked and prepared whole, then swapped in as one
        attribute: a frame computed meanwhile in another thread uses wholly
        the old anchor or wholly the new one.

        Raises
        ------
        AnchorError
            An anchor :func:`core.anchor.resolve_anchor` refuses (the old one is kept).
        ArrayError
            ``method="linear"``, which has no anchor.
        """
        if self.method != "arap":
            raise ArrayError("set_anchor needs method='arap'; linear frames have no anchor")
        self._anchoring = self._snapshot(anchor)

    def _snapshot(self, anchor: Anchor | Sequence[int] | None) -> SequenceAnchor:
        anchor, pinned, W, pin = self._anchor_weights(anchor)
        poses = self._poses.reshape(len(self.keys), -1, 2)
        points = np.stack([self._component_sum(W[:, None] * X) for X in poses])
        return SequenceAnchor(anchor=anchor, pinned=pinned, weights=W, pin=pin, keys=points)

    def anchor_points(self, time: float, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Where each component's anchor point is at a time (ARAP).

        Parameters
        ----------
        time : float
        anchor : int, "centroid", sequence of int, or None

        Returns
        -------
        (c, 2) float64 array
        """
        if self.method != "arap":
            raise ArrayError("anchor_points needs method='arap'; linear frames have no anchor")
        a = self._anchoring_for(anchor)
        return a.points(*self._basis(self._time(time)))

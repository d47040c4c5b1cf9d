"""Frames computed from the document, and the one cache that keeps them.

A :class:`Frame` is the animation at one time in one method; its
distortion is measured when first asked for (ghosts never ask).
:class:`DerivedCache` is the session's only cache of what is derived from
the document: frames keyed by ``(document revision, method, t, anchor)``
(least recently used first out), and one value per name (the fitted box,
the anchor's path...) keyed by the revision and whatever else it depends
on. A new revision (an edit, an undo) misses, so nothing derived can go
stale; undo returns to an old revision and finds its frames again.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Callable, Hashable

import numpy as np

__all__ = ["Frame", "Twin", "DerivedCache", "FRAME_CAPACITY"]

#: Frames kept by default: the current one, the side-by-side twin and a few steps back and forth.
FRAME_CAPACITY = 8


@dataclass(frozen=True, eq=False)
class Frame:
    """One computed frame: positions at a time, in a method, and their distortion.

    Attributes
    ----------
    t : float
        The timeline's fraction (0..1).
    mode : str
        The method (:data:`core.METHODS`).
    X : (n, 2) float64 array
    distortion : core.Distortion
        Measured on first use by ``measure(X)``.
    """

    t: float
    mode: str
    X: np.ndarray
    measure: Callable[[np.ndarray], Any] = field(repr=False)

    @cached_property
    def distortion(self):
        """core.Distortion : per-triangle distortion of :attr:`X` (measured once)."""
        return self.measure(self.X)


@dataclass(frozen=True)
class Twin:
    """The other method's frame, drawn beside the current one (side by side).

    Attributes
    ----------
    frame : Frame
    offset : (2,) float64 array
        World shift of the twin (to the right of the current method's box).
    labels : (str, str)
        Names of the current method and of the twin.
    box : (lo, hi) pair of (2,) float64 arrays
        The current method's world box (the twin's is shifted by ``offset``).
    """

    frame: Frame
    offset: np.ndarray
    labels: tuple
    box: tuple


class DerivedCache:
    """What the session computed from the document, keyed by the document's revision.

    Parameters
    ----------
    capacity : int
        Frames kept per group (:attr:`capacity` can be raised, e.g. for the onion skin's reach).
    """

    def __init__(self, capacity: int = FRAME_CAPACITY):
        self._frames: dict[Hashable, OrderedDict[Hashable, Frame]] = {}  # group -> its frames, oldest first
        self._values: dict[str, tuple[Hashable, Any]] = {}
        self.capacity = capacity
        self.solves = 0  # frames computed (misses), for tests and logs

    def frame(self, key: Hashable, compute: Callable[[], Frame], group: Hashable = None) -> Frame:
        """The frame of ``key`` (``(revision, method, t, anchor)``), computed by ``compute()`` on a miss.

        Each ``group`` (the method) keeps :attr:`capacity` frames of its own, so the side-by-side twin's
        frames never push out the onion skin's.
        """
        frames = self._frames.setdefault(group, OrderedDict())
        if key in frames:
            frames.move_to_end(key)
            return frames[key]
        frame = frames[key] = compute()
        self.solves += 1
        while len(frames) > max(self.capacity, 1):
            frames.popitem(last=False)
        return frame

    def value(self, name: str, key: Hashable, compute: Callable[[], Any]) -> Any:
        """The value ``name`` for ``key`` (one kept per name), computed by ``compute()`` when ``key`` changed."""
        cached = self._values.get(name)
        if cached is None or cached[0] != key:
            cached = self._values[name] = (key, compute())
        return cached[1]

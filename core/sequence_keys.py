"""The keys of a keyframe sequence, checked: (time, pose[, easing]) each, at increasing times."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, Union

import numpy as np
from numpy.typing import ArrayLike

from .easing import Easing, EasingSpec, parse_easing
from .errors import ArrayError
from .mesh import as_vertices
from .times import check_key_times

__all__ = ["Key", "KeyLike", "check_keys"]


class Key(NamedTuple):
    """One key of a sequence: its time in seconds, its pose and its segment's easing."""

    time: float
    pose: np.ndarray
    easing: Easing


#: A key as a sequence takes it: ``(time, pose)`` or ``(time, pose, easing)`` (a :class:`Key` is one).
KeyLike = Union[Key, tuple[float, ArrayLike], tuple[float, ArrayLike, Union[EasingSpec, Easing, None]]]


def check_keys(keys: object, n: int) -> tuple[Key, ...]:
    """Check the keys of a sequence of a mesh of n vertices.

    Parameters
    ----------
    keys : sequence of (time, pose) or (time, pose, easing)
        At least 2, at strictly increasing finite times; each pose (n, 2);
        easing as :func:`core.easing.parse_easing` takes it (default linear).
    n : int
        Vertices of the rest mesh.

    Returns
    -------
    tuple of Key
        Times as floats, poses as read-only float64 copies.

    Raises
    ------
    ArrayError
        Naming the key and what was expected (``keys[2].pose ...``).
    """
    if isinstance(keys, (str, bytes)) or not isinstance(keys, Sequence):
        raise ArrayError(f"keys must be a sequence of (time, pose[, easing]), got {type(keys).__name__}")
    checked = []
    for k, key in enumerate(keys):
        if not isinstance(key, Sequence) or isinstance(key, (str, bytes)) or len(key) not in (2, 3):
            raise ArrayError(f"keys[{k}]: expected (time, pose) or (time, pose, easing), got {key!r}")
        try:
            easing = parse_easing(key[2] if len(key) == 3 else None)
        except ArrayError as exc:
            raise ArrayError(f"keys[{k}].easing: {exc}") from None
        pose = as_vertices(key[1], f"keys[{k}].pose", n=n)
        pose.setflags(write=False)
        checked.append((key[0], pose, easing))
    times = check_key_times([key[0] for key in checked])
    return tuple(Key(t, pose, easing) for t, (_, pose, easing) in zip(times, checked))

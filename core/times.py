"""Times of frames and keys: the one check of a time argument and the limits shared by the interpolators."""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import cast

import numpy as np

from .errors import ArrayError
from .options import check_number

__all__ = ["as_time", "check_key_times", "frame_count", "MAX_TURNS", "MAX_SAMPLES"]

#: Largest number of extra whole turns (``turns``) either way.
MAX_TURNS = 1_000_000
#: Largest number of samples of ``distortion_summary``.
MAX_SAMPLES = 1_000_000


def as_time(t: object, name: str = "t") -> float:
    """``t`` as a float: a real number (Python or numpy, or a 0-d real array), finite.

    Parameters
    ----------
    t : object
    name : str
        What the messages call it.

    Returns
    -------
    float

    Raises
    ------
    ArrayError
        Not a real number (bools are refused), or not finite.
    """
    real = isinstance(t, numbers.Real) and not isinstance(t, (bool, np.bool_))
    if not (real or (isinstance(t, np.ndarray) and t.ndim == 0 and t.dtype.kind in "iuf")):
        raise ArrayError(f"{name} must be a real number, got {t!r}")
    try:
        value = float(t)  # type: ignore[arg-type]
    except OverflowError:  # an int beyond float64
        digits = len(str(abs(int(cast(numbers.Integral, t)))))
        raise ArrayError(f"{name} must be finite, got an integer of {digits} digits") from None
    if not np.isfinite(value):
        raise ArrayError(f"{name} must be finite, got {value}")
    return value


def check_key_times(times: Sequence[float]) -> tuple[float, ...]:
    """Check key times: at least two, finite, strictly increasing.

    Parameters
    ----------
    times : sequence of float

    Returns
    -------
    tuple of float

    Raises
    ------
    ArrayError
        Naming the key as ``keys[2].time: must be greater than keys[1].time
        (1.0), got 0.5``, the words the scene reader uses too.
    """
    checked: list[float] = []
    for k, t in enumerate(times):
        try:
            value = as_time(t, "")
        except ArrayError as exc:
            raise ArrayError(f"keys[{k}].time: {str(exc).lstrip()}") from None
        if checked and not value > checked[-1]:
            raise ArrayError(f"keys[{k}].time: must be greater than keys[{k - 1}].time ({checked[-1]!r}), "
                             f"got {value!r}")
        checked.append(value)
    if len(checked) < 2:
        raise ArrayError(f"a sequence needs at least 2 keys, got {len(checked)}")
    return tuple(checked)


def frame_count(duration: float, fps: float) -> int:
    """Frames of an animation of ``duration`` seconds at ``fps``: ``duration * fps + 1`` (rounded), at least 2.

    Parameters
    ----------
    duration : float
        Seconds, from the first frame to the last.
    fps : float
        Frames per second, a finite number > 0.

    Returns
    -------
    int

    Raises
    ------
    OptionError
        ``fps`` not a finite number > 0.
    """
    fps = check_number("fps", fps, above=0)
    return max(2, int(round(duration * fps)) + 1)

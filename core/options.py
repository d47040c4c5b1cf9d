"""The one way to check an option: a choice among names, or a number in a range.

Every check raises :class:`core.errors.OptionError` (a ``ValueError``) with a
message naming the parameter, the value given and what is allowed, e.g.
``method must be one of linear, arap; got 'rigid'`` or
``fps must be a number > 0 and <= 1000; got 0``.

>>> check_choice("method", "arap", ("linear", "arap"))
'arap'
>>> check_number("fps", 30, above=0, maximum=1000)
30.0
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Collection
from typing import TypeGuard, TypeVar

import numpy as np

from .errors import OptionError

__all__ = ["check_choice", "check_number", "check_integer", "is_integer"]

T = TypeVar("T")


def is_integer(value: object) -> TypeGuard[numbers.Integral]:
    """True for a Python or numpy integer (not a bool, not an integer-valued float)."""
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


def _allowed(choices: Collection[object]) -> str:
    return ", ".join(str(c) for c in choices)


def check_choice(name: str, value: T, choices: Collection[T]) -> T:
    """``value`` if it is one of ``choices``.

    Parameters
    ----------
    name : str
        The parameter's name, as the user knows it (``"method"``, ``"--method"``).
    value : object
    choices : collection
        The allowed values, in the order the message lists them.

    Returns
    -------
    object
        ``value`` itself.

    Raises
    ------
    core.OptionError
        ``value`` is not among ``choices``.
    """
    try:
        ok = value in choices
    except TypeError:  # an unhashable value asked of a set
        ok = False
    if not ok:
        raise OptionError(f"{name} must be one of {_allowed(choices)}; got {value!r}")
    return value


def _number_text(bound: float) -> str:
    return str(int(bound)) if float(bound).is_integer() and abs(bound) < 1e15 else f"{bound:g}"


def _bounds_text(minimum: float | None, maximum: float | None, above: float | None, below: float | None) -> str:
    parts = [(">", above), (">=", minimum), ("<", below), ("<=", maximum)]
    return " and ".join(f"{sign} {_number_text(bound)}" for sign, bound in parts if bound is not None)


def check_number(name: str, value: object, *, minimum: float | None = None, maximum: float | None = None,
                 above: float | None = None, below: float | None = None) -> float:
    """``value`` as a finite float within the bounds.

    Parameters
    ----------
    name : str
    value : object
        A real number (bools and strings are refused).
    minimum, maximum : float, optional
        Inclusive bounds.
    above, below : float, optional
        Exclusive bounds.

    Returns
    -------
    float

    Raises
    ------
    core.OptionError
        Not a real number, not finite, or outside the bounds.
    """
    bounds = _bounds_text(minimum, maximum, above, below)
    wanted = f"a finite number{' ' + bounds if bounds else ''}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise OptionError(f"{name} must be {wanted}; got {value!r}")
    number = float(value)
    if not math.isfinite(number) or (minimum is not None and number < minimum) \
            or (maximum is not None and number > maximum) or (above is not None and number <= above) \
            or (below is not None and number >= below):
        raise OptionError(f"{name} must be {wanted}; got {value!r}")
    return number


def check_integer(name: str, value: object, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as an int within inclusive bounds.

    Parameters
    ----------
    name : str
    value : object
        A Python or numpy integer; floats (even integer-valued) and bools are refused.
    minimum, maximum : int, optional
        Inclusive bounds.

    Returns
    -------
    int

    Raises
    ------
    core.OptionError
        Not an integer, or outside the bounds.
    """
    bounds = _bounds_text(minimum, maximum, None, None)
    if not is_integer(value):
        raise OptionError(f"{name} must be an integer{' ' + bounds if bounds else ''}; got {value!r}")
    number = int(value)
    if (minimum is not None and number < minimum) or (maximum is not None and number > maximum):
        raise OptionError(f"{name} must be an integer {bounds}; got {number}")
    return number

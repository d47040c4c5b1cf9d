"""Easing curves: how a segment between two keys runs in time.

An easing maps a segment's local time ``u`` in [0, 1] to its parameter
``s = ease(u)``, with ``ease(0) == 0`` and ``ease(1) == 1`` exactly. It is
written as

- ``"linear"`` (``s = u``) or ``"hold"`` (a step: ``s = 0`` until the next
  key, where ``s = 1``);
- a Penner easing under its easings.net name, e.g. ``"easeInOutSine"``,
  ``"easeOutBack"`` (:data:`PENNER`: Sine, Quad, Cubic, Quart, Quint, Expo,
  Circ, Back, Elastic and Bounce, each In, Out and InOut). Back and Elastic
  leave [0, 1] on the way, as on easings.net;
- a CSS cubic Bézier ``[x1, y1, x2, y2]`` (``x1``, ``x2`` in [0, 1], as CSS
  requires, so that the curve is a function of time): ``x(s) = u`` is solved
  by safeguarded Newton steps (bisection where a step leaves the bracket).

:func:`parse_easing` checks a spec and returns an :class:`Easing`, whose
``spec`` is the JSON-ready form (a name or a list of four numbers) and which
is called on arrays. Every problem raises :class:`~core.errors.ArrayError`
with the same words wherever it is found.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from collections.abc import Callable
from typing import Union, cast

import numpy as np
from numpy.typing import ArrayLike

from .arraytypes import FloatArray
from .errors import ArrayError, OptionError

__all__ = ["EASINGS", "PENNER", "BEZIER_PRESETS", "Easing", "EasingSpec", "parse_easing", "ease"]

#: A spec: a name of :data:`EASINGS` or ``[x1, y1, x2, y2]``.
EasingSpec = Union[str, "list[float]", "tuple[float, float, float, float]"]

_FAMILIES = ("Sine", "Quad", "Cubic", "Quart", "Quint", "Expo", "Circ", "Back", "Elastic", "Bounce")
#: The Penner easings, named as on easings.net.
PENNER = tuple(f"ease{kind}{family}" for family in _FAMILIES for kind in ("In", "Out", "InOut"))
#: Every easing name, in display order.
EASINGS = ("linear", "hold", *PENNER)
#: The CSS keywords as cubic Béziers (CSS Easing Functions Level 1).
BEZIER_PRESETS = {"ease": (0.25, 0.1, 0.25, 1.0), "ease-in": (0.42, 0.0, 1.0, 1.0),
                  "ease-out": (0.0, 0.0, 0.58, 1.0), "ease-in-out": (0.42, 0.0, 0.58, 1.0)}
_EXPECTED = (f"expected an easing name ({', '.join(EASINGS[:4])}, ..., see core.easing.EASINGS) "
             "or a cubic Bezier [x1, y1, x2, y2] with x1 and x2 in [0, 1]")

_BACK = 1.70158
_BACK_INOUT = _BACK * 1.525
_ELASTIC = 2 * math.pi / 3
_ELASTIC_INOUT = 2 * math.pi / 4.5


# --- the curves: u is a float64 array in [0, 1] ------------------------------------

#: A curve: the parameter s at local times u (float64 arrays).
Curve = Callable[[FloatArray], FloatArray]


def _in_out(ease_in: Curve) -> Curve:
    """The InOut form of a polynomial or circular ``ease_in``: each half scaled from it."""
    return lambda u: np.where(u < 0.5, ease_in(2 * u) / 2, 1 - ease_in(2 - 2 * u) / 2)


def _power(k: int) -> Curve:
    return lambda u: u ** k


def _circ_in(u: FloatArray) -> FloatArray:
    return 1 - np.sqrt(np.maximum(1 - u * u, 0.0))


def _sine_in(u: FloatArray) -> FloatArray:
    return 1 - np.cos(u * (math.pi / 2))


def _expo_in(u: FloatArray) -> FloatArray:
    return np.where(u == 0.0, 0.0, 2.0 ** (10 * u - 10))


def _expo_in_out(u: FloatArray) -> FloatArray:
    return np.where(u < 0.5, 2.0 ** (20 * u - 10) / 2, (2 - 2.0 ** (10 - 20 * u)) / 2)


def _back_in(u: FloatArray) -> FloatArray:
    return (_BACK + 1) * u ** 3 - _BACK * u ** 2


def _back_in_out(u: FloatArray) -> FloatArray:
    a, b = 2 * u, 2 * u - 2
    c = _BACK_INOUT
    return np.where(u < 0.5, a * a * ((c + 1) * a - c) / 2, (b * b * ((c + 1) * b + c) + 2) / 2)


def _elastic_in(u: FloatArray) -> FloatArray:
    return -(2.0 ** (10 * u - 10)) * np.sin((10 * u - 10.75) * _ELASTIC)


def _elastic_in_out(u: FloatArray) -> FloatArray:
    wave = np.sin((20 * u - 11.125) * _ELASTIC_INOUT)
    return np.where(u < 0.5, -(2.0 ** (20 * u - 10)) * wave / 2, 2.0 ** (10 - 20 * u) * wave / 2 + 1)


def _bounce_out(u: FloatArray) -> FloatArray:
    n, d = 7.5625, 2.75
    return np.select(
        [u < 1 / d, u < 2 / d, u < 2.5 / d],
        [n * u * u, n * (u - 1.5 / d) ** 2 + 0.75, n * (u - 2.25 / d) ** 2 + 0.9375],
        n * (u - 2.625 / d) ** 2 + 0.984375)


def _bounce_in_out(u: FloatArray) -> FloatArray:
    return np.where(u < 0.5, (1 - _bounce_out(1 - 2 * u)) / 2, (1 + _bounce_out(2 * u - 1)) / 2)


def _out_of(ease_in: Curve) -> Curve:
    """The Out form of ``ease_in``: the curve turned by 180 degrees."""
    return lambda u: 1 - ease_in(1 - u)


_INS: dict[str, Curve] = {
    "Sine": _sine_in, "Quad": _power(2), "Cubic": _power(3), "Quart": _power(4), "Quint": _power(5),
    "Expo": _expo_in, "Circ": _circ_in, "Back": _back_in, "Elastic": _elastic_in,
    "Bounce": lambda u: 1 - _bounce_out(1 - u)}
_IN_OUTS: dict[str, Curve] = {
    "Sine": lambda u: (1 - np.cos(math.pi * u)) / 2, "Expo": _expo_in_out, "Back": _back_in_out,
    "Elastic": _elastic_in_out, "Bounce": _bounce_in_out}
_CURVES: dict[str, Curve] = {"linear": lambda u: u, "hold": lambda u: np.zeros_like(u)}
for _family, _ease_in in _INS.items():
    _CURVES[f"easeIn{_family}"] = _ease_in
    _CURVES[f"easeOut{_family}"] = _bounce_out if _family == "Bounce" else _out_of(_ease_in)
    _CURVES[f"easeInOut{_family}"] = _IN_OUTS.get(_family) or _in_out(_ease_in)


# --- the CSS cubic Bezier -----------------------------------------------------------

#: Newton and bisection steps of the Bezier solve at most (bisection alone halves
#: the bracket each step, so 64 reach float64's resolution from [0, 1]).
_BEZIER_STEPS = 64


def _bezier_coefficients(p1: float, p2: float) -> tuple[float, float, float]:
    """Power-basis coefficients (a, b, c) of ``a s^3 + b s^2 + c s`` through 0, p1, p2, 1."""
    c = 3.0 * p1
    b = 3.0 * (p2 - p1) - c
    return 1.0 - c - b, b, c


def _bezier(x1: float, y1: float, x2: float, y2: float, u: FloatArray) -> FloatArray:
    """y at the s where x(s) = u, for every u (vectorised safeguarded Newton)."""
    ax, bx, cx = _bezier_coefficients(x1, x2)
    ay, by, cy = _bezier_coefficients(y1, y2)
    lo, hi = np.zeros_like(u), np.ones_like(u)
    s = u.copy()
    for _ in range(_BEZIER_STEPS):
        x = ((ax * s + bx) * s + cx) * s - u
        if not np.any(x):
            break
        below = x < 0
        lo = np.where(below, s, lo)
        hi = np.where(below, hi, s)
        slope = (3 * ax * s + 2 * bx) * s + cx
        with np.errstate(divide="ignore", invalid="ignore"):
            step = s - x / slope
        inside = np.isfinite(step) & (step > lo) & (step < hi)
        s_next = np.where(inside, step, (lo + hi) / 2)
        if np.array_equal(s_next, s):
            break
        s = s_next
    return cast(FloatArray, ((ay * s + by) * s + cy) * s)


# --- the spec -----------------------------------------------------------------------

@dataclass(frozen=True)
class Easing:
    """A checked easing, called on local times.

    Build it with :func:`parse_easing`.

    Attributes
    ----------
    name : str
        A name of :data:`EASINGS`, or ``"bezier"``.
    bezier : tuple of 4 float or None
        ``(x1, y1, x2, y2)`` of a Bézier easing.
    """

    name: str
    bezier: tuple[float, float, float, float] | None = None

    @property
    def spec(self) -> str | list[float]:
        """str or list of 4 float : the JSON-ready spec (a name, or ``[x1, y1, x2, y2]``)."""
        return list(self.bezier) if self.bezier is not None else self.name

    def __call__(self, u: ArrayLike) -> np.ndarray | float:
        """The parameter s at local times u.

        Parameters
        ----------
        u : float or array_like
            Local times; values are clipped to [0, 1].

        Returns
        -------
        float or float64 array of u's shape
            0 at u = 0 and 1 at u = 1, exactly.
        """
        if isinstance(u, float):  # one segment's parameter, per frame: the cheap path
            u = min(max(u, 0.0), 1.0)
            if u in (0.0, 1.0):
                return u
            return float(self(np.array([u]))[0])
        scalar = np.ndim(u) == 0
        u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
        flat = u.reshape(-1)
        if self.bezier is not None:
            s = _bezier(*self.bezier, flat)
        else:
            s = np.asarray(_CURVES[self.name](flat), dtype=np.float64)
        s = np.where(flat == 1.0, 1.0, np.where(flat == 0.0, 0.0, s)).reshape(u.shape)
        return float(s) if scalar else s


def _real(value: object) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def parse_easing(spec: EasingSpec | Easing | None) -> Easing:
    """Check an easing spec.

    Parameters
    ----------
    spec : str, sequence of 4 numbers, Easing or None
        A name of :data:`EASINGS`, a CSS keyword of :data:`BEZIER_PRESETS`
        (kept as its Bézier), ``[x1, y1, x2, y2]`` with ``x1, x2`` in
        [0, 1] and every number finite; None means ``"linear"``.

    Returns
    -------
    Easing

    Raises
    ------
    ArrayError
        Anything else; the message says what was expected.
    """
    if spec is None:
        return Easing("linear")
    if isinstance(spec, Easing):
        return spec
    if isinstance(spec, str):
        if spec in _CURVES:
            return Easing(spec)
        if spec in BEZIER_PRESETS:
            return Easing("bezier", BEZIER_PRESETS[spec])
        close = [name for name in EASINGS if name.lower() == spec.lower()]
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise OptionError(f"unknown easing {spec!r}{hint}; {_EXPECTED}")
    if isinstance(spec, (list, tuple)) and len(spec) == 4 and all(_real(v) for v in spec):
        x1, y1, x2, y2 = (float(v) for v in spec)
        if not all(math.isfinite(v) for v in (x1, y1, x2, y2)):
            raise ArrayError(f"a cubic Bezier easing needs finite numbers, got {list(spec)!r}")
        if not (0.0 <= x1 <= 1.0 and 0.0 <= x2 <= 1.0):
            raise OptionError(f"a cubic Bezier easing needs x1 and x2 in [0, 1] (so that it is a function of "
                             f"time), got [{x1:g}, {y1:g}, {x2:g}, {y2:g}]")
        return Easing("bezier", (x1, y1, x2, y2))
    raise ArrayError(f"{_EXPECTED}, got {spec!r}")


def ease(spec: EasingSpec | Easing | None, u: ArrayLike) -> np.ndarray | float:
    """One call: ``parse_easing(spec)(u)``."""
    return parse_easing(spec)(u)

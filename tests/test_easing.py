"""Easing curves against reference values computed here, independently.

The references are the easings.net formulas written out as scalar Python
(``math``, if/else), and the CSS cubic Bezier solved by plain bisection on
the curve parameter; the library computes them vectorised with numpy.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapeinterp.core import ArrayError
from shapeinterp.core.easing import BEZIER_PRESETS, EASINGS, PENNER, Easing, ease, parse_easing

C1 = 1.70158
C2 = C1 * 1.525
C3 = C1 + 1
C4 = 2 * math.pi / 3
C5 = 2 * math.pi / 4.5


def _bounce_out(x):
    n1, d1 = 7.5625, 2.75
    if x < 1 / d1:
        return n1 * x * x
    if x < 2 / d1:
        x -= 1.5 / d1
        return n1 * x * x + 0.75
    if x < 2.5 / d1:
        x -= 2.25 / d1
        return n1 * x * x + 0.9375
    x -= 2.625 / d1
    return n1 * x * x + 0.984375


#: easings.net, one formula per name, as published there.
REFERENCE = {
    "easeInSine": lambda x: 1 - math.cos(x * math.pi / 2),
    "easeOutSine": lambda x: math.sin(x * math.pi / 2),
    "easeInOutSine": lambda x: -(math.cos(math.pi * x) - 1) / 2,
    "easeInQuad": lambda x: x * x,
    "easeOutQuad": lambda x: 1 - (1 - x) * (1 - x),
    "easeInOutQuad": lambda x: 2 * x * x if x < 0.5 else 1 - (-2 * x + 2) ** 2 / 2,
    "easeInCubic": lambda x: x ** 3,
    "easeOutCubic": lambda x: 1 - (1 - x) ** 3,
    "easeInOutCubic": lambda x: 4 * x ** 3 if x < 0.5 else 1 - (-2 * x + 2) ** 3 / 2,
    "easeInQuart": lambda x: x ** 4,
    "easeOutQuart": lambda x: 1 - (1 - x) ** 4,
    "easeInOutQuart": lambda x: 8 * x ** 4 if x < 0.5 else 1 - (-2 * x + 2) ** 4 / 2,
    "easeInQuint": lambda x: x ** 5,
    "easeOutQuint": lambda x: 1 - (1 - x) ** 5,
    "easeInOutQuint": lambda x: 16 * x ** 5 if x < 0.5 else 1 - (-2 * x + 2) ** 5 / 2,
    "easeInExpo": lambda x: 0 if x == 0 else 2 ** (10 * x - 10),
    "easeOutExpo": lambda x: 1 if x == 1 else 1 - 2 ** (-10 * x),
    "easeInOutExpo": lambda x: (0 if x == 0 else 1 if x == 1 else 2 ** (20 * x - 10) / 2 if x < 0.5
                                else (2 - 2 ** (-20 * x + 10)) / 2),
    "easeInCirc": lambda x: 1 - math.sqrt(1 - x ** 2),
    "easeOutCirc": lambda x: math.sqrt(1 - (x - 1) ** 2),
    "easeInOutCirc": lambda x: ((1 - math.sqrt(1 - (2 * x) ** 2)) / 2 if x < 0.5
                                else (math.sqrt(1 - (-2 * x + 2) ** 2) + 1) / 2),
    "easeInBack": lambda x: C3 * x ** 3 - C1 * x ** 2,
    "easeOutBack": lambda x: 1 + C3 * (x - 1) ** 3 + C1 * (x - 1) ** 2,
    "easeInOutBack": lambda x: ((2 * x) ** 2 * ((C2 + 1) * 2 * x - C2) / 2 if x < 0.5
                                else ((2 * x - 2) ** 2 * ((C2 + 1) * (x * 2 - 2) + C2) + 2) / 2),
    "easeInElastic": lambda x: (0 if x == 0 else 1 if x == 1
                                else -(2 ** (10 * x - 10)) * math.sin((x * 10 - 10.75) * C4)),
    "easeOutElastic": lambda x: (0 if x == 0 else 1 if x == 1
                                 else 2 ** (-10 * x) * math.sin((x * 10 - 0.75) * C4) + 1),
    "easeInOutElastic": lambda x: (0 if x == 0 else 1 if x == 1
                                   else -(2 ** (20 * x - 10) * math.sin((20 * x - 11.125) * C5)) / 2 if x < 0.5
                                   else 2 ** (-20 * x + 10) * math.sin((20 * x - 11.125) * C5) / 2 + 1),
    "easeInBounce": lambda x: 1 - _bounce_out(1 - x),
    "easeOutBounce": _bounce_out,
    "easeInOutBounce": lambda x: ((1 - _bounce_out(1 - 2 * x)) / 2 if x < 0.5
                                  else (1 + _bounce_out(2 * x - 1)) / 2),
}

#: Local times that include both sides of every piecewise formula's breaks.
U = np.concatenate([np.linspace(0.0, 1.0, 201), [0.5 - 1e-9, 0.5 + 1e-9, 1 / 2.75, 2 / 2.75, 2.5 / 2.75, 1e-6]])


def test_the_penner_set_is_complete_and_named_as_on_easings_net():
    assert set(PENNER) == set(REFERENCE)
    assert len(PENNER) == 30
    assert EASINGS[:2] == ("linear", "hold") and set(EASINGS[2:]) == set(PENNER)


@pytest.mark.parametrize("name", sorted(REFERENCE))
def test_penner_values_match_the_formulas(name):
    got = ease(name, U)
    want = np.array([REFERENCE[name](float(u)) for u in U])
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", EASINGS)
def test_every_easing_is_exactly_0_and_1_at_the_ends(name):
    assert ease(name, 0.0) == 0.0
    assert ease(name, 1.0) == 1.0
    assert ease(name, np.array([0.0, 1.0])).tolist() == [0.0, 1.0]


def test_linear_and_hold():
    u = np.array([0.0, 0.25, 0.999999, 1.0])
    assert ease("linear", u).tolist() == u.tolist()
    assert ease("hold", u).tolist() == [0.0, 0.0, 0.0, 1.0]
    assert ease(None, 0.3) == 0.3


def test_scalars_give_floats_and_arrays_keep_their_shape():
    assert isinstance(ease("easeInQuad", 0.5), float)
    assert ease("easeInQuad", np.full((2, 3), 0.5)).shape == (2, 3)


def _bezier_reference(x1, y1, x2, y2, u):
    """y where x(s) = u, by 200 halvings of s (x is non-decreasing for x1, x2 in [0, 1])."""
    def coord(a, b, s):
        return 3 * (1 - s) ** 2 * s * a + 3 * (1 - s) * s * s * b + s ** 3

    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = (lo + hi) / 2
        if coord(x1, x2, mid) < u:
            lo = mid
        else:
            hi = mid
    return coord(y1, y2, (lo + hi) / 2)


#: (bezier, tolerance). Where x'(s) = 0 inside the curve, x(s) = u fixes s
#: only to about the cube root of the rounding of x (1e-16 -> 5e-6): no
#: float64 solver does better there, the reference included.
BEZIERS = [
    ((0.25, 0.1, 0.25, 1.0), 1e-12),     # CSS ease
    ((0.42, 0.0, 1.0, 1.0), 1e-12),      # ease-in
    ((0.0, 0.0, 0.58, 1.0), 1e-12),      # ease-out
    ((0.42, 0.0, 0.58, 1.0), 1e-12),     # ease-in-out
    ((0.68, -0.55, 0.265, 1.55), 1e-12),  # easings.net's easeInOutBack as a Bezier: y leaves [0, 1]
    ((0.0, 1.0, 1.0, 0.0), 1e-12),       # x'(0) = 0 = x'(1): Newton alone fails at the ends
    ((1.0, 0.0, 0.0, 1.0), 2e-5),        # x'(0.5) = 0: flat in the middle
    ((0.0, 0.0, 0.0, 0.0), 1e-12),
    ((1.0, 1.0, 1.0, 1.0), 1e-12),
]


@pytest.mark.parametrize("bezier, tolerance", BEZIERS)
def test_bezier_matches_a_bisection_reference(bezier, tolerance):
    inner = U[(U > 0) & (U < 1)]  # the ends are exact by definition (and the reference's are not where x' = 0)
    got = ease(list(bezier), inner)
    want = np.array([_bezier_reference(*bezier, float(u)) for u in inner])
    np.testing.assert_allclose(got, want, rtol=0, atol=tolerance)


def test_css_keywords_and_known_values():
    # CSS ease at u = 0.5, the often quoted 0.8024 (browsers solve to about 1e-6)
    assert ease("ease", 0.5) == pytest.approx(0.8024, abs=1e-4)
    assert parse_easing("ease-in-out") == parse_easing([0.42, 0, 0.58, 1])
    assert set(BEZIER_PRESETS) == {"ease", "ease-in", "ease-out", "ease-in-out"}
    # symmetric curves: f(u) + f(1 - u) = 1
    u = np.linspace(0, 1, 51)
    np.testing.assert_allclose(ease([0.42, 0, 0.58, 1], u) + ease([0.42, 0, 0.58, 1], 1 - u), 1.0, atol=1e-12)
    np.testing.assert_allclose(ease([0.3, 0.3, 0.7, 0.7], u), u, atol=1e-12)  # on the diagonal: linear


def test_spec_round_trip():
    assert parse_easing("easeOutBack").spec == "easeOutBack"
    assert parse_easing([0, 0.5, 1, 0.5]).spec == [0.0, 0.5, 1.0, 0.5]
    assert parse_easing(parse_easing("hold").spec) == Easing("hold")


@pytest.mark.parametrize("spec, words", [
    ("easeInOutSin", "unknown easing 'easeInOutSin'"),
    ("easeinoutsine", "did you mean 'easeInOutSine'?"),
    ([0.1, 0.2, 0.3], "expected an easing name"),
    ([1.5, 0, 0.5, 1], "x1 and x2 in [0, 1]"),
    ([0.5, 0, -0.1, 1], "x1 and x2 in [0, 1]"),
    ([0.5, float("nan"), 0.5, 1], "finite numbers"),
    ([0.5, True, 0.5, 1], "expected an easing name"),
    (3, "expected an easing name"),
])
def test_bad_specs_are_refused_with_what_was_expected(spec, words):
    with pytest.raises(ArrayError, match=None) as info:
        parse_easing(spec)
    assert words in str(info.value)

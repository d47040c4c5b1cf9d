"""core.options: the one check of choices and ranges, and its messages."""

import math

import numpy as np
import pytest

from shapeinterp.core import ArgumentError, ArrayError, OptionError
from shapeinterp.core.options import check_choice, check_integer, check_number


def test_a_choice_is_returned_and_a_bad_one_names_parameter_value_and_choices():
    assert check_choice("method", "arap", ("linear", "arap")) == "arap"
    with pytest.raises(OptionError) as info:
        check_choice("method", "rigid", ("linear", "arap"))
    assert str(info.value) == "method must be one of linear, arap; got 'rigid'"


def test_an_unhashable_value_is_refused_like_any_other():
    with pytest.raises(OptionError, match=r"got \[1\]"):
        check_choice("mode", [1], frozenset({"a"}))


@pytest.mark.parametrize("value, kwargs, message", [
    (0, {"above": 0}, "fps must be a finite number > 0; got 0"),
    (1001, {"above": 0, "maximum": 1000}, "fps must be a finite number > 0 and <= 1000; got 1001"),
    (-0.5, {"minimum": 0}, "fps must be a finite number >= 0; got -0.5"),
    (1.0, {"below": 1}, "fps must be a finite number < 1; got 1.0"),
    (math.inf, {}, "fps must be a finite number; got inf"),
    (math.nan, {}, "fps must be a finite number; got nan"),
    (True, {}, "fps must be a finite number; got True"),
    ("30", {}, "fps must be a finite number; got '30'"),
    (0.001, {"minimum": 0.25}, "fps must be a finite number >= 0.25; got 0.001"),
])
def test_numbers_outside_their_range_are_refused_with_the_range(value, kwargs, message):
    with pytest.raises(OptionError) as info:
        check_number("fps", value, **kwargs)
    assert str(info.value) == message


def test_numbers_on_inclusive_bounds_pass_and_exclusive_bounds_do_not():
    assert check_number("x", 0, minimum=0, maximum=0) == 0.0
    assert check_number("x", np.float32(2.5), above=2, below=3) == 2.5
    for value in (2, 3):
        with pytest.raises(OptionError):
            check_number("x", value, above=2, below=3)


def test_integers_refuse_floats_and_bools_and_keep_their_bounds():
    assert check_integer("frames", np.int64(5), minimum=2) == 5
    assert check_integer("frames", 2, minimum=2, maximum=2) == 2
    for bad in (2.0, True, "2"):
        with pytest.raises(OptionError, match="frames must be an integer >= 2; got"):
            check_integer("frames", bad, minimum=2)
    with pytest.raises(OptionError) as info:
        check_integer("frames", 10**400, maximum=10)
    assert str(info.value).startswith("frames must be an integer <= 10; got 1000")


def test_the_option_error_is_one_family_with_array_errors_and_a_value_error():
    assert issubclass(OptionError, ArrayError) and issubclass(ArrayError, ArgumentError)
    assert issubclass(ArgumentError, ValueError)

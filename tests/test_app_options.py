"""The app's option checks speak as core.options does: the parameter, the value given, what is allowed."""

from __future__ import annotations

import types

import pytest

from shapeinterp.app.display import Display
from shapeinterp.app.playback import Playback
from shapeinterp.core import MEASURES, OptionError


@pytest.mark.parametrize("call, message", [
    (lambda: Display().set_color("rainbow"), "color must be one of plain, distortion, texture; got 'rainbow'"),
    (lambda: Display().set_measure("area"), f"measure must be one of {', '.join(MEASURES)}; got 'area'"),
    (lambda: Display().set_plot_axis("sqrt"), "plot axis must be one of linear, log, per method; got 'sqrt'"),
    (lambda: Playback().set_loop_mode("bounce"), "loop mode must be one of once, loop, pingpong; got 'bounce'"),
])
def test_a_bad_choice_names_the_option_the_value_and_the_choices(call, message):
    with pytest.raises(OptionError) as info:
        call()
    assert str(info.value) == message
    assert isinstance(info.value, ValueError)


def test_a_bad_drawing_of_the_canvas():
    canvas = pytest.importorskip("shapeinterp.app.gui.canvas", reason="the canvas needs Dear PyGui")
    holder = types.SimpleNamespace()
    with pytest.raises(OptionError, match=r"^drawing must be one of auto, items, raster; got 'fast'$"):
        canvas.MeshCanvas.drawing.fset(holder, "fast")
    canvas.MeshCanvas.drawing.fset(holder, "raster")
    assert holder._drawing == "raster"


def test_a_good_choice_is_kept():
    d, p = Display(), Playback()
    d.set_color("plain")
    d.set_plot_axis("log")
    p.set_loop_mode("once")
    assert (d.color, d.plot_axis, p.loop_mode) == ("plain", "log", "once")

"""The live pointer's fallbacks (:class:`app.gui.pointer.LivePointer`); through the window in test_gui_views."""

from __future__ import annotations

import ctypes.util

import pytest

from shapeinterp.app.gui.pointer import LivePointer


def test_without_glfw_there_is_no_live_position():
    assert LivePointer(None).position() is None


def test_a_library_without_glfw_leaves_dear_pygui_s_position(caplog):
    libm = ctypes.util.find_library("m")
    if libm is None:
        pytest.skip("no C maths library to stand in for a module without GLFW")
    with caplog.at_level("INFO"):
        assert LivePointer(libm).position() is None
    assert "no live pointer" in caplog.text


def test_no_window_yet_no_position():
    pytest.importorskip("dearpygui", reason="Dear PyGui's GLFW")
    assert LivePointer.for_dearpygui().position() is None  # GLFW has no current window in this process

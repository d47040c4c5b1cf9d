"""End-to-end: the window opens on the screen, fitted to it, and its side panel's controls are not clipped.

Each test starts the real app under an Xvfb of a given size (1280x720,
the GUI tests' default, and one whose window manager's work area is
offset, as panels and docks make it), reads the window's place from the
X server (xdotool) and the side panel's rows from the state file, and
takes a screenshot.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import re

import numpy as np
import pytest
from PIL import Image

from shapeinterp.app.gui.screen import TITLE_BAR_H
from shapeinterp.app.gui.view import DEFAULT_SIZE
from tests.support.gui import RunningApp, after_all_input, driver

pytestmark = [pytest.mark.gui, pytest.mark.timeout(120)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")


def _geometry(app):
    """(x, y, width, height) of the app's window, as the X server has it."""
    text = app._xdotool("getwindowgeometry", app.window).stdout
    x, y = map(int, re.search(r"Position: (-?\d+),(-?\d+)", text).groups())
    w, h = map(int, re.search(r"Geometry: (\d+)x(\d+)", text).groups())
    return x, y, w, h


def _set_work_area(display_name, area):
    """Set the root window's ``_NET_WORKAREA`` to ``area`` (x, y, w, h), as a window manager does (through Xlib)."""
    x11 = ctypes.CDLL(ctypes.util.find_library("X11"))
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XInternAtom.restype = x11.XDefaultRootWindow.restype = ctypes.c_ulong
    x11.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x11.XDefaultRootWindow.argtypes = x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    x11.XChangeProperty.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_int,
                                    ctypes.c_int, ctypes.c_void_p, ctypes.c_int]
    display = x11.XOpenDisplay(display_name.encode())
    assert display, f"cannot open {display_name}"
    values = (ctypes.c_long * 4)(*area)  # format 32 is sent as C longs
    x11.XChangeProperty(display, x11.XDefaultRootWindow(display), x11.XInternAtom(display, b"_NET_WORKAREA", 0),
                        6, 32, 0, values, 4)  # XA_CARDINAL, PropModeReplace
    x11.XCloseDisplay(display)  # (flushes the request)


def _settled(app):
    app.wait_state(lambda s: s["summaries"], 60, "the summaries")
    after_all_input(app, "the first frames")
    return after_all_input(app, "the first frames")  # (twice: the onion skin off again)


def _check_fits(app, s, area, tmp_path, name):
    """The window inside ``area`` (x, y, w, h), every part of it and every side-panel row unclipped."""
    x, y, w, h = _geometry(app)
    ax, ay, aw, ah = area
    assert ax <= x and ay <= y and x + w <= ax + aw and y + h <= ay + ah, f"window {x, y, w, h} off {area}"
    assert s["viewport"] == [w, h]
    for part in ("quit", "status", "canvas", "legend", "timeline"):
        x0, y0, x1, y1 = s["boxes"][part]
        assert 0 <= x0 and x1 <= w + 1 and 0 <= y0 and y1 <= h + 1, (part, s["boxes"][part], (w, h))
    panel = s["side_panel"]
    px0, py0, px1, py1 = panel["panel"]
    assert px1 <= w + 1 and py1 <= h + 1, f"the side panel {panel['panel']} is cut off by the window {w}x{h}"
    for row in panel["rows"]:
        assert row[2] <= row[0] + panel["content_w"] + 1, f"a side-panel row {row} is wider than the panel {panel}"
        assert row[3] <= py1 + 1, f"a control {row} is below the panel's visible part {panel['panel']}"
    shot = app.screenshot(tmp_path / f"{name}.png")
    assert shot.shape[:2] == (h, w)
    return shot


def test_at_1280x720_the_window_fits_the_screen_and_no_control_is_clipped(tmp_path):
    with driver.VirtualDisplay(1280, 720) as display, RunningApp(display, workdir=tmp_path / "app") as app:
        s = _settled(app)
        assert _geometry(app) == (0, 0, 1280, 720), "the default size, fitted to the screen"
        shot = _check_fits(app, s, (0, 0, 1280, 720), tmp_path, "1280x720")
        status = s["boxes"]["status"]
        assert (np.abs(shot[status[1]:status[3], status[0]:status[2]].astype(int) - shot[0, -1]).max(axis=2)
                > 60).any(), "the status line is drawn"


def test_on_a_larger_screen_the_window_opens_centred_at_its_size(display, tmp_path):
    with RunningApp(display, workdir=tmp_path / "app") as app:
        s = _settled(app)
        sw, sh = display.size
        w, h = DEFAULT_SIZE
        assert _geometry(app) == ((sw - w) // 2, (sh - h) // 2, w, h)
        _check_fits(app, s, (0, 0, sw, sh), tmp_path, "default")


def test_the_window_opens_inside_an_offset_work_area(tmp_path):
    area = (200, 60, 1000, 640)  # a window manager's panels on the left and at the top
    with driver.VirtualDisplay(1280, 720) as display:
        _set_work_area(display.name, area)
        with RunningApp(display, workdir=tmp_path / "app") as app:
            s = _settled(app)
            x, y, w, h = _geometry(app)
            assert (x, y, w, h) == (200, 60 + TITLE_BAR_H, 1000, 640 - TITLE_BAR_H), "fitted below its title bar"
            _check_fits(app, s, area, tmp_path, "offset")

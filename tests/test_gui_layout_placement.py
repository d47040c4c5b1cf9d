"""Where the app's window opens (app/gui/screen.py): on the screen, fitted to it, never off it (no display needed)."""

from __future__ import annotations

from shapeinterp.app.gui.screen import DEFAULT_POSITION, TITLE_BAR_H, initial_viewport, screen_area, viewport_placement

WANTED, MINIMUM = (1280, 820), (800, 560)


def _inside(placement, area):
    x, y, w, h = placement
    ax, ay, aw, ah = area
    return ax <= x and ay <= y and x + w <= ax + aw and y + h <= ay + ah


def test_a_large_screen_centres_the_window_at_its_size():
    assert viewport_placement(WANTED, MINIMUM, (0, 0, 1920, 1080)) == (320, 130, 1280, 820)


def test_a_small_screen_fits_the_window_to_it():
    assert viewport_placement(WANTED, MINIMUM, (0, 0, 1280, 720)) == (0, 0, 1280, 720)
    assert viewport_placement(WANTED, MINIMUM, (0, 0, 1024, 768)) == (0, 0, 1024, 768)


def test_an_offset_screen_or_work_area_holds_the_window():
    for area in ((1920, 0, 1280, 720), (-1280, 200, 1280, 1024), (0, 40, 1366, 728), (200, 60, 1000, 640)):
        placement = viewport_placement(WANTED, MINIMUM, area)
        assert _inside(placement, area), (area, placement)
    x, y, w, h = viewport_placement(WANTED, MINIMUM, (0, 40, 1366, 728), title_bar=TITLE_BAR_H)
    assert y >= 40 + TITLE_BAR_H and y + h <= 40 + 728, "room for the title bar above, the panel below"


def test_a_screen_smaller_than_the_minimum_keeps_the_top_left_on_it():
    assert viewport_placement(WANTED, MINIMUM, (100, 50, 640, 480)) == (100, 50, 800, 560)


def test_an_unknown_screen_keeps_the_defaults():
    assert viewport_placement(WANTED, MINIMUM, None) == (*DEFAULT_POSITION, *WANTED)
    assert viewport_placement((300, 200), MINIMUM, None) == (*DEFAULT_POSITION, *MINIMUM)
    assert screen_area({}, "linux") is None and screen_area({"DISPLAY": ":0"}, "win32") is None
    assert initial_viewport(WANTED, MINIMUM, {"DISPLAY": ":0"}, "darwin") == (*DEFAULT_POSITION, *WANTED)
    # a display with no server behind it: the defaults, not an error
    assert initial_viewport(WANTED, MINIMUM, {"DISPLAY": ":4093"}, "linux") == (*DEFAULT_POSITION, *WANTED)

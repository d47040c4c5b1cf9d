"""End-to-end: the plot panels' series are moved and updated in place, never re-created (under Xvfb).

Switching the method (Z, X), the measure (M), side by side (S) and the
over-t plot's y axis many times keeps Dear PyGui's item count constant
(``plots.items`` of the state file: every item of the window, plots and
canvas alike), and the per-method y axis moves the ARAP curves onto the
second axis and back.
"""

from __future__ import annotations

import pytest

from tests.support.gui import RunningApp, after_all_input

pytestmark = [pytest.mark.gui, pytest.mark.timeout(180)]
pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")

SWITCHES = ("m", "z", "m", "x", "s", "m", "s")


def _cycle(app, keys=SWITCHES):
    for key in keys:
        app.key(key)
    after_all_input(app, "the switches")
    return after_all_input(app, "the switches")  # (twice: the onion skin as it was)


def _choose_axis(app, share, want):
    """Click the y-axis choice at ``share`` of the radio row's width; wait for ``want`` (a plot_axis)."""
    x0, y0, x1, y1 = app.state()["plots"]["axis_radio"]
    app.click(x0 + share * (x1 - x0), (y0 + y1) / 2)
    return app.wait_state(lambda s: s["plot_axis"] == want, 10, f"the {want} y axis")


def test_switching_methods_measures_and_axes_creates_no_items(display, tmp_path):
    with RunningApp(display, workdir=tmp_path / "app") as app:
        app.wait_state(lambda s: s["summaries"], 60, "the summaries")
        first = _cycle(app)  # once: what is made when first needed (the twin's items of side by side)
        count = first["plots"]["items"]
        seen = set()
        for _ in range(8):
            s = _cycle(app)
            seen.add(s["plots"]["items"])
            assert s["plots"]["items"] == count, f"items {count} became {s['plots']['items']}"
        assert seen == {count}
        s = _choose_axis(app, 0.93, "per method")
        s = app.wait_state(lambda s: s["plots"]["series_axes"]["arap max"] == 2, 10, "ARAP on the second axis")
        assert s["plots"]["series_axes"] == {"linear max": 1, "linear mean": 1, "arap max": 2, "arap mean": 2}
        _cycle(app)
        s = _choose_axis(app, 0.05, "linear")
        s = app.wait_state(lambda s: s["plots"]["series_axes"]["arap max"] == 1, 10, "ARAP back on the first axis")
        assert set(s["plots"]["series_axes"].values()) == {1}
        s = _cycle(app)
        assert s["plots"]["items"] == count

"""The app driver of ``scripts/appdriver.py`` (shared with ``scripts/screenshots.py``), for the GUI tests.

Also what the GUI tests read off a screenshot (:func:`canvas` cuts out the
canvas, :func:`mesh_pixels` tells which of its pixels the mesh covers), and
:func:`after_all_input`, to wait until the app has handled all input sent.
"""

from __future__ import annotations

import time
from contextlib import contextmanager

import numpy as np

from .scripts import load_script

__all__ = ["driver", "HarnessError", "RunningApp", "VirtualDisplay", "wait_for", "type_into",
           "BACKGROUND", "after_all_input", "canvas", "mesh_pixels", "summarised_app"]

driver = load_script("appdriver")
HarnessError, RunningApp, VirtualDisplay, wait_for = (
    driver.HarnessError, driver.RunningApp, driver.VirtualDisplay, driver.wait_for)

@contextmanager
def summarised_app(display, workdir):
    """The app on the bundled man in ``workdir``, once its distortion summaries are computed (a module's app)."""
    with RunningApp(display, workdir=workdir) as running:
        running.wait_state(lambda s: s["summaries"], 60, "the distortion summaries")
        yield running


#: The canvas background (``app/gui/canvas.py`` BACKGROUND, which needs Dear PyGui to import).
BACKGROUND = np.array([250, 250, 247])


def canvas(app, image):
    """The canvas part of a screenshot of ``app`` (a :class:`RunningApp`), as laid out in its state."""
    s = app.state()
    (x, y), (w, h) = s["canvas_min"], s["canvas_size"]
    return image[y:y + h, x:x + w]


def mesh_pixels(image):
    """Boolean mask of the pixels of ``image`` (H x W x 3) that differ clearly from the background."""
    return np.abs(image.astype(int) - BACKGROUND).sum(axis=2) > 40


def after_all_input(app, what, timeout=10.0):
    """Press O and wait until the onion flag flips; returns that state.

    The app handles input in order, so it has then handled everything sent
    before: a wait on state where a test would otherwise sleep before
    checking that something did not happen. Toggles the onion skin.
    """
    onion = app.state()["onion"]
    # held until the app has seen it: a press and release inside one slow frame (a large mesh loading,
    # the machine busy) can reach Dear PyGui as no press at all
    app._xdotool("keydown", "o")
    try:
        return app.wait_state(lambda s: s["onion"] != onion, timeout, f"O after {what}")
    finally:
        app._xdotool("keyup", "o")


def type_into(app, widget, text, tries=3):
    """Click a text field named in the state's widget list, replace its text and press Enter."""
    for _ in range(tries):
        x, y = app.wait_state(lambda s: widget in s["widgets"], what=f"widget {widget}")["widgets"][widget]
        app.click(x, y)
        time.sleep(0.2)
        app.chord("ctrl", "a")
        app._xdotool("type", "--delay", 40, text)  # faster typing loses characters in ImGui's input queue
        time.sleep(0.1)
        app._xdotool("key", "Return")
        try:  # (not after_all_input: if Return was lost, its O would be typed into the field)
            return app.wait_state(lambda s: s["texts"][widget] == text, 5.0, f"{widget} = {text!r}")
        except HarnessError:  # characters lost: type it again
            continue
    raise HarnessError(f"could not type {text!r} into {widget}: {app.state()['texts'][widget]!r}")

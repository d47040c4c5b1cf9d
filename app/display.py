"""What the canvas shows: the onion skin, the color mode and the distortion measure.

A plain object with one change callback, like :class:`app.playback.Playback`;
no GUI toolkit here.
"""

from __future__ import annotations

import logging

from ..core import MEASURES

__all__ = ["COLOR_MODES", "Display"]

LOG = logging.getLogger(__name__)

#: Triangle fill: one plain color, or colored by the selected distortion measure.
COLOR_MODES = ("plain", "distortion")


class Display:
    """The app's display options.

    Parameters
    ----------
    on_change : callable, optional
        Called with no arguments after every change.

    Attributes
    ----------
    onion : bool
        Start and end outlines drawn.
    color : {"plain", "distortion"}
    measure : str
        One of :data:`core.MEASURES`: the one colored, plotted and exported.
    """

    def __init__(self, on_change=None):
        self.onion = False
        self.color = "distortion"
        self.measure = MEASURES[0]
        self._on_change = on_change or (lambda: None)

    def set_onion(self, on):
        """Show or hide start and end outlines."""
        self.onion = bool(on)
        LOG.info("onion %s", "on" if self.onion else "off")
        self._on_change()

    def toggle_onion(self):
        """O: toggle the onion skin."""
        self.set_onion(not self.onion)

    def set_color(self, color):
        """Color triangles "plain" or by "distortion"."""
        if color not in COLOR_MODES:
            raise ValueError(f"color must be one of {COLOR_MODES}, got {color!r}")
        self.color = color
        LOG.info("color %s", color)
        self._on_change()

    def toggle_color(self):
        """C: plain <-> distortion."""
        self.set_color("plain" if self.color == "distortion" else "distortion")

    def set_measure(self, measure):
        """Select the distortion measure (one of core.MEASURES)."""
        if measure not in MEASURES:
            raise ValueError(f"measure must be one of {MEASURES}, got {measure!r}")
        self.measure = measure
        LOG.info("measure %s", measure)
        self._on_change()

    def next_measure(self):
        """M: cycle the measures."""
        self.set_measure(MEASURES[(MEASURES.index(self.measure) + 1) % len(MEASURES)])

    def export_color(self):
        """str : the export's ``color`` matching the canvas: "plain" or the measure shown."""
        return "plain" if self.color == "plain" else self.measure

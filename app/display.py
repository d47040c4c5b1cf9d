"""What the canvas shows: the onion skin, the color mode and the distortion measure.

A plain object with one change callback, like :class:`app.playback.Playback`;
no GUI toolkit here.
"""

from __future__ import annotations

import logging

from ..core import MEASURES
from ..core.options import check_choice
from .limits import GHOST_SPACING, GHOSTS

__all__ = ["COLOR_MODES", "PLOT_AXES", "Display"]

LOG = logging.getLogger(__name__)

#: Triangle fill: one plain color, colored by the selected distortion measure, or the mesh's
#: texture image (a mesh with texture coordinates and an image, e.g. from ``shapeinterp mesh``).
COLOR_MODES = ("plain", "distortion", "texture")
#: The over-t plot's y axis: one linear axis, one log axis, or an axis per method.
PLOT_AXES = ("linear", "log", "per method")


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
    plot_axis : str
        One of :data:`PLOT_AXES`.
    side_by_side : bool
        Linear and ARAP next to each other at the same t.
    wireframe : bool
        Triangle edges drawn over the fill (meshes small enough for items).
    ghosts : int
        With the onion skin: outlines of this many neighbouring frames on
        each side of t (:data:`GHOSTS` bounds it).
    ghost_spacing : int
        Frames between neighbouring ghosts (:data:`GHOST_SPACING`).
    """

    def __init__(self, on_change=None):
        self.onion = False
        self.color = "distortion"
        self.measure = MEASURES[0]
        self.plot_axis = PLOT_AXES[0]
        self.side_by_side = False
        self.wireframe = True
        self.ghosts = 2
        self.ghost_spacing = 5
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
        self.color = check_choice("color", color, COLOR_MODES)
        LOG.info("color %s", color)
        self._on_change()

    def toggle_color(self):
        """C: plain <-> distortion (from the texture: distortion)."""
        self.set_color("plain" if self.color == "distortion" else "distortion")

    def set_wireframe(self, on):
        """Draw the triangle edges over the fill, or not."""
        self.wireframe = bool(on)
        LOG.info("wireframe %s", "on" if self.wireframe else "off")
        self._on_change()

    def toggle_wireframe(self):
        """W: wireframe on / off."""
        self.set_wireframe(not self.wireframe)

    def set_measure(self, measure):
        """Select the distortion measure (one of core.MEASURES)."""
        self.measure = check_choice("measure", measure, MEASURES)
        LOG.info("measure %s", measure)
        self._on_change()

    def next_measure(self):
        """M: cycle the measures."""
        self.set_measure(MEASURES[(MEASURES.index(self.measure) + 1) % len(MEASURES)])

    def set_side_by_side(self, on):
        """Show linear and ARAP side by side, or the current method alone."""
        self.side_by_side = bool(on)
        LOG.info("side by side %s", "on" if self.side_by_side else "off")
        self._on_change()

    def toggle_side_by_side(self):
        """S: side by side on / off."""
        self.set_side_by_side(not self.side_by_side)

    def set_ghosts(self, count, spacing=None):
        """Neighbouring-frame ghosts of the onion skin: ``count`` per side, ``spacing`` frames apart (clamped)."""
        self.ghosts = GHOSTS.clamp(count)
        if spacing is not None:
            self.ghost_spacing = GHOST_SPACING.clamp(spacing)
        LOG.info("ghosts %d, %d frames apart", self.ghosts, self.ghost_spacing)
        self._on_change()

    def set_plot_axis(self, axis):
        """The over-t plot's y axis: one of :data:`PLOT_AXES`."""
        self.plot_axis = check_choice("plot axis", axis, PLOT_AXES)
        LOG.info("plot axis %s", axis)
        self._on_change()

    def export_color(self):
        """str : the export's ``color`` matching the canvas: "plain" (also under a texture) or the measure shown."""
        return self.measure if self.color == "distortion" else "plain"

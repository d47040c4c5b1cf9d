"""The legend column beside the canvas: the colour bar and every outline's colour.

Drawn from :class:`app.colors.ColorScale` (the scale the exports use too):
the gradient, its tick labels, the inverted swatch, then one sample line
per outline the canvas may show (onion skin, ghosts, the anchor's path).
Its size never changes with the colour mode, so the layout does not move.
"""

from __future__ import annotations

import numpy as np

import dearpygui.dearpygui as dpg

from ...core import MEASURE_INFO
from ..colors import END_RGB, GHOST_RGB, INVERTED_RGB, PLAIN_RGB, START_RGB
from .canvas import ANCHOR

__all__ = ["ColorLegend", "OUTLINE_ENTRIES"]

#: Bands of the drawn gradient.
BANDS = 48
TEXT = (225, 225, 225, 255)
FRAME = (160, 160, 160, 255)
#: Outline colour -> legend text, in the order listed.
OUTLINE_ENTRIES = (
    ((*START_RGB, 255), "start (onion)"),
    ((*END_RGB, 255), "end (onion)"),
    ((*GHOST_RGB, 255), "nearby frames"),
    (ANCHOR, "anchor path"),
)


def _short(text, width, char_px=7):
    """``text`` if it fits ``width`` pixels, else nothing (the plots' titles show it)."""
    return text if len(text) * char_px <= width else ""


class ColorLegend:
    """A drawlist with the colour bar, the inverted swatch and the outline colours.

    Parameters
    ----------
    parent : int or str
    width, height : int
    line_h : int
        Height of one text line.
    """

    def __init__(self, parent, width, height, line_h):
        self.line_h = int(line_h)
        self.drawlist = dpg.add_drawlist(int(width), int(height), parent=parent)
        self._key = None
        d = self.drawlist
        self.title = dpg.draw_text((0, 0), "", color=TEXT, size=13, parent=d)
        self.symbol = dpg.draw_text((0, 0), "", color=TEXT, size=13, parent=d)
        self.bands = [dpg.draw_rectangle((0, 0), (1, 1), fill=(0, 0, 0, 255), color=(0, 0, 0, 0), parent=d)
                      for _ in range(BANDS)]
        self.bar_frame = dpg.draw_rectangle((0, 0), (1, 1), color=FRAME, parent=d)
        self.ticks = [dpg.draw_text((0, 0), "", color=TEXT, size=13, parent=d) for _ in range(3)]
        self.inverted = dpg.draw_rectangle((0, 0), (1, 1), fill=(*INVERTED_RGB, 255), color=FRAME, parent=d)
        self.inverted_text = dpg.draw_text((0, 0), "inverted", color=TEXT, size=13, parent=d)
        self.outlines = [(dpg.draw_line((0, 0), (1, 1), color=color, thickness=2, parent=d),
                          dpg.draw_text((0, 0), text, color=TEXT, size=12, parent=d))
                         for color, text in OUTLINE_ENTRIES]
        self.resize(width, height)

    def resize(self, width, height):
        """Lay the legend out for a new size."""
        self.width, self.height = int(width), int(height)
        dpg.configure_item(self.drawlist, width=self.width, height=self.height)
        self._key = None

    def update(self, scale, plain):
        """Show ``scale`` (or plain colours) if it changed.

        Parameters
        ----------
        scale : app.colors.ColorScale
        plain : bool
            The canvas is in plain colours: the bar shows the plain fill.
        """
        key = (scale, plain, self.width, self.height)
        if key == self._key:
            return
        self._key = key
        lh, w = self.line_h, self.width
        outline_h = len(self.outlines) * 0.8 * lh
        top, bottom = 2.2 * lh, max(self.height - outline_h - 2.0 * lh, 3.2 * lh)
        bar_w = max(min(0.3 * w, 24), 10)
        info = MEASURE_INFO[scale.color]
        dpg.configure_item(self.title, pos=(2, 0), text="plain colors" if plain else info.label)
        dpg.configure_item(self.symbol, pos=(2, 0.75 * lh), text="" if plain else _short(info.symbol, w))
        table = scale.table(BANDS)[:-1]
        edges = np.linspace(bottom, top, BANDS + 1)
        for i, item in enumerate(self.bands):
            fill = (*(table[i, :3] if not plain else PLAIN_RGB), 255)
            dpg.configure_item(item, pmin=(2, edges[i + 1]), pmax=(2 + bar_w, edges[i] + 1),
                               fill=tuple(int(c) for c in fill))
        dpg.configure_item(self.bar_frame, pmin=(2, top), pmax=(2 + bar_w, bottom))
        ticks = [] if plain else scale.ticks()
        for i, item in enumerate(self.ticks):
            if i < len(ticks):
                pos, text = ticks[i]
                y = bottom - pos * (bottom - top) - 7
                dpg.configure_item(item, pos=(bar_w + 6, y), text=text, show=True)
            else:
                dpg.configure_item(item, show=False)
        y = bottom + 0.5 * lh
        dpg.configure_item(self.inverted, pmin=(2, y), pmax=(2 + bar_w, y + 0.7 * lh))
        dpg.configure_item(self.inverted_text, pos=(bar_w + 6, y - 1))
        y += 1.3 * lh
        for line, text in self.outlines:
            dpg.configure_item(line, p1=(2, y + 7), p2=(2 + bar_w, y + 7))
            dpg.configure_item(text, pos=(bar_w + 6, y))
            y += 0.8 * lh

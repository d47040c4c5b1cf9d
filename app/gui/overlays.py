"""What the canvas draws over the mesh: the anchor, Pose mode's pins and selection, the hover's outline and label.

:class:`Overlays` owns those draw items (made once) and updates them from
what it is given; it decides nothing.
"""

from __future__ import annotations

import numpy as np

import dearpygui.dearpygui as dpg

from .canvas_layers import configure

__all__ = ["Overlays", "ANCHOR", "ANCHOR_PATH", "HOVER", "HOVER_RING", "HOVER_RING_PX", "PIN", "PIN_DRAGGED",
           "PIN_EDGE", "PIN_PX", "SELECTION", "SELECTION_FILL"]

ANCHOR = (220, 20, 60, 255)
ANCHOR_PATH = (220, 20, 60, 90)
HOVER = (255, 255, 255, 255)
#: A ring around the hovered or focused triangle, so that a sliver shows at any zoom.
HOVER_RING = (20, 20, 20, 230)
HOVER_RING_PX = 14
#: Pose mode's handle pins.
PIN, PIN_DRAGGED, PIN_EDGE, PIN_PX = (40, 200, 120, 230), (250, 220, 40, 255), (20, 60, 30, 255), 7#: A region being selected in Pose mode: its box or lasso.
SELECTION, SELECTION_FILL = (30, 120, 220, 255), (30, 120, 220, 40)


class Overlays:
    """The overlay items of one canvas.

    Parameters
    ----------
    world : int
        Draw node in world coordinates (the anchor's path, the hovered triangle).
    screen : int
        Draw node in canvas pixels (markers, pins, selection, labels).

    Attributes
    ----------
    anchor_path : int
        The anchor's path item (the mesh's items are put before it, so it shows over them).
    """

    def __init__(self, world, screen):
        self.screen = screen
        self.anchor_path = dpg.draw_polyline([(0, 0), (0, 0)], color=ANCHOR_PATH, thickness=2, parent=world)
        self._path_shown = None
        self._hover_tri = dpg.draw_triangle((0, 0), (0, 0), (0, 0), color=HOVER, thickness=3,
                                            parent=world, show=False)
        self._anchor_marker = dpg.draw_circle((0, 0), 6, color=ANCHOR, fill=(255, 255, 255, 200), thickness=3,
                                              parent=screen)
        self._hover_ring = dpg.draw_circle((0, 0), HOVER_RING_PX, color=HOVER_RING, thickness=2, parent=screen,
                                           show=False)
        self._pins = []
        self._box = dpg.draw_rectangle((0, 0), (0, 0), color=SELECTION, fill=SELECTION_FILL,
                                       parent=screen, show=False)
        self._lasso = dpg.draw_polyline([(0, 0), (0, 0)], color=SELECTION, thickness=2, parent=screen,
                                        show=False)
        self._selection_shown = None
        self._twin_marker = dpg.draw_circle((0, 0), 6, color=ANCHOR, fill=(255, 255, 255, 200), thickness=3,
                                            parent=screen, show=False)
        self._panel_labels = [dpg.draw_text((0, 0), "", color=(30, 30, 30, 255), size=18, parent=screen,
                                            show=False) for _ in range(2)]
        self._hover_box = dpg.draw_rectangle((0, 0), (0, 0), fill=(255, 255, 240, 235), color=(90, 90, 90, 255),
                                             parent=screen, show=False)
        self._hover_text = dpg.draw_text((0, 0), "", color=(10, 10, 10, 255), size=14, parent=screen,
                                         show=False)

    def update_pins(self, editor, transform):
        """Pose mode: a pin at each handle's target (a region's at its first vertex), hidden otherwise."""
        targets = [] if editor is None else transform.world_to_screen(editor.targets).tolist()
        dragging = None if editor is None else editor.dragging
        while len(self._pins) < len(targets):
            self._pins.append(dpg.draw_circle((0, 0), PIN_PX, color=PIN_EDGE, fill=PIN, thickness=2,
                                              parent=self.screen))
        for i, item in enumerate(self._pins):
            if i < len(targets):
                configure(item, center=targets[i], show=True, fill=PIN_DRAGGED if i == dragging else PIN)
            else:
                configure(item, show=False)

    def show_box(self, a, b):
        """The box of a Shift-drag selection (None hides it)."""
        if a is None:
            dpg.configure_item(self._box, show=False)
        else:
            dpg.configure_item(self._box, pmin=np.minimum(a, b).tolist(), pmax=np.maximum(a, b).tolist(), show=True)

    def show_selection(self, selection):
        """The region being selected in Pose mode: ``(shape, (k, 2) canvas pixels)`` from
        :meth:`app.gestures.CanvasGestures.selection`, or None (hidden)."""
        shape, outline = selection if selection is not None else (None, None)
        key = None if shape is None else (shape, outline.shape, outline[-1].tobytes(), outline[0].tobytes())
        if key == self._selection_shown:
            return
        self._selection_shown = key
        if shape == "box":
            self.show_box(outline[0], outline[2])
        else:
            self.show_box(None, None)
        if shape == "lasso" and len(outline) > 1:
            configure(self._lasso, points=[*outline.tolist(), outline[0].tolist()], show=True)
        else:
            configure(self._lasso, show=False)


    def update_anchor(self, state, transform, twin=None):
        """The anchor's marker and path (and, side by side, the twin's marker and the panels' labels)."""
        path = state.anchor_path()
        if path is not self._path_shown:  # a new path only when the anchor or the keys change
            self._path_shown = path
            configure(self.anchor_path, points=path.tolist())
        position = state.anchor_position()
        centre = transform.world_to_screen(position)
        dpg.configure_item(self._anchor_marker, center=centre.tolist())
        if twin is not None:  # the twin's anchor is where the current one is: both move the same way
            dpg.configure_item(self._twin_marker, center=transform.world_to_screen(position + twin.offset).tolist())
        dpg.configure_item(self._twin_marker, show=twin is not None)
        for label, item in zip(("" if twin is None else twin.labels[0], "" if twin is None else twin.labels[1]),
                               self._panel_labels):
            dpg.configure_item(item, text=label, show=bool(label))
        if twin is not None:
            lo, hi = twin.box
            for x, item in zip((lo[0], lo[0] + twin.offset[0]), self._panel_labels):
                screen = transform.world_to_screen(np.array([x, hi[1]]))
                dpg.configure_item(item, pos=(float(screen[0]), max(float(screen[1]) - 24, 2.0)))



    def show_hover(self, X, faces, face, screen_xy, lines, transform, canvas_size):
        """Outline triangle ``face`` of frame X and label it near the cursor.

        Parameters
        ----------
        X : (n, 2) float array
        faces : (m, 3) int array
        face : int or None
            None hides the label.
        screen_xy : (2,) array_like
            Cursor in canvas pixels.
        lines : list of str
        transform : app.gestures.CanvasTransform
        canvas_size : (int, int)
            The canvas's width and height (the label stays inside).
        """
        if face is None:
            for item in (self._hover_tri, self._hover_ring, self._hover_box, self._hover_text):
                dpg.configure_item(item, show=False)
            return
        c = X[faces[face]].tolist()
        dpg.configure_item(self._hover_tri, p1=c[0], p2=c[1], p3=c[2], show=True)
        centre = transform.world_to_screen(X[faces[face]].mean(axis=0))
        dpg.configure_item(self._hover_ring, center=centre.tolist(), show=True)
        text = "\n".join(lines)
        size = 14
        w = size * 0.6 * max(len(s) for s in lines) + 10
        h = size * 1.15 * len(lines) + 8
        x = min(float(screen_xy[0]) + 16, canvas_size[0] - w - 2)
        y = min(float(screen_xy[1]) + 16, canvas_size[1] - h - 2)
        dpg.configure_item(self._hover_box, pmin=(x, y), pmax=(x + w, y + h), show=True)
        dpg.configure_item(self._hover_text, pos=(x + 5, y + 4), text=text, size=size, show=True)

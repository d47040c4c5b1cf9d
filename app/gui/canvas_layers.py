"""The canvas's rasterised layers: the fill painted into a texture, and long polylines (wireframe, outlines).

:class:`RasterFill` shows a frame's fill as one texture painted by
:class:`app.raster.CanvasFill`; :class:`WireLines` draws vertex paths of
a mesh as a few polylines. :class:`app.gui.canvas.MeshCanvas` chooses
between them and an item per triangle.
"""

from __future__ import annotations

import gc
from contextlib import contextmanager

import numpy as np

import dearpygui.dearpygui as dpg
from dearpygui import _dearpygui as _dpg_internal

from ..raster import CanvasFill

__all__ = ["RasterFill", "WireLines", "EDGE", "EDGE_LINE", "configure", "lists_untracked"]

EDGE = (60, 50, 40, 200)
#: The wireframe lines' color: an item per triangle draws an inner edge twice (once per side), so a line
#: drawn once has the opacity of EDGE twice over.
EDGE_LINE = (*EDGE[:3], round(255 * (1 - (1 - EDGE[3] / 255) ** 2)))

#: Dear PyGui's configure_item without the Python wrapper's keyword handling (called per item per frame).
configure = _dpg_internal.configure_item


@contextmanager
def lists_untracked():
    """Build many small point lists without the garbage collector running over them.

    ``tolist()`` of an (n, 2) array makes n lists that the collector tracks:
    its young-generation passes then cost more than the lists (2.8 ms
    against 1.3 ms for 16k points). They hold floats only, so no cycle is
    missed.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class RasterFill:
    """A mesh's fill, rasterised by :class:`app.raster.CanvasFill`, shown as a texture.

    Pixel-centre rasterisation puts the fill where the mesh is; its edge is
    not anti-aliased, as the lines drawn over it (:class:`WireLines`: the
    wireframe or the outline) cover it. A texture's new pixels reach the
    screen one frame after draw items do (measured under Xvfb, raw and
    dynamic textures alike), so those lines are sent a frame late.

    Parameters
    ----------
    parent : int or str
        Draw node the image is added to.
    width, height : int
        Canvas size in pixels.
    downscale : int
        Canvas pixels per texture pixel.
    engine : {"auto", "numba", "numpy"}
        Who paints (``app.raster.CanvasFill``).
    """

    def __init__(self, parent, width, height, downscale=1, engine="auto"):
        self.parent, self.downscale, self.engine = parent, int(downscale), engine
        self._registry = dpg.add_texture_registry()
        self._texture = self._image = None
        self._picture = None
        self.resize(width, height)

    def resize(self, width, height):
        """Recreate the texture for a canvas of ``width`` x ``height``."""
        for item in (self._image, self._texture):
            if item is not None:
                dpg.delete_item(item)
        # no anti-aliased edge (CanvasFill's default): the lines drawn over the fill (wireframe or outline) cover it
        self.fill = CanvasFill(width, height, self.downscale, engine=self.engine)
        if self._picture is not None:
            self.fill.set_texture(self._picture)
        w, h, d = self.fill.w, self.fill.h, self.fill.downscale
        self._texture = dpg.add_raw_texture(w, h, self.fill.buffer, format=dpg.mvFormat_Float_rgba,
                                            parent=self._registry)
        self._image = dpg.draw_image(self._texture, (0, 0), (w * d, h * d), parent=self.parent)

    def update(self, screen_points, faces, colors):
        """Paint each face in its color; the texture shows it from the next frame on.

        Parameters
        ----------
        screen_points : (n, 2) float array
            Canvas pixels of the vertices.
        faces : (m, 3) int array
            The same array from frame to frame.
        colors : (m, 4) float32 array
            Straight-alpha RGBA in [0, 1] of each face.
        """
        self.fill.paint_faces(screen_points, faces, colors)

    def set_texture(self, rgba):
        """Use the (H, W, 4) uint8 RGBA image ``rgba`` for :meth:`update_texture`."""
        self._picture = rgba
        self.fill.set_texture(rgba)

    def update_texture(self, screen_points, faces, uv):
        """Paint the texture of :meth:`set_texture` mapped by per-vertex ``uv`` (n, 2), OBJ convention."""
        self.fill.paint_texture(screen_points, faces, uv)

    def show(self, on):
        """Show or hide the fill."""
        dpg.configure_item(self._image, show=bool(on))


class WireLines:
    """Polylines along vertex paths of a mesh: its wireframe as a few long lines (:func:`canvas_math.edge_trails`,
    not an item per triangle), or its outline (the boundary loops; the onion skin's too).

    The wireframe and outline drawn with the raster fill, whose texture
    reaches the screen one frame after draw items do (see
    :class:`RasterFill`), are sent a frame late: :meth:`set` keeps a
    frame's points and :meth:`flush`, called at the start of the next
    frame, sends them, so that lines and fill show the same frame.
    :meth:`draw` sends them at once.

    Parameters
    ----------
    parent : int or str
        Draw node (world coordinates) the lines are added to.
    trails : list of (k,) int arrays
        Vertex paths: covering every edge (the wireframe), or the boundary loops (the outline).
    color : (4,) int
    thickness : float
        Pixels.
    """

    def __init__(self, parent, trails, color=EDGE_LINE, thickness=1):
        self.node = dpg.add_draw_node(parent=parent)
        self._order = np.concatenate(trails) if trails else np.zeros(0, np.int64)
        ends = np.cumsum([len(t) for t in trails]).tolist()
        self._spans = list(zip([0, *ends[:-1]], ends))
        self.items = [dpg.draw_polyline([(0, 0), (0, 0)], color=color, thickness=thickness, parent=self.node)
                      for _ in trails]
        self._pending = None

    def _points(self, X):
        """Each line's points of pose X, as lists."""
        with lists_untracked():
            points = X[self._order].tolist()
            return [points[a:b] for a, b in self._spans]

    def set(self, X):
        """Show pose X ((n, 2) world coordinates) from the next :meth:`flush` on."""
        self._pending = self._points(X)

    def draw(self, X, color=None):
        """Show pose X now, in ``color`` ((4,) int; default: as it is)."""
        style = {} if color is None else {"color": color}
        for item, points in zip(self.items, self._points(X)):
            configure(item, points=points, **style)

    def flush(self):
        """Send the points of the last :meth:`set`, if any; the number of items updated."""
        pending, self._pending = self._pending, None
        if pending is None:
            return 0
        for item, points in zip(self.items, pending):
            configure(item, points=points)
        return len(pending)

    def show(self, on):
        """Show or hide the lines."""
        configure(self.node, show=bool(on))

    @property
    def shown(self):
        """bool : whether the lines are shown."""
        return bool(dpg.get_item_configuration(self.node)["show"])

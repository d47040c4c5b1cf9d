"""The mesh canvas: Dear PyGui draw items created once per mesh, updated per frame.

The mesh lives in a world-space ``draw_node`` whose transform maps world
(y up) to canvas pixels, so zooming and panning change one matrix and no
item. Each triangle is one ``draw_triangle`` (fill plus wireframe
outline); a frame resends its three corners, and its fill only when the
triangle's color level changed. Meshes with more triangles than
``item_budget`` (too many items to update fluidly) degrade to one
texture, their fill and boundary outline rasterised with numpy at full
resolution (:class:`RasterFill`), with no wireframe.
"""

from __future__ import annotations

import numpy as np

import dearpygui.dearpygui as dpg
from dearpygui import _dearpygui as _dpg_internal

from ..colors import END_RGB, GHOST_RGB, PLAIN_RGB, START_RGB, color_table
from ..limits import GHOSTS, WIREFRAME_MAX_TRIANGLES
from ..raster import CanvasFill
from .canvas_math import LEVELS, CanvasTransform, boundary_loops

__all__ = ["MeshCanvas", "RasterFill", "ITEM_BUDGET"]

#: Largest mesh drawn triangle by triangle (about 30 ms of updates at ~2.5 us each).
ITEM_BUDGET = WIREFRAME_MAX_TRIANGLES  # above it: a texture fill, no per-triangle items
BACKGROUND = (250, 250, 247, 255)
EDGE = (60, 50, 40, 200)
OUTLINE = (40, 40, 40, 255)
OUTLINE_WIDTH = 2
ONION_START = (*START_RGB, 110)
ONION_END = (*END_RGB, 110)
GHOST = (*GHOST_RGB, 170)
#: Ghosts of neighbouring frames on each side of t, at most.
MAX_GHOSTS = int(GHOSTS.high)
ANCHOR = (220, 20, 60, 255)
ANCHOR_PATH = (220, 20, 60, 90)
HOVER = (255, 255, 255, 255)
#: A ring around the hovered or focused triangle, so that a sliver shows at any zoom.
HOVER_RING = (20, 20, 20, 230)
HOVER_RING_PX = 14
#: A triangle's fill in texture mode: clear, so the painted image under it shows.
CLEAR = (0, 0, 0, 0)
#: Pose mode's handle pins.
PIN, PIN_DRAGGED, PIN_EDGE, PIN_PX = (40, 200, 120, 230), (250, 220, 40, 255), (20, 60, 30, 255), 7

_configure = _dpg_internal.configure_item


def _rgba_lists(lut):
    return [tuple(int(c) for c in row) for row in lut]


class RasterFill:
    """A large mesh's fill and outline, rasterised with numpy (:class:`app.raster.CanvasFill`), shown as a texture.

    Pixel-centre rasterisation puts the fill where the mesh is, with
    anti-aliased edges. The outline is drawn into the same texture rather
    than as draw items: a texture's new pixels reach the screen one frame
    after draw items do (measured under Xvfb, raw and dynamic textures
    alike), so separate items would run a frame ahead of the fill while
    playing.

    Parameters
    ----------
    parent : int or str
        Draw node the image is added to.
    width, height : int
        Canvas size in pixels.
    downscale : int
        Canvas pixels per texture pixel.
    outline : (4,) int, optional
        RGBA of the outline (0-255); None draws none.
    """

    def __init__(self, parent, width, height, downscale=1, outline=OUTLINE):
        self.parent, self.downscale = parent, int(downscale)
        self.outline = None if outline is None else np.asarray(outline, dtype=np.float32) / 255
        self._registry = dpg.add_texture_registry()
        self._texture = self._image = None
        self._picture = None
        self.resize(width, height)

    def resize(self, width, height):
        """Recreate the texture for a canvas of ``width`` x ``height``."""
        for item in (self._image, self._texture):
            if item is not None:
                dpg.delete_item(item)
        self.fill = CanvasFill(width, height, self.downscale, outline=self.outline, outline_width=OUTLINE_WIDTH)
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


class MeshCanvas:
    """A drawlist showing the current frame of an :class:`app.state.AppState`.

    Parameters
    ----------
    parent : int or str
        Container the drawlist is added to.
    width, height : int
        Canvas size in pixels.
    item_budget : int
        Meshes with more triangles are drawn as outlines.
    """

    def __init__(self, parent, width, height, item_budget=ITEM_BUDGET):
        self.width, self.height = int(width), int(height)
        self.item_budget = int(item_budget)
        self.transform = CanvasTransform()
        self._table_color = None
        self._set_table("deviation")
        self.drawlist = dpg.add_drawlist(self.width, self.height, parent=parent)
        self._background = dpg.draw_rectangle((0, 0), (self.width, self.height), fill=BACKGROUND,
                                              color=BACKGROUND, parent=self.drawlist)
        self._fill_node = dpg.add_draw_node(parent=self.drawlist)
        self._splat = None
        self.world = dpg.add_draw_node(parent=self.drawlist)
        self.screen = dpg.add_draw_node(parent=self.drawlist)
        self._mesh_node = None
        self._triangles = []
        self._outline_items = []
        self._levels = None
        self._faces = None
        self._loops = []
        self._shown_key = None
        self._anchor_path = dpg.draw_polyline([(0, 0), (0, 0)], color=ANCHOR_PATH, thickness=2, parent=self.world)
        self._path_shown = None
        self._hover_tri = dpg.draw_triangle((0, 0), (0, 0), (0, 0), color=HOVER, thickness=3,
                                            parent=self.world, show=False)
        self._anchor_marker = dpg.draw_circle((0, 0), 6, color=ANCHOR, fill=(255, 255, 255, 200), thickness=3,
                                              parent=self.screen)
        self._hover_ring = dpg.draw_circle((0, 0), HOVER_RING_PX, color=HOVER_RING, thickness=2, parent=self.screen,
                                           show=False)
        self._pins = []
        self._box = dpg.draw_rectangle((0, 0), (0, 0), color=(30, 120, 220, 255), fill=(30, 120, 220, 40),
                                       parent=self.screen, show=False)
        self._twin_marker = dpg.draw_circle((0, 0), 6, color=ANCHOR, fill=(255, 255, 255, 200), thickness=3,
                                            parent=self.screen, show=False)
        self._panel_labels = [dpg.draw_text((0, 0), "", color=(30, 30, 30, 255), size=18, parent=self.screen,
                                            show=False) for _ in range(2)]
        self._hover_box = dpg.draw_rectangle((0, 0), (0, 0), fill=(255, 255, 240, 235), color=(90, 90, 90, 255),
                                             parent=self.screen, show=False)
        self._hover_text = dpg.draw_text((0, 0), "", color=(10, 10, 10, 255), size=14, parent=self.screen,
                                         show=False)

    # ------------------------------------------------------------------ building

    @property
    def outline_only(self):
        """bool : the mesh is too large to draw triangle by triangle."""
        return self._faces is not None and len(self._faces) > self.item_budget

    def build(self, state):
        """(Re)create the items of the state's mesh (once per loaded mesh).

        Parameters
        ----------
        state : app.state.AppState
        """
        if self._mesh_node is not None:
            dpg.delete_item(self._mesh_node)
        self._faces = state.mesh.faces
        self._loops = boundary_loops(self._faces)
        self._mesh_node = dpg.add_draw_node(parent=self.world, before=self._anchor_path)
        X = state.frame().X
        if self.outline_only:
            self._splat_setup(state)
            self._triangles = []
            self._outline_items = []  # the fill draws the outline (RasterFill)
        else:
            self._tri_node = dpg.add_draw_node(parent=self._mesh_node)
            self._triangles = self._triangle_items(X, self._tri_node)
            self._outline_items = []
            if self._splat is not None:
                self._splat.show(False)
        self._onion = [self._polylines(state.mesh.vertices, ONION_START), self._polylines(state.Q, ONION_END)]
        self._ghosts = [self._polylines(X, GHOST) for _ in range(2 * MAX_GHOSTS)]
        self._ghost_key = None
        self._twin = None  # the other method's triangles, made when side by side is first shown
        self._twin_levels = self._twin_key = None
        self._levels = None
        self._shown_key = None
        self._texture_shown = self._texture_image = None
        self._wire_shown = True
        self._items_shown = True

    def _build_twin(self, X):
        node = dpg.add_draw_node(parent=self._mesh_node)
        if self.outline_only:  # too many triangles for a second set of items: the outline
            items = [dpg.draw_polyline(X[loop].tolist(), color=OUTLINE, thickness=2, parent=node)
                     for loop in self._loops]
        else:
            items = self._triangle_items(X, node)
        self._twin = (node, items)

    def _triangle_items(self, X, parent):
        """One draw_triangle per face of pose X (wireframe edge, the lowest level's fill) under ``parent``."""
        fill = self._fills[0]
        return [dpg.draw_triangle(c[0], c[1], c[2], color=EDGE, fill=fill, thickness=1, parent=parent)
                for c in X[self._faces].tolist()]

    def _splat_setup(self, state):
        if self._splat is None:
            self._splat = RasterFill(self._fill_node, self.width, self.height)
        self._splat.show(True)

    def _set_table(self, color):
        """Use the colour table of ``color`` (a measure); True if it changed."""
        if color == self._table_color:
            return False
        self._table_color = color
        self.lut = color_table(color, LEVELS)
        self._fills = _rgba_lists(self.lut)
        return True

    def _polylines(self, V, color):
        node = dpg.add_draw_node(parent=self._mesh_node, show=False)
        for loop in self._loops:
            dpg.draw_polyline(np.ascontiguousarray(V[loop]).tolist(), color=color, thickness=2, parent=node)
        return node

    def _update_ghosts(self, state):
        """Outlines of the neighbouring frames, fading with distance (onion skin on)."""
        ghosts = state.ghost_frames() if state.display.onion else []
        key = tuple((id(X), round(fade, 3)) for X, fade in ghosts)
        if key == self._ghost_key:
            return
        self._ghost_key = key
        for i, node in enumerate(self._ghosts):
            if i >= len(ghosts):
                dpg.configure_item(node, show=False)
                continue
            X, fade = ghosts[i]
            color = (*GHOST[:3], int(GHOST[3] * fade))
            for item, loop in zip(dpg.get_item_children(node, 2), self._loops):
                _configure(item, points=X[loop].tolist(), color=color)
            dpg.configure_item(node, show=True)

    def update_pins(self, editor):
        """Pose mode: a pin at each handle's target (a region's at its first vertex), hidden otherwise."""
        targets = [] if editor is None else self.transform.world_to_screen(editor.targets).tolist()
        dragging = None if editor is None else editor.dragging
        while len(self._pins) < len(targets):
            self._pins.append(dpg.draw_circle((0, 0), PIN_PX, color=PIN_EDGE, fill=PIN, thickness=2,
                                              parent=self.screen))
        for i, item in enumerate(self._pins):
            if i < len(targets):
                _configure(item, center=targets[i], show=True, fill=PIN_DRAGGED if i == dragging else PIN)
            else:
                _configure(item, show=False)

    def show_box(self, a, b):
        """The box of a Shift-drag selection (None hides it)."""
        if a is None:
            dpg.configure_item(self._box, show=False)
        else:
            dpg.configure_item(self._box, pmin=np.minimum(a, b).tolist(), pmax=np.maximum(a, b).tolist(), show=True)

    def ghosts_shown(self):
        """int : ghost outlines drawn now."""
        return sum(bool(dpg.get_item_configuration(node)["show"]) for node in getattr(self, "_ghosts", ()))

    def _update_twin(self, state, twin, scale):
        """The other method beside the current one (side by side), shifted by ``twin.offset``."""
        if twin is None:
            if self._twin is not None:
                dpg.configure_item(self._twin[0], show=False)
            return
        X = twin.frame.X + twin.offset
        if self._twin is None:
            self._build_twin(X)
        node, items = self._twin
        dpg.configure_item(node, show=True)
        key = (twin.frame.t, twin.frame.mode, id(twin.frame.X), tuple(twin.offset))
        if self.outline_only:
            if key != self._twin_key:
                for item, loop in zip(items, self._loops):
                    _configure(item, points=X[loop].tolist())
            self._twin_key = key
            return
        levels = self._levels_for(state, twin.frame, scale)
        if key == self._twin_key and np.array_equal(levels, self._twin_levels):
            return
        changed = np.ones(len(levels), dtype=bool) if self._twin_levels is None else levels != self._twin_levels
        self._send(items, X, levels, changed, key != self._twin_key)
        self._twin_levels, self._twin_key = levels, key

    # ------------------------------------------------------------------ per frame

    def resize(self, width, height):
        """Change the canvas size (the caller refits)."""
        self.width, self.height = int(width), int(height)
        dpg.configure_item(self.drawlist, width=self.width, height=self.height)
        if self._splat is not None:
            self._splat.resize(self.width, self.height)
            self._splat.show(self.outline_only)
            self._shown_key = None
        dpg.configure_item(self._background, pmax=(self.width, self.height))

    def fit(self, lo, hi):
        """Fit the world box ``[lo, hi]`` to the canvas."""
        self.transform.fit(lo, hi, self.width, self.height)
        self.apply_transform()

    def apply_transform(self):
        """Send the world-to-canvas matrix to the world node."""
        tr = self.transform
        matrix = dpg.create_translation_matrix([float(tr.offset[0]), float(tr.offset[1])]) * \
            dpg.create_scale_matrix([tr.scale, -tr.scale])
        dpg.apply_transform(self.world, matrix)

    def update(self, state, frame, scale, twin=None):
        """Show ``frame`` of ``state`` with colors on ``scale``.

        Parameters
        ----------
        state : app.state.AppState
        frame : app.state.Frame
        scale : app.colors.ColorScale
            Colour scale of the selected measure.
        twin : app.state.Twin, optional
            The other method's frame and its offset, drawn beside (side by side).

        Returns
        -------
        int
            Number of draw items updated.
        """
        for node in self._onion:
            dpg.configure_item(node, show=state.display.onion)
        self._update_ghosts(state)
        self._update_anchor(state, twin)
        if self._set_table(scale.color):
            self._levels = self._twin_levels = None  # every fill is resent in the new colours
        self._update_twin(state, twin, scale)
        self._update_wireframe(state.display.wireframe)
        key = (frame.t, frame.mode, id(frame.X))
        levels = self._levels_for(state, frame, scale)
        texture = state.texture() if state.display.color == "texture" else None
        self._update_texture(frame, texture, key)
        if self.outline_only:
            return 1 if texture is not None else self._update_outline(frame, key, levels)
        items_shown = texture is None or state.display.wireframe  # the texture alone needs no triangle items
        if items_shown != self._items_shown:
            self._items_shown = items_shown
            dpg.configure_item(self._tri_node, show=items_shown)
            self._shown_key = None  # positions are sent again when they show
        if not items_shown:
            return 1
        if key == self._shown_key and np.array_equal(levels, self._levels):
            return 0
        moved = key != self._shown_key
        changed = np.ones(len(levels), dtype=bool) if self._levels is None else levels != self._levels
        count = self._send(self._triangles, frame.X, levels, changed, moved)
        self._levels, self._shown_key = levels, key
        return count

    def _levels_for(self, state, frame, scale):
        if state.display.color in ("plain", "texture"):  # plain fill or none; inverted triangles stay marked
            unmarked = -2 if state.display.color == "texture" and state.texture() is not None else -1
            return np.where(frame.distortion.inverted, LEVELS, unmarked).astype(np.int64)
        return scale.levels(frame.distortion, LEVELS)

    def _update_texture(self, frame, texture, key):
        """Texture mode: the image painted through the texture coordinates under the items (their fill clear)."""
        if texture is None:
            if self._texture_shown is not None:
                self._texture_shown = None
                if self._splat is not None:
                    self._splat.show(self.outline_only)
                    self._shown_key = None  # the colour fill is painted again
            return
        if self._splat is None:
            self._splat = RasterFill(self._fill_node, self.width, self.height)
        if self._texture_image is not texture.image:
            self._texture_image = texture.image
            self._splat.set_texture(np.ascontiguousarray(texture.image))
        view = (key, self.transform.scale, tuple(self.transform.offset), self.width, self.height)
        if view != self._texture_shown:
            self._texture_shown = view
            self._splat.show(True)
            self._splat.update_texture(self.transform.world_to_screen(frame.X), self._faces, texture.uv)

    def _update_wireframe(self, on):
        """Show or hide the triangle edges (one pass over the items when it changes)."""
        if on == self._wire_shown or self.outline_only:
            return
        self._wire_shown = on
        color = EDGE if on else (0, 0, 0, 0)
        for item in self._triangles + (self._twin[1] if self._twin is not None and not self.outline_only else []):
            _configure(item, color=color)

    def _send(self, items, X, levels, changed, moved):
        fills = [*self._fills, CLEAR, (*PLAIN_RGB, 255)]  # level -2: clear (the texture shows), -1: plain
        if moved:
            corners = X[self._faces].tolist()
            level_list = levels.tolist()
            changed_list = changed.tolist()
            for item, c, level, ch in zip(items, corners, level_list, changed_list):
                if ch:
                    _configure(item, p1=c[0], p2=c[1], p3=c[2], fill=fills[level])
                else:
                    _configure(item, p1=c[0], p2=c[1], p3=c[2])
            return len(items)
        idx = np.flatnonzero(changed)
        for i, level in zip(idx.tolist(), levels[idx].tolist()):
            _configure(items[i], fill=fills[level])
        return len(idx)

    def _update_outline(self, frame, key, levels):
        view = (key, self.transform.scale, tuple(self.transform.offset))
        if view == self._shown_key and np.array_equal(levels, self._levels):
            return 0
        table = np.vstack([self.lut, [(*PLAIN_RGB, 255)]]).astype(np.float32) / np.float32(255)  # plain: -1
        colors = table[np.where(levels < 0, len(table) - 1, levels)]
        self._splat.update(self.transform.world_to_screen(frame.X), self._faces, colors)
        self._shown_key, self._levels = view, levels
        return 1

    def _update_anchor(self, state, twin=None):
        path = state.anchor_path()
        if path is not self._path_shown:  # a new path only when the anchor or the keys change
            self._path_shown = path
            _configure(self._anchor_path, points=path.tolist())
        position = state.anchor_position()
        centre = self.transform.world_to_screen(position)
        dpg.configure_item(self._anchor_marker, center=centre.tolist())
        if twin is not None:  # the twin's anchor is where the current one is: both move the same way
            dpg.configure_item(self._twin_marker, center=self.transform.world_to_screen(position + twin.offset).tolist())
        dpg.configure_item(self._twin_marker, show=twin is not None)
        for label, item in zip(("" if twin is None else twin.labels[0], "" if twin is None else twin.labels[1]),
                               self._panel_labels):
            dpg.configure_item(item, text=label, show=bool(label))
        if twin is not None:
            lo, hi = twin.box
            for x, item in zip((lo[0], lo[0] + twin.offset[0]), self._panel_labels):
                screen = self.transform.world_to_screen(np.array([x, hi[1]]))
                dpg.configure_item(item, pos=(float(screen[0]), max(float(screen[1]) - 24, 2.0)))

    # ------------------------------------------------------------------ hover

    def show_hover(self, X, face, screen_xy, lines):
        """Outline triangle ``face`` of frame X and label it near the cursor.

        Parameters
        ----------
        X : (n, 2) float array
        face : int or None
            None hides the label.
        screen_xy : (2,) array_like
            Cursor in canvas pixels.
        lines : list of str
        """
        if face is None:
            for item in (self._hover_tri, self._hover_ring, self._hover_box, self._hover_text):
                dpg.configure_item(item, show=False)
            return
        c = X[self._faces[face]].tolist()
        dpg.configure_item(self._hover_tri, p1=c[0], p2=c[1], p3=c[2], show=True)
        centre = self.transform.world_to_screen(X[self._faces[face]].mean(axis=0))
        dpg.configure_item(self._hover_ring, center=centre.tolist(), show=True)
        text = "\n".join(lines)
        size = 14
        w = size * 0.6 * max(len(s) for s in lines) + 10
        h = size * 1.15 * len(lines) + 8
        x = min(float(screen_xy[0]) + 16, self.width - w - 2)
        y = min(float(screen_xy[1]) + 16, self.height - h - 2)
        dpg.configure_item(self._hover_box, pmin=(x, y), pmax=(x + w, y + h), show=True)
        dpg.configure_item(self._hover_text, pos=(x + 5, y + 4), text=text, size=size, show=True)

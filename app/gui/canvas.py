"""The mesh canvas: Dear PyGui draw items created once per mesh, updated per frame.

The mesh lives in a world-space ``draw_node`` whose transform maps world
(y up) to canvas pixels, so zooming and panning change one matrix and no
item. Two ways to draw a frame, chosen by the triangles it shows (both
meshes counted side by side):

* as items: one ``draw_triangle`` per triangle (fill plus wireframe
  edge); a frame resends its three corners, and its fill only when the
  triangle's color level changed. An item update costs about 2 us,
  whatever it changes;
* rasterised: the fill (flat colors or the texture) is rasterised into
  one texture (:class:`RasterFill`: compiled with numba where it is
  installed, else with numpy passes), and the wireframe is a
  few long polylines along the mesh's edges (:class:`WireLines`), for
  meshes of at most ``wire_budget`` triangles; without the wireframe, or
  for larger meshes (``outline_only``), polylines along its outline. The
  lines cover the fill's pixel edge. Its cost grows with the pixels
  covered. A texture without the wireframe is always drawn this way.

:func:`raster_saves` compares the two from the triangle count and the
covered pixels (a cost model fitted by ``benchmarks/bench_app_frame.py
--calibrate``), so a small or zoomed-in mesh is drawn as items and a large
or side-by-side one rasterised.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

import dearpygui.dearpygui as dpg

from ..colors import END_RGB, GHOST_RGB, PLAIN_RGB, START_RGB, color_table
from ..ghosts import GHOST_ALPHA
from ..limits import GHOSTS, WIREFRAME_MAX_TRIANGLES
from ..raster import fill_engine
from ...core.geometry import signed_areas
from ...core.options import check_choice
from .canvas_layers import EDGE, EDGE_LINE, RasterFill, WireLines, configure as _configure, lists_untracked
from .canvas_math import LEVELS, CanvasTransform, boundary_loops, wire_trails
from .overlays import ANCHOR, Overlays

__all__ = ["MeshCanvas", "RasterFill", "WireLines", "DRAWINGS", "raster_saves", "ANCHOR", "EDGE", "EDGE_LINE"]

#: How a frame is drawn: chosen by :func:`raster_saves`, or always one way.
DRAWINGS = ("auto", "items", "raster")
#: The cost model of :func:`raster_saves`, in microseconds, by the fill's engine (``app.raster.fill_engine``),
#: fitted by ``benchmarks/bench_app_frame.py --calibrate [--engine E]`` (which prints the fit and how often it
#: picks the faster way): what a triangle costs more as an item than rasterised, and the raster's extra cost,
#: fixed and per covered pixel.
COST_US = {"numba": (2.66, 724.0, 0.00292), "numpy": (2.26, 85.0, 0.0187)}
#: A frame is rasterised only when the model predicts it saves more than this (microseconds): near a tie
#: the model errs both ways by about as much (the gingerbread man side by side: 0.4 ms saved predicted,
#: 0.5-1 ms lost measured), and the items' anti-aliased triangles look better up close.
RASTER_MARGIN_US = 1000.0


def raster_saves(triangles, pixels, engine):
    """Microseconds a frame saves by being rasterised instead of drawn as items (negative: items are cheaper).

    The canvas rasterises when this exceeds :data:`RASTER_MARGIN_US`.

    Parameters
    ----------
    triangles : int
        Triangles drawn (both meshes side by side).
    pixels : float
        Canvas pixels they cover.
    engine : {"numba", "numpy"}
        Who rasterises (:data:`COST_US`).
    """
    item, fixed, per_pixel = COST_US[engine]
    return item * triangles - fixed - per_pixel * pixels
BACKGROUND = (250, 250, 247, 255)
OUTLINE = (40, 40, 40, 255)
OUTLINE_WIDTH = 2
ONION_START = (*START_RGB, 110)
ONION_END = (*END_RGB, 110)
#: A ghost's outline at full strength: the one opacity the exports use too (:data:`app.ghosts.GHOST_ALPHA`).
GHOST = (*GHOST_RGB, GHOST_ALPHA)
#: Ghosts of neighbouring frames on each side of t, at most.
MAX_GHOSTS = int(GHOSTS.high)
#: A triangle's fill in texture mode: clear, so the painted image under it shows.
CLEAR = (0, 0, 0, 0)


class _Mode(NamedTuple):
    """How the last frame was drawn (the canvas shows and hides its items by it)."""

    raster: bool
    meshes: int  # meshes shown: 2 side by side
    textured: bool
    wireframe: bool


def _rgba_lists(lut):
    return [tuple(int(c) for c in row) for row in lut]


class MeshCanvas:
    """A drawlist showing the current frame of an :class:`app.state.AppState`.

    Parameters
    ----------
    parent : int or str
        Container the drawlist is added to.
    width, height : int
        Canvas size in pixels.
    wire_budget : int
        Largest mesh drawn with its wireframe (and hover); larger ones as the outline only.
    drawing : {"auto", "items", "raster"}
        How frames are drawn (:data:`DRAWINGS`): the cheaper way by :func:`raster_saves`, or always one
        way (the attribute may be changed).
    """

    def __init__(self, parent, width, height, wire_budget=WIREFRAME_MAX_TRIANGLES, drawing="auto"):
        self.width, self.height = int(width), int(height)
        self.wire_budget = int(wire_budget)
        self.drawing = drawing
        #: str : who rasterises the fill, "numba" or "numpy" (``app.raster.fill_engine``): numba where it is
        #: installed until the fill is made and says (the app checks that numba works in a thread at start);
        #: may be set before the first rasterised frame.
        self.engine = fill_engine(load=False)
        self.transform = CanvasTransform()
        self._table_color = None
        self._set_table("deviation")
        self.drawlist = dpg.add_drawlist(self.width, self.height, parent=parent)
        self._background = dpg.draw_rectangle((0, 0), (self.width, self.height), fill=BACKGROUND,
                                              color=BACKGROUND, parent=self.drawlist)
        # world space under the fill (the onion skin), the raster fill, world space over it (the mesh's items)
        self._under = dpg.add_draw_node(parent=self.drawlist)
        self._fill_node = dpg.add_draw_node(parent=self.drawlist)
        self._splat = None
        self.world = dpg.add_draw_node(parent=self.drawlist)
        self.screen = dpg.add_draw_node(parent=self.drawlist)
        self._mesh_node = None
        self._faces = None
        self._loops = []
        self._lines = {}  # "wireframe" or "outline": WireLines of the current method and of the twin, when needed
        self._mode = None
        self.overlays = Overlays(self.world, self.screen)

    # ------------------------------------------------------------------ building

    @property
    def outline_only(self):
        """bool : the mesh is too large for a wireframe or hover: its fill and outline are drawn."""
        return self._faces is not None and len(self._faces) > self.wire_budget

    @property
    def drawing(self):
        """str : how frames are drawn, one of :data:`DRAWINGS`."""
        return self._drawing

    @drawing.setter
    def drawing(self, drawing):
        self._drawing = check_choice("drawing", drawing, DRAWINGS)

    @property
    def rastered(self):
        """bool : the last frame was rasterised (:class:`RasterFill`), not drawn as an item per triangle."""
        return self._mode is not None and self._mode.raster

    @property
    def texture_shown(self):
        """bool : the last frame showed the mesh's texture."""
        return self._mode is not None and self._mode.textured

    def build(self, state):
        """(Re)create the items of the state's mesh (once per loaded mesh).

        Parameters
        ----------
        state : app.state.AppState
        """
        if self._mesh_node is not None:
            dpg.delete_item(self._mesh_node)
            dpg.delete_item(self._onion_node)
        self._faces = state.mesh.faces
        n = len(state.mesh.vertices)
        self._pair_faces = np.concatenate([self._faces, self._faces + n])  # side by side: the twin's vertices follow
        self._area = float(np.abs(signed_areas(state.mesh.vertices, self._faces)).sum())  # world units
        self._loops = boundary_loops(self._faces, state.mesh.edge_table.boundary)  # edges known since loading
        self._wire_trails = lambda: self._trails_of(state.mesh, state.derived)
        self._mesh_node = dpg.add_draw_node(parent=self.world, before=self.overlays.anchor_path)
        self._onion_node = dpg.add_draw_node(parent=self._under)  # under the fill, items or raster alike
        self._onion, self._onion_key = [], ()  # one outline per key, made when the onion skin first shows them
        self._ghosts = [self._outline(state.mesh.vertices, GHOST) for _ in range(2 * MAX_GHOSTS)]
        self._ghost_key = None
        self._items = [None, None]  # (node, draw_triangle items) of the current method and of the twin, when needed
        self._lines = {}
        self._mode = None
        self._shown = [None, None]  # what each item set shows: (key, levels)
        self._raster_key = None
        self._texture_image = None
        self._wire_shown = True
        if self._splat is not None:
            self._splat.show(False)

    def prepare(self, document, derived):
        """What the first frame of a new document will ask for, computed before it (in the loading thread:
        :attr:`app.state.AppState.prepare`): the wireframe's polylines, of meshes that show it."""
        if document.mesh.n_faces <= self.wire_budget:
            self._trails_of(document.mesh, derived)

    @staticmethod
    def _trails_of(mesh, derived):
        return derived.value("wire_trails", mesh, lambda: wire_trails(mesh))

    def _item_set(self, which, X):
        """The draw_triangle items of the current method (0) or the twin (1), made when first needed."""
        if self._items[which] is None:
            node = dpg.add_draw_node(parent=self._mesh_node)
            fill, color = self._fills[0], EDGE if self._wire_shown else (0, 0, 0, 0)
            items = [dpg.draw_triangle(c[0], c[1], c[2], color=color, fill=fill, thickness=1, parent=node)
                     for c in X[self._faces].tolist()]
            self._items[which] = (node, items)
        return self._items[which]

    def _set_table(self, color):
        """Use the colour table of ``color`` (a measure); True if it changed."""
        if color == self._table_color:
            return False
        self._table_color = color
        self.lut = color_table(color, LEVELS)
        self._fills = [*_rgba_lists(self.lut), CLEAR, (*PLAIN_RGB, 255)]  # level -2: clear (texture), -1: plain
        self._colors = np.vstack([self.lut, [CLEAR, (*PLAIN_RGB, 255)]]).astype(np.float32) / np.float32(255)
        return True

    def _outline(self, V, color):
        """The onion skin's outline of pose V, hidden."""
        lines = WireLines(self._onion_node, self._loops, color=color, thickness=2)
        lines.draw(V)
        lines.show(False)
        return lines

    def _update_onion(self, state):
        """The onion skin's outlines of every key (:meth:`app.state.AppState.onion_poses`), as the exports draw.

        Drawn again only while shown and when a key's pose changed (an edit, a key added or removed).
        """
        poses = state.onion_poses() if state.display.onion else ()
        if len(poses) == len(self._onion_key) and all(a is b for a, b in zip(poses, self._onion_key)):
            return  # (the poses drawn are kept: an edit's new array cannot take an old one's id)
        self._onion_key = poses
        while len(self._onion) < len(poses):
            self._onion.append(self._outline(poses[0], ONION_END))
        for i, lines in enumerate(self._onion):
            if i < len(poses):
                lines.draw(poses[i], ONION_START if i == 0 else ONION_END)
            lines.show(i < len(poses))

    def _update_ghosts(self, state):
        """Outlines of the neighbouring frames, fading with distance (onion skin on)."""
        ghosts = state.ghost_frames() if state.display.onion else []
        key = tuple((id(X), round(fade, 3)) for X, fade in ghosts)
        if key == self._ghost_key:
            return
        self._ghost_key = key
        for i, lines in enumerate(self._ghosts):
            if i < len(ghosts):
                X, fade = ghosts[i]
                lines.draw(X, (*GHOST[:3], int(GHOST[3] * fade)))
            lines.show(i < len(ghosts))

    def ghosts_shown(self):
        """int : ghost outlines drawn now."""
        return sum(lines.shown for lines in getattr(self, "_ghosts", ()))

    # ------------------------------------------------------------------ per frame

    def resize(self, width, height):
        """Change the canvas size (the caller refits)."""
        self.width, self.height = int(width), int(height)
        dpg.configure_item(self.drawlist, width=self.width, height=self.height)
        if self._splat is not None:
            self._splat.resize(self.width, self.height)
            self._splat.show(False)
            self._mode = self._raster_key = None  # shown and painted again at the next frame
        dpg.configure_item(self._background, pmax=(self.width, self.height))

    def fit(self, lo, hi):
        """Fit the world box ``[lo, hi]`` to the canvas."""
        self.transform.fit(lo, hi, self.width, self.height)
        self.apply_transform()

    def apply_transform(self):
        """Send the world-to-canvas matrix to the world nodes."""
        tr = self.transform
        matrix = dpg.create_translation_matrix([float(tr.offset[0]), float(tr.offset[1])]) * \
            dpg.create_scale_matrix([tr.scale, -tr.scale])
        for node in (self._under, self.world):
            dpg.apply_transform(node, matrix)

    def flush(self):
        """Start of a frame: send what the last one deferred (the wireframe lines of a rasterised frame)."""
        return sum(line.flush() for lines in self._lines.values() for line in lines)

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
            Number of draw items or textures updated.
        """
        self._update_onion(state)
        self._update_ghosts(state)
        self.overlays.update_anchor(state, self.transform, twin)
        if self._set_table(scale.color):
            self._shown = [None, None]  # every fill is resent in the new colours
            self._raster_key = None
        frames = [frame] if twin is None else [frame, twin.frame]
        poses = [frame.X] if twin is None else [frame.X, twin.frame.X + twin.offset]  # world, as drawn
        levels = [self._levels_for(state, f, scale) for f in frames]
        keys = [(frame.t, frame.mode, id(frame.X))]  # what each pose shows, the twin's offset included
        if twin is not None:
            keys.append((twin.frame.t, twin.frame.mode, id(twin.frame.X), tuple(twin.offset)))
        texture = state.texture() if state.display.color == "texture" else None
        wireframe = state.display.wireframe
        raster = self._rasterise(len(frames)) or (texture is not None and not wireframe)  # (items would be hidden)
        self._set_mode(_Mode(raster, len(frames), texture is not None, wireframe))
        if raster:
            return self._update_raster(poses, levels, keys, texture)
        count = self._update_texture(poses, keys, texture)
        for which, (X, lv, key) in enumerate(zip(poses, levels, keys)):
            count += self._update_items(which, X, lv, key)
        return count

    def _rasterise(self, count):
        """Whether to rasterise ``count`` copies of the mesh at the current zoom (:attr:`drawing`)."""
        if self.outline_only or self.drawing == "raster":
            return True
        saved = raster_saves(len(self._faces) * count, self.covered_pixels(count), self.engine)
        return self.drawing == "auto" and saved > RASTER_MARGIN_US

    def covered_pixels(self, count=1):
        """float : canvas pixels ``count`` copies of the rest mesh cover at the current zoom (at most the canvas)."""
        return min(self._area * self.transform.scale ** 2 * count, float(self.width * self.height))

    def _set_mode(self, mode):
        """Show the items (or the raster and the lines) of the frame's drawing mode, hide the rest."""
        if mode == self._mode:
            return
        self._mode = mode
        if self._splat is not None:
            self._splat.show(mode.raster or mode.textured)
        for which, item_set in enumerate(self._items):
            if item_set is not None:
                on = not mode.raster and which < mode.meshes
                dpg.configure_item(item_set[0], show=on)
                if not on:
                    self._shown[which] = None  # positions are sent again when they show
        self._set_wireframe(mode.wireframe)
        for kind, lines in self._lines.items():
            for which, line in enumerate(lines):
                line.show(mode.raster and kind == self._line_kind() and which < mode.meshes)
        self._raster_key = None

    def _line_kind(self):
        """The lines over a rasterised fill: its wireframe, or (without, or too many triangles) its outline."""
        return "wireframe" if self._mode.wireframe and not self.outline_only else "outline"

    def _line_set(self):
        """The :class:`WireLines` of the current kind for the current method and the twin, made when first needed."""
        kind = self._line_kind()
        if kind not in self._lines:
            if kind == "wireframe":
                trails, style = self._wire_trails(), {}
            else:
                trails, style = self._loops, dict(color=OUTLINE, thickness=OUTLINE_WIDTH)
            self._lines[kind] = [WireLines(self._mesh_node, trails, **style) for _ in range(2)]
            for which, line in enumerate(self._lines[kind]):
                line.show(which < self._mode.meshes)
        return self._lines[kind]

    def _levels_for(self, state, frame, scale):
        if state.display.color in ("plain", "texture"):  # plain fill or none; inverted triangles stay marked
            unmarked = -2 if state.display.color == "texture" and state.texture() is not None else -1
            return np.where(frame.distortion.inverted, LEVELS, unmarked).astype(np.int64)
        return scale.levels(frame.distortion, LEVELS)

    def _fill(self):
        if self._splat is None:
            self._splat = RasterFill(self._fill_node, self.width, self.height, engine=self.engine)
            self.engine = self._splat.fill.engine  # numpy's, where numba is installed but does not work
        return self._splat

    def _scene(self, poses):
        """Screen points and faces of every mesh shown (the twin's vertices after the current one's)."""
        X = poses[0] if len(poses) == 1 else np.concatenate(poses)
        return self.transform.world_to_screen(X), self._faces if len(poses) == 1 else self._pair_faces

    def _view_key(self, keys):
        return (tuple(keys), self.transform.scale, tuple(self.transform.offset), self.width, self.height)

    def _paint_texture(self, poses, texture):
        fill = self._fill()
        if self._texture_image is not texture.image:
            self._texture_image = texture.image
            fill.set_texture(np.ascontiguousarray(texture.image))
        P, F = self._scene(poses)
        fill.update_texture(P, F, texture.uv if len(poses) == 1 else np.concatenate([texture.uv] * len(poses)))

    def _update_texture(self, poses, keys, texture):
        """Items drawn (with their edges): the texture (if shown) painted under them, their fill clear."""
        if texture is None:
            return 0
        view = ("texture", self._view_key(keys))
        if view == self._raster_key:
            return 0
        self._raster_key = view
        self._paint_texture(poses, texture)
        return 1

    def _update_raster(self, poses, levels, keys, texture):
        """The fill rasterised, with its wireframe or outline as lines over it (a frame late, as the fill)."""
        view = ("raster", texture is not None, self._view_key(keys))
        if view == self._raster_key and all(np.array_equal(a, b) for a, b in zip(levels, self._raster_levels)):
            return 0
        self._raster_key, self._raster_levels = view, levels
        if texture is not None:
            self._paint_texture(poses, texture)
        else:
            P, F = self._scene(poses)
            self._fill().update(P, F, self._colors[np.concatenate(levels)])
        for line, X in zip(self._line_set(), poses):
            line.set(X)
        return 1

    def _set_wireframe(self, on):
        """Show or hide the triangle items' edges (one pass over the items when it changes)."""
        if on == self._wire_shown:
            return
        self._wire_shown = on
        color = EDGE if on else (0, 0, 0, 0)
        for item_set in self._items:
            for item in (() if item_set is None else item_set[1]):
                _configure(item, color=color)

    def _update_items(self, which, X, levels, key):
        """Send the corners of pose X and the fills whose level changed to item set ``which``."""
        node, items = self._item_set(which, X)
        last = self._shown[which]
        if last is not None and last[0] == key and np.array_equal(levels, last[1]):
            return 0
        self._shown[which] = (key, levels)
        fills = self._fills
        if last is None or last[0] != key:  # moved: every triangle's corners, and the fills that changed
            changed = (np.ones(len(levels), dtype=bool) if last is None else levels != last[1]).tolist()
            with lists_untracked():
                corners = X[self._faces].tolist()
            for item, c, level, ch in zip(items, corners, levels.tolist(), changed):
                if ch:
                    _configure(item, p1=c[0], p2=c[1], p3=c[2], fill=fills[level])
                else:
                    _configure(item, p1=c[0], p2=c[1], p3=c[2])
            return len(items)
        idx = np.flatnonzero(levels != last[1])
        for i, level in zip(idx.tolist(), levels[idx].tolist()):
            _configure(items[i], fill=fills[level])
        return len(idx)

    # ------------------------------------------------------------------ overlays

    def update_pins(self, editor):
        """Pose mode: a pin at each handle's target of ``editor`` (None hides them)."""
        self.overlays.update_pins(editor, self.transform)

    def show_box(self, a, b):
        """The box of a Shift-drag selection between canvas pixels a and b (None hides it)."""
        self.overlays.show_box(a, b)

    def show_selection(self, selection):
        """The region being selected (:meth:`app.gestures.CanvasGestures.selection`; None hides it)."""
        self.overlays.show_selection(selection)

    def show_hover(self, X, face, screen_xy, lines):
        """Outline triangle ``face`` of frame X ((n, 2) world) and label it with ``lines`` near canvas pixel
        ``screen_xy`` (None hides it)."""
        self.overlays.show_hover(X, self._faces, face, screen_xy, lines, self.transform, (self.width, self.height))

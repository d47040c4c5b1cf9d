"""Rasterizing animation frames with Pillow (no GUI toolkit, no display).

A :class:`FrameRenderer` is set up once per animation with a fixed view
(the bounding box of every frame, so the picture does not jump), a fixed
color scale and optional onion-skin outlines of the start and end poses,
then draws each frame as one or more side-by-side :class:`Panel` s. Frames
are drawn supersampled and reduced for anti-aliasing; y points up.

Color modes (:data:`COLORS`): ``plain`` (one fill color), or one of the
distortion measures of :data:`core.MEASURE_INFO`, drawn on the one colour
scale the app shares (:class:`app.colors.ColorScale`) by the measure's ``scale``:

- ``linear`` (deviation): from 0 to the animation's maximum;
- ``log`` (conformal): logarithmic from 1 to the maximum;
- ``log-diverging`` (area ratio): logarithmic and diverging around 1
  (brown: shrunk, teal: grown).

Inverted triangles (``det J <= 0``) are drawn in :data:`INVERTED_COLOR`
in every color. With a :class:`Texture` the triangles show an image
instead (:class:`app.raster.TexturePainter`: bilinear, anti-aliased edges),
on a transparent background. The wireframe (triangle edges) is drawn for meshes of at
most :data:`app.limits.WIREFRAME_MAX_TRIANGLES` triangles, where it is
still readable, unless the caller says otherwise.

:func:`contact_sheet` lays several pictures out in a grid with one color
bar under them (``shapeinterp render --t``).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike
from PIL import Image, ImageDraw, ImageFont

from ..core import Distortion, InputError, display_path
from ..core.geometry import boundary_edges
from .colors import COLORS, EDGE_RGB, END_RGB, GHOST_RGB, INVERTED_RGB, START_RGB, ColorScale, measure_extent
from .ghosts import GHOST_ALPHA
from .limits import WIREFRAME_MAX_TRIANGLES
from .raster import TexturePainter

__all__ = [
    "COLORS",
    "INVERTED_COLOR",
    "ColorScale",
    "Panel",
    "Texture",
    "FrameRenderer",
    "bounds_of",
    "measure_extent",
    "contact_sheet",
    "wireframe_default",
]

BACKGROUND = (255, 255, 255)
EDGE_COLOR = EDGE_RGB
INVERTED_COLOR = INVERTED_RGB
TEXT_COLOR = (20, 20, 20)
SEPARATOR = (200, 200, 200)
SUPERSAMPLE = 2


def _gradient(scale: ColorScale, width: int, height: int) -> Image.Image:
    """The colour bar of ``scale`` as an RGB image, low values on the left."""
    table = scale.table()[:-1, :3]
    index = np.linspace(0, len(table) - 1, max(int(width), 1)).round().astype(np.intp)
    return Image.fromarray(np.repeat(table[index][None, :, :], max(int(height), 1), axis=0), "RGB")


@dataclass(frozen=True)
class Panel:
    """One picture of a frame.

    Attributes
    ----------
    vertices : (n, 2) float64 array
    label : str
        Shown at the top left, e.g. ``"ARAP"``.
    distortion : core.Distortion or None
        Per-triangle measures for the color and inverted triangles.
    ghosts : tuple of ((n, 2) float64 array, float)
        Onion skin: neighbouring frames outlined under this one (in
        :data:`app.colors.GHOST_RGB`) and the opacity of each, relative to
        :data:`app.ghosts.GHOST_ALPHA` (:func:`app.ghosts.ghost_indices`).
    """

    vertices: np.ndarray
    label: str = ""
    distortion: Distortion | None = None
    ghosts: tuple[tuple[np.ndarray, float], ...] = ()


@dataclass(frozen=True)
class Texture:
    """An image mapped onto the mesh through per-vertex texture coordinates.

    Attributes
    ----------
    image : (H, W, 4) uint8 array
        RGBA, straight alpha.
    uv : (n, 2) float64 array
        Texture coordinates of each vertex, as OBJ's ``vt``: u from the
        image's left (0) to its right edge (1), v from its bottom (0) to its
        top edge (1).
    """

    image: np.ndarray
    uv: np.ndarray

    @classmethod
    def read(cls, path: str | os.PathLike[str], uv: ArrayLike) -> Texture:
        """Read the image at ``path`` (any format Pillow reads) for coordinates ``uv``.

        Raises
        ------
        core.InputError
            The file cannot be read as an image (one line naming it).
        """
        try:
            with Image.open(path) as picture:
                image = np.asarray(picture.convert("RGBA"))
        except (OSError, ValueError, Image.DecompressionBombError) as exc:
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise InputError(f"cannot read the texture image: {reason}", display_path(path)) from None
        return cls(image, np.asarray(uv, dtype=np.float64))


def wireframe_default(n_faces: int) -> bool:
    """Whether a mesh's wireframe is drawn when the caller does not say.

    Parameters
    ----------
    n_faces : int

    Returns
    -------
    bool
        True up to :data:`app.limits.WIREFRAME_MAX_TRIANGLES` triangles;
        above, the edges would cover the fill with grey noise.
    """
    return int(n_faces) <= WIREFRAME_MAX_TRIANGLES


def bounds_of(arrays: Iterable[ArrayLike]) -> np.ndarray:
    """Joint bounding box of several (n, 2) arrays.

    Parameters
    ----------
    arrays : iterable of (n, 2) array_like

    Returns
    -------
    (4,) float64 array
        ``xmin, ymin, xmax, ymax``.
    """
    box = np.array([np.inf, np.inf, -np.inf, -np.inf])
    for X in arrays:
        X = np.asarray(X, dtype=np.float64)
        box[:2] = np.minimum(box[:2], X.min(axis=0))
        box[2:] = np.maximum(box[2:], X.max(axis=0))
    if not np.all(np.isfinite(box)):
        raise ValueError("bounds_of needs at least one non-empty, finite array")
    return box


def _ghost_color(fade: float, mode: str) -> tuple[int, ...]:
    """A ghost's outline colour at opacity ``fade`` of :data:`app.ghosts.GHOST_ALPHA`, as the canvas blends it:
    over the background (``mode`` "RGB"), or premultiplied on a transparent one ("RGBa")."""
    alpha = GHOST_ALPHA * float(fade) / 255
    if mode == "RGBa":
        return (*(int(round(c * alpha)) for c in GHOST_RGB), int(round(255 * alpha)))
    return tuple(int(round(b + (g - b) * alpha)) for g, b in zip(GHOST_RGB, BACKGROUND))


def _font(size: float) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    try:
        return ImageFont.load_default(size=max(int(size), 6))
    except (TypeError, OSError, ImportError):  # Pillow without FreeType
        return ImageFont.load_default()


class FrameRenderer:
    """Draws frames of one animation with a fixed view and color scale.

    Parameters
    ----------
    faces : (m, 3) int array
    bounds : (4,) array_like
        ``xmin, ymin, xmax, ymax`` to fit in every panel
        (see :func:`bounds_of`).
    size : (int, int)
        Width and height of one panel in pixels; the image is
        ``panels * width`` wide.
    panels : int
        Number of panels side by side.
    scale : ColorScale, optional
        Defaults to plain.
    outlines : sequence of (n, 2) arrays, optional
        Onion skin: poses whose outlines are drawn under each frame
        (the first in blue, the others in orange); a panel's
        :attr:`Panel.ghosts` are drawn over them, fading.
    legend : bool, optional
        Draw the color bar (and the inverted swatch); default: when the
        scale is not plain.
    supersample : int
        Drawing scale before the reduction to ``size`` (anti-aliasing).
    wireframe : bool, optional
        Draw the triangle edges; default: :func:`wireframe_default`; never
        over a texture.
    texture : Texture, optional
        Draw the triangles textured (the color scale then only labels the
        legend, if any), on a transparent background: :meth:`render`
        returns RGBA.
    engine : {"auto", "numba", "numpy"}
        Who colors a texture's pixels (:class:`app.raster.TexturePainter`).
    transparent : bool
        Draw on a transparent background (alpha 0 outside the mesh, its
        outlines and labels): :meth:`render` returns RGBA, as with a texture.
    """

    def __init__(self, faces: ArrayLike, bounds: ArrayLike, size: tuple[int, int], panels: int = 1,
                 scale: ColorScale | None = None, outlines: Iterable[ArrayLike] = (), legend: bool | None = None,
                 supersample: int = SUPERSAMPLE, wireframe: bool | None = None, texture: Texture | None = None,
                 engine: str = "auto", transparent: bool = False) -> None:
        self.faces = np.ascontiguousarray(faces, dtype=np.int64)
        self.transparent = bool(transparent) or texture is not None
        self._painter = None if texture is None else TexturePainter(self.faces, texture.uv, texture.image,
                                                                    engine=engine)
        wireframe = wireframe_default(len(self.faces)) if wireframe is None else wireframe
        self.wireframe = texture is None and bool(wireframe)
        self.size = (int(size[0]), int(size[1]))
        self.panels = int(panels)
        self.scale = scale or ColorScale("plain")
        self.ss = max(int(supersample), 1)
        self.legend = self.scale.color != "plain" if legend is None else bool(legend)
        w, h = self.size
        ss = self.ss
        big, small = max(11.0, min(w, h) / 32) * ss, max(10.0, min(w, h) / 42) * ss
        self._font, self._small = _font(big), _font(small)
        self._header = int(round(big * 1.8))
        self._legend_full = int(round(small * 5.0))
        self._legend_h = self._legend_full if self.legend else 0
        self._transform = self._fit(np.asarray(bounds, dtype=np.float64))
        self._edges = boundary_edges(self.faces)
        self._outlines = [self._edge_lines(np.asarray(X, dtype=np.float64), self._edges) for X in outlines]

    @property
    def image_size(self) -> tuple[int, int]:
        """(int, int) : width and height of the rendered image."""
        return self.size[0] * self.panels, self.size[1]

    def _fit(self, bounds: np.ndarray) -> tuple[float, float, float]:
        """Scale and offsets mapping world (x, y) to supersampled panel pixels, y up."""
        w, h = self.size[0] * self.ss, self.size[1] * self.ss
        margin = 0.04 * min(w, h)
        top, bottom = self._header + margin / 2, h - self._legend_h - margin
        left, right = margin, w - margin
        span = np.maximum(bounds[2:] - bounds[:2], 1e-12)
        s = min((right - left) / span[0], max(bottom - top, 1.0) / span[1])
        cx, cy = (bounds[:2] + bounds[2:]) / 2
        return s, (left + right) / 2 - s * cx, (top + bottom) / 2 + s * cy

    def _pixels(self, X: np.ndarray) -> np.ndarray:
        s, ox, oy = self._transform
        out = np.empty_like(X)
        out[:, 0] = ox + s * X[:, 0]
        out[:, 1] = oy - s * X[:, 1]
        return out

    def _edge_lines(self, X: np.ndarray, edges: np.ndarray) -> np.ndarray:
        return self._pixels(X)[edges].reshape(-1, 4)

    def render(self, panels: Sequence[Panel], t: float | None = None) -> Image.Image:
        """Draw one frame.

        Parameters
        ----------
        panels : sequence of Panel
            At most ``self.panels``, left to right.
        t : float, optional
            Time shown at the top right of each panel.

        Returns
        -------
        PIL.Image.Image
            RGB, :attr:`image_size`; RGBA with a transparent background
            when textured or ``transparent``.
        """
        w, h = self.size[0] * self.ss, self.size[1] * self.ss
        textured = self._painter is not None
        # transparent: premultiplied ("RGBa": Pillow reduces it without two conversions of RGBA)
        image = Image.new("RGBa", (w * self.panels, h), (0, 0, 0, 0)) if self.transparent else \
            Image.new("RGB", (w * self.panels, h), BACKGROUND)
        draw = ImageDraw.Draw(image)
        for i, panel in enumerate(panels[: self.panels]):
            self._draw_panel(draw, panel, i * w, t)
            if i:
                draw.line([i * w, 0, i * w, h - self._legend_h], fill=SEPARATOR, width=self.ss)
        if self.legend:
            self._draw_legend(image, draw, h - self._legend_h)
        if self.ss > 1:
            image = image.reduce(self.ss)
        if self.transparent:
            image = image.convert("RGBA")
        if textured:
            for i, panel in enumerate(panels[: self.panels]):
                self._paste_textured(image, panel, i)
        return image

    def _paste_textured(self, image: Image.Image, panel: Panel, i: int) -> None:
        """Draw panel ``i`` textured over ``image`` (final size), at the pixels of the supersampled view."""
        w, h = self.size
        P = self._pixels(np.asarray(panel.vertices, dtype=np.float64)) / self.ss
        painter = cast(TexturePainter, self._painter)  # a textured renderer's
        layer = painter.render(P, (w, h), order=self._draw_order(panel.distortion))
        box = (i * w, 0, (i + 1) * w, h)
        image.paste(Image.alpha_composite(image.crop(box), Image.fromarray(layer, "RGBA")), box)

    def legend_strip(self, width: int) -> Image.Image:
        """The color bar and the inverted swatch alone, to put under several pictures.

        Parameters
        ----------
        width : int
            Width of the strip in pixels.

        Returns
        -------
        PIL.Image.Image
            RGB, ``width`` wide, as tall as the legend of one panel.
        """
        image = Image.new("RGB", (int(width) * self.ss, self._legend_full), BACKGROUND)
        self._draw_legend(image, ImageDraw.Draw(image), 0)
        return image.reduce(self.ss) if self.ss > 1 else image

    def _draw_panel(self, draw: ImageDraw.ImageDraw, panel: Panel, x0: int, t: float | None) -> None:
        ss = self.ss
        width = max(1, int(round(1.5 * ss)))
        shift = np.array([x0, 0, x0, 0], dtype=np.float64)
        for i, lines in enumerate(self._outlines):  # the first pose, then the end (or every other key)
            color = START_RGB if i == 0 else END_RGB
            for line in (lines + shift).tolist():
                draw.line(line, fill=color, width=width)
        for X, fade in panel.ghosts:  # over the key outlines, under the mesh, as on the canvas
            ghost = _ghost_color(fade, draw.mode)
            for line in (self._edge_lines(np.asarray(X, dtype=np.float64), self._edges) + shift).tolist():
                draw.line(line, fill=ghost, width=width)
        pad = int(round(0.5 * self._header / 1.8))
        if self._painter is None:
            self._draw_triangles(draw, panel, x0)
        if panel.label:
            draw.text((x0 + pad, pad), panel.label, font=self._font, fill=TEXT_COLOR)
        if t is not None:
            text = f"t = {t:.2f}"
            tw = draw.textlength(text, font=self._font)
            draw.text((x0 + self.size[0] * ss - pad - tw, pad), text, font=self._font, fill=TEXT_COLOR)

    def _draw_triangles(self, draw: ImageDraw.ImageDraw, panel: Panel, x0: int) -> None:
        P = self._pixels(np.asarray(panel.vertices, dtype=np.float64))
        P[:, 0] += x0
        order = self._draw_order(panel.distortion)
        triangles = P[self.faces[order]].reshape(-1, 6).tolist()
        fills = list(map(tuple, self.scale.colors(panel.distortion, len(self.faces))[order].tolist()))
        polygon = draw.polygon
        if self.wireframe:
            for corners, fill in zip(triangles, fills):
                polygon(corners, fill=fill, outline=EDGE_COLOR)
        else:  # the outline in the fill color closes the seams between triangles
            for corners, fill in zip(triangles, fills):
                polygon(corners, fill=fill, outline=fill)

    def _draw_order(self, distortion: Distortion | None) -> np.ndarray:
        """Triangle indices in drawing order: inverted ones last, so that they stay visible."""
        if distortion is None or not distortion.inverted.any():
            return np.arange(len(self.faces))
        return np.argsort(distortion.inverted, kind="stable")

    def _draw_legend(self, image: Image.Image, draw: ImageDraw.ImageDraw, top: int) -> None:
        ss = self.ss
        W = image.size[0]
        u = self._small.size if hasattr(self._small, "size") else 10 * ss
        bar_h = int(round(0.9 * u))
        y_bar = int(round(top + 1.7 * u))
        thin = max(1, ss // 2)
        if self.scale.color == "plain":
            x_inv = W // 2 - 2 * bar_h
        else:
            bar_w = int(min(W * 0.55, 420 * ss))
            x_bar = (W - bar_w) // 2 - 2 * bar_h
            image.paste(_gradient(self.scale, bar_w, bar_h), (x_bar, y_bar))
            draw.rectangle([x_bar, y_bar, x_bar + bar_w, y_bar + bar_h], outline=EDGE_COLOR, width=thin)
            draw.text((x_bar + bar_w / 2, y_bar - 0.3 * u), self.scale.title, font=self._small,
                      fill=TEXT_COLOR, anchor="md")
            for pos, text in self.scale.ticks():
                x = x_bar + pos * bar_w
                draw.line([x, y_bar + bar_h, x, y_bar + bar_h + 0.4 * u], fill=EDGE_COLOR, width=thin)
                draw.text((x, y_bar + bar_h + 0.5 * u), text, font=self._small, fill=TEXT_COLOR, anchor="ma")
            x_inv = x_bar + bar_w + 2 * bar_h
        draw.rectangle([x_inv, y_bar, x_inv + bar_h, y_bar + bar_h], fill=INVERTED_COLOR, outline=EDGE_COLOR,
                       width=thin)
        draw.text((x_inv + bar_h * 1.5, y_bar + bar_h / 2), "inverted", font=self._small, fill=TEXT_COLOR,
                  anchor="lm")


def contact_sheet(pictures: Sequence[Image.Image], columns: int, legend: Image.Image | None = None) -> Image.Image:
    """Pictures of equal size in a grid, row by row, with an optional strip under them.

    Parameters
    ----------
    pictures : sequence of PIL.Image.Image
        All of one size.
    columns : int
        Pictures per row.
    legend : PIL.Image.Image, optional
        Put under the grid (e.g. :meth:`FrameRenderer.legend_strip` of the
        grid's width).

    Returns
    -------
    PIL.Image.Image
        RGB; RGBA on a transparent background if the pictures are RGBA
        (textured).
    """
    w, h = pictures[0].size
    columns = max(1, min(int(columns), len(pictures)))
    rows = -(-len(pictures) // columns)
    extra = legend.size[1] if legend is not None else 0
    mode = pictures[0].mode
    sheet = Image.new(mode, (columns * w, rows * h + extra), (0, 0, 0, 0) if mode == "RGBA" else BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    for i, picture in enumerate(pictures):
        sheet.paste(picture, ((i % columns) * w, (i // columns) * h))
    for c in range(1, columns):
        draw.line([c * w, 0, c * w, rows * h], fill=SEPARATOR)
    for r in range(1, rows):
        draw.line([0, r * h, columns * w, r * h], fill=SEPARATOR)
    if legend is not None:
        sheet.paste(legend, (0, rows * h))
    return sheet

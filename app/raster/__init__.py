"""A vectorised triangle rasteriser in numpy: which triangle covers each pixel, and where in it.

One package serves the app's fill of large meshes (flat colors per
triangle, :class:`CanvasFill`) and textured pictures (:func:`render_texture`,
:func:`sample_bilinear`), with no GUI toolkit. Its parts: the scan
conversion (:mod:`.spans`) and the fill engine (:mod:`.engine`: which
triangle covers each sample), drawing the covered samples (:mod:`.draw`),
texture sampling (:mod:`.texture`), the app's canvas buffer
(:mod:`.canvas`) and the choice of who paints (:mod:`.engines`: numpy, or
the compiled kernels of :mod:`app.fastfill`).

Conventions
-----------
Screen coordinates are pixels, x right and y down. Pixel ``(i, j)`` (column
``i``, row ``j``) is the square ``[i, i + 1) x [j, j + 1)`` and is sampled
at its centre ``(i + 0.5, j + 0.5)``: a triangle covers the pixels whose
centres lie inside it, so there is no half-pixel offset. A centre exactly
on an edge belongs to the triangle on the edge's right (left edges are
inclusive, right edges exclusive) or below it (top edges inclusive, bottom
edges exclusive): the top-left rule of Direct3D and OpenGL. Triangles that
share an edge therefore cover every pixel centre along it exactly once,
with no gaps and no double cover, because both compute the edge's crossing
of a pixel row with the same floating-point operations.

With ``samples = s`` each pixel has ``s x s`` samples at the centres of its
sub-pixels (a supersampling grid ``s`` times finer); averaging them gives
anti-aliased edges (:meth:`Raster.resolve`).

Texture coordinates ``(u, v)`` follow OBJ's ``vt``: ``u`` runs left to
right and ``v`` bottom to top over the image, ``(0, 0)`` is the bottom-left
corner of the image and ``(1, 1)`` its top-right corner (not pixel
centres). Texel ``(c, r)`` of a ``W x H`` image has its centre at
``u = (c + 0.5) / W``, ``v = 1 - (r + 0.5) / H``.

How it works: the triangles are cut into rows of pixel centres (every
triangle's rows at once), each row into the span between its two edge
crossings, and the spans into pixels, all with numpy array operations:
the work is proportional to the rows and pixels covered, never a Python
loop over triangles. Where triangles overlap (a folded pose), the later
one in the drawing order wins.
"""

from __future__ import annotations

from .canvas import CanvasFill
from .draw import fill_faces, premultiplied
from .engine import Boundary, Fringe, Raster, rasterize
from .engines import ENGINES, fill_engine, warm_fill
from .texture import TexturePainter, render_texture, sample_bilinear

__all__ = ["Raster", "Fringe", "Boundary", "rasterize", "fill_faces", "sample_bilinear", "premultiplied",
           "TexturePainter", "render_texture", "CanvasFill", "ENGINES", "fill_engine", "warm_fill"]

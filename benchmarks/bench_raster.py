"""Rasteriser benchmark: textured frames and the app's fill, against per-triangle Pillow polygons.

Cases, each beside its baseline in the same run (interleaved rounds, medians):

- **textured frame**: ``FrameRenderer(texture=...)`` drawing one 800x800 frame of a bent
  5k-triangle grid with a 1024x1024 RGBA image (bilinear, anti-aliased, transparent),
  against the colouring path of the same renderer (Pillow ``ImageDraw.polygon`` per
  triangle, supersampled 2x); target: at most 50 ms (issue 14).
- **app textured fill**: the Python work of one frame of the app's texture fill of that mesh
  on an 800x800 canvas (``app.raster.CanvasFill.paint_texture``: rasterise, sample the
  texture, into the float buffer Dear PyGui shows; the app draws its outline or wireframe
  as lines over it), against drawing
  the same triangles flat with Pillow polygons into an 800x800 image and converting it to
  that buffer; target: at most 16 ms (issue 14), with the texel under each pixel (the
  app's default); bilinear filtering is measured beside it.
- **app textured fill vs image quads**: the same fill against the other way to show a texture
  in Dear PyGui, one degenerate ``draw_image_quad`` per triangle (fourth corner on the third;
  texture coordinates fixed), moved each frame with ``configure_item`` (headless context: the
  Python-side cost only, as in ``bench_app_frame.py``); also on a small mesh, the bundled
  textured gingerbread man (``assets/man_textured.obj``, fitted to 800x800).
- **app flat fill**: ``CanvasFill.paint_faces`` (the large-mesh fill of issue 11) on the
  5k grid and on ``assets/large.obj`` (49k triangles, the app's default canvas of
  758x705), against the same Pillow baseline.
- **numba vs numpy**: the textured frame colored by the compiled bilinear lookup and the
  app's textured and flat fills painted by the compiled loop (``app/fastfill.py``, the
  default where numba is installed; the cases above use it) against the numpy passes of
  ``app/raster.py`` (``engine="numpy"``).

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_raster.py            # 15 rounds
    .venv/bin/python benchmarks/bench_raster.py --quick    # CI: 3 rounds, fails only on errors
    .venv/bin/python benchmarks/bench_raster.py --json     # one JSON object per case
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from bench_app_frame import bend_grid  # beside this script, on sys.path as the script's folder
from common import machine, machine_line, median

from shapeinterp import LinearInterpolator, read_mesh  # noqa: E402
from shapeinterp.app.gui.canvas_math import CanvasTransform  # noqa: E402
from shapeinterp.app.loading import default_files  # noqa: E402
from shapeinterp.app.raster import CanvasFill  # noqa: E402
from shapeinterp.app.render import FrameRenderer, Panel, Texture, bounds_of  # noqa: E402

__all__ = ["main", "cases"]

#: Targets in ms (issue 14); the other cases have none.
TARGETS = {"textured frame": 50.0, "app textured fill": 16.0}


def drawing(size=1024):
    """A synthetic RGBA drawing: color waves inside a disc, transparent outside."""
    x, y = np.meshgrid(np.arange(size) + 0.5, np.arange(size) + 0.5)
    rgb = np.stack([128 + 100 * np.sin(x / 40), 128 + 100 * np.cos(y / 30), 128 + 90 * np.sin((x + y) / 55)], -1)
    alpha = np.where(np.hypot(x - size / 2, y - size / 2) < 0.48 * size, 255, 0)
    return np.dstack([rgb, alpha]).round().astype(np.uint8)


def fitted(V, width, height, box):
    """Canvas pixels of V with the box fitted as the app does."""
    transform = CanvasTransform()
    transform.fit(box[:2], box[2:], width, height)
    return transform.world_to_screen(V)


def polygons_into_buffer(S, F, colors, width, height):
    """The baseline fill: Pillow polygons per triangle, then the app's float RGBA buffer."""
    image = Image.new("RGBA", (width, height), (0, 0, 0, 0))
    draw = ImageDraw.Draw(image)
    for corners, color in zip(S[F].reshape(-1, 6).tolist(), colors):
        draw.polygon(corners, fill=color)
    return np.asarray(image, dtype=np.float32).reshape(-1) * np.float32(1 / 255)


def quad_canvas():
    """A headless Dear PyGui context with an 800x800 drawlist and a texture, for :func:`image_quads`."""
    import dearpygui.dearpygui as dpg

    dpg.create_context()
    with dpg.texture_registry():
        texture = dpg.add_raw_texture(64, 64, np.zeros(64 * 64 * 4, np.float32), format=dpg.mvFormat_Float_rgba)
    with dpg.window():
        drawlist = dpg.add_drawlist(800, 800)
    return drawlist, texture


def image_quads(S, F, uv, canvas):
    """The Dear PyGui alternative: one degenerate draw_image_quad per triangle, moved each frame."""
    import dearpygui.dearpygui as dpg
    from dearpygui import _dearpygui as internal

    drawlist, texture = canvas
    corners, coords = S[F].tolist(), uv[F].tolist()
    items = [dpg.draw_image_quad(texture, p[0], p[1], p[2], p[2], uv1=u[0], uv2=u[1], uv3=u[2], uv4=u[2],
                                 parent=drawlist) for p, u in zip(corners, coords)]
    configure = internal.configure_item
    shift = [0.0]

    def move():
        shift[0] = 0.5 - shift[0]  # a new pose every frame, as while playing
        for item, p in zip(items, (S[F] + shift[0]).tolist()):
            configure(item, p1=p[0], p2=p[1], p3=p[2], p4=p[2])

    return move


def cases():
    """(name, triangles, ours, baseline) of each case; ours and baseline are zero-argument callables."""
    mesh, Q = bend_grid(71, 37)
    F, P = mesh.faces, mesh.vertices
    X = LinearInterpolator(P, Q, F).at(0.5)
    uv = (P - P.min(axis=0)) / np.ptp(P, axis=0)
    texture = Texture(drawing(), uv)
    box = bounds_of([P, Q, X])
    size = (800, 800)
    textured = FrameRenderer(F, box, size, texture=texture, legend=False)
    coloured = FrameRenderer(F, box, size, legend=False)
    yield "textured frame", len(F), lambda: textured.render([Panel(X)]), lambda: coloured.render([Panel(X)])
    if textured._painter.engine == "numba":
        numpy_textured = FrameRenderer(F, box, size, texture=texture, legend=False, engine="numpy")
        yield ("textured frame, numba vs numpy", len(F), lambda: textured.render([Panel(X)]),
               lambda: numpy_textured.render([Panel(X)]))

    S = fitted(X, *size, box)
    fill = CanvasFill(*size)  # as the app's: no outline nor anti-aliased edge (it draws lines over the edge)
    fill.set_texture(texture.image)
    rng = np.random.default_rng(0)
    flat = rng.integers(0, 256, (len(F), 4)).astype(np.uint8)
    flat[:, 3] = 255
    flat_list = list(map(tuple, flat.tolist()))
    yield ("app textured fill", len(F), lambda: fill.paint_texture(S, F, uv),
           lambda: polygons_into_buffer(S, F, flat_list, *size))
    quads = quad_canvas()
    yield ("app textured fill vs image quads", len(F), lambda: fill.paint_texture(S, F, uv),
           image_quads(S, F, uv, quads))
    man = read_mesh(Path(default_files()[0]).parent / "man_textured.obj")  # a small mesh: 1,567 triangles
    SM = fitted(man.vertices, *size, bounds_of([man.vertices]))
    man_fill = CanvasFill(*size)
    man_fill.set_texture(texture.image)
    yield ("... on the textured man", man.n_faces, lambda: man_fill.paint_texture(SM, man.faces, man.uv),
           image_quads(SM, man.faces, man.uv, quads))
    yield ("app textured fill, bilinear", len(F), lambda: fill.paint_texture(S, F, uv, "bilinear"),
           lambda: polygons_into_buffer(S, F, flat_list, *size))
    floats = flat.astype(np.float32) / 255
    yield ("app flat fill", len(F), lambda: fill.paint_faces(S, F, floats),
           lambda: polygons_into_buffer(S, F, flat_list, *size))
    if fill.engine == "numba":
        numpy_fill = CanvasFill(*size, engine="numpy")
        numpy_fill.set_texture(texture.image)
        yield ("app textured fill, numba vs numpy", len(F), lambda: fill.paint_texture(S, F, uv),
               lambda: numpy_fill.paint_texture(S, F, uv))
        yield ("app flat fill, numba vs numpy", len(F), lambda: fill.paint_faces(S, F, floats),
               lambda: numpy_fill.paint_faces(S, F, floats))

    assets = Path(default_files()[0]).parent
    large = read_mesh(assets / "large.obj")
    canvas = (758, 705)  # the app's canvas in its default 1280x820 window
    SL = fitted(large.vertices, *canvas, bounds_of([large.vertices]))
    large_fill = CanvasFill(*canvas)
    large_flat = rng.integers(0, 256, (large.n_faces, 4)).astype(np.uint8)
    large_flat[:, 3] = 255
    large_list = list(map(tuple, large_flat.tolist()))
    large_floats = large_flat.astype(np.float32) / 255
    yield ("app flat fill (large.obj)", large.n_faces, lambda: large_fill.paint_faces(SL, large.faces, large_floats),
           lambda: polygons_into_buffer(SL, large.faces, large_list, *canvas))


def measure(ours, baseline, rounds):
    """Medians (ms) of alternating runs, after one warm-up run of each."""
    ours(), baseline()
    times = {"ours": [], "baseline": []}
    for _ in range(rounds):
        for name, f in (("ours", ours), ("baseline", baseline)):
            start = time.perf_counter()
            f()
            times[name].append((time.perf_counter() - start) * 1000.0)
    return {k: median(v) for k, v in times.items()}, {k: min(v) for k, v in times.items()}


def main(argv=None):
    """Print the table (or JSON lines); returns 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 rounds (CI: checks that it runs, not the targets)")
    parser.add_argument("--rounds", type=int, default=None, help="rounds per case (default 15, 3 with --quick)")
    parser.add_argument("--json", action="store_true", help="one JSON object per case")
    args = parser.parse_args(argv)
    rounds = args.rounds or (3 if args.quick else 15)
    if not args.json:
        print(machine_line(machine()))
        print(f"{'case':34s} {'triangles':>9s} {'ours ms':>9s} {'baseline ms':>12s} {'ratio':>6s}  target")
    for name, triangles, ours, baseline in cases():
        med, best = measure(ours, baseline, rounds)
        target = TARGETS.get(name)
        row = {"case": name, "triangles": triangles, "ours_ms": med["ours"], "baseline_ms": med["baseline"],
               "ours_min_ms": best["ours"], "baseline_min_ms": best["baseline"], "target_ms": target,
               "rounds": rounds, "met": None if target is None else med["ours"] <= target}
        if args.json:
            print(json.dumps(row))
            continue
        verdict = "" if target is None else f"<= {target:g} ms: {'met' if row['met'] else 'MISSED'}"
        print(f"{name:34s} {triangles:9d} {med['ours']:9.1f} {med['baseline']:12.1f} "
              f"{med['baseline'] / med['ours']:5.1f}x  {verdict}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

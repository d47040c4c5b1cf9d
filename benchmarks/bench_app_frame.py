"""Headless benchmark of the app's per-frame Python work (solve + draw updates).

Builds the real window contents (:class:`shapeinterp.app.gui.view.App`) in a Dear PyGui
context without showing a viewport, then plays the timeline: each frame
sets t, solves, measures distortion and updates the existing draw items
and plots, exactly the code path of the running app. Rendering by the GPU
is not included (it happens in ``render_dearpygui_frame``).

Usage::

    .venv/bin/python benchmarks/bench_app_frame.py                 # gingerbread man, ~5k grid, large.obj
    .venv/bin/python benchmarks/bench_app_frame.py --frames 200 --json
    .venv/bin/python benchmarks/bench_app_frame.py --rounds 3     # the median of three interleaved rounds
    .venv/bin/python benchmarks/bench_app_frame.py --calibrate     # fit the canvas's cost model

Each case is measured in the views of :data:`VIEWS`: plain colours,
distortion colours, distortion with linear and ARAP side by side and the
onion skin's ghosts (two frames before and after t), and the texture; on
an 800 x 800 canvas (``--canvas``). A last case drags a handle of a 10k
triangle bar in Pose mode: each frame is the warm-started solve and the
redraw (:func:`measure_drag`).

``--calibrate`` draws every case and view (but the texture) both ways the canvas can
(``app/gui/canvas.py``: an item per triangle, or rasterised) at three
zooms, fits the model of :func:`canvas.raster_saves` to the differences,
and prints the fitted constants beside the canvas's and how often each
picks the faster way.
"""

from __future__ import annotations

import argparse
import gc
import json
import time

import numpy as np

from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.loading import loaded_from_arrays
from shapeinterp.app.posing import drag_budget
from shapeinterp.app.raster import ENGINES, fill_engine
from shapeinterp.app.state import AppState
from shapeinterp.core import Mesh

__all__ = ["bend_grid", "measure_frames", "main"]


def bend_grid(nx, ny, turn=np.pi / 2):
    """A rectangle meshed as an nx x ny grid, and the same strip bent into an arc.

    Parameters
    ----------
    nx, ny : int
        Vertices along the length and the width (2 (nx-1)(ny-1) triangles).
    turn : float
        Angle the bent strip turns through. A quarter turn by default: the
        71 x 37 grid is wider than the radius of a half turn, which folded
        it over itself (1,890 of its 5,040 triangles inverted at the end).

    Returns
    -------
    mesh : core.Mesh
    Q : (n, 2) float64 array
    """
    length, width = 4.0, 4.0 * (ny - 1) / (nx - 1)
    x, y = np.meshgrid(np.linspace(0, length, nx), np.linspace(0, width, ny))
    V = np.column_stack([x.ravel(), y.ravel()])
    idx = np.arange(nx * ny).reshape(ny, nx)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    radius = length / turn
    angle = V[:, 0] / radius
    Q = np.column_stack([(radius - V[:, 1]) * np.sin(angle), radius - (radius - V[:, 1]) * np.cos(angle)])
    return Mesh.from_arrays(V, F, path="<grid>"), Q


#: The views measured: name -> (color, side by side, ghosts per side with the onion skin).
VIEWS = {
    "plain": ("plain", False, 0),
    "distortion": ("distortion", False, 0),
    "both+ghosts": ("distortion", True, 2),
    "texture": ("texture", False, 0),
}
#: (The texture view is measured on the meshes that have one: the grid gets a striped picture.)


def _app(state, canvas, engine="auto"):
    from shapeinterp.app.gui.view import App  # Dear PyGui is imported only when measuring

    app = App(state, hooks=None, headless=True)
    app.canvas.engine = fill_engine(engine)
    app.canvas.resize(*canvas)
    state.fit()
    return app


def measure_frames(state, frames=120, color="distortion", side_by_side=False, ghosts=0, canvas=(800, 800),
                   drawing="auto", zoom=1.0, engine="auto"):
    """Milliseconds of :meth:`App.update` per frame while t sweeps [0, 1].

    Parameters
    ----------
    state : app.state.AppState
    frames : int
    color : {"plain", "distortion"}
    side_by_side : bool
        Linear and ARAP side by side (twice the triangles to update).
    ghosts : int
        Onion skin on, with this many neighbouring-frame ghosts on each side.
    canvas : (int, int)
        Canvas size in pixels.
    drawing : {"auto", "items", "raster"}
        The canvas's way of drawing (``MeshCanvas.drawing``).
    zoom : float
        Zoom in by this factor after fitting the mesh.
    engine : {"auto", "numba", "numpy"}
        Who rasterises the fill (``app.raster.fill_engine``).

    Returns
    -------
    dict
        ``{"mean_ms", "median_ms", "max_ms", "frames", "triangles", "outline_only", "rastered", "pixels"}``.
    """
    app = _app(state, canvas, engine)
    app.canvas.drawing = drawing
    try:
        if color == "texture":  # the image alone, without the wireframe
            if state.texture() is None:
                return None
            state.display.set_wireframe(False)
        state.display.set_color(color)
        state.display.set_side_by_side(side_by_side)
        state.display.set_onion(ghosts > 0)
        state.display.set_ghosts(ghosts)
        state.summaries(wait=60.0)
        app.update()  # builds the items (not timed)
        if zoom != 1.0:
            app.canvas.transform.zoom_at((canvas[0] / 2, canvas[1] / 2), zoom)
            app.canvas.apply_transform()
            state.playback.set_t(0.5)
            app.update()
        pixels = app.canvas.covered_pixels(2 if side_by_side else 1)
        times = []
        for t in np.linspace(0.0, 1.0, int(frames)):
            state.playback.set_t(float(t))
            start = time.perf_counter()
            app.update()
            times.append((time.perf_counter() - start) * 1000.0)
        outline, rastered = app.canvas.outline_only, app.canvas.rastered
    finally:
        app.close()
    ms = np.array(times[1:])
    return {"triangles": state.n_faces, "frames": len(ms), "mean_ms": float(ms.mean()),
            "median_ms": float(np.median(ms)), "max_ms": float(ms.max()), "outline_only": bool(outline), "rastered": bool(rastered),
            "color": color, "side_by_side": bool(side_by_side), "ghosts": int(ghosts), "pixels": pixels,
            "drawing": drawing, "zoom": zoom, "engine": app.canvas.engine}


def measure_drag(frames=60, triangles=10_000, canvas=(800, 800), engine="auto"):
    """Milliseconds per frame of a Pose-mode drag: the warm-started solve and the redraw.

    A bar of about ``triangles`` triangles (``meshes.bent_bar``) with its
    left end and its right end held as region handles; the right end is
    dragged through a quarter-circle bend, one step per frame (the
    editor's drag budget of iterations), as :meth:`App._poll_pose` does.

    Returns
    -------
    dict
    """
    from meshes import bent_bar  # beside this script

    P, Q, F = bent_bar(triangles)
    state = AppState(loaded_from_arrays(Mesh.from_arrays(P, F, path="<bar>"), Q), "bar", "bent")
    app = _app(state, canvas, engine)
    try:
        state.enter_pose_mode()
        editor = state.posing
        editor.drag_iterations = drag_budget(len(F), app.canvas.engine)  # the budget of this engine's redraw
        left, right = np.flatnonzero(P[:, 0] < 1e-9), np.flatnonzero(P[:, 0] > P[:, 0].max() - 1e-9)
        editor.add_region(left)
        k = editor.add_region(right)
        state.pose_changed()
        app.update()
        phi = np.radians(np.linspace(90.0 / frames, 90.0, frames))
        radius = P[:, 0].max() / phi
        start = P[right].mean(axis=0)
        path = np.stack([radius * np.sin(phi), start[1] + radius * (1 - np.cos(phi))], axis=1)
        editor.begin_drag(k)
        times, solves = [], []
        for target in path:
            begin = time.perf_counter()
            editor.drag_to(target)
            solved = time.perf_counter()
            state.pose_changed()
            app.update()
            times.append((time.perf_counter() - begin) * 1000.0)
            solves.append((solved - begin) * 1000.0)
        editor.end_drag(settle=False)
        rastered = app.canvas.rastered
    finally:
        app.close()
    ms = np.array(times)
    return {"triangles": len(F), "frames": len(ms), "mean_ms": float(ms.mean()), "median_ms": float(np.median(ms)),
            "max_ms": float(ms.max()), "solve_median_ms": float(np.median(solves)),
            "iterations": editor.drag_iterations, "rastered": bool(rastered), "outline_only": False,
            "engine": app.canvas.engine}


def _grid_picture(size=(512, 256)):
    """A striped RGBA picture for the grid's texture, written once to a temporary file; its path."""
    import tempfile
    from PIL import Image
    y, x = np.mgrid[0:size[1], 0:size[0]]
    rgba = np.stack([(x * 255 // size[0]), (y * 255 // size[1]), ((x // 32 + y // 32) % 2) * 255,
                     np.full_like(x, 255)], axis=-1).astype(np.uint8)
    path = tempfile.NamedTemporaryFile(suffix=".png", delete=False).name
    Image.fromarray(rgba, "RGBA").save(path)
    return path


def _cases():
    mesh_path, pose_path = default_files()
    yield "gingerbread man (assets/man.obj)", lambda: AppState(load_input(mesh_path, pose_path), mesh_path,
                                                               pose_path)
    mesh, Q = bend_grid(71, 37)
    image = _grid_picture()
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    textured = Mesh.from_arrays(mesh.vertices, mesh.faces, "<grid>", uv=(mesh.vertices - lo) / (hi - lo), image=image)
    yield f"bent grid ({mesh.n_faces} triangles)", lambda: AppState(loaded_from_arrays(textured, Q), "grid", "bent")
    large = mesh_path.parent / "large.obj", mesh_path.parent / "large_pose.txt"
    yield "large.obj", lambda: AppState(load_input(*large), *large)


def calibrate(frames, canvas, skip_large=True, zooms=(0.5, 1.0, 2.0), engine="auto"):
    """Fit :func:`canvas.raster_saves` to both ways of drawing every case, view and zoom; print the result."""
    from shapeinterp.app.gui import canvas as canvas_module

    rows = []
    for name, make in _cases():
        if skip_large and name == "large.obj":
            continue
        for view, (color, both, ghosts) in VIEWS.items():
            if color == "texture":  # without the wireframe both ways paint the same texture
                continue
            for zoom in zooms:
                items, raster = (measure_frames(make(), frames, color, both, ghosts, canvas, drawing, zoom, engine)
                                 for drawing in ("items", "raster"))
                if items is None or items["outline_only"]:
                    continue
                drawn = items["triangles"] * (2 if both else 1)
                saved = (items["median_ms"] - raster["median_ms"]) * 1000.0
                rows.append((drawn, items["pixels"], saved))
                print(f"{name:40s} {view:12s} zoom {zoom:3.1f}: items {items['median_ms']:6.2f} ms, rastered "
                      f"{raster['median_ms']:6.2f} ms ({drawn} triangles, {items['pixels']:,.0f} pixels)")
    R = np.array(rows)
    A = np.column_stack([R[:, 0], -np.ones(len(R)), -R[:, 1]])
    fit, *_ = np.linalg.lstsq(A, R[:, 2], rcond=None)
    current = np.array(canvas_module.COST_US[fill_engine(engine)])
    margin = canvas_module.RASTER_MARGIN_US
    for label, coef in (("fitted", fit), ("canvas", current)):
        picked = A @ coef > margin  # rasterised
        lost = np.where(picked, -R[:, 2], R[:, 2]).clip(min=0) / 1000.0  # ms lost against the faster way
        print(f"{label}: COST_US[{fill_engine(engine)!r}] = ({coef[0]:.3g}, {coef[1]:.4g}, {coef[2]:.3g}) "
              f"(rasterised above a saving of {margin:g} us); picks the faster way in {(lost == 0).sum()} of "
              f"{len(R)} cases, losing at most {lost.max():.2f} ms")
    return fit


def _print(result, name, view, as_json):
    if as_json:
        print(json.dumps(dict(case=name, view=view, **result)))
        return
    mode = " (outline only)" if result["outline_only"] else " (rastered)" if result["rastered"] else ""
    spread = "" if len(result.get("round_medians", ())) < 2 else \
        f"  (rounds {min(result['round_medians']):.2f}-{max(result['round_medians']):.2f})"
    print(f"{name:40s} {view:12s} mean {result['mean_ms']:6.2f} ms  median "
          f"{result['median_ms']:6.2f} ms  max {result['max_ms']:6.2f} ms{mode}{spread}")


def _rounds(runs):
    """One result of several rounds of a case: the median round's, with every round's median."""
    runs = sorted(runs, key=lambda r: r["median_ms"])
    return dict(runs[len(runs) // 2], round_medians=[r["median_ms"] for r in runs])


def _named(name, result, engines):
    """A case's name, with the fill's engine when several are compared."""
    return name if len(engines) < 2 else f"{name} [{result['engine']}]"


def main(argv=None):
    """Print per-frame times of each benchmark case; returns 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--rounds", type=int, default=1,
                        help="measure every case this many times, interleaved; report the median round")
    parser.add_argument("--json", action="store_true", help="print one JSON object per case")
    parser.add_argument("--skip-large", action="store_true", help="leave out assets/large.obj")
    parser.add_argument("--canvas", type=int, nargs=2, default=(800, 800), metavar=("W", "H"),
                        help="canvas size in pixels (default 800 800)")
    parser.add_argument("--calibrate", action="store_true", help="fit the canvas's cost model of drawing")
    parser.add_argument("--engine", nargs="+", choices=ENGINES, default=["auto"],
                        help="who rasterises the fill; several: each case with each, interleaved (e.g. numba numpy)")
    args = parser.parse_args(argv)
    if args.calibrate:
        calibrate(min(args.frames, 40), tuple(args.canvas), args.skip_large, engine=args.engine[0])
        return 0
    results = {}
    for _ in range(max(args.rounds, 1)):  # rounds outside: each sees the machine as the others do
        for name, make in _cases():
            if args.skip_large and name == "large.obj":
                continue
            for view, (color, both, ghosts) in VIEWS.items():
                for engine in args.engine:
                    measured = measure_frames(make(), args.frames, color, both, ghosts, tuple(args.canvas),
                                              engine=engine)
                    gc.unfreeze()  # App froze the garbage collector's view; let this case's objects go
                    gc.collect()
                    if measured is not None:  # None: a view the mesh has not (no texture)
                        results.setdefault((_named(name, measured, args.engine), view), []).append(measured)
        for engine in args.engine:
            drag = measure_drag(min(args.frames, 60), canvas=tuple(args.canvas), engine=engine)
            gc.unfreeze()
            gc.collect()
            name = f"pose drag, bar ({drag['triangles']} triangles)"
            results.setdefault((_named(name, drag, args.engine), f"{drag['iterations']} it/frame"), []).append(drag)
    for (name, view), runs in results.items():
        result = _rounds(runs)
        _print(result, name, view, args.json)
        if "solve_median_ms" in result and not args.json:
            print(f"{'':40s} {'':12s} of which the solve: median {result['solve_median_ms']:.2f} ms")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

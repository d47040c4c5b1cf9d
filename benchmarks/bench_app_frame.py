"""Headless benchmark of the app's per-frame Python work (solve + draw updates).

Builds the real window contents (:class:`shapeinterp.app.gui.view.App`) in a Dear PyGui
context without showing a viewport, then plays the timeline: each frame
sets t, solves, measures distortion and updates the existing draw items
and plots, exactly the code path of the running app. Rendering by the GPU
is not included (it happens in ``render_dearpygui_frame``).

Usage::

    .venv/bin/python benchmarks/bench_app_frame.py                 # gingerbread man, ~5k grid, large.obj
    .venv/bin/python benchmarks/bench_app_frame.py --frames 200 --json

Each case is measured in three views (:data:`VIEWS`): plain colours,
distortion colours, and distortion with linear and ARAP side by side and
the onion skin's ghosts (two frames before and after t).
"""

from __future__ import annotations

import argparse
import gc
import json
import time

import numpy as np

from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.loading import loaded_from_arrays
from shapeinterp.app.state import AppState
from shapeinterp.core import Mesh

__all__ = ["bend_grid", "measure_frames", "main"]


def bend_grid(nx, ny, turn=np.pi):
    """A rectangle meshed as an nx x ny grid, and the same strip bent into an arc.

    Parameters
    ----------
    nx, ny : int
        Vertices along the length and the width (2 (nx-1)(ny-1) triangles).
    turn : float
        Angle the bent strip turns through.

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


def measure_frames(state, frames=120, color="distortion", side_by_side=False, ghosts=0):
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

    Returns
    -------
    dict
        ``{"mean_ms", "median_ms", "max_ms", "frames", "triangles", "outline_only"}``.
    """
    from shapeinterp.app.gui.view import App  # Dear PyGui is imported only when measuring

    app = App(state, hooks=None, headless=True)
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
        times = []
        for t in np.linspace(0.0, 1.0, int(frames)):
            state.playback.set_t(float(t))
            start = time.perf_counter()
            app.update()
            times.append((time.perf_counter() - start) * 1000.0)
        outline = app.canvas.outline_only
    finally:
        app.close()
    ms = np.array(times[1:])
    return {"triangles": state.n_faces, "frames": len(ms), "mean_ms": float(ms.mean()),
            "median_ms": float(np.median(ms)), "max_ms": float(ms.max()), "outline_only": bool(outline),
            "color": color, "side_by_side": bool(side_by_side), "ghosts": int(ghosts)}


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


def main(argv=None):
    """Print per-frame times of each benchmark case; returns 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--json", action="store_true", help="print one JSON object per case")
    parser.add_argument("--skip-large", action="store_true", help="leave out assets/large.obj")
    args = parser.parse_args(argv)
    for name, make in _cases():
        if args.skip_large and name == "large.obj":
            continue
        for view, (color, both, ghosts) in VIEWS.items():
            measured = measure_frames(make(), args.frames, color, both, ghosts)
            if measured is None:  # a view the mesh has not (no texture)
                continue
            result = dict(case=name, view=view, **measured)
            gc.unfreeze()  # App froze the garbage collector's view; let this case's objects go
            gc.collect()
            if args.json:
                print(json.dumps(result))
            else:
                mode = " (outline only)" if result["outline_only"] else ""
                print(f"{name:40s} {view:12s} mean {result['mean_ms']:6.2f} ms  median "
                      f"{result['median_ms']:6.2f} ms  max {result['max_ms']:6.2f} ms{mode}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

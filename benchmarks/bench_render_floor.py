"""What a frame costs Dear PyGui here before the app draws anything: the floor under the window's latency.

Usage::

    .venv/bin/python benchmarks/bench_render_floor.py            # 200 frames each
    .venv/bin/python benchmarks/bench_render_floor.py --quick    # 30 frames each

In a private Xvfb (``scripts/appdriver.py``), a child process opens a
Dear PyGui viewport of the app's default size and times
``render_dearpygui_frame`` alone: an empty window, then a window showing
only an 800x800 raw texture (the app's rasterised canvas) whose pixels
change every frame, as during a drag; each with the viewport's vsync on
(Dear PyGui's default, the app's) and off. An event waits for the frame being
drawn, then for the frame that reads it; a texture's new pixels show a
frame later still (``docs/performance.md``). So a drag's latency cannot
go below about two of these frames, whatever the app's own work.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from bench_idle import load_appdriver  # beside this script (its folder is on sys.path)

ROOT = Path(__file__).resolve().parents[1]

#: The child: opens a viewport, times its frames, prints one JSON line.
CHILD = r"""
import json, sys, time
import numpy as np
import dearpygui.dearpygui as dpg
frames, size, width, height = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
vsync = sys.argv[5] == "1"
dpg.create_context()
pixels = np.zeros(size * size * 4, np.float32)
with dpg.texture_registry():
    texture = dpg.add_raw_texture(size, size, pixels, format=dpg.mvFormat_Float_rgba)
with dpg.window(tag="empty"):
    pass
with dpg.window(tag="canvas", show=False):
    with dpg.drawlist(size, size):
        dpg.draw_image(texture, (0, 0), (size, size))
dpg.create_viewport(width=width, height=height, vsync=vsync)
dpg.setup_dearpygui()
dpg.show_viewport()
out = {}
for name in ("empty", "canvas"):
    dpg.configure_item("empty", show=name == "empty")
    dpg.configure_item("canvas", show=name == "canvas")
    dpg.set_primary_window(name, True)
    for _ in range(10):
        dpg.render_dearpygui_frame()
    times = []
    for i in range(frames):
        pixels[(i * 9973) % 4000::97] = (i % 7) / 7.0  # new pixels every frame, as a drag repaints
        start = time.perf_counter()
        dpg.render_dearpygui_frame()
        times.append(time.perf_counter() - start)
    out[name] = float(np.median(times))
dpg.destroy_context()
print(json.dumps(out))
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=200, help="frames timed per window (default 200)")
    parser.add_argument("--quick", action="store_true", help="30 frames each")
    args = parser.parse_args(argv)
    from shapeinterp.app.gui.view import DEFAULT_SIZE

    frames = 30 if args.quick else max(int(args.frames), 1)
    driver = load_appdriver()
    load = os.getloadavg()[0]
    rows = []
    with driver.VirtualDisplay() as display:
        for vsync in (True, False):
            run = subprocess.run([sys.executable, "-c", CHILD, str(frames), "800", *map(str, DEFAULT_SIZE),
                                  str(int(vsync))],
                                 env=display.env(), cwd=ROOT, capture_output=True, text=True, timeout=300)
            if run.returncode != 0:
                raise SystemExit(f"the child window failed (exit {run.returncode}): {run.stderr.strip()[-2000:]}")
            ms = {k: 1000.0 * v for k, v in json.loads(run.stdout.strip().splitlines()[-1]).items()}
            rows += [(vsync, "empty", ms["empty"]), (vsync, "an 800x800 texture changed every frame", ms["canvas"])]
    print(f"load average (1 min) {load:.1f} on {os.cpu_count()} cores; viewport {DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}, "
          f"{frames} frames each")
    print("| vsync | window | render_dearpygui_frame (ms, median) | two such frames (ms) |")
    print("| --- | --- | ---: | ---: |")
    for vsync, name, value in rows:
        print(f"| {'on' if vsync else 'off'} | {name} | {value:.1f} | {2 * value:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

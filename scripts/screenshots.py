"""Write the README's screenshot of the real app, run under a private Xvfb.

Writes ``app.png`` (in ``docs/`` unless ``--out`` says otherwise): the
whole window, ARAP at t (0.5 by default) colored by a distortion measure,
with onion skin and the most distorted triangle hovered. (The README's
``linear_vs_arap.png`` comes from the command line: ``shapeinterp render
... --t 0.5 --side-by-side``.)

Usage::

    .venv/bin/python scripts/screenshots.py [--t 0.5] [--measure deviation] [--out docs]

Needs Xvfb and xdotool (Debian packages ``xvfb`` and ``xdotool``).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

from appdriver import ROOT, RunningApp, VirtualDisplay, missing_tools  # this script's neighbour

from shapeinterp.app.loading import default_files, load_input
from shapeinterp.core import ARAPInterpolator


def capture(app, workdir, name, *commands):
    """Run hook commands, then screenshot the window; returns (h, w, 3) uint8."""
    if commands:
        app.command(*commands)
    return app.screenshot(Path(workdir) / f"{name}.png")


def main(argv=None):
    """Write the screenshot; returns an exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t", type=float, default=0.5)
    parser.add_argument("--measure", default="deviation")
    parser.add_argument("--out", type=Path, default=ROOT / "docs")
    args = parser.parse_args(argv)
    if missing_tools():
        print(f"screenshots.py: {missing_tools()}", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    loaded = load_input(*default_files())
    with tempfile.TemporaryDirectory() as workdir, VirtualDisplay() as display, \
            RunningApp(display, workdir=workdir) as app:
        app.wait_state(lambda s: s["summaries"], 30, "distortion summaries")
        app.command("color distortion", f"measure {args.measure}", "mode arap", f"t {args.t}", "onion 1")
        P, Q, F = loaded.mesh.vertices, loaded.pose.positions, loaded.mesh.faces
        arap = ARAPInterpolator(P, Q, F)
        X = arap.at(args.t)
        worst = int(np.argmax(arap.distortion(X, args.t).measure(args.measure)))
        x, y = app.world_to_window(X[F[worst]].mean(axis=0))
        app.move(x, y)
        Image.fromarray(capture(app, workdir, "app")).save(args.out / "app.png")
        app.key("q")
        code = app.wait_exit(5)
    print(f"wrote {args.out / 'app.png'}")
    return 0 if code == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

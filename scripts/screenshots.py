"""Write the README's screenshots of the real app, run under a private Xvfb.

Files written (in ``docs/`` unless ``--out`` says otherwise):

``linear_vs_arap.png``
    The gingerbread man at the same t (0.5 by default), linear on the
    left and ARAP on the right, colored by the same distortion scale
    (deviation from the ideal per-triangle transform), with the scale.
``app.png``
    The whole window: ARAP at that t with onion skin and a hovered
    triangle.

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
from PIL import Image, ImageDraw, ImageFont

from appdriver import ROOT, RunningApp, VirtualDisplay, missing_tools  # this script's neighbour

from shapeinterp.app.loading import default_files, load_input
from shapeinterp.core import ARAPInterpolator, LinearInterpolator


def crop(image, left, top, width, height):
    """The (height, width) part of an (h, w, 3) array starting at (left, top)."""
    return image[top:top + height, left:left + width]


def titled(panel, title):
    """A panel with a title line drawn above it, as a PIL image."""
    pad = max(panel.shape[0] // 25, 18)
    out = Image.new("RGB", (panel.shape[1], panel.shape[0] + pad), (255, 255, 255))
    out.paste(Image.fromarray(panel), (0, pad))
    font = ImageFont.load_default(size=int(pad * 0.7))
    ImageDraw.Draw(out).text((8, pad // 8), title, fill=(20, 20, 20), font=font)
    return out


def side_by_side(images, gap):
    """Images next to each other on white, top aligned."""
    width = sum(im.width for im in images) + gap * (len(images) - 1)
    height = max(im.height for im in images)
    out = Image.new("RGB", (width, height), (255, 255, 255))
    x = 0
    for im in images:
        out.paste(im, (x, 0))
        x += im.width + gap
    return out


def capture(app, workdir, name, *commands):
    """Run hook commands, then screenshot the window; returns (h, w, 3) uint8."""
    if commands:
        app.command(*commands)
    return app.screenshot(Path(workdir) / f"{name}.png")


def mesh_box(app, X, margin=20):
    """Window-pixel box (left, top, width, height) around world points X."""
    corners = np.array([app.world_to_window(p) for p in (X.min(axis=0), X.max(axis=0))])
    lo = np.floor(corners.min(axis=0)).astype(int) - margin
    hi = np.ceil(corners.max(axis=0)).astype(int) + margin
    return int(lo[0]), int(lo[1]), int(hi[0] - lo[0]), int(hi[1] - lo[1])


def main(argv=None):
    """Write the screenshots; returns an exit code."""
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
        common = ("color distortion", f"measure {args.measure}", "onion 0")
        linear = capture(app, workdir, "linear", *common, "mode linear", f"t {args.t}")
        arap = capture(app, workdir, "arap", "mode arap", f"t {args.t}")
        state = app.state()
        P, Q, F = loaded.mesh.vertices, loaded.pose.positions, loaded.mesh.faces
        frames = [LinearInterpolator(P, Q).at(args.t), ARAPInterpolator(P, Q, F).at(args.t)]
        box = mesh_box(app, np.concatenate(frames))
        (cx, cy), (cw, ch) = state["canvas_min"], state["canvas_size"]
        scale = crop(arap, cx + cw, cy, state["viewport"][0] // 14, ch)
        panels = [titled(crop(linear, *box), f"linear, t = {args.t:g}"),
                  titled(crop(arap, *box), f"ARAP, t = {args.t:g}"),
                  titled(scale, args.measure)]
        side_by_side(panels, gap=12).save(args.out / "linear_vs_arap.png")
        app.command("onion 1")
        arap_interp = ARAPInterpolator(P, Q, F)
        worst = int(np.argmax(arap_interp.distortion(frames[1], args.t).measure(args.measure)))
        x, y = app.world_to_window(frames[1][F[worst]].mean(axis=0))
        app.move(x, y)
        Image.fromarray(capture(app, workdir, "app")).save(args.out / "app.png")
        app.key("q")
        code = app.wait_exit(5)
    print(f"wrote {args.out / 'linear_vs_arap.png'} and {args.out / 'app.png'}")
    return 0 if code == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

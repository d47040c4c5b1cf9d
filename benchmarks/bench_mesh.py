"""Meshing a drawing: ``shapeinterp mesh``'s work (outline, then quality triangulation) on a synthetic picture.

The picture is drawn here with Pillow at each size: a disc with two holes, a
five-pointed star, a thick S-shaped stroke and a rounded box, opaque on a
transparent background (about 40% of the pixels are drawing). It is saved
as a PNG to a temporary folder and meshed by ``core.drawing.DrawingMesher``
(PNG decoding and outline, then ``mesh(triangles=N)``) with the default
options (simplify automatic: 0.5 px, doubled while the outline alone needs
more triangles than asked; min angle 28 degrees). The baselines, in the
same run, mesh the outline simplified to a fixed 0.5 px and the traced
outline without simplification (``simplify=0``): what the simplification
costs and what it saves in boundary edges (and so in triangles).
Each is run ``--rounds`` times, alternating, medians reported.

The target of issue 14 (a 1000 x 1000 image at 5,000 triangles in at most
2 s) is judged on the full run. The table goes into docs/performance.md between
``<!-- bench:mesh:start -->`` and ``<!-- bench:mesh:end -->``.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_mesh.py                      # 1000 px at 5k, 2000 px at 20k
    .venv/bin/python benchmarks/bench_mesh.py --quick --no-docs  # CI: 300 px at 1k, one round
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from common import command_line, machine, machine_line, median, publish


#: (image side in pixels, triangles) of the full run and of --quick.
FULL = ((1000, 5000), (2000, 20000))
QUICK = ((300, 1000),)
#: The issue's target: this side at this many triangles within this many seconds.
TARGET = (1000, 5000, 2.0)


def draw_picture(side):
    """The benchmark's drawing, ``side`` x ``side`` pixels, RGBA."""
    image = Image.new("RGBA", (side, side), (0, 0, 0, 0))
    draw = ImageDraw.Draw(image)
    s = side / 1000.0

    def box(x0, y0, x1, y1):
        return tuple(round(v * s) for v in (x0, y0, x1, y1))

    draw.ellipse(box(60, 60, 520, 520), fill=(210, 140, 60, 255))
    draw.ellipse(box(160, 200, 260, 300), fill=(0, 0, 0, 0))
    draw.ellipse(box(320, 200, 420, 300), fill=(0, 0, 0, 0))
    t = np.arange(10) * np.pi / 5 + np.pi / 2
    r = np.where(np.arange(10) % 2 == 0, 220, 90) * s
    draw.polygon(list(zip(760 * s + r * np.cos(t), 280 * s - r * np.sin(t))), fill=(240, 200, 20, 255))
    u = np.linspace(0, 1, 400)
    draw.line(list(zip((80 + 420 * u) * s, (760 + 120 * np.sin(2 * np.pi * u)) * s)), fill=(40, 40, 40, 255),
              width=max(2, round(40 * s)), joint="curve")
    draw.rounded_rectangle(box(600, 600, 940, 940), radius=round(60 * s), fill=(60, 120, 220, 255))
    return image


def mesh_once(path, triangles, simplify):
    """Times and counts of one meshing."""
    from shapeinterp.core.drawing import DrawingMesher

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        mesher = DrawingMesher(path, simplify=simplify)
        t1 = time.perf_counter()
        mesh = mesher.mesh(triangles=triangles)
        t2 = time.perf_counter()
    edges = np.sort(mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return {"outline_s": t1 - t0, "triangulate_s": t2 - t1, "total_s": t2 - t0,
            "boundary": int(np.count_nonzero(counts == 1)), "triangles": mesh.n_faces,
            "vertices": mesh.n_vertices}


#: simplify of each method: None is the default (automatic)
KINDS = {"ours": None, "fixed": 0.5, "unsimplified": 0.0}
LABELS = {"ours": "**ours** (default: simplify auto)", "fixed": "simplify 0.5 px (the finest automatic one)",
          "unsimplified": "traced outline, not simplified"}


def bench_size(side, triangles, rounds, tmp):
    path = tmp / f"drawing_{side}.png"
    draw_picture(side).save(path)
    mesh_once(path, 100, None)  # imports and first calls are not timed
    runs = {kind: [] for kind in KINDS}
    for r in range(rounds):
        for kind, simplify in KINDS.items():
            print(f"  {side} px round {r + 1}: {kind}", file=sys.stderr, flush=True)
            runs[kind].append(mesh_once(path, triangles, simplify))
    out = {"side": side, "target_triangles": triangles, "bytes": path.stat().st_size}
    for kind, results in runs.items():
        out[kind] = {key: median([res[key] for res in results]) for key in results[0]}
    return out


def markdown(results, info, command, rounds, quick):
    lines = [
        f"Command: `{command}`",
        "",
        machine_line(info),
        "",
        "| image | triangles asked | method | boundary edges | triangles | outline (s) | triangulation (s) "
        "| total (s) |",
        "|---:|---:|---|---:|---:|---:|---:|---:|",
    ]
    for res in results:
        for kind, label in LABELS.items():
            r = res[kind]
            head = f"{res['side']} x {res['side']} | {res['target_triangles']:,}" if kind == "ours" else " | "
            lines.append(f"| {head} | {label} | {r['boundary']:,} | {r['triangles']:,} | {r['outline_s']:.3g} "
                         f"| {r['triangulate_s']:.3g} | {r['total_s']:.3g} |")
    side, count, limit = TARGET
    target = [r for r in results if r["side"] == side and r["target_triangles"] == count]
    if quick or not target:
        verdict = "Target: judged on the full run only (this is a --quick run)."
    else:
        total = target[0]["ours"]["total_s"]
        verdict = (f"Target: a {side} x {side} image at {count:,} triangles in at most {limit:g} s: "
                   f"{total:.3g} s ({'met' if total <= limit else 'NOT met'}).")
    lines += [
        "",
        verdict,
        "",
        "The picture (`draw_picture` in `benchmarks/bench_mesh.py`: a disc with two holes, a star, a thick S "
        "stroke, a rounded box) is drawn with Pillow and saved as a PNG; *outline* is "
        "`DrawingMesher(path)` (decoding, alpha threshold, marching squares, simplification at 0.5 px), "
        "*triangulation* is `.mesh(triangles=N)` (Triangle, min angle 28 degrees, the area bound chosen to "
        "meet N within 10%; for ours also the coarser outlines tried). "
        f"Medians of {rounds} alternating runs in one process; the machine is shared, so compare the rows of "
        "one run.",
    ]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a small image for CI (a second or two)")
    parser.add_argument("--no-docs", "--no-readme", dest="no_docs", action="store_true",
                        help="print the table, leave docs/performance.md alone (--no-readme: the old name)")
    parser.add_argument("--rounds", type=int, default=None, help="runs per method (default 5; 1 with --quick)")
    parser.add_argument("--json", default=None, help="also write the results as JSON here "
                        "(default benchmarks/results/mesh.json unless --no-docs)")
    args = parser.parse_args(argv)
    sizes = QUICK if args.quick else FULL
    rounds = args.rounds or (1 if args.quick else 5)
    command = command_line(__file__)
    info = machine()
    tmp = Path(tempfile.mkdtemp(prefix="bench_mesh_"))
    try:
        results = [bench_size(side, count, rounds, tmp) for side, count in sizes]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    text = markdown(results, info, command, rounds, args.quick)
    print(text)
    publish("mesh", text, command, info, results, args.json, args.no_docs)
    return 0


if __name__ == "__main__":
    sys.exit(main())

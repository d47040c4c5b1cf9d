"""Export benchmark: frames computed in blocks ahead of the writer, against one frame at a time.

The mesh is a disc of about 129k triangles (``disc`` below: Shewchuk's
Triangle, like ``meshes.bent_bar``; nothing random) and its end pose the
same disc swirled, each point turned by 180 degrees times its distance from
the centre, so the rotations run from 0 at the centre to 180 degrees at the
rim. ARAP, anchor vertex 0, ``solver="auto"`` (cholespy at this size).

Two tables:

- **solve per frame by block size**: one multi-column solve of k frames'
  right-hand sides, per frame, against k = 1 (the factor is read once for k
  frames), at a few mesh sizes: what ``core.arap_system.FRAME_BLOCK`` was
  chosen from;
- **exports**: each format of ``--formats`` (default ``png,mp4``; any format
  ``app.export.FORMATS`` knows, e.g. ``gltf`` where it exists) written by
  ``export_animation`` one frame at a time (``blocked=False``, the
  baseline) and in blocks (the default), in the same run, alternating;
  frames per second of each; the frames alone (computed as that export
  computes them, both passes of a picture format: the view's bounds and
  colour scale, then the pictures) one at a time and in blocks; and the
  share of the baseline's time spent writing (drawing and encoding):
  ``1 - frames alone / export``.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_export.py                     # 129k triangles, 240 frames: minutes
    .venv/bin/python benchmarks/bench_export.py --formats png,mp4,gltf
    .venv/bin/python benchmarks/bench_export.py --quick --no-docs     # CI: 10k triangles, 16 frames
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import shutil
import sys
import tempfile
import time
from contextlib import closing
from pathlib import Path

import numpy as np

from common import command_line, machine, machine_line, median, publish
from meshes import parse_sizes

#: The disc's triangles, the frames exported and the picture size of a full run.
TRIANGLES, FRAMES, SIZE = 129_000, 240, (400, 400)
#: Segments of the disc's outline (Triangle refines them) and the swirl at the rim.
SEGMENTS, SWIRL_DEG = 512, 180.0
#: Triangle's "q" meshes have about this many triangles per (area / max_area) (as in meshes.py).
_FILL = 1.55
#: Block sizes of the solve table, and its mesh sizes.
BLOCKS = (1, 2, 4, 8, 16, 32)
SOLVE_SIZES = "10k,40k,129k"


def disc(triangles):
    """A unit disc meshed with about ``triangles`` triangles, and its swirled end pose.

    Returns
    -------
    P, Q : (n, 2) float64 arrays
    F : (m, 3) int64 array
        Counter-clockwise.
    """
    import triangle

    angle = np.linspace(0.0, 2 * np.pi, SEGMENTS, endpoint=False)
    outline = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    segments = np.stack([np.arange(SEGMENTS), (np.arange(SEGMENTS) + 1) % SEGMENTS], axis=1)
    max_area = _FILL * np.pi / max(int(triangles), 2)
    mesh = triangle.triangulate({"vertices": outline, "segments": segments}, f"pqa{max_area:.12f}")
    P = np.ascontiguousarray(mesh["vertices"], dtype=np.float64)
    F = np.ascontiguousarray(mesh["triangles"], dtype=np.int64)
    e1, e2 = P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]
    flip = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] < 0
    F[flip] = F[flip][:, [0, 2, 1]]
    turn = np.radians(SWIRL_DEG) * np.hypot(P[:, 0], P[:, 1])
    c, s = np.cos(turn), np.sin(turn)
    Q = np.stack([c * P[:, 0] - s * P[:, 1], s * P[:, 0] + c * P[:, 1]], axis=1)
    return P, Q, F


# --- the solve by block size -------------------------------------------------------------

def bench_blocks(m, repeats):
    """Seconds per frame of one k-column solve, for each k of BLOCKS (the best of ``repeats``: the machine is
    shared), with the factorization ``solver="auto"`` makes and, where that is SuperLU, with cholespy too."""
    P, Q, F = disc(m)
    rows = [_solve_row(P, Q, F, "auto", repeats)]
    if rows[0]["solver"] != "Cholespy":
        rows.append(_solve_row(P, Q, F, "cholespy", repeats))
    return rows


def _solve_row(P, Q, F, solver, repeats):
    from shapeinterp.core import ARAPInterpolator

    arap = ARAPInterpolator(P, Q, F, anchor=0, solver=solver)
    n = len(P)
    rhs = np.stack([arap._rhs(t) for t in np.linspace(0.05, 0.95, max(BLOCKS))], axis=1)
    per_frame = {}
    for k in BLOCKS:
        B = np.ascontiguousarray(rhs[:, :k]).view(np.float64).reshape(n, 2 * k)
        runs = []
        for _ in range(repeats):
            reps = max(1, max(BLOCKS) // k)
            t0 = time.perf_counter()
            for _ in range(reps):
                arap._factor.solve(B)
            runs.append((time.perf_counter() - t0) / reps / k)
        per_frame[k] = min(runs)
    return {"triangles": len(F), "vertices": n, "solver": type(arap._factor).__name__.strip("_"),
            "solve_s": per_frame}


# --- the exports -------------------------------------------------------------------------

def _target(tmp, fmt, name):
    from shapeinterp.app.export.job import FILE_SUFFIXES

    suffix = FILE_SUFFIXES.get(fmt)
    return tmp / (f"{name}{suffix}" if suffix else name)


def _frames_alone(job, blocked):
    """Seconds to compute the frames as the export of ``job`` computes them (both passes of a picture)."""
    from shapeinterp.app.export import IMAGE_FORMATS, frame_times, make_interpolator
    from shapeinterp.app.export.blocks import frame_stream

    interp = make_interpolator(job.mesh, job.Q, job.method, job.anchor)
    times = frame_times(job.frames)
    pictures = job.format in IMAGE_FORMATS
    t0 = time.perf_counter()
    for _ in range(2 if pictures else 1):
        with closing(frame_stream([interp], times, panels=pictures, blocked=blocked)) as stream:
            for _ in stream:
                pass
    return time.perf_counter() - t0


def bench_exports(args, tmp):
    from shapeinterp.app.export import ExportJob, export_animation
    from shapeinterp.core import Mesh

    P, Q, F = disc(args.triangles)
    mesh = Mesh.from_arrays(P, F)
    results = {}
    for fmt in args.formats:
        job = ExportJob(mesh=mesh, Q=Q, out=tmp, format=fmt, anchor=0, frames=args.frames, size=args.size,
                        fps=30.0, uniform=fmt == "gltf")  # glTF: one sample per frame, the same frames
        runs = {"one_s": [], "blocked_s": [], "frames_one_s": [], "frames_blocked_s": []}
        for r in range(args.rounds):
            order = (False, True) if r % 2 == 0 else (True, False)
            for blocked in order:
                print(f"  {fmt} round {r + 1}: {'blocked' if blocked else 'one at a time'}", file=sys.stderr,
                      flush=True)
                out = _target(tmp, fmt, f"{fmt}_{int(blocked)}")
                t0 = time.perf_counter()
                export_animation(dataclasses.replace(job, out=out), blocked=blocked)
                runs["blocked_s" if blocked else "one_s"].append(time.perf_counter() - t0)
                (shutil.rmtree if out.is_dir() else Path.unlink)(out)
                runs["frames_blocked_s" if blocked else "frames_one_s"].append(_frames_alone(job, blocked))
        row = {key: median(values) for key, values in runs.items()}
        row["writing_share"] = max(0.0, 1.0 - row["frames_one_s"] / row["one_s"])
        row["runs"] = runs
        results[fmt] = row
    return {"triangles": len(F), "vertices": len(P), "frames": args.frames, "size": list(args.size),
            "formats": results}


# --- the page ----------------------------------------------------------------------------

def markdown(blocks, exports, info, command, rounds, quick=False):
    from shapeinterp.core.arap_system import FRAME_BLOCK

    load = f" Load average when it started: {info['load']:.1f} (other processes slow absolute times)." \
        if info.get("load") is not None else ""
    lines = [f"Command: `{command}`", "", machine_line(info) + load, "",
             "Solve per frame of one multi-column solve of k frames (the disc of `benchmarks/bench_export.py`; "
             f"the best of {max(rounds, 5)} rounds), and against k = 1; `FRAME_BLOCK` = {FRAME_BLOCK} (used with "
             "cholespy; SuperLU solves one frame at a time):", "",
             "| triangles | solver | " + " | ".join(f"k = {k} (ms)" for k in BLOCKS) + " | best k |",
             "|---:|---|" + "---:|" * len(BLOCKS) + "---:|"]
    for res in blocks:
        solve = {int(k): v for k, v in res["solve_s"].items()}
        best = min(solve, key=solve.get)
        cells = [f"{1e3 * solve[k]:.3g} ({solve[k] / solve[1]:.2f}x)" for k in BLOCKS]
        lines.append(f"| {res['triangles']:,} | {res['solver']} | " + " | ".join(cells) + f" | {best} |")
    e = exports
    lines += ["", f"Exports of {e['frames']} frames of the {e['triangles']:,}-triangle disc ({e['vertices']:,} "
              f"vertices), pictures {e['size'][0]}x{e['size'][1]}, ARAP, anchor 0; frames per second (fps) of "
              "the whole export, one frame at a time (the baseline) and in blocks, in the same run:", "",
              "| format | export, one at a time (fps) | export, blocks (fps) | speed-up | frames alone, one at a time "
              "(fps) | frames alone, blocks (fps) | writing share of the baseline |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for fmt, row in e["formats"].items():
        n = e["frames"]
        lines.append(f"| {fmt} | {n / row['one_s']:.3g} | {n / row['blocked_s']:.3g} "
                     f"| {row['one_s'] / row['blocked_s']:.2f}x | {n / row['frames_one_s']:.3g} "
                     f"| {n / row['frames_blocked_s']:.3g} | {100 * row['writing_share']:.0f}% |")
    lines += ["", "*Frames alone*: the frames as that export computes them (a picture format makes each "
              "twice: once for the view's bounds and colour scale, once to draw it, with each frame's "
              "distortion), without drawing or writing; *writing share*: `1 - frames alone / export`, both one "
              "at a time: the drawing (Pillow polygons) and the encoding. Median of "
              f"{rounds} round{'s' * (rounds > 1)}, one at a time and in blocks alternating."]
    if quick:
        lines += ["", "This is a --quick run (a small disc, few frames): it checks that the script runs."]
    return "\n".join(lines)


def _size(text):
    w, h = (int(v) for v in text.lower().split("x"))
    return w, h


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--formats", default="png,mp4", help="comma-separated formats to export (default png,mp4)")
    parser.add_argument("--triangles", type=parse_sizes, default=None, help="the disc's triangles (default 129k)")
    parser.add_argument("--frames", type=int, default=None, help=f"frames exported (default {FRAMES})")
    parser.add_argument("--size", type=_size, default=None, metavar="WxH",
                        help=f"picture size (default {SIZE[0]}x{SIZE[1]})")
    parser.add_argument("--solve-sizes", default=SOLVE_SIZES, help=f"meshes of the solve table (default "
                        f"{SOLVE_SIZES})")
    parser.add_argument("--quick", action="store_true", help="a small disc and few frames, for CI (seconds)")
    parser.add_argument("--no-docs", "--no-readme", dest="no_docs", action="store_true",
                        help="print the tables, leave docs/performance.md alone")
    parser.add_argument("--rounds", type=int, default=None, help="rounds (default 3; 1 with --quick)")
    parser.add_argument("--json", default=None, help="also write the results as JSON here "
                        "(default benchmarks/results/export.json unless --no-docs)")
    args = parser.parse_args(argv)
    args.formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    from shapeinterp.app.export import FORMATS

    unknown = [f for f in args.formats if f not in FORMATS]
    if unknown:
        parser.error(f"--formats: unknown {', '.join(unknown)}; this version exports {', '.join(FORMATS)}")
    args.triangles = (args.triangles or [10_000 if args.quick else TRIANGLES])[0]
    args.frames = args.frames or (16 if args.quick else FRAMES)
    args.size = args.size or ((120, 120) if args.quick else SIZE)
    args.rounds = args.rounds or (1 if args.quick else 3)
    solve_sizes = parse_sizes("2k,10k") if args.quick else parse_sizes(args.solve_sizes)
    command = command_line(__file__)
    info = machine()
    info["load"] = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    tmp = Path(tempfile.mkdtemp(prefix="bench_export_"))
    try:
        print("solve by block size", file=sys.stderr, flush=True)
        blocks = [row for m in solve_sizes for row in bench_blocks(m, max(args.rounds, 5))]
        exports = bench_exports(args, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    text = markdown(blocks, exports, info, command, args.rounds, quick=args.quick)
    print(text)
    publish("export", text, command, info, {"blocks": blocks, "exports": exports}, args.json, args.no_docs)
    return 0


if __name__ == "__main__":
    sys.exit(main())

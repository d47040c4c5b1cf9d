"""Keyframe benchmark: a ``KeyframeInterpolator`` frame against a two-key ``ARAPInterpolator`` frame.

For each size a bent-bar mesh is generated (``meshes.bent_bar``) with five
key poses of the same bar, bent through 0, 120, 240, 180 and 60 degrees at
times 0, 1, 2, 3 and 4 (so the smooth mode's frames blend four keys). Every
method runs in a fresh worker process (so that its peak memory can be read
from the kernel): its setup is timed, then 12 frames, each solved, at times
that are never a key's. Methods:

- two-key: ``ARAPInterpolator(P, Q, F, anchor=0)``, Q the 240-degree bend,
  frames at t in (0, 1): the baseline of the target;
- piecewise / smooth: ``KeyframeInterpolator(P, F, keys, anchor=0,
  interpolation=...)`` with the five keys, frames in (0, 4);
- piecewise-3: the same with the first three keys only, for the memory and
  setup per key (the difference between five and three keys, halved).

Runs are repeated (``--rounds``) interleaved, two-key and the sequences back
to back in alternating order, and each ratio is the median of the rounds'
ratios. The frame targets are judged in one more worker per round that
builds all three and times their frames in turn (the load of the shared
machine changes from one process to the next). The table goes into docs/performance.md between ``<!-- bench:keyframes:start -->``
and ``<!-- bench:keyframes:end -->``.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_keyframes.py                      # 100k and 1M triangles
    .venv/bin/python benchmarks/bench_keyframes.py --sizes 100k
    .venv/bin/python benchmarks/bench_keyframes.py --quick --no-docs  # CI: small sizes, one round
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from common import PeakMemory, command_line, machine, machine_line, median, run_worker, publish
from meshes import bent_bar, parse_sizes, size_label

BENDS = (0.0, 120.0, 240.0, 180.0, 60.0)
KEY_TIMES = (0.0, 1.0, 2.0, 3.0, 4.0)
KINDS = ("two-key", "piecewise", "smooth", "piecewise-3")
SEQUENCE_TIMES = tuple(np.round(np.linspace(0.1, 3.9, 12), 6))  # never a key
TWO_KEY_TIMES = tuple(np.round(np.linspace(0.05, 0.95, 12), 6))
#: Target: a sequence frame costs at most this many two-key frames.
FRAME_TARGET = 1.25
#: A two-key sequence must match the two-pose class to this, relative to the mesh size.
TOLERANCE = 1e-10


# --- worker side -------------------------------------------------------------------

def _make(kind, P, poses, F):
    from shapeinterp.core import ARAPInterpolator
    from shapeinterp.core.keyframes import KeyframeInterpolator

    if kind == "two-key":
        return ARAPInterpolator(P, poses[2], F, anchor=0)
    keys = list(zip(KEY_TIMES, poses))
    if kind == "piecewise-3":
        return KeyframeInterpolator(P, F, keys[:3], anchor=0)
    if kind in ("piecewise", "smooth"):
        return KeyframeInterpolator(P, F, keys, anchor=0, interpolation=kind)
    if kind == "check":
        return KeyframeInterpolator(P, F, [(0.0, P), (1.0, poses[2])], anchor=0)
    raise ValueError(kind)


def worker_interleaved(mesh, repeats=5):
    """Frames of the two-key class and of both sequence modes, alternating in one process.

    Each frame of one is timed right after the same-numbered frame of the
    others, so a change of machine load hits all three alike; the ratios of
    their medians are the frame targets' figures.
    """
    from shapeinterp.core import ARAPInterpolator
    from shapeinterp.core.keyframes import KeyframeInterpolator

    data = np.load(mesh)
    P, F = data["P"], data["F"]
    poses = [data[f"Q{k}"] for k in range(len(BENDS))]
    keys = list(zip(KEY_TIMES, poses))
    makers = {"two-key": lambda: ARAPInterpolator(P, poses[2], F, anchor=0)}
    makers.update({mode: (lambda mode=mode: KeyframeInterpolator(P, F, keys, anchor=0, interpolation=mode))
                   for mode in ("piecewise", "smooth")})
    objects = {kind: make() for kind, make in makers.items()}
    times = {kind: [] for kind in objects}
    order = list(objects)
    for r in range(repeats):
        for i, (t2, ts) in enumerate(zip(TWO_KEY_TIMES, SEQUENCE_TIMES)):
            for kind in order[(i + r) % 3:] + order[:(i + r) % 3]:
                t = t2 if kind == "two-key" else ts
                t0 = time.perf_counter()
                objects[kind].at(t)
                times[kind].append(time.perf_counter() - t0)
    return {"kind": "interleaved", "frames_s": times}


def worker(kind, mesh):
    data = np.load(mesh)
    P, F = data["P"], data["F"]
    poses = [data[f"Q{k}"] for k in range(len(BENDS))]
    from shapeinterp import core  # noqa: F401  (imports outside the measured span)
    from shapeinterp.core import keyframes  # noqa: F401

    memory = PeakMemory()
    memory.start()
    t0 = time.perf_counter()
    obj = _make(kind, P, poses, F)
    setup = time.perf_counter() - t0
    times = []
    for t in TWO_KEY_TIMES if kind in ("two-key", "check") else SEQUENCE_TIMES:
        t0 = time.perf_counter()
        X = obj.at(t)
        times.append(time.perf_counter() - t0)
        del X
    peak = memory.peak()
    reply = {"kind": kind, "setup_s": setup, "frames_s": times, "peak_bytes": peak, "peak_exact": memory.reset}
    if kind == "check":  # the two-key sequence against the two-pose class, same process
        from shapeinterp.core import ARAPInterpolator

        arap = ARAPInterpolator(P, poses[2], F, anchor=0)
        size = float(np.ptp(P, axis=0).max())
        reply["max_diff"] = max(float(np.abs(obj.at(t) - arap.at(t)).max()) for t in TWO_KEY_TIMES) / size
    return reply


# --- driver side -------------------------------------------------------------------

def bench_size(m, args, tmp):
    P, _, F = bent_bar(m)
    poses = {f"Q{k}": bent_bar(m, bend)[1] if bend else P for k, bend in enumerate(BENDS)}
    mesh = tmp / f"mesh_{m}.npz"
    np.savez(mesh, P=P, F=F, **poses)
    script = Path(__file__).resolve()
    runs = {k: [] for k in KINDS}
    for r in range(args.rounds):
        order = list(KINDS) if r % 2 == 0 else list(reversed(KINDS))
        for kind in order:
            print(f"  {size_label(m)} round {r + 1}: {kind}", file=sys.stderr, flush=True)
            runs[kind].append(run_worker(script, ["--worker", kind, "--mesh", str(mesh)]))
        print(f"  {size_label(m)} round {r + 1}: interleaved", file=sys.stderr, flush=True)
        runs.setdefault("interleaved", []).append(run_worker(script, ["--worker", "interleaved", "--mesh", str(mesh)]))
    check = run_worker(script, ["--worker", "check", "--mesh", str(mesh)])
    interleaved = runs.pop("interleaved")
    rows = {kind: {"setup_s": median([r["setup_s"] for r in rs]),
                   "frame_s": median([median(r["frames_s"]) for r in rs]),
                   "peak_bytes": median([r["peak_bytes"] for r in rs]),
                   "peak_exact": all(r["peak_exact"] for r in rs), "rounds": len(rs), "runs": rs}
            for kind, rs in runs.items()}

    def ratio(kind, field, of=median):
        return median([of(s[field]) / of(b[field]) if field == "frames_s" else s[field] / b[field]
                       for s, b in zip(runs[kind], runs["two-key"])])

    ratios = {kind: {"frame": median([median(r["frames_s"][kind]) / median(r["frames_s"]["two-key"])
                                      for r in interleaved]),
                     "frame_apart": ratio(kind, "frames_s"), "setup": ratio(kind, "setup_s")}
              for kind in ("piecewise", "smooth")}
    per_key_bytes = (rows["piecewise"]["peak_bytes"] - rows["piecewise-3"]["peak_bytes"]) / 2
    per_key_setup = (rows["piecewise"]["setup_s"] - rows["piecewise-3"]["setup_s"]) / 2
    return {"triangles": len(F), "vertices": len(P), "size_label": size_label(m), "rows": rows,
            "ratios": ratios, "per_key_bytes": per_key_bytes, "per_key_setup_s": per_key_setup,
            "two_key_max_diff": check["max_diff"]}


def evaluate(results):
    """Targets as (text, met) pairs."""
    checks = []
    for res in results:
        for kind, r in res["ratios"].items():
            checks.append((f"{res['size_label']} {kind}: frame / two-key = {r['frame']:.2f}x, "
                           f"target <= {FRAME_TARGET}x", r["frame"] <= FRAME_TARGET))
    return checks


def markdown(results, info, command, rounds, quick=False):
    lines = [
        f"Command: `{command}`",
        "",
        machine_line(info),
        "",
        "Mesh: the benchmark bar (`benchmarks/meshes.py`); keys bent through "
        + ", ".join(f"{b:g}" for b in BENDS) + " degrees at t = " + ", ".join(f"{t:g}" for t in KEY_TIMES)
        + "; anchor vertex 0, uniform weights. Two-key: `ARAPInterpolator` from the rest pose to the "
        "240-degree bend.",
        "",
        "| triangles | method | setup (s) | frame (ms) | peak memory (MiB) | frame / two-key, one process "
        "| frame / two-key, own processes | setup / two-key |",
        "|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    names = {"two-key": "two-key `ARAPInterpolator`", "piecewise": "sequence, 5 keys, piecewise",
             "smooth": "sequence, 5 keys, smooth", "piecewise-3": "sequence, 3 keys, piecewise"}
    for res in results:
        for i, kind in enumerate(KINDS):
            row = res["rows"][kind]
            r = res["ratios"].get(kind)
            head = f"| {res['triangles']:,} " if i == 0 else "| "
            cells = [f"{r[key]:.2f}x" if r else "-" for key in ("frame", "frame_apart", "setup")]
            lines.append(head + f"| {names[kind]} | {row['setup_s']:.3g} | {1e3 * row['frame_s']:.3g} "
                         f"| {row['peak_bytes'] / 2**20:,.0f} | " + " | ".join(cells) + " |")
    lines += ["", "Per key (five keys minus three, halved), and the two-key sequence against the two-pose class:", "",
              "| triangles | memory per key (bytes per triangle) | setup per key (s) | two-key max difference |",
              "|---:|---:|---:|---:|"]
    for res in results:
        lines.append(f"| {res['triangles']:,} | {res['per_key_bytes'] / res['triangles']:.0f} "
                     f"| {res['per_key_setup_s']:.3g} | {res['two_key_max_diff']:.1e} |")
    if quick:
        lines += ["", "Targets: judged on the full run only (this is a --quick run: small sizes, one round)."]
    else:
        lines += ["", "Targets: " + "; ".join(f"{text} ({'met' if ok else 'NOT met'})"
                                              for text, ok in evaluate(results)) + "."]
    lines += ["", "*Frame / two-key, one process* (the target's figure): the three interpolators in one worker, "
              "their frames timed in turn (5 x 12 frames each), so that a change of the shared machine's load "
              "hits all three alike; *own processes*: the medians of the separate workers below, which also "
              "give setup and peak memory.",
              "", f"*Frame* is the median over 12 solved frames (sequences at t = 0.1 ... 3.9, never a key; two-key "
              f"at t = 0.05 ... 0.95), *setup* everything before the first frame, *peak memory* the growth of "
              f"the worker's peak resident set (as in `bench_arap.py`). Each ratio is the median over {rounds} "
              f"rounds of that round's ratio; the machine is shared, so compare ratios, not absolute times."]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="100k,1m", help="triangle counts, e.g. 100k,1m")
    parser.add_argument("--quick", action="store_true", help="small sizes for CI (a few seconds)")
    parser.add_argument("--no-docs", "--no-readme", dest="no_docs", action="store_true",
                        help="print the table, leave docs/performance.md alone (--no-readme: the old name)")
    parser.add_argument("--rounds", type=int, default=None, help="runs per method (default 5; 1 with --quick)")
    parser.add_argument("--json", default=None, help="also write the results as JSON here "
                        "(default benchmarks/results/keyframes.json unless --no-docs)")
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--mesh", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        reply = worker_interleaved(args.mesh) if args.worker == "interleaved" else worker(args.worker, args.mesh)
        print(json.dumps(reply))
        return 0
    sizes = parse_sizes("2k,10k") if args.quick else parse_sizes(args.sizes)
    args.rounds = args.rounds or (1 if args.quick else 5)
    command = command_line(__file__)
    info = machine()
    tmp = Path(tempfile.mkdtemp(prefix="bench_keyframes_"))
    try:
        results = [bench_size(m, args, tmp) for m in sizes]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    text = markdown(results, info, command, args.rounds, quick=args.quick)
    print(text)
    publish("keyframes", text, command, info, results, args.json, args.no_docs)
    bad = [res["size_label"] for res in results if res["two_key_max_diff"] > TOLERANCE]
    if bad:
        print(f"two-key sequences differ from ARAPInterpolator by more than {TOLERANCE:g}: {bad}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

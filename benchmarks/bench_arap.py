"""ARAP benchmark: ``core.ARAPInterpolator`` against two baselines, same run.

For each size a bent-bar mesh is generated (``meshes.bent_bar``), and every
method runs in a fresh worker process (so that its peak memory can be read
from the kernel): its setup is timed, then frames at 10 times in (0, 1) and
3 times outside [0, 1], each solved. The methods' frames are compared with ours. Runs are
repeated (``--rounds``) interleaved and the medians reported; ratios are
within the same run. The table goes into docs/performance.md between
``<!-- bench:arap:start -->`` and ``<!-- bench:arap:end -->``.

Methods (see ``baselines.py``):

- ours: ``core.ARAPInterpolator(P, Q, F)`` (cholespy), and with ``solver="splu"``;
- (b) straightforward scipy: sparse normal matrix, ``splu`` default options,
  right-hand side with ``np.bincount``;
- (a) the report's method as written: dense pseudo-inverse, one dense product
  per frame; only where it fits in memory.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_arap.py                      # 1k,10k,100k,1m
    .venv/bin/python benchmarks/bench_arap.py --sizes 1k,100k
    .venv/bin/python benchmarks/bench_arap.py --quick --no-docs  # CI: small sizes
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

from shapeinterp.core.interpolate import PARALLEL_MIN_TRIANGLES
from shapeinterp.core.solvers import AUTO_CHOLESPY_MIN

from common import (
    PeakMemory,
    command_line,
    machine,
    machine_line,
    median,
    run_worker,
    publish,
)
from meshes import TURN_DEG, bent_bar, parse_sizes, size_label

T_IN = tuple(np.round(np.linspace(0.05, 0.95, 10), 6))
T_OUT = (-0.25, 1.25, 1.5)
KINDS = ("ours", "ours-splu", "scipy", "dense")
LABELS = {
    "ours": "**ours**: `ARAPInterpolator` (default `solver=\"auto\"`)",
    "ours-splu": "ours, `solver=\"splu\"`",
    "scipy": "(b) scipy: `splu`, numpy RHS",
    "dense": "(a) report: dense `pinv`",
}
TOLERANCE = 1e-8  # frames must agree to this, relative to the mesh size


# --- worker side -------------------------------------------------------------------

def _make(kind, P, Q, F):
    from baselines import DensePinvARAP, ScipyARAP
    from shapeinterp.core import ARAPInterpolator

    if kind == "ours":
        return ARAPInterpolator(P, Q, F, anchor=0)
    if kind == "ours-splu":
        return ARAPInterpolator(P, Q, F, anchor=0, solver="splu")
    if kind == "scipy":
        return ScipyARAP(P, Q, F, anchor=0)
    if kind == "dense":
        return DensePinvARAP(P, Q, F, anchor=0)
    raise ValueError(kind)


def worker_method(kind, mesh, out):
    data = np.load(mesh)
    P, Q, F = data["P"], data["Q"], data["F"]
    import baselines  # noqa: F401  (imports outside the measured span)
    from shapeinterp import core  # noqa: F401

    memory = PeakMemory()
    memory.start()
    t0 = time.perf_counter()
    obj = _make(kind, P, Q, F)
    setup = time.perf_counter() - t0
    times = []
    for i, t in enumerate(T_IN + T_OUT):
        t0 = time.perf_counter()
        X = obj.at(t)
        times.append(time.perf_counter() - t0)
        if out:  # to disk at once: frames kept in memory would count as the method's
            np.save(f"{out}_{i}.npy", X)
        del X
    peak = memory.peak()
    return {"kind": kind, "setup_s": setup, "frames_s": times, "peak_bytes": peak,
            "peak_exact": memory.reset}


def worker_solvers(mesh):
    """Factor and two-column solve times of the same normal matrix, per solver."""
    from scipy.sparse.linalg import splu

    from baselines import normal_matrix
    from shapeinterp.core.solvers import factor

    data = np.load(mesh)
    P, F = data["P"], data["F"]
    n = len(P)
    L = normal_matrix(P, F)
    keep = np.arange(1, n)
    L = L[keep][:, keep].tocsr()
    b = np.random.default_rng(0).normal(size=(n - 1, 2))
    makers = {
        "cholespy": lambda: factor(L, "cholespy").solve,
        "splu": lambda: splu(L.tocsc()).solve,
        "splu-mmd": lambda: splu(L.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                 options=dict(SymmetricMode=True)).solve,
    }
    out = {}
    for name, make in makers.items():
        t0 = time.perf_counter()
        solve = make()
        setup = time.perf_counter() - t0
        times = []
        for _ in range(7):
            t0 = time.perf_counter()
            x = solve(b)
            times.append(time.perf_counter() - t0)
        residual = float(np.abs(L @ x - b).max() / np.abs(b).max())
        out[name] = {"factor_s": setup, "solve_s": median(times), "residual": residual}
    return {"kind": "solvers", "solvers": out}


# --- driver side -------------------------------------------------------------------

def dense_fits(n, max_vertices):
    """(runs, reason) for baseline (a) on n vertices."""
    from baselines import dense_bytes

    need = dense_bytes(n)
    avail = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                avail = int(line.split()[1]) * 1024
    except OSError:
        pass
    if avail is not None and need > 0.6 * avail:
        return False, f"n/a (would need {need / 1e9:.0f} GB)"
    if n > max_vertices:
        return False, f"not run (needs {need / 1e9:.1f} GB; over --dense-max-vertices)"
    return True, ""


def bench_size(m, args, tmp):
    P, Q, F = bent_bar(m)
    n = len(P)
    mesh = tmp / f"mesh_{m}.npz"
    np.savez(mesh, P=P, Q=Q, F=F)
    size = float(max(np.ptp(P, axis=0).max(), np.ptp(Q, axis=0).max()))
    dense_ok, dense_note = dense_fits(n, args.dense_max_vertices)
    kinds = [k for k in KINDS if k != "dense" or dense_ok]
    runs = {k: [] for k in kinds}
    script = Path(__file__).resolve()
    for r in range(args.rounds):
        # ours and (b) back to back, first one then the other, so that their
        # per-round ratio sees the same machine load
        order = ["ours", "scipy"] if r % 2 == 0 else ["scipy", "ours"]
        order += [k for k in kinds if k not in order and (k != "dense" or r == 0)]
        for kind in order:  # (a): one run, minutes of dense algebra at 10k triangles
            out = tmp / f"frames_{m}_{kind}" if r == 0 else None
            print(f"  {size_label(m)} round {r + 1}: {kind}", file=sys.stderr, flush=True)
            reply = run_worker(script, ["--worker", kind, "--mesh", str(mesh), "--out", str(out or "")])
            runs[kind].append(reply)
    print(f"  {size_label(m)}: solvers", file=sys.stderr, flush=True)
    solvers = run_worker(script, ["--worker", "solvers", "--mesh", str(mesh)])["solvers"]
    def frames(kind):
        return [np.load(tmp / f"frames_{m}_{kind}_{i}.npy") for i in range(len(T_IN + T_OUT))]

    ours = frames("ours")
    rows = {}
    for kind in kinds:
        diff = max(float(np.abs(X - Y).max()) for X, Y in zip(frames(kind), ours)) / size
        rs = runs[kind]
        rows[kind] = {
            "setup_s": median([r["setup_s"] for r in rs]),
            "frame_s": median([median(r["frames_s"]) for r in rs]),
            "peak_bytes": median([r["peak_bytes"] for r in rs]),
            "peak_exact": all(r["peak_exact"] for r in rs),
            "max_diff": diff,
            "rounds": len(rs),
            "runs": rs,
        }
    pairs = list(zip(runs["ours"], runs["scipy"]))
    ratios = {
        "frame": median([median(b["frames_s"]) / median(o["frames_s"]) for o, b in pairs]),
        "setup": median([b["setup_s"] / o["setup_s"] for o, b in pairs]),
    }
    return {"triangles": len(F), "vertices": n, "size_label": size_label(m), "rows": rows,
            "ratios_b": ratios, "dense_note": dense_note, "solvers": solvers}


def _ms(s):
    return f"{1e3 * s:.3g}" if s < 10 else f"{1e3 * s:,.0f}"


def _s(s):
    return f"{s:.3g}"


def _ratio(a, b):
    return f"{a / b:.1f}x" if b > 0 else "-"


def evaluate(results):
    """Targets as (text, met) pairs."""
    checks = []
    for res in results:
        rows, label, ratios = res["rows"], res["size_label"], res["ratios_b"]
        ours = rows["ours"]
        if res["triangles"] >= 90_000:
            r = ratios["frame"]
            checks.append((f"{label}: frame (b)/ours = {r:.1f}x, target >= 4x", r >= 4))
        r = ratios["setup"]
        checks.append((f"{label}: setup (b)/ours = {r:.2f}x, target >= 1x", r >= 1))
        if "dense" in rows:
            a = rows["dense"]
            ok = a["frame_s"] > ours["frame_s"] and a["setup_s"] > ours["setup_s"]
            checks.append((f"{label}: (a) beaten (frame {_ratio(a['frame_s'], ours['frame_s'])}, "
                           f"setup {_ratio(a['setup_s'], ours['setup_s'])})", ok))
    return checks


def targets_line(results, quick=False):
    """The line on the targets, under the table.

    Parameters
    ----------
    results : list of dict
        From ``bench_size``.
    quick : bool
        A ``--quick`` run: its small sizes and single round cannot judge
        the targets, so the line says they are judged on the full run only.

    Returns
    -------
    str
    """
    if quick:
        return "Targets: judged on the full run only (this is a --quick run: small sizes, one round)."
    return "Targets: " + "; ".join(f"{text} ({'met' if ok else 'NOT met'})" for text, ok in evaluate(results)) + "."


def markdown(results, info, command, rounds, quick=False):
    lines = [
        f"Command: `{command}`",
        "",
        machine_line(info),
        "",
        f"Mesh: a 4 x 1 bar meshed by Triangle and bent through {TURN_DEG:g} degrees "
        "(`benchmarks/meshes.py`), anchor vertex 0, uniform weights.",
        "",
        "| triangles | vertices | method | setup (s) | frame (ms) | peak memory (MiB) | max difference from ours |",
        "|---:|---:|---|---:|---:|---:|---:|",
    ]
    for res in results:
        first = True
        for kind in KINDS:
            head = f"| {res['triangles']:,} | {res['vertices']:,} " if first else "| | "
            first = False
            row = res["rows"].get(kind)
            if row is None:
                lines.append(head + f"| {LABELS[kind]} | {res['dense_note']} | | | |")
                continue
            diff = "-" if kind == "ours" else f"{row['max_diff']:.1e}"
            lines.append(
                head + f"| {LABELS[kind]} | {_s(row['setup_s'])} | {_ms(row['frame_s'])} "
                f"| {row['peak_bytes'] / 2**20:,.0f} | {diff} |"
            )
    lines += [
        "",
        "Ratios, same run (how many times longer the baseline takes):",
        "",
        "| triangles | frame (b) / ours | setup (b) / ours | frame (a) / ours | setup (a) / ours |",
        "|---:|---:|---:|---:|---:|",
    ]
    for res in results:
        rows = res["rows"]
        o, a, rb = rows["ours"], rows.get("dense"), res["ratios_b"]
        lines.append(
            f"| {res['triangles']:,} | {rb['frame']:.1f}x | {rb['setup']:.2f}x "
            f"| {_ratio(a['frame_s'], o['frame_s']) if a else 'n/a'} "
            f"| {_ratio(a['setup_s'], o['setup_s']) if a else 'n/a'} |"
        )
    lines += ["", targets_line(results, quick), ""]
    lines += [
        "Solvers on the same normal matrix ((n-1) x (n-1), vertex 0 held): factorization, "
        "then one solve of both right-hand-side columns:",
        "",
        "| triangles | cholespy factor (s) | cholespy solve (ms) | splu factor (s) | splu solve (ms) "
        "| splu MMD_AT_PLUS_A factor (s) | splu MMD_AT_PLUS_A solve (ms) |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for res in results:
        s = res["solvers"]
        lines.append(
            f"| {res['triangles']:,} | " + " | ".join(
                f"{_s(s[k]['factor_s'])} | {_ms(s[k]['solve_s'])}" for k in ("cholespy", "splu", "splu-mmd")) + " |"
        )
    lines += [
        "",
        f"How to read it. *Setup* is everything before the first frame. For ours that is the "
        f"components, the ideal maps with consistent angles, the sparse normal matrix and its "
        f"factorization (SuperLU in symmetric mode below {AUTO_CHOLESPY_MIN:,} unknowns, cholespy above). "
        f"*Frame* is the median over t = 0.05, 0.15, ..., 0.95 and -0.25, 1.25, 1.5; every method solves "
        f"each frame (ours: one complex right-hand side, one two-column back-substitution; from "
        f"{PARALLEL_MIN_TRIANGLES:,} triangles the right-hand side is shared with one helper thread, "
        f"`benchmarks/bench_threads.py`, while the baselines run in one thread). Both baselines take "
        f"their rotation angles from `core.IdealMaps`, so all methods interpolate the same rotations. "
        f"(a) uses a dense 2(n-1) x 2(n-1) normal matrix (x and y interleaved, vertex 0 held) and "
        f"`np.linalg.pinv(hermitian=True)`; it is run only where its estimated memory fits. "
        f"*Peak memory* is the growth of the peak resident set size (VmHWM in /proc/self/status, reset "
        f"through /proc/self/clear_refs) of a fresh worker process from just after it loaded the mesh and "
        f"imported numpy/scipy/core to the end of its last frame, so memory allocated inside C libraries "
        f"(CHOLMOD, SuperLU, LAPACK) counts. *Max difference* is the largest coordinate difference from "
        f"ours over all 13 frames, relative to the mesh size. Timings are medians of {rounds} runs per "
        f"method, each in a fresh process, interleaved ((a): one run). The machine is shared and its speed "
        f"drifts, so each ratio with (b) is the median over the {rounds} rounds of that round's ratio, ours "
        f"and (b) having run back to back in alternating order; compare ratios, not absolute times.",
    ]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="1k,10k,100k,1m", help="triangle counts, e.g. 1k,10k,100k,1m")
    parser.add_argument("--quick", action="store_true", help="small sizes for CI (about half a minute)")
    parser.add_argument("--no-docs", "--no-readme", dest="no_docs", action="store_true",
                        help="print the table, leave docs/performance.md alone (--no-readme: the old name)")
    parser.add_argument("--rounds", type=int, default=None, help="runs per method (default 5; 1 with --quick)")
    parser.add_argument("--dense-max-vertices", type=int, default=None,
                        help="largest mesh for baseline (a) (default 6000, 1200 with --quick)")
    parser.add_argument("--json", default=None, help="also write the results as JSON here "
                        "(default benchmarks/results/arap.json unless --no-docs)")
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--mesh", help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)

    if args.worker:
        reply = worker_solvers(args.mesh) if args.worker == "solvers" else worker_method(
            args.worker, args.mesh, args.out)
        print(json.dumps(reply))
        return 0

    sizes = parse_sizes("1k,10k") if args.quick else parse_sizes(args.sizes)
    args.rounds = args.rounds or (1 if args.quick else 5)
    if args.dense_max_vertices is None:
        args.dense_max_vertices = 1200 if args.quick else 6000
    command = command_line(__file__)
    info = machine()
    tmp = Path(tempfile.mkdtemp(prefix="bench_arap_"))
    try:
        results = [bench_size(m, args, tmp) for m in sizes]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    text = markdown(results, info, command, args.rounds, quick=args.quick)
    print(text)
    publish("arap", text, command, info, results, args.json, args.no_docs)
    bad = [(kind, res["size_label"], row["max_diff"]) for res in results
           for kind, row in res["rows"].items() if row["max_diff"] > TOLERANCE]
    if bad:
        print(f"frames differ from ours by more than {TOLERANCE:g} of the mesh size: {bad}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

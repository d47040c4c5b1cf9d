"""Posing benchmark: ``core.ARAPDeformer`` against libigl's ``arap_solve``, same run.

Three measurements, on bars meshed by ``meshes.bent_bar`` (Triangle, 4 x 1):

1. **Per iteration**, at about 13k and 130k triangles: both ends held
   (every vertex on x = 0 and x = 4 a handle), the right end placed on the
   bent pose, the same start (rest, handles at their targets), the same
   iteration count; ours with ``weights="area"`` (libigl's "elements"
   energy), so the poses must agree (the largest difference is reported).
2. **A drag** at 10k triangles: the left end held, the right end a region
   handle dragged in steps along the arc a quarter-circle bend would take,
   each step warm-started from the last one's pose with a fixed iteration
   budget. The budget is set by measurement: as many iterations as fit in
   ``SOLVE_SHARE_MS`` (what a 16 ms frame leaves beside the redraw, which
   ``bench_app_frame.py`` measures with the solve in a whole Pose-mode
   drag frame: about 7 ms at 10k triangles with the compiled fill, 11 ms
   with numpy's). Each step's energy is compared with 200 iterations from
   the same start (``E_budget / E_200``).
3. **Re-factoring** at 100k triangles when a handle is added or removed:
   ``with_handles`` (factoring anew) and ``with_handles(..., update=True)``
   (correcting the factorization it rests on) against a fresh
   ``ARAPDeformer`` and libigl's ``arap_precomputation`` for the same
   handles; and the updated deformer's iterations against those of the one
   factored anew (time, and how far apart the poses end).

Times are medians over ``--rounds`` interleaved rounds; ratios are within
the run. The table goes into docs/performance.md between ``<!-- bench:deform:start -->``
and ``<!-- bench:deform:end -->`` (unless ``--no-docs``).

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_deform.py
    .venv/bin/python benchmarks/bench_deform.py --quick --no-docs   # CI: smaller, one round
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings

import numpy as np

from common import command_line, machine, machine_line, median, publish  # beside this script (its folder is on sys.path)
from meshes import bent_bar, size_label

from shapeinterp.app.posing import drag_budget  # noqa: E402
from shapeinterp.core.deform import UPDATE_MAX_VERTICES, ARAPDeformer  # noqa: E402

FRAME_MS = 16.0
#: Share of a frame the drag's solve may take; the rest (about 7 ms at 10k triangles with the compiled fill,
#: bench_app_frame.py's pose drag, and a third more when the machine is busy) is the redraw's.
SOLVE_SHARE_MS = 6.0
REFERENCE_ITERATIONS = 200
TOLERANCE = 1e-6  # ours and libigl must agree to this, relative to the bar's length


def _ends(P):
    return np.flatnonzero(P[:, 0] < 1e-9), np.flatnonzero(P[:, 0] > 4.0 - 1e-9)


def _igl():
    try:
        import igl
    except ImportError:
        raise SystemExit("bench_deform needs libigl, the baseline: pip install -e '.[test]'") from None
    return igl


def _timed(fn):
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


# --- 1. per iteration ---------------------------------------------------------------------------------

def bench_iterations(triangles, iterations, rounds):
    igl = _igl()
    P, Q, F = bent_bar(triangles)
    left, right = _ends(P)
    handles = np.concatenate([left, right])
    T = np.concatenate([P[left], Q[right]])
    U0 = P.copy()
    U0[handles] = T
    setup_ours, ours = _timed(lambda: ARAPDeformer(P, F, list(handles), weights="area"))
    data = igl.ARAPData()
    data.energy = igl.ARAP_ENERGY_TYPE_ELEMENTS
    data.max_iter = iterations
    setup_igl, _ = _timed(lambda: igl.arap_precomputation(P, F, 2, handles.astype(np.int32), data))
    ours.solve(T, x0=U0, iterations=2, tol=0)  # warm-up
    t_ours, t_igl = [], []
    for _ in range(rounds):
        t, X = _timed(lambda: ours.solve(T, x0=U0, iterations=iterations, tol=0).X)
        t_ours.append(t / iterations)
        t, U = _timed(lambda: igl.arap_solve(T, data, U0))
        t_igl.append(t / iterations)
    return {"triangles": len(F), "vertices": len(P), "handles": len(handles), "iterations": iterations,
            "ours_ms": 1e3 * median(t_ours), "igl_ms": 1e3 * median(t_igl),
            "ratio": median(t_igl) / median(t_ours), "setup_ours_s": setup_ours, "setup_igl_s": setup_igl,
            "max_diff": float(np.abs(X - U).max()) / 4.0}


# --- 2. a drag ----------------------------------------------------------------------------------------

def drag_path(steps, degrees=90.0):
    """Where the right end's centre goes when the bar bends into an arc turning by up to ``degrees``."""
    phi = np.radians(np.linspace(degrees / steps, degrees, steps))
    radius = 4.0 / phi
    return np.stack([radius * np.sin(phi), 0.5 + radius * (1 - np.cos(phi))], axis=1)


def bench_drag(triangles, steps, rounds):
    P, _, F = bent_bar(triangles)
    left, right = _ends(P)
    deformer = ARAPDeformer(P, F, [*map(int, left), tuple(right)])
    fixed = deformer.anchors[:-1]
    path = drag_path(steps)
    # The budget, by measurement: the cost of one iteration and of a solve's fixed part, on this mesh.
    T = np.vstack([fixed, path[0]])
    X = deformer.solve(T, iterations=5, tol=0).X
    short, long = [], []
    for _ in range(max(rounds, 3)):
        short.append(_timed(lambda: deformer.solve(T, x0=X, iterations=10, tol=0))[0])
        long.append(_timed(lambda: deformer.solve(T, x0=X, iterations=30, tol=0))[0])
    per = (median(long) - median(short)) / 20
    fixed_cost = max(median(short) - 10 * per, 0.0)
    budget = max(1, int((SOLVE_SHARE_MS / 1e3 - fixed_cost) / per))
    out = {"triangles": len(F), "steps": steps, "per_iteration_ms": 1e3 * per, "fixed_ms": 1e3 * fixed_cost,
           "runs": []}
    budgets = sorted({budget, drag_budget(len(F))}, reverse=True)
    step_ms, ratios = {k: [] for k in budgets}, {k: [] for k in budgets}
    for r in range(rounds):  # rounds outside, budgets inside: both see the same machine
        for iterations in budgets:
            X = P.copy()
            for target in path:
                T = np.vstack([fixed, target])
                t, result = _timed(lambda: deformer.solve(T, x0=X, iterations=iterations, tol=0))
                step_ms[iterations].append(1e3 * t)
                if r == 0:
                    best = deformer.solve(T, x0=X, iterations=REFERENCE_ITERATIONS, tol=0).X
                    ratios[iterations].append(deformer.energy(result.X) / deformer.energy(best))
                X = result.X
    for iterations in budgets:
        out["runs"].append({"iterations": iterations, "measured": iterations == budget,
                            "app": iterations == drag_budget(len(F)), "step_median_ms": median(step_ms[iterations]),
                            "step_max_ms": max(step_ms[iterations]), "energy_ratio_last": ratios[iterations][-1],
                            "energy_ratio_max": max(ratios[iterations])})
    return out


# --- 3. re-factoring ----------------------------------------------------------------------------------

def bench_refactor(triangles, rounds, iterations=20):
    igl = _igl()
    P, Q, F = bent_bar(triangles)
    left, right = _ends(P)
    base = [*map(int, left), *map(int, right)]
    extra = int(np.argmin(np.abs(P - [2.0, 0.5]).sum(axis=1)))
    deformer = ARAPDeformer(P, F, base)
    times = {k: [] for k in ("add", "remove", "fresh", "igl", "add_update", "remove_update", "drop_update")}
    for _ in range(rounds):
        t, added = _timed(lambda: deformer.with_handles(base + [extra]))
        times["add"].append(t)
        times["remove"].append(_timed(lambda: added.with_handles(base))[0])
        t, updated = _timed(lambda: deformer.with_handles(base + [extra], update=True))
        times["add_update"].append(t)
        times["remove_update"].append(_timed(lambda: updated.with_handles(base, update=True))[0])
        times["drop_update"].append(_timed(lambda: deformer.with_handles(base[:-1], update=True))[0])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            times["fresh"].append(_timed(lambda: ARAPDeformer(P, F, base + [extra]))[0])
        data = igl.ARAPData()
        data.energy = igl.ARAP_ENERGY_TYPE_ELEMENTS
        b = np.array(base + [extra], np.int32)
        times["igl"].append(_timed(lambda: igl.arap_precomputation(P, F, 2, b, data))[0])
    out = {"triangles": len(F), "handles": len(base), "iterations": iterations}
    out.update({f"{k}_s": median(v) for k, v in times.items()})
    # Updated deformers against those factored anew: the cost of an iteration, and the poses. One pin added;
    # and as many vertices changed as an update may have (pins of the right end moved to the middle).
    half = UPDATE_MAX_VERTICES // 2
    middle = [int(np.argmin(np.abs(P - [x, 0.5]).sum(axis=1))) for x in np.linspace(1.0, 3.0, half)]
    most = [*map(int, left), *map(int, right[half:]), *middle]
    out["most_changed"] = len(set(most) ^ set(base))
    bent = dict(zip(right.tolist(), Q[right]))
    pairs = {"one": (added, updated), "most": (deformer.with_handles(most), deformer.with_handles(most, update=True))}
    for key, (factored, corrected) in pairs.items():
        # The left end at rest, the right end bent, the other pins lifted.
        T = np.array([bent.get(v, P[v] if P[v, 0] < 1e-9 else P[v] + [0.3, 0.6]) for v in factored.handles])
        X0 = factored.solve(T, iterations=2, tol=0).X
        per_factored, per_updated = [], []
        for _ in range(rounds):
            per_factored.append(_timed(lambda: factored.solve(T, x0=X0, iterations=iterations, tol=0))[0])
            per_updated.append(_timed(lambda: corrected.solve(T, x0=X0, iterations=iterations, tol=0))[0])
        poses = [d.solve(T, x0=X0, iterations=iterations, tol=0).X for d in (factored, corrected)]
        out[f"iteration_factored_{key}_ms"] = 1e3 * median(per_factored) / iterations
        out[f"iteration_updated_{key}_ms"] = 1e3 * median(per_updated) / iterations
        out[f"max_diff_{key}"] = float(np.abs(poses[0] - poses[1]).max()) / 4.0
    return out


# --- report -------------------------------------------------------------------------------------------

def targets(results, quick):
    out = []
    for row in results["iterations"]:
        need = 2.0 if row["triangles"] < 50_000 else 3.0
        out.append((f"per iteration at {size_label(round(row['triangles'], -3))} triangles at least {need:g}x "
                    f"faster than libigl: {row['ratio']:.1f}x", row["ratio"] >= need))
    d = results["drag"]
    for run in d["runs"]:
        who = "measured budget" if run["measured"] else "the app's budget (`app.posing.drag_budget`)"
        out.append((f"drag step at {size_label(round(d['triangles'], -3))} triangles, {who} of {run['iterations']} "
                    f"iterations, within {SOLVE_SHARE_MS:g} ms of {FRAME_MS:g}: median {run['step_median_ms']:.1f} ms",
                    run["step_median_ms"] <= SOLVE_SHARE_MS))
    r = results["refactor"]
    for how, keys in (("factored anew", ("add_s", "remove_s")),
                      ("updated (`update=True`)", ("add_update_s", "remove_update_s", "drop_update_s"))):
        worst = max(r[k] for k in keys)
        out.append((f"re-factor on adding/removing a handle at {size_label(round(r['triangles'], -3))} triangles "
                    f"within 0.5 s, {how}: {worst:.3f} s", worst <= 0.5))
    if quick:
        out = [(text + " (quick sizes)", ok) for text, ok in out]
    return out


def markdown(results, info, command):
    load = f" Load average when it started: {results['load']:.1f} (other processes slow absolute times; ratios hold)." \
        if results.get("load") is not None else ""
    lines = [f"`{command}`", "", machine_line(info) + load, "",
             "| bar | handles | ours per iteration | libigl per iteration | ratio | ours setup | libigl setup "
             "| max difference |",
             "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for row in results["iterations"]:
        lines.append(f"| {row['triangles']:,} triangles | {row['handles']} | {row['ours_ms']:.2f} ms | "
                     f"{row['igl_ms']:.2f} ms | **{row['ratio']:.1f}x** | {row['setup_ours_s']:.2f} s | "
                     f"{row['setup_igl_s']:.2f} s | {row['max_diff']:.1e} |")
    d, r = results["drag"], results["refactor"]
    lines += ["",
              f"Drag at {d['triangles']:,} triangles ({d['steps']} steps through a 90° bend, each warm-started "
              f"from the last): one iteration {d['per_iteration_ms']:.2f} ms plus {d['fixed_ms']:.2f} ms a solve, "
              f"so {SOLVE_SHARE_MS:g} ms (what the {FRAME_MS:g} ms frame leaves beside the redraw) holds "
              f"{max(run['iterations'] for run in d['runs'] if run['measured'])} iterations. Energy is against "
              f"{REFERENCE_ITERATIONS} iterations from the same start:",
              "",
              "| iterations a step | | step median | step max | energy at the last step | worst step |",
              "| ---: | --- | ---: | ---: | ---: | ---: |"]
    for run in d["runs"]:
        who = ", ".join(w for w, on in (("measured", run["measured"]), ("the app's", run["app"])) if on)
        lines.append(f"| {run['iterations']} | {who} | {run['step_median_ms']:.1f} ms | {run['step_max_ms']:.1f} ms "
                     f"| {run['energy_ratio_last']:.3f} | {run['energy_ratio_max']:.3f} |")
    anew = max(r["add_s"], r["remove_s"])
    lines += ["",
              f"Re-factoring at {r['triangles']:,} triangles ({r['handles']} pins, and one more added): factored "
              f"anew (`with_handles(h)`, bit for bit a fresh deformer) adding the pin {r['add_s']:.3f} s, removing "
              f"it {r['remove_s']:.3f} s, {anew / r['igl_s']:.2f}x libigl's `arap_precomputation` "
              f"({r['igl_s']:.3f} s); a fresh `ARAPDeformer` {r['fresh_s']:.3f} s. Updated "
              f"(`with_handles(h, update=True)`, the caller's choice: the factorization it rests on corrected, "
              f"the same poses to rounding, not bit for bit): adding the pin "
              f"{r['add_update_s']:.3f} s, removing it again {r['remove_update_s']:.3f} s (back to the factored "
              f"set), removing one of the factored pins instead {r['drop_update_s']:.3f} s. An iteration after the "
              f"update {r['iteration_updated_one_ms']:.2f} ms against {r['iteration_factored_one_ms']:.2f} ms "
              f"factored anew (one pin added), {r['iteration_updated_most_ms']:.2f} ms against "
              f"{r['iteration_factored_most_ms']:.2f} ms with {r['most_changed']} vertices changed (as many as "
              f"an update may have, `UPDATE_MAX_VERTICES`); the poses after {r['iterations']} iterations within "
              f"{max(r['max_diff_one'], r['max_diff_most']):.1e} of the bar's length.",
              "",
              "Targets: " + "; ".join(f"{text} ({'met' if ok else 'NOT met'})"
                                      for text, ok in targets(results, False)) + "."]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes, one round (CI)")
    parser.add_argument("--no-docs", "--no-readme", dest="no_docs", action="store_true",
                        help="print the table, leave docs/performance.md alone (--no-readme: the old name)")
    parser.add_argument("--rounds", type=int, default=None, help="rounds (default 5; 1 with --quick)")
    parser.add_argument("--json", default=None, help="also write the results as JSON here "
                        "(default benchmarks/results/deform.json unless --no-docs)")
    args = parser.parse_args(argv)
    rounds = args.rounds or (1 if args.quick else 5)
    sizes = (13_000,) if args.quick else (13_000, 130_000)
    results = {
        "load": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
        "iterations": [bench_iterations(m, 10 if args.quick else 20, rounds) for m in sizes],
        "drag": bench_drag(10_000, 10 if args.quick else 30, rounds),
        "refactor": bench_refactor(20_000 if args.quick else 100_000, rounds),
    }
    info, command = machine(), command_line(__file__)
    text = markdown(results, info, command)
    print(text)
    publish("deform", text, command, info, results, args.json, args.no_docs)
    bad = [row for row in results["iterations"] if not row["max_diff"] <= TOLERANCE]
    if bad:
        print(f"ours and libigl disagree beyond {TOLERANCE:g}: {bad}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

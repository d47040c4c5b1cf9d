"""Building an ARAP interpolator in a worker thread: how long the calling thread is stopped, by solver.

The app builds a new document beside its window (``app/state_loading.py``);
the window's loop is Python, so whatever holds Python's lock (the GIL) in
the worker stops its frames. This script builds ``ARAPInterpolator`` on a
bent bar in a thread, with each solver in turn, while the main thread
wakes every millisecond and records the longest gap between two wake-ups
(the stall a window would see), then times a frame of each (the price of
the choice). Same run, interleaved rounds: compare the columns.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_factor_gil.py [--sizes 10k,50k,100k] [--rounds 3] [--quick]
"""

from __future__ import annotations

import argparse
import sys
import threading
import time

import numpy as np

from shapeinterp.core import ARAPInterpolator
from meshes import add_size_options, bent_bar, chosen_sizes, size_label

SOLVERS = ("cholespy", "splu-symmetric")


def longest_gap(build):
    """Seconds: (how long ``build()`` took in a thread, the longest the main thread could not run meanwhile)."""
    out = {}
    worker = threading.Thread(target=lambda: out.setdefault("value", build()))
    start = last = time.perf_counter()
    worker.start()
    gap = 0.0
    while worker.is_alive():
        time.sleep(0.001)
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    worker.join()
    return time.perf_counter() - start, gap, out["value"]


def bench(m, rounds, frames=10):
    P, Q, F = bent_bar(m)
    rows = {s: {"build": [], "gap": [], "frame": []} for s in SOLVERS}
    for r in range(rounds):
        for solver in (SOLVERS if r % 2 == 0 else SOLVERS[::-1]):
            took, gap, interp = longest_gap(lambda: ARAPInterpolator(P, Q, F, solver=solver))
            rows[solver]["build"].append(took)
            rows[solver]["gap"].append(gap)
            t0 = time.perf_counter()
            for t in np.linspace(0.05, 0.95, frames):
                interp.at(float(t))
            rows[solver]["frame"].append((time.perf_counter() - t0) / frames)
    return len(F), {s: {k: float(np.median(v)) for k, v in d.items()} for s, d in rows.items()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_size_options(parser, "10k,50k,100k", 3)
    sizes, rounds = chosen_sizes(parser.parse_args(argv))
    print("| triangles | solver | build in a thread (ms) | longest stop of the main thread (ms) | frame (ms) |")
    print("|---:|---|---:|---:|---:|")
    for m in sizes:
        count, rows = bench(m, rounds)
        for solver, row in rows.items():
            print(f"| {count:,} ({size_label(m)}) | {solver} | {row['build'] * 1e3:.0f} | {row['gap'] * 1e3:.0f} | "
                  f"{row['frame'] * 1e3:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

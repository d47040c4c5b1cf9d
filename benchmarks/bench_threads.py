"""ARAP frame time with the right-hand side in one thread against two, same run.

``ARAPInterpolator(..., threads=2)`` computes half of a frame's rotations and
one of its two sparse products in a helper thread. This script builds both
variants on the same bent-bar mesh and times their frames alternately, so
that the ratio sees the same machine load; it is how
``core.interpolate.PARALLEL_MIN_TRIANGLES`` was chosen.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_threads.py [--sizes 10k,20k,50k,100k,1m] [--frames 21]
"""

from __future__ import annotations

import argparse
import sys
import time


import numpy as np

from shapeinterp.core import ARAPInterpolator
from shapeinterp.core.arap_system import PARALLEL_MIN_TRIANGLES, free_cpus as _free_cpus
from meshes import bent_bar, parse_sizes, size_label


def bench(m, frames):
    P, Q, F = bent_bar(m)
    variants = {k: ARAPInterpolator(P, Q, F, threads=k) for k in (1, 2)}
    times = {k: [] for k in variants}
    worst = 0.0
    for i in range(frames):
        t = 0.05 + 0.9 * i / max(frames - 1, 1)
        order = (1, 2) if i % 2 == 0 else (2, 1)
        out = {}
        for k in order:
            t0 = time.perf_counter()
            out[k] = variants[k].at(t)
            times[k].append(time.perf_counter() - t0)
        worst = max(worst, float(np.abs(out[1] - out[2]).max()))
    one, two = (float(np.median(times[k])) for k in (1, 2))
    return len(F), one, two, worst


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="10k,20k,50k,100k,1m", help="triangle counts, e.g. 10k,100k")
    parser.add_argument("--frames", type=int, default=21)
    args = parser.parse_args(argv)
    print(f"CPUs free: {_free_cpus()}; threads=None picks 2 from {PARALLEL_MIN_TRIANGLES:,} triangles")
    print("| triangles | frame, 1 thread (ms) | frame, 2 threads (ms) | ratio | max difference |")
    print("|---:|---:|---:|---:|---:|")
    for m in parse_sizes(args.sizes):
        count, one, two, worst = bench(m, args.frames)
        print(f"| {count:,} ({size_label(m)}) | {one * 1e3:.2f} | {two * 1e3:.2f} | {one / two:.2f}x | {worst:.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

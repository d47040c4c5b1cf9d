"""Cosine and sine of every triangle's angle: ``np.cos`` + ``np.sin`` against
``core.geometry.unit_complex`` (one ``np.tan`` and a few products), same run.

This is the per-frame rotation work of ``ARAPInterpolator.at`` (``exp(i t
theta)`` for every triangle). Both variants run alternately on the same
angles, so the ratio is measured under the same machine load; the largest
difference between them is printed too.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_rotations.py [--sizes 100k,1m] [--repeats 21]
"""

from __future__ import annotations

import argparse
import sys
import time


import numpy as np

from shapeinterp.core.geometry import unit_complex
from meshes import parse_sizes, size_label


def cos_sin(theta, t):
    """The straightforward way: ``np.cos`` and ``np.sin`` of ``t * theta``."""
    z = np.empty(theta.shape, dtype=np.complex128)
    phi = t * theta
    np.cos(phi, out=z.real)
    np.sin(phi, out=z.imag)
    return z


def bench(m, repeats, rng):
    theta = rng.uniform(-1.5 * np.pi, 1.5 * np.pi, m)  # rotations past 180 degrees, as in the bent bar
    times = {"cos_sin": [], "unit_complex": []}
    worst = 0.0
    for i in range(repeats):
        t = 0.05 + 0.9 * i / max(repeats - 1, 1)
        for name, fn in (("cos_sin", cos_sin), ("unit_complex", unit_complex)):
            t0 = time.perf_counter()
            z = fn(theta, t)
            times[name].append(time.perf_counter() - t0)
            if name == "cos_sin":
                ref = z
        worst = max(worst, float(np.abs(z - ref).max()))
    a, b = (float(np.median(times[k])) for k in ("cos_sin", "unit_complex"))
    return a, b, worst


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100k,1m", help="angle counts, e.g. 100k,1m")
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(0)
    print("| angles | np.cos + np.sin (ms) | unit_complex (ms) | ratio | max difference |")
    print("|---:|---:|---:|---:|---:|")
    for m in parse_sizes(args.sizes):
        a, b, worst = bench(m, args.repeats, rng)
        print(f"| {size_label(m)} | {a * 1e3:.2f} | {b * 1e3:.2f} | {a / b:.1f}x | {worst:.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

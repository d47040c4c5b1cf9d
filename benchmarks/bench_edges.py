"""Every edge of a mesh once: ``core.geometry.unique_edges`` against ``np.unique`` over the edge rows, same run.

The canvas's outline and wireframe, the raster's outline and the test
hooks' edge error read the mesh's edge table; ``np.unique(..., axis=0)``
sorts the rows as records, ``unique_edges`` one integer per edge. Both
give the same arrays (checked here too); rounds alternate their order.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_edges.py [--sizes 10k,50k,100k,1m] [--rounds 5] [--quick]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from shapeinterp.core.geometry import triangle_edges, unique_edges
from meshes import add_size_options, bent_bar, chosen_sizes, size_label


def rows_unique(F):
    return np.unique(triangle_edges(F), axis=0, return_index=True, return_counts=True)


def bench(m, rounds):
    _, _, F = bent_bar(m)
    ways = {"np.unique over rows": rows_unique, "unique_edges": unique_edges}
    times = {name: [] for name in ways}
    out = {}
    for r in range(rounds):
        for name in (list(ways) if r % 2 == 0 else list(ways)[::-1]):
            t0 = time.perf_counter()
            out[name] = ways[name](F)
            times[name].append(time.perf_counter() - t0)
    same = all(np.array_equal(a, b) for a, b in zip(*out.values()))
    return len(F), {name: float(np.median(v)) for name, v in times.items()}, same


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_size_options(parser, "10k,50k,100k,1m", 5)
    sizes, rounds = chosen_sizes(parser.parse_args(argv))
    print("| triangles | np.unique over rows (ms) | unique_edges (ms) | ratio | same result |")
    print("|---:|---:|---:|---:|---|")
    for m in sizes:
        count, t, same = bench(m, rounds)
        rows, ours = t["np.unique over rows"], t["unique_edges"]
        print(f"| {count:,} ({size_label(m)}) | {rows * 1e3:.1f} | {ours * 1e3:.1f} | {rows / ours:.1f}x | "
              f"{'yes' if same else 'NO'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

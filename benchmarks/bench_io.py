"""OBJ reading benchmark: ``core.read_mesh`` against a line-by-line parser.

For each size a bent-bar mesh (``meshes.bent_bar``) is written as an OBJ file
to a temporary folder by ``core.write_obj`` (``v x y 0`` with 6 decimals,
``f a b c``); the 1.3-million-triangle file is about 44 MB. Both readers
run alternately in this one process (``--rounds`` times, medians reported)
and must return the same vertices and faces; each one's peak memory is read in a fresh process.
The table goes into docs/performance.md between ``<!-- bench:io:start -->`` and
``<!-- bench:io:end -->``.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_io.py                      # 100k and 1.3M triangles
    .venv/bin/python benchmarks/bench_io.py --quick --no-docs  # CI: small sizes
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
import warnings
from pathlib import Path


import numpy as np

from shapeinterp.core import write_obj

from common import PeakMemory, command_line, machine, machine_line, median, run_worker, publish
from meshes import bent_bar, parse_sizes, size_label


def line_by_line(path):
    """The straightforward parser: for each line, split, convert, append.

    Returns
    -------
    vertices : (n, 2) float64 array
    faces : (m, 3) int64 array, 0-based
    """
    vertices, faces = [], []
    with open(path) as fh:
        for line in fh:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append((float(parts[1]), float(parts[2])))
            elif parts[0] == "f":
                faces.append([int(p.split("/")[0]) - 1 for p in parts[1:4]])
    return np.array(vertices, dtype=np.float64), np.array(faces, dtype=np.int64)


def core_reader(path):
    """``core.read_mesh`` (validating: finite coordinates, index range, no zero-area triangle)."""
    from shapeinterp.core import read_mesh

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mesh = read_mesh(path)
    return mesh.vertices, mesh.faces


READERS = {"core": core_reader, "lines": line_by_line}


#: Header of every benchmark file; coordinates are written with 6 decimals.
HEADER = "shapeinterp benchmark mesh: bar bent through 240 degrees"


def worker(kind, path):
    from shapeinterp import core  # noqa: F401  (import outside the measured span)

    memory = PeakMemory()
    memory.start()
    t0 = time.perf_counter()
    V, F = READERS[kind](path)
    seconds = time.perf_counter() - t0
    return {"kind": kind, "seconds": seconds, "peak_bytes": memory.peak(), "vertices": len(V), "faces": len(F)}


def bench_size(m, rounds, tmp):
    P, Q, F = bent_bar(m)
    path = tmp / f"bar_{m}.obj"
    write_obj(path, P, F, HEADER, precision=6)
    times = {kind: [] for kind in READERS}
    outputs = {}
    warm = tmp / "warm.obj"  # first calls (imports, caches) are not timed
    write_obj(warm, np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 2]]), HEADER, precision=6)
    for read in READERS.values():
        read(warm)
    for r in range(rounds):
        for kind, read in READERS.items():
            print(f"  {size_label(m)} round {r + 1}: {kind}", file=sys.stderr, flush=True)
            t0 = time.perf_counter()
            outputs[kind] = read(path)
            times[kind].append(time.perf_counter() - t0)
    (Vc, Fc), (Vl, Fl) = outputs["core"], outputs["lines"]
    same = Vc.shape == Vl.shape and np.array_equal(Vc, Vl) and np.array_equal(Fc, Fl)
    script = Path(__file__).resolve()
    peaks = {kind: run_worker(script, ["--worker", kind, "--path", str(path)])["peak_bytes"] for kind in READERS}
    return {
        "triangles": len(F), "vertices": len(P), "size_label": size_label(m), "bytes": path.stat().st_size,
        "core_s": median(times["core"]), "lines_s": median(times["lines"]),
        "core_peak_bytes": peaks["core"], "lines_peak_bytes": peaks["lines"], "same_result": bool(same),
    }


def markdown(results, info, command, rounds):
    lines = [
        f"Command: `{command}`",
        "",
        machine_line(info),
        "",
        "| triangles | vertices | file (MB) | `core.read_mesh` (s) | line-by-line parser (s) | speed-up "
        "| peak memory, read_mesh / parser (MiB) | same arrays |",
        "|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in results:
        lines.append(
            f"| {r['triangles']:,} | {r['vertices']:,} | {r['bytes'] / 1e6:.1f} | {r['core_s']:.3g} "
            f"| {r['lines_s']:.3g} | {r['lines_s'] / r['core_s']:.1f}x "
            f"| {r['core_peak_bytes'] / 2**20:,.0f} / {r['lines_peak_bytes'] / 2**20:,.0f} "
            f"| {'yes' if r['same_result'] else 'NO'} |"
        )
    lines += [
        "",
        f"The file is a bent-bar mesh (`benchmarks/meshes.py`) written as `v x y 0` (6 decimals) and "
        f"`f a b c` lines to a temporary folder. The line-by-line parser is `line_by_line` in "
        f"`benchmarks/bench_io.py`: for each line, `split()`, `float`/`int`, `append`, then `np.array` "
        f"(no validation), while `read_mesh` also checks every coordinate, index and start triangle. "
        f"Times are medians of {rounds} alternating runs in one process (the file is in the page cache "
        f"for both); peak memory is the growth of the peak resident set size (VmHWM) of a fresh process "
        f"reading the file once.",
    ]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="100k,1.3m", help="triangle counts, e.g. 100k,1.3m")
    parser.add_argument("--quick", action="store_true", help="small sizes for CI (a few seconds)")
    parser.add_argument("--no-docs", "--no-readme", dest="no_docs", action="store_true",
                        help="print the table, leave docs/performance.md alone (--no-readme: the old name)")
    parser.add_argument("--rounds", type=int, default=None, help="runs per reader (default 3; 1 with --quick)")
    parser.add_argument("--json", default=None, help="also write the results as JSON here "
                        "(default benchmarks/results/io.json unless --no-docs)")
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--path", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        print(json.dumps(worker(args.worker, args.path)))
        return 0

    sizes = parse_sizes("20k") if args.quick else parse_sizes(args.sizes)
    rounds = args.rounds or (1 if args.quick else 3)
    command = command_line(__file__)
    info = machine()
    tmp = Path(tempfile.mkdtemp(prefix="bench_io_"))
    try:
        results = [bench_size(m, rounds, tmp) for m in sizes]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    text = markdown(results, info, command, rounds)
    print(text)
    publish("io", text, command, info, results, args.json, args.no_docs)
    if not all(r["same_result"] for r in results):
        print("read_mesh and the line-by-line parser disagree", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

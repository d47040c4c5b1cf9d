"""Reading textured OBJ files: ``core.read_mesh`` on the same mesh with and without texture coordinates.

For each size a bent-bar mesh (``meshes.bent_bar``) is written twice by
``core.write_obj`` with 6 decimals: plain (``v``, ``f a b c``) and textured
(one ``vt`` per vertex, ``f a/a b/b c/c``). Three readers run alternately in
this one process (``--rounds`` times, medians of process time): ``read_mesh``
on the plain file, ``read_mesh`` on the textured one (which also builds
``Mesh.uv``), and a line-by-line parser of the textured file that reads
``v``, ``vt`` and both indices of each corner (no validation), the
baseline.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_obj_uv.py            # 100k and 1.3M triangles
    .venv/bin/python benchmarks/bench_obj_uv.py --quick    # 20k, one round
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

from shapeinterp.core import read_mesh, write_obj

from common import command_line, machine, machine_line, median
from meshes import bent_bar, parse_sizes, size_label


def line_by_line(path):
    """v, vt and the two indices of each corner, line by line; one uv per vertex from the corners."""
    vertices, uvt, faces, tex = [], [], [], []
    with open(path) as fh:
        for line in fh:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append((float(parts[1]), float(parts[2])))
            elif parts[0] == "vt":
                uvt.append((float(parts[1]), float(parts[2])))
            elif parts[0] == "f":
                corners = [p.split("/") for p in parts[1:4]]
                faces.append([int(c[0]) - 1 for c in corners])
                tex.append([int(c[1]) - 1 for c in corners])
    V, F = np.array(vertices), np.array(faces, dtype=np.int64)
    uv = np.zeros_like(V)
    uv[F.ravel()] = np.array(uvt)[np.array(tex).ravel()]
    return V, F, uv


def quiet_read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mesh = read_mesh(path)
    return mesh.vertices, mesh.faces, mesh.uv


def bench_size(m, rounds, tmp):
    P, _, F = bent_bar(m)
    uv = (P - P.min(axis=0)) / np.ptp(P, axis=0)
    plain, textured = tmp / f"plain_{m}.obj", tmp / f"textured_{m}.obj"
    write_obj(plain, P, F, "plain", precision=6)
    write_obj(textured, P, F, "textured", precision=6, uv=uv)
    readers = {"plain": (quiet_read, plain), "textured": (quiet_read, textured),
               "lines": (line_by_line, textured)}
    times = {kind: [] for kind in readers}
    out = {}
    for r in range(rounds):
        for kind, (read, path) in readers.items():
            print(f"  {size_label(m)} round {r + 1}: {kind}", file=sys.stderr, flush=True)
            t0 = time.process_time()
            out[kind] = read(path)
            times[kind].append(time.process_time() - t0)
    same = all(np.array_equal(a, b) for a, b in zip(out["textured"], out["lines"]))
    return {"triangles": len(F), "plain_bytes": plain.stat().st_size, "textured_bytes": textured.stat().st_size,
            **{f"{kind}_s": median(v) for kind, v in times.items()}, "same_result": bool(same)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="100k,1.3m", help="triangle counts, e.g. 100k,1.3m")
    parser.add_argument("--quick", action="store_true", help="20k triangles, one round")
    parser.add_argument("--rounds", type=int, default=None, help="runs per reader (default 5; 1 with --quick)")
    args = parser.parse_args(argv)
    sizes = parse_sizes("20k") if args.quick else parse_sizes(args.sizes)
    rounds = args.rounds or (1 if args.quick else 5)
    tmp = Path(tempfile.mkdtemp(prefix="bench_obj_uv_"))
    try:
        results = [bench_size(m, rounds, tmp) for m in sizes]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"Command: `{command_line(__file__)}`\n\n{machine_line(machine())}\n")
    print("| triangles | plain file (MB) | textured file (MB) | `read_mesh` plain (s) | `read_mesh` textured (s) "
          "| line-by-line textured (s) | textured / plain | line-by-line / `read_mesh` | same arrays |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for r in results:
        print(f"| {r['triangles']:,} | {r['plain_bytes'] / 1e6:.1f} | {r['textured_bytes'] / 1e6:.1f} "
              f"| {r['plain_s']:.3g} | {r['textured_s']:.3g} | {r['lines_s']:.3g} "
              f"| {r['textured_s'] / r['plain_s']:.2f}x | {r['lines_s'] / r['textured_s']:.2f}x "
              f"| {'yes' if r['same_result'] else 'NO'} |")
    print(f"\nMedians of {rounds} alternating runs (process time) in one process.")
    return 0 if all(r["same_result"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())

"""Start to first frame: from launching ``python -m shapeinterp`` to its window showing the mesh, under Xvfb.

Usage::

    .venv/bin/python benchmarks/bench_start.py            # 5 starts on the bundled man
    .venv/bin/python benchmarks/bench_start.py --quick    # 2 starts

Each start launches the app as a user does (through ``scripts/appdriver.py``
on a private Xvfb, the test hooks on); the clock is read just before the
process is created and compared with the clock the app logs when its first
frame showing the mesh was on screen (the test hooks' ``frames.log``: the
first frame that drew something; the same monotonic clock). The first start
may find cold caches (Python's bytecode, numba's compiled fill, the disk);
the others are warm (the target: 3 s).
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

import numpy as np

from bench_idle import load_appdriver  # beside this script (its folder is on sys.path)


def first_frame(driver, display):
    """Seconds from launch to the first frame showing the mesh, for one start."""
    with driver.RunningApp(display, workdir=Path(tempfile.mkdtemp()), startup_timeout=60) as app:
        frames = driver.wait_for(lambda: [f for f in app.frames() if f[3]] or None, 30, "a frame drawn")
        return frames[0][0] - app.launched


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--starts", type=int, default=5, help="starts (default 5)")
    parser.add_argument("--quick", action="store_true", help="2 starts")
    args = parser.parse_args(argv)
    starts = 2 if args.quick else max(int(args.starts), 2)
    driver = load_appdriver()
    with driver.VirtualDisplay() as display:
        seconds = [first_frame(driver, display) for _ in range(starts)]
    warm = seconds[1:]
    print(f"load average (1 min) {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"start to first frame: first start {seconds[0]:.2f} s; warm: median {np.median(warm):.2f} s, "
          f"max {max(warm):.2f} s over {len(warm)} starts (target 3 s warm)")


if __name__ == "__main__":
    main()

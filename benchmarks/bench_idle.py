"""CPU the app uses while nothing changes: the real window under Xvfb, idle on the bundled man.

Usage::

    .venv/bin/python benchmarks/bench_idle.py              # 10 s after the window has settled, each way
    .venv/bin/python benchmarks/bench_idle.py --quick      # 3 s each (checks that it runs)

Starts the app as a user would (``python -m shapeinterp``, through
``scripts/appdriver.py``, on a private Xvfb), waits until its distortion
summaries are computed and the window has settled, then reads the
process's user and system time from ``/proc`` over the window and prints
it as a share of one core. It does so twice, in turn: as the app runs
(its loop sleeps until input, :mod:`app.gui.waker`) and, as the baseline,
with ``SHAPEINTERP_NO_WAIT`` set (the loop rests ``app.limits.IDLE_REST_S``
between frames instead, as it did before it could sleep). Under Xvfb the
frames are drawn by Mesa's software renderer, so every frame drawn costs
CPU. The test hooks are on in both (the driver needs them): their thread
looking for a commands file is counted too.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: Seconds left for the window to settle (the compiled fill loading, the last frames) before measuring.
SETTLE_S = 2.0


def load_appdriver():
    """scripts/appdriver.py (how the project drives its real window), loaded by its path."""
    spec = importlib.util.spec_from_file_location("_appdriver", ROOT / "scripts" / "appdriver.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def process_cpu(pid):
    """Seconds of user and system time of process ``pid`` so far."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def idle_share(driver, display, seconds, environ=None):
    """Share of one core the idle app uses over ``seconds``, and how many frames it drew meanwhile."""
    with driver.RunningApp(display, workdir=Path(tempfile.mkdtemp()), environ=environ) as app:
        app.wait_state(lambda s: s["summaries"], 60, "the distortion summaries")
        time.sleep(SETTLE_S)  # measuring idle time: nothing is to happen meanwhile
        frames = app.hooks / "frames.log"
        drawn = len(frames.read_text().splitlines())
        start_cpu, start = process_cpu(app.proc.pid), time.monotonic()
        time.sleep(seconds)
        used, wall = process_cpu(app.proc.pid) - start_cpu, time.monotonic() - start
        drawn = len(frames.read_text().splitlines()) - drawn
    return used / wall, drawn, wall


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="how long to measure each way (default 10)")
    parser.add_argument("--quick", action="store_true", help="3 s each way")
    args = parser.parse_args(argv)
    seconds = 3.0 if args.quick else args.seconds
    driver = load_appdriver()
    with driver.VirtualDisplay() as display:
        for label, environ in (("sleeping until input (the app)", None),
                               ("resting 50 ms between frames (SHAPEINTERP_NO_WAIT, baseline)",
                                {"SHAPEINTERP_NO_WAIT": "1"})):
            share, drawn, wall = idle_share(driver, display, seconds, environ)
            print(f"idle app, {label}: {100 * share:.1f}% of one core, {drawn} frames drawn over {wall:.1f} s")


if __name__ == "__main__":
    main()

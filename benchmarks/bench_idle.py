"""CPU the app uses while nothing changes: the real window under Xvfb, idle on the bundled man.

Usage::

    .venv/bin/python benchmarks/bench_idle.py              # 5 s after the summaries are done
    .venv/bin/python benchmarks/bench_idle.py --seconds 10

Starts the app as a user would (``python -m shapeinterp``, through
``scripts/appdriver.py``, on a private Xvfb), waits until its distortion
summaries are computed, then reads the process's user and system time
from ``/proc`` over the window and prints them as a share of one core.
Under Xvfb the frames are drawn by Mesa's software renderer, so every
frame drawn costs CPU: the loop rests ``app.limits.IDLE_REST_S`` between
frames while idle.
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


def _appdriver():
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


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="how long to measure (default 5)")
    args = parser.parse_args(argv)
    driver = _appdriver()
    RunningApp, VirtualDisplay = driver.RunningApp, driver.VirtualDisplay

    with VirtualDisplay() as display, RunningApp(display, workdir=Path(tempfile.mkdtemp())) as app:
        app.wait_state(lambda s: s["summaries"], 60, "the distortion summaries")
        start_cpu, start = process_cpu(app.proc.pid), time.monotonic()
        time.sleep(args.seconds)  # measuring idle time: nothing is to happen meanwhile
        used, wall = process_cpu(app.proc.pid) - start_cpu, time.monotonic() - start
    print(f"idle app: {100 * used / wall:.0f}% of one core over {wall:.1f} s")


if __name__ == "__main__":
    main()

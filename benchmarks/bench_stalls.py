"""Stalls of the real window: the longest gap between two frames while the user works, under Xvfb.

Usage::

    .venv/bin/python benchmarks/bench_stalls.py           # each action 3 times
    .venv/bin/python benchmarks/bench_stalls.py --quick   # once each

The app runs as a user starts it (``scripts/appdriver.py``, a private Xvfb).
While the pointer keeps moving over the side panel (60 events a second
through XTest: the loop draws a frame for each, so a frame not drawn for
long is a stall the user sees), each action is done and the longest gap
between two frames in the 3 s after it is read from the app's frame log:
opening the 49k-triangle ``assets/large.obj`` and the bundled man again,
the textured man's texture on (T), entering Pose mode (P), and an export
of a GIF running in the background. The target: no gap over 100 ms.
Opening a file runs in the loop's thread (reading, the ARAP factorization),
so its gap is the whole time it takes.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import threading
import time
from pathlib import Path

from bench_idle import load_appdriver  # beside this script (its folder is on sys.path)

ROOT = Path(__file__).resolve().parents[1]
ASSETS = ROOT / "assets"
#: Seconds watched after an action, and between two pointer events.
WATCH_S = 3.0
EVENT_S = 1 / 60


class Wiggle:
    """Keeps the pointer moving over a point of the window, in a thread, until stopped."""

    def __init__(self, pointer, x, y):
        self.pointer, self.x, self.y = pointer, x, y
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        i = 0
        while not self._stop.wait(EVENT_S):
            i += 1
            self.pointer.move(self.x + (i % 2) * 2, self.y)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join(2.0)
        return False


def longest_gap(app, action):
    """Run ``action()``; the longest gap (s) between two frames from then until WATCH_S seconds after it
    is done (a hook command is done when the app has run it)."""
    start = time.monotonic()
    action()
    end = time.monotonic() + WATCH_S
    time.sleep(WATCH_S)
    times = [f[0] for f in app.frames() if start <= f[0] <= end]
    return max((b - a for a, b in zip(times, times[1:])), default=float("nan"))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3, help="times each action is done (default 3)")
    parser.add_argument("--quick", action="store_true", help="each action once")
    args = parser.parse_args(argv)
    rounds = 1 if args.quick else max(int(args.rounds), 1)
    driver = load_appdriver()
    out = Path(tempfile.mkdtemp())
    textured = ASSETS / "man_textured.json"
    actions = {
        "open large.obj (49k triangles)": lambda app: app.command(f"open {ASSETS / 'large.obj'} {ASSETS / 'large_pose.txt'}",
                                                                  timeout=60),
        "open the man again": lambda app: app.command(f"open {ASSETS / 'man.obj'} {ASSETS / 'keyframe.txt'}"),
        "open the textured man's scene": lambda app: app.command(f"open_scene {textured}"),
        "T (texture off, then on)": lambda app: (app.key("t"), app.key("t")),
        "P (Pose mode on)": lambda app: app.key("p"),
        "P (Pose mode off)": lambda app: app.key("p"),
        "export a GIF (in the background)": lambda app: app.command(f"export {out / 'a.gif'} gif arap"),
    }
    gaps = {name: [] for name in actions}
    load = os.getloadavg()[0]
    with driver.VirtualDisplay() as display, \
            driver.RunningApp(display, workdir=Path(tempfile.mkdtemp()), startup_timeout=60) as app:
        app.wait_state(lambda s: s["summaries"], 120, "the distortion summaries")
        pointer = driver.XTestPointer(display)
        pointer.follow(app)
        s = app.state()
        x0, y0, x1, y1 = s["boxes"]["summary_plot"]
        try:
            with Wiggle(pointer, x0 - 30, y0 - 10):
                for _ in range(rounds):
                    for name, action in actions.items():
                        gaps[name].append(longest_gap(app, lambda: action(app)))
                        app.wait_state(lambda s: s["summaries"], 120, "the summaries")
        finally:
            pointer.close()
    print(f"load average (1 min) {load:.1f} before, {os.getloadavg()[0]:.1f} after, on {os.cpu_count()} cores")
    print("| action | longest gap between frames (ms), per round |")
    print("| --- | --- |")
    for name, values in gaps.items():
        print(f"| {name} | {', '.join(f'{1000 * v:.0f}' for v in values)} |")


if __name__ == "__main__":
    main()

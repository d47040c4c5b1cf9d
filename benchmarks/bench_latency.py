"""Latency of the real window: a pin dragged in Pose mode, and the timeline scrubbed, from event to drawn frame.

Usage::

    .venv/bin/python benchmarks/bench_latency.py            # drags at 10k and 100k textured triangles, scrubs
    .venv/bin/python benchmarks/bench_latency.py --quick    # the 10k drag and the man's scrub, few events

The app runs as a user starts it (``python -m shapeinterp MESH POSE``, on a
private Xvfb through ``scripts/appdriver.py``) on a bent bar of about 10k
or 100k triangles with texture coordinates and a striped picture, shown
textured (T). Pointer events are sent through XTest
(``appdriver.XTestPointer``: no process per event) and timed just before
they leave; the app logs, for every frame drawn, the clock when it was on
screen and the pointer it read (the test hooks' ``frames.log``, the same
monotonic clock).

*Drag*: in Pose mode, with a pin at each end of the bar, the right pin is
dragged straight up 2 px every 16 ms (a hand's steady motion, 60 events a
second), so the loop is busy drawing when an event comes. An event's
latency ends when the first frame that read the pointer there (or further)
is on screen, plus, for a rasterised canvas, the next frame: Dear PyGui
shows a texture's new pixels one frame after its draw items
(``docs/performance.md``, "The app's canvas").

*Scrub*: the timeline slider is held and moved 12 px at a time (about one
timeline frame), each move sent once the last is drawn, after a pause of
0-30 ms: its latency ends with the first frame showing the new t (plus the
texture's frame).

*Playback* (the man): a 3.0 s timeline (91 frames at 30 fps) played once,
timed from the moment play started to the tick reaching t = 1 and to the
frame showing it.
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from bench_idle import load_appdriver  # beside this script (its folder is on sys.path)
from meshes import bent_bar, size_label

#: Seconds between two pointer events of a drag, and its step in pixels.
DRAG_EVENT_S = 0.016
DRAG_STEP_PX = 2
#: Pixels of one scrub step, and the longest pause before one (seconds).
SCRUB_STEP_PX = 12
SCRUB_PAUSE_S = 0.03


def textured_bar(folder, triangles):
    """Write a bent bar of about ``triangles`` triangles with texture coordinates and a striped picture;
    returns the OBJ, its end pose, the rest vertices and the number of triangles."""
    from PIL import Image

    from shapeinterp.core import write_obj, write_pose

    P, Q, F = bent_bar(triangles)
    lo, hi = P.min(axis=0), P.max(axis=0)
    stripes = (np.arange(512)[None, :] // 16 % 2 * 120 + 80).astype(np.uint8)
    picture = np.stack([np.repeat(stripes, 128, axis=0), np.full((128, 512), 150, np.uint8),
                        np.repeat(255 - stripes, 128, axis=0)], axis=2)
    image = Path(folder) / f"bar{triangles}.png"
    Image.fromarray(picture).save(image)
    obj, pose = Path(folder) / f"bar{triangles}.obj", Path(folder) / f"bar{triangles}_pose.txt"
    write_obj(obj, P, F, uv=(P - lo) / (hi - lo), image=image)
    write_pose(pose, Q)
    return obj, pose, P, len(F)


def percentiles(values):
    """(p50, p95, max) of ``values`` in milliseconds."""
    ms = 1000.0 * np.asarray(values, dtype=np.float64)
    return float(np.percentile(ms, 50)), float(np.percentile(ms, 95)), float(ms.max())


def shown(frames, index, rastered):
    """The clock when frame ``index``'s content was on screen (a texture: with the next frame)."""
    if rastered:
        index += 1
    return frames[index][0] if index < len(frames) else None


def hit(frames, clock, local_y, rastered):
    """When the first frame that read the pointer at ``local_y`` or above after ``clock`` was on screen
    (None: not yet)."""
    index = next((i for i, f in enumerate(frames)
                  if f[0] >= clock and f[3] and f[4] is not None and f[4][1] <= local_y + 0.5), None)
    return None if index is None else shown(frames, index, rastered)


def drag_latency(app, pointer, rest, events):
    """Latencies (s) of ``events`` pointer moves of a pin drag, and the frames drawn meanwhile."""
    driver = load_appdriver()
    app.key("p")
    app.wait_state(lambda s: s["posing"], 20, "Pose mode")
    mid = (rest[:, 1].min() + rest[:, 1].max()) / 2
    ends = [int(np.argmin(rest[:, 0] + np.abs(rest[:, 1] - mid))), int(np.argmax(rest[:, 0] - np.abs(rest[:, 1] - mid)))]
    for vertex in ends:
        app.click(*app.world_to_window(rest[vertex]))
    s = app.wait_state(lambda s: len(s["handles"]) == 2, 20, "two pins")
    origin = np.array(s["canvas_min"], dtype=np.float64)
    x, y = np.array(s["pins"][1]) + origin
    rastered = s["rastered"]
    pointer.move(x, y)
    time.sleep(0.2)
    pointer.button(True)
    sent = []
    try:
        for i in range(events):
            target = y - 4 - DRAG_STEP_PX * i  # the first step past the 3 px that make a press a drag
            sent.append((pointer.move(x, target), target - origin[1]))
            time.sleep(DRAG_EVENT_S)
        clock, last = sent[-1]
        driver.wait_for(lambda: hit(app.frames(), clock, last, rastered), 60, "the last drag event drawn")
    finally:
        pointer.button(False)
    frames = app.frames()
    latencies = [hit(frames, clock, local_y, rastered) - clock for clock, local_y in sent]
    drawn = sum(1 for f in frames if sent[0][0] <= f[0] <= sent[-1][0] and f[3])
    work = app.state()["frame_ms"]
    app.key("p")
    app.wait_state(lambda s: not s["posing"], 20, "Pose mode left")
    return latencies, drawn, rastered, work


def scrub_latency(app, pointer, events):
    """Latencies (s) of ``events`` moves of the held timeline slider."""
    driver = load_appdriver()
    app.command("t 0")
    s = app.wait_state(lambda s: s["t"] == 0, 10, "t = 0")
    x0, y0, x1, y1 = s["boxes"]["timeline"]
    rastered = s["rastered"]
    y = (y0 + y1) / 2
    x = x0 + 8
    pointer.move(x, y)
    time.sleep(0.2)
    pointer.button(True)
    latencies = []
    rng = random.Random(1)
    try:
        app.wait_state(lambda s: s["held"], 10, "the timeline held")
        for _ in range(events):
            time.sleep(rng.uniform(0.0, SCRUB_PAUSE_S))
            before = app.frames()[-1][1]
            x += SCRUB_STEP_PX
            clock = pointer.move(x, y)

            def drawn():
                frames = app.frames()
                hit = next((i for i, f in enumerate(frames) if f[0] >= clock and f[3] and f[1] != before), None)
                return None if hit is None else shown(frames, hit, rastered)

            at = driver.wait_for(drawn, 20, "the scrubbed frame drawn", interval=0.005)
            latencies.append(at - clock)
    finally:
        pointer.button(False)
    return latencies, rastered, app.state()["frame_ms"]


def playback_length(app, driver):
    """Seconds a 3.0 s timeline (91 frames at 30 fps) takes to play once: to the tick reaching t = 1, and to the
    frame showing it on screen."""
    app.command("frames 91", "loop_mode once", "t 0")
    app.wait_state(lambda s: s["frames"] == 91 and s["t"] == 0 and s["loop_mode"] == "once", 10, "the timeline")
    before = app.state()["play_started"]
    app.command("play")
    s = app.wait_state(lambda s: s["play_started"] not in (None, before) and s["play_ended"] is not None, 20,
                       "the end of playback")
    started = s["play_started"]
    drawn = driver.wait_for(lambda: next((f[0] for f in app.frames() if f[0] >= started and f[1] == 1.0), None),
                            10, "t = 1 drawn")
    return s["play_ended"] - started, drawn - started


def run_case(driver, display, folder, triangles, drag_events, scrub_events, plays=0):
    """One app on one mesh (None: the bundled man): its drag and scrub latencies."""
    args, rest, label = [], None, "gingerbread man (642 triangles)"
    if triangles is not None:
        obj, pose, rest, n = textured_bar(folder, triangles)
        args, label = [obj, pose], f"textured bar, {n:,} triangles"
    rows = []
    with driver.RunningApp(display, args, workdir=Path(tempfile.mkdtemp()), startup_timeout=120) as app:
        app.wait_state(lambda s: s["summaries"], 300, "the distortion summaries")
        if triangles is not None:
            app.command("color texture")
            app.wait_state(lambda s: s["texture_shown"], 20, "the texture")
        pointer = driver.XTestPointer(display)
        try:
            pointer.follow(app)
            if drag_events and rest is not None:
                lat, drawn, rastered, work = drag_latency(app, pointer, rest, drag_events)
                rows.append((label, "pin drag", rastered, len(lat), drawn, work, *percentiles(lat)))
            if scrub_events:
                lat, rastered, work = scrub_latency(app, pointer, scrub_events)
                rows.append((label, "timeline scrub", rastered, len(lat), None, work, *percentiles(lat)))
        finally:
            pointer.close()
        for _ in range(plays):
            ticked, drawn = playback_length(app, driver)
            print(f"{label}: a 3.0 s timeline reached t = 1 after {ticked:.3f} s, shown after {drawn:.3f} s")
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the 10k drag and the man's scrub, few events")
    parser.add_argument("--events", type=int, default=120, help="pointer events per drag (default 120)")
    args = parser.parse_args(argv)
    driver = load_appdriver()
    if args.quick:
        cases = [(10_000, 20, 0, 0), (None, 0, 8, 1)]
    else:
        cases = [(None, 0, 40, 3), (10_000, args.events, 40, 0), (100_000, args.events, 20, 0)]
    rows, load = [], os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as folder, driver.VirtualDisplay(1600, 1000) as display:
        for triangles, drag_events, scrub_events, plays in cases:
            rows += run_case(driver, display, folder, triangles, drag_events, scrub_events, plays)
            print(f"done: {size_label(triangles) if triangles else 'man'}", file=sys.stderr)
    print(f"load average (1 min) {load:.1f} before, {os.getloadavg()[0]:.1f} after, on {os.cpu_count()} cores")
    print("| mesh | gesture | canvas | events | frames drawn | Python work a frame (ms, mean) | "
          "latency p50 (ms) | p95 (ms) | max (ms) |")
    print("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for label, gesture, rastered, n, drawn, work, p50, p95, worst in rows:
        print(f"| {label} | {gesture} | {'rasterised' if rastered else 'items'} | {n} | "
              f"{'-' if drawn is None else drawn} | {work:.1f} | {p50:.1f} | {p95:.1f} | {worst:.1f} |")


if __name__ == "__main__":
    main()

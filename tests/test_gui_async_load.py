"""Opening a large mesh through the real window: it loads beside the window, which keeps drawing.

The app logs the clock of every frame on screen (the test hooks'
``frames.log``); while ``assets/large.obj`` (49k triangles) is read and
its ARAP system factored in a worker thread, the loop keeps drawing (it
stays awake while a file loads) with no gap near the 1-2 s the whole load
took in the loop's thread. The frame that shows the new mesh builds its
canvas items and is timed apart (the view's work, not the load's).
"""

from __future__ import annotations

import time

from tests.support.gui import RunningApp, wait_for

ASSETS_MESH, ASSETS_POSE = "large.obj", "large_pose.txt"
#: The longest gap (s) between two frames while the file loads: far under the load itself (1.2-2 s in the
#: loop's thread). Not 0.1 s: the ARAP factorization (cholespy) holds Python's lock for about 0.16 s at 49k
#: triangles (0.25 s at load 3), and a frame takes 100-150 ms with two CPU-burning processes beside it.
LOADING_GAP_S = 0.6
#: Seconds the load may take at most (it takes 0.5-2 s).
LOAD_TIMEOUT_S = 90.0


def test_opening_a_large_mesh_keeps_the_window_drawing(display, assets_dir, tmp_path):
    with RunningApp(display, workdir=tmp_path / "run", startup_timeout=60) as app:
        app.wait_state(lambda s: s["summaries"], 120, "the distortion summaries")
        before = app.state()["n_faces"]
        start = time.monotonic()
        app.command("t 0.25", f"open {assets_dir / ASSETS_MESH} {assets_dir / ASSETS_POSE}", "t 0.5",
                    timeout=LOAD_TIMEOUT_S)  # done once the mesh is shown; "t 0.5" runs after it
        s = app.wait_state(lambda s: s["t"] == 0.5, what="t 0.5, run after the mesh is shown")
        assert s["loading"] is None and s["error"] is None and s["mesh"].endswith(ASSETS_MESH)
        assert s["n_faces"] > 10 * before
        frames = app.frames()
        shown = [f for f in frames if f[0] >= start]
        # the frames while it loaded: t 0.25 is shown until the frame that shows the new mesh (which sets t 0.5)
        loading = [f[0] for f in shown if f[1] == 0.25]
        assert len(loading) >= 5, f"the window drew {len(loading)} frames while the file loaded"
        gaps = [b - a for a, b in zip(loading, loading[1:])]
        after = [f[0] for f in shown if f[0] >= loading[-1]][:2]
        print(f"{len(loading)} frames while loading, longest gap {max(gaps) * 1000:.0f} ms; "
              f"the frame showing it {(after[1] - after[0]) * 1000:.0f} ms")
        assert max(gaps) < LOADING_GAP_S, f"a {max(gaps) * 1000:.0f} ms gap between frames while it loaded"
        wait_for(lambda: app.state().get("summaries"), 120, "the new mesh's summaries")

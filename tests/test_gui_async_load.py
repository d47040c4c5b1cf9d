"""Opening a large mesh through the real window: it loads beside the window, which keeps drawing.

The app logs the clock of every frame on screen (the test hooks'
``frames.log``); while ``assets/large.obj`` (49k triangles) is read and
its ARAP system factored in a worker thread, the loop keeps drawing (it
stays awake while a file loads), with no gap over half the time it takes
to open (in the loop's thread, 1.2-2 s, all of it one gap). The frame
that shows the new mesh builds its canvas in the loop's thread (the view's
work, not the load's): it counts in the time to open, not as a gap.
"""

from __future__ import annotations

import time

from tests.support.gui import RunningApp, wait_for

ASSETS_MESH, ASSETS_POSE = "large.obj", "large_pose.txt"
#: The longest gap between two frames while the file loads, at most, as a share of the time it took to load
#: (loading in the loop's thread, one gap is all of it). Not an absolute bound: the ARAP factorization
#: (cholespy) holds Python's lock for about 0.16 s at 49k triangles on an idle machine, and with two
#: CPU-burning processes beside it a frame alone can take 0.5 s here.
LOADING_GAP_SHARE = 0.5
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
        after = [f[0] for f in shown if f[0] > loading[-1]][:1]
        took = after[0] - loading[0]  # from the first frame after the command to the frame showing the mesh
        longest = max(b - a for a, b in zip(loading, loading[1:]))
        print(f"loaded in {took * 1000:.0f} ms, {len(loading)} frames meanwhile, longest gap {longest * 1000:.0f} ms")
        assert longest < LOADING_GAP_SHARE * took, \
            f"a {longest * 1000:.0f} ms gap between frames while it loaded (in {took * 1000:.0f} ms)"
        wait_for(lambda: app.state().get("summaries"), 120, "the new mesh's summaries")

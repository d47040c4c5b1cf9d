"""Hooks for driving the real app from tests and scripts (off unless asked for).

Set ``SHAPEINTERP_TEST_DIR`` to a directory and the app

- writes ``state.json`` there whenever the display changes: the canvas
  rectangle in window pixels, the world-to-canvas transform, mode, t,
  anchor, onion, color, error, ``modified``, ``prompt``, ``recovery_offered`` and more, so a test can compute where a
  vertex is on screen;
- executes the lines of a file ``commands`` put there (then deletes it
  and writes the number of commands done so far to ``ack``; a command
  that opens a file is done once the file, loading in a worker thread, is
  shown or has failed, and the lines after it wait for it):
  ``screenshot PATH``, ``t VALUE``, ``mode linear|arap`` (t kept),
  ``color plain|distortion``, ``measure NAME``, ``onion 0|1``,
  ``open MESH POSE``, ``open_pose POSE``, ``resize W H``, ``anchor K|centroid``, ``export_format FMT``,
  ``open_scene PATH``, ``new_mesh IMAGE``, ``export OUT FORMAT METHOD``, ``key_file POSE``, ``easing NAME``, ``save_scene PATH``,
  ``key NAME``, ``drawing auto|items|raster``, ``zoom FACTOR``, ``frames N``, ``play``, ``loop_mode MODE``,
  ``stall SECONDS`` (one slow frame: the loop's thread sleeps);
- appends a line to ``frames.log`` for every frame drawn: the clock
  (``time.perf_counter``, the system's monotonic clock, which other
  processes share) when it was on screen, t, whether it played, whether
  the frame changed anything, and the pointer in canvas pixels (``-``
  off the canvas), so tests and benchmarks can time what the window
  showed (playback against the clock, input to drawn frame).

The app's loop sleeps while nothing changes: a thread watches for the
commands file and wakes it (:meth:`TestHooks.watch`).

Screenshots use ``dpg.output_frame_buffer``, which writes the PNG a
frame or two later.
"""

from __future__ import annotations

import json
import logging
import os
import shlex
import threading
import time
from pathlib import Path

import dearpygui.dearpygui as dpg

from .canvas import DRAWINGS

__all__ = ["TestHooks", "ENV_VAR"]

ENV_VAR = "SHAPEINTERP_TEST_DIR"
#: Frames drawn after a screenshot command before the frame buffer is read.
SHOT_DELAY_FRAMES = 3
#: Seconds between two looks for the commands file while the app's loop may sleep.
COMMAND_POLL_S = 0.02
LOG = logging.getLogger(__name__)


class TestHooks:
    """Test hooks of one app window.

    Parameters
    ----------
    directory : str or os.PathLike
    """

    __test__ = False  # not a pytest class

    def __init__(self, directory):
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.commands = self.dir / "commands"
        self.ack = self.dir / "ack"
        self.count = 0
        self.done = 0  # commands done (``ack``): one that opens a file, once it is shown or has failed
        self._queue = []  # lines read, not run yet: those after a command that opens a file wait for it
        self._opening = False  # the command run last opens a file, still loading in the background
        self._last = None
        self._shots = []  # [path, frames still to draw] of screenshots asked for
        self._frames = open(self.dir / "frames.log", "a", encoding="utf-8")
        self._stop = threading.Event()
        self._watcher = None

    @classmethod
    def from_env(cls, environ=None):
        """Hooks for ``$SHAPEINTERP_TEST_DIR``, or None when it is not set."""
        value = (os.environ if environ is None else environ).get(ENV_VAR)
        return cls(value) if value else None

    def watch(self, wake):
        """Call ``wake()`` (from a thread of its own) while a commands file waits to be run."""
        def look():
            while not self._stop.wait(COMMAND_POLL_S):
                if self.commands.exists():
                    wake()

        self._watcher = threading.Thread(target=look, name="shapeinterp-test-hooks", daemon=True)
        self._watcher.start()

    def close(self):
        """Stop watching; close the frame log."""
        self._stop.set()
        if self._watcher is not None:
            self._watcher.join(1.0)
        self._frames.close()

    def frame_drawn(self, app, changed):
        """A frame is on screen: one line of ``frames.log``.

        Parameters
        ----------
        app : app.view.App
        changed : bool
            It changed what is drawn.
        """
        st, mouse = app.state, app.mouse.mouse
        where = "-" if mouse is None else f"{mouse[0]:.1f} {mouse[1]:.1f}"
        self._frames.write(f"{time.perf_counter():.6f} {st.playback.t:.6f} {int(st.playback.playing)} "
                           f"{int(changed)} {where}\n")
        self._frames.flush()

    def after_frame(self, app):
        """Write the state file if it changed and run pending commands.

        Parameters
        ----------
        app : app.view.App

        Returns
        -------
        bool
            Commands ran, or a screenshot is on its way (the loop does not sleep meanwhile).
        """
        busy = bool(self._shots)
        for shot in list(self._shots):
            shot[1] -= 1
            if shot[1] <= 0:
                self._shots.remove(shot)
                dpg.output_frame_buffer(file=shot[0])
        self.write_state(app)
        if self.commands.exists():
            lines = self.commands.read_text().splitlines()
            self.commands.unlink()
            self._queue.extend(line for line in lines if line.strip())
        if self._queue or self._opening:
            busy = True
            self._run_queued(app)
        return busy

    def _run_queued(self, app):
        """Run the lines read, in order; a command that opens a file (loading in the background) is done, and
        the next one runs, once the file is shown or has failed, as when files opened in the loop's thread."""
        done = self.done
        if self._opening and app.state.loading is None:
            self._opening = False
            self.done += 1
        while self._queue and not self._opening:
            self._run(app, self._queue.pop(0))
            if app.state.loading is not None:
                self._opening = True
            else:
                self.done += 1
        if self.done != done:
            tmp = self.ack.with_suffix(".tmp")
            tmp.write_text(str(self.done))
            os.replace(tmp, self.ack)

    def write_state(self, app):
        """Write ``state.json`` if the app's snapshot changed (each frame, and as the loop falls asleep)."""
        snapshot = app.snapshot()
        if snapshot != self._last:
            self._last = snapshot
            tmp = self.dir / "state.json.tmp"
            tmp.write_text(json.dumps(snapshot))
            os.replace(tmp, self.dir / "state.json")

    def _run(self, app, line):
        words = shlex.split(line)
        name, args = words[0], words[1:]
        LOG.info("test hook: %s", line.strip())
        state = app.state
        self.count += 1
        if name == "screenshot":
            # output_frame_buffer reads the frame buffer before the next frame is drawn, which after a
            # buffer swap can hold a frame from two frames back: capture once two more frames are drawn
            self._shots.append([args[0], SHOT_DELAY_FRAMES])
        elif name == "t":
            state.playback.set_t(float(args[0]))
        elif name == "mode":
            state.set_mode(args[0], reset=False)
        elif name == "color":
            state.display.set_color(args[0])
        elif name == "measure":
            state.display.set_measure(args[0])
        elif name == "onion":
            state.display.set_onion(args[0] not in ("0", "off", "false"))
        elif name == "open":
            state.load_files(args[0], args[1])
        elif name == "open_pose":
            state.load_pose(args[0])
        elif name == "resize":
            dpg.set_viewport_width(int(args[0]))
            dpg.set_viewport_height(int(args[1]))
        elif name == "anchor":
            state.set_anchor_text(args[0])
        elif name == "new_mesh":
            state.new_mesh_from_image(args[0])
        elif name == "export":  # export OUT FORMAT METHOD: the dialog's job with the app's colours
            state.start_export(state.export_job(args[0], args[1], args[2], state.playback.fps, (200, 200), False))
        elif name == "open_scene":
            state.open_scene(args[0])
        elif name == "key_file":
            state.add_key_from_file(args[0])
        elif name == "easing":
            state.set_key_easing(args[0])
        elif name == "save_scene":
            state.save_scene(args[0])
        elif name == "export_format":
            dpg.set_value(app.export.format, args[0])
            app.export._format_changed(None, args[0])
        elif name == "key":
            state.key_down(args[0])
            state.key_up(args[0])
        elif name == "frames":
            state.playback.set_frames(int(args[0]))
        elif name == "play":
            state.playback.play()
        elif name == "loop_mode":
            state.playback.set_loop_mode(args[0])
        elif name == "stall":  # a frame as slow as opening a large mesh, to see what playing does meanwhile
            time.sleep(float(args[0]))
        elif name == "drawing" and args[0] in DRAWINGS:  # how the canvas draws frames: auto, items or raster
            app.canvas.drawing = args[0]
            app.view_changed()
        elif name == "zoom":  # zoom FACTOR about the canvas's centre, as the mouse wheel does about the cursor
            app.canvas.transform.zoom_at((app.canvas.width / 2, app.canvas.height / 2), float(args[0]))
            app.view_changed()
        else:
            LOG.warning("test hook: unknown command %r", name)

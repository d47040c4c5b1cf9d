"""The timeline: time t in [0, 1], its frames, and playing them back.

:class:`Playback` owns t, the frame count, speed, loop mode and the
ping-pong direction, and advances t by wall time in :meth:`Playback.tick`:
by the clock from the moment playing starts, so a scene of 3 s plays in 3 s
whatever the frames cost (a slow frame is dropped, not stretched). It tells
its owner about every change through one callback. No GUI toolkit here.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from ..core.options import check_choice
from .limits import FRAMES, SPEED

__all__ = ["LOOP_MODES", "Playback"]

LOG = logging.getLogger(__name__)

LOOP_MODES = ("once", "loop", "pingpong")


class Playback:
    """Time, frames and playback of the app's timeline.

    Parameters
    ----------
    frames : int
        Frame count of the timeline (clamped to :data:`app.limits.FRAMES`).
    fps : float
        Frames per second at speed 1.
    on_change : callable, optional
        Called with no arguments after every change.
    on_notice : callable, optional
        Called with a message when a request was changed to fit the limits
        (e.g. 1 frame became 2).
    clock : callable
        Seconds of a monotonic clock (:func:`time.perf_counter`; tests pass a fake).

    Attributes
    ----------
    t : float
        In [0, 1].
    frames : int
    fps : float
    playing : bool
    loop_mode : {"once", "loop", "pingpong"}
    direction : {1, -1}
        Ping-pong direction.
    speed : float
        Playback speed multiplier.
    started : float or None
        The clock when playing last started (or resumed).
    ended : float or None
        The clock when a one-shot playback reached t = 1 (the tick that got there).
    """

    def __init__(self, frames=100, fps=30.0, on_change=None, on_notice=None, clock=time.perf_counter):
        self.frames = FRAMES.clamp(frames)
        self.fps = float(fps)
        self.t = 0.0
        self.playing = False
        self.held = False  # the timeline is being dragged: playing leaves t to the drag
        self.loop_mode = "loop"
        self.direction = 1
        self.speed = 1.0
        self.clock = clock
        self.started = self.ended = None
        self._ticked = None  # the clock at the last tick while playing (None: not playing)
        self._on_change = on_change or (lambda: None)
        self._on_notice = on_notice or (lambda message: None)

    def _changed(self):
        self._on_change()

    # ------------------------------------------------------------------ time and frames

    def set_t(self, t):
        """Set the time, clamped to [0, 1] (scrubbing).

        Parameters
        ----------
        t : float
        """
        t = float(np.clip(float(t), 0.0, 1.0))
        if t != self.t:
            self.t = t
            self._changed()

    def reset_t(self):
        """R: t = 0, playing forward."""
        self.t = 0.0
        self.direction = 1
        LOG.info("t reset to 0")
        self._changed()

    @property
    def frame_index(self):
        """int : the timeline frame nearest to t, in 0..frames-1."""
        return int(round(self.t * (self.frames - 1)))

    def set_frame(self, index):
        """Jump to timeline frame ``index`` (clamped)."""
        index = int(np.clip(int(index), 0, self.frames - 1))
        self.set_t(index / (self.frames - 1))

    def hold(self, held):
        """The timeline is grabbed (``held``) or let go: while held, playing does not move t, the drag does;
        let go, playing goes on from where it was dropped (scrubbing while playing, as video editors do).

        Parameters
        ----------
        held : bool
        """
        held = bool(held)
        if held != self.held:
            self.held = held
            self._ticked = self.clock() if self.playing else None  # the time held is not played
            LOG.debug("timeline %s", "held" if held else "let go")

    def step(self, delta):
        """Left / Right: move ``delta`` frames from the nearest frame; pauses playback."""
        if self.playing:
            self.pause()
        self.set_frame(self.frame_index + int(delta))

    def go_start(self):
        """Home: t = 0."""
        self.set_t(0.0)

    def go_end(self):
        """End: t = 1."""
        self.set_t(1.0)

    def set_frames(self, frames):
        """Set the frame count (clamped to :data:`app.limits.FRAMES`); t is kept.

        Parameters
        ----------
        frames : int
        """
        self.frames = FRAMES.clamp(frames)
        if self.frames != frames:
            self._on_notice(f"frames must be {FRAMES.describe()}: {frames} became {self.frames}")
        self._changed()

    # ------------------------------------------------------------------ playing

    def play(self):
        """Start playback (from 0 if a one-shot playback had ended at 1)."""
        if self.loop_mode == "once" and self.t >= 1.0:
            self.t = 0.0
        self.playing = True
        self.started = self._ticked = self.clock()
        self.ended = None
        LOG.info("play")
        self._changed()

    def pause(self):
        """Stop playback."""
        self.playing = False
        self._ticked = None
        LOG.info("pause at t=%.3f", self.t)
        self._changed()

    def toggle_play(self):
        """Space: play / pause."""
        if self.playing:
            self.pause()
        else:
            self.play()

    def set_loop_mode(self, mode):
        """Set the playback mode: "once", "loop" or "pingpong"."""
        self.loop_mode = check_choice("loop mode", mode, LOOP_MODES)
        if mode != "pingpong":
            self.direction = 1
        LOG.info("playback %s", mode)
        self._changed()

    def next_loop_mode(self):
        """L: cycle once -> loop -> ping-pong."""
        self.set_loop_mode(LOOP_MODES[(LOOP_MODES.index(self.loop_mode) + 1) % len(LOOP_MODES)])

    @property
    def effective_fps(self):
        """float : timeline frames per second at the current speed."""
        return self.speed * self.fps

    def set_speed(self, speed):
        """Set the playback speed multiplier (clamped to :data:`app.limits.SPEED`)."""
        self.speed = SPEED.clamp(speed)
        LOG.info("speed %.2gx", self.speed)
        self._changed()

    def faster(self):
        """]: double the speed."""
        self.set_speed(self.speed * 2)

    def slower(self):
        """[: halve the speed."""
        self.set_speed(self.speed / 2)

    def tick(self, dt=None):
        """Advance playback by ``dt`` seconds of wall time, or (``dt`` None) to the clock's now.

        At speed 1, one timeline frame lasts ``1 / fps`` seconds. Ticked by the
        clock, the first tick after :meth:`play` counts from the moment play
        started, and none is clamped: t follows the clock.

        Parameters
        ----------
        dt : float, optional

        Returns
        -------
        bool
            True if t changed.
        """
        if dt is None:
            now = self.clock()
            dt, self._ticked = (0.0 if self._ticked is None else now - self._ticked), now
        if not self.playing or self.held or dt <= 0:
            return False
        t = self.t + self.direction * self.speed * self.fps * float(dt) / (self.frames - 1)
        if self.loop_mode == "once":
            if t >= 1.0:
                t, self.playing, self._ticked = 1.0, False, None
                self.ended = self.clock()
                LOG.info("playback ended")
        elif self.loop_mode == "loop":
            t = t % 1.0 if t > 1.0 else t
        else:
            while t > 1.0 or t < 0.0:
                t = 2.0 - t if t > 1.0 else -t
                self.direction = -self.direction
        self.t = float(t)
        self._changed()
        return True

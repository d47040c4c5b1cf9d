"""The pace of the app's main loop: Dear PyGui's callbacks run in it, it rests and sleeps while idle.

:class:`Pacer` decides after each frame whether the loop goes on at once
(something changed, plays, is dragged or computed), rests a moment (it is
settling after a change) or sleeps until input, a wake-up or the next
deadline (:class:`app.gui.waker.Waker`). :func:`run_callbacks` runs the
callbacks Dear PyGui queued while drawing (the app manages them itself,
``configure_app(manual_callback_management=True)``), so each runs in the
loop, between two frames, and the loop knows that something happened.
:class:`FrameTimer` keeps the statistics of the frames' Python work.
"""

from __future__ import annotations

import inspect
import logging
from collections import deque

import numpy as np

import dearpygui.dearpygui as dpg

from ..limits import IDLE_REST_S, IDLE_SETTLE_FRAMES, IDLE_SLEEP_MAX_S

__all__ = ["FrameTimer", "Pacer", "run_callbacks"]

LOG = logging.getLogger(__name__)


class FrameTimer:
    """Rolling statistics of the Python-side work per frame.

    Parameters
    ----------
    window : int
        Number of recent frames averaged.
    log_every : int
        Log the statistics at info level every this many frames (0: never).
    """

    def __init__(self, window=120, log_every=300):
        self._ms = deque(maxlen=window)
        self.log_every = int(log_every)
        self.count = 0

    def add(self, ms):
        """Record one frame's work in milliseconds; logs every ``log_every`` frames."""
        self._ms.append(float(ms))
        self.count += 1
        if self.log_every and self.count % self.log_every == 0:
            LOG.info("frame time: %s", self.summary())

    @property
    def mean(self):
        """float : mean milliseconds over the window (0 if empty)."""
        return float(np.mean(self._ms)) if self._ms else 0.0

    @property
    def worst(self):
        """float : largest milliseconds in the window (0 if empty)."""
        return float(np.max(self._ms)) if self._ms else 0.0

    def summary(self):
        """str : e.g. ``"1.9 ms mean, 3.1 ms max over 120 frames"``."""
        return f"{self.mean:.1f} ms mean, {self.worst:.1f} ms max over {len(self._ms)} frames"


def _arg_count(callback):
    """How many of (sender, app_data, user_data) ``callback`` takes, counted as Dear PyGui counts them."""
    code = getattr(callback, "__code__", None)
    if code is None:
        try:
            return len(inspect.signature(callback).parameters)
        except (TypeError, ValueError):
            return 0
    return code.co_argcount - (1 if inspect.ismethod(callback) else 0)


def run_callbacks():
    """Run the callbacks Dear PyGui queued since the last call, in order; returns how many were queued.

    A callback that raises is logged and the others still run (as in
    Dear PyGui's own callback thread).
    """
    jobs = dpg.get_callback_queue()
    if not jobs:
        return 0
    for job in jobs:
        callback = job[0]
        if callback is None:  # a widget without a callback, or one deleted meanwhile
            continue
        try:
            callback(*job[1:1 + max(_arg_count(callback), 0)])
        except Exception:  # noqa: BLE001  (as Dear PyGui does: say it, go on)
            LOG.exception("callback %r failed", callback)
    return len(jobs)


class Pacer:
    """After each frame: go on, rest, or sleep until something happens.

    Parameters
    ----------
    waker : app.gui.waker.Waker
    settle : int
        Quiet frames (nothing changed, nothing busy) drawn, resting, before sleeping.
    rest, longest : float
        Seconds of a rest at most, and of a sleep at most.
    on_sleep : callable, optional
        Called with no arguments as a sleep begins (the test hooks write their state).

    Attributes
    ----------
    quiet : int
        Quiet frames in a row.
    sleeps : int
        Sleeps begun (waits longer than a rest).
    asleep : bool
        A sleep is going on.
    """

    def __init__(self, waker, settle=IDLE_SETTLE_FRAMES, rest=IDLE_REST_S, longest=IDLE_SLEEP_MAX_S,
                 on_sleep=None):
        self.waker = waker
        self.settle, self.rest, self.longest = int(settle), float(rest), float(longest)
        self.on_sleep = on_sleep or (lambda: None)
        self.quiet = 0
        self.sleeps = 0
        self.asleep = False

    def after_frame(self, quiet, due=None):
        """Pause the loop as the frame just drawn allows.

        Parameters
        ----------
        quiet : bool
            Nothing changed in it, and nothing plays, moves or runs.
        due : float or None
            Seconds until something is due without input (an autosave).

        Returns
        -------
        float
            Seconds paused.
        """
        self.quiet = self.quiet + 1 if quiet else 0
        if not self.quiet:
            return 0.0
        if self.quiet <= self.settle or not self.waker.blocking:
            timeout = self.rest
            slept = self.waker.wait(timeout)
        else:
            timeout = self.longest if due is None else min(max(float(due), 0.0), self.longest)
            self.sleeps += 1
            self.asleep = True
            self.on_sleep()
            try:
                slept = self.waker.wait(timeout)
            finally:
                self.asleep = False
        if self.waker.woken or slept < timeout * 0.99:
            # input or a wake-up: settle again (Dear PyGui takes a press and its release in two frames, so
            # the release of a click that came now is handled in the next frame, which must not sleep first)
            self.quiet = 0
        return slept

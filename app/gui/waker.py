"""Letting the app's loop sleep until something happens, and waking it from any thread.

While nothing changes the loop need not draw: :meth:`Waker.wait` blocks
in GLFW's ``glfwWaitEventsTimeout`` (the windowing library Dear PyGui is
built on, linked into its extension module) until the window gets input,
another thread calls :meth:`Waker.wake` (GLFW's thread-safe
``glfwPostEmptyEvent``), or the timeout passes. The events it takes are
handed to Dear PyGui's input queue as its own polling would, so the next
``render_dearpygui_frame`` shows them.

Dear PyGui's own ``configure_app(wait_for_input=True)`` is not used: it
waits at the start of ``render_dearpygui_frame``, before drawing what the
app has just changed (a change made without input, by a test command or a
finished task, would not show until the next event), and has no timeout
(an autosave due in 10 s would wait for input too).

Where the extension module does not export those functions, or
``SHAPEINTERP_NO_WAIT`` is set (to measure the loop without it), the
waker falls back to resting: :meth:`Waker.wait` sleeps at most
:data:`app.limits.IDLE_REST_S`.
"""

from __future__ import annotations

import ctypes
import logging
import os
import threading
import time

from ..limits import IDLE_REST_S

__all__ = ["Waker", "NO_WAIT_VAR", "glfw_library"]

#: Set (to anything but empty) to keep the loop resting instead of sleeping until input (benchmarks).
NO_WAIT_VAR = "SHAPEINTERP_NO_WAIT"
LOG = logging.getLogger(__name__)


def glfw_library():
    """str : the shared library that holds the GLFW Dear PyGui runs on (its extension module, which links it in;
    :class:`Waker` and :class:`app.gui.pointer.LivePointer` open it with ctypes)."""
    from dearpygui import _dearpygui

    return _dearpygui.__file__


class Waker:
    """Sleep until input, a wake-up or a timeout; wake up from any thread.

    Parameters
    ----------
    library : str or os.PathLike or None
        The shared library exporting ``glfwWaitEventsTimeout`` and
        ``glfwPostEmptyEvent`` (Dear PyGui's extension module); None: rest
        only.

    Attributes
    ----------
    blocking : bool
        Waits end on input or :meth:`wake` (else they are rests of at most
        :data:`app.limits.IDLE_REST_S`).
    waits, wakes : int
        Waits begun, and those ended by :meth:`wake`.
    woken : bool
        The last wait ended by :meth:`wake` (not by input or its timeout).
    """

    def __init__(self, library=None):
        self._wait_fn = self._post_fn = None
        self._flag = threading.Event()
        self._open = False  # wakes reach GLFW only between start() and stop()
        self._lock = threading.Lock()
        self.waits = self.wakes = 0
        self.woken = False
        if library is not None:
            try:
                lib = ctypes.CDLL(os.fspath(library))  # the module already loaded: the same GLFW state
                self._wait_fn, self._post_fn = lib.glfwWaitEventsTimeout, lib.glfwPostEmptyEvent
            except (OSError, AttributeError) as exc:
                LOG.info("no waiting for input (%s): the loop rests between frames instead", exc)
                self._wait_fn = self._post_fn = None
            else:
                self._wait_fn.argtypes, self._wait_fn.restype = [ctypes.c_double], None
                self._post_fn.argtypes, self._post_fn.restype = [], None

    @classmethod
    def for_dearpygui(cls, environ=None):
        """The waker of Dear PyGui's GLFW, or a resting one (see the module's notes)."""
        if (os.environ if environ is None else environ).get(NO_WAIT_VAR):
            return cls(None)
        return cls(glfw_library())

    @property
    def blocking(self):
        return self._wait_fn is not None

    def start(self):
        """The window is open (GLFW initialised): waits may block and wakes may be posted."""
        with self._lock:
            self._open = True

    def stop(self):
        """The window is closing: later wakes are dropped (GLFW is about to end)."""
        with self._lock:
            self._open = False

    def wake(self):
        """End the current or next wait soon; callable from any thread."""
        self._flag.set()
        with self._lock:
            if self._open and self._post_fn is not None:
                self._post_fn()

    def wait(self, timeout):
        """Sleep until input, :meth:`wake` or ``timeout`` seconds (main thread only).

        Parameters
        ----------
        timeout : float
            Seconds at most (a resting waker: at most :data:`app.limits.IDLE_REST_S`).

        Returns
        -------
        float
            Seconds slept.
        """
        start = time.perf_counter()
        self.waits += 1
        timeout = max(float(timeout), 0.0)
        if self._flag.is_set():  # woken while drawing: no sleep
            slept = 0.0
        elif self._wait_fn is not None and self._open:
            self._wait_fn(timeout)  # ctypes lets other threads run meanwhile
            slept = time.perf_counter() - start
        else:
            self._flag.wait(min(timeout, IDLE_REST_S))
            slept = time.perf_counter() - start
        self.woken = self._flag.is_set()
        if self.woken:
            self.wakes += 1
            self._flag.clear()
        return slept

"""Work the app runs beside its window: exports and the distortion summary over t.

Both run in a daemon worker thread (or at once, for tests) and are polled
by the view; neither touches the GUI toolkit.
"""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core import ShapeInterpError

__all__ = ["ExportTask", "SummaryTask", "summary_samples", "SUMMARY_BUDGET"]

LOG = logging.getLogger(__name__)

#: Work budget (triangles x samples) for one distortion summary.
SUMMARY_BUDGET = 3_000_000


def summary_samples(n_faces, budget=SUMMARY_BUDGET):
    """Number of times sampled for a distortion summary of a mesh.

    Parameters
    ----------
    n_faces : int
    budget : int
        Triangles times samples allowed.

    Returns
    -------
    int
        101 for small meshes, fewer (at least 11) for large ones.
    """
    return int(np.clip(budget // max(int(n_faces), 1), 11, 101))


@dataclass
class ExportTask:
    """One export running in a worker thread, polled by the view.

    Parameters
    ----------
    job : object
        An ``app.export.ExportJob``.
    exporter : callable
        ``exporter(job, progress=None, cancelled=None) -> pathlib.Path``
        (``app.export.export_animation``).
    cancelled_type : type, optional
        Exception the exporter raises when cancelled.
    """

    job: object
    exporter: object
    cancelled_type: type | None = None
    done: int = 0
    total: int = 0
    result: Path | None = None
    error: str | None = None
    was_cancelled: bool = False
    logged: bool = False
    _cancel: threading.Event = field(default_factory=threading.Event, repr=False)
    _thread: threading.Thread | None = field(default=None, repr=False)

    def start(self):
        """Start the worker thread."""
        self._thread = threading.Thread(target=self._run, name="shapeinterp-export", daemon=True)
        self._thread.start()
        return self

    def _progress(self, done, total):
        self.done, self.total = int(done), int(total)

    def _run(self):
        try:
            self.result = Path(self.exporter(self.job, progress=self._progress, cancelled=self._cancel.is_set))
        except Exception as exc:  # noqa: BLE001  (any failure is shown to the user)
            if self.cancelled_type is not None and isinstance(exc, self.cancelled_type):
                self.was_cancelled = True
            else:
                self.error = str(exc) or type(exc).__name__

    def cancel(self):
        """Ask the exporter to stop at the next frame."""
        self._cancel.set()

    def wait(self, timeout=None):
        """Wait for the worker; True if it finished."""
        if self._thread is not None:
            self._thread.join(timeout)
        return not self.running

    @property
    def running(self):
        """bool : the worker is still running."""
        return self._thread is not None and self._thread.is_alive()

    @property
    def fraction(self):
        """float : progress in [0, 1]."""
        return self.done / self.total if self.total else 0.0

    def message(self):
        """str : one line for the dialog."""
        if self.running:
            return f"exporting frame {self.done} of {self.total or '?'}"
        if self.was_cancelled:
            return "export cancelled; no file written"
        if self.error:
            return f"export failed: {self.error}"
        return f"exported {self.result}"


class SummaryTask:
    """Both methods' distortion summaries over t, computed in the background.

    A new :meth:`start` supersedes a computation still running: its result
    is dropped when it arrives.

    Parameters
    ----------
    background : bool
        Compute in a worker thread (the app) or at once (tests).
    on_done : callable, optional
        Called with no arguments when a current result arrives.
    """

    def __init__(self, background=False, on_done=None):
        self.background = bool(background)
        self._on_done = on_done or (lambda: None)
        self._result = None
        self._generation = 0
        self._lock = threading.Lock()
        self._ready = threading.Condition(self._lock)

    def start(self, interpolators, samples):
        """(Re)compute the summaries.

        Parameters
        ----------
        interpolators : dict of str to interpolator
            Method name -> interpolator with ``distortion_summary(samples)``.
        samples : int
        """
        with self._lock:
            self._generation += 1
            self._result = None
            generation = self._generation
        if self.background:
            threading.Thread(target=self._compute, args=(generation, dict(interpolators), samples),
                             name="shapeinterp-summary", daemon=True).start()
        else:
            self._compute(generation, interpolators, samples)

    def _compute(self, generation, interpolators, samples):
        try:
            result = {method: interp.distortion_summary(samples) for method, interp in interpolators.items()}
        except ShapeInterpError as exc:
            LOG.error("distortion summary failed: %s", exc)
            return
        with self._lock:
            if generation != self._generation:
                return
            self._result = result
            self._ready.notify_all()
        self._on_done()

    def result(self, wait=0.0):
        """The summaries, or None while they are being computed.

        Parameters
        ----------
        wait : float
            Seconds to wait for a background computation.

        Returns
        -------
        dict of str to core.DistortionSummary or None
        """
        with self._lock:
            if self._result is None and wait > 0:
                self._ready.wait_for(lambda: self._result is not None, timeout=wait)
            return self._result

"""Work the app runs beside its window: exports and the distortion summary over t.

Both run in a daemon worker thread (or at once, for tests) and are polled
by the view; neither touches the GUI toolkit.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..core import DistortionSummary, ShapeInterpError
from ..core.distortion import summarize
from .colors import COLORS, ColorScale, frame_extents

__all__ = ["ExportTask", "SummaryTask", "SummaryProgress", "coarse_to_fine", "summary_samples", "SUMMARY_BUDGET"]

LOG = logging.getLogger(__name__)

#: Work budget (triangles x samples) for one distortion summary.
SUMMARY_BUDGET = 3_000_000


def summary_samples(n_faces: int, budget: int = SUMMARY_BUDGET) -> int:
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

    job: Any
    exporter: Callable[..., Any]
    cancelled_type: type | None = None
    done: int = 0
    total: int = 0
    stage: str = "drawing"
    result: Path | None = None
    error: str | None = None
    was_cancelled: bool = False
    logged: bool = False
    _cancel: threading.Event = field(default_factory=threading.Event, repr=False)
    _thread: threading.Thread | None = field(default=None, repr=False)

    def start(self) -> ExportTask:
        """Start the worker thread."""
        self._thread = threading.Thread(target=self._run, name="shapeinterp-export", daemon=True)
        self._thread.start()
        return self

    def _run(self) -> None:
        try:
            self.result = Path(self.exporter(self.job, progress=_Progress(self), cancelled=self._cancel.is_set))
        except Exception as exc:  # noqa: BLE001  (any failure is shown to the user)
            if self.cancelled_type is not None and isinstance(exc, self.cancelled_type):
                self.was_cancelled = True
            else:
                self.error = str(exc) or type(exc).__name__

    def cancel(self) -> None:
        """Ask the exporter to stop at the next frame."""
        self._cancel.set()

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for the worker; True if it finished."""
        if self._thread is not None:
            self._thread.join(timeout)
        return not self.running

    @property
    def running(self) -> bool:
        """bool : the worker is still running."""
        return self._thread is not None and self._thread.is_alive()

    @property
    def fraction(self) -> float:
        """float : progress in [0, 1]."""
        return self.done / self.total if self.total else 0.0

    def message(self) -> str:
        """str : one line for the dialog."""
        if self.running and self.stage == "encoding":
            return f"encoding the {str(getattr(self.job, 'format', '')).upper()} ({self.total} frames drawn)..."
        if self.running:
            return f"drawing frame {self.done} of {self.total or '?'}"
        if self.was_cancelled:
            return "export cancelled; no file written"
        if self.error:
            return f"export failed: {self.error}"
        return f"exported {self.result}"


class _Progress:
    """The exporter's progress callback for a task: ``(done, total)`` per frame, then ``stage("encoding")``."""

    def __init__(self, task: ExportTask) -> None:
        self._task = task

    def __call__(self, done: int, total: int) -> None:
        self._task.done, self._task.total = int(done), int(total)

    def stage(self, name: str) -> None:
        self._task.stage = str(name)


def coarse_to_fine(n: int) -> list[list[int]]:
    """Indices 0..n-1 in rounds that halve the spacing: the ends, the middle, the quarters, ...

    Parameters
    ----------
    n : int

    Returns
    -------
    list of list of int
        The rounds; together every index once.

    Examples
    --------
    >>> coarse_to_fine(5)
    [[0, 4], [2], [1, 3]]
    """
    stride = 1
    while stride * 2 <= max(n - 1, 1):
        stride *= 2
    rounds, seen = [], set()
    while stride >= 1:
        batch = [i for i in range(0, n, stride) if i not in seen]
        if n - 1 not in seen and n - 1 not in batch:
            batch.append(n - 1)
        seen.update(batch)
        if batch:
            rounds.append(sorted(batch))
        stride //= 2
    return rounds


@dataclass(frozen=True)
class SummaryProgress:
    """The distortion summaries computed so far.

    Attributes
    ----------
    summaries : dict of str to core.DistortionSummary
        Per method, over the times sampled so far (in order of t).
    done, total : int
        Times sampled so far and in all, per method.
    extents, peaks : dict of str to (k,) float64 array
        Per colour (:data:`app.colors.COLORS` but plain), each sample's
        :func:`app.colors.measure_extent` at :data:`app.colors.COLOR_PERCENTILE`
        and at 100, over both methods.
    """

    summaries: dict[str, DistortionSummary]
    done: int
    total: int
    extents: dict[str, np.ndarray]
    peaks: dict[str, np.ndarray]

    @property
    def complete(self) -> bool:
        """bool : every time has been sampled."""
        return self.done >= self.total

    def scale(self, color: str) -> ColorScale:
        """The colour scale fitted to every sample so far (:meth:`app.colors.ColorScale.fitted`)."""
        if color == "plain":
            return ColorScale("plain")
        return ColorScale.fitted(color, self.extents[color], self.peaks[color])


class SummaryTask:
    """Both methods' distortion summaries over t, computed in the background.

    The times are sampled coarse to fine (:func:`coarse_to_fine`), so the
    curves cover all of t early and fill in; :meth:`progress` shows them
    as they come. A new :meth:`start` supersedes a computation still
    running: its results are dropped.

    Parameters
    ----------
    background : bool
        Compute in a worker thread (the app), or in the caller's thread when
        first asked for (:meth:`progress`, :meth:`result`; tests and scripts).
    on_done : callable, optional
        Called with no arguments after each round of samples.
    """

    def __init__(self, background: bool = False, on_done: Callable[[], object] | None = None) -> None:
        self.background = bool(background)
        self._on_done = on_done or (lambda: None)
        self._samples: dict[str, dict[int, DistortionSummary]] = {}  # method -> {t index: one-sample summary}
        # (extent per colour, peak per colour) per sample and method
        self._extents: list[tuple[dict[str, float], dict[str, float]]] = []
        self._progress: SummaryProgress | None = None
        self._total = 0
        self._generation = 0
        self._lock = threading.Lock()
        self._ready = threading.Condition(self._lock)
        self._pending: tuple[int, Mapping[str, Any], int, tuple[float, float]] | None = None  # not computed yet

    def start(self, interpolators: Mapping[str, Any], samples: int, span: tuple[float, float] = (0.0, 1.0)) -> None:
        """(Re)compute the summaries.

        Parameters
        ----------
        interpolators : dict of str to interpolator
            Method name -> interpolator with ``at(t)`` and ``distortion(X, t)``.
        samples : int
            Equally spaced times over ``span``.
        span : (float, float)
            The first and last time (a sequence's first and last key).
        """
        with self._lock:
            self._generation += 1
            self._samples = {method: {} for method in interpolators}
            self._extents, self._progress, self._total = [], None, int(samples)
            generation = self._generation
        if self.background:
            self._pending = None
            threading.Thread(target=self._compute, args=(generation, dict(interpolators), int(samples), span),
                             name="shapeinterp-summary", daemon=True).start()
        else:  # computed when first asked for: a state nobody asks never pays for it
            self._pending = (generation, dict(interpolators), int(samples), span)

    def _catch_up(self) -> None:
        """Compute a summary left for when it is asked for (not in the background)."""
        pending, self._pending = self._pending, None
        if pending is not None:
            self._compute(*pending)

    def _compute(self, generation: int, interpolators: Mapping[str, Any], samples: int,
                 span: tuple[float, float]) -> None:
        ts = np.linspace(float(span[0]), float(span[1]), samples)
        colors = [c for c in COLORS if c != "plain"]
        for batch in coarse_to_fine(samples):
            rows = []
            try:
                for i in batch:
                    for method, interp in interpolators.items():
                        t = float(ts[i])
                        d = interp.distortion(interp.at(t), t)
                        pairs = {c: frame_extents(c, d) for c in colors}
                        rows.append((method, i, t, summarize([(t, d)]),
                                     ({c: p[0] for c, p in pairs.items()}, {c: p[1] for c, p in pairs.items()})))
            except ShapeInterpError as exc:
                LOG.error("distortion summary failed: %s", exc)
                return
            with self._lock:
                if generation != self._generation:
                    return
                for method, i, t, one, extents in rows:
                    self._samples[method][i] = one
                    self._extents.append(extents)
                self._progress = None
                self._ready.notify_all()
            self._on_done()

    def progress(self) -> SummaryProgress | None:
        """The summaries so far, or None before the first round.

        Returns
        -------
        SummaryProgress or None
        """
        self._catch_up()
        with self._lock:
            if self._progress is None and self._extents:
                self._progress = self._snapshot()
            return self._progress

    def _snapshot(self) -> SummaryProgress:
        summaries = {method: _joined([done[i] for i in sorted(done)]) for method, done in self._samples.items()}
        colors = self._extents[0][0].keys()
        return SummaryProgress(
            summaries, min(len(done) for done in self._samples.values()), self._total,
            {c: np.array([e[0][c] for e in self._extents]) for c in colors},
            {c: np.array([e[1][c] for e in self._extents]) for c in colors},
        )

    def result(self, wait: float = 0.0) -> dict[str, DistortionSummary] | None:
        """The complete summaries, or None while they are being computed.

        Parameters
        ----------
        wait : float
            Seconds to wait for a background computation.

        Returns
        -------
        dict of str to core.DistortionSummary or None
        """
        def complete() -> bool:
            return all(len(done) >= self._total for done in self._samples.values()) and bool(self._samples)

        self._catch_up()
        with self._lock:
            if not complete() and wait > 0:
                self._ready.wait_for(complete, timeout=wait)
            if not complete():
                return None
            if self._progress is None:
                self._progress = self._snapshot()
            return self._progress.summaries


def _joined(parts: Sequence[DistortionSummary]) -> DistortionSummary:
    """One DistortionSummary from one-sample summaries in order of t."""
    return DistortionSummary(
        np.concatenate([p.t for p in parts]),
        {k: np.concatenate([p.max[k] for p in parts]) for k in parts[0].max},
        {k: np.concatenate([p.mean[k] for p in parts]) for k in parts[0].mean},
        np.concatenate([p.inverted for p in parts]),
    )

"""Running an export: the interpolators, the frames, the pictures, then the writer.

Shared by the command line and the app.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ...core import METHOD_LABELS, METHODS, ARAPInterpolator, LinearInterpolator
from ..render import ColorScale, FrameRenderer, Panel, bounds_of, measure_extent
from .job import IMAGE_FORMATS, ExportCancelled, ExportOptionError, frame_times, target_path, validate_job
from .writers import WRITERS

__all__ = ["export_animation", "make_interpolator", "COLOR_PERCENTILE"]

#: The color scale covers this percentile of each frame's values (outliers saturate).
COLOR_PERCENTILE = 99.0


def make_interpolator(mesh, Q, method="arap", anchor=None, weights="uniform"):
    """Build the interpolator of a method.

    Parameters
    ----------
    mesh : core.Mesh
    Q : (n, 2) array_like
    method : {"arap", "linear"}
    anchor : int, "centroid", tuple of int or None
        None: the core's default anchor.
    weights : {"uniform", "area"}

    Returns
    -------
    core.LinearInterpolator or core.ARAPInterpolator
        Both with faces, so distortion can be measured.

    Raises
    ------
    ExportOptionError
        An unknown method.
    core.AnchorError
        An anchor that is not a vertex of a triangle or "centroid".
    """
    if method == "linear":
        return LinearInterpolator(mesh.vertices, Q, mesh.faces)
    if method != "arap":
        raise ExportOptionError("method", f"expected one of {', '.join(METHODS)}, got {method!r}")
    return ARAPInterpolator(mesh.vertices, Q, mesh.faces, anchor=anchor, weights=weights)


class _Steps:
    """Progress reports and cancellation checks between frames."""

    def __init__(self, total, progress, cancelled):
        self.total, self.done = total, 0
        self._progress, self._cancelled = progress, cancelled

    def check(self):
        """Raise :class:`ExportCancelled` if the caller asked to stop."""
        if self._cancelled is not None and self._cancelled():
            raise ExportCancelled("export cancelled")

    def step(self):
        """Count one finished frame."""
        self.done += 1
        if self._progress is not None:
            self._progress(self.done, self.total)
        self.check()


def export_animation(job, progress=None, cancelled=None):
    """Write the frames of an interpolation as ``job`` describes.

    Parameters
    ----------
    job : ExportJob
    progress : callable, optional
        ``progress(done, total)``, called after each frame.
    cancelled : callable, optional
        ``cancelled() -> bool``, polled between frames.

    Returns
    -------
    pathlib.Path
        The file or directory written.

    Raises
    ------
    ExportOptionError, app.atomic.OutputError
        A bad job, found before any work.
    ExportCancelled
        ``cancelled()`` returned True; nothing was written.
    """
    validate_job(job)
    steps = _Steps(job.frames, progress, cancelled)
    steps.check()
    methods = METHODS if job.side_by_side and job.format in IMAGE_FORMATS else (job.method,)
    interps = [make_interpolator(job.mesh, job.Q, m, job.anchor, job.weights) for m in methods]
    arap = [i for i in interps if i.method == "arap"]
    if arap:  # the anchor as run, for the files that record it
        job = dataclasses.replace(job, anchor=arap[0].anchor)
    target = target_path(job)
    if job.format in IMAGE_FORMATS:
        renderer = _renderer(job, interps, steps)
        images = (renderer.render(panels, t) for t, panels in _panels(interps, frame_times(job.frames)))
        WRITERS[job.format](target, images, job, steps)
    else:
        frames = ((float(t), interps[0].at(t)) for t in frame_times(job.frames))
        WRITERS[job.format](target, frames, job, steps)
    return target


def _panels(interps, times):
    """Yield ``(t, [Panel, ...])`` for each time, one panel per interpolator."""
    for t in times:
        panels = []
        for interp in interps:
            X = interp.at(t)
            panels.append(Panel(X, METHOD_LABELS[interp.method], interp.distortion(X, t)))
        yield float(t), panels


def _renderer(job, interps, steps):
    """A renderer whose view and color scale fit every frame of the job."""
    P, Q = job.mesh.vertices, np.asarray(job.Q, dtype=np.float64)
    box = bounds_of([P, Q])
    extent, peak, inverted = 0.0, 0.0, False
    for _, panels in _panels(interps, frame_times(job.frames)):
        box = bounds_of([box[:2][None], box[2:][None]] + [p.vertices for p in panels])
        for p in panels:
            extent = max(extent, measure_extent(job.color, p.distortion, COLOR_PERCENTILE))
            peak = max(peak, measure_extent(job.color, p.distortion))
            inverted = inverted or bool(p.distortion.inverted.any())
        steps.check()
    size = tuple(int(v) for v in job.size)
    scale = ColorScale(job.color, extent, clipped=peak > extent * (1 + 1e-9))
    return FrameRenderer(
        job.mesh.faces, box, size, panels=len(interps), scale=scale,
        outlines=(P, Q) if job.onion else (), legend=job.color != "plain" or inverted,
    )



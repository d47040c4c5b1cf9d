"""Running an export: the interpolators, the frames, the pictures, then the writer.

Shared by the command line and the app.
"""

from __future__ import annotations

import dataclasses
import math
from contextlib import closing

import numpy as np

from ...core import METHODS, ARAPInterpolator, LinearInterpolator, OptionError
from ...core.keyframes import frame_count
from ...core.options import check_choice
from ..atomic import atomic_file
from ..colors import ColorScale, frame_extents
from ..ghosts import ghost_indices, ghost_reach
from ..limits import FRAMES
from ..render import FrameRenderer, bounds_of, contact_sheet
from .blocks import frame_stream
from .gltf import write_gltf
from .job import (IMAGE_FORMATS, TRANSPARENT_FORMATS, ExportCancelled, ExportOptionError, frame_times, target_path,
                  too_many_frames, validate_job)
from .sprites import check_sprite_sheet
from .writers import WRITERS

__all__ = ["export_animation", "make_interpolator"]



#: The formats written after the last frame (a stage of its own in the progress: "encoding").
ENCODED = ("gif", "mp4", "apng", "webm", "sprites")


def make_interpolator(mesh, Q, method="arap", anchor=None, weights="uniform", turns=0):
    """Build the interpolator of a method.

    Parameters
    ----------
    mesh : core.Mesh
    Q : (n, 2) array_like
    method : {"arap", "linear"}
    anchor : int, "centroid", tuple of int or None
        None: the core's default anchor.
    weights : {"uniform", "area"}
    turns : int
        Extra whole turns of the rotation (the core's ``turns``).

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
    try:
        check_choice("method", method, METHODS)
    except OptionError as exc:
        raise ExportOptionError("method", str(exc)) from None
    if method == "linear":
        return LinearInterpolator(mesh.vertices, Q, mesh.faces, turns=turns)
    return ARAPInterpolator(mesh.vertices, Q, mesh.faces, anchor=anchor, weights=weights, turns=turns)


class _Steps:
    """Progress reports and cancellation checks between frames."""

    def __init__(self, total, progress, cancelled, stage=None, encodes=False):
        self.total, self.done = total, 0
        self._progress, self._cancelled = progress, cancelled
        self._stage = stage if encodes else None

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
        if self.done == self.total and self._stage is not None:
            self._stage("encoding")


def export_animation(job, progress=None, cancelled=None, blocked=True):
    """Write the frames of an interpolation as ``job`` describes.

    Parameters
    ----------
    job : ExportJob
    progress : callable, optional
        ``progress(done, total)``, called after each frame. If it has a
        ``stage`` method, ``progress.stage("encoding")`` is called after
        the last frame of a GIF or an MP4, whose file is then encoded and
        written. If it has a ``sampled`` method, a glTF export calls
        ``progress.sampled(summary)`` (an :class:`app.export.gltf.GltfSummary`).
    cancelled : callable, optional
        ``cancelled() -> bool``, polled between frames.
    blocked : bool
        Compute the frames in blocks ahead of the writer
        (:func:`.blocks.frame_stream`); False: one at a time (the same
        frames within rounding; the baseline of ``benchmarks/bench_export.py``).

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
    methods = METHODS if job.side_by_side and job.format in IMAGE_FORMATS else (job.method,)
    if job.scene is not None:  # the sequence first: its frame times come from its keys
        interps = [_sequence(job, m) for m in methods]
        if job.times is None:
            job = dataclasses.replace(job, frames=_scene_frames(job, interps[0]))
    times = _frame_times(job, interps[0] if job.scene is not None else None)
    stage = getattr(progress, "stage", None)
    steps = _Steps(len(times), progress, cancelled, stage, encodes=job.times is None and job.format in ENCODED)
    if job.format == "sprites":  # an atlas too large is refused before any work
        check_sprite_sheet(len(times), (job.size[0] * len(methods), job.size[1]))
    steps.check()
    if job.scene is None:
        interps = [make_interpolator(job.mesh, job.Q, m, job.anchor, job.weights, job.turns) for m in methods]
    arap = [i for i in interps if i.method == "arap"]
    if arap:  # the anchor as run, for the files that record it
        job = dataclasses.replace(job, anchor=arap[0].anchor)
    target = target_path(job)
    if job.times is not None:
        _write_sheet(target, job, interps, times, steps)
    elif job.format == "gltf":
        summary = write_gltf(target, interps[0], times, job, steps)
        if hasattr(progress, "sampled"):  # the command line prints it
            progress.sampled(summary)
    elif job.format in IMAGE_FORMATS:
        renderer, _ = _renderer(job, interps, times, steps, blocked=blocked)
        ghosts = (job.ghosts, job.ghost_spacing) if job.onion else (0, 1)
        with closing(frame_stream(interps, times, True, blocked)) as stream:  # its producer stops with the writer
            images = (renderer.render(panels, t) for t, panels in _ghosted(stream, len(times), *ghosts))
            WRITERS[job.format](target, images, job, steps)
    else:
        with closing(frame_stream(interps[:1], times, blocked=blocked)) as stream:
            WRITERS[job.format](target, ((t, X[0]) for t, X in stream), job, steps)
    return target


def _sequence(job, method):
    """The KeyframeInterpolator of a scene job for one method."""
    turns = [key.turns + job.turns for key in job.scene.scene.keys[:-1]]
    return job.scene.interpolator(method, anchor=job.anchor, weights=job.weights, turns=turns)


def _scene_frames(job, sequence):
    """The number of frames of a scene job: ``job.frames``, or ``duration * fps + 1``.

    Too many of them are the scene's doing (its times and fps): the error
    names the scene file, not an option the user may not have given.
    """
    if job.frames is not None:
        return job.frames
    count = frame_count(sequence.duration, job.fps)
    if count not in FRAMES:
        raise too_many_frames(job.scene.scene, job.fps, count)
    return count


def _frame_times(job, sequence=None):
    """The times of a job's frames: chosen times, the sequence's frame times, or t_i = i / (N - 1)."""
    if job.times is not None:
        return np.asarray(job.times, dtype=np.float64)
    return frame_times(job.frames) if sequence is None else sequence.frame_times(job.frames)


def _key_poses(job):
    """The poses that bound the view and make the onion skin: start and end, or every key."""
    if job.scene is not None:
        return list(job.scene.poses)
    return [job.mesh.vertices, np.asarray(job.Q, dtype=np.float64)]


def _ghosted(stream, frames, ghosts=0, spacing=1):
    """Yield the ``(t, panels)`` of ``stream`` with each panel's onion-skin ghosts.

    Each panel gets the ghosts of its method, ``ghosts`` frames of the
    ``frames`` on each side ``spacing`` apart (:func:`app.ghosts.ghost_indices`,
    the canvas's rule). A frame is yielded once the farthest ghost after it
    has arrived, and only the frames within the ghosts' reach are kept.
    """
    if not ghosts:
        yield from stream
        return
    reach = ghost_reach(ghosts, spacing)
    kept = {}  # frame index -> (t, panels)

    def ghosted(j):
        t, panels = kept[j]
        around = ghost_indices(j, frames, ghosts, spacing)
        return t, [dataclasses.replace(p, ghosts=tuple((kept[i][1][m].vertices, fade)
                                                       for i, fade in around if i in kept))
                   for m, p in enumerate(panels)]

    shown = seen = 0
    for seen, item in enumerate(stream, 1):
        kept[seen - 1] = item
        while shown < seen - reach:  # every ghost after frame `shown` has arrived
            yield ghosted(shown)
            shown += 1
            kept.pop(shown - 1 - reach, None)  # the next frame's farthest ghost before it is `shown - reach`
    for j in range(shown, seen):  # the last frames: their ghosts after them run past the end
        yield ghosted(j)


def sheet_columns(pictures, rows=1):
    """Columns of a contact sheet.

    Several methods take a row each (every time in it), except at a single
    time, where they stand next to each other as in the side-by-side
    animation; one method's pictures make one row up to 4, else a grid
    about as wide as it is tall.

    Parameters
    ----------
    pictures : int
        Pictures of one method (the times).
    rows : int
        Methods.

    Returns
    -------
    int
    """
    if pictures == 1:
        return rows
    if rows > 1 or pictures <= 4:
        return pictures
    return math.ceil(math.sqrt(pictures))


def _write_sheet(target, job, interps, times, steps):
    """One PNG of the frames at ``times``, each labelled with its method and t, one color bar under them."""
    renderer, legend = _renderer(job, interps, times, steps, sheet=True)
    with closing(frame_stream(interps, times, panels=True)) as stream:
        cells = [[renderer.render([panel], t) for panel in panels] for t, panels in _steps_of(stream, steps)]
    pictures = [cells[c][r] for r in range(len(interps)) for c in range(len(times))]
    columns = sheet_columns(len(times), len(interps))
    strip = renderer.legend_strip(columns * renderer.size[0]) if legend else None
    sheet = contact_sheet(pictures, columns, strip)
    with atomic_file(target) as tmp:
        sheet.save(tmp, format="PNG")


def _steps_of(items, steps):
    """Yield each item, counting a step after it."""
    for item in items:
        yield item
        steps.step()


def _renderer(job, interps, times, steps, sheet=False, blocked=True):
    """A renderer whose view and color scale fit every frame of the job, and whether a legend is wanted.

    With ``sheet`` the renderer draws no legend itself (the contact sheet
    puts one strip under all pictures).
    """
    poses = _key_poses(job)
    box = bounds_of(poses)
    extents, peaks, inverted = [], [], False
    with closing(frame_stream(interps, times, panels=True, blocked=blocked)) as stream:
        for _, panels in stream:
            box = bounds_of([box[:2][None], box[2:][None]] + [p.vertices for p in panels])
            for p in panels:
                extent, peak = frame_extents(job.color, p.distortion)
                extents.append(extent)
                peaks.append(peak)
                inverted = inverted or bool(p.distortion.inverted.any())
            steps.check()
    size = tuple(int(v) for v in job.size)
    scale = job.scale if job.scale is not None and job.scale.color == job.color else \
        ColorScale.fitted(job.color, extents, peaks)
    legend = (job.color != "plain" or inverted) and job.texture is None  # a texture shows no colors to explain
    renderer = FrameRenderer(
        job.mesh.faces, box, size, panels=1 if sheet else len(interps), scale=scale,
        outlines=poses if job.onion else (), legend=legend and not sheet, wireframe=job.wireframe,
        texture=job.texture, transparent=job.format in TRANSPARENT_FORMATS,
    )
    return renderer, legend



"""Exporting an interpolation: animations (GIF, MP4, PNG frames) and frame files.

Shared by the command line and the GUI app: describe the export with an
:class:`ExportJob` and call :func:`export_animation`. Frame ``i`` of ``N``
is at ``t = i / (N - 1)``. Every output is written under a temporary name
beside the target and moved into place only when complete (see
:mod:`app.atomic`), so an error or a cancellation leaves nothing behind.

Formats (:data:`FORMATS`):

- ``gif``, ``mp4``: one file; MP4 is H.264 (yuv420p) written by the
  ffmpeg that comes with the ``imageio-ffmpeg`` wheel;
- ``png``: a directory of ``frame_0000.png`` ...;
- ``obj``: a directory of ``frame_0000.obj`` ... (the mesh's faces, moved
  vertices, z = 0);
- ``txt``: a directory of keyframe files ``frame_0000.txt`` ... (``x y``
  per line, in vertex order);
- ``json``: one file ``{"faces": [[a, b, c], ...] (0-based), "frames":
  [{"t": t, "vertices": [[x, y], ...]}, ...], ...}``; an ``out`` that
  is a directory or has no ``.json`` suffix means ``out/frames.json``
  (a missing directory is created).

Only the image formats use ``fps``, ``size``, ``color``, ``onion`` and
``side_by_side``; ``side_by_side`` draws linear (left) and ARAP (right)
whatever ``method`` says.
"""

from __future__ import annotations

import json
import numbers
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core import ARAPInterpolator, ArrayError, LinearInterpolator, Mesh
from ..core.interpolate import WEIGHTS

from .atomic import atomic_dir, atomic_file, check_dir_target, check_file_target
from .render import COLORS, ColorScale, FrameRenderer, Panel, bounds_of, measure_extent

__all__ = [
    "FORMATS",
    "IMAGE_FORMATS",
    "METHODS",
    "ExportJob",
    "ExportError",
    "ExportOptionError",
    "ExportCancelled",
    "export_animation",
    "format_for_path",
    "frame_times",
    "make_interpolator",
    "check_anchor",
]

FORMATS = ("gif", "mp4", "png", "obj", "txt", "json")
IMAGE_FORMATS = ("gif", "mp4", "png")
DIR_FORMATS = ("png", "obj", "txt")
METHODS = ("arap", "linear")
LABELS = {"arap": "ARAP", "linear": "linear"}
MAX_FRAMES = 100_000
MAX_SIDE = 8192
MAX_FPS = 240.0
JSON_NAME = "frames.json"
#: The color scale covers this percentile of each frame's values (outliers saturate).
COLOR_PERCENTILE = 99.0


class ExportError(Exception):
    """Base class of the errors :func:`export_animation` raises on purpose."""


class ExportOptionError(ExportError, ValueError):
    """An :class:`ExportJob` field with a value that cannot be used.

    Parameters
    ----------
    option : str
        The field's name, e.g. ``"anchor"``.
    message : str
    """

    def __init__(self, option, message):
        self.option = option
        super().__init__(message)


class ExportCancelled(ExportError):
    """The export was cancelled; nothing was written."""


@dataclass
class ExportJob:
    """What to export.

    Attributes
    ----------
    mesh : core.Mesh
        Start pose and faces.
    Q : (n, 2) array_like
        End positions.
    out : pathlib.Path
        Target file (gif, mp4, json) or directory (png, obj, txt).
    format : str
        One of :data:`FORMATS`; :func:`format_for_path` guesses it.
    method : {"arap", "linear"}
    anchor : int or "centroid"
        ARAP anchor: a 0-based vertex index or ``"centroid"``.
    weights : {"uniform", "area"}
    frames : int
        Number of frames N >= 2, from t = 0 to t = 1.
    fps : float
        Frames per second (gif, mp4).
    size : (int, int)
        Width and height of one picture in pixels.
    color : str
        One of :data:`app.render.COLORS`.
    onion : bool
        Draw the start and end outlines under each frame.
    side_by_side : bool
        Linear and ARAP next to each other (the image is twice as wide).
    """

    mesh: Mesh
    Q: np.ndarray
    out: Path
    format: str = "gif"
    method: str = "arap"
    anchor: object = 0
    weights: str = "uniform"
    frames: int = 100
    fps: float = 30.0
    size: tuple = (800, 800)
    color: str = "plain"
    onion: bool = False
    side_by_side: bool = False


def format_for_path(path):
    """Guess the image format from an output path.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    {"gif", "mp4", "png"}
        ``.gif`` and ``.mp4`` files; a directory or a name without a
        suffix means PNG frames in that directory.

    Raises
    ------
    ExportOptionError
        Any other suffix.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in (".gif", ".mp4"):
        return suffix[1:]
    if path.is_dir() or not suffix:
        return "png"
    raise ExportOptionError(
        "out", f"{path}: unsupported output type {suffix!r}; expected a .gif or .mp4 file, or a directory "
        f"for PNG frames"
    )


def frame_times(frames):
    """Times of the frames: ``t_i = i / (N - 1)``.

    Parameters
    ----------
    frames : int
        N >= 2.

    Returns
    -------
    (N,) float64 array
    """
    return np.arange(int(frames)) / (int(frames) - 1)


def check_anchor(mesh, anchor):
    """Refuse an anchor that is not ``"centroid"`` or a vertex of a triangle.

    Parameters
    ----------
    mesh : core.Mesh
    anchor : int or str

    Returns
    -------
    int or "centroid"

    Raises
    ------
    ExportOptionError
    """
    if isinstance(anchor, str):
        if anchor == "centroid":
            return anchor
        raise ExportOptionError("anchor", f"expected a vertex index or 'centroid', got {anchor!r}")
    if not isinstance(anchor, numbers.Integral) or isinstance(anchor, bool):
        raise ExportOptionError("anchor", f"expected a vertex index or 'centroid', got {anchor!r}")
    k, n = int(anchor), mesh.n_vertices
    if not 0 <= k < n:
        raise ExportOptionError("anchor", f"vertex {k} is outside 0..{n - 1} (the mesh has {n} vertices)")
    if k in set(mesh.unused_vertices.tolist()):
        raise ExportOptionError("anchor", f"vertex {k} is used by no triangle; pick a vertex of the mesh")
    return k


def make_interpolator(mesh, Q, method="arap", anchor=0, weights="uniform"):
    """Build the interpolator of a method.

    Parameters
    ----------
    mesh : core.Mesh
    Q : (n, 2) array_like
    method : {"arap", "linear"}
    anchor : int or "centroid"
    weights : {"uniform", "area"}

    Returns
    -------
    core.LinearInterpolator or core.ARAPInterpolator
        Both with faces, so distortion can be measured.

    Raises
    ------
    ExportOptionError
    """
    if method == "linear":
        return LinearInterpolator(mesh.vertices, Q, mesh.faces)
    if method != "arap":
        raise ExportOptionError("method", f"expected one of {', '.join(METHODS)}, got {method!r}")
    try:
        return ARAPInterpolator(mesh.vertices, Q, mesh.faces, anchor=check_anchor(mesh, anchor), weights=weights)
    except ArrayError as exc:
        raise ExportOptionError("anchor", str(exc)) from None


def validate_job(job):
    """Check every field of a job before anything is computed or written.

    Parameters
    ----------
    job : ExportJob

    Raises
    ------
    ExportOptionError, app.atomic.OutputError
    """
    _choice("format", job.format, FORMATS)
    _choice("method", job.method, METHODS)
    _choice("weights", job.weights, WEIGHTS)
    _choice("color", job.color, COLORS)
    check_anchor(job.mesh, job.anchor)
    if isinstance(job.frames, bool) or not isinstance(job.frames, numbers.Integral) or not (
        2 <= job.frames <= MAX_FRAMES
    ):
        raise ExportOptionError("frames", f"expected a whole number of frames in 2..{MAX_FRAMES}, got {job.frames!r}")
    try:
        fps = float(job.fps)
    except (TypeError, ValueError):
        fps = float("nan")
    if not 0 < fps <= MAX_FPS:
        raise ExportOptionError("fps", f"expected frames per second in (0, {MAX_FPS:g}], got {job.fps!r}")
    size = tuple(job.size) if isinstance(job.size, (tuple, list)) else ()
    if len(size) != 2 or not all(isinstance(v, numbers.Integral) and 16 <= v <= MAX_SIDE for v in size):
        raise ExportOptionError("size", f"expected (width, height) in pixels, each 16..{MAX_SIDE}, got {job.size!r}")
    _check_positions(job.Q, job.mesh.n_vertices)
    out = _target(job)
    if job.format in DIR_FORMATS:
        check_dir_target(out)
    elif job.format == "json" and not out.parent.exists():
        check_dir_target(out.parent)
    else:
        check_file_target(out)


def _check_positions(Q, n):
    try:
        Q = np.asarray(Q, dtype=np.float64)
    except (TypeError, ValueError):
        Q = None
    if Q is None or Q.shape != (n, 2) or not np.isfinite(Q).all():
        raise ExportOptionError("Q", f"expected finite ({n}, 2) end positions")


def _choice(option, value, choices):
    if value not in choices:
        raise ExportOptionError(option, f"expected one of {', '.join(choices)}, got {value!r}")


def _target(job):
    out = Path(job.out)
    if job.format == "json" and (out.is_dir() or out.suffix.lower() != ".json"):
        return out / JSON_NAME
    return out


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
    methods = ("linear", "arap") if job.side_by_side and job.format in IMAGE_FORMATS else (job.method,)
    interps = [make_interpolator(job.mesh, job.Q, m, job.anchor, job.weights) for m in methods]
    target = _target(job)
    if job.format in IMAGE_FORMATS:
        renderer = _renderer(job, interps, steps)
        images = (renderer.render(panels, t) for t, panels in _panels(interps, frame_times(job.frames)))
        _WRITERS[job.format](target, images, job, steps)
    else:
        frames = ((float(t), interps[0].at(t)) for t in frame_times(job.frames))
        _WRITERS[job.format](target, frames, job, steps)
    return target


def _panels(interps, times):
    """Yield ``(t, [Panel, ...])`` for each time, one panel per interpolator."""
    for t in times:
        panels = []
        for interp in interps:
            X = interp.at(t)
            panels.append(Panel(X, LABELS[interp.method], interp.distortion(X, t)))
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


def _write_gif(target, images, job, steps):
    from PIL import Image

    frames = []
    for image in images:
        frames.append(image.quantize(256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE))
        steps.step()
    duration = max(int(round(1000.0 / float(job.fps))), 10)
    with atomic_file(target) as tmp:
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:], duration=duration, loop=0)


def _write_mp4(target, images, job, steps):
    import imageio_ffmpeg

    writer = None
    with atomic_file(target) as tmp:
        try:
            for image in images:
                image = _even(image)
                if writer is None:
                    writer = imageio_ffmpeg.write_frames(
                        str(tmp), image.size, fps=float(job.fps), codec="libx264", pix_fmt_in="rgb24",
                        pix_fmt_out="yuv420p", quality=8, macro_block_size=1, ffmpeg_log_level="error",
                    )
                    writer.send(None)
                writer.send(image.tobytes())
                steps.step()
        finally:
            if writer is not None:
                writer.close()


def _even(image):
    """Pad an image to even width and height (required by yuv420p)."""
    w, h = image.size
    if w % 2 == 0 and h % 2 == 0:
        return image
    from PIL import Image

    padded = Image.new("RGB", (w + w % 2, h + h % 2), (255, 255, 255))
    padded.paste(image, (0, 0))
    return padded


def _frame_name(i, frames, suffix):
    return f"frame_{i:0{max(4, len(str(frames - 1)))}d}.{suffix}"


def _write_pngs(target, images, job, steps):
    with atomic_dir(target) as tmp:
        for i, image in enumerate(images):
            image.save(tmp / _frame_name(i, job.frames, "png"), format="PNG", compress_level=3)
            steps.step()


def _write_objs(target, frames, job, steps):
    faces = "".join(f"f {a} {b} {c}\n" for a, b, c in (job.mesh.faces + 1).tolist())
    with atomic_dir(target) as tmp:
        for i, (t, X) in enumerate(frames):
            header = f"# shapeinterp {job.method} frame {i} of {job.frames}, t = {t!r}\n"
            vertices = "".join(f"v {x!r} {y!r} 0\n" for x, y in X.tolist())
            (tmp / _frame_name(i, job.frames, "obj")).write_text(header + vertices + faces, encoding="utf-8")
            steps.step()


def _write_txts(target, frames, job, steps):
    with atomic_dir(target) as tmp:
        for i, (t, X) in enumerate(frames):
            text = "".join(f"{x!r} {y!r}\n" for x, y in X.tolist())
            (tmp / _frame_name(i, job.frames, "txt")).write_text(text, encoding="utf-8")
            steps.step()


def _write_json(target, frames, job, steps):
    records = []
    for t, X in frames:
        records.append({"t": t, "vertices": X.tolist()})
        steps.step()
    document = {
        "format": "shapeinterp-frames",
        "version": 1,
        "method": job.method,
        "anchor": job.anchor if job.method == "arap" else None,
        "weights": job.weights if job.method == "arap" else None,
        "faces": job.mesh.faces.tolist(),
        "frames": records,
    }
    if target.parent.exists():
        with atomic_file(target) as tmp:
            _dump_json(document, tmp)
    else:
        with atomic_dir(target.parent) as tmp:
            _dump_json(document, tmp / target.name)


def _dump_json(document, path):
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(document, fh, separators=(",", ":"))


_WRITERS = {
    "gif": _write_gif,
    "mp4": _write_mp4,
    "png": _write_pngs,
    "obj": _write_objs,
    "txt": _write_txts,
    "json": _write_json,
}

"""What an export is: :class:`ExportJob`, its formats, its errors and its validation.

:func:`validate_job` checks every field before anything is computed or
written, so a bad job fails at once with the field it names.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...core import METHODS, WEIGHTS, Mesh, OptionError, SceneError
from ...core.errors import display_path
from ...core.keyframes import frame_count
from ...core.options import check_choice, check_integer, check_number
from ..atomic import check_dir_target, check_file_target
from ..limits import FPS, FRAMES, GHOST_SPACING, GHOSTS, SIDE, TIME, TIMES, TURNS, Range
from ..render import COLORS
from .gltf_skin import bones_problem
from .sampling import DEFAULT_TOLERANCE

__all__ = [
    "FORMATS", "IMAGE_FORMATS", "FRAME_FORMATS", "DIR_FORMATS", "TEXTURE_FORMATS", "GLTF_SUFFIXES", "JSON_NAME",
    "TRANSPARENT_FORMATS", "sprite_json_path",
    "ExportError", "ExportOptionError", "ExportCancelled", "ExportJob",
    "format_for_path", "frame_times", "validate_job", "target_path", "time_range", "too_many_frames",
]

FORMATS = ("gif", "mp4", "png", "obj", "txt", "json", "gltf", "apng", "webm", "sprites")
IMAGE_FORMATS = ("gif", "mp4", "png", "apng", "webm", "sprites")
#: The picture formats drawn on a transparent background (the others stay opaque, on white).
TRANSPARENT_FORMATS = ("apng", "webm", "sprites")
DIR_FORMATS = ("png", "obj", "txt")
FRAME_FORMATS = tuple(f for f in FORMATS if f not in IMAGE_FORMATS)
#: The formats that carry a texture: the pictures, and glTF (embedded).
TEXTURE_FORMATS = (*IMAGE_FORMATS, "gltf")
#: The file names a glTF export may have: binary, or JSON with its buffer embedded.
GLTF_SUFFIXES = (".glb", ".gltf")
JSON_NAME = "frames.json"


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
    anchor : int, "centroid", tuple of int or None
        ARAP anchor (see :class:`core.ARAPInterpolator`); None: the default.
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
        Linear and ARAP next to each other (the image is twice as wide;
        in a contact sheet, a row per method).
    turns : int
        Extra whole turns of the rotation (the core's ``turns``).
    wireframe : bool or None
        Draw the triangle edges; None: only for meshes of at most
        :data:`app.limits.WIREFRAME_MAX_TRIANGLES` triangles.
    times : tuple of float or None
        Chosen times instead of ``frames``: format ``png`` then writes one
        contact sheet, ``out`` being a ``.png`` file, with a picture per
        time (a row per method with ``side_by_side``). Times outside
        [0, 1] extrapolate.
    scale : app.colors.ColorScale or None
        The colour scale to draw with (the app passes the one it shows);
        None: fitted to the exported frames.
    scene : core.LoadedScene or None
        A sequence of keys instead of ``Q`` alone (``Q`` is then its last
        key): the frames run from its first key's time to its last, and
        ``frames`` None means ``duration * fps + 1`` of them; ``times``
        are scene times, within ``TIME``'s margin around the keys; the
        onion skin outlines every key. ``method``, ``anchor``, ``weights``
        and ``turns`` (added to each segment's) apply to it.
    texture : app.render.Texture or None
        Draw the image on the mesh instead of colors (gif, mp4, png; with
        color ``plain``), on a transparent background where the format
        has one; gltf embeds it.
    ghosts : int
        With ``onion``: outlines of this many neighbouring frames on each
        side of every frame of an animation (not of a contact sheet), as
        the app's canvas draws them (:func:`app.ghosts.ghost_indices`;
        :data:`app.limits.GHOSTS` bounds it); 0: none.
    ghost_spacing : int
        Frames between neighbouring ghosts (:data:`app.limits.GHOST_SPACING`).
    tolerance : float
        gltf: how far the blend of the samples may stray from the frames,
        a fraction of the start pose's bounding-box diagonal
        (:data:`app.export.sampling.DEFAULT_TOLERANCE`).
    uniform : bool
        gltf: sample at the frame times (``frames`` / the scene's fps) and
        the key times instead of adaptively.
    bones : int or None
        gltf: this many bones fitted to the frames (a skin,
        :mod:`app.export.gltf_skin`) instead of morph targets; the samples
        are then the frame times and the key times, the colour plain.
    """

    mesh: Mesh
    Q: np.ndarray
    out: Path
    format: str = "gif"
    method: str = "arap"
    anchor: object = None
    weights: str = "uniform"
    frames: int = 100
    fps: float = 30.0
    size: tuple = (800, 800)
    color: str = "plain"
    onion: bool = False
    side_by_side: bool = False
    turns: int = 0
    wireframe: bool | None = None
    times: tuple | None = None
    scale: object = None
    scene: object = None
    texture: object = None
    ghosts: int = 0
    ghost_spacing: int = 1
    tolerance: float = DEFAULT_TOLERANCE
    uniform: bool = False
    bones: int | None = None


def format_for_path(path):
    """Guess the image format from an output path.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    {"gif", "mp4", "apng", "webm", "png"}
        ``.gif``, ``.mp4``, ``.apng`` and ``.webm`` files; a directory or a
        name without a suffix means PNG frames in that directory.

    Raises
    ------
    ExportOptionError
        Any other suffix.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in (".gif", ".mp4", ".apng", ".webm"):
        return suffix[1:]
    if path.is_dir() or not suffix:
        return "png"
    raise ExportOptionError(
        "out", f"{path}: unsupported output type {suffix!r}; expected a .gif, .mp4, .apng or .webm file, or a "
        f"directory for PNG frames"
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
    _in_range("fps", job.fps, FPS)
    if not (job.frames is None and job.scene is not None):
        if job.scene is not None and job.frames not in FRAMES and job.frames == _scene_frames(job):
            raise too_many_frames(job.scene.scene, job.fps, job.frames)  # the scene's times and fps make them
        _in_range("frames", job.frames, FRAMES)
    size = tuple(job.size) if isinstance(job.size, (tuple, list)) else ()
    if len(size) != 2:
        raise ExportOptionError("size", f"expected (width, height) in pixels, each {SIDE.describe()}, "
                                f"got {job.size!r}")
    for side in size:
        _in_range("size", side, SIDE)
    _in_range("turns", job.turns, TURNS)
    _in_range("ghosts", job.ghosts, GHOSTS)
    _in_range("ghost_spacing", job.ghost_spacing, GHOST_SPACING)
    _check_positions(job.Q, job.mesh.n_vertices)
    if job.side_by_side and job.format not in IMAGE_FORMATS:
        raise ExportOptionError("method", f"linear and ARAP side by side need an image format "
                                f"({', '.join(IMAGE_FORMATS)}); {job.format} frames hold one method: "
                                "export linear and ARAP separately")
    if job.texture is not None and (job.format not in TEXTURE_FORMATS or job.color != "plain"):
        raise ExportOptionError("texture", f"draws the image on the mesh in {', '.join(IMAGE_FORMATS)} pictures "
                                f"and gltf, instead of colors: not with format {job.format} and color {job.color}")
    _positive("tolerance", job.tolerance)
    if job.bones is not None:
        _check_bones(job)
    out = target_path(job)
    _check_suffix(job.format, out, job.times is not None)
    if job.times is not None:
        _check_times(job.times, time_range(job))
        if job.format != "png" or out.suffix.lower() != ".png":
            raise ExportOptionError("out", f"{out}: frames at chosen times are one contact sheet; "
                                    "expected a .png file")
        check_file_target(out)
    elif job.format in DIR_FORMATS:
        check_dir_target(out)
    elif job.format == "json" and not out.parent.exists():
        check_dir_target(out.parent)
    else:
        check_file_target(out)
    if job.format == "sprites":  # and its frames' rectangles beside it
        check_file_target(sprite_json_path(out))


def sprite_json_path(out):
    """The JSON file beside a sprite sheet ``out``: ``sheet.png`` -> ``sheet.json``."""
    return Path(out).with_suffix(".json")


def _check_bones(job):
    if job.format != "gltf" or job.color != "plain":
        raise ExportOptionError("bones", f"bones are fitted for a gltf export with plain colour (vertex colours "
                                f"would show the frames' distortion, not the skin's): not with format {job.format} "
                                f"and color {job.color}")
    problem = bones_problem(job.bones, job.mesh.n_vertices)
    if problem is not None:
        raise ExportOptionError("bones", problem)


#: The file name ending each file format needs.
FILE_SUFFIXES = {"gif": ".gif", "mp4": ".mp4", "json": ".json", "gltf": GLTF_SUFFIXES[0], "apng": ".apng",
                 "webm": ".webm", "sprites": ".png"}


def _check_suffix(fmt, out, sheet):
    """Refuse an output name that says another format than the one written (a GIF as ``out.xyz``)."""
    suffix = out.suffix.lower()
    if fmt == "gltf":
        if suffix not in GLTF_SUFFIXES:
            raise ExportOptionError("out", f"{display_path(out)}: a gltf export is written as a .glb file, or a "
                                    f".gltf file with its buffer embedded; got "
                                    f"{'no extension' if not suffix else repr(out.suffix)}")
        return
    wanted = FILE_SUFFIXES.get(fmt, ".png" if sheet else None)
    if wanted is not None and suffix != wanted:
        raise ExportOptionError("out", f"{display_path(out)}: a {fmt} export is written as a {wanted} file, "
                                f"got {'no extension' if not suffix else repr(out.suffix)}")
    if wanted is None and suffix in {*FILE_SUFFIXES.values(), ".png"} - ({".png"} if fmt == "png" else set()):
        raise ExportOptionError("out", f"{display_path(out)}: {fmt} frames are written into a folder; "
                                f"a name ending in {out.suffix} says another format")


def time_range(job):
    """The times a job may ask for: ``TIME``, or for a scene ``TIME``'s margin around its keys' times."""
    if job.scene is None:
        return TIME
    times = job.scene.scene.times
    return Range(times[0] + TIME.low, times[-1] + TIME.high)


def _check_times(times, allowed=TIME):
    times = tuple(times)
    if len(times) not in TIMES:
        raise ExportOptionError("t", f"expected {TIMES.describe()} times, got {len(times)}")
    for t in times:
        if t not in allowed:  # the scene's times, or TIME: the command line's --t words
            raise ExportOptionError("t", f"expected times in {allowed.describe()}, got {t!r}")


def _check_positions(Q, n):
    try:
        Q = np.asarray(Q, dtype=np.float64)
    except (TypeError, ValueError):
        Q = None
    if Q is None or Q.shape != (n, 2) or not np.isfinite(Q).all():
        raise ExportOptionError("Q", f"expected finite ({n}, 2) end positions")


def _choice(option, value, choices):
    """``value`` if it is one of ``choices`` (:func:`core.options.check_choice`), else an ExportOptionError."""
    try:
        return check_choice(option, value, choices)
    except OptionError as exc:
        raise ExportOptionError(option, str(exc)) from None


def _positive(option, value):
    """``value`` if it is a finite number > 0 (:func:`core.options.check_number`), else an ExportOptionError."""
    try:
        return check_number(option, value, above=0)
    except OptionError as exc:
        raise ExportOptionError(option, str(exc)) from None


def _in_range(option, value, allowed):
    """``value`` if it is in the :class:`app.limits.Range` ``allowed`` (:mod:`core.options`), else an ExportOptionError."""
    try:
        if allowed.integer:
            return check_integer(option, value, minimum=int(allowed.low), maximum=int(allowed.high))
        low = {"above": allowed.low} if allowed.open_low else {"minimum": allowed.low}
        return check_number(option, value, maximum=allowed.high, **low)
    except OptionError as exc:
        raise ExportOptionError(option, str(exc)) from None


def _scene_frames(job):
    """The frames a scene job's times and fps make, ``duration * fps + 1`` (None if they make none)."""
    try:
        return frame_count(job.scene.scene.duration, job.fps)
    except (ValueError, OverflowError):
        return None


def too_many_frames(scene, fps, count):
    """The error for a scene whose duration at ``fps`` makes more frames than ``FRAMES`` allows.

    Parameters
    ----------
    scene : core.Scene
    fps : float
        The frames per second used (the scene's, or one given instead).
    count : int
        The frames they make.

    Returns
    -------
    core.SceneError or ExportOptionError
        A SceneError naming the scene file and its keys when the scene has
        a file; else an ExportOptionError of ``frames``.
    """
    made = f"{count:,}" if count < 10 ** 15 else f"{float(count):.3g}"
    message = (f"{scene.duration:g} s (keys[0].time to keys[{len(scene.keys) - 1}].time) at {fps:g} fps make {made} "
               f"frames, more than {FRAMES.high:,}; give fewer frames (--frames) or a lower fps")
    if scene.path is None:
        return ExportOptionError("frames", message)
    return SceneError(message, str(scene.path), "keys")


def target_path(job):
    """The file or directory a job writes (``out/frames.json`` for a JSON job whose ``out`` is a folder)."""
    out = Path(job.out)
    if job.format == "json" and (out.is_dir() or out.suffix.lower() != ".json"):
        return out / JSON_NAME
    return out



"""The ``shapeinterp`` command line.

::

    shapeinterp                          # the app on the bundled gingerbread man
    shapeinterp MESH POSE                # the app on these files
    shapeinterp info MESH POSE [--json]
    shapeinterp render MESH POSE --out anim.gif|anim.mp4|DIR [options]
    shapeinterp render MESH POSE --t 0,0.5,1 --out sheet.png [options]
    shapeinterp export MESH POSE --out DIR [--format obj|txt|json] [options]
    shapeinterp info|render|export SCENE.json ...               # a scene (app.scenes)
    shapeinterp info|render|export MESH POSE1 POSE2 ... [--times T ...] [--easing NAME]
    shapeinterp mesh IMAGE --out mesh.obj [options]   # see app/mesh_cli.py
    shapeinterp --version

The first word that is not an option decides: ``info``, ``render``,
``export`` or ``mesh`` run that command; an existing file, or a word that looks like a
path (it has a ``/`` or a ``.``), is the mesh of the app (write ``./info``
for a mesh file called ``info``); any other word is an unknown command.

Renders and exports that run longer than a second show a progress bar
(tqdm) on a terminal's stderr: frames done, rate, time left, then the
encoding of a GIF or MP4 as its own stage; nothing with ``--quiet`` or when
stderr is not a terminal.

Exit codes: 0 success; 2 bad input or bad option (one line on stderr,
naming the file and line); 130 interrupted (SIGINT) or cancelled, 143
SIGTERM, 129 SIGHUP (128 + the signal; see :mod:`app.signals`); 1 anything
else, e.g. a full disk (one line; the traceback too with ``--log-level
debug``). Outputs appear
only when complete (see :mod:`app.atomic`). Nothing here imports Dear
PyGui: the app's module is imported only when the app is started.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.metadata
import json
import logging
import math
import os
import re
import sys
import time
from pathlib import Path

from tqdm import tqdm

from ..core import (INTERPOLATIONS, METHODS, MIRROR_CHOICES, WEIGHTS, AnchorError, ArrayError, InputError,
                    display_path, parse_anchor, read_scene)
from ..core.optional import MissingDependencyError

from . import mesh_cli, signals
from .atomic import OutputError, WriteError, output_state
from .export import (
    ExportCancelled,
    ExportJob,
    ExportOptionError,
    export_animation,
    format_for_path,
)
from .info import format_info, info_report
from .limits import FPS, FRAMES, PROGRESS_DELAY_S, SAMPLES, SIDE, TIME, TIMES, TURNS, WIREFRAME_MAX_TRIANGLES, Range
from .loading import default_files, load_input
from .logs import LEVELS, PREFIX, logging_to_stderr
from .render import COLORS, Texture
from .scenes import is_scene_file, load_scene_input, scene_info_input, scene_job_input, wants_scene

__all__ = ["main", "SUBCOMMANDS"]

PROG = PREFIX
SUBCOMMANDS = ("info", "render", "export", "mesh")
EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
FRAME_FORMATS = ("obj", "txt", "json")
_GLOBAL_WITH_VALUE = ("--log-level", "--mirror")
FINITE = Range(-math.inf, math.inf)
_LOG = logging.getLogger(__name__)


class UsageError(Exception):
    """A bad command line: reported on one line with exit code 2."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of printing usage and exiting."""

    def error(self, message):
        raise UsageError(f"{message} (see '{self.prog} --help')")


# ----------------------------------------------------------------------------- option types


def _whole(text, what, limits):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of {what}, got {text!r}") from None
    if value not in limits:
        raise argparse.ArgumentTypeError(f"need {limits.describe()} {what}, got {value}")
    return value


def _frames(text):
    return _whole(text, "frames", FRAMES)


def _samples(text):
    return _whole(text, "samples", SAMPLES)


def _turns(text):
    return _whole(text, "turns", TURNS)


def _times(text):
    """One or more comma-separated times for ``--t`` (their range is checked with the inputs, :func:`_check_t`)."""
    times = []
    for part in text.split(","):
        try:
            t = float(part)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected times such as 0.5 or 0,0.25,0.5, got {text!r}") from None
        if t not in FINITE:
            raise argparse.ArgumentTypeError(f"expected finite times, got {part.strip()!r}")
        times.append(t)
    return times


def _key_time(text):
    return _number(text, FINITE, "a time in seconds")


def _size(text):
    match = re.fullmatch(r"\s*(\d+)\s*(?:[xX*]\s*(\d+))?\s*", text)
    if not match:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels, e.g. 800x800, got {text!r}")
    w = int(match.group(1))
    h = int(match.group(2) or w)
    if w not in SIDE or h not in SIDE:
        raise argparse.ArgumentTypeError(f"width and height must be {SIDE.describe()} pixels, got {text!r}")
    return w, h


def _fps(text):
    return _number(text, FPS, f"frames per second in {FPS.describe()}")


def _number(text, allowed, what):
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if value not in allowed:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
    return value


def _color(text):
    return {"area": "area_ratio"}.get(text, text)


def _anchor(text):
    try:
        return parse_anchor(text)
    except AnchorError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


# ----------------------------------------------------------------------------- parsers


def _add_globals(parser, suppress):
    """``--log-level`` and ``--mirror``; in subcommands they only override when given."""
    parser.add_argument("--log-level", choices=LEVELS, default=argparse.SUPPRESS if suppress else "warning",
                        help="messages to show on stderr (default: warning); debug also shows tracebacks")
    parser.add_argument("--mirror", choices=MIRROR_CHOICES, default=argparse.SUPPRESS if suppress else "auto",
                        help="end-pose reflection: auto detects a mirrored (y-down) pose and corrects it "
                        "(default), never keeps it, flip-y / flip-x reflect it")


def _add_inputs(parser):
    parser.add_argument("inputs", metavar="FILE", type=Path, nargs="+",
                        help="MESH POSE: start mesh (OBJ) and end pose (keyframe .txt 'x y' per line, or OBJ); more poses, "
                        "--times or --easing make a sequence whose key 0 is the mesh; or a scene file (.json)")
    parser.add_argument("--times", type=_key_time, nargs="+", default=None, metavar="T", dest="key_times",
                        help="the keys' times in seconds, the mesh's first (default 0, 1, 2, ...)")
    parser.add_argument("--easing", default=None, metavar="NAME",
                        help="easing of every segment of a sequence: linear, hold, a Penner name such as "
                        "easeInOutSine, or x1,y1,x2,y2 (a CSS cubic Bezier) (default: linear)")
    parser.add_argument("--interpolation", choices=INTERPOLATIONS, default=None,
                        help="how a sequence joins its keys (default: the scene's, else piecewise)")


def _add_interp(parser, method=True):
    if method:
        parser.add_argument("--method", choices=METHODS, default=None,
                            help="interpolation (default: the scene's, else arap)")
    parser.add_argument("--anchor", type=_anchor, default=None, metavar="K|centroid",
                        help="ARAP: 0-based vertex that moves on a straight line, or the centroid "
                        "(default: vertex 0 if a triangle uses it, else the centroid)")
    parser.add_argument("--weights", choices=WEIGHTS, default=None,
                        help="ARAP triangle weights (default: the scene's, else uniform)")
    parser.add_argument("--turns", type=_turns, default=0, metavar="N",
                        help=f"extra whole turns of every triangle's rotation, {TURNS.describe()} "
                        "(default: 0, angles in (-180, 180] degrees)")


def _add_output(parser, what, out_help):
    """The options that ``render`` and ``export`` share."""
    _add_inputs(parser)
    _add_globals(parser, suppress=True)
    parser.add_argument("--out", type=Path, required=True, metavar=what, help=out_help)
    _add_interp(parser)
    parser.add_argument("--frames", type=_frames, default=None,
                        help=f"number of frames N, {FRAMES.describe()} (default: 100; for a sequence, duration x "
                        "fps + 1)")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar (it is shown only on a terminal, for runs longer than a second)")


def _add_version(parser):
    try:
        version = importlib.metadata.version("shapeinterp")
    except importlib.metadata.PackageNotFoundError:  # run from a source tree that is not installed
        version = "unknown (not installed)"
    parser.add_argument("--version", action="version", version=f"{PROG} {version}",
                        help="print the installed version and exit")


def build_parsers():
    """The parser of the commands and that of the app.

    Returns
    -------
    commands, app : argparse.ArgumentParser
    """
    epilog = (
        "commands:\n  info MESH POSE      counts, mirroring, rotation and distortion summary\n"
        "  render MESH POSE    animation as GIF, MP4 or PNG frames\n"
        "  export MESH POSE    frames as OBJ, keyframe text or JSON\n"
        "  each also takes a scene file (SCENE.json) or MESH POSE1 POSE2 ... (a sequence of keys)\n"
        "  mesh IMAGE          a textured mesh of a drawing (PNG or SVG)\n"
        f"see '{PROG} COMMAND --help'. Exit codes: 0 ok, 2 bad input or option, 130 interrupted, 1 other error."
    )
    app = _Parser(prog=PROG, usage=f"{PROG} [options] [MESH POSE]\n       {PROG} {{info,render,export,mesh}} ...\n       {PROG} --version",
                  description="2D shape interpolation of triangle meshes (linear and as-rigid-as-possible). "
                  "Without a command, opens the app on MESH and POSE (default: the bundled gingerbread man).",
                  epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_globals(app, suppress=False)
    _add_version(app)
    app.add_argument("mesh", metavar="MESH", nargs="?", type=Path, help="start mesh (OBJ), or a scene file (SCENE.json) alone")
    app.add_argument("pose", metavar="POSE", nargs="?", type=Path, help="end pose (keyframe .txt or OBJ)")

    commands = _Parser(prog=PROG, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_globals(commands, suppress=False)
    _add_version(commands)
    sub = commands.add_subparsers(dest="command", metavar="COMMAND", required=True)

    info = sub.add_parser("info", help="describe a mesh and pose", description="Counts, mirroring, inverted "
                          "triangles, largest rotation, and the max and mean of each distortion measure over t "
                          "for both methods. Indices are 0-based.")
    _add_inputs(info)
    _add_globals(info, suppress=True)
    _add_interp(info, method=False)
    info.add_argument("--samples", type=_samples, default=101,
                      help=f"times sampled in [0, 1], {SAMPLES.describe()} (default: 101)")
    info.add_argument("--json", action="store_true", help="print JSON instead of a table")

    render = sub.add_parser("render", help="render an animation or frames at chosen times",
                            description="Render the interpolation as a GIF, an MP4 or PNG frames "
                            "(frame_0000.png ...) in a directory; with --t, the frames at those times as one "
                            "PNG contact sheet, each picture labelled with its method and t. An existing "
                            "directory is replaced only if it holds nothing but frame files.")
    _add_output(render, "anim.gif|anim.mp4|DIR|sheet.png",
                "a .gif or .mp4 file, else a folder of PNG frames (a name without a suffix, or an existing "
                "directory); with --t, a .png file (the contact sheet)")
    render.add_argument("--t", type=_times, action="extend", metavar="T[,T...]", dest="times",
                        help=f"render only the frames at these times (repeat it or give a list; {TIMES.describe()} "
                        f"times in {TIME.describe()}, outside 0..1 extrapolates) into one .png; --frames is "
                        "then unused")
    render.add_argument("--fps", type=_fps, default=None,
                        help=f"frames per second, {FPS.describe()} (default: the scene's, else 30)")
    render.add_argument("--size", type=_size, default=(800, 800), metavar="WxH",
                        help=f"size of one picture, each side {SIDE.describe()} pixels (default: 800x800)")
    render.add_argument("--color", type=_color, choices=COLORS, default="plain",
                        help="triangle colors: plain, or a distortion measure (default: plain; 'area' is "
                        "accepted for area_ratio)")
    render.add_argument("--onion", action="store_true", help="draw the start and end outlines")
    render.add_argument("--side-by-side", action="store_true",
                        help="linear and ARAP next to each other (with --t, a row per method)")
    render.add_argument("--wireframe", action=argparse.BooleanOptionalAction, default=None,
                        help=f"draw the triangle edges (default: only for meshes of at most "
                        f"{WIREFRAME_MAX_TRIANGLES:,} triangles)")
    render.add_argument("--texture", type=Path, metavar="IMAGE", default=None, nargs="?", const=MESH_IMAGE,
                        help="draw IMAGE on the mesh through its texture coordinates (OBJ 'vt', u right, v up), "
                        "on a transparent background in PNG and GIF (MP4: white); without IMAGE, the mesh's own "
                        "image (its .mtl map_Kd, as 'shapeinterp mesh' writes it)")

    export = sub.add_parser("export", help="write the frames as mesh files", description="Write frame_0000.obj "
                            "... or frame_0000.txt ... into DIR, or all frames into one JSON file (an existing "
                            "DIR means DIR/frames.json). Frame i is at t = i / (N - 1).")
    _add_output(export, "DIR", "a folder of frame files (obj, txt); for json, a .json file, or a folder that "
                "gets frames.json")
    export.add_argument("--format", choices=FRAME_FORMATS, default="obj", help="(default: obj)")
    _add_globals(mesh_cli.add_parser(sub), suppress=True)
    return commands, app


def _first_word(argv):
    """The first word that is not an option or an option's value, or None."""
    i = 0
    while i < len(argv):
        word = argv[i]
        if word == "--":
            return None
        if word in _GLOBAL_WITH_VALUE:
            i += 2
            continue
        if not word.startswith("-") or word == "-":
            return word
        i += 1
    return None


def _is_command(argv):
    """True if the first word that is not an option names a command."""
    return _first_word(argv) in SUBCOMMANDS


def _unknown_command(word):
    """``word`` if it is neither a command nor the app's mesh (an existing file, or path-like: a '/' or a '.')."""
    if word is None or word in SUBCOMMANDS or Path(word).exists():
        return None
    return None if "/" in word or os.sep in word or "." in word else word


def _parse_app(app, argv):
    """The app's arguments; an unknown command word is refused first, whatever follows it."""
    word = _unknown_command(_first_word(argv))
    if word is not None:
        raise UsageError(f"unknown command {word!r}: the commands are {', '.join(SUBCOMMANDS)}, and the app's "
                         f"MESH must be an existing file (see '{PROG} --help')")
    return app.parse_args(argv)


# ----------------------------------------------------------------------------- commands


class _Progress:
    """Progress of a render or export on a terminal's stderr, drawn by tqdm.

    The frames bar (frames done, rate, time left) appears once the run has
    taken :data:`app.limits.PROGRESS_DELAY_S`; the encoding of a GIF or MP4
    after the last frame is shown as its own stage. Nothing is drawn when
    ``enabled`` is false, and the bars are erased when done.

    Parameters
    ----------
    label : str
        E.g. ``"render"``.
    enabled : bool
    """

    def __init__(self, label, enabled):
        self.label, self.enabled = label, enabled
        self._start = time.monotonic()
        self._bars = []

    def _elapsed(self):
        return time.monotonic() - self._start

    def __call__(self, done, total):
        """``progress(done, total)`` of :func:`app.export.export_animation`: frames done."""
        if not self.enabled:
            return
        if not self._bars:
            self._bars.append(tqdm(total=total, desc=self.label, unit="frame", file=sys.stderr, leave=False,
                                   dynamic_ncols=True, delay=max(0.0, PROGRESS_DELAY_S - self._elapsed())))
        bar = self._bars[0]
        bar.update(done - bar.n)

    def stage(self, name):
        """``progress.stage(name)`` of :func:`app.export.export_animation`: a stage after the frames."""
        if not self.enabled or self._elapsed() < PROGRESS_DELAY_S:
            return
        self.close()
        self._bars.append(tqdm(total=None, desc=f"{self.label}: {name}", file=sys.stderr, leave=False,
                               bar_format="{desc} (frames done, writing the file) {elapsed}"))

    def close(self):
        """Erase the bars."""
        for bar in self._bars:
            bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _isatty(stream):
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def _log_warnings(messages):
    for message in messages:
        _LOG.warning("%s", message)


def _run_info(args):
    if args.mesh is None:  # a scene
        report, text = scene_info_input(args)
        print(json.dumps(report, indent=2) if args.json else text)
        return EXIT_OK
    loaded = load_input(args.mesh, args.pose, args.mirror)
    report = info_report(loaded, args.mirror, args.anchor, args.weights, args.samples, args.turns)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(format_info(report))
    return EXIT_OK


def _run_job(args, fmt, label):
    if args.mesh is None:  # a scene
        job, notes = scene_job_input(args, fmt)
        _log_warnings(notes)
        if getattr(args, "texture", None) is not None:
            job = dataclasses.replace(job, texture=_texture(args, job.mesh))
    else:
        loaded = load_input(args.mesh, args.pose, args.mirror)
        _log_warnings(loaded.warnings)
        job = ExportJob(
            mesh=loaded.mesh, Q=loaded.pose.positions, out=args.out, format=fmt, method=args.method,
            anchor=args.anchor, weights=args.weights, frames=args.frames,
            fps=getattr(args, "fps", 30.0), size=getattr(args, "size", (800, 800)),
            color=getattr(args, "color", "plain"), onion=getattr(args, "onion", False),
            side_by_side=getattr(args, "side_by_side", False), turns=args.turns,
            wireframe=getattr(args, "wireframe", None), times=getattr(args, "times", None),
            texture=_texture(args, loaded.mesh),
        )
    count = job.frames if job.times is None else len(job.times)
    start = time.perf_counter()
    with _Progress(label, enabled=not args.quiet and _isatty(sys.stderr)) as bar:
        path = export_animation(job, progress=bar)
    elapsed = time.perf_counter() - start
    _LOG.info("%s %d frames in %.2f s (%.1f ms per frame)", label, count, elapsed, 1000 * elapsed / count)
    what = f"{count} frames" if job.times is None else f"contact sheet of {count} time{'s' * (count > 1)}"
    print(f"{PROG}: wrote {display_path(path)} ({what}, {fmt})")
    return EXIT_OK


#: ``--texture`` given without an image: use the one the mesh names.
MESH_IMAGE = Path("<the mesh's image>")


def _texture(args, mesh):
    """The ``--texture`` image with the mesh's texture coordinates, or None without the option."""
    path = getattr(args, "texture", None)
    if path is None:
        return None
    uv = getattr(mesh, "uv", None)
    name = mesh.path or args.mesh
    if uv is None:
        raise UsageError(f"--texture: {display_path(name) if name else 'the mesh'} has no texture coordinates "
                         "(OBJ 'vt' lines, faces 'f v/vt'); mesh the image with texture coordinates first")
    if path == MESH_IMAGE:
        if not mesh.image:
            raise UsageError(f"--texture: {display_path(name) if name else 'the mesh'} names no image (an .mtl "
                             "with map_Kd); give the image: --texture IMAGE")
        path = mesh.image
    return Texture.read(path, uv)


def _run_render(args):
    if args.times is not None and args.out.suffix.lower() != ".png":
        raise UsageError(f"--out: with --t, give a .png file for the contact sheet, got {args.out}")
    return _run_job(args, "png" if args.times is not None else format_for_path(args.out), "render")


def _run_export(args):
    return _run_job(args, args.format, "export")


def _run_app(args):
    scene = args.mesh if args.mesh is not None and args.pose is None and is_scene_file(args.mesh) else None
    if scene is None and (args.mesh is None) != (args.pose is None):
        raise UsageError(f"give both MESH and POSE, a SCENE.json, or nothing for the bundled example "
                         f"(see '{PROG} --help')")
    if scene is not None:  # refused here, with its file and JSON location, before a window opens
        load_scene_input(read_scene(scene), interface="app")
    mesh_path, pose_path = (args.mesh, args.pose) if scene is None and args.mesh is not None else default_files()
    loaded = load_input(mesh_path, pose_path, args.mirror, interface="app")
    from .gui.screen import no_display_reason

    reason = no_display_reason()
    if reason:  # checked before Dear PyGui, whose window library would abort the process
        return _fail(reason, EXIT_FAILURE)
    from .gui.view import run  # Dear PyGui is imported only here

    code = run(loaded, mesh_path, pose_path, mirror=args.mirror, scene=scene)
    return EXIT_OK if code is None else int(code)


_COMMANDS = {"info": _run_info, "render": _run_render, "export": _run_export, "mesh": mesh_cli.run}
#: The two-pose defaults of the options whose default is a scene's field.
_TWO_POSE_DEFAULTS = {"method": "arap", "weights": "uniform", "frames": 100, "fps": 30.0}


def _inputs(args):
    """Sort the positional words: ``MESH POSE`` (today's two poses), or a sequence (``args.mesh`` None).

    For two poses ``args.mesh`` and ``args.pose`` are set, the options take
    their two-pose defaults and ``--t`` its range (-10..10); a sequence is
    read by the command (:mod:`app.scenes`), its options defaulting to the
    scene's.
    """
    inputs = args.inputs
    times, easing = args.key_times, args.easing
    if wants_scene(inputs, times, easing):
        if len(inputs) == 1 and (times is not None or easing is not None):
            raise UsageError("--times and --easing make a sequence from MESH and POSEs; a scene file has its own")
        args.mesh = args.pose = None
        return args
    if len(inputs) != 2:
        raise UsageError(f"give MESH and POSE, MESH and several POSEs, or a scene file (.json) (see '{PROG} "
                         f"{args.command} --help')")
    if args.interpolation is not None:
        raise UsageError("--interpolation needs a sequence: more than one POSE, --times, or a scene file")
    args.mesh, args.pose = inputs
    for name, value in _TWO_POSE_DEFAULTS.items():
        if getattr(args, name, value) is None:
            setattr(args, name, value)
    for t in getattr(args, "times", None) or ():
        if t not in TIME:
            raise UsageError(f"argument --t: expected times in {TIME.describe()} (outside 0..1 extrapolates), got "
                             f"'{t:g}' (see '{PROG} {args.command} --help')")
    return args


# ----------------------------------------------------------------------------- main


def main(argv=None):
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit code.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    commands, app = build_parsers()
    try:
        if _is_command(argv):
            args = commands.parse_args(argv)
            args = _inputs(args) if hasattr(args, "inputs") else args  # mesh takes an IMAGE, not poses
            handler = _COMMANDS[args.command]
        else:
            args = _parse_app(app, argv)
            handler = _run_app
    except UsageError as exc:
        return _fail(str(exc), EXIT_USAGE)
    except SystemExit as exc:  # --help
        return exc.code if isinstance(exc.code, int) else EXIT_OK
    with logging_to_stderr(args.log_level):
        if handler is _run_app:
            return _guarded(handler, args, debug=args.log_level == "debug")
        with signals.signals_as_exceptions():
            return _guarded(handler, args, debug=args.log_level == "debug")


def _guarded(handler, args, debug):
    """Run a command, turning every failure into one stderr line and an exit code."""
    try:
        return handler(args)
    except InputError as exc:
        return _fail(str(exc), EXIT_USAGE)
    except AnchorError as exc:
        return _fail(f"--anchor: {exc}", EXIT_USAGE)
    except ArrayError as exc:  # a sequence's times or easing from the command line
        return _fail(str(exc), EXIT_USAGE)
    except ExportOptionError as exc:
        flag = {"out": "--out", "Q": "POSE"}.get(exc.option, f"--{exc.option.replace('_', '-')}")
        return _fail(f"{flag}: {exc}", EXIT_USAGE)
    except (OutputError, UsageError) as exc:
        return _fail(str(exc), EXIT_USAGE)
    except MissingDependencyError as exc:  # an optional package (the mesh extra): how to install it
        return _fail(str(exc), EXIT_FAILURE)
    except WriteError as exc:  # a full disk, a failing encoder: nothing half-written is left
        return _fail(f"{exc}; {_KEPT[output_state(exc)]}", EXIT_FAILURE)
    except BrokenPipeError:  # e.g. `shapeinterp info ... | head`
        _silence_stdout()
        return EXIT_FAILURE
    except (ExportCancelled, KeyboardInterrupt) as exc:
        return _fail(_interrupted(exc), signals.exit_code(exc))
    except Exception as exc:  # noqa: BLE001  (the last resort: one line, traceback only when debugging)
        if debug:
            _LOG.exception("unexpected error")
        message = str(exc).splitlines()[0] if str(exc) else ""
        hint = "" if debug else " (run with --log-level debug for the traceback)"
        return _fail(f"{type(exc).__name__}: {message}{hint}", EXIT_FAILURE)


_KEPT = {"none": "no output was written", "old": "the old output is kept"}


def _interrupted(exc):
    """The message of an interrupted run: which output (none, the old, the new) is under the target's name."""
    signum = getattr(exc, "signum", None)
    said = "interrupted" if signum in (None, signals.signal.SIGINT) else f"interrupted by {signals.signal_name(signum)}"
    state = output_state(exc)
    return f"{said} after the new output was in place" if state == "new" else f"{said}; {_KEPT[state]}"


def _silence_stdout():
    """Point stdout at the null device so that the exit flush cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _fail(message, code):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

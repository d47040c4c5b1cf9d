"""The ``shapeinterp`` command line.

::

    shapeinterp                          # the app on the bundled gingerbread man
    shapeinterp MESH POSE                # the app on these files
    shapeinterp info MESH POSE [--json]
    shapeinterp render MESH POSE --out anim.gif|anim.mp4|DIR [options]
    shapeinterp export MESH POSE --out DIR [--format obj|txt|json] [options]

The first word that is not an option decides: ``info``, ``render`` or
``export`` run that command; anything else is the mesh of the app (write
``./info`` for a mesh file called ``info``).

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
import json
import logging
import os
import re
import sys
import time
from pathlib import Path

from ..core import METHODS, MIRROR_CHOICES, WEIGHTS, AnchorError, InputError, parse_anchor

from . import signals
from .atomic import OutputError, WriteError, output_state
from .export import (
    ExportCancelled,
    ExportJob,
    ExportOptionError,
    export_animation,
    format_for_path,
)
from .info import format_info, info_report
from .limits import FPS, FRAMES, SAMPLES, SIDE
from .loading import default_files, load_input
from .logs import LEVELS, PREFIX, logging_to_stderr
from .render import COLORS

__all__ = ["main", "SUBCOMMANDS"]

PROG = PREFIX
SUBCOMMANDS = ("info", "render", "export")
EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
FRAME_FORMATS = ("obj", "txt", "json")
_GLOBAL_WITH_VALUE = ("--log-level", "--mirror")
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
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if value not in FPS:
        raise argparse.ArgumentTypeError(f"expected frames per second in {FPS.describe()}, got {text!r}")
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
    parser.add_argument("mesh", metavar="MESH", type=Path, help="start mesh (OBJ)")
    parser.add_argument("pose", metavar="POSE", type=Path, help="end pose (keyframe .txt 'x y' per line, or OBJ)")


def _add_interp(parser, method=True):
    if method:
        parser.add_argument("--method", choices=METHODS, default="arap", help="interpolation (default: arap)")
    parser.add_argument("--anchor", type=_anchor, default=None, metavar="K|centroid",
                        help="ARAP: 0-based vertex that moves on a straight line, or the centroid "
                        "(default: vertex 0 if a triangle uses it, else the centroid)")
    parser.add_argument("--weights", choices=WEIGHTS, default="uniform",
                        help="ARAP triangle weights (default: uniform)")


def _add_output(parser, what):
    """The options that ``render`` and ``export`` share."""
    _add_inputs(parser)
    _add_globals(parser, suppress=True)
    parser.add_argument("--out", type=Path, required=True, metavar=what)
    _add_interp(parser)
    parser.add_argument("--frames", type=_frames, default=100,
                        help=f"number of frames N, {FRAMES.describe()} (default: 100)")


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
        f"see '{PROG} COMMAND --help'. Exit codes: 0 ok, 2 bad input or option, 130 interrupted, 1 other error."
    )
    app = _Parser(prog=PROG, usage=f"{PROG} [options] [MESH POSE]\n       {PROG} {{info,render,export}} ...",
                  description="2D shape interpolation of triangle meshes (linear and as-rigid-as-possible). "
                  "Without a command, opens the app on MESH and POSE (default: the bundled gingerbread man).",
                  epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_globals(app, suppress=False)
    app.add_argument("mesh", metavar="MESH", nargs="?", type=Path, help="start mesh (OBJ)")
    app.add_argument("pose", metavar="POSE", nargs="?", type=Path, help="end pose (keyframe .txt or OBJ)")

    commands = _Parser(prog=PROG, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_globals(commands, suppress=False)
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

    render = sub.add_parser("render", help="render an animation", description="Render the interpolation as a "
                            "GIF, an MP4 or PNG frames (frame_0000.png ...) in a directory. An existing directory "
                            "is replaced only if it holds nothing but frame files.")
    _add_output(render, "anim.gif|anim.mp4|DIR")
    render.add_argument("--fps", type=_fps, default=30.0, help=f"frames per second, {FPS.describe()} (default: 30)")
    render.add_argument("--size", type=_size, default=(800, 800), metavar="WxH",
                        help=f"size of one picture, each side {SIDE.describe()} pixels (default: 800x800)")
    render.add_argument("--color", type=_color, choices=COLORS, default="plain",
                        help="triangle colors: plain, or a distortion measure (default: plain; 'area' is "
                        "accepted for area_ratio)")
    render.add_argument("--onion", action="store_true", help="draw the start and end outlines")
    render.add_argument("--side-by-side", action="store_true", help="linear and ARAP next to each other")

    export = sub.add_parser("export", help="write the frames as mesh files", description="Write frame_0000.obj "
                            "... or frame_0000.txt ... into DIR, or all frames into one JSON file (an existing "
                            "DIR means DIR/frames.json). Frame i is at t = i / (N - 1).")
    _add_output(export, "DIR")
    export.add_argument("--format", choices=FRAME_FORMATS, default="obj", help="(default: obj)")
    return commands, app


def _is_command(argv):
    """True if the first word that is not an option names a command."""
    i = 0
    while i < len(argv):
        word = argv[i]
        if word == "--":
            return False
        if word in _GLOBAL_WITH_VALUE:
            i += 2
            continue
        if not word.startswith("-") or word == "-":
            return word in SUBCOMMANDS
        i += 1
    return False


# ----------------------------------------------------------------------------- commands


class _ProgressBar:
    """A one-line progress bar on a terminal's stderr; silent elsewhere, erased when done."""

    def __init__(self, label, stream=None, enabled=None):
        self.stream = stream or sys.stderr
        self.enabled = _isatty(self.stream) if enabled is None else enabled
        self.label, self._shown, self._width = label, None, 0

    def __call__(self, done, total):
        if not self.enabled or total <= 0:
            return
        percent = int(100 * done / total)
        if percent == self._shown:
            return
        self._shown = percent
        filled = 30 * done // total
        text = f"\r{self.label} [{'#' * filled}{'.' * (30 - filled)}] {done}/{total}"
        self._width = max(self._width, len(text))
        self.stream.write(text)
        self.stream.flush()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.enabled and self._shown is not None:
            self.stream.write("\r" + " " * self._width + "\r")
            self.stream.flush()
        return False


def _isatty(stream):
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def _log_warnings(loaded):
    for message in loaded.warnings:
        _LOG.warning("%s", message)


def _run_info(args):
    loaded = load_input(args.mesh, args.pose, args.mirror)
    report = info_report(loaded, args.mirror, args.anchor, args.weights, args.samples)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(format_info(report))
    return EXIT_OK


def _run_job(args, fmt, label):
    loaded = load_input(args.mesh, args.pose, args.mirror)
    _log_warnings(loaded)
    job = ExportJob(
        mesh=loaded.mesh, Q=loaded.pose.positions, out=args.out, format=fmt, method=args.method,
        anchor=args.anchor, weights=args.weights, frames=args.frames,
        fps=getattr(args, "fps", 30.0), size=getattr(args, "size", (800, 800)),
        color=getattr(args, "color", "plain"), onion=getattr(args, "onion", False),
        side_by_side=getattr(args, "side_by_side", False),
    )
    start = time.perf_counter()
    with _ProgressBar(label) as bar:
        path = export_animation(job, progress=bar)
    elapsed = time.perf_counter() - start
    _LOG.info("%s %d frames in %.2f s (%.1f ms per frame)", label, job.frames, elapsed, 1000 * elapsed / job.frames)
    print(f"{PROG}: wrote {path} ({job.frames} frames, {fmt})")
    return EXIT_OK


def _run_render(args):
    return _run_job(args, format_for_path(args.out), "render")


def _run_export(args):
    return _run_job(args, args.format, "export")


def _run_app(args):
    if (args.mesh is None) != (args.pose is None):
        raise UsageError(f"give both MESH and POSE, or neither for the bundled example (see '{PROG} --help')")
    mesh_path, pose_path = (args.mesh, args.pose) if args.mesh is not None else default_files()
    loaded = load_input(mesh_path, pose_path, args.mirror)
    from .gui.view import run  # Dear PyGui is imported only here

    code = run(loaded, mesh_path, pose_path)
    return EXIT_OK if code is None else int(code)


_COMMANDS = {"info": _run_info, "render": _run_render, "export": _run_export}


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
            handler = _COMMANDS[args.command]
        else:
            args = app.parse_args(argv)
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
    except ExportOptionError as exc:
        flag = {"out": "--out", "Q": "POSE"}.get(exc.option, f"--{exc.option.replace('_', '-')}")
        return _fail(f"{flag}: {exc}", EXIT_USAGE)
    except (OutputError, UsageError) as exc:
        return _fail(str(exc), EXIT_USAGE)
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

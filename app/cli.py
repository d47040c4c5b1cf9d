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
naming the file and line); 130 interrupted or cancelled; 1 anything else
(one line; the traceback too with ``--log-level debug``). Outputs appear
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

import numpy as np

from ..core import MEASURES, MIRROR_CHOICES, WEIGHTS, InputError, LinearInterpolator

from .atomic import OutputError
from .export import (
    METHODS,
    ExportCancelled,
    ExportJob,
    ExportOptionError,
    export_animation,
    format_for_path,
    make_interpolator,
)
from .loading import default_files, load_input
from .render import COLORS

__all__ = ["main", "info_report", "format_info", "SUBCOMMANDS"]

PROG = "shapeinterp"
SUBCOMMANDS = ("info", "render", "export")
LOG_LEVELS = ("debug", "info", "warning", "error")
EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
FRAME_FORMATS = ("obj", "txt", "json")
_GLOBAL_WITH_VALUE = ("--log-level", "--mirror")
_LOG = logging.getLogger("shapeinterp")


class UsageError(Exception):
    """A bad command line: reported on one line with exit code 2."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of printing usage and exiting."""

    def error(self, message):
        raise UsageError(f"{message} (see '{self.prog} --help')")


# ----------------------------------------------------------------------------- option types


def _size(text):
    match = re.fullmatch(r"\s*(\d+)\s*(?:[xX*]\s*(\d+))?\s*", text)
    if not match:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels, e.g. 800x800, got {text!r}")
    w = int(match.group(1))
    h = int(match.group(2) or w)
    if not (16 <= w <= 8192 and 16 <= h <= 8192):
        raise argparse.ArgumentTypeError(f"width and height must be 16..8192 pixels, got {text!r}")
    return w, h


def _frames(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of frames, got {text!r}") from None
    if not 2 <= value <= 100_000:
        raise argparse.ArgumentTypeError(f"need 2..100000 frames (t = 0 and t = 1 at least), got {value}")
    return value


def _fps(text):
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 < value <= 240:
        raise argparse.ArgumentTypeError(f"expected frames per second in (0, 240], got {text!r}")
    return value


def _anchor(text):
    if text == "centroid":
        return text
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a 0-based vertex index or 'centroid', got {text!r}") from None


def _samples(text):
    value = _frames(text)
    if value > 10_001:
        raise argparse.ArgumentTypeError(f"need 2..10001 samples, got {value}")
    return value


# ----------------------------------------------------------------------------- parsers


def _add_globals(parser, suppress):
    """``--log-level`` and ``--mirror``; in subcommands they only override when given."""
    parser.add_argument("--log-level", choices=LOG_LEVELS, default=argparse.SUPPRESS if suppress else "warning",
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
    parser.add_argument("--anchor", type=_anchor, default=0, metavar="K|centroid",
                        help="ARAP: 0-based vertex that moves on a straight line, or the centroid (default: 0)")
    parser.add_argument("--weights", choices=WEIGHTS, default="uniform",
                        help="ARAP triangle weights (default: uniform)")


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
    info.add_argument("--samples", type=_samples, default=101, help="times sampled in [0, 1] (default: 101)")
    info.add_argument("--json", action="store_true", help="print JSON instead of a table")

    render = sub.add_parser("render", help="render an animation", description="Render the interpolation as a "
                            "GIF, an MP4 or PNG frames (frame_0000.png ...) in a directory. An existing directory "
                            "is replaced only if it holds nothing but frame files.")
    _add_inputs(render)
    _add_globals(render, suppress=True)
    render.add_argument("--out", type=Path, required=True, metavar="anim.gif|anim.mp4|DIR")
    _add_interp(render)
    _add_frames(render)
    render.add_argument("--fps", type=_fps, default=30.0, help="frames per second (default: 30)")
    render.add_argument("--size", type=_size, default=(800, 800), metavar="WxH",
                        help="size of one picture (default: 800x800)")
    render.add_argument("--color", choices=COLORS, default="plain",
                        help="triangle colors: plain, or a distortion measure (default: plain)")
    render.add_argument("--onion", action="store_true", help="draw the start and end outlines")
    render.add_argument("--side-by-side", action="store_true", help="linear and ARAP next to each other")

    export = sub.add_parser("export", help="write the frames as mesh files", description="Write frame_0000.obj "
                            "... or frame_0000.txt ... into DIR, or all frames into one JSON file (an existing "
                            "DIR means DIR/frames.json). Frame i is at t = i / (N - 1).")
    _add_inputs(export)
    _add_globals(export, suppress=True)
    export.add_argument("--out", type=Path, required=True, metavar="DIR")
    _add_interp(export)
    _add_frames(export)
    export.add_argument("--format", choices=FRAME_FORMATS, default="obj", help="(default: obj)")
    return commands, app


def _add_frames(parser):
    parser.add_argument("--frames", type=_frames, default=100, help="number of frames N >= 2 (default: 100)")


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


# ----------------------------------------------------------------------------- info


def info_report(loaded, mirror="auto", anchor=0, weights="uniform", samples=101):
    """Everything ``shapeinterp info`` shows, as plain data.

    Parameters
    ----------
    loaded : app.loading.LoadedInput
    mirror : str
        The ``--mirror`` choice the pose was read with.
    anchor, weights
        ARAP options.
    samples : int
        Times sampled in [0, 1] for the distortion summary.

    Returns
    -------
    dict
        JSON-ready; indices are 0-based; non-finite numbers are None.
    """
    mesh, pose = loaded.mesh, loaded.pose
    labels, count = mesh.components()
    arap = make_interpolator(mesh, pose.positions, "arap", anchor, weights)
    theta = np.degrees(np.abs(arap.ideal.theta))
    worst = int(np.argmax(theta))
    linear = LinearInterpolator(mesh.vertices, pose.positions, mesh.faces)
    return {
        "mesh": str(mesh.path), "pose": str(pose.path),
        "vertices": mesh.n_vertices, "triangles": mesh.n_faces, "components": int(count),
        "unused_vertices": {"count": len(mesh.unused_vertices), "indices": mesh.unused_vertices.tolist()},
        "mirror": {"option": mirror, "applied": pose.mirrored,
                   "detected": bool(pose.mirrored) and mirror == "auto"},
        "inverted_end_triangles": int(pose.inverted),
        "max_rotation": {"degrees": float(theta[worst]), "triangle": worst},
        "distortion": {"samples": int(samples), "anchor": anchor, "weights": weights,
                       "linear": _summary(linear, samples), "arap": _summary(arap, samples)},
        "warnings": list(loaded.warnings),
    }


def _summary(interp, samples):
    summary = interp.distortion_summary(samples)
    out = {name: {"max": _finite(np.max(summary.max[name])), "mean": _finite(np.mean(summary.mean[name]))}
           for name in MEASURES}
    out["inverted_max"] = int(summary.inverted.max())
    return out


def _finite(value):
    value = float(value)
    return value if np.isfinite(value) else None


def format_info(report):
    """The ``info`` report as a plain-text table.

    Parameters
    ----------
    report : dict
        From :func:`info_report`.

    Returns
    -------
    str
    """
    unused = report["unused_vertices"]
    indices = ", ".join(map(str, unused["indices"][:10])) + (", ..." if unused["count"] > 10 else "")
    rows = [
        ("mesh", report["mesh"]), ("pose", report["pose"]),
        ("vertices", report["vertices"]), ("triangles", report["triangles"]),
        ("components", report["components"]),
        ("unused vertices", f"{unused['count']}" + (f" (index {indices})" if unused["count"] else "")),
        ("mirrored pose", _mirror_text(report["mirror"])),
        ("inverted end pose", f"{report['inverted_end_triangles']} of {report['triangles']} triangles"),
        ("largest rotation", f"{report['max_rotation']['degrees']:.2f} degrees "
                             f"(triangle index {report['max_rotation']['triangle']})"),
    ]
    lines = [f"{name:<19} {value}" for name, value in rows]
    d = report["distortion"]
    lines += ["", f"distortion over t in [0, 1] ({d['samples']} samples; max and mean over t of the per-frame "
              "max and mean)", f"{'':<19} {'linear max':>12} {'linear mean':>12} {'ARAP max':>12} {'ARAP mean':>12}"]
    for name in MEASURES:
        cells = [_num(d[m][name][k]) for m in ("linear", "arap") for k in ("max", "mean")]
        lines.append(f"{name:<19} " + " ".join(f"{c:>12}" for c in cells))
    lines.append(f"{'inverted (max)':<19} {d['linear']['inverted_max']:>12} {'':>12} {d['arap']['inverted_max']:>12}")
    if report["warnings"]:
        lines += ["", "notes:"] + [f"  {w}" for w in report["warnings"]]
    return "\n".join(lines)


def _mirror_text(mirror):
    axis = {"flip-y": "y -> -y", "flip-x": "x -> -x"}
    if mirror["detected"]:
        return f"yes: detected and corrected ({mirror['applied']}, {axis[mirror['applied']]})"
    if mirror["applied"]:
        return f"reflected by --mirror {mirror['applied']} ({axis[mirror['applied']]})"
    return "not checked (--mirror never)" if mirror["option"] == "never" else "no"


def _num(value):
    return "inf" if value is None else f"{value:.4g}"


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

    code = run(loaded, mesh_path, pose_path, log_level=args.log_level)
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
    debug = args.log_level == "debug"
    if handler is _run_app:
        return _guarded(handler, args, debug)
    root = logging.getLogger()
    old_level, stream = root.level, _logging_to_stderr(args.log_level)
    try:
        return _guarded(handler, args, debug)
    finally:
        root.removeHandler(stream)
        root.setLevel(old_level)


def _guarded(handler, args, debug):
    """Run a command, turning every failure into one stderr line and an exit code."""
    try:
        return handler(args)
    except InputError as exc:
        return _fail(str(exc), EXIT_USAGE)
    except ExportOptionError as exc:
        flag = {"out": "--out", "Q": "POSE"}.get(exc.option, f"--{exc.option.replace('_', '-')}")
        return _fail(f"{flag}: {exc}", EXIT_USAGE)
    except (OutputError, UsageError) as exc:
        return _fail(str(exc), EXIT_USAGE)
    except BrokenPipeError:  # e.g. `shapeinterp info ... | head`
        _silence_stdout()
        return EXIT_FAILURE
    except (ExportCancelled, KeyboardInterrupt):
        return _fail("interrupted; no output was written", EXIT_INTERRUPTED)
    except Exception as exc:  # noqa: BLE001  (the last resort: one line, traceback only when debugging)
        if debug:
            _LOG.exception("unexpected error")
        message = str(exc).splitlines()[0] if str(exc) else ""
        hint = "" if debug else " (run with --log-level debug for the traceback)"
        return _fail(f"{type(exc).__name__}: {message}{hint}", EXIT_FAILURE)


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


class _Formatter(logging.Formatter):
    """Lower-case level names, like the ``error:`` lines."""

    def format(self, record):
        record.levelname = record.levelname.lower()
        return super().format(record)


def _logging_to_stderr(level):
    """Send log records to the current stderr as ``shapeinterp: level: message``."""
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_Formatter(f"{PROG}: %(levelname)s: %(message)s"))
    root = logging.getLogger()
    root.addHandler(handler)
    root.setLevel(getattr(logging, level.upper()))
    return handler


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

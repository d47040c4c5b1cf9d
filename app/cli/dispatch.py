"""The ``shapeinterp`` command line's dispatcher: which command runs, and how its failures end.

The first word that is not an option decides (see :mod:`app.cli`); each
command lives in its own module (:mod:`app.cli.info`, :mod:`app.cli.render`,
:mod:`app.cli.export`, :mod:`app.cli.mesh`, :mod:`app.cli.launch` for the
app) with an ``add_parser`` (the app: ``add_arguments``) and a ``run``.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from ...core import AnchorError, ArrayError, InputError
from ...core.optional import MissingDependencyError
from .. import signals
from ..atomic import OutputError, WriteError, output_state
from ..export import ExportCancelled, ExportOptionError
from ..limits import TIME
from ..logs import logging_to_stderr
from ..scenes import wants_scene
from . import export, info, launch, mesh, render
from .arguments import (EXIT_FAILURE, EXIT_OK, EXIT_USAGE, GLOBAL_WITH_VALUE, PROG, ArgumentParser, UsageError,
                        add_globals, add_version, fail)

__all__ = ["main", "build_parsers", "sort_inputs", "SUBCOMMANDS", "COMMANDS"]

#: Each command's module: its ``add_parser(sub)`` and ``run(args)``, in the order ``--help`` lists them.
COMMANDS = {"info": info, "render": render, "export": export, "mesh": mesh}
SUBCOMMANDS = tuple(COMMANDS)
#: The two-pose defaults of the options whose default is a scene's field.
TWO_POSE_DEFAULTS = {"method": "arap", "weights": "uniform", "frames": 100, "fps": 30.0}
_KEPT = {"none": "no output was written", "old": "the old output is kept"}
_LOG = logging.getLogger(__name__)


def build_parsers() -> tuple[ArgumentParser, ArgumentParser]:
    """The parser of the commands and that of the app.

    Returns
    -------
    commands, app : argparse.ArgumentParser
    """
    epilog = (
        "commands:\n  info MESH POSE      counts, mirroring, rotation and distortion summary\n"
        "  render MESH POSE    animation as GIF, MP4 or PNG frames\n"
        "  export MESH POSE    frames as OBJ, keyframe text or JSON, or a glTF 2.0 animation\n"
        "  each also takes a scene file (SCENE.json) or MESH POSE1 POSE2 ... (a sequence of keys)\n"
        "  mesh IMAGE          a textured mesh of a drawing (PNG or SVG)\n"
        f"see '{PROG} COMMAND --help'. Exit codes: 0 ok, 2 bad input or option, 130 interrupted, 1 other error."
    )
    app = ArgumentParser(prog=PROG, usage=f"{PROG} [options] [MESH POSE]\n       {PROG} {{info,render,export,mesh}} "
                         f"...\n       {PROG} --version",
                         description="2D shape interpolation of triangle meshes (linear and as-rigid-as-possible). "
                         "Without a command, opens the app on MESH and POSE (default: the bundled gingerbread man).",
                         epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_globals(app, suppress=False)
    add_version(app)
    launch.add_arguments(app)

    commands = ArgumentParser(prog=PROG, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_globals(commands, suppress=False)
    add_version(commands)
    sub = commands.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in COMMANDS.values():
        module.add_parser(sub)
    return commands, app


def first_word(argv: Sequence[str]) -> str | None:
    """The first word that is not an option or an option's value, or None."""
    i = 0
    while i < len(argv):
        word = argv[i]
        if word == "--":
            return None
        if word in GLOBAL_WITH_VALUE:
            i += 2
            continue
        if not word.startswith("-") or word == "-":
            return word
        i += 1
    return None


def is_command(argv: Sequence[str]) -> bool:
    """True if the first word that is not an option names a command."""
    return first_word(argv) in SUBCOMMANDS


def _unknown_command(word: str | None) -> str | None:
    """``word`` if it is neither a command nor the app's mesh (an existing file, or path-like: a '/' or a '.')."""
    if word is None or word in SUBCOMMANDS or Path(word).exists():
        return None
    return None if "/" in word or os.sep in word or "." in word else word


def _parse_app(app: ArgumentParser, argv: Sequence[str]) -> argparse.Namespace:
    """The app's arguments; an unknown command word is refused first, whatever follows it."""
    word = _unknown_command(first_word(argv))
    if word is not None:
        raise UsageError(f"unknown command {word!r}: the commands are {', '.join(SUBCOMMANDS)}, and the app's "
                         f"MESH must be an existing file (see '{PROG} --help')")
    return app.parse_args(argv)


def sort_inputs(args: argparse.Namespace) -> argparse.Namespace:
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
    for name, value in TWO_POSE_DEFAULTS.items():
        if getattr(args, name, value) is None:
            setattr(args, name, value)
    for t in getattr(args, "times", None) or ():
        if t not in TIME:
            raise UsageError(f"argument --t: expected times in {TIME.describe()} (outside 0..1 extrapolates), got "
                             f"'{t:g}' (see '{PROG} {args.command} --help')")
    return args


def main(argv: Sequence[str] | None = None) -> int:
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
        if is_command(argv):
            args = commands.parse_args(argv)
            args = sort_inputs(args) if hasattr(args, "inputs") else args  # mesh takes an IMAGE, not poses
            handler = COMMANDS[args.command].run
        else:
            args = _parse_app(app, argv)
            handler = launch.run
    except UsageError as exc:
        return fail(str(exc), EXIT_USAGE)
    except SystemExit as exc:  # --help
        return exc.code if isinstance(exc.code, int) else EXIT_OK
    with logging_to_stderr(args.log_level):
        if handler is launch.run:
            return _guarded(handler, args, debug=args.log_level == "debug")
        with signals.signals_as_exceptions():
            return _guarded(handler, args, debug=args.log_level == "debug")


def _guarded(handler: Callable[[argparse.Namespace], int], args: argparse.Namespace, debug: bool) -> int:
    """Run a command, turning every failure into one stderr line and an exit code."""
    try:
        return handler(args)
    except InputError as exc:
        return fail(str(exc), EXIT_USAGE)
    except AnchorError as exc:
        return fail(f"--anchor: {exc}", EXIT_USAGE)
    except ArrayError as exc:  # a sequence's times or easing from the command line
        return fail(str(exc), EXIT_USAGE)
    except ExportOptionError as exc:
        flag = {"out": "--out", "Q": "POSE"}.get(exc.option, f"--{exc.option.replace('_', '-')}")
        return fail(f"{flag}: {exc}", EXIT_USAGE)
    except (OutputError, UsageError) as exc:
        return fail(str(exc), EXIT_USAGE)
    except MissingDependencyError as exc:  # an optional package (the mesh extra): how to install it
        return fail(str(exc), EXIT_FAILURE)
    except WriteError as exc:  # a full disk, a failing encoder: nothing half-written is left
        return fail(f"{exc}; {_KEPT[output_state(exc)]}", EXIT_FAILURE)
    except BrokenPipeError:  # e.g. `shapeinterp info ... | head`
        _silence_stdout()
        return EXIT_FAILURE
    except (ExportCancelled, KeyboardInterrupt) as exc:
        return fail(_interrupted(exc), signals.exit_code(exc))
    except Exception as exc:  # noqa: BLE001  (the last resort: one line, traceback only when debugging)
        if debug:
            _LOG.exception("unexpected error")
        message = str(exc).splitlines()[0] if str(exc) else ""
        hint = "" if debug else " (run with --log-level debug for the traceback)"
        return fail(f"{type(exc).__name__}: {message}{hint}", EXIT_FAILURE)


def _interrupted(exc: BaseException) -> str:
    """The message of an interrupted run: which output (none, the old, the new) is under the target's name."""
    signum = getattr(exc, "signum", None)
    said = "interrupted" if signum in (None, signals.signal.SIGINT) else f"interrupted by {signals.signal_name(signum)}"
    state = output_state(exc)
    return f"{said} after the new output was in place" if state == "new" else f"{said}; {_KEPT[state]}"


def _silence_stdout() -> None:
    """Point stdout at the null device so that the exit flush cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass

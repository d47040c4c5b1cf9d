"""What the ``shapeinterp`` commands share: the option types, the shared options, the exit codes.

Each option type turns one word of the command line into a value or raises
:class:`argparse.ArgumentTypeError`, whose message argparse prefixes with
the option's name (``argument --frames: need 2..100000 frames, got 1``).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import math
import re
import sys
from pathlib import Path
from typing import NoReturn

from ...core import INTERPOLATIONS, METHODS, MIRROR_CHOICES, WEIGHTS, AnchorError, parse_anchor
from ...core.anchor import Anchor
from ..limits import FPS, FRAMES, SAMPLES, SIDE, TURNS, Range
from ..logs import LEVELS, PREFIX

__all__ = ["PROG", "EXIT_OK", "EXIT_FAILURE", "EXIT_USAGE", "EXIT_INTERRUPTED", "GLOBAL_WITH_VALUE", "FINITE",
           "UsageError", "ArgumentParser", "whole", "frames", "samples", "turns", "times", "key_time", "size",
           "fps", "number", "color", "anchor", "add_globals", "add_inputs", "add_interp", "add_output",
           "add_version", "fail"]

PROG = PREFIX
EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
#: The global options that take a value (the word after them is not a command).
GLOBAL_WITH_VALUE = ("--log-level", "--mirror")
FINITE = Range(-math.inf, math.inf)


class UsageError(Exception):
    """A bad command line: reported on one line with exit code 2."""


class ArgumentParser(argparse.ArgumentParser):
    """An argument parser that raises :class:`UsageError` instead of printing usage and exiting."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see '{self.prog} --help')")


def fail(message: str, code: int) -> int:
    """Print ``shapeinterp: error: message`` on stderr; return ``code``."""
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return code


# ----------------------------------------------------------------------------- option types


def whole(text: str, what: str, limits: Range) -> int:
    """A whole number of ``what`` within ``limits`` (an :class:`app.limits.Range`)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of {what}, got {text!r}") from None
    if value not in limits:
        raise argparse.ArgumentTypeError(f"need {limits.describe()} {what}, got {value}")
    return value


def frames(text: str) -> int:
    """``--frames``."""
    return whole(text, "frames", FRAMES)


def samples(text: str) -> int:
    """``--samples``."""
    return whole(text, "samples", SAMPLES)


def turns(text: str) -> int:
    """``--turns``."""
    return whole(text, "turns", TURNS)


def times(text: str) -> list[float]:
    """One or more comma-separated times for ``--t`` (their range is checked with the inputs)."""
    found: list[float] = []
    for part in text.split(","):
        try:
            t = float(part)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected times such as 0.5 or 0,0.25,0.5, got {text!r}") from None
        if t not in FINITE:
            raise argparse.ArgumentTypeError(f"expected finite times, got {part.strip()!r}")
        found.append(t)
    return found


def key_time(text: str) -> float:
    """One of ``--times``: a key's time in seconds."""
    return number(text, FINITE, "a time in seconds")


def size(text: str) -> tuple[int, int]:
    """``--size WxH`` (or ``N`` for a square) in pixels."""
    match = re.fullmatch(r"\s*(\d+)\s*(?:[xX*]\s*(\d+))?\s*", text)
    if not match:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels, e.g. 800x800, got {text!r}")
    w = int(match.group(1))
    h = int(match.group(2) or w)
    if w not in SIDE or h not in SIDE:
        raise argparse.ArgumentTypeError(f"width and height must be {SIDE.describe()} pixels, got {text!r}")
    return w, h


def fps(text: str) -> float:
    """``--fps``."""
    return number(text, FPS, f"frames per second in {FPS.describe()}")


def number(text: str, allowed: Range, what: str) -> float:
    """A number within ``allowed`` (an :class:`app.limits.Range`), ``what`` describing it."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if value not in allowed:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
    return value


def color(text: str) -> str:
    """``--color``: a colouring, ``area`` accepted for ``area_ratio``."""
    return {"area": "area_ratio"}.get(text, text)


def anchor(text: str) -> Anchor:
    """``--anchor K|centroid``."""
    try:
        return parse_anchor(text)
    except AnchorError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


# ----------------------------------------------------------------------------- shared options


def add_globals(parser: argparse.ArgumentParser, suppress: bool) -> None:
    """``--log-level`` and ``--mirror``; in subcommands they only override when given."""
    parser.add_argument("--log-level", choices=LEVELS, default=argparse.SUPPRESS if suppress else "warning",
                        help="messages to show on stderr (default: warning); debug also shows tracebacks")
    parser.add_argument("--mirror", choices=MIRROR_CHOICES, default=argparse.SUPPRESS if suppress else "auto",
                        help="end-pose reflection: auto detects a mirrored (y-down) pose and corrects it "
                        "(default), never keeps it, flip-y / flip-x reflect it")


def add_inputs(parser: argparse.ArgumentParser) -> None:
    """The input files (MESH POSE, a sequence, or a scene) and the options of a sequence."""
    parser.add_argument("inputs", metavar="FILE", type=Path, nargs="+",
                        help="MESH POSE: start mesh (OBJ) and end pose (keyframe .txt 'x y' per line, or OBJ); more poses, "
                        "--times or --easing make a sequence whose key 0 is the mesh; or a scene file (.json)")
    parser.add_argument("--times", type=key_time, nargs="+", default=None, metavar="T", dest="key_times",
                        help="the keys' times in seconds, the mesh's first (default 0, 1, 2, ...)")
    parser.add_argument("--easing", default=None, metavar="NAME",
                        help="easing of every segment of a sequence: linear, hold, a Penner name such as "
                        "easeInOutSine, or x1,y1,x2,y2 (a CSS cubic Bezier) (default: linear)")
    parser.add_argument("--interpolation", choices=INTERPOLATIONS, default=None,
                        help="how a sequence joins its keys (default: the scene's, else piecewise)")


def add_interp(parser: argparse.ArgumentParser, method: bool = True) -> None:
    """``--method`` (unless ``method`` is false), ``--anchor``, ``--weights``, ``--turns``."""
    if method:
        parser.add_argument("--method", choices=METHODS, default=None,
                            help="interpolation (default: the scene's, else arap)")
    parser.add_argument("--anchor", type=anchor, default=None, metavar="K|centroid",
                        help="ARAP: 0-based vertex that moves on a straight line, or the centroid "
                        "(default: vertex 0 if a triangle uses it, else the centroid)")
    parser.add_argument("--weights", choices=WEIGHTS, default=None,
                        help="ARAP triangle weights (default: the scene's, else uniform)")
    parser.add_argument("--turns", type=turns, default=0, metavar="N",
                        help=f"extra whole turns of every triangle's rotation, {TURNS.describe()} "
                        "(default: 0, angles in (-180, 180] degrees)")


def add_output(parser: argparse.ArgumentParser, what: str, out_help: str) -> None:
    """The options that ``render`` and ``export`` share."""
    add_inputs(parser)
    add_globals(parser, suppress=True)
    parser.add_argument("--out", type=Path, required=True, metavar=what, help=out_help)
    add_interp(parser)
    parser.add_argument("--frames", type=frames, default=None,
                        help=f"number of frames N, {FRAMES.describe()} (default: 100; for a sequence, duration x "
                        "fps + 1)")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar (it is shown only on a terminal, for runs longer than a second)")


def add_version(parser: argparse.ArgumentParser) -> None:
    """``--version``: the installed version."""
    try:
        version = importlib.metadata.version("shapeinterp")
    except importlib.metadata.PackageNotFoundError:  # run from a source tree that is not installed
        version = "unknown (not installed)"
    parser.add_argument("--version", action="version", version=f"{PROG} {version}",
                        help="print the installed version and exit")

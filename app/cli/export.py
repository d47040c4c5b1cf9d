"""``shapeinterp export``: the frames as mesh files (OBJ, keyframe text) or one JSON file.

::

    shapeinterp export MESH POSE --out DIR [--format obj|txt|json] [options]
"""

from __future__ import annotations

import argparse
from typing import Any

from .arguments import add_output
from .jobs import run_job

__all__ = ["add_parser", "run", "FRAME_FORMATS"]

#: What ``--format`` accepts.
FRAME_FORMATS = ("obj", "txt", "json")


def add_parser(sub: Any) -> None:  # sub: the subcommands' argparse action
    """Add the ``export`` command to the command line's subparsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = sub.add_parser("export", help="write the frames as mesh files", description="Write frame_0000.obj "
                            "... or frame_0000.txt ... into DIR, or all frames into one JSON file (an existing "
                            "DIR means DIR/frames.json). Frame i is at t = i / (N - 1).")
    add_output(parser, "DIR", "a folder of frame files (obj, txt); for json, a .json file, or a folder that "
               "gets frames.json")
    parser.add_argument("--format", choices=FRAME_FORMATS, default="obj", help="(default: obj)")
    return parser


def run(args: argparse.Namespace) -> int:
    """Run ``shapeinterp export``.

    Returns
    -------
    int
        0; failures are raised (the command line turns them into one line and an exit code).
    """
    return run_job(args, args.format, "export")

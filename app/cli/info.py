"""``shapeinterp info``: counts, mirroring, rotation and distortion summary of a mesh and pose, or a scene.

::

    shapeinterp info MESH POSE [--json] [--samples N] [options]
    shapeinterp info SCENE.json | MESH POSE1 POSE2 ... [--times T ...] [--easing NAME]
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..info import format_info, info_report
from ..limits import SAMPLES
from ..loading import load_input
from ..scenes import scene_info_input
from .arguments import EXIT_OK, add_globals, add_inputs, add_interp, samples

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:  # sub: the subcommands' argparse action
    """Add the ``info`` command to the command line's subparsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = sub.add_parser("info", help="describe a mesh and pose", description="Counts, mirroring, inverted "
                            "triangles, largest rotation, and the max and mean of each distortion measure over t "
                            "for both methods. Indices are 0-based.")
    add_inputs(parser)
    add_globals(parser, suppress=True)
    add_interp(parser, method=False)
    parser.add_argument("--samples", type=samples, default=101,
                        help=f"times sampled in [0, 1], {SAMPLES.describe()} (default: 101)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    return parser


def run(args: argparse.Namespace) -> int:
    """Run ``shapeinterp info``: print the report (a table, or JSON with ``--json``).

    Returns
    -------
    int
        0; failures are raised (the command line turns them into one line and an exit code).
    """
    if args.mesh is None:  # a scene
        report, text = scene_info_input(args)
        print(json.dumps(report, indent=2) if args.json else text)
        return EXIT_OK
    loaded = load_input(args.mesh, args.pose, args.mirror)
    report = info_report(loaded, args.mirror, args.anchor, args.weights, args.samples, args.turns)
    print(json.dumps(report, indent=2) if args.json else format_info(report))
    return EXIT_OK

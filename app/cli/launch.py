"""``shapeinterp [MESH POSE | SCENE.json]``: the app, the command line without a command.

Its inputs are checked here, with the command line's messages, before a
window opens; Dear PyGui is imported only when the window is started.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ...core import read_scene
from ..loading import default_files, load_input
from ..scenes import is_scene_file, load_scene_input
from .arguments import EXIT_FAILURE, EXIT_OK, PROG, UsageError, fail

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The app's positional words: ``MESH`` (or a scene file) and ``POSE``."""
    parser.add_argument("mesh", metavar="MESH", nargs="?", type=Path,
                        help="start mesh (OBJ), or a scene file (SCENE.json) alone")
    parser.add_argument("pose", metavar="POSE", nargs="?", type=Path, help="end pose (keyframe .txt or OBJ)")


def run(args: argparse.Namespace) -> int:
    """Open the app on ``args.mesh`` and ``args.pose``, a scene, or the bundled example.

    Returns
    -------
    int
        The app's exit code.
    """
    scene = args.mesh if args.mesh is not None and args.pose is None and is_scene_file(args.mesh) else None
    if scene is None and (args.mesh is None) != (args.pose is None):
        raise UsageError(f"give both MESH and POSE, a SCENE.json, or nothing for the bundled example "
                         f"(see '{PROG} --help')")
    if scene is not None:  # refused here, with its file and JSON location, before a window opens
        load_scene_input(read_scene(scene), interface="app")
    mesh_path, pose_path = (args.mesh, args.pose) if scene is None and args.mesh is not None else default_files()
    loaded = load_input(mesh_path, pose_path, args.mirror, interface="app")
    from ..gui.screen import no_display_reason

    reason = no_display_reason()
    if reason:  # checked before Dear PyGui, whose window library would abort the process
        return fail(reason, EXIT_FAILURE)
    from ..gui.view import run as run_window  # Dear PyGui is imported only here

    code = run_window(loaded, mesh_path, pose_path, mirror=args.mirror, scene=scene)
    return EXIT_OK if code is None else int(code)

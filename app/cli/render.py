"""``shapeinterp render``: an animation (GIF, MP4, animated PNG, WebM, PNG frames, a sprite sheet) or a
contact sheet of chosen times.

::

    shapeinterp render MESH POSE --out anim.gif|anim.mp4|anim.apng|anim.webm|DIR [options]
    shapeinterp render MESH POSE --sprite-sheet --out sheet.png [options]
    shapeinterp render MESH POSE --t 0,0.5,1 --out sheet.png [options]
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..export import format_for_path
from ..limits import FPS, SIDE, TIME, TIMES, WIREFRAME_MAX_TRIANGLES
from ..render import COLORS
from .arguments import UsageError, add_output, color, fps, size, times
from .jobs import MESH_IMAGE, run_job

__all__ = ["add_parser", "run"]


def add_parser(sub: Any) -> None:  # sub: the subcommands' argparse action
    """Add the ``render`` command to the command line's subparsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = sub.add_parser("render", help="render an animation or frames at chosen times",
                            description="Render the interpolation as a GIF, an MP4, an animated PNG "
                            "or a WebM (both transparent), PNG frames (frame_0000.png ...) in a directory or a "
                            "sprite sheet (--sprite-sheet); with --t, the frames at those times as one "
                            "PNG contact sheet, each picture labelled with its method and t. An existing "
                            "directory is replaced only if it holds nothing but frame files.")
    add_output(parser, "anim.gif|anim.mp4|anim.apng|anim.webm|DIR|sheet.png",
               "a .gif or .mp4 file, an animated PNG (.apng) or a VP9 video with alpha (.webm) on a transparent "
               "background, else a folder of PNG frames (a name without a suffix, or an existing directory); "
               "with --t, a .png file (the contact sheet); with --sprite-sheet, a .png file (the atlas)")
    parser.add_argument("--sprite-sheet", action="store_true",
                        help="every frame in one transparent PNG atlas (--out sheet.png) and their rectangles and "
                        "durations in sheet.json beside it (TexturePacker's JSON hash: Phaser, Godot, Unity)")
    parser.add_argument("--t", type=times, action="extend", metavar="T[,T...]", dest="times",
                        help=f"render only the frames at these times (repeat it or give a list; {TIMES.describe()} "
                        f"times in {TIME.describe()}, outside 0..1 extrapolates) into one .png; --frames is "
                        "then unused")
    parser.add_argument("--fps", type=fps, default=None,
                        help=f"frames per second, {FPS.describe()} (default: the scene's, else 30)")
    parser.add_argument("--size", type=size, default=(800, 800), metavar="WxH",
                        help=f"size of one picture, each side {SIDE.describe()} pixels (default: 800x800)")
    parser.add_argument("--color", type=color, choices=COLORS, default="plain",
                        help="triangle colors: plain, or a distortion measure (default: plain; 'area' is "
                        "accepted for area_ratio)")
    parser.add_argument("--onion", action="store_true", help="draw the start and end outlines")
    parser.add_argument("--side-by-side", action="store_true",
                        help="linear and ARAP next to each other (with --t, a row per method)")
    parser.add_argument("--wireframe", action=argparse.BooleanOptionalAction, default=None,
                        help=f"draw the triangle edges (default: only for meshes of at most "
                        f"{WIREFRAME_MAX_TRIANGLES:,} triangles)")
    parser.add_argument("--texture", type=Path, metavar="IMAGE", default=None, nargs="?", const=MESH_IMAGE,
                        help="draw IMAGE on the mesh through its texture coordinates (OBJ 'vt', u right, v up), "
                        "on a transparent background in PNG, GIF, APNG, WebM and sprite sheets (MP4: white); "
                        "without IMAGE, the mesh's own image (its .mtl map_Kd, as 'shapeinterp mesh' writes it)")
    return parser


def run(args: argparse.Namespace) -> int:
    """Run ``shapeinterp render``.

    Returns
    -------
    int
        0; failures are raised (the command line turns them into one line and an exit code).
    """
    if args.times is not None and args.out.suffix.lower() != ".png":
        raise UsageError(f"--out: with --t, give a .png file for the contact sheet, got {args.out}")
    if args.sprite_sheet:
        if args.times is not None:
            raise UsageError("--sprite-sheet holds every frame of the animation; --t picks times for a contact "
                             "sheet: give one of them")
        if args.out.suffix.lower() != ".png":
            raise UsageError(f"--out: with --sprite-sheet, give a .png file for the atlas, got {args.out}")
        return run_job(args, "sprites", "render")
    return run_job(args, "png" if args.times is not None else format_for_path(args.out), "render")

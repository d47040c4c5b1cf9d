"""``shapeinterp export``: the frames as mesh files (OBJ, keyframe text), one JSON file, or a glTF animation.

::

    shapeinterp export MESH POSE --out DIR [--format obj|txt|json] [options]
    shapeinterp export MESH POSE --format gltf --out anim.glb|anim.gltf [--tolerance F | --fps N] [options]
    shapeinterp export MESH POSE --format gltf --out anim.glb --bones N [--frames N | --fps N] [options]
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path
from typing import Any

from ...core import MEASURES, OptionError, display_path
from ..colors import COLORS
from ...core.keyframes import frame_count
from ...core.options import check_number
from ..export import ExportJob, export_animation
from ..export.sampling import DEFAULT_TOLERANCE
from ..limits import FRAMES, GLTF_TOLERANCE
from ..loading import load_input
from ..scenes import scene_job_input
from .arguments import EXIT_OK, PROG, UsageError, add_output, color, fps, frames
from .jobs import MESH_IMAGE, Progress, log_warnings, run_job, texture

__all__ = ["add_parser", "run", "FRAME_FORMATS", "GLTF_COLORS", "tolerance", "bones"]

#: What ``--format`` accepts.
FRAME_FORMATS = ("obj", "txt", "json", "gltf")
#: What ``--color`` of a glTF export accepts: the app's colours (:data:`app.colors.COLORS`), and ``distortion``
#: for the first measure.
GLTF_COLORS = (*COLORS, "distortion")


def bones(text: str) -> int:
    """``--bones``: a whole number > 0 (at most the mesh's vertices, checked with the mesh)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive whole number of bones, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number of bones, got {value}")
    return value


def tolerance(text: str) -> float:
    """``--tolerance``: a finite number > 0 (:func:`core.options.check_number`) in :data:`app.limits.GLTF_TOLERANCE`."""
    try:
        value: object = float(text)
    except ValueError:
        value = text
    try:
        number = check_number("tolerance", value, above=0)
    except OptionError as exc:
        raise argparse.ArgumentTypeError(f"{exc} (a fraction of the start pose's bounding-box diagonal)") from None
    if number not in GLTF_TOLERANCE:
        raise argparse.ArgumentTypeError(f"tolerance must be in {GLTF_TOLERANCE.describe()} (a fraction of the "
                                         f"start pose's bounding-box diagonal); got {number:g}")
    return number


class _Given(argparse.Action):
    """``--frames N``: stores N and that it was given (the two-pose default of 100 fills it in otherwise)."""

    def __call__(self, parser: Any, namespace: argparse.Namespace, values: Any, option_string: Any = None) -> None:
        setattr(namespace, self.dest, values)
        namespace.frames_given = True


class _Uniform(argparse.Action):
    """``--fps N``: stores N and asks for uniform samples (the two-pose default fps would hide that it was given)."""

    def __call__(self, parser: Any, namespace: argparse.Namespace, values: Any, option_string: Any = None) -> None:
        setattr(namespace, self.dest, values)
        namespace.uniform = True


def add_parser(sub: Any) -> None:  # sub: the subcommands' argparse action
    """Add the ``export`` command to the command line's subparsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = sub.add_parser("export", help="write the frames as mesh files or a glTF animation",
                            description="Write frame_0000.obj ... or frame_0000.txt ... into DIR, or all frames "
                            "into one JSON file (an existing DIR means DIR/frames.json). Frame i is at "
                            "t = i / (N - 1). --format gltf writes a glTF 2.0 animation (.glb, or .gltf with "
                            "its buffer embedded): the mesh at z = 0 and its motion as morph targets, sampled "
                            "adaptively within --tolerance, or uniformly with --fps.", conflict_handler="resolve")
    add_output(parser, "DIR|anim.glb", "a folder of frame files (obj, txt); for json, a .json file, or a folder "
               "that gets frames.json; for gltf, a .glb or .gltf file")
    parser.add_argument("--format", choices=FRAME_FORMATS, default="obj", help="(default: obj)")
    parser.set_defaults(uniform=False, frames_given=False)
    parser.add_argument("--frames", type=frames, default=None, action=_Given,  # the shared one, told apart when given
                        help=f"number of frames N, {FRAMES.describe()}, not for gltf (default: 100; for a sequence, "
                        "duration x fps + 1)")
    parser.add_argument("--tolerance", type=tolerance, default=None, metavar="F",
                        help="gltf: largest distance between the player's blend of the samples and the frames, "
                        f"as a fraction of the start pose's bounding-box diagonal (a scene's rest mesh's), in "
                        f"{GLTF_TOLERANCE.describe()} (default: {DEFAULT_TOLERANCE:g})")
    parser.add_argument("--fps", type=fps, default=None, action=_Uniform, metavar="N",
                        help="gltf: uniform samples instead, N a second (two poses: N + 1 from t = 0 to 1), "
                        "plus every key time")
    parser.add_argument("--color", type=color, choices=GLTF_COLORS, default="plain",
                        help="gltf: plain, or vertex colours of a distortion measure ('distortion': "
                        f"{MEASURES[0]}) (default: plain)")
    parser.add_argument("--texture", type=Path, metavar="IMAGE", default=None, nargs="?",
                        const=MESH_IMAGE, help="gltf: embed IMAGE as the mesh's texture (default: the image the "
                        "mesh or scene names, if it has texture coordinates)")
    parser.add_argument("--no-texture", action="store_true", help="gltf: no texture, even if the mesh names one")
    parser.add_argument("--bones", type=bones, default=None, metavar="N",
                        help="gltf: N bones fitted to the frames (a skin with joint animation, linear blend "
                        "skinning by Dem Bones: pip install py-dem-bones) instead of morph targets; samples at "
                        "the frame times (--frames / --fps) and the key times")
    return parser


def run(args: argparse.Namespace) -> int:
    """Run ``shapeinterp export``.

    Returns
    -------
    int
        0; failures are raised (the command line turns them into one line and an exit code).
    """
    if args.format != "gltf":
        given = [flag for flag, value in (("--tolerance", args.tolerance), ("--fps", args.uniform or None),
                                          ("--color", None if args.color == "plain" else args.color),
                                          ("--texture", args.texture), ("--no-texture", args.no_texture or None),
                                          ("--bones", args.bones))
                 if value is not None]
        if given:
            raise UsageError(f"{', '.join(given)}: only for --format gltf")
        return run_job(args, args.format, "export")
    return _run_gltf(args)


class _Sampled(Progress):
    """The progress bar, and the glTF export's summary when it comes."""

    summary: Any = None

    def sampled(self, summary: Any) -> None:
        self.summary = summary


def _run_gltf(args: argparse.Namespace) -> int:
    color = MEASURES[0] if args.color == "distortion" else args.color
    if args.no_texture and args.texture is not None:
        raise UsageError("--texture and --no-texture: give one of them")
    if args.bones is not None and args.tolerance is not None:
        raise UsageError("--bones with --tolerance: the bones are sampled at the frame times (--frames / --fps) "
                         "and the key times, not adaptively")
    if args.bones is not None and color != "plain":
        raise UsageError(f"--bones with --color {args.color}: vertex colours would show the frames' distortion, "
                         "not the skin's; bones are plain or textured")
    if args.uniform and args.tolerance is not None:
        raise UsageError("--fps and --tolerance: give one of them (--fps: uniform samples, N a second; "
                         "--tolerance: adaptive samples within F)")
    if args.frames_given and args.bones is None:  # bones are fitted at the frame times (--frames / --fps)
        raise UsageError("--frames: not for --format gltf; give one of --tolerance (adaptive samples, the "
                         "default) and --fps (uniform samples)")
    if args.mesh is None:  # a scene: --fps has replaced its fps, so its frames are the uniform samples
        job, notes = scene_job_input(args, "gltf")
        log_warnings(notes)
    else:
        loaded = load_input(args.mesh, args.pose, args.mirror)
        log_warnings(loaded.warnings)
        frames = frame_count(1.0, args.fps) if args.uniform else args.frames
        job = ExportJob(mesh=loaded.mesh, Q=loaded.pose.positions, out=args.out, format="gltf", method=args.method,
                        anchor=args.anchor, weights=args.weights, frames=frames, fps=args.fps, turns=args.turns)
    if args.texture is None and not args.no_texture and color == "plain" and job.mesh.uv is not None \
            and job.mesh.image:
        args.texture = MESH_IMAGE  # the image the mesh (or the scene) names
    image = None if args.no_texture else texture(args, job.mesh)
    job = dataclasses.replace(job, color=color, texture=image, uniform=bool(args.uniform) or args.bones is not None,
                              bones=args.bones,
                              tolerance=DEFAULT_TOLERANCE if args.tolerance is None else args.tolerance)
    bar = _Sampled("export", enabled=not args.quiet and _isatty())
    with bar:
        path = export_animation(job, progress=bar)
    summary = bar.summary
    if summary is not None and not job.uniform and summary.deviation > job.tolerance:
        log_warnings([f"the blend of the samples misses the frames by {summary.deviation:.3g} of the bounding-box "
                      f"diagonal, more than --tolerance {job.tolerance:g}: the animation jumps (a hold easing?), "
                      "which a linear blend cannot follow; the samples close in on it to a few float32 steps of its time"])
    print(f"{PROG}: wrote {display_path(path)} (gltf, {summary.describe() if summary else 'no summary'})")
    return EXIT_OK


def _isatty() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False

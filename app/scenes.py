"""Scenes for the command line (and the app): which inputs make one, loading it, its report, saving it.

``shapeinterp render|export|info`` take either a scene file (``SCENE.json``,
:mod:`core.scene`) or a mesh and poses: ``MESH POSE`` is today's two-pose
interpolation, ``MESH POSE1 POSE2 ...`` (or ``MESH POSE`` with ``--times``
or ``--easing``) a scene made on the fly, key 0 being the mesh at the first
time (:func:`core.scene.scene_of`). Command-line options given explicitly
(``--method``, ``--anchor``, ``--weights``, ``--fps``, ``--interpolation``)
override the scene's fields.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..core.keyframes import frame_count
from ..core import ArrayError, parse_easing
from ..core import LoadedScene, Scene, display_path, format_scene, load_scene, read_scene, scene_of
from .atomic import atomic_file
from .info import distortion_lines, distortion_summary
from .loading import collected_warnings

if TYPE_CHECKING:  # imported where used: app.export imports this module's users
    from .export import ExportJob

__all__ = ["SCENE_SUFFIX", "is_scene_file", "wants_scene", "scene_from_inputs", "load_scene_input",
           "scene_job_input", "scene_info_input", "scene_info_report", "format_scene_info", "save_scene"]

SCENE_SUFFIX = ".json"


def is_scene_file(path: str | os.PathLike[str]) -> bool:
    """True for a path that names a scene file (its suffix is ``.json``)."""
    return Path(path).suffix.lower() == SCENE_SUFFIX


def wants_scene(inputs: Sequence[str | os.PathLike[str]], times: Sequence[float] | None = None,
                easing: str | None = None) -> bool:
    """Whether the command line's inputs make a scene rather than today's two-pose interpolation.

    Parameters
    ----------
    inputs : sequence of path
        The positional words: ``SCENE`` or ``MESH POSE [POSE ...]``.
    times : sequence of float or None
        ``--times``.
    easing : str or None
        ``--easing``.

    Returns
    -------
    bool
        True for one scene file, more than one pose, or ``--times`` /
        ``--easing`` with one pose.
    """
    return (len(inputs) == 1 and is_scene_file(inputs[0])) or len(inputs) > 2 or times is not None \
        or easing is not None


def scene_from_inputs(inputs: Sequence[str | os.PathLike[str]], times: Sequence[float] | None = None, easing: str | None = None,
                      mirror: str = "auto") -> Scene:
    """The scene of the command line's inputs (see :func:`wants_scene`).

    Parameters
    ----------
    inputs : sequence of path
    times : sequence of float or None
        One per key, the mesh's included (default 0, 1, 2, ...).
    easing : str or None
        The easing of every segment (default linear).
    mirror : str
        How the pose files are read (a scene file says it per key).

    Returns
    -------
    core.Scene

    Raises
    ------
    core.InputError
        A bad scene file.
    core.ArrayError
        Times that do not fit the keys, a bad easing.
    """
    if len(inputs) == 1:
        return read_scene(inputs[0])
    for flag, check in (("--easing", lambda: parse_easing("linear" if easing is None else _easing_words(easing))),
                        ("--times", lambda: scene_of(inputs[0], inputs[1:], times))):
        try:
            check()
        except ArrayError as exc:
            raise ArrayError(f"{flag}: {exc}") from None
    return scene_of(inputs[0], inputs[1:], times, parse_easing("linear" if easing is None else _easing_words(easing)),
                    mirror=mirror)


def _easing_words(text: str) -> str | list[float]:
    """``--easing``: a name, or ``x1,y1,x2,y2`` for a cubic Bezier."""
    parts = text.split(",")
    if len(parts) == 4:
        try:
            return [float(p) for p in parts]
        except ValueError:
            pass
    return text


def _scene_of_args(args: argparse.Namespace) -> Scene:
    """The scene of a command line, with the options given on it in place of its fields."""
    scene = scene_from_inputs(args.inputs, args.key_times, args.easing, args.mirror)
    given = {name: getattr(args, name, None) for name in ("method", "weights", "interpolation", "anchor")}
    fps = getattr(args, "fps", None)
    if fps is not None:
        given["fps"] = fps
    return dataclasses.replace(scene, **{k: v for k, v in given.items() if v is not None})


def scene_job_input(args: argparse.Namespace, fmt: str) -> tuple[ExportJob, tuple[str, ...]]:
    """The export job of ``render`` or ``export`` on a scene (``args.mesh`` None).

    Parameters
    ----------
    args : argparse.Namespace
        The command's arguments (:func:`app.cli.build_parsers`).
    fmt : str
        The output format.

    Returns
    -------
    job : app.export.ExportJob
    warnings : tuple of str
    """
    from .export import ExportJob  # not at import: app.info imports app.export, which imports this module's users

    scene = _scene_of_args(args)
    loaded, notes = load_scene_input(scene)
    job = ExportJob(
        mesh=loaded.mesh, Q=loaded.poses[-1], out=args.out, format=fmt, method=scene.method, anchor=scene.anchor,
        weights=scene.weights, frames=args.frames or frame_count(scene.duration, scene.fps), fps=scene.fps, size=getattr(args, "size", (800, 800)),
        color=getattr(args, "color", "plain"), onion=getattr(args, "onion", False),
        side_by_side=getattr(args, "side_by_side", False), turns=args.turns,
        wireframe=getattr(args, "wireframe", None), times=getattr(args, "times", None), scene=loaded)
    return job, notes


def scene_info_input(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """``info`` on a scene (``args.mesh`` None): the report and its table.

    Returns
    -------
    report : dict
    text : str
    """
    scene = _scene_of_args(args)
    loaded, notes = load_scene_input(scene)
    turns = [key.turns + args.turns for key in scene.keys[:-1]]
    report = scene_info_report(loaded, notes, args.samples, turns=turns)
    return report, format_scene_info(report)


def load_scene_input(scene: Scene, interface: str = "cli") -> tuple[LoadedScene, tuple[str, ...]]:
    """Read a scene's mesh and poses, collecting warnings instead of printing them.

    Returns
    -------
    loaded : core.LoadedScene
    warnings : tuple of str
    """
    with collected_warnings(interface) as notes:
        loaded = load_scene(scene)
    return loaded, tuple(notes)


def scene_info_report(loaded: LoadedScene, warnings: Iterable[str] = (), samples: int = 101,
                      **options: Any) -> dict[str, Any]:
    """What ``shapeinterp info SCENE`` shows, as plain data.

    Parameters
    ----------
    loaded : core.LoadedScene
    warnings : tuple of str
        From loading.
    samples : int
        Times sampled from the first key to the last.
    **options
        Arguments of :meth:`core.Scene.interpolator` (``turns`` ...).

    Returns
    -------
    dict
        JSON-ready; indices are 0-based.
    """
    scene, mesh = loaded.scene, loaded.mesh
    with collected_warnings("cli") as notes:
        arap = loaded.interpolator("arap", **options)
    linear = loaded.interpolator("linear", **options)
    labels, count = mesh.components()
    return {
        "scene": None if scene.path is None else str(scene.path), "mesh": str(mesh.path),
        "vertices": mesh.n_vertices, "triangles": mesh.n_faces, "components": int(count),
        "fps": scene.fps, "duration": scene.duration, "interpolation": arap.interpolation,
        "stretch": arap.stretch, "anchor": arap.anchor, "weights": arap.weights,
        "keys": [{"time": key.time, "pose": None if key.pose is None else str(key.pose),
                  "easing": key.easing.spec, "mirrored": mirrored, "turns": turn}
                 for key, mirrored, turn in zip(scene.keys, loaded.mirrored, (*arap.turns, 0))],
        "distortion": {"samples": int(samples), "linear": distortion_summary(linear, samples),
                       "arap": distortion_summary(arap, samples)},
        "warnings": list(warnings) + notes,
    }


def format_scene_info(report: dict[str, Any]) -> str:
    """The report of :func:`scene_info_report` as a table."""
    def name(path: str | None) -> str:
        return "(the mesh)" if path is None else display_path(path)

    lines = [
        f"scene        {name(report['scene'])}",
        f"mesh         {display_path(report['mesh'])}: {report['vertices']:,} vertices, "
        f"{report['triangles']:,} triangles, {report['components']} component{'s' * (report['components'] != 1)}",
        f"timing       {len(report['keys'])} keys over {report['duration']:g} s at {report['fps']:g} fps, "
        f"{report['interpolation']}, {report['stretch']} stretch",
        f"ARAP         anchor {report['anchor']}, {report['weights']} weights",
        "",
        "  key   time (s)  pose                       easing            turns",
    ]
    for k, key in enumerate(report["keys"]):
        easing = key["easing"] if isinstance(key["easing"], str) else "bezier " + ",".join(f"{v:g}" for v in key["easing"])
        mirrored = f" (mirrored: {key['mirrored']})" if key["mirrored"] else ""
        lines.append(f"  {k:>3}  {key['time']:>9g}  {name(key['pose']) + mirrored:<26} {easing:<17} {key['turns']:>5}")
    return "\n".join(lines + distortion_lines(report, "the keys' times", "time"))


def save_scene(path: str | os.PathLike[str], scene: Scene) -> Path:
    """Write a scene file atomically (whole or not at all, :mod:`app.atomic`).

    Parameters
    ----------
    path : str or os.PathLike
    scene : core.Scene
        Its paths are written relative to ``path``'s folder.

    Returns
    -------
    pathlib.Path
    """
    target = Path(path)
    text = format_scene(scene, target)
    with atomic_file(target) as tmp:
        Path(tmp).write_text(text, encoding="utf-8", newline="\n")
    return target

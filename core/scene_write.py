"""Writing a scene file that :func:`core.scene_read.read_scene` reads back as the same scene."""

from __future__ import annotations

import json
import os
from pathlib import Path

from .handles import handle_members
from .mesh import is_integer
from .scene_model import FORMAT, VERSION, Scene
from .textio import write_text

__all__ = ["format_scene", "write_scene"]


def format_scene(scene: Scene, path: str | os.PathLike[str]) -> str:
    """The JSON text of a scene to be saved as ``path``.

    Parameters
    ----------
    scene : Scene
    path : str or os.PathLike
        Where it will be written: file paths are written relative to its
        folder (absolute if they cannot be, e.g. on another drive).

    Returns
    -------
    str
        JSON with a field per line and a key per line, LF line ends, a
        final LF. Defaults are written too, except no image, and a key's
        linear easing, auto mirror, 0 turns and no handles.
    """
    folder = os.path.dirname(os.path.abspath(os.fspath(path)))

    def rel(p: str | os.PathLike[str]) -> str:
        try:
            return Path(os.path.relpath(os.path.abspath(p), folder)).as_posix()
        except ValueError:  # another drive
            return Path(os.path.abspath(p)).as_posix()

    anchor = list(scene.anchor) if isinstance(scene.anchor, tuple) else scene.anchor
    head: dict[str, object] = {
        "format": FORMAT, "version": VERSION, "mesh": rel(scene.mesh),
        **({} if scene.image is None else {"image": rel(scene.image)}), "fps": scene.fps,
        "method": scene.method, "interpolation": scene.interpolation, "anchor": anchor,
        "weights": scene.weights, "stretch": scene.stretch}
    lines = ["{"] + [f"  {json.dumps(name)}: {json.dumps(value)}," for name, value in head.items()]
    lines.append('  "keys": [')
    for k, key in enumerate(scene.keys):
        entry: dict[str, object] = {"time": key.time, "pose": None if key.pose is None else rel(key.pose)}
        if key.easing.spec != "linear":
            entry["easing"] = key.easing.spec
        if key.mirror != "auto":
            entry["mirror"] = key.mirror
        if key.turns:
            entry["turns"] = key.turns
        if key.handles:
            entry["handles"] = [int(h) if is_integer(h) else [int(v) for v in handle_members(h)] for h in key.handles]
        lines.append("    " + json.dumps(entry) + ("," if k < len(scene.keys) - 1 else ""))
    lines += ["  ]", "}"]
    return "\n".join(lines) + "\n"


def write_scene(path: str | os.PathLike[str], scene: Scene) -> None:
    """Write a scene file that :func:`read_scene` reads back as the same scene.

    Not atomic (see :func:`core.textio.write_text`): replacing a file
    safely is the caller's job (the app uses ``app/atomic.py``).

    Parameters
    ----------
    path : str or os.PathLike
    scene : Scene

    Raises
    ------
    OSError
    """
    write_text(path, format_scene(scene, path))

"""Scene files: an animation saved as JSON (format ``shapeinterp-scene``, version 1).

::

    {"format": "shapeinterp-scene", "version": 1, "mesh": "man.obj", "image": "man.png", "fps": 30,
     "method": "arap", "interpolation": "smooth", "anchor": 0, "weights": "uniform",
     "keys": [{"time": 0.0, "pose": null},
              {"time": 1.0, "pose": "arm_up.txt", "easing": "easeInOutSine", "handles": [12, [40, 41, 42]]},
              {"time": 2.0, "pose": null, "easing": [0.42, 0, 0.58, 1]}]}

Fields (``format``, ``version``, ``mesh`` and ``keys`` are required, the
others have the defaults of :data:`DEFAULTS`):

- ``mesh``: the rest mesh (OBJ); paths are relative to the scene file's
  folder (absolute ones are kept);
- ``image`` (optional): the picture the mesh's texture coordinates (OBJ
  ``vt``) map onto it, instead of the one its ``.mtl`` names (``shapeinterp
  mesh`` writes both); only for a mesh with texture coordinates;
- ``fps`` (a positive number, at most ``MAX_FPS`` = 240), ``method`` (``core.METHODS``),
  ``interpolation`` (``core.keyframes.INTERPOLATIONS``), ``anchor`` (a
  vertex index, a list of them, ``"centroid"``, or null for the default),
  ``weights`` (``core.WEIGHTS``), ``stretch`` (``core.keyframes.STRETCHES``);
- ``keys``: at least two, at strictly increasing ``time`` (seconds). A
  key's ``pose`` is a pose file (keyframe text or OBJ, as ``read_pose``
  takes) or null (the mesh's own vertices); ``easing`` (default
  ``"linear"``, :mod:`core.easing`) and ``turns`` (default 0, whole turns
  added to the segment's rotation) belong to the segment that starts at
  the key, so the last key takes no turns; ``mirror`` (default ``"auto"``,
  ``core.MIRROR_CHOICES``) is how its pose file is read; ``handles``
  (default none) are the app's Pose mode handles the key was posed with,
  each a 0-based vertex index (a pin) or a list of them (a region held
  rigid), so that posing the key again starts from them.

Unknown fields are refused (a misspelt field would otherwise be silently
ignored), and every error names the file and the JSON location:
``scene.json: keys[2].time: must be greater than keys[1].time (1.0), got 0.5``;
so are files of any other shape: lists and objects nested more than
``MAX_DEPTH`` deep, numbers too large to use (``1e999``, an integer of
100,000 digits), each naming where it is and what is allowed.
:func:`read_scene` and :func:`write_scene` round-trip; :func:`load_scene`
then reads the mesh and the poses and :meth:`Scene.interpolator` builds the
:class:`~core.keyframes.KeyframeInterpolator`.

The modules: :mod:`core.scene_model` (the dataclasses, the format's
constants, :class:`SceneError`), :mod:`core.scene_read` (the JSON and its
checks), :mod:`core.scene_write` (the writer) and this one (loading a
scene's files, scenes made on the fly, and every public name of the others).
"""

from __future__ import annotations

import copy
import dataclasses
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .anchor import resolve_anchor
from .deform import handle_members
from .arraytypes import FloatArray
from .easing import Easing, EasingSpec, parse_easing
from .errors import AnchorError, ArrayError, InputError, display_path
from .keyframes import INTERPOLATIONS as INTERPOLATIONS  # given here too, as before
from .keyframes import check_key_times
from .obj import read_mesh
from .pose import load_pose
from .scene_model import (DEFAULTS, FIELDS, FORMAT, KEY_FIELDS, MAX_FPS, VERSION, LoadedScene, Scene,  # noqa: F401
                          SceneError, SceneKey)
from .scene_read import MAX_DEPTH, HugeNumber, parse_scene, read_scene  # noqa: F401
from .scene_write import format_scene, write_scene

__all__ = ["FORMAT", "VERSION", "DEFAULTS", "MAX_FPS", "MAX_DEPTH", "SceneError", "SceneKey", "Scene", "LoadedScene",
           "read_scene", "parse_scene", "format_scene", "write_scene", "load_scene", "scene_of"]

# --- loading the files -------------------------------------------------------------------

def load_scene(scene: Scene | str | os.PathLike[str]) -> LoadedScene:
    """Read a scene's mesh and poses, and check its anchor against the mesh.

    Parameters
    ----------
    scene : Scene, or the path of a scene file

    Returns
    -------
    LoadedScene

    Raises
    ------
    InputError
        The reader's error for a bad mesh or pose file (naming that file
        and line); a ``SceneError`` for an anchor or a handle's vertex the
        mesh does not have, or an image for a mesh without texture
        coordinates.
    """
    if not isinstance(scene, Scene):
        scene = read_scene(scene)
    with _naming(scene, "mesh"):
        mesh = read_mesh(scene.mesh)
    if scene.image is not None:  # the scene's picture instead of the one the mesh's .mtl names
        if mesh.uv is None:
            raise SceneError(f"{display_path(scene.mesh)} has no texture coordinates (OBJ 'vt' lines, faces "
                             "'f v/vt') to map the image with; give a mesh made by 'shapeinterp mesh', or no image",
                             None if scene.path is None else str(scene.path), "image")
        mesh = dataclasses.replace(mesh, image=str(scene.image))
    poses: list[FloatArray] = []
    mirrored: list[str | None] = []
    for k, key in enumerate(scene.keys):
        if key.pose is None:
            poses.append(mesh.vertices)
            mirrored.append(None)
            continue
        with _naming(scene, f"keys[{k}].pose"):
            pose = load_pose(key.pose, mesh, key.mirror)
        poses.append(pose.positions)
        mirrored.append(pose.mirrored)
    for k, key in enumerate(scene.keys):
        for j, handle in enumerate(key.handles):
            outside = [v for v in handle_members(handle) if v >= mesh.n_vertices]
            if outside:
                raise SceneError(f"vertex {outside[0]} is not in the mesh, which has {mesh.n_vertices} vertices "
                                 f"(0..{mesh.n_vertices - 1})", None if scene.path is None else str(scene.path),
                                 f"keys[{k}].handles[{j}]")
    if scene.anchor is not None:
        try:
            resolve_anchor(scene.anchor, mesh.components()[0])
        except AnchorError as exc:
            raise SceneError(str(exc), None if scene.path is None else str(scene.path), "anchor") from None
    return LoadedScene(scene, mesh, tuple(poses), tuple(mirrored))


@contextmanager
def _naming(scene: Scene, location: str) -> Iterator[None]:
    """Add to a reader's error (which names its own file and line) where the scene refers to that file."""
    try:
        yield
    except InputError as exc:
        if scene.path is None:
            raise
        error = copy.copy(exc)
        error.reason = f"{exc.reason} ({location} of {display_path(scene.path)})"
        error.args = (error._format(),)
        raise error from None


def scene_of(mesh_path: str | os.PathLike[str], poses: Sequence[str | os.PathLike[str]],
             times: Sequence[float] | None = None, easing: EasingSpec | Easing = "linear", **fields: Any) -> Scene:
    """A scene made on the fly: key 0 is the mesh at its time, then one key per pose file.

    Parameters
    ----------
    mesh_path : str or os.PathLike
    poses : sequence of str or os.PathLike
    times : sequence of float, optional
        One per key, the mesh's included (default 0, 1, 2, ...).
    easing : easing spec
        Of every segment.
    **fields
        Other fields of :class:`Scene` (``fps``, ``method``, ``anchor`` ...);
        ``mirror`` and ``turns`` are given to every key.

    Returns
    -------
    Scene

    Raises
    ------
    ArrayError
        Times that are not increasing (``keys[2].time: ...``), a count of
        times that is not one per key, a bad easing.
    """
    count = len(poses) + 1
    given: list[float] = list(range(count)) if times is None else list(times)
    if len(given) != count:
        raise ArrayError(f"expected {count} times (the mesh's and one per pose), got {len(given)}")
    checked = check_key_times(given)
    segment = parse_easing(easing)
    mirror, turns = fields.pop("mirror", "auto"), fields.pop("turns", 0)
    paths: list[Path | None] = [None, *(Path(p) for p in poses)]
    keys = tuple(SceneKey(t, p, segment, mirror if p is not None else "auto", turns if k < count - 1 else 0)
                 for k, (t, p) in enumerate(zip(checked, paths)))
    return Scene(mesh=Path(mesh_path), keys=keys, **fields)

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
- ``fps`` (a positive number), ``method`` (``core.METHODS``),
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
``scene.json: keys[2].time: must be greater than keys[1].time (1.0), got 0.5``.
:func:`read_scene` and :func:`write_scene` round-trip; :func:`load_scene`
then reads the mesh and the poses and :meth:`Scene.interpolator` builds the
:class:`~core.keyframes.KeyframeInterpolator`.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import numbers
import os
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from .anchor import CENTROID, resolve_anchor
from .deform import handle_members
from .easing import Easing, parse_easing
from .errors import AnchorError, ArrayError, InputError, display_path
from .interpolate import MAX_TURNS, METHODS, WEIGHTS
from .keyframes import INTERPOLATIONS, STRETCHES, KeyframeInterpolator, check_key_times
from .mesh import Mesh, is_integer
from .obj import read_mesh
from .pose import MIRROR_CHOICES, load_pose
from .textio import as_path, read_bytes, to_text, write_text

__all__ = ["FORMAT", "VERSION", "DEFAULTS", "SceneError", "SceneKey", "Scene", "LoadedScene",
           "read_scene", "parse_scene", "format_scene", "write_scene", "load_scene", "scene_of"]

FORMAT = "shapeinterp-scene"
VERSION = 1
#: The optional top-level fields and their defaults.
DEFAULTS = {"fps": 30.0, "method": "arap", "interpolation": "piecewise", "anchor": None,
            "weights": "uniform", "stretch": "linear"}
_TOP = ("format", "version", "mesh", "image", *DEFAULTS, "keys")
_KEY = ("time", "pose", "easing", "mirror", "turns", "handles")


class SceneError(InputError):
    """A scene file that cannot be used: names the file and the JSON location.

    Parameters
    ----------
    message : str
        What was expected and what was found.
    path : str or None
        The scene file.
    location : str or None
        The JSON location, e.g. ``"keys[2].time"``.
    line : int or None
        The 1-based line, for JSON that does not parse.

    Attributes
    ----------
    location : str or None
    """

    def __init__(self, message: str, path: str | None = None, location: str | None = None,
                 line: int | None = None):
        self.location = location
        super().__init__(message if location is None else f"{location}: {message}", path, line)


@dataclass(frozen=True)
class SceneKey:
    """One key of a scene.

    Attributes
    ----------
    time : float
    pose : pathlib.Path or None
        The pose file (None: the mesh's own vertices).
    easing : Easing
    mirror : str
    turns : int
    handles : tuple of (int or tuple of int)
        Pose mode handles: vertices, or tuples of them (rigid regions).
    """

    time: float
    pose: Path | None = None
    easing: Easing = field(default_factory=lambda: Easing("linear"))
    mirror: str = "auto"
    turns: int = 0
    handles: tuple = ()


@dataclass(frozen=True)
class Scene:
    """A scene as read from (or to be written to) a file.

    Attributes
    ----------
    mesh : pathlib.Path
    keys : tuple of SceneKey
    fps : float
    method, interpolation, weights, stretch : str
    anchor : int, "centroid", tuple of int or None
    image : pathlib.Path or None
        The mesh's texture image, if the scene names one.
    path : pathlib.Path or None
        The file it was read from, if any (for messages).
    """

    mesh: Path
    keys: tuple
    fps: float = DEFAULTS["fps"]
    method: str = DEFAULTS["method"]
    interpolation: str = DEFAULTS["interpolation"]
    anchor: object = DEFAULTS["anchor"]
    weights: str = DEFAULTS["weights"]
    stretch: str = DEFAULTS["stretch"]
    image: Path | None = None
    path: Path | None = field(default=None, compare=False)

    @property
    def times(self) -> tuple:
        """tuple of float : the key times."""
        return tuple(key.time for key in self.keys)

    @property
    def duration(self) -> float:
        """float : from the first key to the last, in seconds."""
        return self.keys[-1].time - self.keys[0].time

    def interpolator(self, mesh: Mesh, poses, method: str | None = None, **options) -> KeyframeInterpolator:
        """The sequence of this scene for its loaded mesh and poses.

        Parameters
        ----------
        mesh : Mesh
        poses : sequence of (n, 2) arrays
            One per key (``LoadedScene.poses``).
        method : {"arap", "linear"}, optional
            Another method than the scene's (e.g. for side-by-side pictures).
        **options
            Overrides of the constructor's other arguments (``solver``,
            ``threads``, ``anchor`` ...).

        Returns
        -------
        KeyframeInterpolator
        """
        keys = [(key.time, pose, key.easing) for key, pose in zip(self.keys, poses)]
        arguments = dict(method=method or self.method, interpolation=self.interpolation, anchor=self.anchor,
                         weights=self.weights, stretch=self.stretch,
                         turns=[key.turns for key in self.keys[:-1]])
        arguments.update(options)
        return KeyframeInterpolator(mesh, None, keys, **arguments)  # the validated Mesh, not checked again


@dataclass(frozen=True)
class LoadedScene:
    """A scene with its mesh and poses read.

    Attributes
    ----------
    scene : Scene
    mesh : Mesh
    poses : tuple of (n, 2) float64 arrays
        One per key: the pose file's positions, or the mesh's vertices.
    mirrored : tuple of (str or None)
        Per key, the reflection applied to its pose file, if any.
    """

    scene: Scene
    mesh: Mesh
    poses: tuple
    mirrored: tuple

    def interpolator(self, method: str | None = None, **options) -> KeyframeInterpolator:
        """``scene.interpolator(mesh, poses, method, **options)``."""
        return self.scene.interpolator(self.mesh, self.poses, method, **options)


# --- reading ---------------------------------------------------------------------------

def read_scene(path: str | os.PathLike) -> Scene:
    """Read and check a scene file (not its mesh and poses: see :func:`load_scene`).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    Scene
        Its file paths joined to the scene file's folder.

    Raises
    ------
    InputError
        ``SceneError`` naming the JSON location; ``ParseError`` and its
        kinds for a file that cannot be read or is not text.
    """
    path = as_path(path)
    return parse_scene(read_bytes(path), path)


def parse_scene(data: bytes | str, path: str | os.PathLike = "<string>") -> Scene:
    """Check a scene given as JSON text.

    Parameters
    ----------
    data : bytes or str
    path : str or os.PathLike
        The scene file: relative paths in it are joined to its folder, and
        messages name it.

    Returns
    -------
    Scene

    Raises
    ------
    InputError
    """
    path = str(path)
    text = to_text(data, path).decode("utf-8")
    try:
        doc = json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise SceneError(f"not valid JSON: {exc.msg} (column {exc.colno})", path, line=exc.lineno) from None
    except _Refused as exc:
        raise SceneError(str(exc), path) from None
    return _Checker(path).scene(doc)


class _Refused(Exception):
    """Raised from the JSON parser's hooks."""


def _no_duplicates(pairs):
    seen = {}
    for name, value in pairs:
        if name in seen:
            raise _Refused(f"field {name!r} appears twice in one object; give each field once")
        seen[name] = value
    return seen


def _no_constant(name):
    raise _Refused(f"{name} is not a JSON number; expected finite numbers")


def _number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _what(value):
    """A JSON value as the message names it."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    return json.dumps(value)


class _Checker:
    """Checks a parsed document, raising SceneError at the first problem."""

    def __init__(self, path):
        self.path = path
        self.folder = os.path.dirname(path)

    def fail(self, location, message):
        raise SceneError(message, self.path, location)

    def fields(self, obj, allowed, location):
        unknown = [name for name in obj if name not in allowed]
        if unknown:
            where = f"{location}.{unknown[0]}" if location else unknown[0]
            self.fail(where, f"unknown field; expected one of {', '.join(allowed)}")

    def choice(self, doc, name, choices):
        value = doc.get(name, DEFAULTS[name])
        if value not in choices or not isinstance(value, str):
            self.fail(name, f"expected one of {', '.join(choices)}, got {_what(value)}")
        return value

    def file(self, value, location, what):
        if not isinstance(value, str) or not value.strip():
            self.fail(location, f"expected {what} (a path relative to the scene file), got {_what(value)}")
        return Path(os.path.normpath(os.path.join(self.folder, value)))

    def scene(self, doc):
        if not isinstance(doc, dict):
            self.fail(None, f"expected a JSON object (the scene), got {_what(doc)}")
        if doc.get("format") != FORMAT:
            got = "nothing" if "format" not in doc else _what(doc["format"])
            self.fail("format", f"expected {FORMAT!r}, got {got}")
        version = doc.get("version")
        if not (is_integer(version) and version == VERSION):
            got = "nothing" if "version" not in doc else _what(version)
            self.fail("version", f"expected {VERSION} (the version this reader knows), got {got}")
        self.fields(doc, _TOP, "")
        if "mesh" not in doc:
            self.fail("mesh", "missing; expected the mesh file (OBJ)")
        mesh = self.file(doc["mesh"], "mesh", "the mesh file (OBJ)")
        image = doc.get("image")
        image = None if image is None else self.file(image, "image", "the mesh's texture image (PNG) or null")
        fps = doc.get("fps", DEFAULTS["fps"])
        if not (_number(fps) and math.isfinite(fps) and fps > 0):
            self.fail("fps", f"expected a positive number of frames per second, got {_what(fps)}")
        scene = dict(mesh=mesh, fps=float(fps), method=self.choice(doc, "method", METHODS),
                     interpolation=self.choice(doc, "interpolation", INTERPOLATIONS),
                     weights=self.choice(doc, "weights", WEIGHTS), stretch=self.choice(doc, "stretch", STRETCHES),
                     anchor=self.anchor(doc.get("anchor")), image=image)
        keys = doc.get("keys")
        if not isinstance(keys, list) or len(keys) < 2:
            got = "nothing" if "keys" not in doc else _what(keys)
            self.fail("keys", f"expected a list of at least 2 keys, got {got}")
        checked = [self.key(key, k, len(keys)) for k, key in enumerate(keys)]
        try:
            check_key_times([key.time for key in checked])
        except ArrayError as exc:
            location, _, message = str(exc).partition(": ")
            self.fail(location, message)
        return Scene(keys=tuple(checked), path=Path(self.path), **scene)

    def anchor(self, value):
        if value is None or value == CENTROID:
            return value
        if is_integer(value) and value >= 0:
            return int(value)
        if isinstance(value, list) and value and all(is_integer(v) and v >= 0 for v in value):
            return tuple(int(v) for v in value)
        self.fail("anchor", f"expected a 0-based vertex index, a non-empty list of them, 'centroid' or null, "
                  f"got {_what(value)}")

    def key(self, key, k, count):
        where = f"keys[{k}]"
        if not isinstance(key, dict):
            self.fail(where, f"expected an object with a time and a pose, got {_what(key)}")
        self.fields(key, _KEY, where)
        if "time" not in key:
            self.fail(f"{where}.time", "missing; expected the key's time in seconds")
        time = key["time"]
        if not _number(time):
            self.fail(f"{where}.time", f"expected a number of seconds, got {_what(time)}")
        pose = key.get("pose")
        pose = None if pose is None else self.file(pose, f"{where}.pose", "a pose file or null")
        try:
            easing = parse_easing(key.get("easing", "linear"))
        except ArrayError as exc:
            self.fail(f"{where}.easing", str(exc))
        mirror = key.get("mirror", "auto")
        if mirror not in MIRROR_CHOICES or not isinstance(mirror, str):
            self.fail(f"{where}.mirror", f"expected one of {', '.join(MIRROR_CHOICES)}, got {_what(mirror)}")
        turns = key.get("turns", 0)
        if not (is_integer(turns) and -MAX_TURNS <= turns <= MAX_TURNS):
            self.fail(f"{where}.turns", f"expected a whole number of turns within +-{MAX_TURNS:,}, got {_what(turns)}")
        if turns and k == count - 1:
            self.fail(f"{where}.turns", f"the last key starts no segment, so it takes no turns, got {turns}")
        return SceneKey(float(time), pose, easing, mirror, int(turns), self.handles(key.get("handles", []), where))

    def handles(self, value, where):
        if not isinstance(value, list):
            self.fail(f"{where}.handles", f"expected a list of handles, got {_what(value)}")
        handles, seen = [], {}
        for j, handle in enumerate(value):
            if is_integer(handle) and handle >= 0:
                handles.append(int(handle))
            elif isinstance(handle, list) and handle and all(is_integer(v) and v >= 0 for v in handle):
                handles.append(tuple(int(v) for v in handle))
            else:
                self.fail(f"{where}.handles[{j}]", "expected a 0-based vertex index (a pin) or a non-empty list of "
                          f"them (a rigid region), got {_what(handle)}")
            for v in handle_members(handles[-1]):
                if v in seen:
                    self.fail(f"{where}.handles[{j}]", f"vertex {v} is in handles[{seen[v]}] already: each vertex "
                              "may be in one handle, once")
                seen[v] = j
        return tuple(handles)


# --- writing ---------------------------------------------------------------------------

def format_scene(scene: Scene, path: str | os.PathLike) -> str:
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

    def rel(p):
        try:
            return Path(os.path.relpath(os.path.abspath(p), folder)).as_posix()
        except ValueError:  # another drive
            return Path(os.path.abspath(p)).as_posix()

    anchor = list(scene.anchor) if isinstance(scene.anchor, tuple) else scene.anchor
    head = {"format": FORMAT, "version": VERSION, "mesh": rel(scene.mesh),
            **({} if scene.image is None else {"image": rel(scene.image)}), "fps": scene.fps,
            "method": scene.method, "interpolation": scene.interpolation, "anchor": anchor,
            "weights": scene.weights, "stretch": scene.stretch}
    lines = ["{"] + [f"  {json.dumps(name)}: {json.dumps(value)}," for name, value in head.items()]
    lines.append('  "keys": [')
    for k, key in enumerate(scene.keys):
        entry = {"time": key.time, "pose": None if key.pose is None else rel(key.pose)}
        if key.easing.spec != "linear":
            entry["easing"] = key.easing.spec
        if key.mirror != "auto":
            entry["mirror"] = key.mirror
        if key.turns:
            entry["turns"] = key.turns
        if key.handles:
            entry["handles"] = [int(h) if is_integer(h) else [int(v) for v in h] for h in key.handles]
        lines.append("    " + json.dumps(entry) + ("," if k < len(scene.keys) - 1 else ""))
    lines += ["  ]", "}"]
    return "\n".join(lines) + "\n"


def write_scene(path: str | os.PathLike, scene: Scene) -> None:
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


# --- loading the files -------------------------------------------------------------------

def load_scene(scene: Scene | str | os.PathLike) -> LoadedScene:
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
    poses, mirrored = [], []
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
def _naming(scene, location):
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


def scene_of(mesh_path: str | os.PathLike, poses, times=None, easing="linear", **fields) -> Scene:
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
    times = list(range(count)) if times is None else list(times)
    if len(times) != count:
        raise ArrayError(f"expected {count} times (the mesh's and one per pose), got {len(times)}")
    times = check_key_times(times)
    easing = parse_easing(easing)
    mirror, turns = fields.pop("mirror", "auto"), fields.pop("turns", 0)
    paths = [None] + [Path(p) for p in poses]
    keys = tuple(SceneKey(t, p, easing, mirror if p is not None else "auto", turns if k < count - 1 else 0)
                 for k, (t, p) in enumerate(zip(times, paths)))
    return Scene(mesh=Path(mesh_path), keys=keys, **fields)


"""The scene model: :class:`Scene`, its keys, its loaded form, its errors and its file format's constants.

The file format is described in :mod:`core.scene`; :mod:`core.scene_read`
reads and checks it, :mod:`core.scene_write` writes it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypedDict, Union

from .anchor import Anchor
from .arraytypes import FloatArray
from .easing import Easing
from .errors import InputError
from .keyframes import KeyframeInterpolator
from .mesh import Mesh

__all__ = ["FORMAT", "VERSION", "DEFAULTS", "MAX_FPS", "FIELDS", "KEY_FIELDS", "SceneError", "SceneKey", "Scene",
           "LoadedScene", "SceneHandle", "SceneDefaults"]

#: A key's Pose mode handle: a vertex (a pin), or a tuple of them (a region held rigid).
SceneHandle = Union[int, tuple[int, ...]]


class SceneDefaults(TypedDict):
    """The type of :data:`DEFAULTS`: each optional top-level field's default."""

    fps: float
    method: str
    interpolation: str
    anchor: Anchor | None
    weights: str
    stretch: str


FORMAT = "shapeinterp-scene"
VERSION = 1
#: The optional top-level fields and their defaults.
DEFAULTS: SceneDefaults = {"fps": 30.0, "method": "arap", "interpolation": "piecewise", "anchor": None,
                           "weights": "uniform", "stretch": "linear"}
#: The most frames per second of an animation: what a scene file may ask for and ``app.limits.FPS`` allows an export.
MAX_FPS = 240.0
#: The top-level fields of a scene file, in the order they are written.
FIELDS = ("format", "version", "mesh", "image", *DEFAULTS, "keys")
#: The fields of a key.
KEY_FIELDS = ("time", "pose", "easing", "mirror", "turns", "handles")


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
    handles: tuple[SceneHandle, ...] = ()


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
    keys: tuple[SceneKey, ...]
    fps: float = DEFAULTS["fps"]
    method: str = DEFAULTS["method"]
    interpolation: str = DEFAULTS["interpolation"]
    anchor: Anchor | None = DEFAULTS["anchor"]
    weights: str = DEFAULTS["weights"]
    stretch: str = DEFAULTS["stretch"]
    image: Path | None = None
    path: Path | None = field(default=None, compare=False)

    @property
    def times(self) -> tuple[float, ...]:
        """tuple of float : the key times."""
        return tuple(key.time for key in self.keys)

    @property
    def duration(self) -> float:
        """float : from the first key to the last, in seconds."""
        return self.keys[-1].time - self.keys[0].time

    def interpolator(self, mesh: Mesh, poses: Sequence[FloatArray], method: str | None = None,
                     **options: Any) -> KeyframeInterpolator:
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
        arguments: dict[str, Any] = dict(method=method or self.method, interpolation=self.interpolation, anchor=self.anchor,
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
    poses: tuple[FloatArray, ...]
    mirrored: tuple[str | None, ...]

    def interpolator(self, method: str | None = None, **options: Any) -> KeyframeInterpolator:
        """``scene.interpolator(mesh, poses, method, **options)``."""
        return self.scene.interpolator(self.mesh, self.poses, method, **options)

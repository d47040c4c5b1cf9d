"""The glTF exports the tests check: made by the command line for each test module, read back with pygltflib.

Not a test module of its own (no tests here): :mod:`tests.test_gltf` and
:mod:`tests.test_gltf_node` import it.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pygltflib

from shapeinterp.app import cli
from shapeinterp.app.export import make_interpolator
from shapeinterp.app.export.sampling import DEFAULT_TOLERANCE, bbox_diagonal
from shapeinterp.app.loading import load_input
from shapeinterp.app.scenes import load_scene_input
from shapeinterp.core import read_scene
from tests.support.paths import ASSETS

__all__ = ["KINDS", "Export", "make_export", "read_gltf", "project_frames", "frames_of", "away_from_jumps"]


@dataclass(frozen=True)
class Kind:
    """One kind of export: its inputs, options and file name."""

    inputs: tuple
    options: tuple
    name: str
    scene: dict | None = None  # written beside the file, its poses named in ASSETS; then inputs is ()


def scene(*keys, interpolation="piecewise"):
    """A scene of man.obj: keys ``(time, pose file or None, easing)``."""
    return {"format": "shapeinterp-scene", "version": 1, "mesh": str(ASSETS / "man.obj"), "fps": 30.0,
            "method": "arap", "interpolation": interpolation,
            "keys": [{"time": t, "pose": None if pose is None else str(ASSETS / pose), "easing": easing}
                     for t, pose, easing in keys]}


#: Every kind of file the export writes: binary and JSON, textured and plain, vertex colours, scenes, two poses.
KINDS = {
    "two_poses_glb": Kind(("man.obj", "keyframe.txt"), (), "man.glb"),
    "two_poses_gltf": Kind(("man.obj", "keyframe.txt"), (), "man.gltf"),
    "distortion": Kind(("man.obj", "keyframe.txt"), ("--color", "distortion", "--method", "linear"), "colors.glb"),
    "scene": Kind(("wave.json",), (), "wave.glb"),
    "uniform": Kind(("wave.json",), ("--fps", "10"), "wave_uniform.glb"),
    "textured_scene": Kind(("man_textured.json",), (), "textured.glb"),
    "textured_gltf": Kind(("man_textured.obj", "man_textured_key1.txt"), ("--tolerance", "0.002"),
                          "textured.gltf"),
    "turns": Kind(("man.obj", "keyframe.txt"), ("--turns", "2", "--tolerance", "0.01"), "turns.glb"),
    "bounce": Kind((), ("--tolerance", "0.005"), "bounce.glb",
                   scene((0.0, None, "easeOutBounce"), (1.0, "wave_up.txt", "easeInOutElastic"),
                         (1.7, "wave_down.txt", "easeInBounce"), (2.5, None, "linear"), interpolation="smooth")),
    "late_holds": Kind((), (), "late.glb",
                       scene(*[(float(t), ("wave_up.txt", "wave_down.txt")[t % 2], "hold") for t in range(6)])),
    "negative": Kind((), (), "negative.glb",
                     scene((-0.5, None, "easeInOutSine"), (0.8, "wave_up.txt", "easeInOutSine"),
                           (1.8, "wave_down.txt", "linear"))),
}
#: Intervals between samples shorter than this (seconds) close in on a jump: a blend cannot follow it there.
JUMP_SPAN = 1e-4


@dataclass(frozen=True)
class Export:
    """An exported file, what the command printed, and the project's animation it holds."""

    kind: str
    path: Path
    printed: str
    interpolator: object
    scale: float
    tolerance: float
    offset: float  # the file's times minus the project's


def make_export(kind, folder):
    """Export one of :data:`KINDS` into ``folder`` with the command line."""
    spec = KINDS[kind]
    path = Path(folder) / spec.name
    inputs = [str(ASSETS / name) for name in spec.inputs]
    if spec.scene is not None:
        inputs = [str(path.with_suffix(".json"))]
        Path(inputs[0]).write_text(json.dumps(spec.scene))
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = cli.main(["export", *inputs, "--format", "gltf", "--out", str(path), "--quiet", *spec.options])
    assert code == 0, (kind, printed.getvalue())
    interpolator, start = project_frames(spec, inputs)
    tolerance = float(dict(zip(spec.options, spec.options[1:])).get("--tolerance", DEFAULT_TOLERANCE))
    offset = extras(pygltflib.GLTF2.load(str(path)))["time_offset"]
    return Export(kind, path, printed.getvalue(), interpolator, bbox_diagonal(start), tolerance, offset)


def project_frames(spec, inputs):
    """The project's own interpolator of a kind's inputs (built here, not by the exporter), and the start pose."""
    options = dict(zip(spec.options, spec.options[1:]))
    if len(inputs) == 1:
        loaded, _ = load_scene_input(read_scene(inputs[0]))
        sequence = loaded.interpolator(anchor=loaded.scene.anchor, weights=loaded.scene.weights)
        return sequence, loaded.mesh.vertices
    loaded = load_input(inputs[0], inputs[1])
    interp = make_interpolator(loaded.mesh, loaded.pose.positions, options.get("--method", "arap"),
                               turns=int(options.get("--turns", 0)))
    return interp, loaded.mesh.vertices


def read_gltf(path):
    """The file read back: ``(document, {accessor index: float64 array})`` with sparse accessors filled in."""
    path = Path(path)
    document = pygltflib.GLTF2.load(str(path))
    if path.suffix == ".glb":
        data = document.binary_blob()
    else:
        uri = document.buffers[0].uri
        assert uri.startswith("data:application/octet-stream;base64,")
        data = base64.b64decode(uri.split(",", 1)[1])
    return document, {i: _accessor(document, data, a) for i, a in enumerate(document.accessors)}


_TYPES = {pygltflib.FLOAT: np.float32, pygltflib.UNSIGNED_INT: np.uint32, pygltflib.UNSIGNED_SHORT: np.uint16,
          pygltflib.UNSIGNED_BYTE: np.uint8}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def _view(document, data, index, dtype, count, offset=0):
    view = document.bufferViews[index]
    start = (view.byteOffset or 0) + (offset or 0)
    return np.frombuffer(data, dtype=dtype, count=count, offset=start)


def _accessor(document, data, accessor):
    width, dtype = _WIDTH[accessor.type], _TYPES[accessor.componentType]
    if accessor.bufferView is None:
        values = np.zeros(accessor.count * width, dtype=dtype)
    else:
        values = _view(document, data, accessor.bufferView, dtype, accessor.count * width, accessor.byteOffset).copy()
    if accessor.sparse is not None:
        s = accessor.sparse
        at = _view(document, data, s.indices.bufferView, _TYPES[s.indices.componentType], s.count,
                   s.indices.byteOffset)
        put = _view(document, data, s.values.bufferView, dtype, s.count * width, s.values.byteOffset)
        values.reshape(accessor.count, width)[at.astype(np.int64)] = put.reshape(s.count, width)
    return values.reshape(accessor.count, width).astype(np.float64) if width > 1 else values.astype(np.float64)


def extras(document):
    """The project's metadata of a document."""
    found = document.extras["shapeinterp"]
    json.dumps(found)  # JSON values only
    return found


def frames_of(export, times):
    """The project's frames at ``times``, one ``at(t)`` each: not through the exporter's ``frames_at``, so that
    a faster way of computing many frames there (a block solve) is checked against the frames one by one."""
    return np.stack([export.interpolator.at(float(t) - export.offset) for t in times])


def between(times, per_interval=7):
    """``per_interval`` times evenly inside each interval between samples, and the interval of each."""
    fractions = np.arange(1, per_interval + 1) / (per_interval + 1)
    inside = times[:-1, None] + fractions[None] * np.diff(times)[:, None]
    return inside.reshape(-1), np.repeat(np.arange(len(times) - 1), per_interval)


def away_from_jumps(times, interval):
    """Which of the times between samples lie in an interval longer than :data:`JUMP_SPAN` (not a jump)."""
    return np.diff(times)[interval] > JUMP_SPAN

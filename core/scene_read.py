"""Reading a scene file: the JSON, then a check of every field (see :mod:`core.scene` for the format).

Every problem is a :class:`~core.scene_model.SceneError` naming the file and
the JSON location (or the line, for JSON that does not parse), and saying
what is allowed. That holds for files of any shape: lists and objects
nested deeper than :data:`MAX_DEPTH` are refused from a scan of the text
before the JSON parser (which would recurse) sees them, and numbers too
large to use (``1e999``, which would be infinite, or an integer of more
digits than Python converts) reach the checks as :class:`HugeNumber`, so
that the field they are in refuses them by name.
"""

from __future__ import annotations

import json
import math
import numbers
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Literal, NoReturn, TypeGuard

from .anchor import CENTROID, Anchor
from .deform import handle_members
from .easing import parse_easing
from .errors import ArrayError
from .interpolate import MAX_TURNS, METHODS, WEIGHTS
from .keyframes import INTERPOLATIONS, STRETCHES, check_key_times
from .mesh import is_integer
from .pose import MIRROR_CHOICES
from .scene_model import (DEFAULTS, FIELDS, FORMAT, KEY_FIELDS, MAX_FPS, VERSION, Scene, SceneError, SceneHandle,
                          SceneKey)
from .textio import as_path, read_bytes, to_text

__all__ = ["MAX_DEPTH", "MAX_DURATION", "HugeNumber", "read_scene", "parse_scene"]

#: The deepest nesting of lists and objects a scene file may have; a scene nests 4 deep (the scene,
#: its keys, a key, a region among its handles).
MAX_DEPTH = 32
#: A JSON string, or one bracket of a list or an object.
_TOKEN = re.compile(r'"(?:[^"\\]+|\\.)*"|[\[\]{}]')
#: The longest a scene may last, in seconds: its frames at MAX_FPS are still a finite number.
MAX_DURATION = sys.float_info.max / MAX_FPS / 2
#: How many characters of a number a message shows.
_SHOWN = 20


def read_scene(path: str | os.PathLike[str]) -> Scene:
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


def parse_scene(data: bytes | str, path: str | os.PathLike[str] = "<string>") -> Scene:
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
    _check_depth(text, path)
    try:
        doc = json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_no_constant,
                         parse_float=_float, parse_int=_int)
    except json.JSONDecodeError as exc:
        raise SceneError(f"not valid JSON: {exc.msg} (column {exc.colno})", path, line=exc.lineno) from None
    except _Refused as exc:
        raise SceneError(str(exc), path) from None
    return _Checker(path).scene(doc)


def _check_depth(text: str, path: str) -> None:
    """Refuse lists and objects nested deeper than MAX_DEPTH, naming the line and column where it happens."""
    depth = 0
    for match in _TOKEN.finditer(text):
        bracket = match.group()
        if bracket in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                start = match.start()
                line = text.count("\n", 0, start) + 1
                column = start - text.rfind("\n", 0, start)
                raise SceneError(f"lists and objects nested more than {MAX_DEPTH} deep (column {column}); a scene "
                                 "nests 4 deep: the scene, its keys, a key, a region of its handles", path, line=line)
        elif bracket in "]}":
            depth -= 1


class HugeNumber:
    """A number of the file too large to use, in place of its value, so that the field's check names it.

    ``1e999`` (which would be infinite), or an integer beyond the largest
    float or of more digits than Python converts to an int.

    Parameters
    ----------
    text : str
        The number as the file writes it.
    """

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        beyond = f"beyond the largest number, {sys.float_info.max:.1e}"
        if len(self.text) <= _SHOWN:
            return f"{self.text} ({beyond})"
        digits = sum(c.isdigit() for c in self.text)
        return f"{self.text[:_SHOWN]}... ({digits:,} digits, {beyond})"


def _float(text: str) -> float | HugeNumber:
    value = float(text)
    return value if math.isfinite(value) else HugeNumber(text)


def _int(text: str) -> int | HugeNumber:
    try:
        value = int(text)
        float(value)
    except (ValueError, OverflowError):  # more digits than int() converts, or beyond the largest float
        return HugeNumber(text)
    return value


class _Refused(Exception):
    """Raised from the JSON parser's hooks."""


def _no_duplicates(pairs: list[tuple[str, object]]) -> dict[str, object]:
    seen: dict[str, object] = {}
    for name, value in pairs:
        if name in seen:
            raise _Refused(f"field {name!r} appears twice in one object; give each field once")
        seen[name] = value
    return seen


def _no_constant(name: str) -> NoReturn:
    raise _Refused(f"{name} is not a JSON number; expected finite numbers")


def _number(value: object) -> TypeGuard[float]:
    """A JSON number (an int or a float, not a bool)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _vertex(value: object) -> TypeGuard[int]:
    """A 0-based vertex index: a JSON integer >= 0."""
    return is_integer(value) and int(value) >= 0


def _what(value: object) -> str:
    """A JSON value as the message names it."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, HugeNumber):
        return repr(value)
    text = json.dumps(value)
    return text if len(text) <= 4 * _SHOWN else f"{text[:4 * _SHOWN]}... ({len(text):,} characters)"


class _Checker:
    """Checks a parsed document, raising SceneError at the first problem."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.folder = os.path.dirname(path)

    def fail(self, location: str | None, message: str) -> NoReturn:
        raise SceneError(message, self.path, location)

    def fields(self, obj: dict[str, object], allowed: Sequence[str], location: str) -> None:
        unknown = [name for name in obj if name not in allowed]
        if unknown:
            where = f"{location}.{unknown[0]}" if location else unknown[0]
            self.fail(where, f"unknown field; expected one of {', '.join(allowed)}")

    def choice(self, doc: dict[str, object], name: Literal["method", "interpolation", "weights", "stretch"],
               choices: Sequence[str]) -> str:
        value = doc.get(name, DEFAULTS[name])
        if value not in choices or not isinstance(value, str):
            self.fail(name, f"expected one of {', '.join(choices)}, got {_what(value)}")
        return value

    def file(self, value: object, location: str, what: str) -> Path:
        if not isinstance(value, str) or not value.strip():
            self.fail(location, f"expected {what} (a path relative to the scene file), got {_what(value)}")
        try:
            os.fsencode(value)
        except UnicodeEncodeError as exc:  # a lone surrogate (JSON "\ud800"): no file can have that name
            self.fail(location, f"expected {what}, got a name with {value[exc.start]!r} at character {exc.start + 1}, "
                      "which no file name can hold")
        return Path(os.path.normpath(os.path.join(self.folder, value)))

    def scene(self, doc: object) -> Scene:
        if not isinstance(doc, dict):
            self.fail(None, f"expected a JSON object (the scene), got {_what(doc)}")
        if doc.get("format") != FORMAT:
            got = "nothing" if "format" not in doc else _what(doc["format"])
            self.fail("format", f"expected {FORMAT!r}, got {got}")
        version = doc.get("version")
        if not (is_integer(version) and version == VERSION):
            got = "nothing" if "version" not in doc else _what(version)
            self.fail("version", f"expected {VERSION} (the version this reader knows), got {got}")
        self.fields(doc, FIELDS, "")
        if "mesh" not in doc:
            self.fail("mesh", "missing; expected the mesh file (OBJ)")
        mesh = self.file(doc["mesh"], "mesh", "the mesh file (OBJ)")
        image = doc.get("image")
        image = None if image is None else self.file(image, "image", "the mesh's texture image (PNG) or null")
        fps = doc.get("fps", DEFAULTS["fps"])
        if not (_number(fps) and math.isfinite(fps) and fps > 0):
            self.fail("fps", f"expected a positive number of frames per second, got {_what(fps)}")
        if fps > MAX_FPS:
            self.fail("fps", f"expected at most {MAX_FPS:g} frames per second, got {_what(fps)}")
        method = self.choice(doc, "method", METHODS)
        interpolation = self.choice(doc, "interpolation", INTERPOLATIONS)
        weights, stretch = self.choice(doc, "weights", WEIGHTS), self.choice(doc, "stretch", STRETCHES)
        anchor = self.anchor(doc.get("anchor"))
        keys = doc.get("keys")
        if not isinstance(keys, list) or len(keys) < 2:
            got = "nothing" if "keys" not in doc else _what(keys)
            self.fail("keys", f"expected a list of at least 2 keys, got {got}")
        checked = [self.key(key, k, len(keys)) for k, key in enumerate(keys)]
        try:
            times = check_key_times([key.time for key in checked])
        except ArrayError as exc:
            location, _, message = str(exc).partition(": ")
            self.fail(location, message)
        span = times[-1] - times[0]
        if not span <= MAX_DURATION:
            self.fail("keys", f"keys[0].time to keys[{len(times) - 1}].time span {span:g} s ({times[0]:g} to "
                      f"{times[-1]:g}); expected at most {MAX_DURATION:.1e} s, so that its frames at up to "
                      f"{MAX_FPS:g} fps can be counted")
        return Scene(keys=tuple(checked), path=Path(self.path), mesh=mesh, fps=float(fps), method=method,
                     interpolation=interpolation, weights=weights, stretch=stretch, anchor=anchor, image=image)

    def anchor(self, value: object) -> Anchor | None:
        if value is None:
            return None
        if value == CENTROID:
            return CENTROID
        if _vertex(value):
            return int(value)
        if isinstance(value, list) and value and all(_vertex(v) for v in value):
            return tuple(int(v) for v in value)
        if isinstance(value, list) and value:
            i = next(i for i, v in enumerate(value) if not _vertex(v))
            self.fail(f"anchor[{i}]", f"expected a 0-based vertex index, got {_what(value[i])}")
        self.fail("anchor", f"expected a 0-based vertex index, a non-empty list of them, 'centroid' or null, "
                  f"got {_what(value)}")

    def key(self, key: object, k: int, count: int) -> SceneKey:
        where = f"keys[{k}]"
        if not isinstance(key, dict):
            self.fail(where, f"expected an object with a time and a pose, got {_what(key)}")
        self.fields(key, KEY_FIELDS, where)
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
        if not (is_integer(turns) and -MAX_TURNS <= int(turns) <= MAX_TURNS):
            self.fail(f"{where}.turns", f"expected a whole number of turns within +-{MAX_TURNS:,}, got {_what(turns)}")
        if turns and k == count - 1:
            self.fail(f"{where}.turns", f"the last key starts no segment, so it takes no turns, got {turns}")
        return SceneKey(float(time), pose, easing, mirror, int(turns), self.handles(key.get("handles", []), where))

    def handles(self, value: object, where: str) -> tuple[SceneHandle, ...]:
        if not isinstance(value, list):
            self.fail(f"{where}.handles", f"expected a list of handles, got {_what(value)}")
        handles: list[SceneHandle] = []
        seen: dict[int, int] = {}
        for j, handle in enumerate(value):
            if _vertex(handle):
                handles.append(int(handle))
            elif isinstance(handle, list) and handle and all(_vertex(v) for v in handle):
                handles.append(tuple(int(v) for v in handle))
            elif isinstance(handle, list) and handle:
                i = next(i for i, v in enumerate(handle) if not _vertex(v))
                self.fail(f"{where}.handles[{j}][{i}]", "expected a 0-based vertex index (of a rigid region), got "
                          f"{_what(handle[i])}")
            else:
                self.fail(f"{where}.handles[{j}]", "expected a 0-based vertex index (a pin) or a non-empty list of "
                          f"them (a rigid region), got {_what(handle)}")
            for v in handle_members(handles[-1]):
                if v in seen:
                    self.fail(f"{where}.handles[{j}]", f"vertex {v} is in handles[{seen[v]}] already: each vertex "
                              "may be in one handle, once")
                seen[v] = j
        return tuple(handles)

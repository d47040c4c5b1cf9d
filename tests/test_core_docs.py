"""The core as a package: no GUI import, numpydoc docstrings that document every parameter and shape."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import pytest

from shapeinterp import core
from shapeinterp.core import ARAPInterpolator, LinearInterpolator

ROOT = Path(__file__).resolve().parents[1]


def test_core_never_imports_a_gui():
    for path in (ROOT / "core").glob("*.py"):
        tree = ast.parse(path.read_text())
        names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        names |= {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        assert not any(name.split(".")[0] in {"dearpygui", "app", "tkinter"} for name in names), path


def numpydoc_sections(doc):
    """{header: body text} of a numpydoc docstring's sections."""
    lines = inspect.cleandoc(doc or "").splitlines()
    sections, current = {}, None
    for i, line in enumerate(lines):
        under = lines[i + 1].strip() if i + 1 < len(lines) else ""
        if line.strip() and set(under) == {"-"} and len(under) == len(line.strip()):
            current = line.strip()
            sections[current] = []
        elif current is not None and not set(line.strip()) == {"-"}:
            sections[current].append(line)
    return {k: "\n".join(v) for k, v in sections.items()}


def documented_names(parameters_text):
    """Parameter names of a numpydoc Parameters section (its unindented lines)."""
    names = set()
    for line in parameters_text.splitlines():
        if line and not line[0].isspace():
            names.update(n.strip().lstrip("*") for n in line.split(" : ")[0].split(","))
    return names


PUBLIC_FUNCTIONS = [
    core.read_mesh, core.read_pose, core.load_pose, core.interpolate_frame, core.Mesh.from_arrays,
    core.Mesh.components, core.parse_anchor, core.default_anchor, core.resolve_anchor,
    core.solvers.factor, core.IdealMaps.at, core.IdealMaps.maps_to,
    *[getattr(cls, name) for cls in (ARAPInterpolator, LinearInterpolator)
      for name in ("at", "distortion", "distortion_summary")],
    ARAPInterpolator.set_anchor, ARAPInterpolator.anchor_points,
    *[getattr(core.KeyframeInterpolator, name) for name in ("at", "distortion", "distortion_summary", "with_keys",
                                                            "anchor_points", "segment", "frame_times")],
    core.mesh.as_mesh, core.times.as_time, core.times.frame_count, core.keyframes.sequence_class,
]


@pytest.mark.parametrize("func", PUBLIC_FUNCTIONS, ids=lambda f: f.__qualname__)
def test_core_public_functions_have_numpydoc_docstrings(func):
    """Each function's own docstring documents each of its parameters and what it returns."""
    sections = numpydoc_sections(func.__doc__)
    signature = inspect.signature(func)
    params = [p for p in signature.parameters if p not in ("self", "cls")]
    if params:
        assert "Parameters" in sections, func.__qualname__
        assert set(params) <= documented_names(sections["Parameters"]), func.__qualname__
    if signature.return_annotation not in ("None", None):
        assert "Returns" in sections and sections["Returns"].strip(), func.__qualname__


@pytest.mark.parametrize("cls", [core.LinearInterpolator, core.ARAPInterpolator, core.IdealMaps,
                                 core.KeyframeInterpolator, core.ARAPDeformer])
def test_core_classes_document_their_constructor(cls):
    sections = numpydoc_sections(cls.__doc__)
    params = [p for p in inspect.signature(cls.__init__).parameters if p != "self"]
    assert set(params) <= documented_names(sections["Parameters"]), cls.__name__


def test_frame_docstrings_give_their_shapes():
    for cls in (ARAPInterpolator, LinearInterpolator):
        assert "(n, 2)" in numpydoc_sections(cls.at.__doc__)["Returns"], cls.__name__
        assert "(n, 2)" in numpydoc_sections(cls.distortion.__doc__)["Parameters"], cls.__name__
    assert "(c, 2)" in numpydoc_sections(ARAPInterpolator.anchor_points.__doc__)["Returns"]

"""A validated Mesh is built once at the edge and carried down: no layer checks it again.

The checks of the rest mesh (``as_vertices`` of P, ``as_faces``,
``check_start_triangles``) and what the solvers derive from it
(``vertex_components``, ``angle_forest``) are counted by wrapping them
wherever a module of the core holds them; a solver handed a Mesh must not
call them again, and arrays are checked exactly once.
"""

from __future__ import annotations

import sys
import warnings
from collections import Counter

import numpy as np
import pytest

import shapeinterp.core  # noqa: F401  (loads every module of the core)
from shapeinterp.core import (
    ARAPDeformer,
    ARAPInterpolator,
    ArrayError,
    KeyframeInterpolator,
    LinearInterpolator,
    Mesh,
    load_scene,
)
from shapeinterp.core import angles, geometry, mesh as core_mesh
from shapeinterp.core.geometry import face_adjacency, vertex_components
from shapeinterp.core.mesh import check_start_triangles, mesh_scale, unit_scale

from .meshgen import grid_mesh, smooth_pose
from .support.paths import ASSETS

COUNTED = {
    "as_vertices": core_mesh.as_vertices,
    "as_faces": core_mesh.as_faces,
    "check_start_triangles": core_mesh.check_start_triangles,
    "vertex_components": geometry.vertex_components,
    "angle_forest": angles.angle_forest,
}


@pytest.fixture
def calls(monkeypatch):
    """Counter of the checks by name (``as_vertices`` only for the rest pose P, not the key poses)."""
    counts = Counter()

    def counting(name, real):
        def wrapper(*args, **kwargs):
            label = kwargs.get("name", args[1] if len(args) > 1 else "V") if name == "as_vertices" else None
            if name != "as_vertices" or label in ("P", "V"):
                counts[name] += 1
            return real(*args, **kwargs)
        return wrapper

    for module in [m for key, m in sys.modules.items() if key.startswith("shapeinterp.core")]:
        for name, real in COUNTED.items():
            if getattr(module, name, None) is real:
                monkeypatch.setattr(module, name, counting(name, real))
    return counts


@pytest.fixture(scope="module")
def bent():
    P, F = grid_mesh(6, 4, 2.0, 1.0, jitter=0.2, rng=5)
    return P, F, smooth_pose(P, 1, angle=1.1, bend=0.5, shift=(0.3, -0.2))


def _solvers(P, F, Q):
    """Every solver, on a Mesh (F None) or on arrays."""
    return {
        "linear": lambda: LinearInterpolator(P, Q, F),
        "arap": lambda: ARAPInterpolator(P, Q, F, anchor=0),
        "piecewise": lambda: KeyframeInterpolator(P, F, [(0, Q), (1, Q * 1.1), (2, Q)]),
        "smooth-linear": lambda: KeyframeInterpolator(P, F, [(0, Q), (1, Q * 1.1), (2, Q)], method="linear",
                                                      interpolation="smooth"),
        "deformer": lambda: ARAPDeformer(P, F, handles=[0, 5]),
    }


@pytest.mark.parametrize("which", ["linear", "arap", "piecewise", "smooth-linear", "deformer"])
def test_a_mesh_is_not_checked_again_by_a_solver(bent, calls, which):
    P, F, Q = bent
    mesh = Mesh.from_arrays(P, F)
    calls.clear()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _solvers(mesh, None, Q)[which]()
        first = dict(calls)
        calls.clear()
        _solvers(mesh, None, Q)[which]()
    assert first.get("as_faces", 0) == first.get("as_vertices", 0) == first.get("check_start_triangles", 0) == 0
    assert all(count <= 1 for count in first.values()), first  # derived once, on first use
    assert dict(calls) == {}, "a second solver on the same Mesh recomputed: " + repr(dict(calls))


@pytest.mark.parametrize("which", ["linear", "arap", "piecewise", "smooth-linear", "deformer"])
def test_arrays_are_checked_once(bent, calls, which):
    P, F, Q = bent
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _solvers(P, F, Q)[which]()
    assert calls["as_faces"] == calls["check_start_triangles"] == calls["as_vertices"] == 1, dict(calls)


@pytest.mark.parametrize("which", ["linear", "arap", "piecewise", "smooth-linear", "deformer"])
def test_a_mesh_gives_the_frames_of_its_arrays(bent, which):
    P, F, Q = bent
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from_mesh = _solvers(Mesh.from_arrays(P, F), None, Q)[which]()
        from_arrays = _solvers(P, F, Q)[which]()
    if which == "deformer":
        targets = from_arrays.anchors + [[0.0, 0.0], [0.4, 0.3]]
        np.testing.assert_array_equal(from_mesh.solve(targets).X, from_arrays.solve(targets).X)
    else:
        for t in (0.3, 0.5, 1.7):
            np.testing.assert_array_equal(from_mesh.at(t), from_arrays.at(t))


def test_scene_interpolator_hands_its_mesh_down(calls):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        loaded = load_scene(ASSETS / "wave.json")
        loaded.interpolator("arap")  # the first derives areas, components and forest, at most once each
        calls.clear()
        for method in ("arap", "linear"):
            seq = loaded.interpolator(method)
    assert dict(calls) == {}, "a layer below Scene.interpolator checked the mesh again: " + repr(dict(calls))
    assert seq.mesh is loaded.mesh


def test_mesh_caches_what_the_solvers_derive(bent):
    P, F, _ = bent
    mesh = Mesh(P.copy(), F.copy())  # made by a reader: nothing known yet
    np.testing.assert_array_equal(mesh.areas, check_start_triangles(P, F))
    assert mesh.areas is mesh.areas and not mesh.areas.flags.writeable
    assert mesh.scale == mesh_scale(P) and mesh.unit_scale == unit_scale(P)
    np.testing.assert_array_equal(mesh.adjacency, face_adjacency(F))
    labels, count = vertex_components(len(P), F)
    np.testing.assert_array_equal(mesh.labels, labels)
    assert mesh.n_components == count == 1 and mesh.components() is mesh.components()
    assert mesh.angle_forest is mesh.angle_forest


def test_mesh_refuses_arrays_it_cannot_trust():
    P, F = grid_mesh(2, 2)
    with pytest.raises(ArrayError, match=r"Mesh.vertices must be an \(n, 2\) float64 array, got list"):
        Mesh(P.tolist(), F)
    with pytest.raises(ArrayError, match=r"Mesh.faces must be an \(m, 3\) int64 array, got a int32 array"):
        Mesh(P, F.astype(np.int32))
    with pytest.raises(ArrayError, match="a Mesh or the arrays"):
        ARAPInterpolator(Mesh.from_arrays(P, F), P, F.copy())
    with pytest.raises(ArrayError, match="needs the faces F, got None"):
        ARAPInterpolator(P, P)
    with pytest.raises(ArrayError, match="needs the faces F, got None"):
        KeyframeInterpolator(P, None, [(0, P), (1, P)])


def test_a_degenerate_mesh_is_refused_where_it_is_first_measured():
    P = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]])
    F = np.array([[0, 1, 3], [0, 1, 2]])  # the second has zero area
    mesh = Mesh(P, F)  # the O(1) checks pass
    from shapeinterp.core import DegenerateTriangleError
    with pytest.raises(DegenerateTriangleError, match="triangle 2"):
        ARAPInterpolator(mesh, P)

"""The :class:`Mesh` container and validation of arrays at the public API."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import cached_property
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .errors import ArrayError, DegenerateTriangleError
from .angles import AngleForest, angle_forest
from .arraytypes import BoolArray, FloatArray, IntArray
from .geometry import EdgeTable, face_adjacency, signed_areas, unique_edges, vertex_components
from .options import check_integer, is_integer

__all__ = ["Mesh", "as_mesh", "as_vertices", "as_faces", "as_integer", "is_integer", "check_start_triangles", "mesh_scale",
           "unit_scale", "MAX_COORDINATE", "first_bad_row", "coordinate_problem"]

#: Largest coordinate magnitude accepted anywhere: products of two coordinate
#: differences (areas, determinants) then stay far below float64's 1.8e308.
MAX_COORDINATE = 1e150

_ComplexWarning = getattr(np, "exceptions", np).ComplexWarning  # numpy < 1.25 has it at the top


def first_bad_row(table: FloatArray) -> int | None:
    """First row with a non-finite coordinate or one beyond ``MAX_COORDINATE``.

    Parameters
    ----------
    table : (n, k) float64 array

    Returns
    -------
    int or None
        Its index, or None if every row is fine.
    """
    bad = ~(np.abs(table) <= MAX_COORDINATE).all(axis=1)  # NaN compares False too
    return int(np.flatnonzero(bad)[0]) if bad.any() else None


def coordinate_problem(row: ArrayLike) -> str:
    """What is wrong with a row that ``first_bad_row`` picked, as words."""
    if not np.isfinite(row).all():
        return "a non-finite coordinate"
    return f"a coordinate beyond +-{MAX_COORDINATE:g}"


def as_vertices(V: ArrayLike, name: str = "V", n: int | None = None) -> FloatArray:
    """Validate and convert vertex positions.

    Parameters
    ----------
    V : array_like, (n, 2)
        Positions; converted to float64.
    name : str
        Name used in error messages.
    n : int, optional
        Required number of rows.

    Returns
    -------
    (n, 2) float64 C-contiguous array
        Always a new array: changing ``V`` later does not change it.

    Raises
    ------
    ArrayError
        Wrong shape, a dtype that is not real numbers (complex, text,
        bool), non-finite values, or values beyond ``MAX_COORDINATE``.
    """
    kind = getattr(V, "dtype", None)
    if kind is None:
        try:
            kind = np.asarray(V).dtype
        except (TypeError, ValueError) as exc:
            raise ArrayError(f"{name} must be a numeric (n, 2) array: {exc}") from None
    if kind.kind not in "iufO":
        what = "complex" if kind.kind == "c" else f"dtype {kind}"
        raise ArrayError(f"{name} must be real numbers (an (n, 2) array of floats), got {what}")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", _ComplexWarning)  # complex objects in an object array
            arr = np.array(V, dtype=np.float64, order="C", copy=True)
    except (TypeError, ValueError, OverflowError, _ComplexWarning) as exc:
        raise ArrayError(f"{name} must be a numeric (n, 2) array of real numbers: {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ArrayError(f"{name} must have shape (n, 2), got {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise ArrayError(f"{name} must have shape ({n}, 2) to match the start pose, got {arr.shape}")
    i = first_bad_row(arr)
    if i is not None:
        raise ArrayError(f"{name} row {i} has {coordinate_problem(arr[i])} ({arr[i, 0]:g}, {arr[i, 1]:g}); "
                         f"expected finite numbers of magnitude at most {MAX_COORDINATE:g}")
    return arr


def as_faces(F: ArrayLike, n: int) -> IntArray:
    """Validate and convert triangle indices.

    Parameters
    ----------
    F : array_like, (m, 3)
        0-based vertex indices of each triangle.
    n : int
        Number of vertices.

    Returns
    -------
    (m, 3) int64 C-contiguous array
        Always a new array: changing ``F`` later does not change it.

    Raises
    ------
    ArrayError
        Wrong shape, non-integer values, no faces, or an index outside 0..n-1.
    """
    arr = np.asarray(F)
    if arr.dtype.kind not in "iu" and arr.size:
        if arr.dtype.kind != "f" or not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
            raise ArrayError(f"F must hold integer vertex indices, got dtype {arr.dtype}")
    arr = np.array(arr, dtype=np.int64, order="C", copy=True)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ArrayError(f"F must have shape (m, 3), got {arr.shape}")
    if arr.shape[0] == 0:
        raise ArrayError("F has no faces, expected at least one triangle")
    bad = (arr < 0) | (arr >= n)
    if bad.any():
        f = np.flatnonzero(bad.any(axis=1))[0]
        raise ArrayError(f"F[{f}] = {arr[f].tolist()} refers to a vertex outside 0..{n - 1}")
    return arr


def as_integer(value: object, name: str, minimum: int | None = None, maximum: int | None = None) -> int:
    """Validate an integer argument of the API.

    Parameters
    ----------
    value : int or numpy integer
        Floats are refused, even integer-valued ones, and so are bools.
    name : str
        Name used in error messages.
    minimum, maximum : int, optional
        Inclusive bounds.

    Returns
    -------
    int

    Raises
    ------
    OptionError
        Not an integer, or outside the bounds (an :class:`ArrayError`).
    """
    return check_integer(name, value, minimum=minimum, maximum=maximum)


def unit_scale(V: FloatArray) -> float:
    """A power of two s that brings V's bounding-box diagonal into [0.5, 1): ``V * s`` is exact.

    The interpolators build their systems on the start pose's edge vectors
    times s, so that results do not depend on units: no triangle area or
    normal-matrix entry under- or overflows at any scale, and scaling by a
    power of two rounds nothing. Translations never enter (only edge
    vectors do), so none is applied.

    Parameters
    ----------
    V : (n, 2) float64 array

    Returns
    -------
    float
        0.5 for an empty or point set (``mesh_scale`` is 1 there).
    """
    return float(np.ldexp(1.0, -np.frexp(mesh_scale(V))[1]))


def mesh_scale(V: FloatArray) -> float:
    """Length of the bounding-box diagonal (1.0 for an empty or point set).

    Parameters
    ----------
    V : (n, 2) float64 array

    Returns
    -------
    float
    """
    if len(V) == 0:
        return 1.0
    diag = float(np.hypot(*(V.max(axis=0) - V.min(axis=0))))
    return diag if diag > 0 else 1.0


def check_start_triangles(P: FloatArray, F: IntArray, path: str | None = None,
                          face_lines: IntArray | None = None) -> FloatArray:
    """Refuse start triangles with zero area (their map is undefined).

    Parameters
    ----------
    P : (n, 2) float64 array
    F : (m, 3) int64 array
    path : str, optional
        File the faces came from, for the message.
    face_lines : (m,) int64 array, optional
        Source line of each face, for the message.

    Returns
    -------
    areas : (m,) float64 array
        Signed areas of the triangles of ``P * unit_scale(P)`` (so that no
        area underflows, whatever the units).

    Raises
    ------
    DegenerateTriangleError
    """
    P = P * unit_scale(P)
    areas = signed_areas(P, F)
    tiny = np.abs(areas) <= 1e-14 * mesh_scale(P) ** 2
    if tiny.any():
        f = int(np.flatnonzero(tiny)[0])
        line = None if face_lines is None else int(face_lines[f])
        corners = ", ".join(str(i + 1) for i in F[f])
        others = int(tiny.sum()) - 1
        more = f" (and {others} more)" if others else ""
        raise DegenerateTriangleError(
            f"triangle {f + 1} (vertices {corners}) has zero area in the start pose{more}; "
            f"expected a non-degenerate triangle",
            path,
            line,
        )
    return areas


@dataclass(frozen=True, eq=False)
class Mesh:
    """A 2D triangle mesh, validated once where it is made and trusted downstream.

    Build one with :meth:`from_arrays` (or a reader such as
    :func:`core.read_mesh`): both check the arrays, and the interpolators
    and :class:`~core.deform.ARAPDeformer` given a ``Mesh`` in place of
    ``(P, F)`` do not check it again. What the solvers derive from the rest
    mesh alone (areas, scale, components, adjacency) is computed on first
    use and kept, so every solver built on one ``Mesh`` shares it. The
    constructor itself checks only the arrays' types and shapes (O(1)); a
    mesh is a value: its arrays must not be changed after it is made.

    Attributes
    ----------
    vertices : (n, 2) float64 array
        Start pose (x, y), y up.
    faces : (m, 3) int64 array
        0-based triangle corners.
    path : str or None
        File it was read from.
    face_lines : (m,) int64 array or None
        1-based source line of each triangle (polygons give several).
    warnings : tuple of str
        What was odd but handled (also issued as :class:`InputWarning`).
    uv : (n, 2) float64 array or None
        Texture coordinates of each vertex (OBJ ``vt``: u right, v up, the
        image spanning 0..1 on both), or None for a mesh without them.
        Vertices no triangle uses get (0, 0).
    image : str or None
        The image the texture coordinates refer to (an OBJ's ``map_Kd``,
        resolved against its ``.mtl`` file's folder), or None.
    """

    vertices: FloatArray
    faces: IntArray
    path: str | None = None
    face_lines: IntArray | None = None
    warnings: tuple[str, ...] = ()
    _components: tuple[IntArray, int] | tuple[()] = field(default=(), repr=False)
    uv: FloatArray | None = None
    image: str | None = None

    def __post_init__(self) -> None:
        V, F = self.vertices, self.faces
        if not (isinstance(V, np.ndarray) and V.dtype == np.float64 and V.ndim == 2 and V.shape[1] == 2):
            raise ArrayError(f"Mesh.vertices must be an (n, 2) float64 array, got {_described(V)}; "
                             f"use Mesh.from_arrays to check and convert arrays")
        if not (isinstance(F, np.ndarray) and F.dtype == np.int64 and F.ndim == 2 and F.shape[1] == 3):
            raise ArrayError(f"Mesh.faces must be an (m, 3) int64 array, got {_described(F)}; "
                             f"use Mesh.from_arrays to check and convert arrays")

    @classmethod
    def from_arrays(cls, V: ArrayLike, F: ArrayLike, path: str | None = None, uv: ArrayLike | None = None,
                    image: str | None = None, name: str = "V") -> Mesh:
        """Build a validated mesh from arrays.

        Parameters
        ----------
        V : (n, 2) array_like
        F : (m, 3) array_like
            0-based indices.
        path : str, optional
        uv : (n, 2) array_like, optional
            Texture coordinates per vertex.
        image : str, optional
            The image ``uv`` refers to.
        name : str
            What error messages call ``V`` (the interpolators say ``P``).

        Returns
        -------
        Mesh
            Its :attr:`areas` already known (the check computes them).

        Raises
        ------
        ArrayError
            Arrays of the wrong shape or values (:func:`as_vertices`, :func:`as_faces`).
        DegenerateTriangleError
            A triangle of zero area (:func:`check_start_triangles`).
        """
        V = as_vertices(V, name)
        F = as_faces(F, len(V))
        areas = check_start_triangles(V, F, path)
        uv = None if uv is None else as_vertices(uv, "uv", n=len(V))
        mesh = cls(V, F, path, uv=uv, image=None if image is None else str(image))
        mesh.__dict__["areas"] = areas  # what cached_property would store
        return mesh

    @property
    def n_vertices(self) -> int:
        """int : number of vertices n."""
        return len(self.vertices)

    @property
    def n_faces(self) -> int:
        """int : number of triangles m."""
        return len(self.faces)

    @cached_property
    def areas(self) -> FloatArray:
        """(m,) float64 array : signed areas of the triangles of ``vertices * unit_scale`` (computed once).

        Raises
        ------
        DegenerateTriangleError
            A triangle of zero area (naming the file and line if known).
        """
        areas = check_start_triangles(self.vertices, self.faces, self.path, self.face_lines)
        areas.setflags(write=False)
        return areas

    @cached_property
    def scale(self) -> float:
        """float : the length of the bounding-box diagonal (:func:`mesh_scale`)."""
        return mesh_scale(self.vertices)

    @cached_property
    def unit_scale(self) -> float:
        """float : the power of two that brings the mesh into the unit box (:func:`unit_scale`)."""
        return unit_scale(self.vertices)

    @cached_property
    def adjacency(self) -> IntArray:
        """(k, 2) int64 array : pairs of triangles sharing an edge (:func:`core.geometry.face_adjacency`)."""
        return face_adjacency(self.faces)

    @cached_property
    def edge_table(self) -> EdgeTable:
        """Every edge once, where it first occurs and how many triangles use it (:func:`core.geometry.unique_edges`;
        the outline is ``edge_table.boundary``), computed once."""
        table = unique_edges(self.faces)
        for array in table:
            array.setflags(write=False)
        return table

    @cached_property
    def angle_forest(self) -> AngleForest:
        """The spanning forest along which rotation angles are made consistent (:func:`core.angles.angle_forest`)."""
        return angle_forest(self.faces)

    def components(self, face_labels: IntArray | None = None) -> tuple[IntArray, int]:
        """Vertex components through the triangles (computed once).

        Parameters
        ----------
        face_labels : (m,) int64 array, optional
            Each triangle's component if known (``IdealMaps.face_labels``),
            which saves walking the mesh when they are first computed.

        Returns
        -------
        labels : (n,) int64 array
            Component per vertex, -1 for unused vertices.
        count : int
        """
        if not self._components:
            labels, count = vertex_components(self.n_vertices, self.faces, face_labels)
            labels.setflags(write=False)
            object.__setattr__(self, "_components", (labels, count))
        return cast("tuple[IntArray, int]", self._components)

    @property
    def labels(self) -> IntArray:
        """(n,) int64 array : component of each vertex, -1 for unused ones (:meth:`components`)."""
        return self.components()[0]

    @property
    def n_components(self) -> int:
        """int : number of connected components (:meth:`components`)."""
        return self.components()[1]

    @property
    def used(self) -> BoolArray:
        """(n,) bool array : True where some triangle uses the vertex (from :meth:`components`)."""
        return self.components()[0] >= 0

    @property
    def unused_vertices(self) -> IntArray:
        """(k,) int64 array : vertices used by no triangle."""
        return np.flatnonzero(~self.used)


def _described(value: object) -> str:
    if isinstance(value, np.ndarray):
        return f"a {value.dtype} array of shape {value.shape}"
    return type(value).__name__


def as_mesh(P: ArrayLike | Mesh, F: ArrayLike | None, who: str) -> Mesh:
    """The rest mesh of a solver: a :class:`Mesh` as it is, or arrays checked once into one.

    Parameters
    ----------
    P : Mesh or (n, 2) array_like
        A mesh (trusted: it was validated when it was made) or the rest pose.
    F : (m, 3) array_like or None
        The triangles; None (or the mesh's own faces) with a Mesh.
    who : str
        The solver's name, for the messages.

    Returns
    -------
    Mesh
        With :attr:`Mesh.areas` known.

    Raises
    ------
    ArrayError
        No faces, faces given beside a Mesh, or arrays :meth:`Mesh.from_arrays` refuses.
    DegenerateTriangleError
        A rest triangle of zero area.
    """
    if isinstance(P, Mesh):
        if F is not None and F is not P.faces:
            raise ArrayError(f"{who} takes a Mesh or the arrays (P, F), not both: pass F=None with a Mesh")
        return P
    if F is None:
        raise ArrayError(f"{who} needs the faces F, got None")
    return Mesh.from_arrays(P, F, name="P")

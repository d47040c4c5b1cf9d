"""Per-triangle ideal maps of the interpolation (Alexa et al. 2000, sec. 3).

Each start triangle's map onto its end triangle is split into a rotation
and a symmetric stretch, and both are interpolated: the rotation angle
linearly (made consistent across neighbours, :mod:`core.angles`), the
stretch linearly from the identity. Both interpolators measure distortion
against these maps, and the ARAP interpolator fits its frames to them.
"""

from __future__ import annotations

import numpy as np

from .angles import AngleForest, consistent_angles
from .arraytypes import FloatArray
from .geometry import edge_areas, edge_matrices, inverse_2x2, polar_2x2, rotation_matrices, unit_complex
from .mesh import unit_scale

__all__ = ["RestTriangles", "IdealMaps"]


class RestTriangles:
    """The start triangles of a rest pose, from which every map is measured.

    Parameters
    ----------
    P : (n, 2) float64 array
        Rest (start) pose, validated by the caller.
    F : (m, 3) int64 array
    areas : (m,) float64 array, optional
        Signed areas of the start triangles scaled by ``scale``, if the
        caller has them (``check_start_triangles``).
    scale : float, optional
        A power of two by which the edge vectors are multiplied before
        anything is computed from them (default ``unit_scale(P)``).

    Attributes
    ----------
    F : (m, 3) int64 array
    scale : float
    start_inverse : (m, 2, 2) float64 array
        Inverse edge matrices of the start triangles scaled by ``scale``.
    areas : (m,) float64 array
        Signed areas of the start triangles scaled by ``scale``.
    """

    def __init__(self, P: np.ndarray, F: np.ndarray, areas: np.ndarray | None = None,
                 scale: float | None = None) -> None:
        self.F = F
        self.scale = unit_scale(P) if scale is None else float(scale)
        E = edge_matrices(P, F)
        E *= self.scale
        self.start_inverse = inverse_2x2(E)
        self.areas = edge_areas(E) if areas is None else areas

    def maps_to(self, X: np.ndarray) -> np.ndarray:
        """Linear maps from the start triangles to those of pose X.

        Parameters
        ----------
        X : (n, 2) float64 array

        Returns
        -------
        (m, 2, 2) float64 array
        """
        E = edge_matrices(X, self.F)
        E *= self.scale
        return E @ self.start_inverse


class IdealMaps(RestTriangles):
    """Per-triangle ideal maps ``A(t) = R(t theta) ((1 - t) I + t S)``.

    Parameters
    ----------
    P, Q : (n, 2) float64 arrays
        Start and end pose (validated by the caller).
    F : (m, 3) int64 array
    turns : int
        Extra whole turns added to every rotation angle.
    areas : (m,) float64 array, optional
        Signed areas of the start triangles scaled by ``scale``, if the
        caller has them (``check_start_triangles``).
    scale : float, optional
        A power of two by which the edge vectors are multiplied before
        anything is computed from them (default ``unit_scale(P)``): the maps
        do not depend on it, but no area or inverse under- or overflows.
    rest : RestTriangles, optional
        Start triangles already computed from P (then ``areas`` and
        ``scale`` are taken from it).
    forest : tuple, optional
        ``core.angles.angle_forest(F)``, shared by the maps of many poses.

    Attributes
    ----------
    A : (m, 2, 2) float64 array
        Map of each start triangle onto its end triangle.
    start_inverse : (m, 2, 2) float64 array
        Inverse edge matrices of the start triangles scaled by ``scale``
        (the unit box), kept for ``maps_to``.
    scale : float
    theta : (m,) float64 array
        Rotation of each triangle, consistent across neighbours; the
        area-weighted mean of each component lies in (-pi, pi] (plus turns).
    face_labels : (m,) int64 array
        Connected component of each triangle (triangles sharing a vertex
        share one), numbered from 0.
    areas : (m,) float64 array
        Signed areas of the start triangles scaled by ``scale``.
    S : (m, 2, 2) float64 array
        ``R(theta)^T A``, so that ``R(theta) S == A`` exactly.
    """

    def __init__(self, P: np.ndarray, Q: np.ndarray, F: np.ndarray, turns: int = 0,
                 areas: np.ndarray | None = None, scale: float | None = None, rest: RestTriangles | None = None,
                 forest: AngleForest | None = None) -> None:
        if rest is None:
            super().__init__(P, F, areas, scale)
        else:  # the start triangles are shared, e.g. by every key of a sequence
            self.F, self.scale, self.start_inverse, self.areas = rest.F, rest.scale, rest.start_inverse, rest.areas
        self.A = self.maps_to(Q)
        raw, _ = polar_2x2(self.A)
        shared = {} if forest is None else {"forest": forest}
        self.theta, self.face_labels = consistent_angles(raw, F, self.areas, turns, return_labels=True, **shared)
        self.S: FloatArray = np.swapaxes(rotation_matrices(self.theta), 1, 2) @ self.A

    def at(self, t: float) -> np.ndarray:
        """Ideal maps at time t.

        Parameters
        ----------
        t : float

        Returns
        -------
        (m, 2, 2) float64 array
        """
        # Entry by entry: no (m, 2, 2) temporaries and no broadcast strides.
        S, u = self.S, 1 - t
        z = unit_complex(self.theta, t)
        c, s = z.real, z.imag
        m00 = t * S[:, 0, 0]
        m00 += u
        m01 = t * S[:, 0, 1]
        m10 = t * S[:, 1, 0]
        m11 = t * S[:, 1, 1]
        m11 += u
        out = np.empty_like(S)
        out[:, 0, 0] = c * m00 - s * m10
        out[:, 0, 1] = c * m01 - s * m11
        out[:, 1, 0] = s * m00 + c * m10
        out[:, 1, 1] = s * m01 + c * m11
        return out

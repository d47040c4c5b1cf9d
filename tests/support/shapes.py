"""Tiny analytic meshes shared by the core's tests: one triangle, a grid of unit squares, a rotation."""

from __future__ import annotations

import math

import numpy as np

from shapeinterp.core.geometry import rotation_matrices

__all__ = ["TRI_P", "TRI_F", "rot", "square_mesh"]

#: One counter-clockwise right triangle.
TRI_P = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
TRI_F = np.array([[0, 1, 2]])


def rot(deg):
    """The 2x2 rotation by ``deg`` degrees."""
    return rotation_matrices(np.array([math.radians(deg)]))[0]


def square_mesh(k=4):
    """A k x k grid of unit squares split into triangles."""
    xs, ys = np.meshgrid(np.arange(k + 1.0), np.arange(k + 1.0))
    V = np.stack([xs.ravel(), ys.ravel()], 1)
    idx = np.arange((k + 1) ** 2).reshape(k + 1, k + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return V, F

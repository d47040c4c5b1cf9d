"""Type aliases of the arrays :mod:`core` passes around, for annotations.

Shapes are not part of numpy's types; the docstrings give them
(``V (n, 2) float64``, ``F (m, 3) int64``, ...).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["FloatArray", "IntArray", "ComplexArray", "BoolArray", "AnyArray"]

#: float64 arrays: vertices, poses, texture coordinates, measures.
FloatArray = NDArray[np.float64]
#: int64 arrays: faces, vertex and triangle indices, labels.
IntArray = NDArray[np.int64]
#: complex128 arrays: points and rotations in the complex plane.
ComplexArray = NDArray[np.complex128]
#: bool arrays: masks.
BoolArray = NDArray[np.bool_]
#: Arrays of any dtype (indices of either integer width, mixed results).
AnyArray = NDArray[Any]

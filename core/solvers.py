"""Sparse symmetric positive definite solvers: factor once, solve many times."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .errors import ArrayError

__all__ = ["SOLVERS", "factor"]

SOLVERS = ("cholespy", "splu")


class _Cholespy:
    """Sparse Cholesky from the self-contained ``cholespy`` wheel."""

    def __init__(self, L):
        from cholespy import CholeskySolverD, MatrixType

        L = L.tocsr()
        self.n = L.shape[0]
        self._solver = CholeskySolverD(
            self.n,
            L.indptr.astype(np.int32),
            L.indices.astype(np.int32),
            L.data.astype(np.float64),
            MatrixType.CSR,
        )

    def solve(self, b):
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        self._solver.solve(b, x)
        return x


class _Splu:
    """scipy's SuperLU with its default options (COLAMD ordering)."""

    def __init__(self, L):
        self.n = L.shape[0]
        self._lu = splu(L.tocsc())

    def solve(self, b):
        return self._lu.solve(np.asarray(b, dtype=np.float64))


def factor(L, solver="cholespy"):
    """Factor a sparse SPD matrix once.

    Parameters
    ----------
    L : (k, k) scipy sparse matrix
        Symmetric positive definite.
    solver : {"cholespy", "splu"}

    Returns
    -------
    object
        Has ``solve(b)`` for b of shape (k,) or (k, r), returning x with
        ``L @ x == b``.
    """
    if solver not in SOLVERS:
        raise ArrayError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
    L = sp.csr_matrix(L)
    return _Cholespy(L) if solver == "cholespy" else _Splu(L)

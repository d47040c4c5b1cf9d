"""Sparse symmetric positive definite solvers: factor once, solve many times.

Solver choice, measured by ``benchmarks/bench_arap.py`` (table in the README):
``cholespy`` (CHOLMOD's simplicial Cholesky, nested-dissection ordering)
solves 3-4x faster than ``scipy.sparse.linalg.splu`` at every size from 1k
to 1M triangles and factors faster at 1M, but factors up to 2x slower below
about 100k triangles (its METIS ordering costs more than SuperLU's COLAMD
there). SuperLU with ``permc_spec="MMD_AT_PLUS_A"`` (symmetric mode, no
pivoting) factors fastest up to 100k and solves faster than its default
there, but at 1M factors 2x slower than the default and solves no faster;
without symmetric mode that ordering takes minutes at 100k triangles.

So ``"auto"`` (the default) takes SuperLU in symmetric mode with the MMD
ordering below ``AUTO_CHOLESPY_MIN`` unknowns, where factoring dominates and
frames cost microseconds, and ``cholespy`` above, where the per-frame solve
dominates. ``"cholespy"``, ``"splu"`` (default options) and ``"splu-symmetric"``
(symmetric mode and the MMD ordering at every size) force one.

Threads: SuperLU releases Python's lock (the GIL) while it factors, and
cholespy does not, so a cholespy factorization in a worker thread stops
every other thread for its whole length (0.16-0.25 s at 25k unknowns).
The app builds its documents beside the window with ``"splu-symmetric"``
(:data:`app.loading_task.WORKER_SOLVER`).
"""

from __future__ import annotations

import threading
from typing import Protocol, cast

import numpy as np
from numpy.typing import NDArray
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .options import check_choice

__all__ = ["SOLVERS", "AUTO_CHOLESPY_MIN", "Factorization", "factor"]

SOLVERS = ("auto", "cholespy", "splu", "splu-symmetric")
#: Unknowns from which "auto" uses cholespy (about 40k triangles).
AUTO_CHOLESPY_MIN = 20_000


class Factorization(Protocol):
    """A factored sparse SPD matrix: what :func:`factor` returns.

    Attributes
    ----------
    n : int
        Size k of the (k, k) matrix.
    """

    n: int

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Solve ``L x = b``; safe to call from several threads at once.

        Parameters
        ----------
        b : (k,) or (k, r) float64 array

        Returns
        -------
        (k,) or (k, r) float64 array
            x, a new array.
        """
        ...


class _Cholespy:
    """Sparse Cholesky from the self-contained ``cholespy`` wheel.

    CHOLMOD reads only the lower triangle, so only that is handed over, as
    coordinate triplets: cholespy sorts them and adds up duplicates itself.
    Its solve copies b into one work array kept in the solver, so solves
    of one factorization take turns (a lock; uncontended, it costs well
    under a microsecond against milliseconds of solve).
    """

    def __init__(self, L: sp.coo_matrix) -> None:
        from cholespy import CholeskySolverD, MatrixType

        self.n: int = L.shape[0]
        self._solver = CholeskySolverD(
            self.n,
            np.ascontiguousarray(L.row, dtype=np.int32),
            np.ascontiguousarray(L.col, dtype=np.int32),
            np.ascontiguousarray(L.data, dtype=np.float64),
            MatrixType.COO,
        )
        self._lock = threading.Lock()

    def solve(self, b: np.ndarray) -> NDArray[np.float64]:
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        with self._lock:
            self._solver.solve(b, x)
        return x


class _Splu:
    """scipy's SuperLU: default options (COLAMD ordering, partial pivoting), or
    symmetric mode with the minimum-degree ordering of ``L + L^T``."""

    def __init__(self, L: sp.csc_matrix, symmetric: bool = False) -> None:
        self.n: int = L.shape[0]
        if symmetric:
            self._lu = splu(L, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                            options={"SymmetricMode": True})
        else:
            self._lu = splu(L)

    def solve(self, b: np.ndarray) -> NDArray[np.float64]:
        return cast("NDArray[np.float64]", self._lu.solve(np.asarray(b, dtype=np.float64)))


def factor(L: sp.spmatrix | sp.sparray, solver: str = "auto", lower: bool = False) -> Factorization:
    """Factor a sparse SPD matrix once.

    Parameters
    ----------
    L : (k, k) scipy sparse matrix
        Symmetric positive definite.
    solver : {"auto", "cholespy", "splu", "splu-symmetric"}
    lower : bool
        True if ``L`` holds only the lower triangle (diagonal included) of
        the symmetric matrix.

    Returns
    -------
    Factorization
        Has ``solve(b)`` for b of shape (k,) or (k, r), returning x with
        ``L @ x == b``, and ``n == k``.
    """
    check_choice("solver", solver, SOLVERS)
    L = sp.coo_matrix(L)
    if solver == "auto":
        solver = "cholespy" if L.shape[0] >= AUTO_CHOLESPY_MIN else "splu-symmetric"
    if solver == "cholespy":
        return _Cholespy(L if lower else sp.tril(L, format="coo"))
    if lower:  # mirror the strictly lower entries
        off = L.row != L.col
        L = sp.coo_matrix(
            (np.concatenate((L.data, L.data[off])),
             (np.concatenate((L.row, L.col[off])), np.concatenate((L.col, L.row[off])))),
            shape=L.shape,
        )
    return _Splu(L.tocsc(), symmetric=solver == "splu-symmetric")

"""Solves of one held set's matrix with the factorization of a nearby one (``with_handles(..., update=True)``)."""

from __future__ import annotations

from typing import Any, cast

import numpy as np
import scipy.sparse as sp
from scipy.linalg import cho_factor, cho_solve

from .arraytypes import BoolArray, FloatArray
from .solvers import Factorization

__all__ = ["CorrectedFactor", "times_transposed"]


def times_transposed(a: FloatArray, Bt: Any) -> FloatArray:
    """``Bt.T @ a`` for a (k,) or (k, c) and Bt (k, n) C-contiguous: as ``(a.T @ Bt).T``, which measured
    2x faster than the (n, k) product for tall, thin B."""
    return cast(FloatArray, (a.T @ Bt).T)


class CorrectedFactor:
    """Solves of one held set's matrix with the factorization of another's (a ``core.solvers.Factorization``).

    ``held_matrix`` M1 of held set H1 from a factorization of M0, of H0:
    the two agree outside the rows and columns of the few vertices U whose
    held state differs; O are the others, A the block O x O of both.

    - ``A^-1 r`` (r zero on U): ``z - W C^-1 z_U`` with ``z = M0^-1 r``,
      ``W = M0^-1 E_U`` and ``C = W_U`` (the multipliers that hold z at 0
      on U);
    - the vertices R of U that M1 frees join through their Schur complement
      ``S = M1_RR - B^T A^-1 B``, with ``B = M1_OR``;
    - those that M1 holds are the identity's rows.

    Exact but for rounding: the solutions of a factorization of M1 to
    rounding, not bit for bit.

    Parameters
    ----------
    base : Factorization
        Of M0.
    N : (n, n) scipy.sparse.csr_matrix
        The normal matrix, no vertex held.
    held0, held1 : (n,) bool arrays
        H0 and H1.
    """

    def __init__(self, base: Factorization, N: sp.csr_matrix, held0: BoolArray, held1: BoolArray) -> None:
        self.n, self._base = base.n, base
        U = np.flatnonzero(held0 != held1)
        E = np.zeros((self.n, len(U)))
        E[U, np.arange(len(U))] = 1.0
        W = base.solve(E)
        # The multipliers' correction W C^-1 z_U as one product with (C^-1 W^T), C^-1 applied once here.
        self._U, self._Gt = U, np.ascontiguousarray(cho_solve(cho_factor(W[U]), W.T))
        self._R, self._S_new = U[~held1[U]], U[held1[U]]
        if len(self._R):
            rows = N[self._R]
            outside = ~held1
            outside[U] = False  # O's free vertices: B's rows
            self._Bt = sp.csr_matrix(rows.multiply(outside[None, :]))
            Z = self._solve_outside(self._Bt.T.toarray())
            S = rows[:, self._R].toarray() - self._Bt @ Z
            self._Zt, self._S_inv = np.ascontiguousarray(Z.T), cho_solve(cho_factor(S), np.eye(len(S)))

    def _solve_outside(self, r: FloatArray) -> FloatArray:
        """``A^-1 r`` for r (n, c) zero on U; zero on U."""
        z = self._base.solve(r)
        z -= times_transposed(z[self._U], self._Gt)
        z[self._U] = 0.0
        return z

    def solve(self, b: np.ndarray) -> FloatArray:
        b = np.asarray(b, dtype=np.float64)
        r = b.copy()
        r[self._U] = 0.0
        y = self._solve_outside(r)
        if len(self._R):
            y_R = self._S_inv @ (b[self._R] - self._Bt @ y)
            y -= times_transposed(y_R, self._Zt)
            y[self._R] = y_R
        y[self._S_new] = b[self._S_new]
        return y

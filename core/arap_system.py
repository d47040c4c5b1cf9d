"""What an ARAP solver builds from its rest mesh alone, once: the shared part of
:class:`core.interpolate.ARAPInterpolator` and the keyframe sequences
(:mod:`core.keyframes`).

The connected components, the held vertices, the normal matrix (factored
once, :mod:`core.solvers`), its condition estimate, the anchor's weights,
the translation that puts a solved frame's anchor points where they belong,
and the helper thread that shares a frame's right-hand side.
"""

from __future__ import annotations

import os
import threading
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Generic, TypeVar, cast

import numpy as np
import scipy.sparse as sp

from .anchor import Anchor, AnchorWeights, resolve_anchor
from .arraytypes import ComplexArray, FloatArray, IntArray
from .errors import ArrayError, ConditionWarning, OptionError
from .geometry import singular_values_2x2
from .ideal import RestTriangles
from .options import check_choice, is_integer
from .solvers import AUTO_CHOLESPY_MIN, factor
from .system import hat_gradients, normal_matrix

__all__ = ["ARAPSystem", "check_arap_options", "free_cpus", "WEIGHTS", "THREADS", "PARALLEL_MIN_TRIANGLES",
           "CONDITION_WARN", "CONDITION_NAMES", "FRAME_BLOCK", "as_times", "frame_blocks", "solves_in_blocks"]

#: The resolved anchor of a solver: an ``AnchorSnapshot``, or a sequence's ``SequenceAnchor``.
SnapshotT = TypeVar("SnapshotT", bound=AnchorWeights)
T = TypeVar("T")

#: Triangle weights of the ARAP energy.
WEIGHTS = ("uniform", "area")
#: What ``threads`` may be.
THREADS = (None, 1, 2)
#: Triangles from which ``ARAPInterpolator(threads=None)`` shares each frame's
#: right-hand side with a helper thread (``benchmarks/bench_threads.py``).
PARALLEL_MIN_TRIANGLES = 50_000
#: Condition estimate above which ``ARAPInterpolator`` issues a
#: :class:`~core.errors.ConditionWarning`: frames may then be off by about
#: 2e-16 times the estimate at most, relative to the mesh size (2e-5 here).
CONDITION_WARN = 1e11
#: Worst triangles a ConditionWarning names.
CONDITION_NAMES = 3
#: Frames whose systems ``frames(times)`` solves together, in one multi-column cholespy solve:
#: CHOLMOD reads its factor once for all of them. ``benchmarks/bench_export.py`` (docs/performance.md):
#: from 10k to 129k triangles a frame's solve costs about half a lone one's with 2 to 8 frames a
#: block, and more again from 16 on, where the right-hand sides no longer fit in the cache.
FRAME_BLOCK = 8


def as_times(times: object) -> list[object]:
    """The times of a ``frames(times)`` call as a list, each still to be checked by the interpolator.

    Raises
    ------
    ArrayError
        Not a 1-D sequence (a list, tuple or 1-D array).
    """
    if isinstance(times, np.ndarray) and times.ndim == 1:
        return list(times)
    if isinstance(times, (list, tuple, range)):
        return list(times)
    shape = f"an array of shape {times.shape}" if isinstance(times, np.ndarray) else repr(times)
    raise ArrayError(f"times must be a 1-D sequence of times, got {shape}")


def solves_in_blocks(solver: str, unknowns: int) -> bool:
    """Whether :func:`core.solvers.factor` with this ``solver`` and this many unknowns makes a factorization
    that solves many frames at once faster than one by one: cholespy's does; SuperLU's multi-column solve
    (BLAS level 3) was from 0.6x to 6x the time of the same frames one by one on a shared two-core machine,
    so with it frames are solved one at a time (and are then those of ``at`` bit for bit)."""
    return solver == "cholespy" or (solver == "auto" and unknowns >= AUTO_CHOLESPY_MIN)


def frame_blocks(items: Sequence[T], size: int = FRAME_BLOCK) -> list[Sequence[T]]:
    """``items`` cut into consecutive blocks of at most ``size``."""
    return [items[i:i + size] for i in range(0, len(items), size)]


def free_cpus() -> int:
    """CPUs this process may run on (all of them where the OS cannot say)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def check_arap_options(weights: object, threads: object) -> None:
    """Refuse what an ARAP solver cannot take: unknown weights or threads.

    Raises
    ------
    OptionError
        Naming the parameter, the value given and what is allowed.
    """
    check_choice("weights", weights, WEIGHTS)
    if not (threads is None or (is_integer(threads) and threads in (1, 2))):  # True == 1: checked apart
        raise OptionError(f"threads must be one of {', '.join(map(str, THREADS))}; got {threads!r}")


class ARAPSystem(Generic[SnapshotT]):
    """What an ARAP interpolator builds from the rest mesh alone, shared by
    :class:`core.interpolate.ARAPInterpolator` and :class:`core.keyframes.KeyframeInterpolator`.

    The connected components, the held vertices, the normal matrix
    (factored once), its condition estimate, the anchor's weights and the
    translation that puts a solved frame's anchor points where they belong.
    A subclass has ``P`` and ``F``, calls :meth:`_build_system` once and
    implements ``_snapshot(anchor)``.
    """

    # What the subclass provides (annotations only: no class attributes).
    P: FloatArray
    F: IntArray
    _lazy_lock: threading.Lock
    _anchoring: SnapshotT
    _snapshot: Callable[[Anchor | Sequence[int] | None], SnapshotT]

    def _build_system(self, rest: RestTriangles, components: tuple[IntArray, int], weights: str, solver: str,
                      threads: int | None) -> tuple[FloatArray, FloatArray, FloatArray | None]:
        """Components, held vertices, the factored system and the centroid weights.

        Parameters
        ----------
        rest : RestTriangles
            The start triangles of the rest pose ``self.P`` (e.g. its
            ``IdealMaps``).
        components : ((n,) int64 array, int)
            The rest mesh's vertex components (:meth:`core.mesh.Mesh.components`).
        weights, solver, threads
            As checked by :func:`check_arap_options`.

        Returns
        -------
        Gx, Gy : (3, m) float64 arrays
            The hat gradients (:func:`core.system.hat_gradients`), for the
            subclass's right-hand side.
        w : (m,) float64 array or None
            Triangle weights (None: uniform).
        """
        self.weights = weights
        self.solver = solver
        n, F = len(self.P), self.F
        self.labels, self.n_components = components
        self._used = self.labels >= 0
        used_idx = np.flatnonzero(self._used)
        # One reference vertex per component is held at the origin; the
        # true translation is added afterwards from the anchor.
        refs = used_idx[np.unique(self.labels[used_idx], return_index=True)[1]]
        free = self._used.copy()
        free[refs] = False
        self._held = np.flatnonzero(~free)  # reference and unused vertices: solution 0

        area = np.abs(rest.areas)
        w = None if weights == "uniform" else area
        Gx, Gy = hat_gradients(rest.start_inverse)
        N = normal_matrix(n, F, Gx, Gy, w, self._held)
        self._factor = factor(N, solver, lower=True)
        self._block = FRAME_BLOCK if solves_in_blocks(solver, n) else 1
        self.condition = self._estimate_condition(N, rest.scale)
        del N
        self._warn_if_ill_conditioned(rest.start_inverse)
        if threads is None:
            threads = 2 if len(F) >= PARALLEL_MIN_TRIANGLES and free_cpus() >= 2 else 1
        self.threads = int(threads)
        self._helper: ThreadPoolExecutor | None = None
        self._helper_pid: int | None = None
        # Area weight of each vertex within its component, for the centroid.
        vertex_area = np.bincount(F.ravel(), np.repeat(area, 3) / 3, minlength=n)
        comp_area = np.bincount(self.labels[used_idx], vertex_area[used_idx], minlength=self.n_components)
        self._centroid_w = np.zeros(n)
        self._centroid_w[used_idx] = vertex_area[used_idx] / comp_area[self.labels[used_idx]]
        self._centroid_w.setflags(write=False)
        self._one_piece = self.n_components == 1 and bool(self._used.all())
        return Gx, Gy, w

    def _estimate_condition(self, N: sp.coo_matrix, scale: float) -> float:
        """Condition estimate of the normal matrix N (lower triangle, coo), no dense matrix.

        Its largest eigenvalue is bounded by Gershgorin's row sums; its
        smallest is estimated by one step of inverse iteration (one
        two-column solve) from the start pose's coordinates in the unit box,
        shifted off the origin: N is a Laplacian-like operator whose lowest
        modes are smooth, so that start is mostly made of them (within 5% of
        twenty steps on slivers, grids and the benchmark's bar). The held
        rows (the identity, decoupled) are left out of both.
        """
        n = len(self.P)
        free = np.ones(n, bool)
        free[self._held] = False
        if not free.any():
            return 1.0
        off = N.row != N.col
        size = np.abs(N.data)
        rows = np.bincount(N.row, size, minlength=n) + np.bincount(N.col[off], size[off], minlength=n)
        largest = float(rows[free].max())
        x = self.P * scale
        x -= x.min(axis=0) - [0.5, 0.25]
        x[~free] = 0.0
        x /= np.linalg.norm(x, axis=0)
        growth = float(np.linalg.norm(self._factor.solve(x), axis=0).max())
        return max(1.0, largest * growth) if np.isfinite(growth) and growth > 0 else np.inf

    def _warn_if_ill_conditioned(self, start_inverse: FloatArray) -> None:
        if not self.condition > CONDITION_WARN:
            return
        s1, s2 = singular_values_2x2(start_inverse)
        with np.errstate(divide="ignore"):
            aspect = s1 / s2
        k = min(CONDITION_NAMES, len(aspect))
        worst = np.argpartition(-aspect, k - 1)[:k]
        worst = worst[np.argsort(-aspect[worst], kind="stable")]
        warnings.warn(ConditionWarning(self.condition, worst, aspect[worst]), stacklevel=4)

    @property
    def anchor(self) -> Anchor:
        """int, "centroid" or tuple of int : the current anchor, in canonical form."""
        return self._anchoring.anchor

    def set_anchor(self, anchor: Anchor | Sequence[int] | None) -> None:
        """Choose what moves on a straight line; O(n), no new factorization.

        The new anchor is checked and prepared whole, then swapped in as one
        attribute: a frame computed meanwhile in another thread uses
        wholly the old anchor or wholly the new one.

        Parameters
        ----------
        anchor : int, "centroid", sequence of int, or None
            See the class docstring; None is the default anchor.

        Raises
        ------
        AnchorError
            An anchor that :func:`core.anchor.resolve_anchor` refuses; the
            current anchor is then kept.
        """
        self._anchoring = self._snapshot(anchor)

    def _anchor_weights(self, anchor: Anchor | Sequence[int] | None
                        ) -> tuple[Anchor, tuple[int, ...], FloatArray, int | None]:
        """The canonical anchor, its pinned vertices, each vertex's weight in its
        component's anchor point (:class:`~core.anchor.AnchorSnapshot`) and the one pin."""
        anchor, pinned = resolve_anchor(anchor, self.labels)
        W = self._centroid_w.copy()
        if pinned:
            pinned_component = np.zeros(self.n_components, bool)
            pinned_component[self.labels[list(pinned)]] = True
            W[self._used & pinned_component[self.labels]] = 0.0  # labels of -1 are masked by _used
            W[list(pinned)] = 1.0
        return anchor, pinned, W, pinned[0] if self._one_piece and pinned else None

    def _anchoring_for(self, anchor: Anchor | Sequence[int] | None) -> SnapshotT:
        return self._anchoring if anchor is None else self._snapshot(anchor)

    def _component_sum(self, values: FloatArray) -> FloatArray:
        out = np.zeros((self.n_components, 2))
        out[:, 0] = np.bincount(self.labels[self._used], values[self._used, 0], minlength=self.n_components)
        out[:, 1] = np.bincount(self.labels[self._used], values[self._used, 1], minlength=self.n_components)
        return out

    def _solve_system(self, b: ComplexArray) -> FloatArray:
        """(n, 2) float64, C order: the solution of one complex right-hand side, held vertices at 0 (b is
        changed). C order whatever the solver gives (SuperLU: Fortran), as :meth:`_solve_systems` gives:
        the anchor's weighted sums of a frame then round alike in both (BLAS sums by memory order)."""
        b[self._held] = 0.0
        return np.ascontiguousarray(self._factor.solve(b.view(np.float64).reshape(len(self.P), 2)))

    def _solve_systems(self, B: ComplexArray) -> list[FloatArray]:
        """k (n, 2) float64 arrays: the solutions of k complex right-hand sides, the columns of the
        C-ordered (n, k) B, in one multi-column solve; held vertices at 0 (B is changed).

        Each solution is a new C-ordered array of its own, as
        :meth:`_solve_system`'s is: what is done with it next (the anchor's
        weighted sums) then rounds as it does for a frame solved alone.
        """
        B[self._held] = 0.0
        n, k = B.shape
        X = self._factor.solve(B.view(np.float64)).reshape(n, k, 2)  # frame j: columns 2 j, 2 j + 1
        return [np.ascontiguousarray(X[:, j]) for j in range(k)]

    def _solve_blocks(self, out: FloatArray, frames: Sequence[tuple[int, T]], rhs: Callable[[T], ComplexArray],
                      finish: Callable[[FloatArray, T], FloatArray]) -> None:
        """Solve frames ``FRAME_BLOCK`` at a time (one at a time where the solver does not gain from more,
        :func:`solves_in_blocks`): ``out[j] = finish(X, arg)`` for each ``(j, arg)`` of ``frames``, X the
        solution of ``rhs(arg)`` (the one-frame path's right-hand side and finish)."""
        for block in frame_blocks(frames, self._block):
            B = np.empty((len(self.P), len(block)), np.complex128)
            for c, (_, arg) in enumerate(block):
                B[:, c] = rhs(arg)
            X = self._solve_systems(B)
            for c, (j, arg) in enumerate(block):
                out[j] = finish(X[c], arg)

    def _translate(self, X: FloatArray, a: AnchorWeights, target: FloatArray) -> FloatArray:
        """Move each component of a solved frame X so that its anchor point (by
        the weights of snapshot ``a``) is at ``target[c]``; unused vertices are
        left to the caller. X is changed and returned."""
        if self._one_piece:
            X += target[0] - (X[a.pin] if a.pin is not None else a.weights @ X)
            return X
        offset = target - self._component_sum(a.weights[:, None] * X)
        X[self._used] += offset[self.labels[self._used]]
        return X

    def _helper_thread(self) -> ThreadPoolExecutor:
        """The helper's executor, made once in this process (a forked child has no thread of its parent's)."""
        pid = os.getpid()
        if self._helper_pid != pid:
            with self._lazy_lock:
                if self._helper_pid != pid:
                    self._helper = ThreadPoolExecutor(1, thread_name_prefix="arap-rhs")
                    self._helper_pid = pid  # after _helper: whoever sees this pid sees that executor
        return cast(ThreadPoolExecutor, self._helper)  # made above, in this process

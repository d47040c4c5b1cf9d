"""Linear and as-rigid-as-possible (Alexa, Cohen-Or & Levin 2000) interpolation.

Both interpolators precompute in their constructor and answer ``at(t)``
for any number of times; they share one interface, so callers can switch
between them freely. ``t`` outside [0, 1] extrapolates. The interface only
asks for ``at(t)``, so a later sequence of several keyframes can chain
interpolators without changing these calls.

Threads may share one interpolator: a frame depends only on its arguments
and on state that is either fixed in the constructor or swapped whole
(the anchor, :class:`~core.anchor.AnchorSnapshot`), and what is built on
first use (the ideal maps, the helper thread) is built under a lock.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .anchor import Anchor, AnchorSnapshot, resolve_anchor
from .distortion import Distortion, DistortionSummary, frame_distortion, summarize
from .errors import ArrayError
from .geometry import unit_complex, vertex_components
from .ideal import IdealMaps
from .mesh import as_faces, as_vertices, check_start_triangles
from .solvers import factor
from .system import hat_gradients, normal_matrix, rhs_matrices

__all__ = ["LinearInterpolator", "ARAPInterpolator", "interpolate_frame", "METHODS", "METHOD_LABELS", "WEIGHTS"]

#: The interpolation methods, in display order.
METHODS = ("linear", "arap")
#: How each method is named in titles, legends and status lines.
METHOD_LABELS = {"linear": "linear", "arap": "ARAP"}
WEIGHTS = ("uniform", "area")
#: Triangles from which ``ARAPInterpolator(threads=None)`` shares each frame's
#: right-hand side with a helper thread (``benchmarks/bench_threads.py``).
PARALLEL_MIN_TRIANGLES = 50_000


def _free_cpus():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _as_time(t):
    try:
        value = float(t)
    except (TypeError, ValueError):
        raise ArrayError(f"t must be a real number, got {t!r}") from None
    if not np.isfinite(value):
        raise ArrayError(f"t must be finite, got {value}")
    return value


class _Interpolator:
    """Shared part: validated poses, distortion measures and summaries."""

    method = ""

    def __init__(self, P, Q, F=None, turns=0):
        self.P = as_vertices(P, "P")
        self.Q = as_vertices(Q, "Q", n=len(self.P))
        self.F = None if F is None else as_faces(F, len(self.P))
        self._areas = None if self.F is None else check_start_triangles(self.P, self.F)
        self.turns = int(turns)
        self._ideal = None
        self._lazy_lock = threading.Lock()  # for what is built on first use

    @property
    def ideal(self) -> IdealMaps:
        """IdealMaps : the ideal per-triangle maps (built once, on first use)."""
        ideal = self._ideal
        if ideal is None:
            if self.F is None:
                raise ArrayError("this interpolator has no faces F; pass F to measure distortion")
            with self._lazy_lock:
                if self._ideal is None:
                    self._ideal = IdealMaps(self.P, self.Q, self.F, self.turns, self._areas)
                ideal = self._ideal
        return ideal

    def at(self, t: float) -> np.ndarray:
        """Vertex positions at time t.

        Parameters
        ----------
        t : float
            0 gives P, 1 gives Q; outside [0, 1] extrapolates.

        Returns
        -------
        (n, 2) float64 array
            A new array, the caller's to keep or change.
        """
        return self._solve(_as_time(t))

    def distortion(self, X: ArrayLike, t: float) -> Distortion:
        """Per-triangle distortion of frame X against the ideal maps A(t).

        Parameters
        ----------
        X : (n, 2) array_like
            A frame, e.g. ``self.at(t)``.
        t : float
            The frame's time.

        Returns
        -------
        Distortion
        """
        t = _as_time(t)
        X = as_vertices(X, "X", n=len(self.P))
        ideal = self.ideal
        return frame_distortion(ideal.maps_to(X), ideal.at(t))

    def distortion_summary(self, samples: int = 101) -> DistortionSummary:
        """Maximum and mean of each distortion measure over t in [0, 1].

        Parameters
        ----------
        samples : int
            Number of equally spaced times, at least 2.

        Returns
        -------
        DistortionSummary
        """
        if int(samples) < 2:
            raise ArrayError(f"samples must be at least 2, got {samples}")
        ts = np.linspace(0.0, 1.0, int(samples))
        self.ideal  # noqa: B018  (fail early without faces)
        return summarize((t, self.distortion(self._solve(t), t)) for t in ts)


class LinearInterpolator(_Interpolator):
    """Straight-line vertex paths ``V(t) = P + t (Q - P)`` (report eqs. 1-2).

    Parameters
    ----------
    P, Q : (n, 2) array_like
        Start and end pose.
    F : (m, 3) array_like, optional
        Triangles; needed only for distortion measures.
    turns : int, optional
        Extra turns of the ideal maps the distortion is measured against.
    """

    method = "linear"

    def __init__(self, P: ArrayLike, Q: ArrayLike, F: ArrayLike | None = None, turns: int = 0):
        super().__init__(P, Q, F, turns)
        self._delta = self.Q - self.P

    def _solve(self, t):
        return self.P + t * self._delta


class ARAPInterpolator(_Interpolator):
    """As-rigid-as-possible interpolation (Alexa et al. 2000; report sec. 4).

    Each frame minimizes ``sum_f w_f |B_f(t) - A_f(t)|_F^2`` over the vertex
    positions, where B_f is the frame's map of triangle f. The normal matrix
    is factored once here; a frame costs one sparse right-hand side and one
    two-column back-substitution. The energy is translation invariant, so
    each connected component's translation comes from its anchor, and
    changing the anchor costs O(n).

    Parameters
    ----------
    P, Q : (n, 2) array_like
        Start and end pose.
    F : (m, 3) array_like
        Triangles (0-based); no start triangle may have zero area.
    anchor : int, "centroid", sequence of int, or None
        What moves on a straight line (:mod:`core.anchor`). ``k``: vertex k
        moves from P[k] to Q[k] (the report's choice); other components
        follow their centroid. ``"centroid"``: each component's
        area-weighted centroid moves straight. A sequence pins one vertex
        in each of several components. None (default): vertex 0 if a
        triangle uses it, else ``"centroid"`` (``default_anchor``).
    weights : {"uniform", "area"}
        ``"uniform"``: every triangle counts once (report eq. 9);
        ``"area"``: weighted by start area, independent of the meshing
        (Baxter et al. 2008).
    turns : int
        Extra whole turns of the rotation (default: angles in (-pi, pi]).
    solver : {"auto", "cholespy", "splu"}
        Sparse factorization: ``"auto"`` takes SuperLU (symmetric mode)
        for small meshes and cholespy for large ones (see
        :mod:`core.solvers`).
    threads : {None, 1, 2}
        Threads that compute a frame's right-hand side: 1, the calling
        thread alone; 2, shared with one helper thread (numpy and scipy
        release the GIL there). ``None`` (default) takes 2 for meshes of at
        least ``PARALLEL_MIN_TRIANGLES`` triangles when two CPUs are free.

    Attributes
    ----------
    labels : (n,) int64 array
        Connected component of each vertex, -1 for vertices used by no
        triangle.
    n_components : int
        Number of components c.

    Examples
    --------
    >>> arap = ARAPInterpolator(P, Q, F, anchor=0)       # doctest: +SKIP
    >>> X = arap.at(0.5)                                 # doctest: +SKIP
    """

    method = "arap"

    def __init__(self, P: ArrayLike, Q: ArrayLike, F: ArrayLike,
                 anchor: Anchor | Sequence[int] | None = None,
                 weights: Literal["uniform", "area"] = "uniform", turns: int = 0,
                 solver: Literal["auto", "cholespy", "splu"] = "auto", threads: Literal[1, 2] | None = None):
        if F is None:
            raise ArrayError("ARAPInterpolator needs the faces F, got None")
        if weights not in WEIGHTS:
            raise ArrayError(f"weights must be one of {', '.join(WEIGHTS)}, got {weights!r}")
        if threads not in (None, 1, 2):
            raise ArrayError(f"threads must be None, 1 or 2, got {threads!r}")
        super().__init__(P, Q, F, turns)
        self.weights = weights
        self.solver = solver
        n, F = len(self.P), self.F
        ideal = self.ideal
        self.labels, self.n_components = vertex_components(n, F, ideal.face_labels)
        self._used = self.labels >= 0
        used_idx = np.flatnonzero(self._used)
        # One reference vertex per component is held at the origin; the
        # true translation is added afterwards from the anchor.
        refs = used_idx[np.unique(self.labels[used_idx], return_index=True)[1]]
        free = self._used.copy()
        free[refs] = False
        self._held = np.flatnonzero(~free)  # reference and unused vertices: solution 0

        area = np.abs(ideal.areas)
        w = None if weights == "uniform" else area
        Gx, Gy = hat_gradients(ideal.start_inverse)
        self._factor = factor(normal_matrix(n, F, Gx, Gy, w, self._held), solver, lower=True)
        self._Kg, self._Kd = rhs_matrices(n, F, Gx, Gy, ideal.S, w)
        del Gx, Gy
        if threads is None:
            threads = 2 if len(F) >= PARALLEL_MIN_TRIANGLES and _free_cpus() >= 2 else 1
        self.threads = threads
        self._helper, self._helper_pid = None, None
        # Area weight of each vertex within its component, for the centroid.
        vertex_area = np.bincount(F.ravel(), np.repeat(area, 3) / 3, minlength=n)
        comp_area = np.bincount(self.labels[used_idx], vertex_area[used_idx], minlength=self.n_components)
        self._centroid_w = np.zeros(n)
        self._centroid_w[used_idx] = vertex_area[used_idx] / comp_area[self.labels[used_idx]]
        self._centroid_w.setflags(write=False)
        self._one_piece = self.n_components == 1 and bool(self._used.all())
        self._anchoring = self._snapshot(anchor)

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

    def _snapshot(self, anchor):
        anchor, pinned = resolve_anchor(anchor, self.labels)
        W = self._centroid_w.copy()
        if pinned:
            pinned_component = np.zeros(self.n_components, bool)
            pinned_component[self.labels[list(pinned)]] = True
            W[self._used & pinned_component[self.labels]] = 0.0  # labels of -1 are masked by _used
            W[list(pinned)] = 1.0
        return AnchorSnapshot(
            anchor=anchor, pinned=pinned, weights=W,
            pin=pinned[0] if self._one_piece and pinned else None,
            start=self._component_sum(W[:, None] * self.P), end=self._component_sum(W[:, None] * self.Q))

    def _anchoring_for(self, anchor):
        return self._anchoring if anchor is None else self._snapshot(anchor)

    def at(self, t: float, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Vertex positions at time t.

        Parameters
        ----------
        t : float
            0 gives P, 1 gives Q; outside [0, 1] extrapolates.
        anchor : int, "centroid", sequence of int, or None
            The anchor of this frame alone (O(n) more work); the
            interpolator's own anchor is left as it is. None: the
            interpolator's anchor.

        Returns
        -------
        (n, 2) float64 array
            A new array, the caller's to keep or change.

        Raises
        ------
        ArrayError
            A t that is not a finite number; an anchor that
            :func:`core.anchor.resolve_anchor` refuses (``AnchorError``).
        """
        t = _as_time(t)
        return self._solve(t, self._anchoring_for(anchor))

    def anchor_points(self, t: float, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Where each component's anchor point is at time t (on its straight line).

        Parameters
        ----------
        t : float
        anchor : int, "centroid", sequence of int, or None
            As in :meth:`at`; None: the interpolator's anchor.

        Returns
        -------
        (c, 2) float64 array
            Row j is component j's anchor point: its pinned vertex, or
            its area-weighted centroid, in the frame ``at(t, anchor)``.
            ``anchor_points(0)`` and ``anchor_points(1)`` are the ends of
            the anchor's path.
        """
        t = _as_time(t)
        return self._anchoring_for(anchor).points(t)

    def _component_sum(self, values):
        out = np.zeros((self.n_components, 2))
        out[:, 0] = np.bincount(self.labels[self._used], values[self._used, 0], minlength=self.n_components)
        out[:, 1] = np.bincount(self.labels[self._used], values[self._used, 1], minlength=self.n_components)
        return out

    def _rhs(self, t):
        """(n,) complex128: the frame's right-hand side, x + iy per vertex."""
        theta = self.ideal.theta
        if self.threads == 1:
            z = unit_complex(theta, t)
            b, d = self._Kg @ z, self._Kd @ z
        else:  # each half of the angles, then each of the two products, in its own thread
            helper = self._helper_thread()
            z, h = np.empty(len(theta), np.complex128), len(theta) // 2
            job = helper.submit(unit_complex, theta[h:], t, z[h:])
            unit_complex(theta[:h], t, z[:h])
            job.result()
            job = helper.submit(self._Kd.__matmul__, z)
            b = self._Kg @ z
            d = job.result()
        d *= t
        b += d
        return b

    def _helper_thread(self):
        """The helper's executor, made once in this process (a forked child has no thread of its parent's)."""
        pid = os.getpid()
        if self._helper_pid != pid:
            with self._lazy_lock:
                if self._helper_pid != pid:
                    self._helper = ThreadPoolExecutor(1, thread_name_prefix="arap-rhs")
                    self._helper_pid = pid  # after _helper: whoever sees this pid sees that executor
        return self._helper

    def _solve(self, t, anchoring=None):
        # One complex right-hand side (x + iy of every vertex), one two-column solve.
        a = self._anchoring if anchoring is None else anchoring  # read once: one anchor per frame
        n = len(self.P)
        b = self._rhs(t)
        b[self._held] = 0.0
        X = self._factor.solve(b.view(np.float64).reshape(n, 2))
        target = a.points(t)
        if self._one_piece:
            X += target[0] - (X[a.pin] if a.pin is not None else a.weights @ X)
            return X
        offset = target - self._component_sum(a.weights[:, None] * X)
        X[self._used] += offset[self.labels[self._used]]
        unused = ~self._used
        X[unused] = self.P[unused] + t * (self.Q[unused] - self.P[unused])
        return X


def interpolate_frame(P: ArrayLike, Q: ArrayLike, F: ArrayLike, t: float,
                      method: Literal["arap", "linear"] = "arap", **options) -> np.ndarray:
    """One-call interpolation at one time.

    Parameters
    ----------
    P, Q : (n, 2) array_like
    F : (m, 3) array_like
    t : float
    method : {"arap", "linear"}
    **options
        Passed to :class:`ARAPInterpolator`.

    Returns
    -------
    (n, 2) float64 array
    """
    if method == "linear":
        return LinearInterpolator(P, Q, F).at(t)
    if method == "arap":
        return ARAPInterpolator(P, Q, F, **options).at(t)
    raise ArrayError(f"method must be one of {', '.join(METHODS)}, got {method!r}")

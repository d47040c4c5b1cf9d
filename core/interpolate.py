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

import numbers
import os
import threading
import warnings
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .anchor import Anchor, AnchorSnapshot, resolve_anchor
from .distortion import Distortion, DistortionSummary, frame_distortion, summarize
from .errors import ArrayError, ConditionWarning, MirrorWarning
from .geometry import singular_values_2x2, unit_complex, vertex_components
from .ideal import IdealMaps
from .mesh import MAX_COORDINATE, as_faces, as_integer, as_vertices, check_start_triangles, is_integer, mesh_scale
from .pose import detect_mirror
from .solvers import factor
from .system import hat_gradients, normal_matrix, rhs_matrices

__all__ = ["LinearInterpolator", "ARAPInterpolator", "interpolate_frame", "METHODS", "METHOD_LABELS", "WEIGHTS",
           "MAX_TURNS", "MAX_SAMPLES", "CONDITION_WARN"]

#: The interpolation methods, in display order.
METHODS = ("linear", "arap")
#: How each method is named in titles, legends and status lines.
METHOD_LABELS = {"linear": "linear", "arap": "ARAP"}
WEIGHTS = ("uniform", "area")
#: Triangles from which ``ARAPInterpolator(threads=None)`` shares each frame's
#: right-hand side with a helper thread (``benchmarks/bench_threads.py``).
PARALLEL_MIN_TRIANGLES = 50_000
#: Largest number of extra whole turns (``turns``) either way.
MAX_TURNS = 1_000_000
#: Largest number of samples of ``distortion_summary``.
MAX_SAMPLES = 1_000_000
#: Condition estimate above which ``ARAPInterpolator`` issues a
#: :class:`~core.errors.ConditionWarning`: frames may then be off by about
#: 2e-16 times the estimate at most, relative to the mesh size (2e-5 here).
CONDITION_WARN = 1e11
#: Worst triangles a ConditionWarning names.
CONDITION_NAMES = 3


def _free_cpus():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _as_time(t):
    """t as a float: a real number (Python or numpy, or a 0-d real array), finite."""
    real = isinstance(t, numbers.Real) and not isinstance(t, (bool, np.bool_))
    if not (real or (isinstance(t, np.ndarray) and t.ndim == 0 and t.dtype.kind in "iuf")):
        raise ArrayError(f"t must be a real number, got {t!r}")
    try:
        value = float(t)
    except OverflowError:  # an int beyond float64
        raise ArrayError(f"t must be finite, got an integer of {len(str(abs(int(t))))} digits") from None
    if not np.isfinite(value):
        raise ArrayError(f"t must be finite, got {value}")
    return value


class _Interpolator:
    """Shared part: validated poses, distortion measures and summaries."""

    method = ""

    def __init__(self, P, Q, F=None, turns=0):
        self.turns = as_integer(turns, "turns", -MAX_TURNS, MAX_TURNS)
        self.P = as_vertices(P, "P")  # copies: the caller's arrays may change later
        self.Q = as_vertices(Q, "Q", n=len(self.P))
        self.F = None if F is None else as_faces(F, len(self.P))
        self._areas = None if self.F is None else check_start_triangles(self.P, self.F)
        self._ideal = None
        self._lazy_lock = threading.Lock()  # for what is built on first use
        self.max_time = self._max_time(float(np.abs(self.Q - self.P).max(initial=0.0)))

    @staticmethod
    def _max_time(rate):
        """Largest |t| whose frames stay within about MAX_COORDINATE, for frames
        that move at most ``rate`` per unit of t (1e158 below float64's limit)."""
        return MAX_COORDINATE / rate if rate > 0 else np.inf

    def _time(self, t):
        """t checked for this interpolator: finite, with finite frames."""
        value = _as_time(t)
        if abs(value) > self.max_time:
            raise ArrayError(f"t = {value:g} is too far outside [0, 1] for this mesh: its frames would pass the "
                             f"coordinate limit {MAX_COORDINATE:g}; use |t| <= {self.max_time:.6g}")
        return value

    def _frame(self, t, *args):
        # The ends are the exact minimizers (zero energy, anchor at its input
        # position): the input poses themselves, bit for bit.
        if t == 0.0:
            return self.P.copy()
        if t == 1.0:
            return self.Q.copy()
        return self._solve(t, *args)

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
            A new array, the caller's to keep or change; at t = 0 and 1 a
            copy of P and of Q.

        Raises
        ------
        ArrayError
            A t that is not a finite real number, or beyond ``max_time``.
        """
        return self._frame(self._time(t))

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
        t = self._time(t)
        X = as_vertices(X, "X", n=len(self.P))
        ideal = self.ideal
        return frame_distortion(ideal.maps_to(X), ideal.at(t))

    def distortion_summary(self, samples: int = 101) -> DistortionSummary:
        """Maximum and mean of each distortion measure over t in [0, 1].

        Parameters
        ----------
        samples : int
            Number of equally spaced times, 2 to ``MAX_SAMPLES`` (Python
            or numpy integer).

        Returns
        -------
        DistortionSummary

        Raises
        ------
        ArrayError
            ``samples`` not an integer in that range; no faces.
        """
        samples = as_integer(samples, "samples", 2, MAX_SAMPLES)
        ts = np.linspace(0.0, 1.0, samples)
        self.ideal  # noqa: B018  (fail early without faces)
        return summarize((t, self.distortion(self._frame(t), t)) for t in ts)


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

    Attributes
    ----------
    max_time : float
        Largest usable |t|: frames beyond it would pass ``MAX_COORDINATE``
        (inf when P == Q).
    """

    method = "linear"

    def __init__(self, P: ArrayLike, Q: ArrayLike, F: ArrayLike | None = None, turns: int = 0):
        super().__init__(P, Q, F, turns)
        self._delta = self.Q - self.P

    def _solve(self, t):
        return self.P + t * self._delta


def check_arap_options(who, F, weights, threads):
    """Refuse what an ARAP interpolator cannot take: no faces, unknown weights or threads."""
    if F is None:
        raise ArrayError(f"{who} needs the faces F, got None")
    if weights not in WEIGHTS:
        raise ArrayError(f"weights must be one of {', '.join(WEIGHTS)}, got {weights!r}")
    if not (threads is None or (is_integer(threads) and threads in (1, 2))):
        raise ArrayError(f"threads must be None, 1 or 2, got {threads!r}")


class _ARAPSystem:
    """What an ARAP interpolator builds from the rest mesh alone, shared by
    :class:`ARAPInterpolator` and :class:`core.keyframes.KeyframeInterpolator`.

    The connected components, the held vertices, the normal matrix
    (factored once), its condition estimate, the anchor's weights and the
    translation that puts a solved frame's anchor points where they belong.
    A subclass has ``P`` and ``F``, calls :meth:`_build_system` once and
    implements ``_snapshot(anchor)``.
    """

    def _build_system(self, rest, face_labels, weights, solver, threads):
        """Components, held vertices, the factored system and the centroid weights.

        Parameters
        ----------
        rest : RestTriangles
            The start triangles of the rest pose ``self.P`` (e.g. its
            ``IdealMaps``).
        face_labels : (m,) int64 array or None
            Component of each triangle if known (``IdealMaps.face_labels``).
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
        self.labels, self.n_components = vertex_components(n, F, face_labels)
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
        self.condition = self._estimate_condition(N, rest.scale)
        del N
        self._warn_if_ill_conditioned(rest.start_inverse)
        if threads is None:
            threads = 2 if len(F) >= PARALLEL_MIN_TRIANGLES and _free_cpus() >= 2 else 1
        self.threads = int(threads)
        self._helper, self._helper_pid = None, None
        # Area weight of each vertex within its component, for the centroid.
        vertex_area = np.bincount(F.ravel(), np.repeat(area, 3) / 3, minlength=n)
        comp_area = np.bincount(self.labels[used_idx], vertex_area[used_idx], minlength=self.n_components)
        self._centroid_w = np.zeros(n)
        self._centroid_w[used_idx] = vertex_area[used_idx] / comp_area[self.labels[used_idx]]
        self._centroid_w.setflags(write=False)
        self._one_piece = self.n_components == 1 and bool(self._used.all())
        return Gx, Gy, w

    def _estimate_condition(self, N, scale):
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

    def _warn_if_ill_conditioned(self, start_inverse):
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

    def _anchor_weights(self, anchor):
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

    def _anchoring_for(self, anchor):
        return self._anchoring if anchor is None else self._snapshot(anchor)

    def _component_sum(self, values):
        out = np.zeros((self.n_components, 2))
        out[:, 0] = np.bincount(self.labels[self._used], values[self._used, 0], minlength=self.n_components)
        out[:, 1] = np.bincount(self.labels[self._used], values[self._used, 1], minlength=self.n_components)
        return out

    def _solve_system(self, b):
        """(n, 2) float64: the solution of one complex right-hand side, held vertices at 0 (b is changed)."""
        b[self._held] = 0.0
        return self._factor.solve(b.view(np.float64).reshape(len(self.P), 2))

    def _translate(self, X, a, target):
        """Move each component of a solved frame X so that its anchor point (by
        the weights of snapshot ``a``) is at ``target[c]``; unused vertices are
        left to the caller. X is changed and returned."""
        if self._one_piece:
            X += target[0] - (X[a.pin] if a.pin is not None else a.weights @ X)
            return X
        offset = target - self._component_sum(a.weights[:, None] * X)
        X[self._used] += offset[self.labels[self._used]]
        return X

    def _helper_thread(self):
        """The helper's executor, made once in this process (a forked child has no thread of its parent's)."""
        pid = os.getpid()
        if self._helper_pid != pid:
            with self._lazy_lock:
                if self._helper_pid != pid:
                    self._helper = ThreadPoolExecutor(1, thread_name_prefix="arap-rhs")
                    self._helper_pid = pid  # after _helper: whoever sees this pid sees that executor
        return self._helper


class ARAPInterpolator(_ARAPSystem, _Interpolator):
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
        Extra whole turns of the rotation (default: angles in (-pi, pi]);
        a Python or numpy integer within +-``MAX_TURNS``.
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
    condition : float
        Estimated condition number of the system (at least 1): frames
        between the ends may be off by about 1e-16 times it, relative to
        the mesh size. Above ``CONDITION_WARN`` the constructor issues a
        :class:`~core.errors.ConditionWarning` naming the thinnest triangles.
    max_time : float
        Largest usable |t|: frames beyond it would pass ``MAX_COORDINATE``.

    Warns
    -----
    ConditionWarning
        The system is ill-conditioned (sliver triangles).
    MirrorWarning
        The end pose is a mirror image of the start (more than half of the
        start area maps with a negative determinant): ARAP is undefined for
        a reflection; read the pose with ``mirror='auto'``.

    Notes
    -----
    The system is built in the unit box: the start pose's edge vectors are
    multiplied by ``core.mesh.unit_scale(P)``, a power of two, and the
    right-hand side by its inverse, so frames do not depend on units and no
    work is added per frame. Frames at t = 0 and t = 1 are copies of P and
    Q (the exact minimizers).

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
        check_arap_options("ARAPInterpolator", F, weights, threads)
        super().__init__(P, Q, F, turns)
        self._warn_if_mirrored()
        ideal = self.ideal
        Gx, Gy, w = self._build_system(ideal, ideal.face_labels, weights, solver, threads)
        # Built in the unit box; the right-hand side carries the length unit back.
        self._Kg, self._Kd = rhs_matrices(len(self.P), self.F, Gx, Gy, ideal.S, w, length=1.0 / ideal.scale)
        del Gx, Gy
        rate = (1.0 + float(np.sqrt(np.einsum("mij,mij->m", ideal.A, ideal.A).max()))) * mesh_scale(self.P)
        self.max_time = self._max_time(max(rate, float(np.abs(self.Q - self.P).max())))
        self._anchoring = self._snapshot(anchor)

    def _warn_if_mirrored(self):
        s = self.ideal.scale
        flip, fraction = detect_mirror(self.P * s, self.Q * s, self.F)
        if flip:
            warnings.warn(MirrorWarning(
                f"the end pose is a mirror image of the start ({100 * fraction:.0f}% of the start area maps "
                f"with a negative determinant): the rotation of a reflection is undefined, so ARAP frames "
                f"depend on where the poses are placed; read the pose with {{mirror:auto}} "
                f"(read_pose / load_pose) to reflect it back"), stacklevel=3)

    def _snapshot(self, anchor):
        anchor, pinned, W, pin = self._anchor_weights(anchor)
        return AnchorSnapshot(
            anchor=anchor, pinned=pinned, weights=W, pin=pin,
            start=self._component_sum(W[:, None] * self.P), end=self._component_sum(W[:, None] * self.Q))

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
            A new array, the caller's to keep or change; at t = 0 and 1 a
            copy of P and of Q, whatever the anchor.

        Raises
        ------
        ArrayError
            A t that is not a finite real number or is beyond ``max_time``; an anchor that
            :func:`core.anchor.resolve_anchor` refuses (``AnchorError``).
        """
        t = self._time(t)
        return self._frame(t, self._anchoring_for(anchor))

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
        t = self._time(t)
        return self._anchoring_for(anchor).points(t)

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

    def _solve(self, t, anchoring=None):
        # One complex right-hand side (x + iy of every vertex), one two-column solve.
        a = self._anchoring if anchoring is None else anchoring  # read once: one anchor per frame
        X = self._translate(self._solve_system(self._rhs(t)), a, a.points(t))
        if not self._one_piece:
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

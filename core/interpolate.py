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

import threading
import warnings
from collections.abc import Callable, Sequence
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike

from .anchor import Anchor, AnchorSnapshot
from .arap_system import (CONDITION_WARN, FRAME_BLOCK, PARALLEL_MIN_TRIANGLES, WEIGHTS, ARAPSystem, as_times,
                          check_arap_options)
from .arraytypes import ComplexArray, FloatArray, IntArray
from .distortion import Distortion, DistortionSummary, frame_distortion, summarize
from .errors import ArrayError, MirrorWarning
from .geometry import unit_complex
from .ideal import IdealMaps
from .mesh import MAX_COORDINATE, Mesh, as_integer, as_mesh, as_vertices
from .options import check_choice
from .pose import detect_mirror
from .system import rhs_matrices
from .times import MAX_SAMPLES, MAX_TURNS, as_time

__all__ = ["LinearInterpolator", "ARAPInterpolator", "interpolate_frame", "METHODS", "METHOD_LABELS", "WEIGHTS",
           "MAX_TURNS", "MAX_SAMPLES", "CONDITION_WARN", "PARALLEL_MIN_TRIANGLES", "FRAME_BLOCK"]

#: The interpolation methods, in display order.
METHODS = ("linear", "arap")
#: How each method is named in titles, legends and status lines.
METHOD_LABELS = {"linear": "linear", "arap": "ARAP"}


class _Interpolator:
    """Shared part: validated poses, distortion measures and summaries."""

    method = ""
    #: A frame at a time other than 0 and 1 (each subclass's own, some take the anchoring too).
    _solve: Callable[..., FloatArray]

    def __init__(self, P: ArrayLike | Mesh, Q: ArrayLike, F: ArrayLike | None = None, turns: int = 0) -> None:
        self.turns = as_integer(turns, "turns", -MAX_TURNS, MAX_TURNS)
        self.mesh: Mesh | None
        self.P: FloatArray
        self.F: IntArray | None
        self._areas: FloatArray | None
        if isinstance(P, Mesh) or F is not None:
            self.mesh = as_mesh(P, F, type(self).__name__)  # arrays are checked (and copied) once, a Mesh not again
            self.P, self.F, self._areas = self.mesh.vertices, self.mesh.faces, self.mesh.areas
        else:
            self.mesh, self.F, self._areas = None, None, None
            self.P = as_vertices(P, "P")  # copies: the caller's arrays may change later
        self.Q = as_vertices(Q, "Q", n=len(self.P))
        self._ideal: IdealMaps | None = None
        self._lazy_lock = threading.Lock()  # for what is built on first use
        self.max_time = self._max_time(float(np.abs(self.Q - self.P).max(initial=0.0)))

    @staticmethod
    def _max_time(rate: float) -> float:
        """Largest |t| whose frames stay within about MAX_COORDINATE, for frames
        that move at most ``rate`` per unit of t (1e158 below float64's limit)."""
        return MAX_COORDINATE / rate if rate > 0 else np.inf

    def _time(self, t: float) -> float:
        """t checked for this interpolator: finite, with finite frames."""
        value = as_time(t)
        if abs(value) > self.max_time:
            raise ArrayError(f"t = {value:g} is too far outside [0, 1] for this mesh: its frames would pass the "
                             f"coordinate limit {MAX_COORDINATE:g}; use |t| <= {self.max_time:.6g}")
        return value

    def _frame(self, t: float, *args: AnchorSnapshot | None) -> FloatArray:
        # The ends are the exact minimizers (zero energy, anchor at its input
        # position): the input poses themselves, bit for bit.
        if t == 0.0:
            return cast(FloatArray, self.P.copy())
        if t == 1.0:
            return cast(FloatArray, self.Q.copy())
        return self._solve(t, *args)

    @property
    def ideal(self) -> IdealMaps:
        """IdealMaps : the ideal per-triangle maps (built once, on first use)."""
        ideal = self._ideal
        if ideal is None:
            if self.F is None or self.mesh is None:  # both or neither
                raise ArrayError("this interpolator has no faces F; pass F to measure distortion")
            with self._lazy_lock:
                if self._ideal is None:
                    self._ideal = IdealMaps(self.P, self.Q, self.F, self.turns, self._areas,
                                            scale=self.mesh.unit_scale, forest=self.mesh.angle_forest)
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

    def frames(self, times: ArrayLike) -> np.ndarray:
        """Vertex positions at several times at once: ``frames(times)[j]`` equals ``at(times[j])``.

        Parameters
        ----------
        times : (k,) array_like of float

        Returns
        -------
        (k, n, 2) float64 array
            A new array; at t = 0 and 1 copies of P and of Q.

        Raises
        ------
        ArrayError
            ``times`` not a 1-D sequence, or a time that :meth:`at` refuses.
        """
        ts = [self._time(cast(float, t)) for t in as_times(times)]
        return self._frames(ts)

    def _frames(self, ts: list[float], *args: AnchorSnapshot | None) -> np.ndarray:
        out = np.empty((len(ts), len(self.P), 2))
        for j, t in enumerate(ts):
            out[j] = self._frame(t, *args)
        return out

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
    P : (n, 2) array_like or Mesh
        Start pose, or the start mesh (then F is None; a Mesh is not
        checked again).
    Q : (n, 2) array_like
        End pose.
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

    def __init__(self, P: ArrayLike | Mesh, Q: ArrayLike, F: ArrayLike | None = None, turns: int = 0):
        super().__init__(P, Q, F, turns)
        self._delta = self.Q - self.P

    def _solve(self, t: float) -> FloatArray:
        return self.P + t * self._delta

    def _frames(self, ts: list[float], *args: AnchorSnapshot | None) -> np.ndarray:
        # The same sum as _solve's, for all frames in one broadcast (bit for bit the same numbers).
        t = np.array(ts, dtype=np.float64)[:, None, None]
        out = self.P + t * self._delta
        for j, value in enumerate(ts):
            if value == 0.0 or value == 1.0:
                out[j] = self.P if value == 0.0 else self.Q
        return cast(np.ndarray, out)


class ARAPInterpolator(ARAPSystem[AnchorSnapshot], _Interpolator):
    """As-rigid-as-possible interpolation (Alexa et al. 2000; report sec. 4).

    Each frame minimizes ``sum_f w_f |B_f(t) - A_f(t)|_F^2`` over the vertex
    positions, where B_f is the frame's map of triangle f. The normal matrix
    is factored once here; a frame costs one sparse right-hand side and one
    two-column back-substitution. The energy is translation invariant, so
    each connected component's translation comes from its anchor, and
    changing the anchor costs O(n).

    Parameters
    ----------
    P : (n, 2) array_like or Mesh
        Start pose, or the start mesh (:class:`core.mesh.Mesh`, trusted:
        not checked again; then F is None).
    Q : (n, 2) array_like
        End pose.
    F : (m, 3) array_like
        Triangles (0-based); no start triangle may have zero area. None
        with a Mesh.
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
    solver : {"auto", "cholespy", "splu", "splu-symmetric"}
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
    mesh: Mesh  # F is required: the mesh is always there
    F: IntArray

    def __init__(self, P: ArrayLike | Mesh, Q: ArrayLike, F: ArrayLike | None = None,
                 anchor: Anchor | Sequence[int] | None = None,
                 weights: Literal["uniform", "area"] = "uniform", turns: int = 0,
                 solver: Literal["auto", "cholespy", "splu", "splu-symmetric"] = "auto",
                 threads: Literal[1, 2] | None = None):
        check_arap_options(weights, threads)
        if F is None and not isinstance(P, Mesh):
            raise ArrayError("ARAPInterpolator needs the faces F, got None")
        super().__init__(P, Q, F, turns)
        self._warn_if_mirrored()
        ideal = self.ideal
        Gx, Gy, w = self._build_system(ideal, self.mesh.components(ideal.face_labels), weights, solver, threads)
        # Built in the unit box; the right-hand side carries the length unit back.
        self._Kg, self._Kd = rhs_matrices(len(self.P), self.F, Gx, Gy, ideal.S, w, length=1.0 / ideal.scale)
        del Gx, Gy
        rate = (1.0 + float(np.sqrt(np.einsum("mij,mij->m", ideal.A, ideal.A).max()))) * self.mesh.scale
        self.max_time = self._max_time(max(rate, float(np.abs(self.Q - self.P).max())))
        self._anchoring = self._snapshot(anchor)

    def _warn_if_mirrored(self) -> None:
        s = self.ideal.scale
        flip, fraction = detect_mirror(self.P * s, self.Q * s, self.F, rest_areas=self._areas)
        if flip:
            warnings.warn(MirrorWarning(
                f"the end pose is a mirror image of the start ({100 * fraction:.0f}% of the start area maps "
                f"with a negative determinant): the rotation of a reflection is undefined, so ARAP frames "
                f"depend on where the poses are placed; read the pose with {{mirror:auto}} "
                f"(read_pose / load_pose) to reflect it back"), stacklevel=3)

    def _snapshot(self, anchor: Anchor | Sequence[int] | None) -> AnchorSnapshot:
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

    def frames(self, times: ArrayLike, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Vertex positions at several times, ``FRAME_BLOCK`` frames a solve where the solver gains from it.

        ``frames(times)[j]`` equals ``at(times[j])``: bit for bit with
        SuperLU (one frame a solve), within rounding with cholespy (about
        1e-16 of the mesh size: the same right-hand sides, solved in one
        multi-column solve); at t = 0 and 1 it is P and Q exactly. ``times``
        is a (k,) array_like of float, ``anchor`` as in :meth:`at`; returns a
        (k, n, 2) float64 array; raises what :meth:`at` raises, and
        ArrayError for ``times`` that are not a 1-D sequence.
        """
        ts = [self._time(cast(float, t)) for t in as_times(times)]
        return self._frames(ts, self._anchoring_for(anchor))

    def _frames(self, ts: list[float], *args: AnchorSnapshot | None) -> np.ndarray:
        a = cast(AnchorSnapshot, args[0])  # read once: one anchor for every frame
        out = np.empty((len(ts), len(self.P), 2))
        for j, t in enumerate(ts):
            if t == 0.0 or t == 1.0:
                out[j] = self._frame(t)
        inner = [(j, t) for j, t in enumerate(ts) if t != 0.0 and t != 1.0]
        self._solve_blocks(out, inner, self._rhs, lambda X, t: self._finish(X, t, a))
        return out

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

    def _rhs(self, t: float) -> ComplexArray:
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
        return cast(ComplexArray, b)

    def _solve(self, t: float, anchoring: AnchorSnapshot | None = None) -> FloatArray:
        # One complex right-hand side (x + iy of every vertex), one two-column solve.
        a = self._anchoring if anchoring is None else anchoring  # read once: one anchor per frame
        return self._finish(self._solve_system(self._rhs(t)), t, a)

    def _finish(self, X: FloatArray, t: float, a: AnchorSnapshot) -> FloatArray:
        """A solved frame X at t moved to its anchor's points, unused vertices on their lines (X is changed)."""
        X = self._translate(X, a, a.points(t))
        if not self._one_piece:
            unused = ~self._used
            X[unused] = self.P[unused] + t * (self.Q[unused] - self.P[unused])
        return X


def interpolate_frame(P: ArrayLike, Q: ArrayLike, F: ArrayLike, t: float,
                      method: Literal["arap", "linear"] = "arap", **options: Any) -> np.ndarray:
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
    if check_choice("method", method, METHODS) == "linear":
        return LinearInterpolator(P, Q, F).at(t)
    return ARAPInterpolator(P, Q, F, **options).at(t)

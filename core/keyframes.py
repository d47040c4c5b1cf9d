"""Keyframe sequences: one rest mesh, any number of key poses at increasing times.

A sequence has one mesh, the rest pose P, which fixes the triangles and the
ARAP least-squares system: one factorization serves every key and every
frame, and a frame costs one right-hand side and one solve, as in the
two-pose :class:`~core.interpolate.ARAPInterpolator`.

Each key k has per-triangle maps ``A_k = R(theta_k) S_k`` from P (the same
closed-form polar decomposition, angles consistent across neighbours). Its
angles also continue from the previous key's: per component, the change of
the area-weighted mean angle from key k-1 to key k lies in (-pi, pi], plus
the whole ``turns`` given for that segment. So a bar bent through 0, 200
and 400 degrees keeps bending instead of winding back.

Between keys, at local time ``u = (time - t_k) / (t_{k+1} - t_k)`` and
parameter ``s = ease_k(u)`` (the easing of the key that starts the
segment, :mod:`core.easing`):

- ``interpolation="piecewise"`` (:class:`PiecewiseSequence`):
  ``theta = (1 - s) theta_k + s theta_{k+1}``, and the same for S; for two
  keys [P, Q] with linear easing, the frames of ``ARAPInterpolator(P, Q, F)``;
- ``interpolation="smooth"`` (:class:`SmoothSequence`): the C1 cubic Hermite
  spline through the keys,
  with the three-point finite-difference tangent (exact for parabolas, for
  non-uniform times) at interior keys and the one-sided one at the ends,
  evaluated at s.

``stretch="log"`` blends ``log S`` instead of S (Kaji et al. 2012), which
needs every key's triangles un-inverted. The anchor's points (a vertex or
a centroid per component) follow the same curves through their key
positions, and ``method="linear"`` blends the vertices with the same keys,
times and easing. At a key's time a frame is that key's pose, bit for bit.
Before the first key and after the last, frames continue the end
segments' straight lines (easing is not applied there).

``KeyframeInterpolator(P, F, keys, interpolation=...)`` is the one factory:
it makes the class of that interpolation, a subclass of
:class:`KeyframeInterpolator` (so ``isinstance`` holds); the two differ only
in the weights of the keys a frame blends (``_eased_basis``). Both follow
the protocol :class:`core.protocol.Interpolator` (``at``, ``distortion``,
``max_time`` ...), as the two-pose interpolators do. ``with_keys`` may
change the interpolation, and so the class, keeping the factorization.

Every frame is a weighted sum of at most four keys' per-triangle values,
``sum_j w_j(time) v_j``, one small matrix product; the values of all keys are
kept in one ``(K, 4 m)`` float64 array (angle, isotropic and deviatoric
stretch, :mod:`core.key_values`), O(m) memory per key.
"""

from __future__ import annotations

import bisect
import threading
import warnings
from collections.abc import Sequence
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike

from .anchor import Anchor
from .arap_system import ARAPSystem, check_arap_options
from .arraytypes import ComplexArray, FloatArray
from .errors import ArrayError, MirrorWarning, OptionError
from .geometry import unit_complex
from .ideal import RestTriangles
from .interpolate import METHODS
from .key_values import blend, exp_stretch, key_values, tangent_matrix
from .mesh import MAX_COORDINATE, Mesh, as_integer, as_mesh
from .options import check_choice
from .pose import detect_mirror
from .sequence_anchor import SequenceAnchor, SequenceAnchoring
from .sequence_frames import SequenceFrames
from .sequence_keys import Key, KeyLike, check_keys
from .sequence_measures import SequenceMeasures
from .system import gradient_matrix
from .times import MAX_TURNS, as_time, check_key_times, frame_count

__all__ = ["KeyframeInterpolator", "PiecewiseSequence", "SmoothSequence", "Key", "SequenceAnchor", "INTERPOLATIONS",
           "STRETCHES", "check_key_times", "frame_count", "sequence_class"]

#: How keys are joined, in display order.
INTERPOLATIONS = ("piecewise", "smooth")
#: How stretches are blended.
STRETCHES = ("linear", "log")


def sequence_class(interpolation: str) -> type[KeyframeInterpolator]:
    """The class of a sequence with this interpolation.

    Parameters
    ----------
    interpolation : {"piecewise", "smooth"}

    Returns
    -------
    type
        :class:`PiecewiseSequence` or :class:`SmoothSequence`.

    Raises
    ------
    OptionError
        Not one of ``INTERPOLATIONS``.
    """
    check_choice("interpolation", interpolation, INTERPOLATIONS)
    return PiecewiseSequence if interpolation == "piecewise" else SmoothSequence


# The ARAP system's anchor is SequenceAnchoring's here, None for a linear sequence (no anchoring).
class KeyframeInterpolator(SequenceAnchoring, SequenceMeasures, SequenceFrames, ARAPSystem[SequenceAnchor]):  # type: ignore[misc]
    """Interpolation through a sequence of key poses of one mesh.

    Parameters
    ----------
    P : (n, 2) array_like or Mesh
        The rest pose: its triangles define the maps and the system. A
        :class:`core.mesh.Mesh` (then F is None) is trusted, not checked again.
    F : (m, 3) array_like or None
        Triangles (0-based); no rest triangle may have zero area. None with
        a Mesh.
    keys : sequence of (time, pose) or (time, pose, easing)
        At least 2 keys at strictly increasing, finite times (seconds).
        ``pose`` is an (n, 2) array (P itself may be a key, and key 0 need
        not be P); ``easing`` (default ``"linear"``) shapes the segment that
        starts at this key (:func:`core.easing.parse_easing`); the last
        key's easing is kept but unused.
    method : {"arap", "linear"}
    interpolation : {"piecewise", "smooth"}
        Picks the class made: :class:`PiecewiseSequence` or :class:`SmoothSequence`.
    anchor : int, "centroid", sequence of int, or None
        As in :class:`~core.interpolate.ARAPInterpolator`; None is the
        default anchor. Unused by ``method="linear"``.
    weights : {"uniform", "area"}
    stretch : {"linear", "log"}
    turns : int or sequence of int
        Whole turns added to each segment's mean angle change: one integer
        for every segment, or one per segment (K - 1), each within
        +-``MAX_TURNS``.
    solver : {"auto", "cholespy", "splu", "splu-symmetric"}
    threads : {None, 1, 2}
        As in :class:`~core.interpolate.ARAPInterpolator`.

    Attributes
    ----------
    mesh : Mesh
        The rest mesh.
    P : (n, 2) float64 array
    F : (m, 3) int64 array
    keys : tuple of Key
        The keys as checked (poses are read-only copies).
    times : (K,) float64 array
        The key times (read-only).
    start_time, end_time, duration : float
    turns : tuple of int
        Per segment.
    max_time, min_time : float
        The latest and earliest times whose frames stay within
        ``MAX_COORDINATE`` (the end segments' lines continued); inf and
        -inf when no key moves.
    labels, n_components, condition
        As in :class:`~core.interpolate.ARAPInterpolator` (``condition`` is
        1.0 for ``method="linear"``).

    Warns
    -----
    MirrorWarning
        A key pose is a mirror image of the rest pose (ARAP only).
    ConditionWarning
        The system is ill-conditioned (ARAP only).

    Notes
    -----
    :meth:`with_keys` makes a sequence with other keys, easings, turns or
    interpolation that shares this one's factorization (O(K m) work), and
    :meth:`set_anchor` changes the anchor in O(K n), as the app needs when
    keys are edited. A sequence holds no per-call state: threads may share it.

    Examples
    --------
    >>> seq = KeyframeInterpolator(P, F, [(0, P), (1, Q1, "easeInOutSine"), (2.5, Q2)])  # doctest: +SKIP
    >>> X = seq.at(1.7); d = seq.distortion(X, 1.7)                                      # doctest: +SKIP
    """


    #: The interpolation of the class ("piecewise" or "smooth"), set by each subclass.
    interpolation: str = ""

    def __new__(cls, *args: Any, **kwargs: Any) -> KeyframeInterpolator:
        # The factory: KeyframeInterpolator(...) makes the subclass of its interpolation (the fifth
        # argument). A subclass named directly, and copy or pickle (which pass no arguments), make themselves.
        if cls is KeyframeInterpolator:
            cls = sequence_class(kwargs.get("interpolation", args[4] if len(args) > 4 else "piecewise"))
        return super().__new__(cls)

    def __init__(self, P: ArrayLike | Mesh, F: ArrayLike | None = None, keys: Sequence[KeyLike] = (),
                 method: Literal["arap", "linear"] = "arap", interpolation: Literal["piecewise", "smooth"] | None = None,
                 anchor: Anchor | Sequence[int] | None = None, weights: Literal["uniform", "area"] = "uniform",
                 stretch: Literal["linear", "log"] = "linear", turns: int | Sequence[int] = 0,
                 solver: Literal["auto", "cholespy", "splu", "splu-symmetric"] = "auto",
                 threads: Literal[1, 2] | None = None) -> None:
        self.method = check_choice("method", method, METHODS)
        if interpolation is not None and interpolation != self.interpolation:
            check_choice("interpolation", interpolation, INTERPOLATIONS)
            raise OptionError(f"{type(self).__name__} is the {self.interpolation!r} interpolation, got "
                             f"interpolation={interpolation!r}; use KeyframeInterpolator(...) to choose")
        check_arap_options(weights, threads)
        self.mesh = as_mesh(P, F, "KeyframeInterpolator")  # arrays are checked once here, a Mesh not again
        self.P, self.F, self._areas = self.mesh.vertices, self.mesh.faces, self.mesh.areas
        self._rest = RestTriangles(self.P, self.F, self._areas, self.mesh.unit_scale)
        self._lazy_lock = threading.Lock()
        self._linear_values: FloatArray | None = None
        if method == "arap":
            Gx, Gy, w = self._build_system(self._rest, self.mesh.components(), weights, solver, threads)
            # Built in the unit box; the right-hand side carries the length unit back.
            Kg = gradient_matrix(len(self.P), self.F, Gx, Gy, w, length=1.0 / self._rest.scale)
            del Gx, Gy
            # One block of triangles per thread that computes a frame's right-hand side.
            h = len(self.F) // 2 if self.threads == 2 else len(self.F)
            self._chunks = ((0, h), (h, len(self.F)))[:self.threads]
            self._K_parts = tuple((K, K.conj()) for K in ((Kg[:, lo:hi] for lo, hi in self._chunks)
                                                          if self.threads == 2 else (Kg,)))
            del Kg
        else:
            self.weights, self.solver, self.threads, self.condition = weights, solver, 1, 1.0
            self.labels, self.n_components = self.mesh.components()
        self._set_keys(keys, stretch, turns)
        self._anchoring = self._snapshot(anchor) if method == "arap" else None

    # --- keys --------------------------------------------------------------------

    def _set_keys(self, keys: Sequence[KeyLike], stretch: str, turns: int | Sequence[int]) -> None:
        check_choice("stretch", stretch, STRETCHES)
        self.keys = check_keys(keys, len(self.P))
        times = tuple(key.time for key in self.keys)
        self.times = np.array(times)
        self.times.setflags(write=False)
        self._key_times = times
        self.start_time, self.end_time = times[0], times[-1]
        self.duration = times[-1] - times[0]
        self.stretch = stretch
        self.turns = self._segment_turns(turns, len(times) - 1)
        self._prepare_times()
        self._poses = np.stack([key.pose for key in self.keys]).reshape(len(times), -1)
        self._poses.setflags(write=False)
        self._values = None
        if self.method == "arap":
            self._warn_if_mirrored()
            self._values = key_values(self.P, self.F, [key.pose for key in self.keys], self._rest,
                                      self.mesh.angle_forest, self.turns, self.stretch)
        self._rate = self._max_rate()
        self.min_time, self.max_time = self._time_limits()

    @staticmethod
    def _segment_turns(turns: int | Sequence[int], segments: int) -> tuple[int, ...]:
        if isinstance(turns, Sequence) and not isinstance(turns, (str, bytes)):
            if len(turns) != segments:
                raise ArrayError(f"turns must be one integer or one per segment ({segments}), got {len(turns)}")
            return tuple(as_integer(v, f"turns[{j}]", -MAX_TURNS, MAX_TURNS) for j, v in enumerate(turns))
        return (as_integer(turns, "turns", -MAX_TURNS, MAX_TURNS),) * segments

    def with_keys(self, keys: Sequence[KeyLike] | None = None, interpolation: str | None = None,
                  stretch: str | None = None,
                  turns: int | Sequence[int] | None = None) -> KeyframeInterpolator:
        """A sequence with other keys (or interpolation, stretch, turns) and this one's factorization.

        Parameters
        ----------
        keys, interpolation, stretch, turns
            As in the constructor; None keeps this sequence's (``turns``
            None keeps them only if the number of keys is the same, else 0).

        Returns
        -------
        KeyframeInterpolator
            A new sequence (this one is not changed), of the class of its
            interpolation: O(K m) work, no new factorization. Its anchor is
            this one's, checked again.
        """
        new = object.__new__(type(self) if interpolation is None else sequence_class(interpolation))
        new.__dict__.update(self.__dict__)
        new._lazy_lock, new._linear_values = threading.Lock(), None
        keys = self.keys if keys is None else keys
        if turns is None:
            turns = self.turns if len(keys) == len(self.keys) else 0
        new._set_keys(keys, stretch or self.stretch, turns)
        if self.method == "arap":
            new._anchoring = new._snapshot(self.anchor)
        return new

    def _warn_if_mirrored(self) -> None:
        s = self._rest.scale
        for k, key in enumerate(self.keys):
            flip, fraction = detect_mirror(self.P * s, key.pose * s, self.F, rest_areas=self._areas)
            if flip:
                warnings.warn(MirrorWarning(
                    f"key {k}'s pose is a mirror image of the rest pose ({100 * fraction:.0f}% of the rest area "
                    f"maps with a negative determinant): the rotation of a reflection is undefined; read the "
                    f"pose with {{mirror:auto}} (read_pose / load_pose) to reflect it back"), stacklevel=4)

    def _max_rate(self) -> float:
        """Largest movement of a frame per unit of local time, for the extrapolation limit."""
        if len(self.keys) < 2:
            return 0.0
        steps = np.abs(np.diff(self._poses, axis=0)).max(initial=0.0)
        if self._values is None:
            return float(steps)
        m = len(self.F)
        p, rho = self._values[:, m:2 * m], self._values[:, 2 * m:].view(np.complex128)
        size = float(np.sqrt(2 * (np.abs(p) + np.abs(rho)).max(initial=0.0) ** 2))
        return max((1.0 + size) * self.mesh.scale, float(steps))

    # --- times -------------------------------------------------------------------

    def _time_limits(self) -> tuple[float, float]:
        """(min_time, max_time): the times whose frames stay within MAX_COORDINATE."""
        if not self._rate > 0:
            return -np.inf, np.inf
        reach = MAX_COORDINATE / self._rate
        return (self.start_time - reach * (self.times[1] - self.times[0]),
                self.end_time + reach * (self.times[-1] - self.times[-2]))

    def _time(self, time: float) -> float:
        value = as_time(time)
        if self.start_time <= value <= self.end_time:
            return value
        span = self.times[1] - self.times[0] if value < self.start_time else self.times[-1] - self.times[-2]
        outside = max(self.start_time - value, value - self.end_time)
        if self._rate > 0 and outside / span * self._rate > MAX_COORDINATE:
            limit = MAX_COORDINATE / self._rate * span
            raise ArrayError(f"time = {value:g} is too far outside the keys' times [{self.start_time:g}, "
                             f"{self.end_time:g}] for this mesh: its frames would pass the coordinate limit "
                             f"{MAX_COORDINATE:g}; stay within {limit:.6g} of them")
        return value

    def key_index(self, time: float) -> int | None:
        """The index of the key at exactly this time, or None."""
        k = bisect.bisect_left(self._key_times, time)
        return k if k < len(self._key_times) and self._key_times[k] == time else None

    def segment(self, time: float) -> tuple[int, float]:
        """The segment of a time and its local time.

        Parameters
        ----------
        time : float

        Returns
        -------
        k : int
            The segment from key k to key k + 1 (0 before the first key, K - 2 after the last).
        u : float
            ``(time - t_k) / (t_{k+1} - t_k)``: in [0, 1] within the keys' times, outside it beyond them.
        """
        return self._segment(self._time(time))

    def _segment(self, time: float) -> tuple[int, float]:
        times = self._key_times
        k = min(max(bisect.bisect_right(times, time) - 1, 0), len(times) - 2)
        return k, (time - times[k]) / (times[k + 1] - times[k])

    def _basis(self, time: float) -> tuple[int, FloatArray]:
        """(first, w): the frame at a checked ``time`` is ``sum_j w[j] v[first + j]`` over the keys' values v."""
        k, u = self._segment(time)
        if not 0.0 <= u <= 1.0:  # the end segments' straight lines
            return k, np.array([1.0 - u, u])
        easing = self.keys[k].easing
        return self._eased_basis(k, u if easing.name == "linear" else float(easing(u)))

    def _prepare_times(self) -> None:
        """What the subclass derives from the key times (called whenever the keys are set)."""
        raise NotImplementedError

    def _eased_basis(self, k: int, s: float) -> tuple[int, FloatArray]:
        """(first, w) within segment k at eased local time s in [0, 1] (the subclass's blend)."""
        raise NotImplementedError

    # --- frames (at and frames: core.sequence_frames) ---------------------------------

    def _maps_parts(self, first: int, w: FloatArray, values: FloatArray | None = None, lo: int = 0,
                    hi: int | None = None) -> tuple[FloatArray, FloatArray, ComplexArray]:
        """theta, p and rho (complex) of the ideal maps blended by w, for triangles lo:hi (default all)."""
        m = len(self.F)
        hi = m if hi is None else hi
        V = cast(FloatArray, self._values if values is None else values)[first:first + len(w)]  # ARAP: _values
        theta = blend(w, V, lo, hi)
        p = blend(w, V, m + lo, m + hi)
        rho = blend(w, V, 2 * (m + lo), 2 * (m + hi)).view(np.complex128)
        if self.stretch == "log":
            p, rho = exp_stretch(p, rho)
        return theta, p, rho

    def _rhs(self, first: int, w: FloatArray) -> ComplexArray:
        """(n,) complex128: the frame's right-hand side, ``Kg (p z) + conj(Kg) (rho z)``.

        z is each triangle's rotation ``exp(i theta)``; the maps are
        ``R(theta) S`` with ``S = p I + [[Re rho, Im rho], [Im rho, -Re rho]]``.
        With two threads each takes half of the triangles, from the blend to
        the products.
        """
        def part(i: int) -> ComplexArray:
            lo, hi = self._chunks[i]
            theta, p, rho = self._maps_parts(first, w, lo=lo, hi=hi)
            z = unit_complex(theta)
            rho *= z
            z *= p
            Kg, Kc = self._K_parts[i]
            b = Kg @ z
            b += Kc @ rho
            return cast(ComplexArray, b)

        if self.threads == 1:
            return part(0)
        job = self._helper_thread().submit(part, 1)
        b = part(0)
        b += job.result()
        return b


class PiecewiseSequence(KeyframeInterpolator):
    """A sequence whose segments each blend their two keys: ``(1 - s) v_k + s v_{k+1}``.

    Made by ``KeyframeInterpolator(..., interpolation="piecewise")`` (the
    default); the parameters are :class:`KeyframeInterpolator`'s.
    """

    interpolation = "piecewise"

    def _prepare_times(self) -> None:
        pass  # two keys per segment: nothing to derive

    def _eased_basis(self, k: int, s: float) -> tuple[int, FloatArray]:
        return k, np.array([1.0 - s, s])


class SmoothSequence(KeyframeInterpolator):
    """A sequence on the C1 cubic Hermite spline through its keys (see the module docstring).

    Made by ``KeyframeInterpolator(..., interpolation="smooth")``; the
    parameters are :class:`KeyframeInterpolator`'s.
    """

    interpolation = "smooth"

    def _prepare_times(self) -> None:
        self._tangents = tangent_matrix(self.times)

    def _eased_basis(self, k: int, s: float) -> tuple[int, FloatArray]:
        h = self.times[k + 1] - self.times[k]
        s2, s3 = s * s, s * s * s
        w = h * ((s3 - 2 * s2 + s) * self._tangents[k] + (s3 - s2) * self._tangents[k + 1])
        w[k] += 2 * s3 - 3 * s2 + 1
        w[k + 1] += 3 * s2 - 2 * s3
        first, last = max(k - 1, 0), min(k + 3, len(w))
        return first, w[first:last]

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

- ``interpolation="piecewise"``: ``theta = (1 - s) theta_k + s theta_{k+1}``,
  and the same for S; for two keys [P, Q] with linear easing, the frames of
  ``ARAPInterpolator(P, Q, F)``;
- ``interpolation="smooth"``: the C1 cubic Hermite spline through the keys,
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

Every frame is a weighted sum of at most four keys' per-triangle values,
``sum_j w_j(time) v_j``, one small matrix product; the values of all keys are
kept in one ``(K, 4 m)`` float64 array (angle, isotropic and deviatoric
stretch), O(m) memory per key.
"""

from __future__ import annotations

import bisect
import copy
import threading
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .anchor import Anchor
from .distortion import Distortion, DistortionSummary, frame_distortion, summarize
from .easing import Easing, parse_easing
from .errors import ArrayError, MirrorWarning
from .angles import angle_forest
from .geometry import unit_complex, vertex_components
from .ideal import IdealMaps, RestTriangles
from .interpolate import MAX_SAMPLES, MAX_TURNS, METHODS, _ARAPSystem, _as_time, check_arap_options
from .mesh import MAX_COORDINATE, as_faces, as_integer, as_vertices, check_start_triangles, mesh_scale
from .pose import detect_mirror
from .system import gradient_matrix

__all__ = ["KeyframeInterpolator", "Key", "INTERPOLATIONS", "STRETCHES", "check_key_times", "frame_count"]

#: How keys are joined, in display order.
INTERPOLATIONS = ("piecewise", "smooth")
#: How stretches are blended.
STRETCHES = ("linear", "log")


class Key(NamedTuple):
    """One key of a sequence: its time in seconds, its pose and its segment's easing."""

    time: float
    pose: np.ndarray
    easing: Easing


def check_key_times(times: Sequence[float]) -> tuple[float, ...]:
    """Check key times: at least two, finite, strictly increasing.

    Parameters
    ----------
    times : sequence of float

    Returns
    -------
    tuple of float

    Raises
    ------
    ArrayError
        Naming the key as ``keys[2].time: must be greater than keys[1].time
        (1.0), got 0.5``, the words the scene reader uses too.
    """
    checked = []
    for k, t in enumerate(times):
        try:
            value = _as_time(t)
        except ArrayError as exc:
            raise ArrayError(f"keys[{k}].time: {_after_t(exc)}") from None
        if checked and not value > checked[-1]:
            raise ArrayError(f"keys[{k}].time: must be greater than keys[{k - 1}].time ({checked[-1]!r}), "
                             f"got {value!r}")
        checked.append(value)
    if len(checked) < 2:
        raise ArrayError(f"a sequence needs at least 2 keys, got {len(checked)}")
    return tuple(checked)


def _after_t(exc):
    """``t must be finite, got inf`` -> ``must be finite, got inf``."""
    text = str(exc)
    return text[2:] if text.startswith("t ") else text


@dataclass(frozen=True, eq=False)
class SequenceAnchor:
    """An anchor resolved against a sequence (cf. :class:`core.anchor.AnchorSnapshot`).

    Attributes
    ----------
    anchor, pinned, weights, pin
        As in :class:`~core.anchor.AnchorSnapshot`.
    keys : (K, c, 2) float64 array
        Each component's anchor point in each key.
    """

    anchor: Anchor
    pinned: tuple
    weights: np.ndarray
    pin: int | None
    keys: np.ndarray

    def __post_init__(self):
        for array in (self.weights, self.keys):
            array.setflags(write=False)

    def points(self, first: int, w: np.ndarray) -> np.ndarray:
        """(c, 2): the anchor points blended by weights ``w`` of keys ``first, first + 1, ...``."""
        keys = self.keys[first:first + len(w)]
        return (w @ keys.reshape(len(w), -1)).reshape(keys.shape[1:])


class KeyframeInterpolator(_ARAPSystem):
    """Interpolation through a sequence of key poses of one mesh.

    Parameters
    ----------
    P : (n, 2) array_like
        The rest pose: its triangles define the maps and the system.
    F : (m, 3) array_like
        Triangles (0-based); no rest triangle may have zero area.
    keys : sequence of (time, pose) or (time, pose, easing)
        At least 2 keys at strictly increasing, finite times (seconds).
        ``pose`` is an (n, 2) array (P itself may be a key, and key 0 need
        not be P); ``easing`` (default ``"linear"``) shapes the segment that
        starts at this key (:func:`core.easing.parse_easing`); the last
        key's easing is kept but unused.
    method : {"arap", "linear"}
    interpolation : {"piecewise", "smooth"}
    anchor : int, "centroid", sequence of int, or None
        As in :class:`~core.interpolate.ARAPInterpolator`; None is the
        default anchor. Unused by ``method="linear"``.
    weights : {"uniform", "area"}
    stretch : {"linear", "log"}
    turns : int or sequence of int
        Whole turns added to each segment's mean angle change: one integer
        for every segment, or one per segment (K - 1), each within
        +-``MAX_TURNS``.
    solver : {"auto", "cholespy", "splu"}
    threads : {None, 1, 2}
        As in :class:`~core.interpolate.ARAPInterpolator`.

    Attributes
    ----------
    P : (n, 2) float64 array
    F : (m, 3) int64 array
    keys : tuple of Key
        The keys as checked (poses are read-only copies).
    times : (K,) float64 array
        The key times (read-only).
    start_time, end_time, duration : float
    turns : tuple of int
        Per segment.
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

    def __init__(self, P: ArrayLike, F: ArrayLike, keys: Sequence, method: Literal["arap", "linear"] = "arap",
                 interpolation: Literal["piecewise", "smooth"] = "piecewise",
                 anchor: Anchor | Sequence[int] | None = None, weights: Literal["uniform", "area"] = "uniform",
                 stretch: Literal["linear", "log"] = "linear", turns: int | Sequence[int] = 0,
                 solver: Literal["auto", "cholespy", "splu"] = "auto", threads: Literal[1, 2] | None = None):
        if method not in METHODS:
            raise ArrayError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
        check_arap_options("KeyframeInterpolator", F, weights, threads)
        self.method = method
        self.P = as_vertices(P, "P")
        self.F = as_faces(F, len(self.P))
        self._areas = check_start_triangles(self.P, self.F)
        self._rest = RestTriangles(self.P, self.F, self._areas)
        self._lazy_lock = threading.Lock()
        if method == "arap":
            Gx, Gy, w = self._build_system(self._rest, None, weights, solver, threads)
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
            self.labels, self.n_components = vertex_components(len(self.P), self.F)
        self._set_keys(keys, interpolation, stretch, turns)
        self._anchoring = self._snapshot(anchor) if method == "arap" else None

    # --- keys --------------------------------------------------------------------

    def _set_keys(self, keys, interpolation, stretch, turns):
        if interpolation not in INTERPOLATIONS:
            raise ArrayError(f"interpolation must be one of {', '.join(INTERPOLATIONS)}, got {interpolation!r}")
        if stretch not in STRETCHES:
            raise ArrayError(f"stretch must be one of {', '.join(STRETCHES)}, got {stretch!r}")
        if isinstance(keys, (str, bytes)) or not isinstance(keys, Sequence):
            raise ArrayError(f"keys must be a sequence of (time, pose[, easing]), got {type(keys).__name__}")
        checked = []
        for k, key in enumerate(keys):
            if not isinstance(key, Sequence) or isinstance(key, (str, bytes)) or len(key) not in (2, 3):
                raise ArrayError(f"keys[{k}]: expected (time, pose) or (time, pose, easing), got {key!r}")
            try:
                easing = parse_easing(key[2] if len(key) == 3 else None)
            except ArrayError as exc:
                raise ArrayError(f"keys[{k}].easing: {exc}") from None
            pose = as_vertices(key[1], f"keys[{k}].pose", n=len(self.P))
            pose.setflags(write=False)
            checked.append((key[0], pose, easing))
        times = check_key_times([key[0] for key in checked])
        self.keys = tuple(Key(t, pose, easing) for t, (_, pose, easing) in zip(times, checked))
        self.times = np.array(times)
        self.times.setflags(write=False)
        self._key_times = times
        self.start_time, self.end_time = times[0], times[-1]
        self.duration = times[-1] - times[0]
        self.interpolation, self.stretch = interpolation, stretch
        self.turns = self._segment_turns(turns, len(times) - 1)
        self._tangents = _tangent_matrix(self.times) if interpolation == "smooth" else None
        self._poses = np.stack([key.pose for key in self.keys]).reshape(len(times), -1)
        self._poses.setflags(write=False)
        self._values = None
        if self.method == "arap":
            self._warn_if_mirrored()
            self._values = self._key_values()
        self._rate = self._max_rate()

    @staticmethod
    def _segment_turns(turns, segments):
        if isinstance(turns, Sequence) and not isinstance(turns, (str, bytes)):
            if len(turns) != segments:
                raise ArrayError(f"turns must be one integer or one per segment ({segments}), got {len(turns)}")
            return tuple(as_integer(v, f"turns[{j}]", -MAX_TURNS, MAX_TURNS) for j, v in enumerate(turns))
        return (as_integer(turns, "turns", -MAX_TURNS, MAX_TURNS),) * segments

    def with_keys(self, keys: Sequence | None = None, interpolation: str | None = None, stretch: str | None = None,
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
            A new sequence (this one is not changed): O(K m) work, no new
            factorization. Its anchor is this one's, checked again.
        """
        new = copy.copy(self)
        new._lazy_lock, new._linear_values = threading.Lock(), None
        keys = self.keys if keys is None else keys
        if turns is None:
            turns = self.turns if len(keys) == len(self.keys) else 0
        new._set_keys(keys, interpolation or self.interpolation, stretch or self.stretch, turns)
        if self.method == "arap":
            new._anchoring = new._snapshot(self.anchor)
        return new

    def _warn_if_mirrored(self):
        s = self._rest.scale
        for k, key in enumerate(self.keys):
            flip, fraction = detect_mirror(self.P * s, key.pose * s, self.F)
            if flip:
                warnings.warn(MirrorWarning(
                    f"key {k}'s pose is a mirror image of the rest pose ({100 * fraction:.0f}% of the rest area "
                    f"maps with a negative determinant): the rotation of a reflection is undefined; read the "
                    f"pose with {{mirror:auto}} (read_pose / load_pose) to reflect it back"), stacklevel=4)

    def _key_values(self):
        """(K, 4 m) float64: each key's angles, then p, then rho (re, im interleaved).

        The stretch ``S = [[p + a, b], [b, p - a]]`` is kept as p and
        ``rho = a + i b``; with ``stretch="log"``, those of ``log S``.
        """
        K, m = len(self.keys), len(self.F)
        values = np.empty((K, 4 * m))
        w = np.abs(self._areas)
        face_labels = None
        forest = self._forest()
        for k, key in enumerate(self.keys):
            maps = IdealMaps(self.P, key.pose, self.F, rest=self._rest, forest=forest)
            theta = maps.theta
            if face_labels is None:
                face_labels = maps.face_labels
                count = int(face_labels.max()) + 1 if m else 0
                total_w = np.maximum(np.bincount(face_labels, w, minlength=count), 1e-300)
            if k > 0:  # continue from the previous key: mean change in (-pi, pi] + turns
                change = np.bincount(face_labels, w * (theta - values[k - 1, :m]), minlength=count) / total_w
                whole = np.round((_wrap(change) - change) / (2 * np.pi)) + self.turns[k - 1]
                theta = theta + (2 * np.pi) * whole[face_labels]  # S = R^T A is the same for theta + 2 pi j
            values[k, :m] = theta
            S = maps.S
            del maps
            p, a, b = (S[:, 0, 0] + S[:, 1, 1]) / 2, (S[:, 0, 0] - S[:, 1, 1]) / 2, (S[:, 0, 1] + S[:, 1, 0]) / 2
            if self.stretch == "log":
                p, a, b = _log_stretch(p, a, b, k)
            values[k, m:2 * m] = p
            rho = values[k, 2 * m:].view(np.complex128)
            rho.real, rho.imag = a, b
        values.setflags(write=False)
        return values

    def _forest(self):
        """The spanning forest of the angles, one for every key (and every ``with_keys``)."""
        forest = getattr(self, "_angle_forest", None)
        if forest is None:
            with self._lazy_lock:
                if getattr(self, "_angle_forest", None) is None:
                    self._angle_forest = angle_forest(self.F)
                forest = self._angle_forest
        return forest

    def _max_rate(self):
        """Largest movement of a frame per unit of local time, for the extrapolation limit."""
        if len(self.keys) < 2:
            return 0.0
        steps = np.abs(np.diff(self._poses, axis=0)).max(initial=0.0)
        if self._values is None:
            return float(steps)
        m = len(self.F)
        p, rho = self._values[:, m:2 * m], self._values[:, 2 * m:].view(np.complex128)
        size = float(np.sqrt(2 * (np.abs(p) + np.abs(rho)).max(initial=0.0) ** 2))
        return max((1.0 + size) * mesh_scale(self.P), float(steps))

    # --- times -------------------------------------------------------------------

    def _time(self, time):
        value = _as_time(time)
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
            The segment from key k to key k + 1 (0 before the first key,
            K - 2 after the last).
        u : float
            ``(time - t_k) / (t_{k+1} - t_k)``: in [0, 1] within the
            keys' times, outside it before and after them.
        """
        return self._segment(self._time(time))

    def _segment(self, time):
        times = self._key_times
        k = min(max(bisect.bisect_right(times, time) - 1, 0), len(times) - 2)
        return k, (time - times[k]) / (times[k + 1] - times[k])

    def _basis(self, time):
        """(first, w): the frame at a checked ``time`` is ``sum_j w[j] v[first + j]`` over the keys' values v."""
        k, u = self._segment(time)
        if not 0.0 <= u <= 1.0:  # the end segments' straight lines
            return k, np.array([1.0 - u, u])
        easing = self.keys[k].easing
        s = u if easing.name == "linear" else float(easing(u))
        if self._tangents is None:
            return k, np.array([1.0 - s, s])
        h = self.times[k + 1] - self.times[k]
        s2, s3 = s * s, s * s * s
        w = h * ((s3 - 2 * s2 + s) * self._tangents[k] + (s3 - s2) * self._tangents[k + 1])
        w[k] += 2 * s3 - 3 * s2 + 1
        w[k + 1] += 3 * s2 - 2 * s3
        first, last = max(k - 1, 0), min(k + 3, len(w))
        return first, w[first:last]

    # --- frames ------------------------------------------------------------------

    def at(self, time: float, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Vertex positions at a time.

        Parameters
        ----------
        time : float
            Seconds, as the keys' times; outside them the end segments
            continue on straight lines.
        anchor : int, "centroid", sequence of int, or None
            The anchor of this frame alone (ARAP; O(K n) more work).

        Returns
        -------
        (n, 2) float64 array
            A new array; at a key's time a copy of its pose.

        Raises
        ------
        ArrayError
            A time that is not a finite real number, or too far outside
            the keys' times; a refused anchor (``AnchorError``).
        """
        time = self._time(time)
        a = self._anchoring_for(anchor) if self.method == "arap" else None
        k = self.key_index(time)
        if k is not None:
            return np.array(self.keys[k].pose)
        first, w = self._basis(time)
        if self.method == "linear":
            return self._blend_poses(first, w)
        X = self._translate(self._solve_system(self._rhs(first, w)), a, a.points(first, w))
        if not self._one_piece:
            unused = ~self._used
            X[unused] = self._blend_poses(first, w)[unused]
        return X

    def _blend_poses(self, first, w):
        return (w @ self._poses[first:first + len(w)]).reshape(-1, 2)

    def _maps_parts(self, first, w, values=None, lo=0, hi=None):
        """theta, p and rho (complex) of the ideal maps blended by w, for triangles lo:hi (default all)."""
        m = len(self.F)
        hi = m if hi is None else hi
        V = (self._values if values is None else values)[first:first + len(w)]
        theta = _blend(w, V, lo, hi)
        p = _blend(w, V, m + lo, m + hi)
        rho = _blend(w, V, 2 * (m + lo), 2 * (m + hi)).view(np.complex128)
        if self.stretch == "log":
            p, rho = _exp_stretch(p, rho)
        return theta, p, rho

    def _rhs(self, first, w):
        """(n,) complex128: the frame's right-hand side, ``Kg (p z) + conj(Kg) (rho z)``.

        z is each triangle's rotation ``exp(i theta)``; the maps are
        ``R(theta) S`` with ``S = p I + [[Re rho, Im rho], [Im rho, -Re rho]]``.
        With two threads each takes half of the triangles, from the blend to
        the products.
        """
        def part(i):
            lo, hi = self._chunks[i]
            theta, p, rho = self._maps_parts(first, w, lo=lo, hi=hi)
            z = unit_complex(theta)
            rho *= z
            z *= p
            Kg, Kc = self._K_parts[i]
            b = Kg @ z
            b += Kc @ rho
            return b

        if self.threads == 1:
            return part(0)
        job = self._helper_thread().submit(part, 1)
        b = part(0)
        b += job.result()
        return b

    # --- the anchor --------------------------------------------------------------

    @property
    def anchor(self) -> Anchor | None:
        """int, "centroid", tuple of int, or None : the anchor (None for ``method="linear"``)."""
        return None if self._anchoring is None else self._anchoring.anchor

    def set_anchor(self, anchor: Anchor | Sequence[int] | None) -> None:
        """Choose what follows the keys' anchor points; O(K n), no new factorization (ARAP).

        Raises
        ------
        AnchorError
            An anchor :func:`core.anchor.resolve_anchor` refuses (the old one is kept).
        ArrayError
            ``method="linear"``, which has no anchor.
        """
        if self.method != "arap":
            raise ArrayError("set_anchor needs method='arap'; linear frames have no anchor")
        super().set_anchor(anchor)

    def _snapshot(self, anchor):
        anchor, pinned, W, pin = self._anchor_weights(anchor)
        poses = self._poses.reshape(len(self.keys), -1, 2)
        points = np.stack([self._component_sum(W[:, None] * X) for X in poses])
        return SequenceAnchor(anchor=anchor, pinned=pinned, weights=W, pin=pin, keys=points)

    def anchor_points(self, time: float, anchor: Anchor | Sequence[int] | None = None) -> np.ndarray:
        """Where each component's anchor point is at a time (ARAP).

        Parameters
        ----------
        time : float
        anchor : int, "centroid", sequence of int, or None

        Returns
        -------
        (c, 2) float64 array
        """
        if self.method != "arap":
            raise ArrayError("anchor_points needs method='arap'; linear frames have no anchor")
        a = self._anchoring_for(anchor)
        return a.points(*self._basis(self._time(time)))

    # --- distortion --------------------------------------------------------------

    def ideal_maps(self, time: float) -> np.ndarray:
        """(m, 2, 2) float64: the ideal maps ``R(theta(time)) S(time)`` at a time."""
        first, w = self._basis(self._time(time))
        m = len(self.F)
        theta, p, rho = self._maps_parts(first, w, self._ensure_values())
        z = unit_complex(theta)
        A = np.empty((m, 2, 2))
        s00, s01, s11 = p + rho.real, rho.imag, p - rho.real
        A[:, 0, 0] = z.real * s00 - z.imag * s01
        A[:, 0, 1] = z.real * s01 - z.imag * s11
        A[:, 1, 0] = z.imag * s00 + z.real * s01
        A[:, 1, 1] = z.imag * s01 + z.real * s11
        return A

    def _ensure_values(self):
        """The keys' values; for linear, built on first use (distortion only)."""
        if self._values is not None:
            return self._values
        with self._lazy_lock:
            if getattr(self, "_linear_values", None) is None:
                arap_like = copy.copy(self)
                arap_like.method, arap_like._lazy_lock = "arap", threading.Lock()
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", MirrorWarning)
                    self._linear_values = KeyframeInterpolator._key_values(arap_like)
            return self._linear_values

    def distortion(self, X: ArrayLike, time: float) -> Distortion:
        """Per-triangle distortion of frame X against the ideal maps at a time.

        Parameters
        ----------
        X : (n, 2) array_like
            A frame, e.g. ``self.at(time)``.
        time : float

        Returns
        -------
        Distortion
        """
        time = self._time(time)
        X = as_vertices(X, "X", n=len(self.P))
        return frame_distortion(self._rest.maps_to(X), self.ideal_maps(time))

    def distortion_summary(self, samples: int = 101) -> DistortionSummary:
        """Maximum and mean of each distortion measure over the keys' times.

        Parameters
        ----------
        samples : int
            Equally spaced times from the first key to the last, 2 to
            ``MAX_SAMPLES``.

        Returns
        -------
        DistortionSummary
        """
        samples = as_integer(samples, "samples", 2, MAX_SAMPLES)
        times = np.linspace(self.start_time, self.end_time, samples)
        return summarize((t, self.distortion(self.at(t), t)) for t in times)

    def frame_times(self, frames: int | None = None, fps: float | None = None) -> np.ndarray:
        """Times of an animation of the whole sequence.

        Parameters
        ----------
        frames : int, optional
            N >= 2 frames: frame i at ``start + i (end - start) / (N - 1)``.
        fps : float, optional
            Without ``frames``: ``duration * fps + 1`` frames (rounded),
            ``1 / fps`` apart, the last at the last key.

        Returns
        -------
        (N,) float64 array
            The first is the first key's time, the last the last key's.
        """
        if frames is None:
            frames = frame_count(self.duration, fps)
        frames = as_integer(frames, "frames", 2, MAX_SAMPLES)
        times = self.start_time + np.arange(frames) * (self.duration / (frames - 1))
        times[-1] = self.end_time
        return times


def frame_count(duration: float, fps: float) -> int:
    """Frames of an animation of ``duration`` seconds at ``fps``: ``duration * fps + 1`` (rounded), at least 2."""
    if fps is None or not fps > 0:
        raise ArrayError(f"fps must be a positive number, got {fps!r}")
    return max(2, int(round(duration * float(fps))) + 1)


# --- helpers -----------------------------------------------------------------------

def _wrap(x):
    """x shifted by a multiple of 2 pi into (-pi, pi]."""
    return x - 2 * np.pi * np.ceil((x - np.pi) / (2 * np.pi))


#: Columns of one matrix-vector product of the blend (``_blend``): BLAS takes
#: such a product in one thread, and the keys' rows stay in cache.
BLEND_COLUMNS = 16384


def _blend(w, V, lo, hi):
    """``w @ V[:, lo:hi]``, in blocks of ``BLEND_COLUMNS`` columns.

    OpenBLAS spreads a larger product over every core, which costs up to
    40 times more on a loaded machine than the product itself
    (``benchmarks/bench_keyframes.py``); the loop is over blocks of
    thousands of triangles.
    """
    if hi - lo <= BLEND_COLUMNS:
        return w @ V[:, lo:hi]
    out = np.empty(hi - lo)
    for a in range(lo, hi, BLEND_COLUMNS):
        b = min(a + BLEND_COLUMNS, hi)
        out[a - lo:b - lo] = w @ V[:, a:b]
    return out


def _tangent_matrix(times):
    """(K, K): row k gives key k's tangent (per second) as a combination of the keys' values.

    Interior keys take the three-point derivative of the parabola through
    the key and its neighbours (non-uniform spacing); the end keys the
    slope of their segment.
    """
    K = len(times)
    D = np.zeros((K, K))
    h = np.diff(times)
    D[0, 0], D[0, 1] = -1 / h[0], 1 / h[0]
    D[-1, -2], D[-1, -1] = -1 / h[-1], 1 / h[-1]
    for k in range(1, K - 1):  # over keys, not triangles
        before, after = h[k - 1], h[k]
        D[k, k + 1] = before / (after * (before + after))
        D[k, k - 1] = -after / (before * (before + after))
        D[k, k] = -D[k, k + 1] - D[k, k - 1]
    return D


def _log_stretch(p, a, b, k):
    """(p, a, b) of log S for S = [[p + a, b], [b, p - a]]; S must be positive definite."""
    d = np.hypot(a, b)
    low = p - d
    bad = np.flatnonzero(~(low > 0))
    if len(bad):
        raise ArrayError(f"stretch='log' needs every triangle un-inverted, but key {k} has {len(bad)} inverted "
                         f"or collapsed triangles (the first is {int(bad[0])}); use stretch='linear'")
    high = p + d
    lp = (np.log(high) + np.log(low)) / 2
    half = (np.log(high) - np.log(low)) / 2
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(d > 0, half / d, 0.0)
    return lp, a * scale, b * scale


def _exp_stretch(lp, lrho):
    """(p, rho) of exp(L) for the log-stretch L given as (lp, lrho)."""
    size = np.abs(lrho)
    grow = np.exp(lp)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(size > 0, np.sinh(size) / size, 1.0)
    return grow * np.cosh(size), lrho * (grow * ratio)

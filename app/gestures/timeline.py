"""The timeline's gestures: the key strip as a small dopesheet; the over-t plot's click and drag set the time.

:class:`StripAxis` maps the sequence's fractions (0 at the first key, 1
at the last) to pixels of the key strip above the timeline and back;
:class:`KeyStripGestures` and :class:`TimeScrub` act on the state. The
widgets are drawn in ``app/gui/timeline.py`` and ``app/gui/plots.py``.
"""

from __future__ import annotations

import numpy as np

from ..limits import DRAG_START_PX, MARKER_PICK_PX
from .events import LEFT, NO_MODIFIERS, RIGHT, Modifiers

__all__ = ["StripAxis", "KeyStripGestures", "KeyDrag", "TimeScrub", "snapped_shift"]


class StripAxis:
    """Fractions of the sequence along a strip ``width`` pixels wide, ``pad`` pixels in from each end.

    Parameters
    ----------
    width : float
    pad : float
        Room at the ends (so the first and last markers can be clicked whole).
    """

    def __init__(self, width: float, pad: float = MARKER_PICK_PX):
        self.width, self.pad = float(width), float(pad)

    def x_of(self, fraction):
        """Strip pixels of a fraction (or an array of them) of the sequence."""
        return self.pad + np.asarray(fraction, dtype=np.float64) * (self.width - 2 * self.pad)

    def fraction_at(self, x) -> float:
        """The fraction of the sequence at strip pixel ``x``, clipped to [0, 1]."""
        return float(np.clip((float(x) - self.pad) / max(self.width - 2 * self.pad, 1e-12), 0.0, 1.0))


def snapped_shift(seq, grabbed, raw, ks=None):
    """The shift (seconds) of a drag of key ``grabbed`` by ``raw`` seconds: ``grabbed`` lands on a frame of the
    scene (``seq.fps``), and with ``ks`` (keys moved, not copied) each of them stays strictly between the keys
    not moved (clamped to the nearest frame inside; 0 when no frame is free).

    Parameters
    ----------
    seq : app.sequence.Sequence
    grabbed : int
    raw : float
    ks : collection of int, optional

    Returns
    -------
    float
    """
    fps, t0 = seq.fps, seq.keys[grabbed].time
    new = round((t0 + float(raw)) * fps) / fps
    if ks is not None:
        lo, hi = seq.move_range(ks)
        first = -np.inf if not np.isfinite(lo) else (np.floor((t0 + lo) * fps + 1e-6) + 1) / fps
        last = np.inf if not np.isfinite(hi) else (np.ceil((t0 + hi) * fps - 1e-6) - 1) / fps
        if first > last:
            return 0.0
        new = float(np.clip(new, first, last))
    return new - t0


class KeyDrag:
    """A press on a key marker, until its release: the keys dragged, and by how much so far.

    Attributes
    ----------
    seq : app.sequence.Sequence
        The keys as they were at the press.
    keys : tuple of int
        The keys that move (or are copied).
    grabbed : int
        The key pressed (it snaps to frames).
    copy : bool
        Ctrl was held at the press: the release drops copies.
    x : float
        Strip pixel of the press.
    moved : bool
        The pointer went farther than the drag threshold.
    shift : float
        Seconds the keys move by (snapped, clamped), for drawing them while dragged.
    """

    def __init__(self, seq, keys, grabbed, copy, x, seconds_per_px):
        self.seq = seq  # the keys as pressed: if they change meanwhile (an undo), the drag ends
        self.keys, self.grabbed, self.copy = tuple(sorted(keys)), int(grabbed), bool(copy)
        self.x, self.seconds_per_px = float(x), float(seconds_per_px)
        self.moved = False
        self.shift = 0.0


class KeyStripGestures:
    """The key strip as a small dopesheet: select, Shift-select, drag to retime, Ctrl-drag to copy, right-click.

    - a press on a marker selects its key unless it is selected already
      (the time stays: a drag retimes without going there); Shift adds it
      to the selection (or takes it out);
    - Esc during a drag (:meth:`AppState.cancel_gesture`), or a new
      document, cancels it: the markers go back, nothing is edited;
    - dragging it (farther than ``drag_start`` pixels) moves every selected
      key by the same shift, the pressed key snapped to the scene's frames,
      each key clamped between the keys not moved (keys never change order);
      the release applies it as one edit (one undo step); with Ctrl the
      release drops copies of them there instead;
    - a click (no Shift) without a drag selects the key alone and goes to its time;
    - a right press on a marker asks for the easing menu (:attr:`menu`) of
      the selected keys (of that key alone if it is not selected).

    Parameters
    ----------
    state : app.state.AppState
    axis : StripAxis
    radius : float
        Pixels.
    drag_start : float
        Pixels.

    Attributes
    ----------
    drag : KeyDrag or None
        The drag under way.
    menu : tuple of int or None
        Keys whose easing menu the view is to open (it sets this back to None once open).
    """

    def __init__(self, state, axis: StripAxis, radius: float = MARKER_PICK_PX, drag_start: float = DRAG_START_PX):
        self.state, self.axis, self.radius = state, axis, float(radius)
        self.drag_start = float(drag_start)
        self.drag: KeyDrag | None = None
        self.menu: tuple[int, ...] | None = None
        self._shift_click = False

    def key_under(self, x) -> int | None:
        """The key whose marker is nearest strip pixel ``x``, if within :attr:`radius`, else None."""
        seq = self.state.seq
        xs = self.axis.x_of([seq.fraction_of(t) for t in seq.times])
        k = int(np.argmin(np.abs(xs - float(x))))
        return k if abs(xs[k] - float(x)) <= self.radius else None

    def click(self, x) -> int | None:
        """A click (press and release, no modifier) at strip pixel ``x``: selects the key under it; returns it."""
        k = self.press(x)
        self.release(x)
        return k

    def press(self, x, button: str = LEFT, modifiers: Modifiers = NO_MODIFIERS) -> int | None:
        """A button went down at strip pixel ``x``; returns the key under it (None: no key near)."""
        k = self.key_under(x)
        st = self.state
        if k is None or self.drag is not None:
            return None
        selected = set(st.selected_keys)
        if button == RIGHT:
            if k not in selected:
                st.select_keys({k}, k)
            self.menu = tuple(sorted(st.selected_keys))
            return k
        if button != LEFT:
            return None
        self._shift_click = modifiers.shift
        if modifiers.shift:  # add to the selection, or take it out (one key stays)
            selected = selected - {k} if k in selected and len(selected) > 1 else selected | {k}
            st.select_keys(selected, k if k in selected else None)
        elif k not in selected:
            st.select_keys({k}, k)
        else:
            st.select_keys(selected, k)
        st.keys_focused = True
        if k in st.selected_keys:
            seq = st.seq
            self.drag = KeyDrag(seq, st.selected_keys, k, modifiers.ctrl, x,
                                seq.duration / max(self.axis.width - 2 * self.axis.pad, 1e-12))
            st.begin_gesture(self.cancel)
        return k

    def move(self, x) -> None:
        """The pointer moved to strip pixel ``x`` (button down): the keys follow, snapped and clamped."""
        drag = self.drag
        if drag is None:
            return
        if drag.seq is not self.state.seq:  # the keys changed under the drag (an undo): it ends, doing nothing
            self.drag = None
            return
        if not drag.moved and abs(float(x) - drag.x) <= self.drag_start:
            return
        drag.moved = True
        raw = (float(x) - drag.x) * drag.seconds_per_px
        drag.shift = snapped_shift(self.state.seq, drag.grabbed, raw, None if drag.copy else drag.keys)

    def release(self, x) -> None:
        """The button went up at ``x``: the drag's move or copy is applied (one edit), or a click selects."""
        drag, self.drag = self.drag, None
        st = self.state
        st.end_gesture(self.cancel)
        if drag is None or drag.seq is not st.seq:
            return
        if not drag.moved:
            if not self._shift_click:  # a click: the key alone, and its time (in Pose mode: the pose there)
                st.select_key(drag.grabbed)
            return
        if drag.copy:
            st.copy_keys(drag.shift, drag.keys)
        elif drag.shift != 0.0:
            st.move_keys(drag.shift, drag.keys)

    def cancel(self) -> None:
        """Drop the drag under way, editing nothing (Esc, a new document: :meth:`AppState.cancel_gesture`)."""
        self.drag = None

    def dragged_times(self) -> dict[int, float] | None:
        """Where the dragged keys are drawn now (key -> seconds), or None when no drag is under way."""
        drag = self.drag
        seq = self.state.seq
        if drag is None or not drag.moved or drag.seq is not seq:
            return None
        return {k: seq.keys[k].time + drag.shift for k in drag.keys if k < len(seq.keys)}


class TimeScrub:
    """The over-t plot: a click at a time, or the t line dragged to one, goes there (clipped to the keys' span).

    Parameters
    ----------
    state : app.state.AppState
    """

    def __init__(self, state):
        self.state = state

    def click(self, time: float) -> None:
        """A click in the plot at ``time`` (its x axis: scene seconds, or t of two poses)."""
        self.state.set_time(float(time))

    def drag(self, time: float) -> None:
        """The t line dragged to ``time``."""
        self.state.set_time(float(time))

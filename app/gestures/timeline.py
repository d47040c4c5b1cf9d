"""The timeline's gestures: a click on a key's marker selects it; the over-t plot's click and drag set the time.

:class:`StripAxis` maps the sequence's fractions (0 at the first key, 1
at the last) to pixels of the key strip above the timeline and back;
:class:`KeyStripGestures` and :class:`TimeScrub` act on the state. The
widgets are drawn in ``app/gui/timeline.py`` and ``app/gui/plots.py``.
"""

from __future__ import annotations

import numpy as np

from ..limits import MARKER_PICK_PX

__all__ = ["StripAxis", "KeyStripGestures", "TimeScrub"]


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


class KeyStripGestures:
    """Clicks on the key strip: the key whose marker is within ``radius`` pixels is selected (and gone to).

    Parameters
    ----------
    state : app.state.AppState
    axis : StripAxis
    radius : float
        Pixels.
    """

    def __init__(self, state, axis: StripAxis, radius: float = MARKER_PICK_PX):
        self.state, self.axis, self.radius = state, axis, float(radius)

    def key_under(self, x) -> int | None:
        """The key whose marker is nearest strip pixel ``x``, if within :attr:`radius`, else None."""
        seq = self.state.seq
        xs = self.axis.x_of([seq.fraction_of(t) for t in seq.times])
        k = int(np.argmin(np.abs(xs - float(x))))
        return k if abs(xs[k] - float(x)) <= self.radius else None

    def click(self, x) -> int | None:
        """A click at strip pixel ``x``: selects the key under it; returns it (None: no key near)."""
        k = self.key_under(x)
        if k is not None:
            self.state.select_key(k)
        return k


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

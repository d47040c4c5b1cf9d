"""The frames of an export, computed in blocks ahead of the writer.

:func:`frame_stream` yields ``(t, frames)`` in time order, ``frames`` one
(n, 2) array (or :class:`app.render.Panel`) per interpolator. With
``blocked`` (the default) a producer thread computes them
``core.FRAME_BLOCK`` times at a time with the interpolators' ``frames``
(one multi-column solve per block for ARAP) while the caller draws and
writes the block before: at most ``AHEAD`` blocks wait in between, so the
memory stays a few blocks. Without it each frame is computed by ``at`` on
the calling thread when it is wanted (the baseline of
``benchmarks/bench_export.py``).

The producer stops when the caller stops reading (the generator is closed,
or garbage-collected) or raises, and an error of the producer is raised in
the caller at the frame it concerns. It starts no process: the encoders
(ffmpeg) are started without a fork (see :mod:`.writers`).
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Iterator, Sequence

import numpy as np

from ...core import METHOD_LABELS
from ...core.arap_system import FRAME_BLOCK
from ...core.protocol import Interpolator
from ..render import Panel

__all__ = ["AHEAD", "frame_stream"]

#: Blocks of frames computed ahead of the one the writer is at.
AHEAD = 2
#: How often (seconds) a producer whose queue is full looks whether the reader has gone.
_POLL_S = 0.05


def frame_stream(interps: Sequence[Interpolator], times: Sequence[float] | np.ndarray, panels: bool = False,
                 blocked: bool = True) -> Iterator[tuple[float, list]]:
    """Yield ``(t, frames)`` for each time: each interpolator's frame there.

    Parameters
    ----------
    interps : sequence of interpolators
        Each with ``at(t)`` and ``frames(times)`` (:class:`core.protocol.Interpolator`).
    times : (k,) array_like of float
    panels : bool
        Yield :class:`app.render.Panel` s (the frame, the method's label and
        its distortion) instead of bare (n, 2) arrays.
    blocked : bool
        Compute ``FRAME_BLOCK`` frames at a time in a producer thread; else
        one at a time, here.

    Yields
    ------
    (float, list)
    """
    times = [float(t) for t in times]
    if not blocked:
        for t in times:
            yield t, [_made(interp, interp.at(t), t, panels) for interp in interps]
        return
    blocks = [times[i:i + FRAME_BLOCK] for i in range(0, len(times), FRAME_BLOCK)]
    waiting: queue.Queue = queue.Queue(maxsize=AHEAD)
    stop = threading.Event()
    producer = threading.Thread(target=_produce, args=(interps, blocks, panels, waiting, stop),
                                name="export-frames", daemon=True)
    producer.start()
    try:
        for block in blocks:
            made = waiting.get()
            if isinstance(made, BaseException):
                raise made
            for j, t in enumerate(block):
                yield t, [frames[j] for frames in made]
    finally:
        stop.set()
        producer.join()


def _produce(interps: Sequence[Interpolator], blocks: list[list[float]], panels: bool, waiting: queue.Queue,
             stop: threading.Event) -> None:
    """The producer thread: each block's frames of each interpolator, into ``waiting``, until ``stop``."""
    for block in blocks:
        try:
            made: object = [[_made(interp, X, t, panels) for X, t in zip(interp.frames(block), block)]
                            for interp in interps]
        except BaseException as exc:  # raised in the reader, at this block
            made = exc
        while not stop.is_set():
            try:
                waiting.put(made, timeout=_POLL_S)
                break
            except queue.Full:
                continue
        if stop.is_set() or isinstance(made, BaseException):
            return


def _made(interp: Interpolator, X: np.ndarray, t: float, panel: bool) -> object:
    """The frame as the reader wants it: X, or its Panel with its distortion."""
    if not panel:
        return X
    return Panel(X, METHOD_LABELS[interp.method], interp.distortion(X, t))

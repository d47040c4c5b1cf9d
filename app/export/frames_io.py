"""What the writers share: the progress counter they are given, frame file names, frame timing, pictures
for formats without transparency."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from PIL import Image

__all__ = ["Steps", "PNG_COMPRESSION", "frame_name", "gif_delays", "frame_durations", "opaque"]

#: zlib level of the PNGs written (frames, animated PNGs, sprite sheets): fast; 9 is a few percent smaller
#: and several times slower.
PNG_COMPRESSION = 3


class Steps(Protocol):
    """The export's progress counter (``app.export.run``): a step after each frame, cancellation checks."""

    def step(self) -> None:
        """Count one frame done (and raise if the export was cancelled)."""

    def check(self) -> None:
        """Raise if the export was cancelled."""


def frame_name(i: int, frames: int, suffix: str) -> str:
    """``frame_0000.png`` ...: frame ``i`` of ``frames``, at least four digits, all of one width."""
    return f"frame_{i:0{max(4, len(str(frames - 1)))}d}.{suffix}"


def frame_durations(count: int, fps: float, ticks: int = 1000) -> list[int]:
    """Each frame's duration in whole ticks (``ticks`` a second; 1000: milliseconds), accumulated so that
    frame k starts at the tick nearest ``k / fps`` and ``count`` frames last ``count / fps`` seconds (a fixed
    rounded duration drifts: 33 ms a frame plays 30 fps as 30.3). Faster than one frame a tick, each frame
    lasts one tick at least.

    Parameters
    ----------
    count : int
    fps : float
    ticks : int

    Returns
    -------
    list of int
    """
    starts = [round(k * float(ticks) / float(fps)) for k in range(count + 1)]
    return [max(b - a, 1) for a, b in zip(starts, starts[1:])]


def gif_delays(count, fps):
    """Each frame's delay in milliseconds, whole centiseconds (a GIF's unit), accumulated so that frame k
    starts at the centisecond nearest ``k / fps`` and ``count`` frames last ``count / fps`` seconds (a fixed
    rounded delay drifts: 3 cs a frame plays 30 fps as 33.3). At most 100 fps keeps every frame; faster, each
    frame lasts 1 cs at least.

    Parameters
    ----------
    count : int
    fps : float

    Returns
    -------
    list of int
    """
    return [10 * d for d in frame_durations(count, fps, ticks=100)]


def opaque(image: Image.Image) -> Image.Image:
    """An RGBA picture over white, as RGB (formats without transparency); other pictures as they are."""
    if image.mode != "RGBA":
        return image
    from PIL import Image

    white = Image.new("RGBA", image.size, (255, 255, 255, 255))
    return Image.alpha_composite(white, image).convert("RGB")

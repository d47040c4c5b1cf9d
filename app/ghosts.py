"""The onion skin's ghosts: which neighbouring frames are outlined around a frame, and how faint.

One rule for the app's canvas (:meth:`app.state.AppState.ghost_frames`)
and its exports (:func:`app.export.export_animation` draws them with
:class:`app.render.FrameRenderer`), so that an export shows the ghosts the
canvas shows: ``count`` frames on each side of the frame, ``spacing``
frames apart, on the timeline's frames, the nearest opaque and the farther
ones fading. No GUI toolkit here.
"""

from __future__ import annotations

__all__ = ["GHOST_ALPHA", "ghost_fade", "ghost_indices", "ghost_reach"]

#: Opacity (0..255) of the nearest ghost's outline; farther ones are :func:`ghost_fade` of it.
GHOST_ALPHA = 170
#: Opacity of the farthest ghost relative to the nearest (with many ghosts per side).
FARTHEST_FADE = 0.4


def ghost_fade(k: int, count: int) -> float:
    """Opacity of the ``k``-th ghost on a side (1 = nearest) of ``count``, relative to the nearest.

    Parameters
    ----------
    k : int
        1..count.
    count : int
        Ghosts on each side.

    Returns
    -------
    float
        1 for the nearest, falling linearly by ``(1 - FARTHEST_FADE) / count`` per ghost.
    """
    return 1.0 - (1.0 - FARTHEST_FADE) * (k - 1) / max(int(count), 1)


def ghost_indices(index: int, frames: int, count: int, spacing: int) -> list[tuple[int, float]]:
    """The ghosts around frame ``index`` of ``frames``: before it, then after it, nearest first.

    Parameters
    ----------
    index : int
        The frame shown, 0..frames-1.
    frames : int
        Frames of the timeline (or the export).
    count : int
        Ghosts on each side (0: none).
    spacing : int
        Frames between neighbouring ghosts (and between the frame and its nearest ghosts).

    Returns
    -------
    list of (int, float)
        Frame index and opacity (:func:`ghost_fade`) of each ghost; those
        outside ``0..frames-1`` are left out.
    """
    last = max(int(frames) - 1, 1)
    out = []
    for sign in (-1, 1):
        for k in range(1, int(count) + 1):
            i = int(index) + sign * k * int(spacing)
            if 0 <= i <= last:
                out.append((i, ghost_fade(k, count)))
    return out


def ghost_reach(count: int, spacing: int) -> int:
    """int : how many frames away from the frame shown its farthest ghost is."""
    return int(count) * int(spacing)

"""The limits of the tool's options, defined once for the command line, export and the app.

Each :class:`Range` checks or clamps a value and describes itself in
messages, so a limit and its wording live in one place.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from ..core.scene_model import MAX_FPS

__all__ = [
    "Range", "FRAMES", "SAMPLES", "SIDE", "FPS", "SPEED", "PICK_RADIUS_PX", "DRAG_START_PX", "MARKER_PICK_PX",
    "ZOOM_STEP", "TIME", "TIMES", "TURNS", "GLTF_TOLERANCE",
    "WIREFRAME_MAX_TRIANGLES", "PROGRESS_DELAY_S", "NOISE_FLOOR", "GHOSTS", "GHOST_SPACING",
    "IDLE_REST_S", "IDLE_SETTLE_FRAMES", "IDLE_SLEEP_MAX_S",
]


@dataclass(frozen=True)
class Range:
    """A closed range ``low..high`` (or ``(low, high]`` with ``open_low``).

    Attributes
    ----------
    low, high : float
    integer : bool
        Only whole numbers are allowed.
    open_low : bool
        ``low`` itself is excluded.
    """

    low: float
    high: float
    integer: bool = False
    open_low: bool = False

    def __contains__(self, value):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            return False
        if self.integer and not isinstance(value, numbers.Integral):
            return False
        value = float(value)
        above = value > self.low if self.open_low else value >= self.low
        return math.isfinite(value) and above and value <= self.high

    def clamp(self, value):
        """``value`` moved into the range (whole numbers for an integer range).

        Parameters
        ----------
        value : float

        Returns
        -------
        int or float
        """
        value = min(max(float(value), self.low), self.high)
        return int(round(value)) if self.integer else value

    def describe(self):
        """str : e.g. ``"2..100000"`` or ``"(0, 240]"``."""
        if self.open_low:
            return f"({self.low:g}, {self.high:g}]"
        return f"{self.low:g}..{self.high:g}"


#: Frames of an animation or the timeline: t = 0 and t = 1 at least.
FRAMES = Range(2, 100_000, integer=True)
#: Times sampled for a distortion summary.
SAMPLES = Range(2, 10_001, integer=True)
#: Width and height of a rendered picture, in pixels.
SIDE = Range(16, 8192, integer=True)
#: Frames per second of an animation.
FPS = Range(0, MAX_FPS, open_low=True)
#: Playback speed multiplier of the app.
SPEED = Range(0.05, 20.0)
#: How near a click must be to a vertex to pin it, in canvas pixels.
PICK_RADIUS_PX = 10.0
#: How far (canvas pixels) the pointer must move with a button down before a press becomes a drag
#: (a pin moves, the canvas pans); a press released nearer is a click.
DRAG_START_PX = 3.0
#: A click this near a key's marker above the timeline (strip pixels) selects that key.
MARKER_PICK_PX = 8.0
#: Zoom factor of one step of the mouse wheel.
ZOOM_STEP = 1.15
#: A time t of a chosen frame (``render --t``); outside [0, 1] extrapolates.
TIME = Range(-10, 10)
#: Number of chosen times in one contact sheet (``render --t``).
TIMES = Range(1, 64, integer=True)
#: The tolerance of a glTF export's adaptive samples, a fraction of the start pose's bounding-box diagonal:
#: below the low end the samples (morph targets of the whole mesh) and the frames computed grow without need.
GLTF_TOLERANCE = Range(1e-6, 1.0)
#: Extra whole turns of the rotation (``--turns``, the core's ``turns``).
TURNS = Range(-100, 100, integer=True)
#: Largest mesh drawn with its wireframe (the app draws it triangle by triangle up to
#: this many, about 30 ms of updates; above it, and in renders, the edges would be noise).
WIREFRAME_MAX_TRIANGLES = 12_000
#: A render or export shows a progress bar on a terminal once it has run this long.
PROGRESS_DELAY_S = 1.0

#: Distortion within this of a measure's ideal value is round-off (an exact
#: ARAP solve deviates by ~1e-11): the app's plots draw it as the ideal.
NOISE_FLOOR = 1e-9

#: Onion-skin ghosts of neighbouring frames on each side of t (the canvas
#: keeps this many outlines ready), and the frames between two of them.
GHOSTS = Range(0, 3, integer=True)
GHOST_SPACING = Range(1, 50, integer=True)

#: Seconds the app's loop rests at most between frames while nothing changes, nothing plays and no work runs in
#: the background (input ends a rest at once): a window settling after a change draws at most 1 / IDLE_REST_S
#: frames a second instead of as fast as it can.
IDLE_REST_S = 0.05
#: Frames drawn, resting, after the last change or input before the loop sleeps until the next input, wake-up
#: (a test command) or deadline (an autosave): Dear PyGui needs a frame or two to settle (a popup appears the
#: frame after the click that opens it, a texture's new pixels a frame after its draw items).
IDLE_SETTLE_FRAMES = 4
#: Seconds the loop sleeps at most while idle (with nothing due sooner): the one frame it then draws is the
#: whole cost of an idle window.
IDLE_SLEEP_MAX_S = 30.0

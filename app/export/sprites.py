"""Sprite sheets: every frame of an animation in one PNG atlas, and their rectangles in a JSON file beside it.

``render --sprite-sheet --out sheet.png`` writes ``sheet.png`` and
``sheet.json``. The frames, drawn on a transparent background, fill the
atlas row by row, left to right, in a grid about as wide as it is tall
(:func:`sprite_layout`), without padding, rotation or trimming. The JSON is
TexturePacker's "JSON hash" layout, which Phaser, PixiJS, Godot and Unity
importers read as it is::

    {"frames": {"frame_0000.png": {"frame": {"x": 0, "y": 0, "w": 160, "h": 120},
                                   "rotated": false, "trimmed": false,
                                   "spriteSourceSize": {"x": 0, "y": 0, "w": 160, "h": 120},
                                   "sourceSize": {"w": 160, "h": 120}, "duration": 33}, ...},
     "meta": {"app": "shapeinterp", "version": "1.0", "image": "sheet.png", "format": "RGBA8888",
              "size": {"w": 1600, "h": 1200}, "scale": "1"}}

Frame names are those of the PNG frames export (``frame_0000.png`` ...,
in time order); ``duration`` is each frame's time on screen in whole
milliseconds, accumulated as the animated formats' are
(:func:`.frames_io.frame_durations`). Both files are complete before
either is moved into place (:mod:`app.atomic`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from ...core import display_path
from ..atomic import WriteError, atomic_file
from .frames_io import PNG_COMPRESSION, Steps, frame_durations, frame_name
from .job import ExportJob, ExportOptionError, sprite_json_path

if TYPE_CHECKING:
    from PIL import Image

__all__ = ["SPRITE_SHEET_SIDE", "SPRITE_APP", "SPRITE_FORMAT_VERSION", "sprite_layout", "check_sprite_sheet",
           "sprite_json", "write_sprite_sheet"]

#: Largest width or height of an atlas, in pixels (the texture size most GPUs and engines take).
SPRITE_SHEET_SIDE = 8192
#: ``meta.app`` of the JSON.
SPRITE_APP = "shapeinterp"
#: ``meta.version``: the version of the layout (TexturePacker's JSON hash).
SPRITE_FORMAT_VERSION = "1.0"


def sprite_layout(count: int) -> tuple[int, int]:
    """(columns, rows) of the atlas of ``count`` frames: about as wide as tall (the contact sheet's rule).

    Parameters
    ----------
    count : int
        Frames, at least 1.

    Returns
    -------
    (int, int)
    """
    columns = math.ceil(math.sqrt(count))
    return columns, math.ceil(count / columns)


def check_sprite_sheet(count: int, picture: tuple[int, int]) -> None:
    """Refuse an atlas wider or taller than :data:`SPRITE_SHEET_SIDE`, before any frame is made.

    Parameters
    ----------
    count : int
        Frames.
    picture : (int, int)
        Width and height of one frame's picture.

    Raises
    ------
    ExportOptionError
        Of ``frames``, saying how large the atlas would be.
    """
    columns, rows = sprite_layout(count)
    w, h = columns * picture[0], rows * picture[1]
    if max(w, h) > SPRITE_SHEET_SIDE:
        raise ExportOptionError("frames", f"a sprite sheet of {count} frames of {picture[0]}x{picture[1]} pixels "
                                f"is {w}x{h} pixels, more than {SPRITE_SHEET_SIDE} a side; give fewer frames "
                                f"(--frames) or a smaller picture (--size)")


def sprite_json(image_name: str, count: int, picture: tuple[int, int], fps: float) -> dict:
    """The JSON hash of an atlas: each frame's rectangle and duration, and the atlas's size.

    Parameters
    ----------
    image_name : str
        The atlas's file name, as ``meta.image`` gives it (beside the JSON).
    count : int
    picture : (int, int)
        Width and height of one frame.
    fps : float

    Returns
    -------
    dict
    """
    columns, rows = sprite_layout(count)
    w, h = picture
    frames = {}
    for i, duration in enumerate(frame_durations(count, fps)):
        frames[frame_name(i, count, "png")] = {
            "frame": {"x": (i % columns) * w, "y": (i // columns) * h, "w": w, "h": h},
            "rotated": False,
            "trimmed": False,
            "spriteSourceSize": {"x": 0, "y": 0, "w": w, "h": h},
            "sourceSize": {"w": w, "h": h},
            "duration": duration,
        }
    meta = {"app": SPRITE_APP, "version": SPRITE_FORMAT_VERSION, "image": image_name, "format": "RGBA8888",
            "size": {"w": columns * w, "h": rows * h}, "scale": "1"}
    return {"frames": frames, "meta": meta}


def write_sprite_sheet(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    """Write the atlas ``target`` (PNG) and its JSON (``target`` with ``.json``); ``job.frames`` pictures."""
    from PIL import Image

    count = int(job.frames)
    columns, rows = sprite_layout(count)
    atlas = None
    for i, image in enumerate(images):
        if atlas is None:
            w, h = image.size
            atlas = Image.new("RGBA", (columns * w, rows * h), (0, 0, 0, 0))
        atlas.paste(image.convert("RGBA"), ((i % columns) * w, (i // columns) * h))
        steps.step()
    if atlas is None:
        raise WriteError(f"{display_path(target)}: no frames to write")
    document = sprite_json(target.name, count, (w, h), job.fps)
    with atomic_file(target) as png, atomic_file(sprite_json_path(target)) as data:
        atlas.save(png, format="PNG", compress_level=PNG_COMPRESSION)
        with open(data, "w", encoding="utf-8") as fh:
            json.dump(document, fh, indent=1)

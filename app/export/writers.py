"""The output formats' writers: GIF, animated PNG, PNG frames, OBJ frames, keyframe text, JSON; the videos
(MP4, WebM) are in :mod:`.video`, the sprite sheet in :mod:`.sprites`.

Each ``write_FORMAT(target, items, job, steps)`` consumes the frames (images
for the picture formats, ``(t, X)`` pairs for the others) one at a time,
calls ``steps.step()`` after each, and writes under a temporary name that is
renamed into place only when complete (:mod:`app.atomic`).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np

from ...core import ObjFrames, write_pose
from ..atomic import atomic_dir, atomic_file
from .frames_io import PNG_COMPRESSION, Steps, frame_durations, frame_name, gif_delays, opaque
from .job import ExportJob
from .sprites import write_sprite_sheet
from .video import MP4_CRF, check_mp4, write_mp4, write_webm

if TYPE_CHECKING:
    from PIL import Image

__all__ = ["WRITERS", "MP4_CRF", "PNG_COMPRESSION", "check_mp4", "frame_name", "gif_delays"]


def _write_gif(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    frames = []
    for image in images:
        frames.append(_gif_frame(image))
        steps.step()
    extra = {"transparency": GIF_CLEAR, "disposal": 2} if "transparency" in frames[0].info else {}
    with atomic_file(target) as tmp:
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                       duration=gif_delays(len(frames), job.fps), loop=0, **extra)


#: Palette index of the transparent pixels of a GIF made from RGBA frames.
GIF_CLEAR = 255


def _gif_frame(image: Image.Image) -> Image.Image:
    """A palette frame: RGB quantized to 256 colors; RGBA to 255 over white, pixels under half alpha clear
    (a GIF pixel is opaque or transparent)."""
    from PIL import Image

    if image.mode != "RGBA":
        return image.quantize(256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    frame = opaque(image).quantize(GIF_CLEAR, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    index = np.asarray(frame).copy()
    index[np.asarray(image)[..., 3] < 128] = GIF_CLEAR
    clear = Image.fromarray(index, "P")
    palette = cast("list[int]", frame.getpalette())[: 3 * GIF_CLEAR]  # a "P" image has one
    clear.putpalette(palette + [255, 255, 255] * (256 - len(palette) // 3))
    clear.info["transparency"] = GIF_CLEAR
    return clear


def _write_apng(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    """An animated PNG: RGBA frames on a transparent background, each shown for its whole milliseconds
    (:func:`.frames_io.frame_durations`: accumulated, no drift), looping."""
    frames = []
    for image in images:
        frames.append(image.convert("RGBA"))
        steps.step()
    with atomic_file(target) as tmp:
        frames[0].save(tmp, format="PNG", save_all=True, append_images=frames[1:], loop=0,
                       duration=frame_durations(len(frames), job.fps), disposal=1, blend=0,
                       compress_level=PNG_COMPRESSION)


def _write_pngs(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    with atomic_dir(target) as tmp:
        for i, image in enumerate(images):
            image.save(tmp / frame_name(i, job.frames, "png"), format="PNG", compress_level=PNG_COMPRESSION)
            steps.step()


def _write_objs(target: Path, frames: Iterable[tuple[float, np.ndarray]], job: ExportJob, steps: Steps) -> None:
    objs = ObjFrames(job.mesh.faces, job.mesh.n_vertices, uv=job.mesh.uv)  # frames keep the texture coordinates
    with atomic_dir(target) as tmp:
        for i, (t, X) in enumerate(frames):
            objs.write(tmp / frame_name(i, job.frames, "obj"), X,
                       comments=f"shapeinterp {job.method} frame {i} of {job.frames}, t = {t!r}")
            steps.step()


def _write_txts(target: Path, frames: Iterable[tuple[float, np.ndarray]], job: ExportJob, steps: Steps) -> None:
    with atomic_dir(target) as tmp:
        for i, (t, X) in enumerate(frames):
            write_pose(tmp / frame_name(i, job.frames, "txt"), X)
            steps.step()


def _write_json(target: Path, frames: Iterable[tuple[float, np.ndarray]], job: ExportJob, steps: Steps) -> None:
    records = []
    for t, X in frames:
        records.append({"t": t, "vertices": X.tolist()})
        steps.step()
    document = {
        "format": "shapeinterp-frames",
        "version": 1,
        "method": job.method,
        "anchor": job.anchor if job.method == "arap" else None,
        "weights": job.weights if job.method == "arap" else None,
        "faces": job.mesh.faces.tolist(),
        "frames": records,
    }
    if target.parent.exists():
        with atomic_file(target) as tmp:
            _dump_json(document, tmp)
    else:
        with atomic_dir(target.parent) as tmp:
            _dump_json(document, tmp / target.name)


def _dump_json(document: object, path: Path) -> None:
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(document, fh, separators=(",", ":"))


WRITERS = {
    "gif": _write_gif,
    "mp4": write_mp4,
    "apng": _write_apng,
    "webm": write_webm,
    "sprites": write_sprite_sheet,
    "png": _write_pngs,
    "obj": _write_objs,
    "txt": _write_txts,
    "json": _write_json,
}

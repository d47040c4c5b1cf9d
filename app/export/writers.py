"""The six output formats' writers: GIF, MP4, PNG frames, OBJ frames, keyframe text, JSON.

Each ``write_FORMAT(target, items, job, steps)`` consumes the frames (images
for the picture formats, ``(t, X)`` pairs for the others) one at a time,
calls ``steps.step()`` after each, and writes under a temporary name that is
renamed into place only when complete (:mod:`app.atomic`).
"""

from __future__ import annotations

import contextlib
import json
import os
import struct
import subprocess
import tempfile
from collections.abc import Iterable
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn, Protocol, cast

import numpy as np

from ...core import ObjFrames, display_path, write_pose
from ..atomic import WriteError, atomic_dir, atomic_file
from ..signals import signal_name
from .job import ExportJob

if TYPE_CHECKING:
    from PIL import Image

__all__ = ["WRITERS", "MP4_CRF", "check_mp4", "frame_name", "gif_delays"]


class Steps(Protocol):
    """The export's progress counter (``app.export.run``): a step after each frame, cancellation checks."""

    def step(self) -> None:
        """Count one frame done (and raise if the export was cancelled)."""

    def check(self) -> None:
        """Raise if the export was cancelled."""

#: x264's constant rate factor of MP4s (0 best to 51 worst; imageio-ffmpeg's quality 8 of 10).
MP4_CRF = 10


def _write_gif(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    frames = []
    for image in images:
        frames.append(_gif_frame(image))
        steps.step()
    extra = {"transparency": GIF_CLEAR, "disposal": 2} if "transparency" in frames[0].info else {}
    with atomic_file(target) as tmp:
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                       duration=gif_delays(len(frames), job.fps), loop=0, **extra)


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
    starts = [round(k * 100.0 / float(fps)) for k in range(count + 1)]
    return [10 * max(b - a, 1) for a, b in zip(starts, starts[1:])]


#: Palette index of the transparent pixels of a GIF made from RGBA frames.
GIF_CLEAR = 255


def _gif_frame(image: Image.Image) -> Image.Image:
    """A palette frame: RGB quantized to 256 colors; RGBA to 255 over white, pixels under half alpha clear
    (a GIF pixel is opaque or transparent)."""
    from PIL import Image

    if image.mode != "RGBA":
        return image.quantize(256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    frame = _opaque(image).quantize(GIF_CLEAR, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    index = np.asarray(frame).copy()
    index[np.asarray(image)[..., 3] < 128] = GIF_CLEAR
    clear = Image.fromarray(index, "P")
    palette = cast("list[int]", frame.getpalette())[: 3 * GIF_CLEAR]  # a "P" image has one
    clear.putpalette(palette + [255, 255, 255] * (256 - len(palette) // 3))
    clear.info["transparency"] = GIF_CLEAR
    return clear


def _opaque(image: Image.Image) -> Image.Image:
    """An RGBA picture over white, as RGB (formats without transparency); other pictures as they are."""
    if image.mode != "RGBA":
        return image
    from PIL import Image

    white = Image.new("RGBA", image.size, (255, 255, 255, 255))
    return Image.alpha_composite(white, image).convert("RGB")


def _write_mp4(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    with atomic_file(target) as tmp:
        encoder = None
        try:
            for image in images:
                image = _even(_opaque(image))
                if encoder is None:
                    encoder = _Encoder(tmp, target, image.size, job.fps)
                encoder.send(image.tobytes())
                steps.step()
            if encoder is None:
                raise WriteError(f"{display_path(target)}: no frames to write")
            encoder.finish()
        finally:
            if encoder is not None:
                encoder.stop()
        check_mp4(tmp, encoder.frames, target)


class _Encoder:
    """ffmpeg (from imageio-ffmpeg) encoding RGB frames from a pipe to H.264 in an MP4.

    Started with :class:`subprocess.Popen` without ``preexec_fn``, so
    CPython starts it with vfork/exec and runs no Python code in a forked
    child (a fork while other threads run can deadlock or fail). Its exit
    status is checked; its error output goes to a temporary file (no pipe
    to drain) and the last line of it is the message of a failure.
    """

    def __init__(self, path: str | os.PathLike[str], target: Path, size: tuple[int, int], fps: float) -> None:
        import imageio_ffmpeg

        self.target, self.frames = target, 0
        rate = Fraction(float(fps)).limit_denominator()
        command = [
            imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-f", "rawvideo", "-vcodec", "rawvideo", "-s", f"{size[0]}x{size[1]}",
            "-pix_fmt", "rgb24", "-r", str(rate), "-i", "-", "-an", "-vcodec", "libx264", "-pix_fmt", "yuv420p",
            "-crf", str(MP4_CRF), "-v", "error", "-nostats", str(path),
        ]
        self._log = tempfile.TemporaryFile()
        try:
            self._process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                                             stderr=self._log, close_fds=True)
        except BaseException:
            self._log.close()
            raise

    def send(self, frame: bytes) -> None:
        """Encode one frame (raw RGB bytes)."""
        try:
            self._process.stdin.write(frame)  # type: ignore[union-attr]  # stdin=PIPE
        except OSError:  # ffmpeg stopped reading: it failed
            self._failed()
        self.frames += 1

    def finish(self) -> None:
        """End the input and wait for ffmpeg; raise :class:`WriteError` unless it succeeded."""
        try:
            self._process.stdin.close()  # type: ignore[union-attr]  # stdin=PIPE
        except OSError:
            self._failed()
        if self._process.wait() != 0:
            self._failed()

    def _failed(self) -> NoReturn:
        code = self._stop()
        self._log.seek(0)
        lines = [line.strip() for line in self._log.read().decode("utf-8", "replace").splitlines() if line.strip()]
        if lines:
            reason = lines[-1]
        elif code < 0:
            reason = f"killed by {signal_name(-code)}"
        else:
            reason = f"exit status {code}"
        raise WriteError(f"{display_path(self.target)}: the MP4 encoder (ffmpeg) failed: {reason}")

    def _stop(self) -> int:
        process = self._process
        if process.poll() is None:
            with contextlib.suppress(OSError):
                process.kill()
        with contextlib.suppress(OSError):
            process.stdin.close()  # type: ignore[union-attr]  # stdin=PIPE
        return process.wait()

    def stop(self) -> None:
        """Make sure ffmpeg has ended (killed if still running) and its files are closed."""
        self._stop()
        self._log.close()


def check_mp4(path: str | os.PathLike[str], frames: int, target: Path) -> None:
    """Check that an MP4 file is complete: its boxes fill the file, the ``moov`` index is there, every frame too.

    Parameters
    ----------
    path : pathlib.Path
        The file to check.
    frames : int
        The number of frames it must hold.
    target : pathlib.Path
        The name for the message.

    Raises
    ------
    app.atomic.WriteError
    """
    boxes = _mp4_boxes(path)
    if boxes is None or b"moov" not in boxes or b"mdat" not in boxes:
        raise WriteError(f"{display_path(target)}: the MP4 written is incomplete (no moov atom or a cut-off box)")
    count = _mp4_sample_count(path, boxes[b"moov"])
    if count != frames:
        raise WriteError(f"{display_path(target)}: the MP4 written has {count} frames, expected {frames}")


def _mp4_boxes(path: str | os.PathLike[str], start: int = 0,
               end: int | None = None) -> dict[bytes, tuple[int, int]] | None:
    """``{type: (offset of the content, end)}`` of the boxes in ``path[start:end]``; None if they do not fill it."""
    if end is None:
        end = os.path.getsize(path)
    boxes: dict[bytes, tuple[int, int]] = {}
    position = start
    with open(path, "rb") as fh:
        while position < end:
            fh.seek(position)
            header = fh.read(16)
            if len(header) < 8:
                return None
            size, kind = struct.unpack(">I4s", header[:8])
            content = position + 8
            if size == 1 and len(header) == 16:
                size, content = struct.unpack(">Q", header[8:16])[0], position + 16
            elif size == 0:
                size = end - position
            if size < content - position or position + size > end:
                return None
            boxes.setdefault(kind, (content, position + size))
            position += size
    return boxes


def _mp4_sample_count(path: str | os.PathLike[str], box: tuple[int, int]) -> int | None:
    """The sample (frame) count of the first track of a ``moov`` box, or None."""
    for kind in (b"trak", b"mdia", b"minf", b"stbl", b"stsz"):
        inner = _mp4_boxes(path, *box)
        if inner is None or kind not in inner:
            return None
        box = inner[kind]
    with open(path, "rb") as fh:
        fh.seek(box[0] + 8)  # version and flags, sample size
        data = fh.read(4)
    return struct.unpack(">I", data)[0] if len(data) == 4 else None


def _even(image: Image.Image) -> Image.Image:
    """Pad an image to even width and height (required by yuv420p)."""
    w, h = image.size
    if w % 2 == 0 and h % 2 == 0:
        return image
    from PIL import Image

    padded = Image.new("RGB", (w + w % 2, h + h % 2), (255, 255, 255))
    padded.paste(image, (0, 0))
    return padded


def frame_name(i: int, frames: int, suffix: str) -> str:
    return f"frame_{i:0{max(4, len(str(frames - 1)))}d}.{suffix}"


def _write_pngs(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    with atomic_dir(target) as tmp:
        for i, image in enumerate(images):
            image.save(tmp / frame_name(i, job.frames, "png"), format="PNG", compress_level=3)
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
    "mp4": _write_mp4,
    "png": _write_pngs,
    "obj": _write_objs,
    "txt": _write_txts,
    "json": _write_json,
}

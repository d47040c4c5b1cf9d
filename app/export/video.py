"""Video files written by the ffmpeg of the ``imageio-ffmpeg`` wheel: MP4 (H.264) and WebM (VP9 with alpha).

Frames are piped raw to ffmpeg (:class:`Encoder`) as they are drawn, under
a temporary name (:mod:`app.atomic`); the finished file is checked before
it is moved into place: an MP4's boxes and frame count (:func:`check_mp4`),
a WebM's EBML header and its alpha (VP9 ``yuva420p``: the mesh on a
transparent background).
"""

from __future__ import annotations

import contextlib
import os
import struct
import subprocess
import tempfile
from collections.abc import Iterable
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from ...core import display_path
from ..atomic import WriteError, atomic_file
from ..signals import signal_name
from .frames_io import Steps, opaque
from .job import ExportJob

if TYPE_CHECKING:
    from PIL import Image

__all__ = ["Encoder", "CODECS", "MP4_CRF", "WEBM_CRF", "check_mp4", "check_webm", "write_mp4", "write_webm"]

#: x264's constant rate factor of MP4s (0 best to 51 worst; imageio-ffmpeg's quality 8 of 10).
MP4_CRF = 10
#: libvpx-vp9's constant quality of WebMs (0 best to 63 worst; 15 to 35 is the range its guide advises).
WEBM_CRF = 24
#: libvpx-vp9's speed (0 slowest to 8): 4 is several times faster than its default (1) and about as good at this CRF.
WEBM_SPEED = 4
#: Per format: the raw pixels sent, and ffmpeg's codec options.
CODECS = {
    "mp4": ("rgb24", ("-vcodec", "libx264", "-pix_fmt", "yuv420p", "-crf", str(MP4_CRF))),
    "webm": ("rgba", ("-vcodec", "libvpx-vp9", "-pix_fmt", "yuva420p", "-crf", str(WEBM_CRF), "-b:v", "0",
                      "-deadline", "good", "-cpu-used", str(WEBM_SPEED), "-row-mt", "1", "-auto-alt-ref", "0")),
}
#: How messages name each format.
NAMES = {"mp4": "MP4", "webm": "WebM"}
#: The first bytes of a Matroska / WebM file (its EBML header's ID).
EBML_MAGIC = b"\x1a\x45\xdf\xa3"


def write_mp4(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    """An H.264 MP4 of the pictures, over white (yuv420p has no alpha)."""
    _encode(target, (opaque(image) for image in images), job, steps, "mp4")


def write_webm(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps) -> None:
    """A VP9 WebM of the pictures with their alpha (transparent where no mesh is)."""
    _encode(target, (image.convert("RGBA") for image in images), job, steps, "webm")


def _encode(target: Path, images: Iterable[Image.Image], job: ExportJob, steps: Steps, kind: str) -> None:
    with atomic_file(target) as tmp:
        encoder = None
        try:
            for image in images:
                image = even(image)
                if encoder is None:
                    encoder = Encoder(tmp, target, image.size, job.fps, kind)
                encoder.send(image.tobytes())
                steps.step()
            if encoder is None:
                raise WriteError(f"{display_path(target)}: no frames to write")
            encoder.finish()
        finally:
            if encoder is not None:
                encoder.stop()
        if kind == "mp4":
            check_mp4(tmp, encoder.frames, target)
        else:
            check_webm(tmp, target)


class Encoder:
    """ffmpeg (from imageio-ffmpeg) encoding raw frames from a pipe: H.264 in an MP4, VP9 with alpha in a WebM.

    Started with :class:`subprocess.Popen` without ``preexec_fn``, so
    CPython starts it with vfork/exec and runs no Python code in a forked
    child (a fork while other threads run can deadlock or fail). Its exit
    status is checked; its error output goes to a temporary file (no pipe
    to drain) and the last line of it is the message of a failure.
    """

    def __init__(self, path: str | os.PathLike[str], target: Path, size: tuple[int, int], fps: float,
                 kind: str = "mp4") -> None:
        import imageio_ffmpeg

        self.target, self.frames, self.kind = target, 0, kind
        rate = Fraction(float(fps)).limit_denominator()
        source, codec = CODECS[kind]
        command = [
            imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-f", "rawvideo", "-vcodec", "rawvideo",
            "-s", f"{size[0]}x{size[1]}",
            "-pix_fmt", source, "-r", str(rate), "-i", "-", "-an", *codec, "-v", "error", "-nostats", str(path),
        ]
        self._log = tempfile.TemporaryFile()
        try:
            self._process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                                             stderr=self._log, close_fds=True)
        except BaseException:
            self._log.close()
            raise

    def send(self, frame: bytes) -> None:
        """Encode one frame (raw bytes, RGB or RGBA as ``CODECS`` says)."""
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
        raise WriteError(f"{display_path(self.target)}: the {NAMES[self.kind]} encoder (ffmpeg) failed: {reason}")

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


def check_webm(path: str | os.PathLike[str], target: Path) -> None:
    """Check that a WebM file was written: it starts with the EBML header of a Matroska file.

    Raises
    ------
    app.atomic.WriteError
    """
    with open(path, "rb") as fh:
        start = fh.read(4)
    if start != EBML_MAGIC:
        raise WriteError(f"{display_path(target)}: the WebM written is not a Matroska file (no EBML header)")


def even(image: Image.Image) -> Image.Image:
    """Pad an image to even width and height (required by yuv420p and yuva420p): white, or transparent."""
    w, h = image.size
    if w % 2 == 0 and h % 2 == 0:
        return image
    from PIL import Image

    padded = Image.new(image.mode, (w + w % 2, h + h % 2), (0, 0, 0, 0) if image.mode == "RGBA" else (255, 255, 255))
    padded.paste(image, (0, 0))
    return padded

"""The six output formats' writers: GIF, MP4, PNG frames, OBJ frames, keyframe text, JSON.

Each ``write_FORMAT(target, items, job, steps)`` consumes the frames (images
for the picture formats, ``(t, X)`` pairs for the others) one at a time,
calls ``steps.step()`` after each, and writes under a temporary name that is
renamed into place only when complete (:mod:`app.atomic`).
"""

from __future__ import annotations

import json

from ...core import ObjFrames, write_pose
from ..atomic import atomic_dir, atomic_file

__all__ = ["WRITERS", "frame_name"]


def _write_gif(target, images, job, steps):
    from PIL import Image

    frames = []
    for image in images:
        frames.append(image.quantize(256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE))
        steps.step()
    duration = max(int(round(1000.0 / float(job.fps))), 10)
    with atomic_file(target) as tmp:
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:], duration=duration, loop=0)


def _write_mp4(target, images, job, steps):
    import imageio_ffmpeg

    writer = None
    with atomic_file(target) as tmp:
        try:
            for image in images:
                image = _even(image)
                if writer is None:
                    writer = imageio_ffmpeg.write_frames(
                        str(tmp), image.size, fps=float(job.fps), codec="libx264", pix_fmt_in="rgb24",
                        pix_fmt_out="yuv420p", quality=8, macro_block_size=1, ffmpeg_log_level="error",
                    )
                    writer.send(None)
                writer.send(image.tobytes())
                steps.step()
        finally:
            if writer is not None:
                writer.close()


def _even(image):
    """Pad an image to even width and height (required by yuv420p)."""
    w, h = image.size
    if w % 2 == 0 and h % 2 == 0:
        return image
    from PIL import Image

    padded = Image.new("RGB", (w + w % 2, h + h % 2), (255, 255, 255))
    padded.paste(image, (0, 0))
    return padded


def frame_name(i, frames, suffix):
    return f"frame_{i:0{max(4, len(str(frames - 1)))}d}.{suffix}"


def _write_pngs(target, images, job, steps):
    with atomic_dir(target) as tmp:
        for i, image in enumerate(images):
            image.save(tmp / frame_name(i, job.frames, "png"), format="PNG", compress_level=3)
            steps.step()


def _write_objs(target, frames, job, steps):
    objs = ObjFrames(job.mesh.faces, job.mesh.n_vertices)
    with atomic_dir(target) as tmp:
        for i, (t, X) in enumerate(frames):
            objs.write(tmp / frame_name(i, job.frames, "obj"), X,
                       comments=f"shapeinterp {job.method} frame {i} of {job.frames}, t = {t!r}")
            steps.step()


def _write_txts(target, frames, job, steps):
    with atomic_dir(target) as tmp:
        for i, (t, X) in enumerate(frames):
            write_pose(tmp / frame_name(i, job.frames, "txt"), X)
            steps.step()


def _write_json(target, frames, job, steps):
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


def _dump_json(document, path):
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

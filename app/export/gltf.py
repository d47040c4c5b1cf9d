"""The glTF 2.0 export: samples of the animation (:mod:`.sampling`) as morph targets (:mod:`.gltf_build`),
or as bones fitted to them (``--bones``, :mod:`.gltf_skin`).

``.glb`` is one binary file; ``.gltf`` is one JSON file with its buffer
embedded as a data URI (nothing beside it, so the write is one atomic file).
The time axis is the project's: scene seconds, or t from 0 to 1 for two
poses, the ``t`` that the JSON export writes for the same input, plus the
offset that makes a first key before 0 start at 0 (glTF's times cannot be
negative; ``extras.time_offset``).
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ... import __version__
from ...core import display_path
from ..atomic import WriteError, atomic_file
from ..colors import PLAIN_RGB, ColorScale, frame_extents
from .gltf_build import Contents, build_document, glb_chunks, gltf_text, srgb_to_linear
from .gltf_skin import SkinSummary, fit_skin, measure_skin, probe_times
from .job import ExportError, ExportOptionError
from ..limits import GLTF_TOLERANCE
from .sampling import Sampling, SampleLimitError, adaptive_samples, bbox_diagonal, frames_at, uniform_samples
from .sampling_bounds import easing_kinks, segment_steps

__all__ = ["GltfSummary", "write_gltf", "vertex_colors", "key_times", "MAX_GLB_BYTES"]

#: A GLB's lengths are 32-bit.
MAX_GLB_BYTES = 2 ** 32 - 1
#: Levels of the colour table the vertex colours are taken from.
COLOR_LEVELS = 256


@dataclass(frozen=True)
class GltfSummary:
    """What a glTF export wrote.

    Attributes
    ----------
    path : pathlib.Path
    samples : int
        Samples (the base mesh and one morph target per later sample).
    deviation : float
        Largest distance measured between the blend of the samples and the
        project's frames, as a fraction of the start pose's bounding-box diagonal.
    checked : int
        Times between samples where it was measured.
    uniform : bool
        The job's frame times (``--fps``) instead of adaptive samples.
    offset : float
        Added to the project's times to make the file's: non-zero when the first key is before 0, which
        glTF does not allow (its times are then shifted to start at 0).
    """

    path: Path
    samples: int
    deviation: float
    checked: int
    uniform: bool
    offset: float = 0.0

    def describe(self) -> str:
        """One line: samples, the largest deviation measured, and the time offset if there is one."""
        how = "uniform" if self.uniform else "adaptive"
        shift = f"; times shifted by {self.offset:+g} s to start at 0" if self.offset else ""
        return (f"{self.samples} samples ({how}), largest deviation {self.deviation:.3g} of the bounding-box "
                f"diagonal, measured at {self.checked} times between samples{shift}")


def key_times(job, interpolator) -> tuple[float, ...]:
    """The times that must be samples: a scene's key times, else 0 and 1."""
    if job.scene is None:
        return (0.0, 1.0)
    return tuple(float(t) for t in interpolator.times)


def write_gltf(target, interpolator, times, job, steps) -> GltfSummary | SkinSummary:
    """Sample the animation and write it as glTF.

    Parameters
    ----------
    target : pathlib.Path
        A ``.glb`` or ``.gltf`` file.
    interpolator : object
        The job's interpolator or sequence (``at``, ``distortion``).
    times : (N,) array
        The job's frame times, the samples when ``job.uniform``.
    job : app.export.ExportJob
    steps : object
        ``steps.check()`` raises if the export was cancelled.

    Returns
    -------
    GltfSummary or app.export.gltf_skin.SkinSummary
        The latter with ``job.bones``: a skin fitted to the frames instead of morph targets.

    Raises
    ------
    ExportOptionError
        A texture that cannot be embedded (naming its image).
    ExportError
        Key times that float32, glTF's time type, cannot tell apart.
    app.atomic.WriteError
        A file too large for GLB; writing failed (nothing is left behind).
    """
    keys = key_times(job, interpolator)
    scale = bbox_diagonal(job.mesh.vertices)
    evaluate = lambda ts: frames_at(interpolator, ts)  # noqa: E731
    if job.bones is not None:  # bones follow the frames at the job's frame times and the keys
        grid = _with_keys(np.asarray(times, dtype=np.float64), keys)
        sampling = Sampling(grid, evaluate(grid), 0.0, 0)
    elif job.uniform:
        grid = _with_keys(np.asarray(times, dtype=np.float64), keys)
        sampling = uniform_samples(evaluate, grid, scale, steps.check)
    else:
        sampling = _adaptive(evaluate, interpolator, keys, scale, job, steps)
    offset = -keys[0] if keys[0] < 0 else 0.0  # glTF's times start at 0 or later
    sample_times, frames = _float32_distinct(sampling.times + offset, sampling.frames,
                                             np.asarray(keys) + offset, target)
    steps.check()
    skin, fit = None, (0.0, 0.0)
    if job.bones is not None:
        skin = fit_skin(sample_times, frames, job.mesh.faces, int(job.bones))
        fit = measure_skin(skin, frames, evaluate(probe_times(sample_times)), scale, steps.check)
    png, uv = _png(job.texture, job) if job.texture is not None else (None, None)
    colors = None
    if job.color != "plain":  # over the frames a picture export would draw, not only the samples
        colors = vertex_colors(job, interpolator, times, frames_at(interpolator, times))
    contents = Contents(
        faces=job.mesh.faces, times=sample_times, frames=frames, uv=uv, png=png,
        colors=colors,
        base_color=tuple(srgb_to_linear(np.array(PLAIN_RGB) / 255.0)) + (1.0,)
        if colors is None and png is None else (1.0, 1.0, 1.0, 1.0),
        extras={"shapeinterp": _extras(job, keys, sampling, len(sample_times), offset, skin, fit)},
        name=Path(job.mesh.path).stem if getattr(job.mesh, "path", None) else "shapeinterp", skin=skin,
    )
    document, buffer = build_document(contents)
    steps.check()
    if target.suffix.lower() == ".gltf":
        pieces = [gltf_text(document, buffer).encode("utf-8")]
    else:
        pieces = glb_chunks(document, buffer)  # written in pieces: the buffer is not copied into one file image
        size = sum(len(piece) for piece in pieces)
        if size > MAX_GLB_BYTES:
            raise WriteError(f"{display_path(target)}: {size:,} bytes is more than a GLB holds "
                             f"({MAX_GLB_BYTES:,}); raise --tolerance for fewer samples")
    with atomic_file(target) as tmp:
        with open(tmp, "wb") as fh:
            for piece in pieces:
                fh.write(piece)
    if skin is not None:
        return SkinSummary(Path(target), len(sample_times), skin.bones, int(job.bones), fit[0], fit[1],
                           len(probe_times(sample_times)))
    return GltfSummary(Path(target), len(sample_times), sampling.deviation, sampling.checked, bool(job.uniform),
                       offset)


def _adaptive(evaluate, interpolator, keys, scale, job, steps):
    """Adaptive samples within the job's tolerance (:data:`app.limits.GLTF_TOLERANCE`), cut by the
    interpolator's rotations and easing kinks (:mod:`.sampling_bounds`)."""
    tolerance = float(job.tolerance)
    if tolerance not in GLTF_TOLERANCE:
        raise ExportOptionError("tolerance", f"tolerance must be in {GLTF_TOLERANCE.describe()} (a fraction of the start "
                                f"pose's bounding-box diagonal), got {tolerance:g}")
    bounds = segment_steps(interpolator, job.method) if len(keys) > 1 else None
    kinks = easing_kinks(interpolator)
    try:
        return adaptive_samples(evaluate, keys, scale, tolerance, steps.check, min_steps=bounds, kinks=kinks)
    except SampleLimitError as exc:
        raise ExportOptionError("tolerance", f"{tolerance:g} needs {exc}: raise --tolerance for fewer "
                                "samples") from None


def _with_keys(times, keys):
    """The frame times and the key times, a frame time that float32 cannot tell from a key's giving way to it."""
    key32 = np.asarray(keys, dtype=np.float32)
    apart = ~np.isin(times.astype(np.float32), key32)
    return np.union1d(times[apart], np.asarray(keys, dtype=np.float64))


def _float32_distinct(times, frames, keys, target):
    """Drop samples (never a key) whose float32 time equals the one before; the file's times are float32."""
    t32 = np.asarray(times, dtype=np.float32)
    key32 = set(np.asarray(keys, dtype=np.float32).tolist())
    keep, last = [], None
    for i, t in enumerate(t32.tolist()):
        if last is not None and t <= last:
            if t in key32:
                raise ExportError(f"{display_path(target)}: key times {float(times[i - 1])!r} and "
                                  f"{float(times[i])!r} are the same time in float32, glTF's time type")
            continue
        keep.append(i)
        last = t
    return np.asarray(times)[keep], np.asarray(frames)[keep]


def _png(texture, job) -> tuple[bytes, np.ndarray]:
    """The texture image as PNG bytes, padded to powers of two, and the texture coordinates that fit it.

    The picture is not resampled: it is put at the top left of an image whose
    sides are powers of two (what mipmaps want), the rest filled with copies
    of its last column and row (so that the smaller mipmap levels, which
    average across the edge, do not blend in transparency), and the
    coordinates are scaled onto it.

    Raises
    ------
    ExportOptionError
        Naming the image if it cannot be embedded.
    """
    from PIL import Image

    name = display_path(job.mesh.image) if getattr(job.mesh, "image", None) else "the texture image"
    uv = np.asarray(texture.uv)
    if uv.shape != (job.mesh.n_vertices, 2) or not np.isfinite(uv).all():
        raise ExportOptionError("texture", f"{name}: cannot be embedded: expected finite texture coordinates for "
                                f"each of the {job.mesh.n_vertices} vertices, got an array of shape {uv.shape}")
    buffer = io.BytesIO()
    try:
        pixels = np.ascontiguousarray(texture.image, dtype=np.uint8)
        h, w = pixels.shape[:2]
        W, H = _power_of_two(w), _power_of_two(h)
        padded = np.pad(pixels, ((0, H - h), (0, W - w), (0, 0)), mode="edge")
        Image.fromarray(padded, "RGBA").save(buffer, format="PNG")
    except (OSError, ValueError, TypeError) as exc:
        raise ExportOptionError("texture", f"{name}: cannot be embedded as PNG: {exc}") from None
    scaled = np.column_stack([uv[:, 0] * (w / W), 1.0 - (1.0 - uv[:, 1]) * (h / H)])
    return buffer.getvalue(), scaled


def _power_of_two(side: int) -> int:
    return 1 << max(int(side) - 1, 0).bit_length()


def vertex_colors(job, interpolator, times, frames) -> np.ndarray:
    """Linear RGB of each vertex: the project's colour scale at the worst distortion its triangles reach.

    The scale is fitted to the frames as the picture exports fit theirs
    (or the job's ``scale``, the app's); each triangle keeps the value
    farthest from ideal over the frames, each vertex that of the worst of
    its triangles; a vertex of a triangle that is ever inverted takes the
    inverted colour.

    Parameters
    ----------
    job : app.export.ExportJob
    interpolator : object
    times : (k,) array
        The job's frame times.
    frames : (k, n, 2) array
        The frames at them.

    Returns
    -------
    (n, 3) float64 array in [0, 1]
    """
    distortions = [interpolator.distortion(X, float(t)) for t, X in zip(times, frames)]
    if job.scale is not None and job.scale.color == job.color:
        scale = job.scale
    else:
        pairs = [frame_extents(job.color, d) for d in distortions]
        scale = ColorScale.fitted(job.color, [e for e, _ in pairs], [p for _, p in pairs])
    ideal = 0.5 if scale.kind == "log-diverging" else 0.0
    faces = np.asarray(job.mesh.faces)
    worst = np.full(len(faces), ideal)
    inverted = np.zeros(len(faces), dtype=bool)
    for d in distortions:
        u = np.nan_to_num(scale.normalize(d), nan=ideal)
        worst = np.where(np.abs(u - ideal) > np.abs(worst - ideal), u, worst)
        inverted |= np.asarray(d.inverted, dtype=bool)
    n = job.mesh.n_vertices
    key = np.abs(worst - ideal)
    vertex_key = np.full(n, -1.0)
    for corner in range(3):
        np.maximum.at(vertex_key, faces[:, corner], key)
    value = np.full(n, ideal)
    for corner in range(3):
        wins = key >= vertex_key[faces[:, corner]]
        value[faces[wins, corner]] = worst[wins]
    level = np.round(value * (COLOR_LEVELS - 1)).astype(np.int64)
    level[np.unique(faces[inverted])] = COLOR_LEVELS
    rgb = scale.table(COLOR_LEVELS)[level, :3] / 255.0
    return srgb_to_linear(rgb)


def _json_turns(turns):
    if isinstance(turns, (tuple, list, np.ndarray)):
        return [int(v) for v in turns]
    return int(turns)


def _json_anchor(anchor):
    if anchor is None or isinstance(anchor, str):
        return anchor
    if isinstance(anchor, (tuple, list, np.ndarray)):
        return [int(a) for a in anchor]
    return int(anchor)


def _extras(job, keys, sampling, samples, offset, skin=None, fit=(0.0, 0.0)) -> dict:
    """The document's metadata: version, method, anchor, key times, turns, how it was sampled, the time offset
    (and the bones' fit)."""
    bones = {} if skin is None else {"bones": skin.bones, "deviation": float(fit[0]), "rms": float(fit[1])}
    return {
        "version": __version__,
        "method": job.method,
        "anchor": _json_anchor(job.anchor) if job.method == "arap" else None,
        "weights": job.weights if job.method == "arap" else None,
        "key_times": [float(t) for t in keys],
        "time_offset": float(offset),
        "turns": _json_turns(job.turns),
        "time_unit": "seconds" if job.scene is not None else "t",
        "sampling": "uniform" if job.uniform or skin is not None else "adaptive",
        "tolerance": None if job.uniform or skin is not None else float(job.tolerance),
        "samples": int(samples),
        "deviation": float(sampling.deviation),
        **bones,
    }

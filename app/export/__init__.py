"""Exporting an interpolation: animations (GIF, MP4, APNG, WebM, PNG frames, sprite sheets) and frame files.

Shared by the command line and the GUI app: describe the export with an
:class:`ExportJob` and call :func:`export_animation`. Frame ``i`` of ``N``
is at ``t = i / (N - 1)``. Every output is written under a temporary name
beside the target and moved into place only when complete (see
:mod:`app.atomic`), so an error or a cancellation leaves nothing behind.


Formats (:data:`FORMATS`):

- ``gif``, ``mp4``: one file; MP4 is H.264 (yuv420p) written by the
  ffmpeg that comes with the ``imageio-ffmpeg`` wheel;
- ``apng``, ``webm``: one file on a transparent background: an animated
  PNG (each frame's whole milliseconds, accumulated) or VP9 with alpha
  (yuva420p), by the same ffmpeg;
- ``sprites``: one PNG atlas of every frame, transparent, and its
  TexturePacker "JSON hash" beside it (``sheet.png``, ``sheet.json``;
  :mod:`.sprites`);
- ``png``: a directory of ``frame_0000.png`` ...;
- ``obj``: a directory of ``frame_0000.obj`` ... (the mesh's faces, moved
  vertices, z = 0);
- ``txt``: a directory of keyframe files ``frame_0000.txt`` ... (``x y``
  per line, in vertex order);
- ``json``: one file ``{"faces": [[a, b, c], ...] (0-based), "frames":
  [{"t": t, "vertices": [[x, y], ...]}, ...], ...}``; an ``out`` that
  is a directory or has no ``.json`` suffix means ``out/frames.json``
  (a missing directory is created);
- ``gltf``: one glTF 2.0 file, ``.glb`` or ``.gltf`` (its buffer embedded):
  the mesh at z = 0 and its motion as morph targets, sampled adaptively
  within ``tolerance`` or, with ``uniform``, at the frame times
  (:mod:`.gltf`, :mod:`.gltf_build`, :mod:`.sampling`); a texture is
  embedded, a ``color`` other than plain becomes vertex colours.

Only the image formats use ``fps``, ``size``, ``onion`` and
``side_by_side`` (and ``color``, which glTF uses too); ``side_by_side`` draws linear (left) and ARAP (right)
whatever ``method`` says.

The job and its checks are in :mod:`.job`, the run in :mod:`.run`, the
frames computed in blocks ahead of the writer in :mod:`.blocks`, the
writers in :mod:`.writers`, :mod:`.video` and :mod:`.sprites` (glTF's in
:mod:`.gltf`).
"""

from .job import (
    DIR_FORMATS,
    FORMATS,
    FRAME_FORMATS,
    GLTF_SUFFIXES,
    IMAGE_FORMATS,
    TEXTURE_FORMATS,
    ExportCancelled,
    ExportError,
    ExportJob,
    ExportOptionError,
    format_for_path,
    frame_times,
    validate_job,
)
from .run import export_animation, make_interpolator

__all__ = [
    "FORMATS", "IMAGE_FORMATS", "FRAME_FORMATS", "DIR_FORMATS", "TEXTURE_FORMATS", "GLTF_SUFFIXES",
    "ExportJob", "ExportError", "ExportOptionError", "ExportCancelled",
    "export_animation", "format_for_path", "frame_times", "make_interpolator", "validate_job",
]

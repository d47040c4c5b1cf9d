"""Frames of an animation as a folder of OBJ files: :func:`write_frames` and its pair :func:`read_frames`.

Frame ``i`` of ``k`` is ``frame_0000.obj`` ... (four digits, more when
``k`` needs them: :func:`frame_file_name`), each one pose of the same
mesh written by :class:`core.obj.ObjFrames` (the faces and texture
coordinates formatted once), as ``shapeinterp export --format obj`` writes
them. Frames are poses, not meshes: a frame may fold, and its triangles may
have zero area.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .arraytypes import FloatArray, IntArray
from .errors import ArrayError, EmptyFileError, FaceMismatchError, InputError, VertexCountError, display_path
from .mesh import as_vertices
from .obj import parse_obj_data
from .objwrite import ObjFrames
from .textio import as_path, read_bytes, write_text

__all__ = ["read_frames", "write_frames", "frame_file_name", "FRAME_FILE"]

#: The name of a frame file: ``frame_`` and at least four digits.
FRAME_FILE = re.compile(r"frame_(\d{4,})\.obj")


def frame_file_name(i: int, count: int, suffix: str = "obj") -> str:
    """The file name of frame ``i`` of ``count``: ``frame_0007.obj`` (more digits past 10,000 frames)."""
    return f"frame_{i:0{max(4, len(str(count - 1)))}d}.{suffix}"


def write_frames(directory: str | os.PathLike[str], F: ArrayLike, frames: ArrayLike | Sequence[ArrayLike],
                 uv: ArrayLike | None = None, comments: Iterable[str] | None = None) -> list[Path]:
    """Write poses of one mesh as ``frame_0000.obj`` ... into ``directory`` (made if missing).

    Not atomic (see :func:`core.textio.write_text`); the app's export
    replaces a folder of frames whole (``app/atomic.py``).

    Parameters
    ----------
    directory : str or os.PathLike
    F : (m, 3) int array_like
        0-based faces, the same in every frame.
    frames : (k, n, 2) float64 array_like, or a sequence of (n, 2) arrays
        The poses, ``k >= 1``.
    uv : (n, 2) float64 array_like, optional
        Texture coordinates per vertex, written with every frame.
    comments : iterable of str, optional
        One header line per frame (``k`` of them); default ``frame i of k``.

    Returns
    -------
    list of pathlib.Path
        The files written, in frame order.

    Raises
    ------
    ArrayError
        Bad faces, poses or texture coordinates, no frame, or not one
        comment per frame; checked before anything is written.
    OSError
        A file cannot be written.
    """
    if isinstance(frames, np.ndarray) and frames.ndim != 3:
        raise ArrayError(f"frames must have shape (k, n, 2), got {frames.shape}")
    poses = [as_vertices(X, f"frame {i}") for i, X in enumerate(cast("Iterable[ArrayLike]", frames))]
    if not poses:
        raise ArrayError("frames must hold at least one pose, got none")
    objs = ObjFrames(F, len(poses[0]), uv=uv)
    poses = [as_vertices(X, f"frame {i}", n=objs.n) for i, X in enumerate(poses)]
    notes = [f"frame {i} of {len(poses)}" for i in range(len(poses))] if comments is None else list(comments)
    if len(notes) != len(poses):
        raise ArrayError(f"comments must have one line per frame ({len(poses)}), got {len(notes)}")
    texts = [objs.format(X, note) for X, note in zip(poses, notes)]
    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / frame_file_name(i, len(texts)) for i in range(len(texts))]
    for path, text in zip(paths, texts):
        write_text(path, text)
    return paths


def read_frames(directory: str | os.PathLike[str]) -> tuple[np.ndarray, np.ndarray]:
    """Read the ``frame_NNNN.obj`` files of a folder, as :func:`write_frames` writes them.

    Parameters
    ----------
    directory : str or os.PathLike

    Returns
    -------
    frames : (k, n, 2) float64 array
        The poses in frame order (z dropped).
    faces : (m, 3) int64 array
        0-based, the same in every frame.

    Raises
    ------
    InputError
        No frame files, a gap in their numbers, a frame with other faces
        (:class:`FaceMismatchError`) or another vertex count
        (:class:`VertexCountError`) than frame 0, or any problem of one
        file (named with its path and line).
    """
    folder = as_path(directory)
    if not os.path.isdir(folder):
        raise InputError("expected a folder of frame_0000.obj ... files", folder)
    numbered = sorted((int(m.group(1)), name) for name in os.listdir(folder) if (m := FRAME_FILE.fullmatch(name)))
    if not numbered:
        raise EmptyFileError("no frame files: expected frame_0000.obj ...", folder)
    for expected, (number, name) in enumerate(numbered):
        if number != expected:
            raise InputError(f"frame {expected} is missing (the next file is {display_path(name)})", folder)
    poses: list[FloatArray] = []
    faces: IntArray | None = None
    for _, name in numbered:
        path = os.path.join(folder, name)
        data = parse_obj_data(read_bytes(path), path)
        if faces is None:
            faces = data.faces
        elif len(data.coords) != len(poses[0]):
            raise VertexCountError(f"{len(data.coords)} vertices, but frame 0 has {len(poses[0])}", path)
        elif not np.array_equal(data.faces, faces):
            raise FaceMismatchError("the faces differ from frame 0's", path)
        poses.append(np.ascontiguousarray(data.coords[:, :2]))
    return np.stack(poses), cast("IntArray", faces)  # not None: numbered is not empty

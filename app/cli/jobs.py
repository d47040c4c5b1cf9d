"""Running a render or an export from the command line: the job, its progress bar, its texture.

Renders and exports that run longer than :data:`PROGRESS_DELAY_S` show a
progress bar (tqdm) on a terminal's stderr: frames done, rate, time left,
then the encoding of a GIF or MP4 as its own stage; nothing with
``--quiet`` or when stderr is not a terminal.
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import sys
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Literal, TextIO

from tqdm import tqdm

from ...core import Mesh, display_path
from ..export import ExportJob, export_animation
from ..limits import PROGRESS_DELAY_S
from ..loading import load_input
from ..render import Texture
from ..scenes import scene_job_input
from .arguments import EXIT_OK, PROG, UsageError

__all__ = ["Progress", "run_job", "texture", "MESH_IMAGE", "log_warnings"]

_LOG = logging.getLogger(__name__)

#: ``--texture`` given without an image: use the one the mesh names.
MESH_IMAGE = Path("<the mesh's image>")


class Progress:
    """Progress of a render or export on a terminal's stderr, drawn by tqdm.

    The frames bar (frames done, rate, time left) appears once the run has
    taken :data:`PROGRESS_DELAY_S`; the encoding of a GIF or MP4
    after the last frame is shown as its own stage. Nothing is drawn when
    ``enabled`` is false, and the bars are erased when done.

    Parameters
    ----------
    label : str
        E.g. ``"render"``.
    enabled : bool
    """

    def __init__(self, label: str, enabled: bool) -> None:
        self.label, self.enabled = label, enabled
        self._start = time.monotonic()
        self._bars: list[Any] = []  # tqdm bars

    def _elapsed(self) -> float:
        return time.monotonic() - self._start

    def __call__(self, done: int, total: int) -> None:
        """``progress(done, total)`` of :func:`app.export.export_animation`: frames done."""
        if not self.enabled:
            return
        if not self._bars:
            self._bars.append(tqdm(total=total, desc=self.label, unit="frame", file=sys.stderr, leave=False,
                                   dynamic_ncols=True, delay=max(0.0, PROGRESS_DELAY_S - self._elapsed())))
        bar = self._bars[0]
        bar.update(done - bar.n)

    def stage(self, name: str) -> None:
        """``progress.stage(name)`` of :func:`app.export.export_animation`: a stage after the frames."""
        if not self.enabled or self._elapsed() < PROGRESS_DELAY_S:
            return
        self.close()
        self._bars.append(tqdm(total=None, desc=f"{self.label}: {name}", file=sys.stderr, leave=False,
                               bar_format="{desc} (frames done, writing the file) {elapsed}"))

    def close(self) -> None:
        """Erase the bars."""
        for bar in self._bars:
            bar.close()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        self.close()
        return False


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def log_warnings(messages: Iterable[str]) -> None:
    """Log each message as a warning (``shapeinterp: warning: ...`` on stderr)."""
    for message in messages:
        _LOG.warning("%s", message)


def run_job(args: argparse.Namespace, fmt: str, label: str) -> int:
    """Render or export what ``args`` (already sorted by :func:`app.cli.dispatch.sort_inputs`) describe.

    Parameters
    ----------
    args : argparse.Namespace
    fmt : str
        The output format (``gif``, ``mp4``, ``png``, ``obj``, ``txt``, ``json``).
    label : str
        ``"render"`` or ``"export"``: the progress bar's and the log's word.

    Returns
    -------
    int
        :data:`app.cli.arguments.EXIT_OK`; failures are raised.
    """
    if args.mesh is None:  # a scene
        job, notes = scene_job_input(args, fmt)
        log_warnings(notes)
        if getattr(args, "texture", None) is not None:
            job = dataclasses.replace(job, texture=texture(args, job.mesh))
    else:
        loaded = load_input(args.mesh, args.pose, args.mirror)
        log_warnings(loaded.warnings)
        job = ExportJob(
            mesh=loaded.mesh, Q=loaded.pose.positions, out=args.out, format=fmt, method=args.method,
            anchor=args.anchor, weights=args.weights, frames=args.frames,
            fps=getattr(args, "fps", 30.0), size=getattr(args, "size", (800, 800)),
            color=getattr(args, "color", "plain"), onion=getattr(args, "onion", False),
            side_by_side=getattr(args, "side_by_side", False), turns=args.turns,
            wireframe=getattr(args, "wireframe", None), times=getattr(args, "times", None),
            texture=texture(args, loaded.mesh),
        )
    count = job.frames if job.times is None else len(job.times)
    start = time.perf_counter()
    with Progress(label, enabled=not args.quiet and _isatty(sys.stderr)) as bar:
        path = export_animation(job, progress=bar)
    elapsed = time.perf_counter() - start
    _LOG.info("%s %d frames in %.2f s (%.1f ms per frame)", label, count, elapsed, 1000 * elapsed / count)
    what = f"{count} frames" if job.times is None else f"contact sheet of {count} time{'s' * (count > 1)}"
    print(f"{PROG}: wrote {display_path(path)} ({what}, {fmt})")
    return EXIT_OK


def texture(args: argparse.Namespace, mesh: Mesh) -> Texture | None:
    """The ``--texture`` image with the mesh's texture coordinates, or None without the option."""
    path = getattr(args, "texture", None)
    if path is None:
        return None
    uv = getattr(mesh, "uv", None)
    name = mesh.path or args.mesh
    if uv is None:
        raise UsageError(f"--texture: {display_path(name) if name else 'the mesh'} has no texture coordinates "
                         "(OBJ 'vt' lines, faces 'f v/vt'); mesh the image with texture coordinates first")
    if path == MESH_IMAGE:
        if not mesh.image:
            raise UsageError(f"--texture: {display_path(name) if name else 'the mesh'} names no image (an .mtl "
                             "with map_Kd); give the image: --texture IMAGE")
        path = mesh.image
    return Texture.read(path, uv)

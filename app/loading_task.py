"""Opening a file beside the window: reading it and building its document in a worker thread.

A :class:`LoadTask` runs ``build()`` (reading the files, building the
interpolators and their factorization: everything that does not touch the
app's state) in a daemon thread, or at once for tests and scripts; the app
polls it from its loop and, once :attr:`LoadTask.done`, installs what it
built on the loop's thread (:meth:`app.state.AppState.poll_load`). A task
superseded or cancelled is only forgotten: its thread ends on its own, and
what it built is dropped. No GUI toolkit here.
"""

from __future__ import annotations

import gc
import logging
import threading
from collections.abc import Callable
from typing import Any

from ..core import ShapeInterpError, default_anchor
from .document import Document
from .loading import LoadedInput, collected_warnings
from .sequence import Sequence

__all__ = ["LoadTask", "two_pose_document", "read_texture", "WORKER_SOLVER", "solver_for"]

LOG = logging.getLogger(__name__)

#: The ARAP factorization of documents built in a worker thread: SuperLU lets the window's thread run while it
#: factors, cholespy holds Python's lock throughout, a stall of 0.16-0.25 s at 49k triangles; its solves are about
#: 2 ms a frame slower there (docs/performance.md, "Stalls").
WORKER_SOLVER = "splu-symmetric"


def solver_for(background: bool) -> str:
    """The ARAP factorization of a document built now: :data:`WORKER_SOLVER` beside the window (``background``),
    else the fastest solves (``"auto"``)."""
    return WORKER_SOLVER if background else "auto"


class LoadTask:
    """One file being opened: ``build()`` in a worker thread (or at once), its result installed by the caller.

    Parameters
    ----------
    name : str
        What is opened, for the status line (``"loading NAME..."``).
    build : callable
        ``build() -> object``; reads and builds without touching the app's state.
    install : callable
        ``install(result) -> bool``; the caller runs it on its own thread once done.
    on_done : callable, optional
        Called with no arguments in the worker once ``build`` has returned or raised.

    Attributes
    ----------
    result : object
        What ``build`` returned.
    error : BaseException or None
        What it raised instead.
    """

    def __init__(self, name: str, build: Callable[[], Any], install: Callable[[Any], bool],
                 on_done: Callable[[], object] | None = None) -> None:
        self.name = str(name)
        self.install = install
        self.result: Any = None
        self.error: BaseException | None = None
        self._build = build
        self._on_done = on_done or (lambda: None)
        self._done = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self, background: bool) -> LoadTask:
        """Build in a worker thread (``background``) or now, in the caller's thread."""
        if background:
            self._thread = threading.Thread(target=self._run, name="shapeinterp-load", daemon=True)
            self._thread.start()
        else:
            self._run()
        return self

    def _run(self) -> None:
        try:
            self.result = self._build()
            if self._thread is not None:
                gc.collect()  # the building's garbage, here: not in a frame of the window's
        except Exception as exc:  # noqa: BLE001  (every failure is the caller's to show; the old document stays)
            self.error = exc
        finally:
            self._done.set()
            self._on_done()

    @property
    def done(self) -> bool:
        """bool : ``build`` has returned or raised."""
        return self._done.is_set()

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for ``build`` at most ``timeout`` seconds; True if it is done."""
        return self._done.wait(timeout)


def two_pose_document(loaded: LoadedInput, mesh_path, pose_path, anchor=None,
                      mirror: str = "auto", solver: str = "auto") -> tuple[Document, tuple[str, ...]]:
    """A new two-key document of ``loaded`` (mesh at 0 s, pose at 1 s), and every warning of it.

    Parameters
    ----------
    loaded : app.loading.LoadedInput
    mesh_path, pose_path : str or os.PathLike
    anchor : int, "centroid", tuple of int or None
        An ARAP anchor carried over (None: the default); a pinned one makes the document unsaved.
    mirror : str
        How the pose was read (:data:`core.MIRROR_CHOICES`).
    solver : str
        The ARAP factorization (:data:`WORKER_SOLVER` in a worker thread).

    Returns
    -------
    document : app.document.Document
    warnings : tuple of str
        The files' warnings, then the interpolators' (an ill-conditioned system, a mirror-image pose).
    """
    with collected_warnings("app") as notes:
        seq = Sequence.two_pose(loaded.mesh, loaded.pose.positions, pose_path, anchor, mirror, solver)
    document = Document(seq, mesh_path, pose_path, mirror)
    if document.anchor != default_anchor(loaded.mesh.used):  # an anchor pinned before, carried over: unsaved
        document.history.mark_unsaved()
    return document, tuple(loaded.warnings) + tuple(notes)


def read_texture(document: Document) -> ShapeInterpError | None:
    """Read a document's texture now (in a worker: not in the loop's first frame); returns why it cannot be
    read, to be said when the document is shown, or None."""
    try:
        document.texture()
    except ShapeInterpError as exc:
        return exc
    return None

"""Loading a mesh and its end pose for the app and the command line alike.

Both front ends call :func:`load_input`, so they accept the same files and
show the same messages (the core's ``path:line: ...`` errors).
"""

from __future__ import annotations

import os
import threading
import warnings
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from .. import assets
from ..core import InputWarning, Mesh, MirrorWarning, Pose, load_pose, read_mesh

#: One collection of warnings at a time in the process: Python's warnings state is global (not per thread),
#: so a file loading in a worker thread and an edit in the loop's thread would take each other's warnings.
_COLLECTING = threading.RLock()

__all__ = ["LoadedInput", "collected_warnings", "worded", "default_files", "load_mesh", "load_input", "load_pose_for", "loaded_from_arrays",
           "typed_path"]


@dataclass(frozen=True)
class LoadedInput:
    """A mesh, its end pose and every warning issued while reading them.

    Attributes
    ----------
    mesh : core.Mesh
    pose : core.Pose
    warnings : tuple of str
    """

    mesh: Mesh
    pose: Pose
    warnings: tuple[str, ...]


def default_files() -> tuple[Path, Path]:
    """The bundled gingerbread man: ``(mesh_path, pose_path)``."""
    here = Path(assets.__file__).resolve().parent
    return here / "man.obj", here / "keyframe.txt"


def load_input(mesh_path: str | os.PathLike[str], pose_path: str | os.PathLike[str], mirror: str = "auto",
               interface: str = "cli") -> LoadedInput:
    """Read a mesh and an end pose, collecting warnings instead of printing.

    Parameters
    ----------
    mesh_path, pose_path : str or os.PathLike
    mirror : {"auto", "never", "flip-y", "flip-x"}
    interface : {"cli", "app"}
        Whose words the warnings' advice uses (``core.MIRROR_OPTION_WORDS``).

    Returns
    -------
    LoadedInput

    Raises
    ------
    core.InputError
        The first problem found, naming its file and line.
    """
    mesh, notes = load_mesh(mesh_path, interface)
    return load_pose_for(mesh, pose_path, mirror, interface, notes)


def load_mesh(mesh_path: str | os.PathLike[str], interface: str = "cli") -> tuple[Mesh, tuple[str, ...]]:
    """Read and check a mesh alone (the app does, before it asks for the pose).

    Parameters
    ----------
    mesh_path : str or os.PathLike
    interface : {"cli", "app"}

    Returns
    -------
    mesh : core.Mesh
    warnings : tuple of str

    Raises
    ------
    core.InputError
    """
    with collected_warnings(interface) as notes:
        mesh = read_mesh(mesh_path)
    return mesh, tuple(notes)


def load_pose_for(mesh: Mesh, pose_path: str | os.PathLike[str], mirror: str = "auto", interface: str = "cli",
                  mesh_warnings: Iterable[str] = ()) -> LoadedInput:
    """Read only a new end pose for an already loaded mesh.

    Parameters
    ----------
    mesh : core.Mesh
    pose_path : str or os.PathLike
    mirror : {"auto", "never", "flip-y", "flip-x"}
    interface : {"cli", "app"}
    mesh_warnings : tuple of str
        The mesh's own warnings (from :func:`load_mesh`), kept first.

    Returns
    -------
    LoadedInput
    """
    with collected_warnings(interface) as notes:
        pose = load_pose(pose_path, mesh, mirror)
    return LoadedInput(mesh, pose, tuple(mesh_warnings) + tuple(notes))


def typed_path(current_dir: str | os.PathLike[str], typed: str) -> Path:
    """The file a name typed into a file dialog means.

    An absolute path, or one starting with ``~``, is used as it is (after
    expanding ``~``); anything else is relative to the dialog's folder.

    Parameters
    ----------
    current_dir : str or os.PathLike
        The folder the dialog shows.
    typed : str

    Returns
    -------
    pathlib.Path
    """
    path = Path(typed).expanduser()
    return path if path.is_absolute() else Path(current_dir) / path


@contextmanager
def collected_warnings(interface: str = "cli") -> Iterator[list[str]]:
    """Collect the core's InputWarnings raised in the block instead of printing them.

    Reading files, and building interpolators (an ill-conditioned system, a
    mirror-image pose), warn this way; the front ends show the texts. The
    warnings filters are the process's, so blocks in different threads
    (a file loading beside the window) run one after the other.

    Parameters
    ----------
    interface : {"cli", "app"}
        Whose words mirror advice uses (``core.MIRROR_OPTION_WORDS``).

    Yields
    ------
    list of str
        Filled with the warnings' texts when the block ends.
    """
    notes: list[str] = []
    with _COLLECTING, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", InputWarning)
        yield notes
    notes.extend(worded(w.message, interface) for w in caught if issubclass(w.category, InputWarning))


def worded(message: Warning | str, interface: str = "cli") -> str:
    """A warning's text, mirror advice worded for ``interface``."""
    return message.worded(interface) if isinstance(message, MirrorWarning) else str(message)


def loaded_from_arrays(mesh: Mesh, Q: ArrayLike, warnings: Iterable[str] = ()) -> LoadedInput:
    """A :class:`~app.loading.LoadedInput` for arrays (tests, benchmarks).

    Parameters
    ----------
    mesh : core.Mesh
    Q : (n, 2) array_like
    warnings : tuple of str

    Returns
    -------
    app.loading.LoadedInput
    """
    pose = Pose(np.ascontiguousarray(Q, dtype=np.float64), "<array>", None, 0, ())
    return LoadedInput(mesh, pose, tuple(warnings))

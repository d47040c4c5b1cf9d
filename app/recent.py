"""The recently opened files (mesh and pose pairs, scene files), kept between sessions.

Stored as JSON in the user's configuration folder
(``$XDG_CONFIG_HOME/shapeinterp/recent.json``, else
``~/.config/shapeinterp/recent.json``), written atomically. A missing,
unreadable or malformed file means an empty list (with one logged
warning): the app never fails to start over it. No GUI toolkit here.
"""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Mapping
from pathlib import Path

from ..core.errors import display_path
from .atomic import WriteError, atomic_file

__all__ = ["RecentFiles", "RECENT_LIMIT", "default_recent_path"]

LOG = logging.getLogger(__name__)

#: Pairs kept, newest first.
RECENT_LIMIT = 8


def default_recent_path(environ: Mapping[str, str] | None = None) -> Path:
    """pathlib.Path : where the list is kept for this user."""
    env = os.environ if environ is None else environ
    base = env.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return Path(base) / "shapeinterp" / "recent.json"


class RecentFiles:
    """Mesh and pose pairs opened recently, newest first.

    Parameters
    ----------
    path : str or os.PathLike, optional
        The JSON file, read at construction; default :func:`default_recent_path`.
    limit : int
    """

    def __init__(self, path: str | os.PathLike[str] | None = None, limit: int = RECENT_LIMIT) -> None:
        self.path = Path(path) if path is not None else default_recent_path()
        self.limit = int(limit)
        self.entries = self._read()

    def _read(self) -> list[tuple[str, str]]:
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return []
        except (OSError, ValueError) as exc:
            LOG.warning("%s: recent files not read (%s); starting an empty list", display_path(self.path), exc)
            return []
        pairs = data.get("recent") if isinstance(data, dict) else None
        if not isinstance(pairs, list):
            LOG.warning("%s: recent files not read (expected an object with a \"recent\" list); "
                        "starting an empty list", display_path(self.path))
            return []
        return [(p[0], p[1]) for p in pairs
                if isinstance(p, list) and len(p) == 2 and all(isinstance(x, str) for x in p)][: self.limit]

    def add(self, mesh_path: str | os.PathLike[str], pose_path: str | os.PathLike[str]) -> list[tuple[str, str]]:
        """Put a pair first (moving it if listed) and save; a failed save is logged, not raised.

        Parameters
        ----------
        mesh_path, pose_path : str or os.PathLike
            A mesh and its end pose, or a scene file and ``""``.

        Returns
        -------
        list of (str, str)
            The entries.
        """
        pose = os.fspath(pose_path)
        pair = (os.path.abspath(os.fspath(mesh_path)), os.path.abspath(pose) if pose else "")
        self.entries = [pair] + [e for e in self.entries if e != pair][: self.limit - 1]
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with atomic_file(self.path) as tmp:
                tmp.write_text(json.dumps({"recent": [list(e) for e in self.entries]}, indent=1), encoding="utf-8")
        except (OSError, WriteError) as exc:
            LOG.warning("%s: recent files not saved: %s", display_path(self.path), exc)
        return self.entries

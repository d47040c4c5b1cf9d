"""Autosave: the document with unsaved changes, written as a scene into the user's state folder.

While the document has changes not saved, :meth:`Autosaver.poll` (called
by the app every frame, cheap when nothing is due) writes it at most every
:data:`AUTOSAVE_INTERVAL_S` seconds, and within that time of every change,
so a crash or a ``kill -9`` loses at most the last few seconds of work. The
folder is ``platformdirs.user_state_dir("shapeinterp")/autosave/PID-START``
(``XDG_STATE_HOME`` is honoured), one per running app, holding:

- ``scene.json``: the document as a scene file (its mesh named by its path),
- ``key{k}.{revision}.txt``: the poses of keys made in the app (others are
  named by their files, as a saved scene names them),
- a copy of the texture's picture, put back at recovery if the original
  has gone (the scene names the original), and
- ``autosave.json``: what it is (the document's files, when it was written).

Every file is written atomically (:mod:`app.atomic`), the scene last. A
save, or a document without changes, removes the folder; so does a clean
quit. :func:`find_recoverable` lists the folders of apps that are gone (a
crash, a kill): the next start offers to recover the newest.
"""

from __future__ import annotations

import json
import logging
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..core import ShapeInterpError, format_scene, write_pose
from .atomic import OutputError, atomic_file, owner_gone, owner_tag
from .document import Document

__all__ = ["AUTOSAVE_INTERVAL_S", "Autosaver", "Recovery", "autosave_root", "find_recoverable"]

#: Seconds between two autosaves at most: the work a crash can lose.
AUTOSAVE_INTERVAL_S = 10.0
#: The description file in an autosave folder.
INFO = "autosave.json"
#: The scene file in an autosave folder.
SCENE = "scene.json"

LOG = logging.getLogger(__name__)


def autosave_root() -> Path:
    """The folder of every app's autosave folder (in the user state directory)."""
    import platformdirs  # at first use: the app's start does not pay for it

    return Path(platformdirs.user_state_dir("shapeinterp")) / "autosave"


@dataclass(frozen=True)
class Recovery:
    """An autosave left by an app that did not quit cleanly.

    Attributes
    ----------
    folder : pathlib.Path
    scene : pathlib.Path
        Its scene file, to open.
    mesh_path, source_path : str
        The files the document was opened from (the mesh; its end pose or its scene file).
    saved_path : str or None
        The scene file the document was saved to or opened from, if any (a save then goes there).
    written : float
        When it was written (seconds since the epoch).
    keys : int
    image : str or None
        The texture's picture, where the scene names it.
    image_copy : pathlib.Path or None
        Its copy in the autosave.
    """

    folder: Path
    scene: Path
    mesh_path: str
    source_path: str
    saved_path: str | None
    written: float
    keys: int
    image: str | None = None
    image_copy: Path | None = None

    def describe(self) -> str:
        """str : e.g. ``"man.obj + keyframe.txt, 3 keys, autosaved 14:02:11"``."""
        stamp = time.strftime("%H:%M:%S", time.localtime(self.written))
        return f"{Path(self.mesh_path).name} + {Path(self.source_path).name}, {self.keys} keys, autosaved {stamp}"

    def restore_picture(self) -> str | None:
        """Put the texture's picture back where the scene names it if it has gone (from the copy kept).

        Returns
        -------
        str or None
            What was done or could not be, in words; None when nothing was needed.
        """
        if self.image is None or self.image_copy is None or Path(self.image).exists():
            return None
        try:
            Path(self.image).parent.mkdir(parents=True, exist_ok=True)
            with atomic_file(Path(self.image)) as tmp:
                shutil.copyfile(self.image_copy, tmp)
        except (OSError, OutputError) as exc:
            return f"the picture {Path(self.image).name} is gone and could not be put back: {exc}"
        return f"the picture {Path(self.image).name} was gone: put back from the autosave"

    def discard(self) -> None:
        """Delete the autosave."""
        shutil.rmtree(self.folder, ignore_errors=True)


def _read_recovery(folder: Path) -> Recovery | None:
    try:
        info = json.loads((folder / INFO).read_text(encoding="utf-8"))
        if not (folder / SCENE).is_file():
            return None
        copy = info.get("image_copy")
        return Recovery(folder, folder / SCENE, str(info["mesh_path"]), str(info["source_path"]),
                        None if info.get("saved_path") is None else str(info["saved_path"]), float(info["written"]),
                        int(info["keys"]), None if info.get("image") is None else str(info["image"]),
                        None if not copy else folder / str(copy))
    except (OSError, ValueError, KeyError, TypeError):
        return None  # half written or foreign: not offered


def find_recoverable(root: Path) -> list[Recovery]:
    """Autosaves in ``root`` of apps that are gone, newest first (those of running apps are left alone).

    Parameters
    ----------
    root : pathlib.Path
        :func:`autosave_root`, or another folder (tests).
    """
    found = []
    try:
        folders = [p for p in Path(root).iterdir() if p.is_dir()]
    except OSError:
        return []
    for folder in folders:
        pid, _, start = folder.name.partition("-")
        if not (pid.isdigit() and start.isdigit()) or not owner_gone(int(pid), int(start)):
            continue
        recovery = _read_recovery(folder)
        if recovery is not None:
            found.append(recovery)
    return sorted(found, key=lambda r: r.written, reverse=True)


class Autosaver:
    """Writes the document's unsaved changes into this app's autosave folder.

    Parameters
    ----------
    root : pathlib.Path
        Where autosave folders go (:func:`autosave_root`).
    interval : float
        Seconds between two writes at most (:data:`AUTOSAVE_INTERVAL_S`).
    clock : callable
        Monotonic seconds (tests pass a fake).

    Attributes
    ----------
    folder : pathlib.Path
        This app's autosave folder.
    error : str or None
        Why the last write failed (a full disk...), until one succeeds.
    writes : int
        Autosaves written.
    """

    def __init__(self, root: Path, interval: float = AUTOSAVE_INTERVAL_S,
                 clock: Callable[[], float] = time.monotonic):
        self.folder = Path(root) / owner_tag()
        self.interval = float(interval)
        self.clock = clock
        self.error: str | None = None
        self.writes = 0
        self._written: tuple[Document, int] | None = None  # the document and revision on disk
        self._last = -float("inf")  # clock of the last write (or failed try)
        self._texture: tuple[str, str] | None = None  # (source image, copy's name)

    def poll(self, document: Document) -> bool:
        """Write the document if it has unsaved changes not on disk and the interval has passed; remove the
        autosave once it has none. Returns True if it wrote."""
        if not document.modified:
            self.discard()
            return False
        now = self.clock()
        written = self._written
        if (written is not None and written[0] is document and written[1] == document.revision) \
                or now - self._last < self.interval:
            return False
        self._last = now
        try:
            self._write(document)
        except (OSError, OutputError, ShapeInterpError) as exc:
            if self.error is None:
                LOG.error("autosave failed: %s", exc)
            self.error = str(exc)
            return False
        self.error = None
        self._written = (document, document.revision)
        self.writes += 1
        LOG.debug("autosaved revision %d to %s", document.revision, self.folder)
        return True

    def due_in(self, document: Document) -> float | None:
        """Seconds until :meth:`poll` would write ``document`` (0: now), or None if it would not (the
        app's loop sleeps until then at most while nothing else happens)."""
        written = self._written
        if not document.modified or (written is not None and written[0] is document
                                     and written[1] == document.revision):
            return None
        return max(self._last + self.interval - self.clock(), 0.0)

    def _write(self, document: Document) -> None:
        folder = self.folder
        folder.mkdir(parents=True, exist_ok=True)
        seq, scene_path = document.seq, folder / SCENE
        poses = {}
        for k in document.unsaved_keys():
            poses[k] = folder / f"key{k}.{document.revision}.txt"
            if not poses[k].exists():
                with atomic_file(poses[k]) as tmp:
                    write_pose(tmp, seq.keys[k].pose, comments=f"key {k}, autosaved")
        scene = document.scene(scene_path, poses)  # names the picture where it is; a copy is kept beside
        copy = self._copy_texture(document)
        info = {"mesh_path": document.mesh_path, "source_path": document.source_path, "saved_path": document.path,
                "written": time.time(), "keys": len(seq.keys), "revision": document.revision,
                "image": document.mesh.image if copy is not None else None,
                "image_copy": None if copy is None else copy.name}
        with atomic_file(scene_path) as tmp:
            tmp.write_text(format_scene(scene, scene_path), encoding="utf-8")
        with atomic_file(folder / INFO) as tmp:
            tmp.write_text(json.dumps(info, indent=1), encoding="utf-8")
        keep = {p.name for p in poses.values()} | {SCENE, INFO} | ({copy.name} if copy is not None else set())
        for old in folder.iterdir():
            if old.name not in keep and not old.name.startswith("."):
                old.unlink(missing_ok=True)

    def _copy_texture(self, document: Document) -> Path | None:
        """A copy of the texture's picture beside the scene (once per picture), or None: no texture, or its
        picture cannot be read (moved, deleted: the scene and the poses are autosaved all the same)."""
        image = document.mesh.image
        if not image or document.mesh.uv is None:
            return None
        source = Path(image)
        copy = self.folder / f"texture{source.suffix.lower()}"
        if self._texture != (str(source), copy.name) or not copy.exists():
            try:
                with atomic_file(copy) as tmp:
                    shutil.copyfile(source, tmp)
            except (OSError, OutputError) as exc:
                if self._texture != (str(source), ""):
                    LOG.warning("autosave: the picture %s is not copied: %s", source, exc)
                self._texture = (str(source), "")
                return None
            self._texture = (str(source), copy.name)
        return copy

    def discard(self) -> None:
        """Remove this app's autosave (a save, a clean quit, no changes left)."""
        if self._written is not None or self.error is not None:  # written, or maybe partly
            shutil.rmtree(self.folder, ignore_errors=True)
        self._written, self._texture, self.error = None, None, None
        self._last = -float("inf")

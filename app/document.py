"""The document: what the user makes, changed only by commands.

A :class:`Document` holds the animation (an :class:`app.sequence.Sequence`:
the mesh with its texture coordinates and image, the keys with their poses,
times, easing and Pose mode handles, the interpolation, fps and the ARAP
anchor), the files it came from, and its :class:`app.history.History`.
Every edit is a command (:mod:`app.commands`) pushed on that history, so
undo and redo, "unsaved changes" (:attr:`Document.modified`) and the
derived frames' cache key (:attr:`Document.revision`) all come from one
place. Its file form is the scene JSON (:meth:`Document.scene`,
:mod:`core.scene`). No GUI toolkit here.
"""

from __future__ import annotations

import logging
from pathlib import Path

from ..core import ShapeInterpError
from .history import HISTORY_LIMIT, Command, History
from .render import Texture
from .sequence import Sequence

__all__ = ["Document"]

LOG = logging.getLogger(__name__)


class Document:
    """One animation being edited.

    Parameters
    ----------
    seq : app.sequence.Sequence
        The animation as opened.
    mesh_path : str or os.PathLike
        The mesh file.
    source_path : str or os.PathLike
        The file opened beside the mesh: the end pose, or the scene file.
    mirror : str
        How a two-pose document's end pose was read (:data:`core.MIRROR_CHOICES`).
    history_limit : int
        Undo steps kept.

    Attributes
    ----------
    history : app.history.History
    mesh_path, source_path : str
    mirror : str
    """

    def __init__(self, seq: Sequence, mesh_path, source_path, mirror: str = "auto",
                 history_limit: int = HISTORY_LIMIT):
        self._seq = seq
        self.mesh_path, self.source_path = str(mesh_path), str(source_path)
        self.mirror = mirror
        self.history = History(history_limit)
        self._path = seq.path  # the scene file a save goes to: the document's, never changed by undo
        self._pose_files: dict[int, tuple[object, str]] = {}  # id(pose array) -> (the array, its file), by saves
        self._texture: tuple | None = None  # (texture or None, error message or None), read once

    # ------------------------------------------------------------------ what it holds

    @property
    def seq(self) -> Sequence:
        """app.sequence.Sequence : the animation now."""
        return self._seq

    @property
    def mesh(self):
        """core.Mesh : the mesh (rest shape, texture coordinates, image)."""
        return self._seq.mesh

    @property
    def anchor(self):
        """int, "centroid" or tuple of int : the ARAP anchor."""
        return self._seq.arap.anchor

    @property
    def revision(self) -> int:
        """int : names the document's content: a new edit gives a new number, undo and redo return to old ones."""
        return self.history.state

    @property
    def modified(self) -> bool:
        """bool : changed since it was opened or saved last."""
        return self.history.modified

    @property
    def path(self) -> str | None:
        """str or None : the scene file it was read from or saved to last (where Ctrl+S saves)."""
        return self._path

    def pose_file(self, k: int) -> str | None:
        """str or None : the file holding key ``k``'s pose: the one it was read from, or written for it by a
        save (followed by the pose itself, so a key keeps its file whatever undo does); None for a pose made
        in the app and not saved, or the mesh itself."""
        key = self._seq.keys[k]
        if key.is_rest:
            return None
        if key.source is not None:
            return key.source
        written = self._pose_files.get(id(key.pose))
        return written[1] if written is not None and written[0] is key.pose else None

    def unsaved_keys(self) -> list[int]:
        """list of int : keys whose pose has no file yet: saving writes one for each."""
        return [k for k, key in enumerate(self._seq.keys) if not key.is_rest and self.pose_file(k) is None]

    def pose_files(self) -> set[str]:
        """set of str : every file a key's pose is in (a save names a new one none of these)."""
        return {f for k in range(len(self._seq.keys)) if (f := self.pose_file(k)) is not None}

    def texture(self) -> Texture | None:
        """The mesh's texture (its image through its texture coordinates), read once; None without one.

        Raises
        ------
        core.ShapeInterpError
            The first time only, if the image cannot be read (later calls return None).
        """
        if self._texture is None:
            mesh, texture, error = self.mesh, None, None
            if mesh.uv is not None and mesh.image:
                try:
                    texture = Texture.read(mesh.image, mesh.uv)
                except ShapeInterpError as exc:
                    error = exc
            self._texture = (texture, error)
            if error is not None:
                raise error
        return self._texture[0]

    # ------------------------------------------------------------------ editing

    def apply(self, command: Command) -> None:
        """Do ``command`` and make it undoable (raises what the command raises, changing nothing)."""
        self.history.push(command)
        LOG.debug("did %s", command.label)

    def undo(self) -> Command | None:
        """Take back the last edit; returns it, or None."""
        return self.history.undo()

    def redo(self) -> Command | None:
        """Apply the last undone edit again; returns it, or None."""
        return self.history.redo()

    def replace_sequence(self, seq: Sequence) -> None:
        """Make ``seq`` the animation (for commands: :mod:`app.commands`; a user edit goes through :meth:`apply`)."""
        self._seq = seq

    def set_anchor(self, anchor) -> None:
        """Pin the ARAP anchor, O(n) (for commands; raises :class:`core.AnchorError` for a bad one)."""
        self._seq.arap.set_anchor(anchor)

    # ------------------------------------------------------------------ its file

    def scene(self, path, pose_paths=None):
        """The :class:`core.Scene` of the document, to be written to ``path``.

        Parameters
        ----------
        path : str or os.PathLike
        pose_paths : dict of int to path, optional
            Files just written for keys made in the app; those written by earlier saves are named too.
        """
        known = {k: f for k, key in enumerate(self._seq.keys) if key.source is None and (f := self.pose_file(k))}
        return self._seq.scene(self.mesh_path, path, {**known, **(pose_paths or {})})

    def retarget(self, path) -> None:
        """The scene file a save goes to (None: ask for one); not an edit (a recovered document's own file)."""
        self._path = None if path is None else str(path)

    def saved_as(self, path, written) -> None:
        """The document was written to ``path`` (with pose files ``written``, key index -> path): not modified."""
        for k, file in written.items():
            pose = self._seq.keys[k].pose
            self._pose_files[id(pose)] = (pose, str(file))
        self._path = str(path)
        self.source_path = str(Path(path))
        self.history.mark_saved()

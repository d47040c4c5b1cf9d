"""The app's file actions: opening meshes, poses and scenes into a new document, saving, the texture.

A mixin of :class:`app.state.AppState`; every action keeps everything as it
was when it fails, and says why (:attr:`AppState.error` for a file that
cannot be opened, the status line for a refused action).
"""

from __future__ import annotations

import logging
from pathlib import Path

from ..core import MIRROR_CHOICES, ShapeInterpError, format_scene, load_scene, read_scene, write_pose
from ..core.mtl import mtl_path_for
from ..core.options import check_choice
from .atomic import OutputError, atomic_file
from .document import Document
from .loading import collected_warnings, load_mesh, load_pose_for
from .loading_task import read_texture, solver_for, two_pose_document
from .meshing import mesh_to_files
from .sequence import Sequence

__all__ = ["FileActions"]

LOG = logging.getLogger(__name__)


def _free_name(scene, k, taken):
    """``SCENE.key{k}.txt`` beside the scene file, or ``SCENE.key{k}-2.txt``, ... when another key's pose is
    in that file (keys move: key 1 saved before may be key 2 now)."""
    for n in range(1, 10_000):
        candidate = scene.with_name(f"{scene.stem}.key{k}{'' if n == 1 else f'-{n}'}.txt")
        if str(candidate.resolve()) not in taken:
            return candidate
    raise OutputError(f"{scene.name}: no free name for key {k}'s pose file beside it")


class FileActions:
    """Opening and saving (mixed into :class:`app.state.AppState`)."""

    def open_scene(self, path, remember=True, then=None):
        """Open a scene file (its mesh, keys, fps and interpolation) as a new document; on error keep everything.

        In the app the file is read and its document built in a worker
        thread (:meth:`app.state.AppState._load`), the document shown
        staying usable meanwhile; tests open it at once.

        Parameters
        ----------
        path : str or os.PathLike
        remember : bool
            Add it to the recent files (not an autosave being recovered).
        then : callable, optional
            Called with no arguments once it is shown (a recovered autosave's own changes).

        Returns
        -------
        bool
            True if opened (or, in the app, its loading started); otherwise
            :attr:`error` holds the message.
        """
        background, mode = self.background, self.mode

        def build():
            scene = read_scene(path)
            with collected_warnings("app") as notes:
                loaded = load_scene(scene)
                seq = Sequence.from_scene(loaded, solver=solver_for(background))
            document = Document(seq, scene.mesh, path)
            if not background:  # the rest is what the window's first frame of it would compute
                return scene, document, tuple(notes), None, None
            picture = read_texture(document) if scene.image is not None else None
            return scene, document, tuple(notes), picture, self.derived_for(document, mode, 0.0)

        def install(built):
            scene, document, notes, picture, derived = built
            document.mirror = self.mirror
            self.playback.t = 0.0
            self._install_document(document, notes, frames=document.seq.frame_count(), remember=remember,
                                   derived=derived)
            if picture is not None:
                self._notice(picture)
            elif scene.image is not None and self.texture() is not None:  # a scene naming its picture shows it
                self.display.set_color("texture")
            self.error = None
            LOG.info("opened scene %s (%d keys, %g s)", Path(path).name, len(document.seq.keys), document.seq.duration)
            if then is not None:
                then()
            return True
        return self._load(Path(path).name, build, install)

    def save_scene(self, path=None):
        """Ctrl+S: write the scene file (atomically), and a pose file for each key made in the app.

        Parameters
        ----------
        path : str or os.PathLike, optional
            Default: the file the scene was opened from or saved to last.

        Returns
        -------
        bool
            False (and the status line says why) if it could not be written.
        """
        doc = self.document
        path = path or doc.path
        if path is None:
            self.request_open("save_scene")
            return False
        path = Path(path)
        if path.suffix.lower() != ".json":  # a name typed without its extension
            path = path.with_name(path.name + ".json")
        try:
            written = {}
            taken = {str(Path(f).resolve()) for f in doc.pose_files()}
            for k in doc.unsaved_keys():
                pose_path = _free_name(path, k, taken)
                with atomic_file(pose_path) as tmp:
                    write_pose(tmp, doc.seq.keys[k].pose, comments=f"key {k} of {path.name}")
                written[k] = pose_path
                taken.add(str(pose_path.resolve()))
            with atomic_file(path) as tmp:
                tmp.write_text(format_scene(doc.scene(path, written), path), encoding="utf-8")  # paths relative to it
        except (ShapeInterpError, OSError, OutputError) as exc:
            if self._after_save is not None:  # what waited for this save does not happen
                self._after_save = None
                LOG.info("save failed: nothing done")
            return self._notice(exc)
        doc.saved_as(path, written)
        if self.recent is not None:
            self.recent.add(str(path), "")
        self.status_message = f"saved {path.name}" + (f" and {len(written)} pose file(s) beside it" if written else "")
        LOG.info("%s", self.status_message)
        self._changed()
        self.saved()  # an action that waited for this save (quit, open...) goes on
        return True

    # ------------------------------------------------------------------ texture

    def texture(self):
        """The mesh's texture (its image through its texture coordinates), or None without one.

        Read once per document; an image that cannot be read is said once in
        the status line and the mesh has no texture.

        Returns
        -------
        app.render.Texture or None
        """
        try:
            return self.document.texture()
        except ShapeInterpError as exc:
            self._notice(exc)
            return None

    def new_mesh_from_image(self, image):
        """File > New mesh from image: mesh a drawing, write it beside the image, open it textured.

        The OBJ (with texture coordinates) and its ``.mtl`` go next to the
        image as ``NAME_mesh.obj`` (``NAME_mesh2.obj``, ... if taken), so a
        scene can refer to them; the end pose is the mesh itself, ready for
        Pose mode. On any error everything stays as it was.

        Returns
        -------
        bool
        """
        image = Path(image)
        out = next(p for p in (image.with_name(f"{image.stem}_mesh{k or ''}.obj") for k in range(1000))
                   if not p.exists() and not mtl_path_for(p).exists())
        mirror, background, mode, t = self.mirror, self.background, self.mode, self.playback.t

        def build():
            with collected_warnings("app") as notes:
                mesh_to_files(image, out)
            document, warnings = self._two_pose_files(out, out, None, mirror, background)
            if not background:
                return document, warnings, tuple(notes), None, None
            return document, warnings, tuple(notes), read_texture(document), self.derived_for(document, mode, t)

        def install(built):
            document, warnings, notes, picture, derived = built
            self._install_document(document, warnings, derived=derived)
            self.error = None
            LOG.info("loaded %s", self.describe_files())
            self.warnings = tuple(dict.fromkeys((*self.warnings, *notes)))
            if picture is not None:  # said as the canvas asking for it would say it
                self._notice(picture)
            self.show_texture()
            self.status_message = f"meshed {image.name}: {self.n_faces} triangles, written to {out.name}"
            LOG.info("%s", self.status_message)
            return True
        return self._load(image.name, build, install)

    def show_texture(self):
        """T: draw the mesh's texture image on it; refused (in words) for a mesh without one."""
        if self.texture() is None:
            return self._notice_text(f"{Path(self.mesh_path).name} has no texture: mesh a drawing with "
                                     "'shapeinterp mesh IMAGE' (or File > New mesh from image)") or False
        self.display.set_color("texture")
        return True

    # ------------------------------------------------------------------ meshes and poses

    def read_mesh(self, mesh_path):
        """Read and check a mesh before its pose is asked for; shows the error if it fails.

        Parameters
        ----------
        mesh_path : str or os.PathLike

        Returns
        -------
        (core.Mesh, tuple of str) or None
            The mesh and its warnings, for :meth:`load_files`; None (and
            :attr:`error` holds the message) if it cannot be used.
        """
        try:
            return load_mesh(mesh_path, interface="app")
        except (ShapeInterpError, OSError) as exc:
            self._fail(exc)
            return None

    def load_files(self, mesh_path, pose_path, mesh=None):
        """Load a new mesh and end pose as a new document; on any error keep everything as it was.

        In the app they are read and the document built in a worker thread
        (:meth:`app.state.AppState._load`); tests load them at once.

        Parameters
        ----------
        mesh_path, pose_path : str or os.PathLike
        mesh : (core.Mesh, tuple of str), optional
            The mesh already read by :meth:`read_mesh` from ``mesh_path``.

        Returns
        -------
        bool
            True if loaded (or, in the app, its loading started); otherwise
            :attr:`error` holds the message.
        """
        mirror, background, mode, t = self.mirror, self.background, self.mode, self.playback.t

        def build():
            document, warnings = self._two_pose_files(mesh_path, pose_path, mesh, mirror, background)
            return document, warnings, self.derived_for(document, mode, t) if background else None

        def install(built):
            document, warnings, derived = built
            self._install_document(document, warnings, derived=derived)
            self.error = None
            LOG.info("loaded %s", self.describe_files())
            return True
        return self._load(Path(mesh_path).name, build, install)

    @staticmethod
    def _two_pose_files(mesh_path, pose_path, mesh, mirror, background):
        """The two-key document of a mesh and pose file, and its warnings (in a worker if ``background``: touches
        no state)."""
        mesh = load_mesh(mesh_path, interface="app") if mesh is None else mesh
        loaded = load_pose_for(mesh[0], pose_path, mirror, interface="app", mesh_warnings=mesh[1])
        return two_pose_document(loaded, mesh_path, pose_path, None, mirror, solver_for(background))

    def set_mirror(self, mirror):
        """Choose how the end pose's mirroring is handled, and reload the pose with it.

        Parameters
        ----------
        mirror : {"auto", "never", "flip-y", "flip-x"}
            One of :data:`core.MIRROR_CHOICES`.

        Returns
        -------
        bool
            False (and :attr:`error` says why) if the pose cannot be reloaded;
            the previous choice is kept then.
        """
        check_choice("mirror", mirror, MIRROR_CHOICES)
        if not self.seq_is_two_pose():
            return self._notice_text("a scene's keys keep the mirror choice they were read with "
                                     "(\"mirror\" per key in the scene file)") or False

        def reload():
            if self.load_pose(self.pose_path, mirror):
                LOG.info("mirror %s", mirror)
                return True
            return False
        return self._guarded("read the end pose again", reload)  # a new document: its history starts anew

    def load_pose(self, pose_path, mirror=None):
        """Load a new end pose for the current mesh; on error keep everything.

        Parameters
        ----------
        pose_path : str or os.PathLike
        mirror : str, optional
            How to read it (default: the current choice, :attr:`mirror`).

        Returns
        -------
        bool
        """
        mirror = self.mirror if mirror is None else mirror
        try:
            loaded = load_pose_for(self.mesh, pose_path, mirror, interface="app")
            if self.seq_is_two_pose():
                self._install(loaded, self.mesh_path, pose_path, anchor=self.anchor, mirror=mirror)
            elif not self._edit(f"pose of key {len(self.seq.keys)} from {Path(pose_path).name}",
                                lambda seq: seq.with_pose(len(seq.keys) - 1, loaded.pose.positions, str(pose_path),
                                                          mirror)):
                return False  # a sequence's other keys are kept: the pose replaces its last key's
        except (ShapeInterpError, OSError) as exc:
            return self._fail(exc)
        self.error = None
        LOG.info("loaded pose %s", Path(pose_path).name)
        return True

    def _fail(self, exc):
        self.error = str(exc) or type(exc).__name__
        LOG.error("%s", self.error)
        self._changed()
        return False

    def dismiss_error(self):
        """Close the error message."""
        self.error = None
        self._changed()

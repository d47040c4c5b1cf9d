"""The app's mode, messages, requests to the view, keyboard, exports and status text.

A mixin of :class:`app.state.AppState`: what the session asks of its window
(a file dialog, a fit, the export dialog, to quit) is set here as plain
flags the view reads; nothing here changes the document.
"""

from __future__ import annotations

import logging
from pathlib import Path

from ..core import METHODS
from ..core.options import check_choice
from .export import ExportCancelled, ExportJob, export_animation
from .tasks import ExportTask

__all__ = ["ViewActions", "OPEN_KINDS"]

#: File dialogs the state can ask the view for: open a mesh (then its pose), another
#: end pose, a scene, a pose to add as a key; save the scene under a name.
OPEN_KINDS = ("mesh", "pose", "scene", "key_pose", "save_scene", "save_pose", "image")

LOG = logging.getLogger(__name__)


class ViewActions:
    """Mode, messages, requests, exports, status (mixed into :class:`app.state.AppState`)."""

    # ------------------------------------------------------------------ mode

    def set_mode(self, mode, reset=True):
        """Switch interpolation mode.

        Parameters
        ----------
        mode : {"linear", "arap"}
        reset : bool
            Also reset t to 0 (what the Z and X keys do).
        """
        self.mode = check_choice("mode", mode, METHODS)
        if reset:
            self.playback.t, self.playback.direction = 0.0, 1
        LOG.info("mode %s%s", mode, ", t reset to 0" if reset else "")
        self._changed()

    def set_linear(self):
        """Z: linear mode and t = 0."""
        self.set_mode("linear")

    def set_arap(self):
        """X: ARAP mode and t = 0."""
        self.set_mode("arap")

    # ------------------------------------------------------------------ messages

    def _notice(self, exc):
        """Show a refused action's reason in the status line; returns False."""
        self._notice_text(str(exc))
        return False

    def _notice_text(self, message):
        """Show a notice in the status line (until dismissed or the next load)."""
        self.status_message = message
        LOG.warning("%s", message)
        self._changed()

    def dismiss_warnings(self):
        """Clear the warning line (the files' warnings and the last notice) until something new happens."""
        self.warnings, self.status_message = (), ""
        self._changed()

    # ------------------------------------------------------------------ overlays and requests to the view

    def toggle_help(self):
        """F1 / ?: show or hide the shortcut list."""
        self.help_visible = not self.help_visible
        self._changed()

    def close_help(self):
        """Esc: close the export dialog, else hide the shortcut list and dismiss an error; with none shown, dismiss the warnings."""
        if self.export_open:
            self.close_export()
            return
        if not (self.help_visible or self.error):
            self.dismiss_warnings()
            return
        self.help_visible = False
        self.error = None
        self._changed()

    def fit(self):
        """F: ask the view to fit the mesh to the canvas (and end a focus on a triangle)."""
        self.fit_requested = True
        self.focus_face = None
        self._changed()

    def open_export(self):
        """E: open the export dialog."""
        self.export_open = True
        LOG.info("export dialog")
        self._changed()

    def close_export(self):
        """Esc or Close: hide the export dialog (an export keeps running)."""
        if self.export_open:
            self.export_open = False
            LOG.info("export dialog closed")
            self._changed()

    def _open_dialog(self, kind):
        """Ask the view for the file dialog ``kind`` (one of :data:`OPEN_KINDS`); True."""
        self.open_requested = check_choice("kind", kind, OPEN_KINDS)
        self._changed()
        return True

    # ------------------------------------------------------------------ keys

    def key_down(self, key, typing=False):
        """A key-press event; see :meth:`app.keys.Keyboard.key_down`."""
        return self.keyboard.key_down(key, typing)

    def key_up(self, key):
        """A key release; see :meth:`app.keys.Keyboard.key_up`."""
        self.keyboard.key_up(key)

    # ------------------------------------------------------------------ export

    def undo_available(self):
        """bool : U would undo a step now: Pose mode's own first (as :meth:`undo_hint` names it), else an edit."""
        return bool(self.posing is not None and self.posing.can_undo) or self.history.can_undo

    def redo_available(self):
        """bool : Shift+U would redo a step now: Pose mode's own first, else an edit."""
        return bool(self.posing is not None and self.posing.can_redo) or self.history.can_redo

    def onion_poses(self):
        """tuple of (n, 2) arrays : the poses the onion skin outlines, every key's (the first one in the start
        colour, the others in the end colour), on the canvas and in the exports (:attr:`ExportJob.scene`'s poses)."""
        return tuple(key.pose for key in self.seq.keys)

    def export_method(self):
        """str : the method an export starts with, the one the canvas shows: ``"both"`` side by side, else the mode."""
        return "both" if self.display.side_by_side else self.mode

    def export_job(self, out, fmt, method, fps, size, onion):
        """An export of the document as the app shows it: mesh, keys, anchor, frame count, colour, the
        wireframe switched off if it is and, with ``onion``, the onion skin's ghosts the canvas draws
        (:attr:`app.display.Display.ghosts`).

        Parameters
        ----------
        out : str or os.PathLike
        fmt : str
            One of :data:`app.export.FORMATS`.
        method : {"linear", "arap", "both"}
            ``"both"`` exports linear and ARAP side by side.
        fps : float
        size : (int, int)
        onion : bool

        Returns
        -------
        app.export.ExportJob
        """
        scene = None if self.seq_is_two_pose() else self.seq.loaded_scene(self.mesh_path)
        texture = self.texture() if self.display.color == "texture" else None
        return ExportJob(mesh=self.mesh, Q=self.Q, out=Path(out), format=fmt, scene=scene, texture=texture,
                         method="arap" if method == "both" else method, anchor=self.anchor,
                         frames=self.playback.frames, fps=float(fps), size=(int(size[0]), int(size[1])),
                         color=self.display.export_color(), onion=bool(onion), side_by_side=method == "both",
                         scale=self.color_scale(), ghosts=self.display.ghosts,
                         ghost_spacing=self.display.ghost_spacing, wireframe=None if self.display.wireframe else False)

    def start_export(self, job, exporter=export_animation, cancelled_type=ExportCancelled):
        """Run an export in a worker thread.

        Parameters
        ----------
        job : app.export.ExportJob
        exporter : callable
            ``exporter(job, progress=None, cancelled=None)``; tests pass a fake.
        cancelled_type : type
            The exception ``exporter`` raises when cancelled.

        Returns
        -------
        ExportTask or None
            None if an export is already running.
        """
        if self.export_task is not None and self.export_task.running:
            return None
        self.export_task = ExportTask(job, exporter, cancelled_type).start()
        LOG.info("export started: %s", getattr(job, "out", ""))
        return self.export_task

    def poll_export(self):
        """Log the end of an export once; returns the task (or None).

        Returns
        -------
        ExportTask or None
        """
        task = self.export_task
        if task is not None and not task.running and not task.logged:
            task.logged = True
            (LOG.error if task.error else LOG.info)("%s", task.message())
            self._changed()
        return task

    def cancel_export(self):
        """Cancel the running export, if any."""
        if self.export_task is not None and self.export_task.running:
            self.export_task.cancel()
            LOG.info("export cancel requested")

    # ------------------------------------------------------------------ status

    def status_line(self, frame_ms=None):
        """str : the status bar: mesh size, mode, t, anchor, playing or paused, auto-key when on, frame time."""
        parts = [
            f"{self.n_vertices} vertices, {self.n_faces} triangles",
            self.mode_label(),
            f"{self.time_text()} (frame {self.playback.frame_index}/{self.playback.frames - 1})",
            f"anchor {self.anchor_label()}",
            (f"playing {self.playback.loop_mode} {self.playback.speed:g}x" if self.playback.playing
             else "paused"),
        ]
        if self.posing is not None:
            parts[1] = f"POSE MODE ({len(self.posing.handles)} handles, "\
                f"{len(self.posing.inverted_triangles())} inverted)"
        if self.auto_key:  # K: a pin drag keys the pose at t (as Blender's record button shows)
            parts.append("auto-key")
        if frame_ms is not None:
            parts.append(f"{frame_ms:.1f} ms/frame")
        return " | ".join(parts)

    def time_text(self):
        """str : ``"t = 0.500"`` for two poses, ``"t = 1.250 s"`` on a scene's clock."""
        return f"t = {self.time:.3f}" + ("" if self.seq_is_two_pose() else " s")

    def warning_line(self):
        """str : warnings of the files loaded and the last notice, or ''."""
        items = list(self.warnings)
        if self.status_message:
            items.append(self.status_message)
        return "; ".join(items)

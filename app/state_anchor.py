"""The app's ARAP anchor (pinned vertex, picked by a click, its path) and its inverted triangles.

A mixin of :class:`app.state.AppState`. Changing the anchor is a command on
the document (O(n), undoable); its path and the markers drawn every frame
come from the session's derived cache.
"""

from __future__ import annotations

import logging

import numpy as np

from ..core import ShapeInterpError, parse_anchor
from ..core.geometry import signed_areas
from .commands import set_anchor
from .limits import PICK_RADIUS_PX
from .picking import nearest_vertex

__all__ = ["AnchorActions", "PATH_SAMPLES"]

#: Samples per segment of the anchor's drawn path.
PATH_SAMPLES = 24

LOG = logging.getLogger(__name__)


class AnchorActions:
    """The anchor and the inverted triangles (mixed into :class:`app.state.AppState`)."""

    @property
    def anchor(self):
        """int or "centroid" : the ARAP anchor."""
        return self.document.anchor

    def set_anchor(self, anchor):
        """Pin a vertex (or the centroid) as the ARAP anchor; O(n), one undo step.

        Parameters
        ----------
        anchor : int, "centroid" or tuple of int

        Returns
        -------
        bool
            False (and :attr:`status_message` says why, in the core's words)
            for an anchor :func:`core.resolve_anchor` refuses.
        """
        try:
            command = set_anchor(self.document, anchor, f"anchor {self._anchor_words(anchor)}")
        except ShapeInterpError as exc:
            return self._notice(exc)
        if command is not None:
            self.document.apply(command)
            LOG.info("anchor %s", self.anchor_label())
            self._changed()
        return True

    def set_anchor_text(self, text):
        """Pin the anchor written as text (``"12"``, ``"centroid"``, ``"3,40"``; :func:`core.parse_anchor`).

        Returns
        -------
        bool
            False (and :attr:`status_message` says why) for text or an
            anchor the core refuses.
        """
        try:
            anchor = parse_anchor(text)
        except ShapeInterpError as exc:
            return self._notice(exc)
        return self.set_anchor(anchor)

    def set_anchor_centroid(self):
        """Pin the area-weighted centroid."""
        return self.set_anchor("centroid")

    def anchor_label(self):
        """str : e.g. ``"vertex 12"``, ``"vertices 3, 40"`` or ``"centroid"``."""
        return self._anchor_words(self.anchor)

    @staticmethod
    def _anchor_words(anchor):
        if isinstance(anchor, str):
            return anchor
        if np.ndim(anchor) == 0:
            return f"vertex {anchor}"
        return "vertices " + ", ".join(map(str, anchor))

    def pick_anchor(self, screen_xy, world_to_screen, radius_px=PICK_RADIUS_PX):
        """Pin the vertex nearest a click if it is within ``radius_px``.

        Parameters
        ----------
        screen_xy : (2,) array_like
            Click position in canvas pixels.
        world_to_screen : callable
            Maps (n, 2) world positions to (n, 2) canvas pixels.
        radius_px : float

        Returns
        -------
        int or None
            The vertex pinned, or None if every vertex is farther away.
        """
        k = nearest_vertex(world_to_screen(self.frame().X), screen_xy, radius_px, self.mesh.used)
        if k is None:
            LOG.debug("click at %s: no vertex within %g px", tuple(screen_xy), radius_px)
            return None
        self.set_anchor(k)
        return k

    def anchor_path(self):
        """Points of the anchor's path over the scene: (k, 2) float64 array, read-only.

        The pinned vertex's (the first one's, if several are pinned), or
        the area-weighted centroid of the whole mesh, sampled along every
        segment and at every key.
        """
        return self.derived.value("anchor_path", (self.document.revision, self.anchor), self._solve_anchor_path)

    def _solve_anchor_path(self):
        seq = self.seq
        samples = np.unique(np.concatenate([np.linspace(seq.start, seq.end, PATH_SAMPLES * (len(seq.keys) - 1) + 1),
                                            seq.times]))
        path = np.stack([self._anchor_point(t) for t in samples])
        path.setflags(write=False)
        return path

    def _anchor_point(self, time):
        points = self.arap.anchor_points(time)  # (components, 2)
        if self.anchor == "centroid" and len(points) > 1:  # one point for the whole mesh: area-weighted
            areas = self._component_areas()
            return areas @ points / areas.sum()
        return points[0]

    def _component_areas(self):
        """(components,) float64 array : each component's area at rest (the centroid's weights), once per mesh."""
        def areas():
            arap, F = self.arap, self.mesh.faces
            return np.bincount(arap.labels[F[:, 0]], np.abs(signed_areas(self.mesh.vertices, F)),
                               minlength=arap.n_components)
        return self.derived.value("component_areas", self.document.revision, areas)

    def anchor_position(self):
        """Where the anchor is at the current t: (2,) float64 array."""
        return self._anchor_point(self.time)

    # ------------------------------------------------------------------ inverted triangles

    def inverted_faces(self):
        """(k,) int64 array : triangles inverted in the current frame."""
        return np.flatnonzero(self.frame().distortion.inverted)

    def focus_inverted(self):
        """I: outline the next inverted triangle of the frame, and ask the view to zoom to it.

        With none at the current t, goes to the end pose (t = 1) if that
        has some. Repeated presses cycle through them.

        Returns
        -------
        int or None
            The triangle focused, or None (the status line says why).
        """
        faces = self.inverted_faces()
        if not len(faces) and self.playback.t != 1.0 and self.frame_at(self.mode, 1.0).distortion.inverted.any():
            self.playback.set_t(1.0)
            faces = self.inverted_faces()
        if not len(faces):
            self._notice_text(f"no inverted triangles in {self.mode_label()} at t = {self.playback.t:.3f} "
                              "or in the end pose")
            self.focus_face = None
            return None
        later = faces[faces > self.focus_face] if self.focus_face is not None else faces
        self.focus_face = int(later[0] if len(later) else faces[0])
        self.focus_requested = True
        self.status_message = (f"inverted triangle {self.focus_face} ({int(np.searchsorted(faces, self.focus_face)) + 1}"
                               f" of {len(faces)} at t = {self.playback.t:.3f}); I: next, F: fit")
        LOG.info("focus on inverted triangle %d", self.focus_face)
        self._changed()
        return self.focus_face

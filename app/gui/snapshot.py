"""What the GUI tests read of the running app: :func:`snapshot` (written to ``state.json`` by the test hooks).

The canvas's place and transform, the state's settings, widget and part
rectangles in window pixels, and a few measures of the frame shown.
"""

from __future__ import annotations

import hashlib

import numpy as np

import dearpygui.dearpygui as dpg

__all__ = ["snapshot", "widget_rects", "boxes", "edge_error", "EdgeErrors"]


def mesh_edges(mesh):
    """(k, 2) int64 array : the mesh's edges, each once."""
    return mesh.edge_table.edges


def edge_error(mesh, X, edges=None):
    """float : largest relative change of an edge's length from the rest mesh (tests read it).

    ``edges`` : (:func:`mesh_edges`, their rest lengths), if known.
    """
    E, rest = edges if edges is not None else (mesh_edges(mesh), None)
    if rest is None:
        rest = np.linalg.norm(mesh.vertices[E[:, 0]] - mesh.vertices[E[:, 1]], axis=1)
    now = np.linalg.norm(X[E[:, 0]] - X[E[:, 1]], axis=1)
    return float(np.max(np.abs(now / rest - 1.0)))


class EdgeErrors:
    """:func:`edge_error` of the last pose asked for, kept, with the mesh's edges (the snapshot is taken every
    frame: a pose changing every frame, playing or dragged, costs only the lengths)."""

    def __init__(self):
        self._cache = None
        self._edges = None  # (mesh, edges, rest lengths)

    def of(self, mesh, X):
        """float : :func:`edge_error` of pose X of ``mesh``, computed once per pose array."""
        if self._cache is None or self._cache[0] is not X:
            if self._edges is None or self._edges[0] is not mesh:
                E = mesh_edges(mesh)
                self._edges = (mesh, E, np.linalg.norm(mesh.vertices[E[:, 0]] - mesh.vertices[E[:, 1]], axis=1))
            self._cache = (X, edge_error(mesh, X, self._edges[1:]))
        return self._cache[1]


def snapshot(app):
    """dict : what tests read: canvas rectangle and transform, and the state."""
    st = app.state
    rect = dpg.get_item_rect_min(app.canvas.drawlist)
    return {
        "canvas_min": list(rect), "canvas_size": [app.canvas.width, app.canvas.height],
        "transform": app.canvas.transform.as_dict(), "viewport": list(app.size),
        "mode": st.mode, "t": st.playback.t, "frame": st.playback.frame_index, "frames": st.playback.frames,
        "anchor": st.anchor, "onion": st.display.onion, "color": st.display.color, "measure": st.display.measure,
        "playing": st.playback.playing, "held": st.playback.held, "loop_mode": st.playback.loop_mode, "speed": st.playback.speed,
        "error": st.error, "help": st.help_visible, "mesh": st.mesh_path, "pose": st.pose_path,
        "n_faces": st.n_faces, "title": st.title(), "warnings": st.warning_line(),
        "outline_only": app.canvas.outline_only, "rastered": app.canvas.rastered,
        "summaries": st.summaries() is not None, "loading": st.loading, "frame_ms": app.timer.mean,
        "summary_title": dpg.get_item_configuration(app.plots.summary_plot)["label"],
        "summary_points": app.plots.points_shown(), "plots": app.plots.snapshot(), "side_panel": app.panel.snapshot(),
        "widgets": widget_rects(app), "boxes": boxes(app), "file_dialog": app.files.shown(),
        "export": None if st.export_task is None else st.export_task.message(),
        "export_window": app.export.snapshot(),
        "texts": {"frames": str(dpg.get_value(app.panel.frames)), "anchor": str(dpg.get_value(app.panel.anchor_input)),
                  "export_out": str(dpg.get_value(app.export.out))},
        "modified": st.modified, "prompt": None if st.prompt is None else st.prompt.action,
        "recovery_offered": st.recovery is not None,
        "undo_enabled": st.history.can_undo, "undo_tip": st.undo_hint(), "mirror": st.mirror,
        "recent": [list(e) for e in st.recent.entries] if st.recent is not None else [],
        "keys": [[k.time, k.easing.name] for k in st.seq.keys], "selected_key": st.selected_key,
        "scene": st.document.path, "interpolation": st.seq.interpolation,
        "x_digest": hashlib.sha1(np.ascontiguousarray(st.frame().X).tobytes()).hexdigest(),
        "auto_key": st.auto_key, "selected_keys": sorted(st.selected_keys), "undo_label": st.undo_hint(),
        "key_markers": app.key_strip.marker_xs(), "easing_menu": app.key_strip.menu.snapshot(),
        "key_drag": app.strip_mouse.gestures.dragged_times(),
        "posing": st.posing is not None, "handles": [] if st.posing is None else list(map(str, st.posing.handles)),
        "pins": [] if st.posing is None else app.canvas.transform.world_to_screen(st.posing.targets).tolist(),
        "edge_error": app.edges.of(st.mesh, st.frame().X),
        "texture_shown": app.canvas.texture_shown, "wireframe": st.display.wireframe,
        "side_by_side": st.display.side_by_side, "ghosts_shown": app.canvas.ghosts_shown(),
        "focus": st.focus_face, "plot_axis": st.display.plot_axis,
        "hover": app.hover_face, "hover_text": dpg.get_value(app.panel.hover_text),
        "mouse": None if app.mouse.mouse is None else app.mouse.mouse.tolist(),
        "pointer_now": None if app.mouse.live is None else app.mouse.live.position(),  # window pixels, from GLFW
        "loop": {"asleep": app.pacer.asleep, "sleeps": app.pacer.sleeps, "wakes": app.waker.wakes,
                 "blocking": app.waker.blocking},
        "play_started": st.playback.started, "play_ended": st.playback.ended,
    }


def widget_rects(app):
    """Window-pixel centres of the widgets tests click or type into."""
    items = {"frames": app.panel.frames, "anchor": app.panel.anchor_input, "export_out": app.export.out,
             "export_format": app.export.format, "export_fps": app.export.fps,
             "export_browse": app.export.browse_button, "quit": app.panel.quit_button,
             "export_start": app.export.start_button, "export_cancel": app.export.cancel_button,
             "export_frames_note": app.export.message}
    rects = {}
    for name, item in items.items():
        if dpg.is_item_visible(item):
            (x, y), (w, h) = dpg.get_item_rect_min(item), dpg.get_item_rect_size(item)
            field = dpg.get_item_configuration(item).get("width", 0)  # the text box, not its label
            field = min(field, w) if field and field > 0 else w
            if dpg.get_item_type(item).endswith(("InputInt", "InputFloat")):
                field -= 2 * h  # nor its - and + buttons (square, as tall as the field)
            rects[name] = [x + field / 2, y + h / 2]
    return rects


def boxes(app):
    """Window-pixel boxes (x0, y0, x1, y1) of the parts a small window could cut off."""
    items = {"quit": app.panel.quit_button, "status": app.status, "warning_box": app.warning_box,
             "timeline": app.timeline, "key_strip": app.key_strip.drawlist,
             "canvas": app.canvas.drawlist, "legend": app.legend.drawlist,
             "triangle_plot": app.plots.triangle_plot, "summary_plot": app.plots.summary_plot}
    found = {}
    for name, item in items.items():
        state = dpg.get_item_state(item)
        if "rect_min" in state and "rect_size" in state:
            (x, y), (w, h) = state["rect_min"], state["rect_size"]
            found[name] = [x, y, x + w, y + h]
    return found

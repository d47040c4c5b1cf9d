"""Dialogs: open files, load errors, the shortcut overlay and the export window.

Each dialog only shows state and calls :class:`app.state.AppState`
methods; the export runs through :meth:`AppState.start_export` in a worker
thread and the window polls its progress.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import dearpygui.dearpygui as dpg

from ... import assets
from ...core import METHODS
from ..export.job import DIR_FORMATS, FILE_SUFFIXES, FORMATS, IMAGE_FORMATS
from ..export.sampling import DEFAULT_TOLERANCE
from ..keys import SHORTCUTS
from ..limits import FPS, GLTF_TOLERANCE, SIDE
from ..loading import typed_path

#: The export dialog's methods for images: one, or both side by side.
EXPORT_METHODS = (*METHODS, "both")
#: The smallest tolerance the export dialog's field takes (it must be > 0).
GLTF_TOLERANCE_MIN = GLTF_TOLERANCE.low

__all__ = ["FileDialogs", "ErrorDialog", "HelpOverlay", "ExportDialog"]

ERROR_COLOR = (255, 110, 110, 255)


def start_folder(last, current):
    """The folder a file dialog starts in.

    The folder a file was chosen in last; before any, the current file's,
    unless that is the bundled assets (the app's first start): then the
    working directory, where the user's own files are.

    Parameters
    ----------
    last : pathlib.Path or None
    current : str or os.PathLike
        The document's mesh, pose or scene file.

    Returns
    -------
    pathlib.Path
    """
    if last is not None:
        return Path(last)
    folder = Path(current).resolve().parent
    return Path.cwd() if folder == Path(assets.__file__).resolve().parent else folder


class FileDialogs:
    """Open mesh (then its pose) and open pose, with .obj / .txt filters.

    Parameters
    ----------
    state : app.state.AppState
    width, height : int
        Dialog size.
    """

    def __init__(self, state, width, height):
        self.state = state
        self.last_folder = None  # where a file was chosen last: the next dialog starts there
        self._mesh_choice = None
        self._pose_pending = 0
        self._settle = 0  # frames since a file dialog was last open
        self.mesh_dialog = self._dialog("Open mesh (.obj)", self._mesh_chosen, width, height, (".obj", ".*"))
        self.pose_dialog = self._dialog("Open end pose (.txt / .obj)", self._pose_chosen, width, height,
                                        (".txt", ".obj", ".*"))
        self.scene_dialog = self._dialog("Open scene (.json)", self._chosen(state.open_scene), width, height,
                                         (".json", ".*"))
        self.key_dialog = self._dialog("Add a key from a pose file (.txt / .obj)",
                                       self._chosen(state.add_key_from_file), width, height, (".txt", ".obj", ".*"))
        self.save_dialog = self._dialog("Save scene as (.json)", self._chosen(state.save_scene), width, height,
                                        (".json",), cancelled=state.save_dialog_cancelled)
        self.pose_save_dialog = self._dialog("Save pose as (.txt keyframe / .obj)", self._chosen(state.save_pose),
                                             width, height, (".txt", ".obj"))
        self.image_dialog = self._dialog("New mesh from image (.png / .svg)", self._chosen(state.new_mesh_from_image),
                                         width, height, (".png", ".svg", ".*"))
        self._dialogs = {"image": self.image_dialog, "save_pose": self.pose_save_dialog, "mesh": self.mesh_dialog, "pose": self.pose_dialog, "scene": self.scene_dialog,
                         "key_pose": self.key_dialog, "save_scene": self.save_dialog}

    @staticmethod
    def _dialog(label, callback, width, height, extensions, cancelled=None):
        with dpg.file_dialog(label=label, show=False, modal=True, callback=callback, width=width, height=height,
                             cancel_callback=lambda *a: cancelled and cancelled()) as tag:
            for ext in extensions:
                dpg.add_file_extension(ext)
        return tag

    def _chosen(self, action):
        """A dialog callback that calls ``action(path)`` with the chosen file."""
        def chosen(sender, app_data):
            path = self._selected(app_data)
            if path:
                self._remember(path)
                action(path)
        return chosen

    def open(self, kind):
        """Show the file dialog of ``kind`` (one of :data:`app.state.OPEN_KINDS`)."""
        if kind == "mesh":
            return self.open_mesh()
        if kind == "pose":
            return self.open_pose()
        self._mesh_choice = None
        dialog = self._dialogs[kind]
        near = self.state.document.path or self.state.mesh_path
        dpg.configure_item(dialog, default_path=self._directory(near))
        if kind == "save_scene":
            dpg.configure_item(dialog, default_filename=Path(self.state.document.path or "scene.json").stem)
        if kind == "save_pose":
            dpg.configure_item(dialog, default_filename="pose")
        dpg.show_item(dialog)

    def close(self):
        """Cancel an open file dialog (Esc)."""
        self._mesh_choice = None
        if dpg.is_item_shown(self.save_dialog):
            self.state.save_dialog_cancelled()
        for dialog in self._dialogs.values():
            dpg.configure_item(dialog, show=False)

    def visible(self):
        """bool : a file dialog is open."""
        return any(dpg.is_item_shown(d) for d in self._dialogs.values())

    def shown(self):
        """dict or None : the open dialog (its kind), its title and size in pixels."""
        for name, dialog in self._dialogs.items():
            if dpg.is_item_shown(dialog):
                config = dpg.get_item_configuration(dialog)
                return {"which": name, "label": config["label"], "size": [config["width"], config["height"]]}
        return None

    def _directory(self, path):
        """The folder a dialog starts in: the last one a file was chosen in, else that of ``path``
        (:func:`start_folder`)."""
        return str(start_folder(self.last_folder, path))

    def _remember(self, path):
        self.last_folder = Path(path).resolve().parent

    def open_mesh(self):
        """Ask for a mesh, then for its end pose; both load together."""
        self._mesh_choice = None
        dpg.configure_item(self.mesh_dialog, default_path=self._directory(self.state.mesh_path))
        dpg.show_item(self.mesh_dialog)

    def open_pose(self):
        """Ask for a new end pose of the current mesh."""
        self._mesh_choice = None
        dpg.configure_item(self.pose_dialog, default_path=self._directory(self.state.pose_path))
        dpg.show_item(self.pose_dialog)

    @staticmethod
    def _selected(app_data):
        """The chosen file: a typed absolute or ~ path as it is, else within the dialog's folder."""
        app_data = app_data or {}
        name, folder = app_data.get("file_name"), app_data.get("current_path")
        if name and folder:
            return str(typed_path(folder, name))
        selections = app_data.get("selections") or {}
        return next(iter(selections.values()), None) or app_data.get("file_path_name")

    def _mesh_chosen(self, sender, app_data):
        path = self._selected(app_data)
        if not path:
            return
        self._remember(path)
        mesh = self.state.read_mesh(path)  # a bad mesh is reported now, before a pose is asked for
        if mesh is None:
            return
        self._mesh_choice = path, mesh
        self._pose_pending = 2  # open the pose dialog two frames later, once this one has closed
        dpg.configure_item(self.pose_dialog, label=f"End pose for {Path(path).name} (.txt / .obj)",
                           default_path=self._directory(path))

    def settled(self):
        """bool : no file dialog is open or has closed in the last frames.

        A modal window opened while a file dialog is still closing is closed
        again at once by Dear PyGui, so an error message waits for this.
        """
        return self._settle == 0 and not self.visible()

    def poll(self):
        """Per frame: open the pose dialog after a mesh was chosen."""
        self._settle = 2 if self.visible() else max(self._settle - 1, 0)
        if self._pose_pending and not self.visible():
            self._pose_pending -= 1
            if not self._pose_pending:
                dpg.show_item(self.pose_dialog)

    def _pose_chosen(self, sender, app_data):
        path = self._selected(app_data)
        dpg.configure_item(self.pose_dialog, label="Open end pose (.txt / .obj)")
        if not path:
            return
        self._remember(path)
        if self._mesh_choice is not None:
            mesh_path, mesh = self._mesh_choice
            self.state.load_files(mesh_path, path, mesh=mesh)
            self._mesh_choice = None
        else:
            self.state.load_pose(path)


class ErrorDialog:
    """A modal window showing :attr:`AppState.error` (the core's message).

    Parameters
    ----------
    state : app.state.AppState
    width : int
    """

    def __init__(self, state, width):
        self.state = state
        self._shown = None
        with dpg.window(label="Could not load the file", modal=True, show=False, width=width, autosize=True,
                        no_collapse=True, on_close=lambda *a: state.dismiss_error()) as self.window:
            self.text = dpg.add_text("", wrap=width - 20, color=ERROR_COLOR)
            dpg.add_text("The previous mesh, pose, mode, time and anchor are kept.")
            dpg.add_button(label="OK", width=80, callback=lambda *a: state.dismiss_error())

    def update(self, viewport_w, viewport_h):
        """Show or hide the window to match the state."""
        error = self.state.error
        if error == self._shown:
            return
        self._shown = error
        if error is None:
            dpg.configure_item(self.window, show=False)
            return
        dpg.set_value(self.text, error)
        dpg.configure_item(self.window, show=True, pos=(viewport_w // 6, viewport_h // 3))

    @property
    def visible(self):
        """bool : the dialog is open."""
        return self._shown is not None


class HelpOverlay:
    """A window listing every keyboard shortcut (F1 or ?), fitted to the window.

    The shortcuts stand in two pairs of columns (key, action), the first
    half on the left; long texts wrap, so the list fits a 1280x720 window
    whole. The overlay opens below the menu bar, centred; it never grows
    past the window's edges (in a smaller window its content scrolls), and
    it is fitted again when the window is resized while it shows.

    Parameters
    ----------
    state : app.state.AppState
    line_h : int
        Height of one widget line: the margin kept free around the overlay
        (the top one is two, below the menu bar).
    key_wrap : int
        Width in pixels at which a key's name wraps.
    action_wrap : int
        Widest wrap of an action's text in pixels (narrower in a small window).
    """

    def __init__(self, state, line_h=23, key_wrap=150, action_wrap=420):
        self.state = state
        self.line_h, self.key_wrap, self.action_wrap = int(line_h), int(key_wrap), int(action_wrap)
        self._shown = None
        self._fitted = None
        with dpg.window(label="Keyboard shortcuts (F1 / ? / Esc to close)", show=False, autosize=True,
                        no_collapse=True, on_close=lambda *a: state.close_help()) as self.window:
            with dpg.table(header_row=True, borders_innerH=True, borders_outerV=True, borders_innerV=True,
                           policy=dpg.mvTable_SizingFixedFit, resizable=False):
                for _ in range(2):
                    dpg.add_table_column(label="key")
                    dpg.add_table_column(label="action")
                half = (len(SHORTCUTS) + 1) // 2
                self.keys, self.actions = [], []
                for row in range(half):
                    with dpg.table_row():
                        for key, _, text in SHORTCUTS[row::half]:
                            self.keys.append(dpg.add_text(key, color=(255, 220, 120, 255), wrap=self.key_wrap))
                            self.actions.append(dpg.add_text(text, wrap=self.action_wrap))

    def fit(self, viewport_w, viewport_h):
        """(x, y, max_w, max_h, action_wrap): where the overlay goes in a window of this size, and how big it may be.

        Parameters
        ----------
        viewport_w, viewport_h : int

        Returns
        -------
        tuple of int
        """
        margin = self.line_h
        top = 2 * self.line_h
        max_w = max(int(viewport_w) - 2 * margin, 4 * margin)
        max_h = max(int(viewport_h) - top - margin, 4 * margin)
        chrome = 4 * margin  # the window's and the cells' padding and borders, and a scroll bar
        wrap = max(min(self.action_wrap, (max_w - 2 * self.key_wrap - chrome) // 2), 4 * margin)
        width = min(max_w, 2 * (self.key_wrap + wrap) + chrome)
        return (max((int(viewport_w) - width) // 2, 0), top, max_w, max_h, wrap)

    def update(self, viewport_w, viewport_h):
        """Show or hide the overlay to match the state; fit it to the window while it shows."""
        wanted = self.state.help_visible
        if wanted == self._shown and (not wanted or self._fitted == (viewport_w, viewport_h)):
            return
        if wanted:
            x, y, max_w, max_h, wrap = self.fit(viewport_w, viewport_h)
            for text in self.actions:
                dpg.configure_item(text, wrap=wrap)
            dpg.configure_item(self.window, pos=(x, y), max_size=(max_w, max_h))
            self._fitted = (viewport_w, viewport_h)
        dpg.configure_item(self.window, show=wanted)
        if wanted and not self._shown:
            dpg.focus_item(self.window)
        self._shown = wanted


class ExportDialog:
    """Export window: format, output (typed or browsed), options, progress and Cancel.

    Opens below the menu bar at a fixed width (it does not change size while
    an export runs); Esc and Close hide it (:meth:`app.state.AppState.close_export`).
    Options that the chosen format does not use are hidden: fps, size,
    onion skin and "both" (side by side) exist for images only, the
    tolerance of the samples for glTF only.

    Parameters
    ----------
    state : app.state.AppState
    width : int
    line_h : int
        Height of one widget line (the dialog sits this far below the top).
    """

    def __init__(self, state, width, line_h=23):
        self.state = state
        self.width, self.line_h = int(width), int(line_h)
        with dpg.window(label="Export animation", show=False, width=self.width, autosize=False,
                        height=12 * self.line_h, no_collapse=True, no_resize=True,
                        on_close=lambda *a: state.close_export()) as self.window:
            self.format = dpg.add_combo(FORMATS, default_value="gif", label="format",
                                        callback=self._format_changed)
            with dpg.group(horizontal=True):
                self.out = dpg.add_input_text(label="output", width=self.width - 11 * self.line_h,
                                              default_value=str(Path.cwd() / "shapeinterp.gif"))
                self.browse_button = dpg.add_button(label="Browse...", callback=self._browse)
            self.method = dpg.add_combo(EXPORT_METHODS, default_value=state.export_method(), label="method")
            with dpg.group() as self.image_options:
                self.fps = dpg.add_input_float(label="fps", default_value=state.playback.fps, min_value=1,
                                               min_clamped=True, max_value=FPS.high, max_clamped=True, step=1,
                                               format="%.0f")
                self.size = dpg.add_input_intx(label="size (w, h)", size=2, default_value=(640, 640, 0, 0),
                                               min_value=SIDE.low, min_clamped=True, max_value=SIDE.high,
                                               max_clamped=True)
                self.onion = dpg.add_checkbox(label="onion skin", default_value=False)
            with dpg.group(show=False) as self.gltf_options:
                self.tolerance = dpg.add_input_float(label="tolerance (of the mesh's size)",
                                                     default_value=DEFAULT_TOLERANCE, min_value=GLTF_TOLERANCE_MIN,
                                                     min_clamped=True, step=0, format="%.4g")
            self.note = dpg.add_text("frames, anchor and colors are the app's current ones", wrap=self.width - 20)
            with dpg.group(horizontal=True):
                self.start_button = dpg.add_button(label="Export", callback=self._start)
                self.cancel_button = dpg.add_button(label="Cancel", callback=self._cancel, enabled=False)
                dpg.add_button(label="Close (Esc)", callback=lambda *a: state.close_export())
            self.progress = dpg.add_progress_bar(default_value=0.0, width=-1, overlay="")
            self.message = dpg.add_text("", wrap=self.width - 20)
        with dpg.file_dialog(label="Export to", show=False, modal=True, width=int(self.width * 1.4),
                             height=int(self.width), callback=self._browsed, cancel_callback=lambda *a: None,
                             directory_selector=False) as self.browser:
            dpg.add_file_extension(".*")
        with dpg.file_dialog(label="Export frames into folder", show=False, modal=True,
                             width=int(self.width * 1.4), height=int(self.width), callback=self._browsed,
                             cancel_callback=lambda *a: None, directory_selector=True) as self.folder_browser:
            pass
        self._last_message = None
        self._shown = False
        self.text_inputs = (self.out, self.fps, self.size, self.tolerance)

    def sync(self, viewport_w):
        """Show or hide the window as the state says; placed below the menu bar when it opens."""
        wanted = self.state.export_open
        if wanted and not self._shown:
            x = max((int(viewport_w) - self.width) // 2, 0)
            dpg.configure_item(self.window, show=True, pos=(x, int(1.6 * self.line_h)))
            dpg.focus_item(self.window)
            dpg.set_value(self.onion, self.state.display.onion)  # the onion skin as the canvas shows it
            dpg.set_value(self.method, self.state.export_method())  # and the method (side by side: both)
            self._apply_format(dpg.get_value(self.format))
        elif not wanted and self._shown:
            dpg.configure_item(self.window, show=False)
        self._shown = wanted

    def snapshot(self):
        """dict : shown, place and size of the window, its progress overlay, the methods offered and chosen (tests)."""
        return {"shown": dpg.is_item_shown(self.window), "pos": list(dpg.get_item_pos(self.window)),
                "size": list(dpg.get_item_rect_size(self.window)),
                "overlay": dpg.get_item_configuration(self.progress)["overlay"],
                "methods": list(dpg.get_item_configuration(self.method)["items"]), "method": dpg.get_value(self.method),
                "image_options": dpg.is_item_shown(self.image_options), "out": dpg.get_value(self.out),
                "gltf_options": dpg.is_item_shown(self.gltf_options),
                "browsing": self.browsing(), "message": dpg.get_value(self.message)}

    def close_browser(self):
        """Cancel the output file dialog (Esc)."""
        for dialog in (self.browser, self.folder_browser):
            dpg.configure_item(dialog, show=False)

    def browsing(self):
        """bool : the output file dialog is open."""
        return dpg.is_item_shown(self.browser) or dpg.is_item_shown(self.folder_browser)

    def _browse(self, *args):
        out = Path(dpg.get_value(self.out)).expanduser()
        folder = out if out.is_dir() else out.parent
        fmt = dpg.get_value(self.format)
        dialog = self.folder_browser if fmt in DIR_FORMATS else self.browser
        dpg.configure_item(dialog, default_path=str(folder if folder.is_dir() else Path.cwd()),
                           default_filename="" if fmt in DIR_FORMATS else (out.name or f"shapeinterp.{fmt}"))
        dpg.show_item(dialog)

    def _browsed(self, sender, app_data):
        app_data = app_data or {}
        name, folder = app_data.get("file_name"), app_data.get("current_path")
        path = typed_path(folder, name) if name and folder else app_data.get("file_path_name")
        if path:
            dpg.set_value(self.out, str(path))

    def _format_changed(self, sender, fmt):
        out = Path(dpg.get_value(self.out))
        stem = out.with_suffix("") if out.suffix else out
        dpg.set_value(self.out, str(stem.with_suffix(FILE_SUFFIXES[fmt])) if fmt in FILE_SUFFIXES else str(stem))
        self._apply_format(fmt)

    def _apply_format(self, fmt):
        image = fmt in IMAGE_FORMATS
        dpg.configure_item(self.image_options, show=image)
        dpg.configure_item(self.gltf_options, show=fmt == "gltf")
        methods = EXPORT_METHODS if image else METHODS
        dpg.configure_item(self.method, items=methods)
        if dpg.get_value(self.method) not in methods:  # "both" for a format of one method: the canvas's mode
            dpg.set_value(self.method, self.state.mode)
        dpg.set_value(self.note, "frames, anchor and colors are the app's current ones" if image else
                      "glTF: the mesh and its motion as morph targets, sampled so that a player's blend stays "
                      "within the tolerance; the texture or distortion colours as shown" if fmt == "gltf" else
                      f"{fmt} frames hold one method's positions at the app's frame count")

    def _start(self, *args):
        size = dpg.get_value(self.size)[:2]
        job = self.state.export_job(dpg.get_value(self.out), dpg.get_value(self.format), dpg.get_value(self.method),
                                    dpg.get_value(self.fps), size, dpg.get_value(self.onion))
        if job.format == "gltf":
            job = dataclasses.replace(job, tolerance=float(dpg.get_value(self.tolerance)))
        self.state.start_export(job)

    def _cancel(self, *args):
        self.state.cancel_export()

    def update(self):
        """Poll the running export: progress bar, message and buttons."""
        task = self.state.export_task
        if task is None:
            return
        running = task.running
        encoding = running and task.stage == "encoding"
        dpg.set_value(self.progress, task.fraction)
        dpg.configure_item(self.progress, overlay="encoding..." if encoding else
                           f"{task.done} / {task.total}" if task.total else "")
        message = task.message()
        if message != self._last_message:
            self._last_message = message
            dpg.set_value(self.message, message)
            dpg.configure_item(self.start_button, enabled=not running)
            dpg.configure_item(self.cancel_button, enabled=running)

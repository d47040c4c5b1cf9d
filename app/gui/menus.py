"""The menu bar: every menu entry of :data:`app.keys.MENUS`, and File > Open recent kept up to date."""

from __future__ import annotations

from pathlib import Path

import dearpygui.dearpygui as dpg

from ...core.errors import display_path
from ..keys import MENUS, resolve, shortcut_for

__all__ = ["MenuBar"]


class MenuBar:
    """The window's menu bar, built in the current window.

    Parameters
    ----------
    state : app.state.AppState
        Each entry calls the state's method named in :data:`app.keys.MENUS`.
    """

    def __init__(self, state):
        self.state = state
        self.recent_menu = None
        with dpg.menu_bar():
            for title, entries in MENUS:
                with dpg.menu(label=title):
                    for entry in entries:
                        if entry == "-":
                            dpg.add_separator()
                        elif entry == "recent":
                            self.recent_menu = dpg.add_menu(label="Open recent")
                        else:
                            label, action, args = entry
                            dpg.add_menu_item(label=label, shortcut=shortcut_for(action, args),
                                              callback=self._chosen, user_data=(action, args))
        self._recent_shown = None

    def _chosen(self, sender, app_data, user_data):
        action, args = user_data
        resolve(self.state, action)(*args)

    def update(self):
        """Rebuild File > Open recent when the list changed."""
        recent = self.state.recent
        entries = tuple(recent.entries) if recent is not None else ()
        if entries == self._recent_shown or self.recent_menu is None:
            return
        self._recent_shown = entries
        dpg.delete_item(self.recent_menu, children_only=True)
        if not entries:
            dpg.add_menu_item(label="(none yet)", enabled=False, parent=self.recent_menu)
        for i, (mesh, pose) in enumerate(entries):
            dpg.add_menu_item(label=f"{display_path(Path(mesh).name)} + {display_path(Path(pose).name)}",
                              parent=self.recent_menu, user_data=i,
                              callback=lambda s, a, i: self.state.open_recent(i))

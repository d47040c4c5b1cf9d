"""The menu bar: every menu entry of :data:`app.keys.MENUS` (switches with a check mark), and File > Open recent kept up to date."""

from __future__ import annotations

from pathlib import Path

import dearpygui.dearpygui as dpg

from ...core.errors import display_path
from ..keys import MENUS, resolve, shortcut_for

__all__ = ["MenuBar", "TOGGLES"]

#: Menu actions that switch something on and off, shown with a check mark: action -> the state's attribute.
TOGGLES = {"toggle_auto_key": "auto_key"}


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
        self.toggles = {}  # check-mark entries -> the state attribute they show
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
                            item = dpg.add_menu_item(label=label, shortcut=shortcut_for(action, args),
                                                     callback=self._chosen, user_data=(action, args),
                                                     check=action in TOGGLES)
                            if action in TOGGLES:
                                self.toggles[item] = TOGGLES[action]
        self._recent_shown = None

    def _chosen(self, sender, app_data, user_data):
        action, args = user_data
        resolve(self.state, action)(*args)

    def update(self):
        """Check marks as the state is; rebuild File > Open recent when the list changed."""
        for item, attribute in self.toggles.items():
            on = bool(getattr(self.state, attribute))
            if dpg.get_value(item) != on:
                dpg.set_value(item, on)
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

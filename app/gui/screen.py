"""Is there a screen to open the window on? Asked before Dear PyGui creates a viewport.

Without a display, GLFW fails an assertion and aborts the whole process
(exit 134); :func:`no_display_reason` lets the app refuse with one clear
line instead. No GUI toolkit is imported here.
"""

from __future__ import annotations

import os
import re
import sys

__all__ = ["NoDisplayError", "no_display_reason"]

#: What to do instead, for the message.
ADVICE = "set DISPLAY to a running X server, or use 'shapeinterp render' or 'shapeinterp export', which need none"


class NoDisplayError(RuntimeError):
    """The app was started where no window can be opened."""


def no_display_reason(environ=None, platform=None, x11_dir="/tmp/.X11-unix"):
    """Why no window can be opened here, or None if a display looks usable.

    Parameters
    ----------
    environ : mapping, optional
        Default ``os.environ``.
    platform : str, optional
        Default ``sys.platform``; only Linux and the BSDs are checked (X11
        or Wayland), other systems have a screen of their own.
    x11_dir : str
        Where local X servers keep their sockets.

    Returns
    -------
    str or None
    """
    environ = os.environ if environ is None else environ
    platform = sys.platform if platform is None else platform
    if not platform.startswith(("linux", "freebsd", "openbsd", "netbsd")):
        return None
    if environ.get("WAYLAND_DISPLAY"):
        return None
    display = environ.get("DISPLAY", "")
    if not display:
        return f"there is no display (DISPLAY is not set); {ADVICE}"
    local = re.fullmatch(r"(?:unix)?:(\d+)(?:\.\d+)?", display)
    if local and not os.path.exists(os.path.join(x11_dir, f"X{local.group(1)}")):
        return f"there is no X server on display {display} (no socket {x11_dir}/X{local.group(1)}); {ADVICE}"
    return None

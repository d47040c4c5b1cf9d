"""Is there a screen to open the window on, and where on it? Asked before Dear PyGui creates a viewport.

Without a display, GLFW fails an assertion and aborts the whole process
(exit 134); :func:`no_display_reason` lets the app refuse with one clear
line instead. :func:`initial_viewport` places the window on the screen
(:func:`screen_area` asks the X server its size, through Xlib: Dear PyGui
does not tell), fitted to it, so that it never opens partly off-screen.
No GUI toolkit is imported here.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import re
import sys

__all__ = ["NoDisplayError", "no_display_reason", "initial_viewport", "viewport_placement", "screen_area",
           "DEFAULT_POSITION", "TITLE_BAR_H"]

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


#: Where a window opens when the screen is unknown (the windowing library's own default).
DEFAULT_POSITION = (100, 100)
#: Room kept above the window for a window manager's title bar (where one runs: it sets _NET_WORKAREA).
TITLE_BAR_H = 32


def viewport_placement(wanted, minimum, area, title_bar=0):
    """Position and size of a window of about ``wanted`` on the screen area ``area``.

    The window is as large as wanted, but no larger than the area (less
    the title bar above it) and no smaller than ``minimum``, centred in
    the area; a window larger than the area (a screen smaller than the
    minimum) starts at the area's top left corner, so that its top left
    part, the menus, is on the screen.

    Parameters
    ----------
    wanted, minimum : (int, int)
        Width and height in pixels.
    area : (int, int, int, int) or None
        ``x, y, width, height`` of the screen's work area (it may start
        anywhere on a desktop of several screens); None: unknown.
    title_bar : int
        Pixels kept free above the window for its title bar.

    Returns
    -------
    (int, int, int, int)
        ``x, y, width, height``; with the area unknown, :data:`DEFAULT_POSITION`
        and ``wanted`` (at least ``minimum``).
    """
    w, h = max(int(wanted[0]), int(minimum[0])), max(int(wanted[1]), int(minimum[1]))
    if area is None:
        return (*DEFAULT_POSITION, w, h)
    ax, ay, aw, ah = (int(v) for v in area)
    ay, ah = ay + int(title_bar), ah - int(title_bar)
    w = max(min(int(wanted[0]), aw), int(minimum[0]))
    h = max(min(int(wanted[1]), ah), int(minimum[1]))
    return ax + max((aw - w) // 2, 0), ay + max((ah - h) // 2, 0), w, h


def initial_viewport(wanted, minimum, environ=None, platform=None):
    """Where the app's window opens: :func:`viewport_placement` on the screen :func:`screen_area` finds.

    Returns
    -------
    (int, int, int, int)
        ``x, y, width, height`` in pixels.
    """
    found = screen_area(environ, platform)
    if found is None:
        return viewport_placement(wanted, minimum, None)
    area, managed = found
    return viewport_placement(wanted, minimum, area, TITLE_BAR_H if managed else 0)


def screen_area(environ=None, platform=None):
    """The work area of the screen a window opens on, asked of the X server; None where that is not known.

    The first monitor (the primary one, as Xinerama lists them), within
    the window manager's work area (``_NET_WORKAREA``: without its panels
    and docks) where one is set. Other systems (and no X server) answer
    None.

    Parameters
    ----------
    environ : mapping, optional
        Default ``os.environ`` (its ``DISPLAY``).
    platform : str, optional
        Default ``sys.platform``.

    Returns
    -------
    ((int, int, int, int), bool) or None
        ``(x, y, width, height)`` and whether a window manager set the work area.
    """
    environ = os.environ if environ is None else environ
    platform = sys.platform if platform is None else platform
    if not platform.startswith(("linux", "freebsd", "openbsd", "netbsd")) or not environ.get("DISPLAY"):
        return None
    try:
        return _x11_area(environ["DISPLAY"])
    except (OSError, AttributeError, ValueError):  # no Xlib, or a server that answers oddly: the defaults
        return None


class _XineramaScreen(ctypes.Structure):
    _fields_ = [("screen_number", ctypes.c_int), ("x_org", ctypes.c_short), ("y_org", ctypes.c_short),
                ("width", ctypes.c_short), ("height", ctypes.c_short)]


def _library(name):
    path = ctypes.util.find_library(name)
    if path is None:
        raise OSError(f"no lib{name}")
    return ctypes.CDLL(path)


def _x11_area(display_name):
    """(area, managed) of the X display ``display_name``, or None if it cannot be opened."""
    x11 = _library("X11")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    display = x11.XOpenDisplay(display_name.encode())
    if not display:
        return None
    try:
        for name, args in (("XDefaultScreen", [ctypes.c_void_p]), ("XDisplayWidth", [ctypes.c_void_p, ctypes.c_int]),
                           ("XDisplayHeight", [ctypes.c_void_p, ctypes.c_int]),
                           ("XCloseDisplay", [ctypes.c_void_p]), ("XFree", [ctypes.c_void_p])):
            getattr(x11, name).argtypes = args
        screen = x11.XDefaultScreen(display)
        area = (0, 0, x11.XDisplayWidth(display, screen), x11.XDisplayHeight(display, screen))
        area = _first_monitor(display, x11) or area
        work = _work_area(display, x11, screen)
        if work is None:
            return area, False
        x0, y0 = max(area[0], work[0]), max(area[1], work[1])
        x1, y1 = min(area[0] + area[2], work[0] + work[2]), min(area[1] + area[3], work[1] + work[3])
        return ((x0, y0, x1 - x0, y1 - y0) if x1 > x0 and y1 > y0 else area), True
    finally:
        x11.XCloseDisplay(display)


def _first_monitor(display, x11):
    """(x, y, width, height) of Xinerama's first monitor, or None (no Xinerama)."""
    try:
        xinerama = _library("Xinerama")
    except OSError:
        return None
    xinerama.XineramaIsActive.argtypes = [ctypes.c_void_p]
    xinerama.XineramaQueryScreens.restype = ctypes.POINTER(_XineramaScreen)
    xinerama.XineramaQueryScreens.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_int)]
    if not xinerama.XineramaIsActive(display):
        return None
    count = ctypes.c_int(0)
    screens = xinerama.XineramaQueryScreens(display, ctypes.byref(count))
    if not screens:
        return None
    try:
        first = screens[0]
        return (first.x_org, first.y_org, first.width, first.height) if count.value > 0 else None
    finally:
        x11.XFree(screens)


def _work_area(display, x11, screen):
    """The window manager's ``_NET_WORKAREA`` of the first desktop, or None (no window manager sets one)."""
    x11.XInternAtom.restype = ctypes.c_ulong
    x11.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x11.XRootWindow.restype = ctypes.c_ulong
    x11.XRootWindow.argtypes = [ctypes.c_void_p, ctypes.c_int]
    atom = x11.XInternAtom(display, b"_NET_WORKAREA", 1)
    if not atom:
        return None
    kind, fmt = ctypes.c_ulong(), ctypes.c_int()
    items, after = ctypes.c_ulong(), ctypes.c_ulong()
    data = ctypes.POINTER(ctypes.c_long)()
    x11.XGetWindowProperty.argtypes = [
        ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_long, ctypes.c_long, ctypes.c_int, ctypes.c_ulong,
        ctypes.POINTER(ctypes.c_ulong), ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_ulong),
        ctypes.POINTER(ctypes.c_ulong), ctypes.POINTER(ctypes.POINTER(ctypes.c_long))]
    cardinal = 6  # XA_CARDINAL
    status = x11.XGetWindowProperty(display, x11.XRootWindow(display, screen), atom, 0, 4, 0, cardinal,
                                    ctypes.byref(kind), ctypes.byref(fmt), ctypes.byref(items), ctypes.byref(after),
                                    ctypes.byref(data))
    if status != 0 or not data:
        return None
    try:
        if fmt.value != 32 or items.value < 4:
            return None
        x, y, w, h = (int(data[i]) for i in range(4))  # format 32 arrives as C longs
        return (x, y, w, h) if w > 0 and h > 0 else None
    finally:
        x11.XFree(data)

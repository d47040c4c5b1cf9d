"""Where the pointer is now, read from the windowing system rather than from Dear PyGui's last frame.

Dear PyGui reads input at the start of ``render_dearpygui_frame``; its
``get_mouse_pos`` then says where the pointer was when the frame before
this one began. A pin dragged by it follows a frame behind the hand. GLFW
(linked into Dear PyGui's extension module, as :mod:`app.gui.waker` uses
it) asks the X server itself in ``glfwGetCursorPos``: the position as the
loop's work on a frame starts, in the same window pixels.

Where the module does not export those functions, :meth:`LivePointer.position`
returns None and the caller keeps Dear PyGui's position.
"""

from __future__ import annotations

import ctypes
import logging
import os

from .waker import glfw_library

__all__ = ["LivePointer"]

LOG = logging.getLogger(__name__)


class LivePointer:
    """The pointer in window pixels from GLFW (``glfwGetCursorPos`` of the current context's window).

    Parameters
    ----------
    library : str or os.PathLike or None
        The shared library exporting ``glfwGetCurrentContext`` and
        ``glfwGetCursorPos`` (Dear PyGui's extension module); None: no live
        position (:meth:`position` returns None).
    """

    def __init__(self, library=None):
        self._context = self._cursor = None
        if library is None:
            return
        try:
            lib = ctypes.CDLL(os.fspath(library))  # the module already loaded: the same GLFW state
            context, cursor = lib.glfwGetCurrentContext, lib.glfwGetCursorPos
        except (OSError, AttributeError) as exc:
            LOG.info("no live pointer (%s): Dear PyGui's last position is used", exc)
            return
        context.argtypes, context.restype = [], ctypes.c_void_p
        cursor.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double)]
        cursor.restype = None
        self._context, self._cursor = context, cursor
        self._xy = (ctypes.c_double(), ctypes.c_double())

    @classmethod
    def for_dearpygui(cls):
        """The live pointer of Dear PyGui's GLFW window."""
        return cls(glfw_library())

    def position(self):
        """(x, y) floats in window pixels, or None (no window yet, or no GLFW).

        Call it on the loop's thread, where the window's context is current.
        """
        if self._cursor is None:
            return None
        window = self._context()
        if not window:
            return None
        x, y = self._xy
        self._cursor(window, ctypes.byref(x), ctypes.byref(y))
        return x.value, y.value

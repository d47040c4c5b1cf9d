"""Who paints the covered pixels: the compiled kernels of :mod:`app.fastfill` where numba works, else numpy."""

from __future__ import annotations

import functools
import importlib.util
import logging
from types import ModuleType

from ...core.optional import missing
from ...core.options import check_choice

_LOG = logging.getLogger(__name__)

__all__ = ["ENGINES", "fill_engine", "warm_fill", "compiled_fill"]


#: Who paints a :class:`CanvasFill`.
ENGINES = ("auto", "numba", "numpy")


def fill_engine(engine: str = "auto", load: bool = True) -> str:
    """The engine a ``CanvasFill(engine=engine)`` paints with: ``"numba"`` where it works, else ``"numpy"``.

    Parameters
    ----------
    engine : {"auto", "numba", "numpy"}
    load : bool
        Make sure the compiled fill works: import numba and compile the
        kernels, or load them from numba's cache (once per process, about
        half a second; :func:`warm_fill`). Without, the answer only says
        whether numba is installed, and is taken back by a fill made later
        where it does not work.

    Raises
    ------
    core.OptionError
        An engine not in :data:`ENGINES` (a ``core.ArrayError``).
    core.optional.MissingDependencyError
        ``"numba"`` without numba: one line saying how to install it.
    """
    check_choice("engine", engine, ENGINES)
    installed = engine != "numpy" and importlib.util.find_spec("numba") is not None
    if engine == "numba" and not installed:
        raise missing("numba", "the compiled canvas fill", extra="fast")
    return "numba" if installed and (not load or compiled_fill() is not None) else "numpy"


def warm_fill(engine: str = "auto") -> None:
    """Make the compiled fill ready now, where it is used (:func:`fill_engine` with ``load``).

    The app does it in a thread at start, not in the first frame that it
    rasterises.
    """
    fill_engine(engine)


@functools.cache
def compiled_fill() -> ModuleType | None:
    """:mod:`app.fastfill` with its kernels compiled (or loaded from numba's cache), or None where numba is
    installed but does not work (built for another numpy release, llvmlite unable to compile, say): said once
    in the log, and fills paint with their numpy passes instead."""
    try:
        from .. import fastfill

        fastfill.warm()
    except Exception as exc:  # an optional accelerator: whatever stops it, the numpy passes paint the same
        _LOG.warning("numba is installed but does not work here (%s: %s): the canvas fill uses numpy instead",
                    type(exc).__name__, exc)
        return None
    return fastfill

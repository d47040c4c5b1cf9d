"""Optional dependencies: imported when first needed, with a one-line message when missing.

Meshing drawings (``shapeinterp mesh``) needs packages that the rest of the
tool does not: scikit-image (outlines of PNG images), svgelements (SVG
paths) and triangle (the quality mesher). They come with the ``mesh``
extra, ``pip install 'shapeinterp[mesh]'``. The ``fast`` extra installs
numba, which the app's canvas fill uses where it is installed
(``app/fastfill.py``).
"""

from __future__ import annotations

import importlib
from types import ModuleType

from .errors import ShapeInterpError

__all__ = ["EXTRA", "MissingDependencyError", "missing", "require"]

#: The extra of the package that installs every optional dependency of meshing.
EXTRA = "mesh"


class MissingDependencyError(ShapeInterpError, ImportError):
    """An optional package that a feature needs is not installed; the message says how to install it."""


def missing(package: str, purpose: str, extra: str = EXTRA) -> MissingDependencyError:
    """The error for an optional package that is not installed (see :func:`require`)."""
    return MissingDependencyError(f"{purpose} needs the {package} package, which is not installed: "
                                  f"pip install 'shapeinterp[{extra}]' (or pip install {package})")


def require(module: str, package: str, purpose: str, extra: str = EXTRA) -> ModuleType:
    """Import an optional module.

    Parameters
    ----------
    module : str
        Module name, e.g. ``"skimage.measure"``.
    package : str
        Its package on PyPI, e.g. ``"scikit-image"``.
    purpose : str
        What needs it, e.g. ``"outlines of PNG images"``.
    extra : str
        The extra of the package that installs it.

    Returns
    -------
    module

    Raises
    ------
    MissingDependencyError
        One line: what needs which package and the pip command.
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        raise missing(package, purpose, extra) from None

"""shapeinterp: 2D shape interpolation of triangle meshes.

The installed package. Its parts live in the repository's top-level
folders and are installed beneath this name:

- :mod:`shapeinterp.core` (``core/``): the math and the file formats, no GUI;
- :mod:`shapeinterp.app` (``app/``): the command line, rendering and export
  (headless), and :mod:`shapeinterp.app.gui` (``app/gui/``), the Dear PyGui window;
- :mod:`shapeinterp.assets` (``assets/``): the bundled meshes and poses.

The public API is re-exported here:

>>> from shapeinterp import read_mesh, read_pose, ARAPInterpolator   # doctest: +SKIP
>>> mesh = read_mesh("man.obj")                                      # doctest: +SKIP
>>> Q = read_pose("keyframe.txt", mesh)                              # doctest: +SKIP
>>> X = ARAPInterpolator(mesh.vertices, Q, mesh.faces).at(0.5)       # doctest: +SKIP
"""

from importlib.metadata import PackageNotFoundError, version

from .core import *  # noqa: F403  (the public API, as listed in core.__all__)
from .core import __all__ as _core_all

try:
    __version__ = version("shapeinterp")
except PackageNotFoundError:  # pragma: no cover  (running from a source tree that is not installed)
    __version__ = "0+unknown"

__all__ = [*_core_all, "__version__"]

"""Exceptions and warnings raised by :mod:`core`.

Every error about an input file carries the file's path and, where one
exists, the 1-based line number, and its message starts with ``path:line:``
so that a command line or a dialog can show it as is.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

__all__ = [
    "display_path",
    "ShapeInterpError",
    "InputError",
    "ParseError",
    "EmptyFileError",
    "BinaryFileError",
    "FaceIndexError",
    "DegenerateTriangleError",
    "VertexCountError",
    "FaceMismatchError",
    "LimitError",
    "ArgumentError",
    "ArrayError",
    "OptionError",
    "AnchorError",
    "InputWarning",
    "MirrorWarning",
    "MIRROR_OPTION_WORDS",
    "ConditionWarning",
]


def display_path(path: str | bytes | os.PathLike[str] | os.PathLike[bytes]) -> str:
    """A file name as one printable line, for messages.

    Bytes that are not UTF-8 (kept by Python as surrogates in a ``str``
    path) show as ``\\xNN``, control characters such as a newline as
    ``\\n`` or ``\\x1b``, so an error about any file stays one line and
    can be printed to any UTF-8 stream.

    Parameters
    ----------
    path : str, bytes or os.PathLike

    Returns
    -------
    str

    Examples
    --------
    >>> display_path("a\\nb.obj")
    'a\\\\nb.obj'
    """
    text = os.fsencode(path).decode("utf-8", "backslashreplace")
    return "".join(ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii") for ch in text)


class ShapeInterpError(Exception):
    """Base class of every exception raised by :mod:`core`."""


class InputError(ShapeInterpError):
    """Bad input: a file or array that cannot be used as it is.

    Parameters
    ----------
    message : str
        What was expected and what was found.
    path : str or None
        The file the problem is in, if it came from a file.
    line : int or None
        The 1-based line number, if the problem is on one line.
    """

    def __init__(self, message: str, path: str | None = None, line: int | None = None):
        self.path = None if path is None else str(path)
        self.line = line
        self.reason = message
        super().__init__(self._format())

    def _format(self) -> str:
        if self.path is None:
            return self.reason
        path = display_path(self.path)
        where = path if self.line is None else f"{path}:{self.line}"
        return f"{where}: {self.reason}"


class ParseError(InputError):
    """A line that does not follow the file format (bad number, too few values)."""


class EmptyFileError(ParseError):
    """A file with no data: empty, blank or only comments."""


class BinaryFileError(ParseError):
    """A file that is not text (NUL bytes or invalid UTF-8)."""


class FaceIndexError(InputError):
    """A face refers to vertex 0, to a vertex past the end, or has too few corners."""


class DegenerateTriangleError(InputError):
    """A triangle of the start pose has zero area, so its map is undefined."""


class VertexCountError(InputError):
    """A pose has a different number of vertices than its mesh."""


class FaceMismatchError(InputError):
    """A pose given as OBJ has faces that differ from the mesh's faces."""


class LimitError(InputError):
    """An input larger than the documented limits (``MAX_*`` in :mod:`core.textio`)."""


class ArgumentError(ShapeInterpError, ValueError):
    """A bad argument passed to the API (not a file: those raise :class:`InputError`).

    Every message names the parameter, the value given and what is allowed.
    """


class ArrayError(ArgumentError):
    """An array passed to the API has the wrong shape, type or values."""


class OptionError(ArrayError):
    """An option outside its choices or its range (see :mod:`core.options`).

    A subclass of :class:`ArrayError`, which such options raised before, so
    code catching that keeps working.
    """


class AnchorError(ArrayError):
    """An ARAP anchor that is not a vertex of a triangle, ``"centroid"`` or
    a sequence of such vertices, at most one per component (see
    :mod:`core.anchor`)."""


class InputWarning(UserWarning):
    """Something in the input was odd but usable, and was handled (see message)."""


#: How each interface names a choice of the mirror option, for advice in messages.
MIRROR_OPTION_WORDS = {"api": "mirror={!r}", "cli": "--mirror {}", "app": "mirror: {} beside the anchor"}


class _OptionWords:
    """Formats ``{mirror:never}`` in a template as one interface's words for that choice."""

    def __init__(self, pattern: str) -> None:
        self.pattern = pattern

    def __format__(self, choice: str) -> str:
        return self.pattern.format(choice)


class MirrorWarning(InputWarning):
    """A warning about a mirrored end pose whose advice names the mirror option.

    The option is worded as the interface in use names it: ``mirror='never'``
    in the API (the default message), ``--mirror never`` on the command line.

    Parameters
    ----------
    template : str
        The message, with ``{mirror:CHOICE}`` where the option set to CHOICE
        is named, e.g. ``"... (use {mirror:never} to keep it)"``.
    """

    def __init__(self, template: str):
        self.template = template
        super().__init__(self.worded("api"))

    def worded(self, interface: str = "api") -> str:
        """The message in the words of ``interface``: a key of :data:`MIRROR_OPTION_WORDS`."""
        return self.template.format(mirror=_OptionWords(MIRROR_OPTION_WORDS[interface]))


class ConditionWarning(InputWarning):
    """The ARAP system of a mesh is ill-conditioned: frames may lose accuracy.

    Issued by ``ARAPInterpolator`` on construction when its condition
    estimate exceeds ``core.interpolate.CONDITION_WARN``; the usual cause is
    sliver triangles (very thin ones), which the message names. Frames at
    t = 0 and t = 1 stay exact (they are the input poses).

    Parameters
    ----------
    condition : float
        Estimated condition number of the system (``ARAPInterpolator.condition``).
    triangles : sequence of int
        0-based indices of the worst triangles, worst first.
    aspect_ratios : sequence of float
        Their aspect ratios (largest over smallest singular value of the
        edge matrix: 1 for a right isosceles triangle, large for a sliver).

    Attributes
    ----------
    condition : float
    triangles : tuple of int
        0-based, worst first; the message numbers them from 1, as in a file.
    aspect_ratios : tuple of float
    """

    def __init__(self, condition: float, triangles: Iterable[int], aspect_ratios: Iterable[float]) -> None:
        self.condition = float(condition)
        self.triangles = tuple(int(f) for f in triangles)
        self.aspect_ratios = tuple(float(a) for a in aspect_ratios)
        error = min(1.0, 2.2e-16 * self.condition)
        names = ", ".join(str(f + 1) for f in self.triangles)
        super().__init__(
            f"the ARAP system is ill-conditioned (condition number about {self.condition:.1e}): frames "
            f"between the ends may be off by up to about {error:.0e} of the mesh size (t = 0 and 1 are exact); "
            f"the thinnest triangles are {names} (numbered from 1; aspect ratio up to "
            f"{max(self.aspect_ratios, default=1.0):.1e}): remesh them to remove the slivers"
        )

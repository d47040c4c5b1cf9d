"""Logging of the command line and the app, configured in one place.

Every module logs to a child of the ``shapeinterp`` logger
(``logging.getLogger(__name__)``). :func:`logging_to_stderr` sends those
records to stderr as ``shapeinterp: LEVEL: message`` with a lower-case
level, the same style as the command line's ``shapeinterp: error: ...``
lines, for as long as a command or the app runs.
"""

from __future__ import annotations

import logging
import sys
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

from ..core import InputWarning
from .loading import worded

__all__ = ["LOGGER", "LEVELS", "PREFIX", "logging_to_stderr"]

LOGGER = "shapeinterp"
PREFIX = "shapeinterp"
LEVELS = ("debug", "info", "warning", "error")


class _Formatter(logging.Formatter):
    """``shapeinterp: info: message``: lower-case level names."""

    def format(self, record: logging.LogRecord) -> str:
        record = logging.makeLogRecord(record.__dict__)
        record.levelname = record.levelname.lower()
        return super().format(record)


@contextmanager
def logging_to_stderr(level: str = "warning", stream: TextIO | None = None,
                      interface: str = "cli") -> Iterator[logging.Handler]:
    """Log the ``shapeinterp`` records at ``level`` and above to stderr while in the block.

    The core's warnings (:class:`core.InputWarning`: an ill-conditioned
    system, a mirror-image pose, ...) that nothing collects are logged the
    same way, as ``shapeinterp: warning: ...``, instead of Python's
    ``file:line: Warning`` lines.

    Parameters
    ----------
    level : {"debug", "info", "warning", "error"}
    stream : file, optional
        Default: the current ``sys.stderr``.
    interface : {"cli", "app"}
        Whose words mirror advice uses.

    Yields
    ------
    logging.Handler
    """
    logger = logging.getLogger(LOGGER)
    handler = logging.StreamHandler(stream or sys.stderr)
    handler.setFormatter(_Formatter(f"{PREFIX}: %(levelname)s: %(message)s"))
    saved = logger.level, logger.propagate
    logger.addHandler(handler)
    logger.setLevel(getattr(logging, str(level).upper(), logging.WARNING))
    logger.propagate = False
    shown = warnings.showwarning

    def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
             file: TextIO | None = None, line: str | None = None) -> None:
        if issubclass(category, InputWarning):
            logger.warning("%s", worded(message, interface))
        else:
            shown(message, category, filename, lineno, file, line)

    warnings.showwarning = show
    try:
        yield handler
    finally:
        warnings.showwarning = shown
        logger.removeHandler(handler)
        logger.setLevel(saved[0])
        logger.propagate = saved[1]

"""The termination signals as exceptions, so that a command line run cleans up as for Ctrl-C.

Within :func:`signals_as_exceptions`, SIGINT, SIGTERM and SIGHUP raise
:class:`Interrupted` (a :class:`KeyboardInterrupt`) in the main thread, so
the ``with`` blocks of :mod:`app.atomic` remove their temporaries. Only
the first signal raises: one that comes while the first is being handled
(the cleanup) is ignored. A signal whose disposition was inherited as
ignored (``nohup``, the background jobs of a non-interactive shell) stays
ignored, as POSIX programs do. The exit code is 128 + the signal's number.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType
from typing import Any

__all__ = ["Interrupted", "SIGNALS", "exit_code", "signal_name", "signals_as_exceptions"]

#: The signals turned into :class:`Interrupted` (those that exist here).
SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


class Interrupted(KeyboardInterrupt):
    """A termination signal arrived; ``signum`` is its number."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal_name(signum))
        self.signum = signum


def signal_name(signum: int) -> str:
    """``"SIGTERM"`` for ``signal.SIGTERM``."""
    try:
        return signal.Signals(signum).name
    except ValueError:
        return f"signal {signum}"


def exit_code(exc: BaseException) -> int:
    """128 + the number of the signal that interrupted (SIGINT for a plain KeyboardInterrupt or a cancel)."""
    return 128 + int(getattr(exc, "signum", signal.SIGINT))


@contextlib.contextmanager
def signals_as_exceptions() -> Iterator[None]:
    """Raise :class:`Interrupted` on the first SIGINT, SIGTERM or SIGHUP (only in the main thread)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    fired: list[int | None] = []

    def handler(signum: int, frame: FrameType | None) -> None:
        if not fired:
            fired.append(signum)
            raise Interrupted(signum)

    previous: dict[int, Any] = {}
    try:
        for signum in SIGNALS:
            if signal.getsignal(signum) not in (signal.SIG_IGN, None):
                previous[signum] = signal.signal(signum, handler)
        yield
    finally:
        fired.append(None)  # from here on, a signal does not raise (the exit code is being returned)
        for signum, old in previous.items():
            signal.signal(signum, old)

"""All-or-nothing output: files and directories appear only when complete.

Every output is first written beside its target under a hidden temporary
name, ``.NAME.PID-START.XXXXXXXX.tmp...`` (the writing process's ID and
start time), then moved into place with :func:`os.replace` /
:func:`os.rename`, which are atomic within one file system. On any
exception, including :class:`KeyboardInterrupt` (and the termination
signals the command line turns into one), the temporaries are removed and
the target holds either its old content or, when the interruption came
after the move, the new one; :func:`output_state` tells which. A failure
to write (a full disk, a failing encoder, a directory that takes no new
file, such as a read-only one or /proc) is a :class:`WriteError`.

Temporaries of a run that was killed (``kill -9``, a crash, a power cut)
are removed by the next run writing to the same target, once their
process is gone; those of live processes are never touched, so runs may
write side by side.

Directory policy: a directory target that does not exist is created by
renaming the finished temporary directory. An existing directory is
replaced only if it is empty or holds nothing but frame files
(``frame_0000.png`` ...) from an earlier run; anything else is refused
with :class:`OutputError` before any work is done, so no user file is
ever deleted. The checks and the swap of runs writing in one directory are
serialised by a lock on that directory (:func:`fcntl.flock`), so
concurrent runs to one target each replace a complete set (the last one
wins) and never mistake each other's frames for the user's files.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path

from ..core import display_path

try:
    import fcntl
except ImportError:  # pragma: no cover  (not POSIX: no lock, the swap is still atomic)
    fcntl = None  # type: ignore[assignment]

__all__ = ["OutputError", "WriteError", "FRAME_FILE", "atomic_file", "atomic_dir", "check_file_target",
           "check_dir_target", "output_state", "remove_stale", "owner_tag", "owner_gone"]

#: Names of frame files a directory target may already hold (it is then replaced).
FRAME_FILE = re.compile(r"frame_\d{4,}\.(png|obj|txt)")
_TRIES = 100
_STATE = "shapeinterp_output"


class OutputError(Exception):
    """An output path that cannot be written as asked (a bad target, not a failure midway)."""


class WriteError(OSError):
    """Writing an output failed midway (a full disk, a failing encoder); the target was not changed."""


def output_state(exc: BaseException) -> str:
    """What an exception that stopped a write left under the target's name.

    Parameters
    ----------
    exc : BaseException

    Returns
    -------
    str
        ``"new"``: the new output was in place; ``"old"``: the old output is
        kept; ``"none"``: there was no old output and nothing was written.
        ``"none"`` also for an exception raised before any output was begun.
    """
    return getattr(exc, _STATE, "none")


def _note(exc: BaseException, state: str) -> None:
    if not hasattr(exc, _STATE):
        with contextlib.suppress(AttributeError, TypeError):
            setattr(exc, _STATE, state)


def check_file_target(target: str | os.PathLike[str]) -> None:
    """Refuse a file target that cannot be replaced by a new file.

    Parameters
    ----------
    target : str or os.PathLike

    Raises
    ------
    OutputError
        The target is a directory or its parent directory does not exist.
    """
    target = Path(target)
    if target.is_dir():
        raise OutputError(f"{target}: is a directory, expected a file name to write")
    _check_parent(target)


def check_dir_target(target: str | os.PathLike[str]) -> None:
    """Refuse a directory target that holds anything but earlier frame files.

    Parameters
    ----------
    target : str or os.PathLike

    Raises
    ------
    OutputError
    """
    target = Path(target)
    _check_parent(target)
    with _locked(target.parent):
        _check_dir(target)


def _check_dir(target: Path) -> None:
    """:func:`check_dir_target` for a caller that holds the lock."""
    if target.exists() or target.is_symlink():
        if not target.is_dir() or target.is_symlink():
            raise OutputError(f"{target}: exists and is not a directory, expected a directory for the frames")
        others = sorted(p.name for p in target.iterdir() if not FRAME_FILE.fullmatch(p.name) or not p.is_file())
        if others:
            shown = ", ".join(others[:3]) + (", ..." if len(others) > 3 else "")
            raise OutputError(
                f"{target}: directory already holds other files ({shown}); expected a new or empty "
                f"directory, or one with only frame_NNNN files from an earlier run (which are replaced)"
            )


def _check_parent(target: Path) -> None:
    parent = target.parent
    if not parent.is_dir():
        raise OutputError(f"{target}: the directory {parent} does not exist")


@contextlib.contextmanager
def _locked(directory: str | os.PathLike[str]) -> Iterator[None]:
    """Hold an exclusive lock on ``directory`` (none where it cannot be taken)."""
    try:
        fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        fd = None
    try:
        if fd is not None and fcntl is not None:
            with contextlib.suppress(OSError):
                fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        if fd is not None:
            os.close(fd)


# ----------------------------------------------------------------------------- owners of temporaries


def _process_start(pid: int) -> tuple[int, bool] | None:
    """``(start time in clock ticks after boot, is a zombie)`` of a process, from /proc; None without."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            fields = fh.read().rsplit(b")", 1)[1].split()
        return int(fields[19]), fields[0] == b"Z"
    except (OSError, IndexError, ValueError):
        return None


def owner_tag():
    """``PID-START`` of this process, for the names of its temporaries."""
    pid = os.getpid()
    started = _process_start(pid)
    return f"{pid}-{started[0] if started else 0}"


def owner_gone(pid, start):
    """True if the process that recorded ``PID-START`` surely no longer runs."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # another user's live process
        pass
    except OSError:
        return False
    now = _process_start(pid)
    if now is None or start == 0:
        return False  # alive, and nothing to tell a reused PID by
    return now[1] or now[0] != start  # a zombie, or another process with that PID


def _temp_name(target, suffix=""):
    return target.with_name(f".{target.name}.{owner_tag()}.{secrets.token_hex(4)}.tmp{suffix}")


def remove_stale(target: str | os.PathLike[str]) -> None:
    """Remove the temporaries of ``target`` whose process is gone.

    A directory moved aside by a swap that was killed before the new one
    was moved in (``.NAME.PID-START.XXXXXXXX.tmp.old``) is moved back when
    ``target`` is missing, so the old output is not lost.

    Parameters
    ----------
    target : str or os.PathLike
    """
    target = Path(target)
    pattern = re.compile(re.escape(f".{target.name}.") + r"(\d+)-(\d+)\.[0-9a-f]{8}\.tmp(.*)", re.DOTALL)
    try:
        names = os.listdir(target.parent)
    except OSError:
        return
    stale = [(name, m.group(3)) for name in names
             if (m := pattern.fullmatch(name)) and owner_gone(int(m.group(1)), int(m.group(2)))]
    if not stale:
        return
    with _locked(target.parent):
        for name, suffix in stale:
            path = target.parent / name
            if suffix == ".old" and path.is_dir() and not path.is_symlink() and not os.path.lexists(target):
                with contextlib.suppress(OSError):
                    os.rename(path, target)
                    continue
            _remove(path)


def _remove(path: str | os.PathLike[str]) -> None:
    """Remove a temporary file or directory, if it is there."""
    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path, ignore_errors=True)
    else:
        with contextlib.suppress(OSError):
            os.unlink(path)


def _no_temp(exc: OSError, target: Path, kind: str) -> WriteError:
    """The :class:`WriteError` of a directory that takes no new file (read-only, /proc, gone since the check)."""
    where = display_path(target.parent) if str(target.parent) else "."
    error = WriteError(f"{display_path(target)}: cannot write it: cannot create a {kind} in {where} "
                       f"({exc.strerror or exc})")
    _note(error, "old" if os.path.lexists(target) else "none")
    return error


def _new_temp_file(target: Path) -> Path:
    for _ in range(_TRIES):
        path = _temp_name(target, target.suffix)
        try:
            os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        except OSError as exc:
            raise _no_temp(exc, target, "file") from exc
        return path
    raise OutputError(f"{target}: cannot create a temporary file beside it")


def _new_temp_dir(target: Path) -> Path:
    for _ in range(_TRIES):
        path = _temp_name(target)
        try:
            os.mkdir(path, 0o777)
        except FileExistsError:
            continue
        except OSError as exc:
            raise _no_temp(exc, target, "directory") from exc
        return path
    raise OutputError(f"{target}: cannot create a temporary directory beside it")


def _failed(exc: BaseException, target: Path, tmp: Path) -> WriteError | None:
    """Note what ``exc`` left under ``target``; an OSError becomes a :class:`WriteError` (to raise)."""
    state = "new" if not os.path.lexists(tmp) else "old" if os.path.lexists(target) else "none"
    _note(exc, state)
    if isinstance(exc, OSError) and not isinstance(exc, WriteError):
        error = WriteError(f"{display_path(target)}: cannot write it: {exc.strerror or exc}")
        _note(error, state)
        return error
    return None


@contextlib.contextmanager
def atomic_file(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Write a file under a temporary name, then move it onto ``target``.

    Parameters
    ----------
    target : str or os.PathLike

    Yields
    ------
    pathlib.Path
        An empty temporary file beside ``target``, with the same suffix
        (writers that guess the format from the name still work).

    Raises
    ------
    WriteError
        Writing failed (an :class:`OSError` inside the block, e.g. a full disk),
        or no temporary file can be created beside ``target``.

    Examples
    --------
    >>> with atomic_file("out.json") as tmp:      # doctest: +SKIP
    ...     tmp.write_text("{}")
    """
    target = Path(target)
    remove_stale(target)
    check_file_target(target)
    tmp = _new_temp_file(target)
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException as exc:
        error = _failed(exc, target, tmp)
        _remove(tmp)
        if error is not None:
            raise error from exc
        raise


@contextlib.contextmanager
def atomic_dir(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Fill a temporary directory, then move it onto ``target``.

    Parameters
    ----------
    target : str or os.PathLike
        A new directory, or one allowed by :func:`check_dir_target`, whose
        old frame files are then replaced all at once.

    Yields
    ------
    pathlib.Path
        An empty temporary directory beside ``target``.

    Raises
    ------
    WriteError
        Writing failed (an :class:`OSError` inside the block, e.g. a full disk),
        or no temporary directory can be created beside ``target``.
    """
    target = Path(target)
    remove_stale(target)
    check_dir_target(target)
    tmp = _new_temp_dir(target)
    old = tmp.with_name(tmp.name + ".old")
    try:
        yield tmp
        with _locked(target.parent):
            _swap_in(tmp, old, target)
        shutil.rmtree(old, ignore_errors=True)
    except BaseException as exc:
        error = _failed(exc, target, tmp)
        _remove(tmp)
        _remove(old)
        if error is not None:
            raise error from exc
        raise


def _swap_in(tmp: Path, old: Path, target: Path) -> None:
    """Move ``target`` (if any) to ``old`` and ``tmp`` onto ``target``; on any exception, ``target`` is as it was."""
    try:
        _check_dir(target)  # it may have changed while the frames were made
        if os.path.lexists(target):
            os.rename(target, old)
        os.rename(tmp, target)
    except BaseException:
        if os.path.lexists(tmp) and os.path.lexists(old) and not os.path.lexists(target):
            os.rename(old, target)  # moved aside, the new one not in: put it back
        raise

"""All-or-nothing output: files and directories appear only when complete.

Every output is first written beside its target under a hidden temporary
name (``.NAME.XXXXXXXX.tmp...``), then moved into place with
:func:`os.replace` / :func:`os.rename`, which are atomic within one file
system. On any exception, including :class:`KeyboardInterrupt`, the
temporary file or directory is removed and the target is left untouched.

Directory policy: a directory target that does not exist is created by
renaming the finished temporary directory. An existing directory is
replaced only if it is empty or holds nothing but frame files
(``frame_0000.png`` ...) from an earlier run; anything else is refused
with :class:`OutputError` before any work is done, so no user file is
ever deleted.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import shutil
from pathlib import Path

__all__ = ["OutputError", "FRAME_FILE", "atomic_file", "atomic_dir", "check_file_target", "check_dir_target"]

#: Names of frame files a directory target may already hold (it is then replaced).
FRAME_FILE = re.compile(r"frame_\d{4,}\.(png|obj|txt)")
_TRIES = 100


class OutputError(Exception):
    """An output path that cannot be written as asked (a bad target, not a failure midway)."""


def check_file_target(target):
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


def check_dir_target(target):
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


def _check_parent(target):
    parent = target.parent
    if not parent.is_dir():
        raise OutputError(f"{target}: the directory {parent} does not exist")


def _temp_name(target, suffix=""):
    return target.with_name(f".{target.name}.{secrets.token_hex(4)}.tmp{suffix}")


def _new_temp_file(target):
    for _ in range(_TRIES):
        path = _temp_name(target, target.suffix)
        try:
            os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return path
    raise OutputError(f"{target}: cannot create a temporary file beside it")


def _new_temp_dir(target):
    for _ in range(_TRIES):
        path = _temp_name(target)
        try:
            os.mkdir(path, 0o777)
        except FileExistsError:
            continue
        return path
    raise OutputError(f"{target}: cannot create a temporary directory beside it")


@contextlib.contextmanager
def atomic_file(target):
    """Write a file under a temporary name, then move it onto ``target``.

    Parameters
    ----------
    target : str or os.PathLike

    Yields
    ------
    pathlib.Path
        An empty temporary file beside ``target``, with the same suffix
        (writers that guess the format from the name still work).

    Examples
    --------
    >>> with atomic_file("out.json") as tmp:      # doctest: +SKIP
    ...     tmp.write_text("{}")
    """
    target = Path(target)
    check_file_target(target)
    tmp = _new_temp_file(target)
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_dir(target):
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
    """
    target = Path(target)
    check_dir_target(target)
    tmp = _new_temp_dir(target)
    try:
        yield tmp
        _swap_in(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _swap_in(tmp, target):
    check_dir_target(target)  # it may have changed while the frames were made
    if not target.exists():
        os.rename(tmp, target)
        return
    old = _temp_name(target, ".old")
    os.rename(target, old)
    try:
        os.rename(tmp, target)
    except BaseException:
        os.rename(old, target)
        raise
    shutil.rmtree(old, ignore_errors=True)

"""Reading text input safely: size limits, binary detection and line ends.

Limits (refused early with :class:`LimitError`, before memory is spent):

- ``MAX_FILE_BYTES``: 1 GiB per file (a 1.3-million-triangle OBJ is 44 MB);
- ``MAX_VERTICES``: 20 million vertices;
- ``MAX_FACES``: 40 million triangles (after splitting polygons).
"""

from __future__ import annotations

import os

from .errors import BinaryFileError, EmptyFileError, LimitError, ParseError

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_VERTICES",
    "MAX_FACES",
    "read_bytes",
    "to_text",
    "to_lines",
]

MAX_FILE_BYTES = 1 << 30
MAX_VERTICES = 20_000_000
MAX_FACES = 40_000_000

_BOM = b"\xef\xbb\xbf"


def read_bytes(path):
    """Read a whole file, refusing directories, missing and oversized files.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    bytes

    Raises
    ------
    ParseError, LimitError
    """
    path = os.fspath(path)
    try:
        size = os.stat(path).st_size
        if os.path.isdir(path):
            raise ParseError("is a directory, expected a file", path)
        if size > MAX_FILE_BYTES:
            raise LimitError(
                f"file is {size / 2**20:.0f} MiB, larger than the limit of "
                f"{MAX_FILE_BYTES / 2**20:.0f} MiB",
                path,
            )
        with open(path, "rb") as fh:
            return fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ParseError(f"cannot read file: {exc.strerror or exc}", path) from None


def to_text(data, path):
    """Check that data is text and normalize it to LF line ends.

    Parameters
    ----------
    data : bytes or str
    path : str
        For messages.

    Returns
    -------
    bytes
        UTF-8 text without a byte order mark, lines ended by LF (CRLF and CR
        are converted), with a final LF.

    Raises
    ------
    EmptyFileError, BinaryFileError
    """
    if isinstance(data, str):
        data = data.encode("utf-8", "surrogateescape")
    if data.startswith(_BOM):
        data = data[len(_BOM):]
    if not data.strip():
        raise EmptyFileError("file is empty, expected text data", path)
    nul = data.find(b"\0")
    if nul >= 0:
        raise BinaryFileError("file contains NUL bytes: it is binary, expected text", path, _line_of(data, nul))
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise BinaryFileError(
            f"byte 0x{data[exc.start]:02x} is not valid UTF-8: expected a text file",
            path,
            _line_of(data, exc.start),
        ) from None
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n").replace(b"\r", b"\n")
    return data if data.endswith(b"\n") else data + b"\n"


def to_lines(data, path):
    """Split text into lines (LF, CRLF or CR), checking that it is text.

    Parameters
    ----------
    data : bytes or str
    path : str
        For messages.

    Returns
    -------
    list of bytes
        Line i (0-based) is line i + 1 of the file (see :func:`to_text`).
    """
    return to_text(data, path)[:-1].split(b"\n")


def _line_of(data, offset):
    return data.count(b"\n", 0, offset) + 1

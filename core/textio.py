"""Reading text input safely (size limits, binary detection, line ends),
and the pieces the writers share (comment lines, ``x y`` coordinate text).

Limits (refused early with :class:`LimitError`, before memory is spent;
the readers look them up here at call time, so setting e.g.
``core.textio.MAX_VERTICES`` changes them everywhere):

- ``MAX_FILE_BYTES``: 1 GiB per file (a 1.3-million-triangle OBJ is 44 MB),
  checked from the file's size before it is read;
- ``MAX_LINE_BYTES``: 1 MiB per line, checked before any line is split
  into values. A ``v`` line with a few numbers is under 100 bytes; an ``f``
  corner ``1234567/1234567/1234567`` takes 24 bytes, so a polygon of 40,000
  such corners still fits (an OBJ exporter writes a disc's cap as one
  polygon of a few thousand corners at most);
- ``MAX_VERTICES``: 20 million vertices (or pose lines);
- ``MAX_FACES``: 40 million triangles (after splitting polygons).

The vertex and face limits are first checked by counting lines, indented or
not, before any number is converted (:func:`line_heads`, by blocks of
``CHUNK_BYTES`` = 16 MiB, so counting takes memory of one block).

Only regular files are read: a directory, a FIFO (named pipe), a device
(``/dev/zero``) or a socket is refused from its ``os.stat`` before it is
opened, and it is opened without blocking, so a FIFO put in the file's
place cannot hang the reader.
"""

from __future__ import annotations

import os
import stat
from typing import cast
from collections.abc import Iterable, Iterator

import numpy as np
from numpy.typing import NDArray

from .errors import ArrayError, BinaryFileError, EmptyFileError, InputError, LimitError, ParseError
from .options import check_integer

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_VERTICES",
    "MAX_FACES",
    "MAX_LINE_BYTES",
    "as_path",
    "read_bytes",
    "line_heads",
    "to_text",
    "to_lines",
    "comment_lines",
    "xy_lines",
    "join_lines",
    "write_text",
]

MAX_FILE_BYTES = 1 << 30
MAX_VERTICES = 20_000_000
MAX_FACES = 40_000_000
MAX_LINE_BYTES = 1 << 20

_BOM = b"\xef\xbb\xbf"

#: Bytes of a text, as numpy sees them.
UInt8Array = NDArray[np.uint8]


def as_path(path: object) -> str:
    """The file name of a path argument, as a ``str``.

    Parameters
    ----------
    path : str, bytes or os.PathLike
        Bytes that are not UTF-8 are kept as surrogates (``os.fsdecode``).

    Returns
    -------
    str

    Raises
    ------
    ArrayError
        ``path`` is not a path (None, a number, a list, ...).
    """
    try:
        return os.fsdecode(os.fspath(cast("str | os.PathLike[str]", path)))  # anything else: TypeError
    except TypeError:
        raise ArrayError(
            f"path must be a str, bytes or os.PathLike naming a file, got {type(path).__name__}"
        ) from None


#: What a file that is not a regular one is, by ``stat.S_IS*`` test.
_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _refusal(info: os.stat_result, path: str) -> InputError | None:
    """Why a file of ``os.stat`` result ``info`` is not read, as an error; None if it is read."""
    if not stat.S_ISREG(info.st_mode):
        kind = next((words for test, words in _KINDS if test(info.st_mode)), "not a regular file")
        return ParseError(f"is {kind}, not a regular file; expected a file to read", path)
    if info.st_size > MAX_FILE_BYTES:
        return LimitError(
            f"file is {_size(info.st_size)}, larger than the limit of {_size(MAX_FILE_BYTES)}; "
            f"refused without reading it",
            path,
        )
    return None


def read_bytes(path: str | bytes | os.PathLike[str] | os.PathLike[bytes]) -> bytes:
    """Read a whole regular file, refusing anything else and oversized files.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    bytes

    Raises
    ------
    ArrayError
        ``path`` is not a path (see :func:`as_path`).
    ParseError
        The file is missing or unreadable, or is a directory, a FIFO, a
        device or a socket (refused from its ``os.stat``, never opened: a
        FIFO would block and ``/dev/zero`` never ends).
    LimitError
        The file is larger than ``MAX_FILE_BYTES`` (refused without reading it).
    """
    path = as_path(path)
    try:
        problem = _refusal(os.stat(path), path)
        if problem is None:
            return _read_regular(path)
    except (OSError, ValueError) as exc:  # ValueError: a NUL character in the name
        raise ParseError(f"cannot read file: {getattr(exc, 'strerror', None) or exc}", path) from None
    raise problem


def _read_regular(path: str) -> bytes:
    """Read a file that ``os.stat`` found regular; it may have been replaced since.

    Opened without blocking (a FIFO put in its place then opens at once)
    and checked again with ``os.fstat`` before anything is read.
    """
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    with open(fd, "rb") as fh:
        info = os.fstat(fd)
        problem = _refusal(info, path)
        if problem is not None:
            raise problem
        size = info.st_size
        # its size and one byte more (not the limit: read(n) allocates n bytes first); a file
        # that grew meanwhile is read on, up to one byte past the limit
        data = fh.read(size + 1)
        if len(data) > size:
            data += fh.read(MAX_FILE_BYTES + 1 - len(data))
    if len(data) > MAX_FILE_BYTES:
        raise LimitError(f"file is larger than the limit of {_size(MAX_FILE_BYTES)}", path)
    return data


def _size(n: int) -> str:
    for unit, step in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= step:
            return f"{n / step:.3g} {unit}"
    return f"{n} bytes"


def to_text(data: bytes | str, path: str | None) -> bytes:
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
        text = data
        try:
            data = text.encode("utf-8", "surrogateescape")
        except UnicodeEncodeError:  # a lone surrogate: not text from a file
            data = text.encode("utf-8", "surrogatepass")
    data = bytes(data)
    if data.startswith(_BOM):
        data = data[len(_BOM):]
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise BinaryFileError(
            "file is UTF-16 text (it starts with a UTF-16 byte order mark); expected UTF-8 or ASCII text",
            path,
            1,
        )
    if not data.strip():
        raise EmptyFileError("file is empty, expected text data", path)
    # report the first byte that is not text: a NUL, or one that is not UTF-8
    nul = data.find(b"\0")
    try:
        data.decode("utf-8")
        bad = -1
    except UnicodeDecodeError as exc:
        bad = exc.start
    if 0 <= nul and (bad < 0 or nul < bad):
        raise BinaryFileError(
            "byte 0x00 (NUL): the file is binary, expected text", path, _line_of(data, nul)
        )
    if bad >= 0:
        raise BinaryFileError(
            f"byte 0x{data[bad]:02x} is not valid UTF-8: the file is binary or in another "
            f"encoding, expected UTF-8 or ASCII text",
            path,
            _line_of(data, bad),
        )
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n").replace(b"\r", b"\n")
    data = data if data.endswith(b"\n") else data + b"\n"
    _check_line_lengths(data, path)
    return data


def _check_line_lengths(buf: bytes, path: str | None) -> None:
    """Refuse a line longer than ``MAX_LINE_BYTES`` (without its LF) before any line is split.

    Looks for an LF in each block of ``MAX_LINE_BYTES // 2 + 1`` bytes (one
    ``bytes.find`` per block): every line over the limit holds a whole block,
    so only a block without an LF is looked at more closely.
    """
    limit = MAX_LINE_BYTES
    step = limit // 2 + 1
    start = 0
    while start < len(buf):
        if buf.find(b"\n", start, start + step) >= 0:
            start += step
            continue
        begin = buf.rfind(b"\n", 0, start) + 1
        end = buf.find(b"\n", start)  # buf ends with LF
        if end - begin > limit:
            raise LimitError(
                f"line is {end - begin:,} bytes long, more than the limit of {limit:,} bytes "
                f"(MAX_LINE_BYTES); expected one vertex, face or position per line; refused "
                f"before reading its values",
                path,
                buf.count(b"\n", 0, begin) + 1,
            )
        start = end + 1


#: The bytes ``bytes.split`` and ``strip`` take for blanks within a line (space, TAB, VT, FF).
BLANK = np.zeros(256, bool)
BLANK[[32, 9, 11, 12]] = True

#: Bytes of text looked at at once by :func:`line_heads` (its memory is a few times this).
CHUNK_BYTES = 1 << 24


def line_heads(buf: bytes) -> Iterator[tuple[UInt8Array, UInt8Array]]:
    """The first byte of every line that is not a blank, and the byte after it.

    For counting lines by their keyword however they are indented, without
    splitting the text into lines: numpy on blocks of about ``CHUNK_BYTES``
    whole lines, so memory stays a few times ``CHUNK_BYTES`` whatever the
    size of ``buf``.

    Parameters
    ----------
    buf : bytes
        Text with LF line ends and a final LF (see :func:`to_text`).

    Yields
    ------
    head, after : uint8 arrays
        One entry per line of the block, in order; ``head`` is LF for a
        line of blanks only (``after`` is then the next line's first byte).
    """
    arr = np.frombuffer(buf, np.uint8)
    start = 0
    while start < len(buf):
        stop = buf.rfind(b"\n", start, start + CHUNK_BYTES) + 1
        if stop <= start:  # one line longer than a block
            stop = buf.find(b"\n", start) + 1
        part = arr[start:stop]
        first = np.concatenate(([0], np.flatnonzero(part[:-1] == 10) + 1))  # line starts
        for _ in range(8):  # step over short indentation (an LF is not a blank: every line has one)
            todo = np.flatnonzero(BLANK[part[first]])
            if not len(todo):
                break
            first[todo] += 1
        else:  # longer: the first byte that is not a blank after each of these lines' start
            todo = np.flatnonzero(BLANK[part[first]])
            solid = np.flatnonzero(~BLANK[part])
            first[todo] = solid[np.searchsorted(solid, first[todo])]
        yield part[first], part[np.minimum(first + 1, len(part) - 1)]
        start = stop


def to_lines(data: bytes | str, path: str | None) -> list[bytes]:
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


def _line_of(data: bytes, offset: int) -> int:
    """1-based line of a byte offset, with LF, CRLF or CR line ends."""
    crlf = data.count(b"\r\n", 0, offset)
    return data.count(b"\n", 0, offset) + data.count(b"\r", 0, offset) - crlf + 1


def comment_lines(comments: str | Iterable[str]) -> list[str]:
    """``#`` lines for a file header.

    Parameters
    ----------
    comments : str or iterable of str
        One comment, or several; each line of each comment becomes a line
        ``# text`` (``#`` alone for an empty line).

    Returns
    -------
    list of str
        Without line ends.

    Raises
    ------
    ArrayError
        A comment that is not a string, or holds a NUL character or one
        that cannot be written as UTF-8 (the readers would refuse the file).
    """
    if isinstance(comments, str):
        comments = (comments,)
    lines: list[str] = []
    for comment in comments:
        if not isinstance(comment, str):
            raise ArrayError(f"comments must be strings, got {type(comment).__name__}")
        try:
            comment.encode("utf-8")
        except UnicodeEncodeError:
            raise ArrayError(f"comment {comment!r} cannot be written as UTF-8 text") from None
        if "\0" in comment:
            raise ArrayError(f"comment {comment!r} holds a NUL character, which makes the file binary")
        lines.extend(f"# {line}" if line else "#" for line in comment.splitlines() or [""])
    return lines


def xy_lines(X: np.ndarray, precision: int | None = None) -> list[str]:
    """``x y`` text of every row of an (n, 2) array.

    Parameters
    ----------
    X : (n, 2) float64 array
        Already validated (see :func:`core.mesh.as_vertices`).
    precision : int, optional
        None writes the shortest text that reads back to the same float
        (``repr``: exact round trip, signed zeros kept). An int writes that
        many decimals (``%.6f`` for 6) of the value rounded with
        ``numpy.round``; a value that rounds to zero is written unsigned.

    Returns
    -------
    list of str
        One ``"x y"`` per row, without line ends.

    Raises
    ------
    OptionError
        ``precision`` neither None nor an int >= 0 (an ``ArrayError``).
    """
    if precision is None:
        return [f"{x!r} {y!r}" for x, y in X.tolist()]
    digits = check_integer("precision", precision, minimum=0)
    rounded = np.round(X, digits) + 0.0  # + 0.0 turns -0.0 into 0.0
    return [f"{x:.{digits}f} {y:.{digits}f}" for x, y in rounded.tolist()]


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write text as UTF-8, line ends as they are (LF), replacing the file.

    Not atomic: a reader may see a partial file while it is written, and a
    failure may leave one behind (the app writes into a temporary file or
    folder and renames it, see ``app/atomic.py``).

    Parameters
    ----------
    path : str or os.PathLike
    text : str

    Raises
    ------
    OSError
    """
    with open(os.fspath(path), "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)


def join_lines(lines: list[str]) -> str:
    """The text of lines, each ended by LF."""
    return "\n".join(lines) + "\n"

"""Only regular files are read: FIFOs, devices, directories and sockets are refused at once.

A FIFO without a writer would block ``open`` forever and ``/dev/zero`` never
ends, so each is refused from its ``os.stat`` before it is opened; every
test has a timeout so that a regression fails instead of hanging.
"""

from __future__ import annotations

import os
import socket
import warnings

import pytest

from shapeinterp import core
import shapeinterp.core.textio  # noqa: F401  (loads core.textio)
from tests.support.corpus import CORPUS

pytestmark = [pytest.mark.timeout(20), pytest.mark.skipif(os.name != "posix", reason="POSIX special files")]


@pytest.fixture(scope="module")
def square():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        return core.read_mesh(CORPUS / "mesh_good.obj")


def readers(square):
    return {"read_mesh": core.read_mesh, "read_pose": lambda path: core.read_pose(path, square)}


def _fifo(tmp_path):
    path = tmp_path / "pipe.obj"
    os.mkfifo(path)  # no writer: opening it for reading would block
    return path


def _socket(tmp_path):
    path = tmp_path / "sock.obj"
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(path))
    return path, sock


@pytest.mark.parametrize("reader", ["read_mesh", "read_pose"])
@pytest.mark.parametrize("kind", ["fifo", "/dev/zero", "/dev/urandom", "directory", "socket"])
def test_special_files_are_refused_without_being_read(kind, reader, tmp_path, square, monkeypatch):
    sock = None
    if kind == "fifo":
        path, words = _fifo(tmp_path), "is a FIFO (named pipe), not a regular file"
    elif kind == "directory":
        path, words = tmp_path, "is a directory, not a regular file"
    elif kind == "socket":
        (path, sock), words = _socket(tmp_path), "is a socket, not a regular file"
    else:
        if not os.path.exists(kind):
            pytest.skip(f"no {kind}")
        path, words = kind, "is a character device, not a regular file"
    # a small file limit: a reader that read the device would refuse it with a LimitError instead
    monkeypatch.setattr(core.textio, "MAX_FILE_BYTES", 4096)
    try:
        with pytest.raises(core.ParseError) as info:
            readers(square)[reader](path)
    finally:
        if sock is not None:
            sock.close()
    assert type(info.value) is core.ParseError
    assert str(info.value) == f"{path}: {words}; expected a file to read"
    assert info.value.path == str(path) and info.value.line is None


def test_a_fifo_in_place_of_a_checked_file_does_not_block(tmp_path):
    """The file is opened without blocking and checked again after it is opened."""
    path = _fifo(tmp_path)
    with pytest.raises(core.ParseError, match=r"is a FIFO \(named pipe\), not a regular file"):
        core.textio._read_regular(str(path))


def test_regular_files_still_read(tmp_path, square):
    path = tmp_path / "m.obj"
    path.write_bytes((CORPUS / "mesh_good.obj").read_bytes())
    assert core.read_mesh(path).n_vertices == 5
    link = tmp_path / "link.obj"
    link.symlink_to(path)  # a link to a regular file is read
    assert core.read_mesh(link).n_vertices == 5
    assert core.read_pose(CORPUS / "pose_good.txt", square).shape == (5, 2)

"""Frames as a folder of OBJ files: write_frames and its pair read_frames, and what the export writes."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp import core
from shapeinterp.core import read_frames, write_frames
from shapeinterp.core.frames import frame_file_name
from shapeinterp.app.loading import default_files
from tests.support.cli import run

F = np.array([[0, 1, 2], [0, 2, 3]])
SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
UV = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def poses(k):
    """k poses of the square: stretched by 1/3 more each, the last flat (zero-area triangles are frames too)."""
    X = [SQUARE * [1 + i / 3, 1.0] + 1 / 7 for i in range(k)]
    X[-1] = X[-1] * [1.0, 0.0]
    return np.stack(X)


def test_read_frames_gives_back_what_write_frames_wrote_bit_for_bit(tmp_path):
    X = poses(3)
    paths = write_frames(tmp_path / "out", F, X, uv=UV)
    assert [p.name for p in paths] == ["frame_0000.obj", "frame_0001.obj", "frame_0002.obj"]
    assert paths[1].read_text().startswith("# frame 1 of 3\n") and "vt 1.0 1.0" in paths[1].read_text()
    frames, faces = read_frames(tmp_path / "out")
    assert frames.shape == (3, 4, 2) and frames.dtype == np.float64 and np.array_equal(frames, X)
    assert faces.dtype == np.int64 and np.array_equal(faces, F)


def test_a_list_of_poses_and_own_comments(tmp_path):
    write_frames(tmp_path, F, list(poses(2)), comments=["first", "second"])
    assert (tmp_path / "frame_0001.obj").read_text().startswith("# second\n")
    assert np.array_equal(read_frames(tmp_path)[0], poses(2))


def test_frame_names_grow_past_four_digits():
    assert frame_file_name(7, 10) == "frame_0007.obj"
    assert frame_file_name(7, 10_001) == "frame_00007.obj" and frame_file_name(0, 1, "png") == "frame_0000.png"


@pytest.mark.parametrize("frames, comments, words", [
    (np.zeros((0, 4, 2)), None, "at least one pose"),
    (np.zeros((4, 2)), None, r"shape \(k, n, 2\)"),
    ([SQUARE, SQUARE[:3]], None, "frame 1"),
    (poses(2), ["only one"], "one line per frame"),
])
def test_bad_frames_are_refused_before_anything_is_written(tmp_path, frames, comments, words):
    with pytest.raises(core.ArrayError, match=words):
        write_frames(tmp_path / "out", F, frames, comments=comments)
    assert not (tmp_path / "out").exists()


def test_read_frames_names_what_is_wrong(tmp_path):
    with pytest.raises(core.InputError, match="expected a folder"):
        read_frames(tmp_path / "nowhere")
    with pytest.raises(core.EmptyFileError, match="no frame files"):
        read_frames(tmp_path)
    write_frames(tmp_path, F, poses(3))
    (tmp_path / "frame_0001.obj").unlink()
    with pytest.raises(core.InputError, match=r"frame 1 is missing \(the next file is frame_0002.obj\)"):
        read_frames(tmp_path)
    write_frames(tmp_path, F[::-1], poses(2))
    write_frames(tmp_path / "one", F, poses(1))
    (tmp_path / "frame_0001.obj").write_text((tmp_path / "one" / "frame_0000.obj").read_text())
    with pytest.raises(core.FaceMismatchError, match="frame_0001.obj: the faces differ from frame 0's"):
        read_frames(tmp_path)
    (tmp_path / "frame_0001.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(core.VertexCountError, match="frame_0001.obj: 3 vertices, but frame 0 has 4"):
        read_frames(tmp_path)
    (tmp_path / "frame_0001.obj").write_text("v 0 zero 0\n")
    with pytest.raises(core.ParseError, match="frame_0001.obj:1:"):
        read_frames(tmp_path)


def test_read_frames_reads_the_export_of_the_command_line(tmp_path, capsys):
    mesh_path, pose_path = default_files()
    code, _, err = run(capsys, "export", mesh_path, pose_path, "--out", tmp_path / "objs", "--frames", "3")
    assert code == 0, err
    frames, faces = read_frames(tmp_path / "objs")
    man = core.read_mesh(mesh_path)
    assert frames.shape == (3, man.n_vertices, 2) and np.array_equal(faces, man.faces)
    assert np.array_equal(frames[0], man.vertices)  # t = 0 is the input pose exactly

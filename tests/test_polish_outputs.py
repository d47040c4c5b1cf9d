"""Every output format into a directory that does not exist or takes no new file: the project's error, no traceback."""

from __future__ import annotations

import os

import pytest

from tests.support.cli import one_error, run
from tests.support.paths import ROOT

MAN, POSE = ROOT / "assets" / "man.obj", ROOT / "assets" / "keyframe.txt"
FAST = ("--frames", "3", "--size", "60x50")
#: (command and options, name of the output): every format the command line writes.
FORMATS = [
    (("render",), "a.gif"),
    (("render",), "a.mp4"),
    (("render",), "pngs"),
    (("render",), "a.apng"),
    (("render",), "a.webm"),
    (("render", "--sprite-sheet"), "sheet.png"),
    (("export", "--format", "obj"), "objs"),
    (("export", "--format", "txt"), "poses"),
    (("export", "--format", "json"), "a.json"),
    (("export", "--format", "gltf"), "a.glb"),
    (("export", "--format", "gltf"), "a.gltf"),
]


def _argv(command, target):
    size = FAST if command[0] == "render" else () if "gltf" in command else FAST[:2]  # glTF: its own samples
    return (*command, MAN, POSE, *size, "--out", target)


@pytest.mark.parametrize("command, name", FORMATS)
def test_a_missing_directory_is_refused_before_any_work(capsys, tmp_path, command, name):
    target = tmp_path / "missing" / "deeper" / name  # two levels: a .json file's own folder is made when missing
    code, out, err = run(capsys, *_argv(command, target))
    assert code == 2 and out == ""
    one_error(err, f"the directory {tmp_path / 'missing'}", "does not exist")
    assert os.listdir(tmp_path) == []


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs /proc (a directory that takes no new file)")
@pytest.mark.parametrize("command, name", FORMATS)
def test_a_directory_that_takes_no_file_is_a_write_error(capsys, command, name):
    target = f"/proc/{name}"
    code, out, err = run(capsys, *_argv(command, target))
    assert code == 1
    one_error(err, f"{target}: cannot write it: cannot create a", "in /proc", "no output was written")
    assert "FileNotFoundError" not in err[0] and "Errno" not in err[0]
    assert not os.path.lexists(target)

"""Every refused corpus file, through the app's state object and the command line.

The app must show the reader's message and keep its mesh, pose, mode, t and
anchor; the command line must exit with code 2 and print one line naming the
file and the line.
"""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.app import cli
from shapeinterp.app.loading import default_files
from shapeinterp.app.state import AppState
from tests.support.corpus import CORPUS, EXPECTED, LOADS

REFUSED = sorted(name for name, expected in EXPECTED.items() if expected[0] != LOADS)
GOOD_MESH, GOOD_POSE = CORPUS / "mesh_good.obj", CORPUS / "pose_good.txt"


def inputs(name):
    """The (mesh, pose) pair that makes corpus file ``name`` the broken one."""
    path = CORPUS / name
    return (path, GOOD_POSE) if name.startswith("mesh_") else (GOOD_MESH, path)


def where(name):
    """``name:line`` (or just ``name``) as the message must show it."""
    line = EXPECTED[name][1]
    return f"{name}:{line}:" if line else f"{name}:"


def test_there_are_many_refused_files():
    assert len(REFUSED) >= 30


@pytest.mark.parametrize("name", REFUSED)
def test_app_shows_the_error_and_keeps_its_state(name, man):
    state = AppState(man, *default_files())
    state.set_arap()
    state.playback.set_t(0.37)
    state.set_anchor(17)
    before = (state.mesh, state.Q.copy(), state.mode, state.playback.t, state.anchor, state.mesh_path, state.pose_path)
    X_before = state.frame().X.copy()
    assert state.load_files(*inputs(name)) is False
    assert where(name) in state.error
    mesh, Q, mode, t, anchor, mesh_path, pose_path = before
    assert state.mesh is mesh and np.array_equal(state.Q, Q)
    assert (state.mode, state.playback.t, state.anchor) == (mode, t, anchor)
    assert (state.mesh_path, state.pose_path) == (mesh_path, pose_path)
    assert np.array_equal(state.frame().X, X_before)


@pytest.mark.parametrize("name", REFUSED)
def test_command_line_exits_2_with_one_line(name, capsys):
    mesh, pose = inputs(name)
    code = cli.main(["info", str(mesh), str(pose)])
    out, err = capsys.readouterr()
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("shapeinterp: error: ") and where(name) in lines[0]
    assert "Traceback" not in err and out == ""

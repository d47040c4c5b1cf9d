"""The app's files: loading meshes, poses and scenes keeps everything on error; recent files; mirror."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import pytest

from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.state import AppState



# ---------------------------------------------------------------------- files and errors


def _snapshot(state):
    return (state.mesh, state.Q.copy(), state.mode, state.playback.t, state.anchor, state.mesh_path, state.pose_path)


def _assert_same(state, snap):
    mesh, Q, mode, t, anchor, mesh_path, pose_path = snap
    assert state.mesh is mesh
    np.testing.assert_array_equal(state.Q, Q)
    assert (state.mode, state.playback.t, state.anchor, state.mesh_path, state.pose_path) == (mode, t, anchor, mesh_path,
                                                                                      pose_path)


@pytest.mark.parametrize("text, where", [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", ":4:"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", ":4:"),
    ("", "empty"),
])
def test_bad_mesh_keeps_everything(state, tmp_path, text, where):
    state.set_linear()
    state.playback.set_t(0.3)
    state.set_anchor(9)
    snap = _snapshot(state)
    bad = tmp_path / "bad.obj"
    bad.write_text(text)
    assert not state.load_files(bad, default_files()[1])
    assert str(bad) in state.error and where in state.error
    _assert_same(state, snap)


def test_bad_pose_keeps_everything(state, tmp_path):
    state.playback.set_t(0.7)
    snap = _snapshot(state)
    bad = tmp_path / "pose.txt"
    bad.write_text("0 0\n1 1\n")
    assert not state.load_pose(bad)
    assert "pose.txt" in state.error and "vertices" in state.error
    _assert_same(state, snap)
    state.dismiss_error()
    assert state.error is None


def test_missing_file_keeps_everything(state, tmp_path):
    snap = _snapshot(state)
    assert not state.load_files(tmp_path / "nope.obj", tmp_path / "nope.txt")
    assert "nope.obj" in state.error
    _assert_same(state, snap)


def test_load_error_is_logged(state, tmp_path, caplog):
    with caplog.at_level(logging.ERROR, logger="shapeinterp"):
        state.load_pose(tmp_path / "missing.txt")
    assert "missing.txt" in caplog.text


def test_load_new_files_replaces_mesh_and_resets_anchor(state, assets_dir):
    state.set_anchor(12)
    assert state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert state.n_faces == 1368 and state.anchor == 0 and not state.history.can_undo
    assert state.title().startswith("shapeinterp - bar.obj + bar_bent.txt")
    assert state.fit_requested and state.error is None


def test_load_pose_keeps_anchor_and_shows_mirror_warning(state, tmp_path):
    state.set_anchor(12)
    mirrored = state.Q.copy()
    mirrored[:, 1] *= -1
    path = tmp_path / "mirrored.txt"
    np.savetxt(path, mirrored)
    assert state.load_pose(path)
    assert state.anchor == 12 and state.pose_path == str(path)
    assert "mirrored" in state.warning_line()
    np.testing.assert_allclose(state.Q, load_input(*default_files()).pose.positions, atol=1e-6)


def test_unused_vertex_warning_in_status(tmp_path):
    mesh_path, pose_path = default_files()
    obj = tmp_path / "unused.obj"
    obj.write_text(mesh_path.read_text() + "\nv 5 5 0\n")
    pose = tmp_path / "pose.txt"
    pose.write_text(pose_path.read_text() + "\n5 5\n")
    st = AppState(load_input(obj, pose), obj, pose)
    assert "unused" in st.warning_line() or "no triangle" in st.warning_line()


def test_typed_path_in_a_file_dialog(monkeypatch, tmp_path):
    from shapeinterp.app.loading import typed_path

    monkeypatch.setenv("HOME", str(tmp_path))
    assert typed_path("/data/assets", "/home/me/art/badnum.obj") == Path("/home/me/art/badnum.obj")
    assert typed_path("/data/assets", "~/art/a.obj") == tmp_path / "art" / "a.obj"
    assert typed_path("/data/assets", "sub/a.obj") == Path("/data/assets/sub/a.obj")


def test_a_bad_mesh_is_reported_before_a_pose_is_asked_for(state, tmp_path):
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0\nv 1 x\n")
    assert state.read_mesh(broken) is None and state.error.startswith(f"{broken}:2: ")
    mesh, notes = state.read_mesh(default_files()[0])
    assert mesh.n_vertices == 379 and notes == ()
    assert state.load_files(*default_files(), mesh=(mesh, notes)) and state.mesh is mesh


def test_warnings_can_be_dismissed_and_are_replaced_on_the_next_load(state):
    assert not state.set_anchor(999999)
    assert "anchor vertex 999999 is outside" in state.warning_line()
    state.close_help()  # Esc with no help or error shown: the warnings go
    assert state.warning_line() == ""
    assert not state.set_anchor(999999)
    assert state.load_pose(default_files()[1])  # a new load replaces the old notice
    assert "999999" not in state.warning_line()
    state.toggle_help()
    state.close_help()  # Esc closes the help first, warnings stay
    assert not state.help_visible


def test_recent_files_kept_newest_first(man, tmp_path):
    from shapeinterp.app.recent import RecentFiles
    path = tmp_path / "cfg" / "recent.json"
    recent = RecentFiles(path, limit=3)
    st = AppState(man, *default_files(), recent=recent)
    mesh, pose = (str(Path(p).resolve()) for p in default_files())
    assert RecentFiles(path).entries == [(mesh, pose)], "saved at the first load"
    for i in range(4):
        recent.add(tmp_path / f"m{i}.obj", tmp_path / f"p{i}.txt")
    recent.add(mesh, pose)  # opened again: moves to the front, no duplicate
    again = RecentFiles(path, limit=3).entries
    assert again[0] == (mesh, pose) and len(again) == 3 and len(set(again)) == 3
    assert st.open_recent(0) and st.mesh_path == mesh
    assert not st.open_recent(1) and "m3.obj" in st.error  # a file since deleted: a clear error, state kept


def test_recent_files_tolerate_a_broken_file(tmp_path, caplog):
    from shapeinterp.app.recent import RecentFiles
    path = tmp_path / "recent.json"
    for text in ("{not json", '{"recent": 3}', '[1, 2]', '{"recent": [["a", 1], "b"]}'):
        path.write_text(text)
        with caplog.at_level(logging.WARNING):
            assert RecentFiles(path).entries == []
    assert "recent files not read" in caplog.text
    (tmp_path / "ro").mkdir()
    (tmp_path / "ro").chmod(0o500)
    try:
        recent = RecentFiles(tmp_path / "ro" / "sub" / "recent.json")
        assert recent.add("a.obj", "b.txt")  # cannot save: logged, kept in memory
    finally:
        (tmp_path / "ro").chmod(0o700)


def test_mirror_choice_reloads_the_pose(tmp_path, man):
    from shapeinterp.core import write_pose
    flipped = man.pose.positions * [1.0, -1.0]
    write_pose(tmp_path / "down.txt", flipped)
    mesh_path = default_files()[0]
    st = AppState(load_input(mesh_path, tmp_path / "down.txt", interface="app"), mesh_path, tmp_path / "down.txt")
    np.testing.assert_allclose(st.Q, man.pose.positions)  # auto: corrected
    assert any("mirrored" in w and "(use mirror: never beside the anchor" in w for w in st.warnings), st.warnings
    assert st.set_mirror("never") and st.mirror == "never"
    np.testing.assert_allclose(st.Q, flipped)
    assert st.set_mirror("flip-x")
    np.testing.assert_allclose(st.Q, flipped * [-1.0, 1.0])
    (tmp_path / "down.txt").write_text("garbage\n")
    assert not st.set_mirror("auto") and st.mirror == "flip-x" and st.error


def test_a_scene_naming_its_image_opens_showing_its_texture(state, assets_dir):
    assert state.display.color != "texture"
    assert state.open_scene(assets_dir / "man_textured.json")
    assert state.display.color == "texture" and state.texture() is not None


def test_a_scene_without_an_image_keeps_the_colours(state, assets_dir):
    color = state.display.color
    assert state.open_scene(assets_dir / "wave.json")
    assert state.display.color == color


def test_a_scene_plays_at_its_own_fps_so_its_seconds_take_seconds(state, assets_dir, tmp_path):
    scene = json.loads((assets_dir / "wave.json").read_text())
    scene["fps"] = 10.0  # 2.8 s: 28 frame steps
    scene["mesh"] = str(assets_dir / scene["mesh"])
    for key in scene["keys"]:
        if isinstance(key.get("pose"), str):
            key["pose"] = str(assets_dir / key["pose"])
    path = tmp_path / "slow.json"
    path.write_text(json.dumps(scene))
    assert state.open_scene(path), state.error
    assert state.playback.frames == state.seq.frame_count() and state.playback.fps == 10.0
    state.playback.playing = True
    assert state.playback.tick(1.0)  # one second of the clock
    assert state.time - state.seq.start == pytest.approx(1.0)


def test_file_dialogs_start_in_the_last_folder_else_the_working_directory_not_the_bundled_assets(tmp_path,
                                                                                                  monkeypatch):
    from shapeinterp.app.gui.dialogs import start_folder
    from tests.support.paths import ASSETS as ASSETS_DIR
    monkeypatch.chdir(tmp_path)
    assert start_folder(None, ASSETS_DIR / "man.obj") == tmp_path  # the bundled man: the working directory
    assert start_folder(None, tmp_path / "sub" / "a.obj") == tmp_path / "sub"  # the user's file: its folder
    assert start_folder(tmp_path / "last", ASSETS_DIR / "man.obj") == tmp_path / "last"  # a file chosen before

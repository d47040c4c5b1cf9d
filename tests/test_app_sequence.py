"""The app's sequence of keys (app/sequence.py and the state's scene and key actions), without a window."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapeinterp.app.loading import default_files
from shapeinterp.app.state import AppState
from shapeinterp.core import ARAPInterpolator, LinearInterpolator, read_scene
from tests.support.paths import ASSETS

WAVE = ASSETS / "wave.json"


@pytest.fixture
def state(man):
    return AppState(man, *default_files())


def test_two_poses_are_the_two_pose_interpolators(state, man):
    P, Q, F = man.mesh.vertices, man.pose.positions, man.mesh.faces
    arap, linear = ARAPInterpolator(P, Q, F), LinearInterpolator(P, Q, F)
    assert state.seq_is_two_pose() and state.time_text() == "t = 0.000"
    for t in (0.0, 0.3, 0.5, 1.0):
        state.playback.set_t(t)
        for mode, ref in (("arap", arap), ("linear", linear)):
            state.set_mode(mode, reset=False)
            np.testing.assert_allclose(state.frame().X, ref.at(t), rtol=0, atol=1e-12)
    state.playback.set_t(1.0)
    np.testing.assert_array_equal(state.frame().X, Q)  # the key itself, bit for bit


def test_open_scene_edit_keys_and_refusals(state):
    assert state.open_scene(WAVE)
    seq = state.seq
    assert len(seq.keys) == 5 and not state.seq_is_two_pose() and state.time_text().endswith(" s")
    assert state.playback.frames == seq.frame_count()
    state.next_key(1)
    assert state.selected_key == 1 and state.time == pytest.approx(seq.times[1])
    # a key's time stays between its neighbours; the message says so and nothing changes
    assert not state.set_key_time(seq.times[2] + 0.1)
    assert "between its neighbours" in state.status_message and state.seq is seq
    assert state.set_key_time((seq.times[0] + seq.times[2]) / 2)
    assert state.seq.times[1] == pytest.approx((seq.times[0] + seq.times[2]) / 2)
    assert state.set_key_easing("easeOutBack") and state.seq.keys[1].easing.name == "easeOutBack"
    assert not state.set_key_easing("wobbly") and "wobbly" in state.status_message
    assert state.set_interpolation("piecewise") and state.seq.interpolation == "piecewise"
    # a key from the current frame, at the current time; none where a key is already
    state.set_time((state.seq.times[2] + state.seq.times[3]) / 2)
    X = state.frame().X.copy()
    assert state.add_key_from_frame() and len(state.seq.keys) == 6
    np.testing.assert_array_equal(state.frame().X, X)  # the new key is the frame it was made from
    assert not state.add_key_from_frame() and "already at" in state.status_message
    while len(state.seq.keys) > 2:
        assert state.delete_key(0)
    assert not state.delete_key(0) and "at least two keys" in state.status_message
    assert not state.set_mirror("never") and "per key" in state.status_message


def test_save_scene_writes_frame_keys_and_reopens_the_same_frames(state, tmp_path):
    assert state.open_scene(WAVE)
    state.set_time(0.5)
    assert state.add_key_from_frame()
    assert state.add_key_from_file(default_files()[1], time=0.25)
    times = np.linspace(0.0, 1.0, 7)
    before = [state.frame_at("arap", t).X for t in times]
    out = tmp_path / "scenes" / "mine"  # no extension typed: .json is added
    out.parent.mkdir()
    assert state.save_scene(out)
    saved = out.with_name("mine.json")
    assert saved.is_file() and state.document.path == str(saved)
    doc = json.loads(saved.read_text())
    frame_keys = [k for k in doc["keys"] if k["pose"] and k["pose"].startswith("mine.key")]
    assert len(frame_keys) == 1 and (saved.parent / frame_keys[0]["pose"]).is_file()
    assert read_scene(saved).keys[0].pose is None  # the rest pose stays "pose": null
    assert state.open_scene(saved)
    after = [state.frame_at("arap", t).X for t in times]
    for a, b in zip(before, after):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)  # the frame key went through a text file: 17 digits
    assert not state.save_scene(tmp_path / "missing" / "x.json") and "x.json" in state.status_message


def test_recent_lists_scenes(man, tmp_path):
    from shapeinterp.app.recent import RecentFiles
    recent = RecentFiles(tmp_path / "recent.json")
    state = AppState(man, *default_files(), recent=recent)
    assert state.open_scene(WAVE)
    assert recent.entries[0] == (str(WAVE), "")
    assert state.load_files(*default_files()) and state.seq_is_two_pose()
    assert state.open_recent(1) and state.document.path == str(WAVE)


def test_export_of_an_edited_scene(state, tmp_path):
    from shapeinterp.app.export import export_animation
    assert state.open_scene(WAVE)
    state.set_time(0.5)
    assert state.add_key_from_frame()
    state.playback.set_frames(9)
    out = export_animation(state.export_job(tmp_path / "wave", "txt", "arap", 30, (64, 64), False))
    frames = sorted(out.glob("*.txt"))
    assert len(frames) == 9
    from shapeinterp.core import read_pose
    last = read_pose(frames[-1], state.mesh, "never")
    np.testing.assert_allclose(last, state.seq.keys[-1].pose, atol=1e-9)
    gif = export_animation(state.export_job(tmp_path / "wave.gif", "gif", "both", 30, (64, 64), True))
    assert gif.stat().st_size > 0


def test_pose_mode_sets_and_replaces_keys(man, tmp_path):
    from shapeinterp.app.loading import load_input
    bar = load_input(ASSETS / "bar.obj", ASSETS / "bar_bent.txt")
    state = AppState(bar, ASSETS / "bar.obj", ASSETS / "bar_bent.txt")
    V = bar.mesh.vertices
    left, right = int(np.argmin(V[:, 0])), int(np.argmax(V[:, 0]))
    state.playback.set_t(0.5)
    state.toggle_pose_mode()
    assert state.posing is not None and not state.playback.playing
    np.testing.assert_array_equal(state.frame().X, state.frame_at("arap", 0.5).X)  # edits from the frame shown
    editor = state.posing
    assert editor.add_vertex_handle(left) == 0 and editor.add_vertex_handle(right) == 1
    before = editor.pose.copy()
    editor.move_handle(1, editor.targets[1] + [0.0, 1.0])
    state.pose_changed()
    moved = state.frame().X.copy()
    assert not np.array_equal(moved, before)
    assert state.undo() and np.array_equal(state.frame().X, before)  # U undoes the drag in Pose mode
    assert state.redo() and np.array_equal(state.frame().X, moved)
    assert state.set_key_from_pose() and len(state.seq.keys) == 3 and state.seq.times[1] == 0.5
    np.testing.assert_array_equal(state.seq.keys[1].pose, moved)
    editor.move_handle(1, editor.targets[1] + [0.0, 0.5])
    assert state.set_key_from_pose() and len(state.seq.keys) == 3, "a key at this time is replaced"
    assert state.seq.keys[1].handles == (left, right), "the key keeps the handles it was posed with"
    assert state.delete_handle() and len(state.posing.handles) == 1
    state.toggle_pose_mode()
    assert state.posing is None
    np.testing.assert_array_equal(state.frame().X, state.seq.keys[1].pose)  # the key is in place at t = 0.5
    state.toggle_pose_mode()  # Pose mode on that key again: its handles are back, the pose unmoved
    assert state.posing.handles == (left, right)
    np.testing.assert_array_equal(state.posing.pose, state.seq.keys[1].pose)
    state.leave_pose_mode()
    saved = tmp_path / "posed.json"
    assert state.save_scene(saved)
    assert json.loads(saved.read_text())["keys"][1]["handles"] == [left, right]
    assert state.open_scene(saved)
    state.playback.set_t(0.5)
    state.toggle_pose_mode()  # the saved scene's key: its handles came back from the file
    assert state.posing.handles == (left, right)
    np.testing.assert_array_equal(state.posing.pose, state.seq.keys[1].pose)
    state.leave_pose_mode()
    state.playback.set_t(0.25)
    state.toggle_pose_mode()
    assert state.posing.handles == (left, right), "between keys Pose mode starts with the nearest posed key's pins"
    np.testing.assert_array_equal(state.posing.targets, state.frame_at("arap", 0.25).X[[left, right]])


def _drawing(path):
    """A red disc with a blue half, on transparency: a drawing to mesh."""
    from PIL import Image, ImageDraw
    image = Image.new("RGBA", (240, 160), (0, 0, 0, 0))
    draw = ImageDraw.Draw(image)
    draw.ellipse((20, 20, 140, 140), fill=(220, 40, 40, 255))
    draw.rectangle((80, 20, 220, 80), fill=(40, 60, 220, 255))
    image.save(path)
    return path


def test_new_mesh_from_image_opens_it_textured(state, tmp_path):
    image = _drawing(tmp_path / "art.png")
    (tmp_path / "art_mesh.obj").write_text("# someone's file\n")  # taken: the next free name is used
    assert state.new_mesh_from_image(image)
    assert state.mesh_path == str(tmp_path / "art_mesh1.obj") and (tmp_path / "art_mesh1.mtl").is_file()
    assert (tmp_path / "art_mesh.obj").read_text() == "# someone's file\n"
    assert state.display.color == "texture" and state.texture() is not None
    assert state.n_faces > 100 and state.mesh.uv is not None
    np.testing.assert_array_equal(state.Q, state.mesh.vertices)  # ready to pose
    assert not state.new_mesh_from_image(tmp_path / "missing.png") and "missing.png" in state.error
    assert state.mesh_path == str(tmp_path / "art_mesh1.obj"), "a failed meshing keeps the mesh"


def test_texture_is_refused_without_one(state):
    assert not state.show_texture() and "has no texture" in state.status_message
    assert state.display.color == "distortion"


def test_obj_frames_keep_texture_coordinates(tmp_path):
    from shapeinterp.app.export import export_animation
    from shapeinterp.app.loading import load_input
    from shapeinterp.core import read_mesh
    loaded = load_input(ASSETS / "man_textured.obj", ASSETS / "man_textured_key1.txt")
    state = AppState(loaded, ASSETS / "man_textured.obj", ASSETS / "man_textured_key1.txt")
    state.playback.set_frames(3)
    out = export_animation(state.export_job(tmp_path / "frames", "obj", "arap", 30, (64, 64), False))
    frame = read_mesh(sorted(out.glob("*.obj"))[1])
    np.testing.assert_allclose(frame.uv, loaded.mesh.uv, atol=1e-9)


def test_saved_handles_the_solver_refuses_are_dropped_with_a_notice(tmp_path):
    """A scene's handles that pass the file's checks but not the solver's (two rigid regions sharing a triangle)
    leave Pose mode without handles, and the status line says why (they vanished silently)."""
    from shapeinterp.app.loading import load_input
    from shapeinterp.core import read_mesh
    mesh = read_mesh(ASSETS / "bar.obj")
    a, b, c = (int(v) for v in mesh.faces[0])
    other = int(next(v for v in mesh.faces[1] if v not in (a, b, c)))
    scene = tmp_path / "bar.json"
    scene.write_text(json.dumps({"format": "shapeinterp-scene", "version": 1, "mesh": str(ASSETS / "bar.obj"),
                                 "keys": [{"time": 0, "pose": None},
                                          {"time": 1, "pose": str(ASSETS / "bar_bent.txt"),
                                           "handles": [[a, b], [c, other]]}]}))
    state = AppState(load_input(ASSETS / "bar.obj", ASSETS / "bar_bent.txt"), ASSETS / "bar.obj",
                     ASSETS / "bar_bent.txt")
    assert state.open_scene(scene)
    state.playback.set_t(1.0)
    state.toggle_pose_mode()
    assert state.posing is not None and state.posing.handles == ()
    assert "key 2's handles are not used: handles[0] and handles[1] are regions that share triangle" in \
        state.status_message

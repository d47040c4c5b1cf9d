"""Scene files: the corpus of bad scenes (exact messages), round trips, paths and loading.

``tests/corpus/scenes`` holds one scene file per problem; :data:`EXPECTED`
gives what reading it (``read_scene`` then ``load_scene``, run in that
folder so that messages name files as given) must raise, with the exact
message, or :data:`LOADS`. The scenes use the corpus's ``mesh_good.obj``
(a unit square of 5 vertices) and its pose files.
"""

from __future__ import annotations

import dataclasses
import json
import os
import warnings
from pathlib import Path

import numpy as np
import pytest

from shapeinterp.core import (
    ArrayError,
    BinaryFileError,
    EmptyFileError,
    KeyframeInterpolator,
    ParseError,
    SceneError,
    VertexCountError,
    read_mesh,
    read_pose,
)
from shapeinterp.core.easing import Easing
from shapeinterp.core.scene import Scene, SceneKey, format_scene, load_scene, parse_scene, read_scene, scene_of, write_scene

from .support.paths import CORPUS

SCENES = CORPUS / "scenes"
LOADS = "loads"

#: file -> LOADS or (exception class, exact message)
EXPECTED = {
    'scene_anchor_float.json': (SceneError, "scene_anchor_float.json: anchor: expected a 0-based vertex index, a non-empty list of them, 'centroid' or null, got 1.5"),
    'scene_anchor_huge.json': (SceneError, "scene_anchor_huge.json: anchor: expected a 0-based vertex index, a non-empty list of them, 'centroid' or null, got 10000000000000000000... (401 digits, beyond the largest number, 1.8e+308)"),
    'scene_anchor_range.json': (SceneError, 'scene_anchor_range.json: anchor: anchor vertex 99 is outside 0..4 (the mesh has 5 vertices)'),
    'scene_bezier_short.json': (SceneError, 'scene_bezier_short.json: keys[0].easing: expected an easing name (linear, hold, easeInSine, easeOutSine, ..., see core.easing.EASINGS) or a cubic Bezier [x1, y1, x2, y2] with x1 and x2 in [0, 1], got [0.5, 0, 0.5]'),
    'scene_bezier_huge.json': (SceneError, 'scene_bezier_huge.json: keys[0].easing: expected an easing name (linear, hold, easeInSine, easeOutSine, ..., see core.easing.EASINGS) or a cubic Bezier [x1, y1, x2, y2] with x1 and x2 in [0, 1], got [0.5, 1e999 (beyond the largest number, 1.8e+308), 0.5, 1]'),
    'scene_bezier_x.json': (SceneError, 'scene_bezier_x.json: keys[0].easing: a cubic Bezier easing needs x1 and x2 in [0, 1] (so that it is a function of time), got [1.5, 0, 0.5, 1]'),
    'scene_binary.json': (BinaryFileError, 'scene_binary.json:2: byte 0x00 (NUL): the file is binary, expected text'),
    'scene_duplicate_field.json': (SceneError, "scene_duplicate_field.json: field 'time' appears twice in one object; give each field once"),
    'scene_easing_case.json': (SceneError, "scene_easing_case.json: keys[0].easing: unknown easing 'easeoutback' (did you mean 'easeOutBack'?); expected an easing name (linear, hold, easeInSine, easeOutSine, ..., see core.easing.EASINGS) or a cubic Bezier [x1, y1, x2, y2] with x1 and x2 in [0, 1]"),
    'scene_easing_unknown.json': (SceneError, "scene_easing_unknown.json: keys[0].easing: unknown easing 'easeInOutSin'; expected an easing name (linear, hold, easeInSine, easeOutSine, ..., see core.easing.EASINGS) or a cubic Bezier [x1, y1, x2, y2] with x1 and x2 in [0, 1]"),
    'scene_empty.json': (EmptyFileError, 'scene_empty.json: file is empty, expected text data'),
    'scene_fps_zero.json': (SceneError, 'scene_fps_zero.json: fps: expected a positive number of frames per second, got 0'),
    'scene_fps_huge.json': (SceneError, 'scene_fps_huge.json: fps: expected at most 240 frames per second, got 1000000000.0'),
    'scene_fps_inf.json': (SceneError, 'scene_fps_inf.json: fps: expected a positive number of frames per second, got 1e999 (beyond the largest number, 1.8e+308)'),
    'scene_good.json': LOADS,
    'scene_handles_empty_region.json': (SceneError, 'scene_handles_empty_region.json: keys[0].handles[1]: expected a 0-based vertex index (a pin) or a non-empty list of them (a rigid region), got a list of 0'),
    'scene_handles_float.json': (SceneError, 'scene_handles_float.json: keys[1].handles[0]: expected a 0-based vertex index (a pin) or a non-empty list of them (a rigid region), got 1.5'),
    'scene_handles_huge.json': (SceneError, 'scene_handles_huge.json: keys[0].handles[1][1]: expected a 0-based vertex index (of a rigid region), got 1e999 (beyond the largest number, 1.8e+308)'),
    'scene_handles_object.json': (SceneError, 'scene_handles_object.json: keys[1].handles: expected a list of handles, got an object'),
    'scene_handles_repeated.json': (SceneError, 'scene_handles_repeated.json: keys[1].handles[2]: vertex 1 is in handles[1] already: each vertex may be in one handle, once'),
    'scene_handles_range.json': (SceneError, 'scene_handles_range.json: keys[1].handles[1]: vertex 99 is not in the mesh, which has 5 vertices (0..4)'),
    'scene_image_no_uv.json': (SceneError, "scene_image_no_uv.json: image: ../mesh_good.obj has no texture coordinates (OBJ 'vt' lines, faces 'f v/vt') to map the image with; give a mesh made by 'shapeinterp mesh', or no image"),
    'scene_image_number.json': (SceneError, "scene_image_number.json: image: expected the mesh's texture image (PNG) or null (a path relative to the scene file), got 12"),
    'scene_integer_huge.json': (SceneError, 'scene_integer_huge.json: keys[1].time: expected a number of seconds, got 99999999999999999999... (5,000 digits, beyond the largest number, 1.8e+308)'),
    'scene_interpolation.json': (SceneError, 'scene_interpolation.json: interpolation: expected one of piecewise, smooth, got "cubic"'),
    'scene_key_not_object.json': (SceneError, 'scene_key_not_object.json: keys[0]: expected an object with a time and a pose, got 0'),
    'scene_key_unknown_field.json': (SceneError, 'scene_key_unknown_field.json: keys[1].tme: unknown field; expected one of time, pose, easing, mirror, turns, handles'),
    'scene_keys_object.json': (SceneError, 'scene_keys_object.json: keys: expected a list of at least 2 keys, got an object'),
    'scene_list.json': (SceneError, 'scene_list.json: expected a JSON object (the scene), got a list of 2'),
    'scene_mesh_surrogate.json': (SceneError, "scene_mesh_surrogate.json: mesh: expected the mesh file (OBJ), got a name with '\\ud800' at character 9, which no file name can hold"),
    'scene_mesh_number.json': (SceneError, 'scene_mesh_number.json: mesh: expected the mesh file (OBJ) (a path relative to the scene file), got 3'),
    'scene_method.json': (SceneError, 'scene_method.json: method: expected one of linear, arap, got "spline"'),
    'scene_minimal.json': LOADS,
    'scene_mirror.json': (SceneError, 'scene_mirror.json: keys[1].mirror: expected one of auto, never, flip-y, flip-x, got "flip"'),
    'scene_missing_mesh.json': (ParseError, 'nowhere.obj: cannot read file: No such file or directory (mesh of scene_missing_mesh.json)'),
    'scene_missing_pose.json': (ParseError, 'arm_up.txt: cannot read file: No such file or directory (keys[1].pose of scene_missing_pose.json)'),
    'scene_nested_deep.json': (SceneError, 'scene_nested_deep.json:2: lists and objects nested more than 32 deep (column 41); a scene nests 4 deep: the scene, its keys, a key, a region of its handles'),
    'scene_no_format.json': (SceneError, "scene_no_format.json: format: expected 'shapeinterp-scene', got nothing"),
    'scene_no_mesh.json': (SceneError, 'scene_no_mesh.json: mesh: missing; expected the mesh file (OBJ)'),
    'scene_not_json.json': (SceneError, 'scene_not_json.json:1: not valid JSON: Expecting property name enclosed in double quotes (column 2)'),
    'scene_one_key.json': (SceneError, 'scene_one_key.json: keys: expected a list of at least 2 keys, got a list of 1'),
    'scene_pose_count.json': (VertexCountError, "../pose_one_too_few.txt:4: pose has 4 vertices but the mesh ../mesh_good.obj has 5: expected one 'x y' line per mesh vertex (the file ends after vertex 4) (keys[1].pose of scene_pose_count.json)"),
    'scene_pose_number.json': (SceneError, 'scene_pose_number.json: keys[1].pose: expected a pose file or null (a path relative to the scene file), got 7'),
    'scene_time_equal.json': (SceneError, 'scene_time_equal.json: keys[1].time: must be greater than keys[0].time (0.0), got 0.0'),
    'scene_time_huge.json': (SceneError, 'scene_time_huge.json: keys[1].time: expected a number of seconds, got 1e999 (beyond the largest number, 1.8e+308)'),
    'scene_time_long.json': LOADS,  # 1e300 s: it loads (``info`` reports it); rendering it needs --frames
    'scene_time_span.json': (SceneError, 'scene_time_span.json: keys: keys[0].time to keys[1].time span inf s (-1e+308 to 1e+308); expected at most 3.7e+305 s, so that its frames at up to 240 fps can be counted'),
    'scene_time_missing.json': (SceneError, "scene_time_missing.json: keys[1].time: missing; expected the key's time in seconds"),
    'scene_time_nan.json': (SceneError, 'scene_time_nan.json: NaN is not a JSON number; expected finite numbers'),
    'scene_time_order.json': (SceneError, 'scene_time_order.json: keys[2].time: must be greater than keys[1].time (1.0), got 0.5'),
    'scene_time_string.json': (SceneError, 'scene_time_string.json: keys[1].time: expected a number of seconds, got "1"'),
    'scene_trailing_comma.json': (SceneError, 'scene_trailing_comma.json:3: not valid JSON: Expecting value (column 29)'),
    'scene_turns_float.json': (SceneError, 'scene_turns_float.json: keys[0].turns: expected a whole number of turns within +-1,000,000, got 0.5'),
    'scene_turns_huge.json': (SceneError, 'scene_turns_huge.json: keys[0].turns: expected a whole number of turns within +-1,000,000, got -1e999 (beyond the largest number, 1.8e+308)'),
    'scene_turns_last.json': (SceneError, 'scene_turns_last.json: keys[2].turns: the last key starts no segment, so it takes no turns, got 1'),
    'scene_unknown_field.json': (SceneError, 'scene_unknown_field.json: fsp: unknown field; expected one of format, version, mesh, image, fps, method, interpolation, anchor, weights, stretch, keys'),
    'scene_version_2.json': (SceneError, 'scene_version_2.json: version: expected 1 (the version this reader knows), got 2'),
    'scene_version_float.json': (SceneError, 'scene_version_float.json: version: expected 1 (the version this reader knows), got 1.0'),
    'scene_version_huge.json': (SceneError, 'scene_version_huge.json: version: expected 1 (the version this reader knows), got 10000000000000000000... (401 digits, beyond the largest number, 1.8e+308)'),
    'scene_wrong_format.json': (SceneError, 'scene_wrong_format.json: format: expected \'shapeinterp-scene\', got "shapeinterp"'),
}


def test_the_corpus_and_the_table_agree():
    files = {p.name for p in SCENES.iterdir() if p.suffix == ".json"}
    assert files == set(EXPECTED), files ^ set(EXPECTED)
    assert sum(result != LOADS for result in EXPECTED.values()) >= 15


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_corpus_scene(name, monkeypatch):
    monkeypatch.chdir(SCENES)
    expected = EXPECTED[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if expected == LOADS:
            loaded = load_scene(read_scene(name))
            assert len(loaded.poses) == len(loaded.scene.keys)
            loaded.interpolator().at(0.5)
            return
        kind, message = expected
        with pytest.raises(kind) as info:
            load_scene(read_scene(name))
    assert type(info.value) is kind
    assert str(info.value) == message


def test_the_good_scene_reads_as_written(monkeypatch):
    monkeypatch.chdir(SCENES)
    scene = read_scene("scene_good.json")
    assert scene.mesh == Path("../mesh_good.obj")
    assert scene.times == (0.0, 1.0, 2.5) and scene.duration == 2.5
    assert (scene.fps, scene.method, scene.interpolation, scene.anchor, scene.weights, scene.stretch) == (
        24.0, "arap", "smooth", 4, "area", "log")
    assert scene.keys[0] == SceneKey(0.0, None, Easing("linear"), "auto", 1)
    assert scene.keys[1] == SceneKey(1.0, Path("../pose_good.txt"), Easing("easeInOutSine"), "never", 0, (0, (2, 3)))
    assert scene.keys[2].easing == Easing("bezier", (0.42, 0.0, 0.58, 1.0))
    loaded = load_scene(scene)
    mesh = read_mesh("../mesh_good.obj")
    assert np.array_equal(loaded.poses[0], mesh.vertices)
    assert np.array_equal(loaded.poses[1], read_pose("../pose_good.txt", mesh, "never"))
    seq = loaded.interpolator()
    assert isinstance(seq, KeyframeInterpolator)
    assert seq.turns == (1, 0) and seq.interpolation == "smooth" and seq.stretch == "log" and seq.anchor == 4
    assert np.array_equal(seq.at(1.0), loaded.poses[1])


def test_defaults_of_a_minimal_scene(monkeypatch):
    monkeypatch.chdir(SCENES)
    scene = read_scene("scene_minimal.json")
    assert (scene.fps, scene.method, scene.interpolation, scene.anchor, scene.weights, scene.stretch) == (
        30.0, "arap", "piecewise", None, "uniform", "linear")
    assert [key.easing for key in scene.keys] == [Easing("linear")] * 2


def _resolved(scene):
    """The scene with every path made absolute, to compare scenes read from different folders."""
    keys = tuple(dataclasses.replace(k, pose=None if k.pose is None else k.pose.resolve()) for k in scene.keys)
    return dataclasses.replace(scene, mesh=scene.mesh.resolve(), keys=keys)


def test_round_trip_into_another_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(SCENES)
    scene = read_scene("scene_good.json")
    same = tmp_path / "a" / "copy.json"
    same.parent.mkdir()
    write_scene(same, scene)
    again = read_scene(same)
    assert _resolved(again) == _resolved(scene)  # the same files, written relative to the new folder
    text = json.loads(same.read_text())
    assert text["mesh"] == os.path.relpath(SCENES.parent / "mesh_good.obj", same.parent)
    assert text["keys"][1] == {"time": 1.0, "pose": os.path.relpath(SCENES.parent / "pose_good.txt", same.parent),
                               "easing": "easeInOutSine", "mirror": "never", "handles": [0, [2, 3]]}
    assert format_scene(again, same) == same.read_text()  # writing what was read gives the same text
    loaded, reloaded = load_scene(scene), load_scene(again)
    for a, b in zip(loaded.poses, reloaded.poses):
        assert np.array_equal(a, b)


def test_paths_are_relative_to_the_scene_file_not_the_working_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scene = read_scene(SCENES / "scene_minimal.json")
    assert scene.mesh.resolve() == (CORPUS / "mesh_good.obj").resolve()
    assert load_scene(scene).mesh.n_vertices == 5


def test_absolute_paths_are_kept(tmp_path):
    mesh = (CORPUS / "mesh_good.obj").resolve()
    text = json.dumps({"format": "shapeinterp-scene", "version": 1, "mesh": str(mesh),
                       "keys": [{"time": 0, "pose": None}, {"time": 1, "pose": None}]})
    scene = parse_scene(text, tmp_path / "s.json")
    assert scene.mesh == mesh


def test_scene_of_builds_the_command_line_scene():
    scene = scene_of("m.obj", ["a.txt", "b.txt"], times=[0, 1, 2.5], easing="easeInOutSine", fps=12, turns=1)
    assert scene.times == (0.0, 1.0, 2.5)
    assert [k.pose for k in scene.keys] == [None, Path("a.txt"), Path("b.txt")]
    assert [k.turns for k in scene.keys] == [1, 1, 0]
    assert scene.fps == 12 and scene.keys[0].easing == Easing("easeInOutSine")
    assert scene_of("m.obj", ["a.txt"]).times == (0.0, 1.0)
    with pytest.raises(ArrayError, match=r"keys\[2\].time: must be greater than keys\[1\].time \(1.0\), got 0.5"):
        scene_of("m.obj", ["a", "b"], times=[0, 1, 0.5])
    with pytest.raises(ArrayError, match="expected 3 times"):
        scene_of("m.obj", ["a", "b"], times=[0, 1])


def test_handles_given_as_numpy_integers_are_written_as_json_numbers(tmp_path):
    keys = (SceneKey(0.0), SceneKey(1.0, handles=(np.int64(2), (np.int32(0), np.int64(1)))))
    path = tmp_path / "h.json"
    write_scene(path, Scene(mesh=CORPUS / "mesh_good.obj", keys=keys))
    assert json.loads(path.read_text())["keys"][1]["handles"] == [2, [0, 1]]
    assert read_scene(path).keys[1].handles == (2, (0, 1))


def test_negative_and_positive_turns_survive_a_write_and_a_read(tmp_path):
    """A key's turns are written whenever they are not 0: negative ones too (not only ``turns > 0``)."""
    keys = (SceneKey(0.0, turns=-2), SceneKey(1.0, turns=3), SceneKey(2.0, turns=0), SceneKey(3.0))
    scene = Scene(mesh=CORPUS / "mesh_good.obj", keys=keys)
    path = tmp_path / "turns.json"
    write_scene(path, scene)
    assert [key.get("turns") for key in json.loads(path.read_text())["keys"]] == [-2, 3, None, None]
    assert [key.turns for key in read_scene(path).keys] == [-2, 3, 0, 0]
    assert read_scene(path) == scene


def test_a_scene_written_from_a_scene_object(tmp_path):
    scene = Scene(mesh=CORPUS / "mesh_good.obj", keys=(SceneKey(0.0), SceneKey(0.5, CORPUS / "pose_good.txt",
                                                                               Easing("hold"))), anchor=(2,))
    path = tmp_path / "new.json"
    write_scene(path, scene)
    assert read_scene(path) == scene
    assert json.loads(path.read_text())["anchor"] == [2]


# --- the bundled scene -----------------------------------------------------------------

ASSET_SCENE = Path(__file__).resolve().parents[1] / "assets" / "wave.json"


def test_the_bundled_waving_scene():
    from shapeinterp.core.geometry import signed_areas

    loaded = load_scene(ASSET_SCENE)
    scene = loaded.scene
    assert len(scene.keys) >= 4 and scene.interpolation == "smooth"
    assert scene.keys[0].pose is None and scene.keys[-1].pose is None  # rest, ..., rest
    up, down = (ASSET_SCENE.parent / "wave_up.txt"), (ASSET_SCENE.parent / "wave_down.txt")
    assert [k.pose for k in scene.keys[1:4]] == [up, down, up]
    mesh = loaded.mesh
    tip = int(np.argmax(mesh.vertices[:, 0]))
    heights = [pose[tip, 1] for pose in loaded.poses]
    assert heights[1] > heights[2] > heights[0] == heights[4]  # the hand goes up, down a little, up, back
    for method in ("arap", "linear"):
        seq = loaded.interpolator(method)
        for t in seq.frame_times(fps=scene.fps):
            assert signed_areas(seq.at(t), mesh.faces).min() > 0


def test_every_bundled_scene_opens():
    scenes = sorted(ASSET_SCENE.parent.glob("*.json"))
    assert len(scenes) >= 2
    for path in scenes:
        loaded = load_scene(path)
        assert len(loaded.poses) == len(loaded.scene.keys) >= 2, path.name


def test_the_bundled_scene_is_package_data():
    from importlib.resources import files

    assert (files("shapeinterp.assets") / "wave.json").is_file()


# --- the command line ------------------------------------------------------------------

def _frames_json(path):
    document = json.loads(Path(path).read_text())
    return [f["t"] for f in document["frames"]], [np.array(f["vertices"]) for f in document["frames"]]


def test_render_a_scene_has_duration_times_fps_plus_one_frames(capsys, tmp_path):
    from PIL import Image

    from tests.support.cli import run

    code, out, err = run(capsys, "render", ASSET_SCENE, "--out", tmp_path / "w.gif", "--size", "80x80", "--fps", "10")
    assert code == 0, err
    assert out.strip().endswith("(29 frames, gif)")  # 2.8 s at 10 fps, and the last key
    with Image.open(tmp_path / "w.gif") as gif:
        assert gif.n_frames == 29


def test_export_a_scene_with_frames_spans_its_keys(capsys, tmp_path):
    from tests.support.cli import run

    code, _, err = run(capsys, "export", ASSET_SCENE, "--out", tmp_path / "f.json", "--format", "json",
                       "--frames", "15")
    assert code == 0, err
    times, frames = _frames_json(tmp_path / "f.json")
    np.testing.assert_allclose(times, np.linspace(0.0, 2.8, 15), atol=1e-12)
    assert times[-1] == 2.8
    loaded = load_scene(ASSET_SCENE)
    np.testing.assert_allclose(frames[0], loaded.poses[0], atol=1e-9)   # JSON keeps 17 digits
    np.testing.assert_allclose(frames[-1], loaded.poses[-1], atol=1e-9)


def test_render_mesh_and_poses_makes_a_scene_on_the_fly(capsys, tmp_path):
    from shapeinterp.app.loading import default_files
    from tests.support.cli import run

    man, pose = default_files()
    code, _, err = run(capsys, "export", man, pose, man, "--times", "0", "1", "2.5", "--out", tmp_path / "f.json",
                       "--format", "json")
    assert code == 0, err
    times, frames = _frames_json(tmp_path / "f.json")
    assert len(times) == 76 and times[0] == 0.0 and times[-1] == 2.5  # 2.5 s x 30 fps + 1
    mesh = read_mesh(man)
    k = times.index(1.0) if 1.0 in times else None
    assert k == 30
    np.testing.assert_allclose(frames[k], read_pose(pose, mesh), atol=1e-9)  # POSE1 at its time


def test_easing_on_two_poses_reparametrizes_the_two_pose_frames(capsys, tmp_path):
    from shapeinterp.app.loading import default_files
    from shapeinterp.core import ARAPInterpolator, ease
    from tests.support.cli import run

    man, pose = default_files()
    code, _, err = run(capsys, "export", man, pose, "--easing", "easeInOutCubic", "--frames", "5",
                       "--out", tmp_path / "f.json", "--format", "json")
    assert code == 0, err
    times, frames = _frames_json(tmp_path / "f.json")
    mesh = read_mesh(man)
    arap = ARAPInterpolator(mesh.vertices, read_pose(pose, mesh), mesh.faces)
    for t, X in zip(times, frames):
        np.testing.assert_allclose(X, arap.at(ease("easeInOutCubic", t)), atol=1e-9)


def test_t_takes_scene_times(capsys, tmp_path):
    from tests.support.cli import run

    scene = tmp_path / "long.json"
    scene.write_text(json.dumps({"format": "shapeinterp-scene", "version": 1, "mesh": str(CORPUS / "mesh_good.obj"),
                                 "keys": [{"time": 0, "pose": None},
                                          {"time": 20, "pose": str(CORPUS / "pose_good.txt")}]}))
    code, out, err = run(capsys, "render", scene, "--t", "15,20", "--size", "60x60", "--out", tmp_path / "s.png")
    assert code == 0, err
    code, _, err = run(capsys, "render", scene, "--t", "31", "--size", "60x60", "--out", tmp_path / "s.png")
    assert code == 2 and err == ["shapeinterp: error: --t: expected times in -10..30, got 31.0"]


def test_info_on_a_scene(capsys):
    from tests.support.cli import run

    code, out, err = run(capsys, "info", ASSET_SCENE, "--json", "--samples", "11")
    assert code == 0, err
    report = json.loads(out)
    assert [k["time"] for k in report["keys"]] == [0.0, 0.8, 1.3, 1.8, 2.8]
    assert report["interpolation"] == "smooth" and report["distortion"]["samples"] == 11
    assert report["distortion"]["arap"]["deviation"]["max"] < report["distortion"]["linear"]["deviation"]["max"]
    code, out, _ = run(capsys, "info", ASSET_SCENE, "--interpolation", "piecewise", "--samples", "3")
    assert code == 0 and "5 keys over 2.8 s at 30 fps, piecewise" in out


@pytest.mark.parametrize("argv, message", [
    (["info", CORPUS / "scenes" / "scene_time_order.json"],
     "scene_time_order.json: keys[2].time: must be greater than keys[1].time (1.0), got 0.5"),
    (["info", CORPUS / "mesh_good.obj"], "give MESH and POSE, MESH and several POSEs, or a scene file (.json)"),
    (["info", CORPUS / "mesh_good.obj", CORPUS / "pose_good.txt", CORPUS / "pose_good.txt", "--times", "0", "1"],
     "--times: expected 3 times (the mesh's and one per pose), got 2"),
    (["info", CORPUS / "mesh_good.obj", CORPUS / "pose_good.txt", "--times", "0", "0"],
     "--times: keys[1].time: must be greater than keys[0].time (0.0), got 0.0"),
    (["info", CORPUS / "mesh_good.obj", CORPUS / "pose_good.txt", "--easing", "bounce"],
     "--easing: unknown easing 'bounce'"),
    (["info", CORPUS / "mesh_good.obj", CORPUS / "pose_good.txt", "--interpolation", "smooth"],
     "--interpolation needs a sequence"),
    (["info", ASSET_SCENE, "--times", "0", "1"], "--times and --easing make a sequence from MESH and POSEs"),
])
def test_command_line_errors_on_sequences(capsys, argv, message):
    from tests.support.cli import one_error, run

    code, _, err = run(capsys, *argv)
    assert code == 2
    one_error(err, message)


def test_save_scene_writes_whole_files_that_read_back(tmp_path, monkeypatch):
    from shapeinterp.app.scenes import save_scene

    monkeypatch.chdir(SCENES)
    scene = read_scene("scene_good.json")
    target = tmp_path / "saved.json"
    target.write_text("old")
    assert save_scene(target, scene) == target
    assert _resolved(read_scene(target)) == _resolved(scene)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["saved.json"]  # no temporary file left

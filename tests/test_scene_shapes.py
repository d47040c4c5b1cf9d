"""Scene files of any shape through the real command line: exit 2 and one line naming the file and place.

Deep nesting (which would make the JSON parser recurse), numbers too large
to use (``1e999``, integers of more digits than Python converts), an fps
or a duration that make more frames than allowed: each ``info``, ``render``
and ``export`` refuses with a message about the scene file, not about an
option the user never gave.
"""

from __future__ import annotations

import json

import pytest

from tests.support.cli import one_error, run

from .support.paths import CORPUS
from .test_scene import EXPECTED, SCENES

#: The corpus's scenes of odd shapes (their messages are in test_scene.EXPECTED).
SHAPES = ("scene_nested_deep.json", "scene_fps_huge.json", "scene_fps_inf.json", "scene_integer_huge.json",
          "scene_version_huge.json", "scene_anchor_huge.json", "scene_handles_huge.json", "scene_bezier_huge.json",
          "scene_turns_huge.json", "scene_time_huge.json", "scene_time_span.json", "scene_mesh_surrogate.json")


def commands(tmp_path):
    """The three commands that take a scene, each with what it needs."""
    return {"info": ["info"], "render": ["render", "--size", "40x40", "--out", tmp_path / "a.gif"],
            "export": ["export", "--format", "json", "--out", tmp_path / "f.json"]}


def scene_text(**fields):
    scene = {"format": "shapeinterp-scene", "version": 1, "mesh": str(CORPUS / "mesh_good.obj"),
             "keys": [{"time": 0, "pose": None}, {"time": 1, "pose": str(CORPUS / "pose_good.txt")}]}
    scene.update(fields)
    return json.dumps(scene)


@pytest.mark.parametrize("command", ["info", "render", "export"])
@pytest.mark.parametrize("name", SHAPES)
def test_odd_scene_files_are_refused_by_every_command(name, command, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(SCENES)
    words = commands(tmp_path)[command]
    code, out, err = run(capsys, words[0], name, *words[1:])
    assert code == 2, err
    one_error(err, EXPECTED[name][1])
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["info", "render", "export"])
def test_a_hundred_thousand_nested_brackets(command, capsys, tmp_path):
    path = tmp_path / "deep.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    words = commands(tmp_path)[command]
    code, _, err = run(capsys, words[0], path, *words[1:])
    assert code == 2
    one_error(err, "deep.json:1: lists and objects nested more than 32 deep (column 33)")


@pytest.mark.parametrize("command", ["info", "render", "export"])
def test_an_integer_of_a_hundred_thousand_digits(command, capsys, tmp_path):
    """Python's int() refuses more than 4,300 digits: the scene's check names the field instead."""
    path = tmp_path / "digits.json"
    path.write_text(scene_text(fps=30).replace('"fps": 30', '"fps": ' + "7" * 100_000))
    words = commands(tmp_path)[command]
    code, _, err = run(capsys, words[0], path, *words[1:])
    assert code == 2
    one_error(err, "digits.json: fps: expected a positive number of frames per second, got 77777777777777777777... "
                   "(100,000 digits, beyond the largest number, 1.8e+308)")


def test_brackets_in_strings_are_not_nesting(capsys, tmp_path):
    path = tmp_path / "brackets.json"
    path.write_text(scene_text(mesh="[" * 100 + '\\"{{' + ".obj"))
    code, _, err = run(capsys, "info", path)
    assert code == 2
    one_error(err, "cannot read file", "(mesh of")
    assert "nested" not in err[0]


def test_nesting_up_to_the_limit_is_left_to_the_checks(capsys, tmp_path):
    path = tmp_path / "nested.json"
    path.write_text(scene_text(anchor="@").replace('"@"', "[" * 31 + "]" * 31))
    code, _, err = run(capsys, "info", path)
    assert code == 2
    one_error(err, "nested.json: anchor[0]: expected a 0-based vertex index, got a list of 1")


def test_a_scene_fps_of_a_billion_is_the_scene_files_fault(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(SCENES)
    code, _, err = run(capsys, "render", "scene_fps_huge.json", "--out", tmp_path / "a.gif")
    assert code == 2
    one_error(err, "scene_fps_huge.json: fps: expected at most 240 frames per second, got 1000000000.0")
    assert "--frames" not in err[0] and "--fps" not in err[0]


def test_an_fps_of_a_billion_on_the_command_line_is_the_options_fault(capsys, tmp_path):
    path = tmp_path / "s.json"
    path.write_text(scene_text())
    code, _, err = run(capsys, "render", path, "--fps", "1e9", "--out", tmp_path / "a.gif")
    assert code == 2
    one_error(err, "--fps")
    assert "s.json" not in err[0]


@pytest.mark.parametrize("extra, fps", [([], "30"), (["--fps", "10"], "10")])
def test_too_long_a_scene_names_its_keys_not_frames_never_given(extra, fps, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(SCENES)
    code, _, err = run(capsys, "render", "scene_time_long.json", "--out", tmp_path / "a.gif", *extra)
    assert code == 2
    one_error(err, f"scene_time_long.json: keys: 1e+300 s (keys[0].time to keys[1].time) at {fps} fps make ",
              "frames, more than 100,000; give fewer frames (--frames) or a lower fps")
    assert not err[0].startswith("shapeinterp: error: --")
    code, out, err = run(capsys, "render", "scene_time_long.json", "--frames", "3", "--size", "40x40",
                         "--out", tmp_path / "a.gif", *extra)
    assert code == 0, err
    code, out, err = run(capsys, "info", "scene_time_long.json", "--samples", "3")
    assert code == 0 and "1e+300 s" in out

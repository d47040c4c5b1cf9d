"""Command-line features: frames at chosen times, --turns, the progress bar, the wireframe threshold,
--version and unknown commands, the report's figures, and the quick benchmark's targets line."""

from __future__ import annotations

import fcntl
import importlib.metadata
import json
import os
import re
import struct
import subprocess
import sys
import termios
import threading
import time

import numpy as np
import pytest
from PIL import Image

from shapeinterp.app import cli
from shapeinterp.app.limits import WIREFRAME_MAX_TRIANGLES
from shapeinterp.app.loading import default_files
from shapeinterp.app.render import EDGE_COLOR, wireframe_default
from tests.support.paths import ASSETS, ROOT
from tests.support.cli import one_error, run

MAN, POSE = (str(p) for p in default_files())
LARGE, LARGE_POSE = str(ASSETS / "large.obj"), str(ASSETS / "large_pose.txt")


# ----------------------------------------------------------------------------- item 20: the quick benchmark


@pytest.mark.slow
def test_quick_benchmark_judges_no_targets():
    result = subprocess.run([sys.executable, "benchmarks/bench_arap.py", "--quick", "--no-readme"], cwd=ROOT,
                            capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    assert "judged on the full run only" in result.stdout
    assert "NOT met" not in result.stdout and "(met)" not in result.stdout


# ----------------------------------------------------------------------------- item 15: frames at chosen times


def size_of(path):
    with Image.open(path) as image:
        return image.size


def cells(path, columns, rows):
    """The pictures of a contact sheet without a legend, row by row, as arrays."""
    a = np.asarray(Image.open(path).convert("RGB"))
    h, w = a.shape[0] // rows, a.shape[1] // columns
    return [a[r * h:(r + 1) * h, c * w:(c + 1) * w] for r in range(rows) for c in range(columns)]


def test_one_t_writes_one_picture(capsys, tmp_path):
    code, out, err = run(capsys, "render", MAN, POSE, "--t", "0.5", "--size", "200x150", "--out", tmp_path / "f.png")
    assert code == 0 and err == [] and "contact sheet of 1 time" in out
    assert size_of(tmp_path / "f.png") == (200, 150) and os.listdir(tmp_path) == ["f.png"]


@pytest.mark.parametrize("times,grid", [
    (["--t", "0", "--t", "0.5"], (2, 1)),
    (["--t", "0,0.25,0.5"], (3, 1)),
    (["--t", "0,0.25", "--t", "0.5,0.75,0.9,1"], (3, 2)),  # more than 4: a grid about as wide as tall
])
def test_several_t_make_a_contact_sheet(capsys, tmp_path, times, grid):
    code, _, err = run(capsys, "render", MAN, POSE, *times, "--size", "120x100", "--out", tmp_path / "s.png")
    assert code == 0 and err == []
    assert size_of(tmp_path / "s.png") == (120 * grid[0], 100 * grid[1])
    pictures = cells(tmp_path / "s.png", *grid)
    assert all(not np.array_equal(a, b) for a, b in zip(pictures, pictures[1:]))  # each time is its own frame


def test_side_by_side_sheet_has_a_row_per_method(capsys, tmp_path):
    code, *_ = run(capsys, "render", MAN, POSE, "--t", "0,0.5,1", "--side-by-side", "--size", "120x100",
                   "--out", tmp_path / "s.png")
    assert code == 0 and size_of(tmp_path / "s.png") == (360, 200)
    linear0, linear5, linear1, arap0, arap5, arap1 = cells(tmp_path / "s.png", 3, 2)
    assert not np.array_equal(linear5, arap5)  # the methods differ in the middle
    # at t = 0 both methods draw the start mesh: the pictures differ only in their labels, at the top
    header = 22
    assert np.array_equal(linear0[header:], arap0[header:]) and not np.array_equal(linear0[:header], arap0[:header])
    # and the t label: t = 0 and t = 1 of one method differ in the top right corner
    assert not np.array_equal(linear0[:header, 60:], linear1[:header, 60:])
    # one time: the two methods next to each other, as in the side-by-side animation, and one color bar under them
    code, *_ = run(capsys, "render", MAN, POSE, "--t", "0.5", "--side-by-side", "--color", "deviation",
                   "--size", "200x150", "--out", tmp_path / "one.png")
    w, h = size_of(tmp_path / "one.png")
    assert code == 0 and w == 400 and h > 150


def test_times_outside_0_1_extrapolate(capsys, tmp_path):
    code, *_ = run(capsys, "render", MAN, POSE, "--t", "1,1.5", "--t=-0.5", "--size", "120x100",
                   "--out", tmp_path / "s.png")
    assert code == 0
    one, beyond, before = cells(tmp_path / "s.png", 3, 1)
    assert not np.array_equal(one, beyond) and not np.array_equal(before, beyond)


@pytest.mark.parametrize("argv,fragment", [
    (["--t", "half"], "--t"),
    (["--t", "0.5,", ], "--t"),
    (["--t", "99"], "times in -10..10"),
    (["--t", ",".join(["0.5"] * 65)], "--t: expected 1..64 times"),
    (["--t", "0.5", "--out", "x.gif"], "--out: with --t, give a .png file"),
    (["--turns", "1.5"], "--turns"),
    (["--turns", "1000"], "--turns"),
])
def test_bad_times_and_turns_exit_2(capsys, tmp_path, monkeypatch, argv, fragment):
    monkeypatch.chdir(tmp_path)
    out = [] if "--out" in argv else ["--out", "x.png"]
    code, _, err = run(capsys, "render", MAN, POSE, *argv, *out)
    assert code == 2
    one_error(err, fragment)
    assert os.listdir(tmp_path) == []


def test_turns_on_info_render_and_export(capsys, tmp_path):
    reports = []
    for turns in ("0", "1"):
        code, out, _ = run(capsys, "info", MAN, POSE, "--json", "--samples", "3", "--turns", turns)
        assert code == 0
        reports.append(json.loads(out))
    assert [r["turns"] for r in reports] == [0, 1]
    code, out, _ = run(capsys, "info", MAN, POSE, "--samples", "3", "--turns", "1")
    assert code == 0 and "extra turns         1 (--turns)" in out
    degrees = [r["max_rotation"]["degrees"] for r in reports]
    assert degrees[1] == pytest.approx(360 - degrees[0], abs=0.01) or degrees[1] == pytest.approx(360 + degrees[0])
    frames = []
    for turns in ("0", "1"):
        out = tmp_path / f"turns{turns}.json"
        code, *_ = run(capsys, "export", MAN, POSE, "--format", "json", "--frames", "3", "--turns", turns,
                       "--out", out)
        assert code == 0
        frames.append([np.array(f["vertices"]) for f in json.loads(out.read_text())["frames"]])
    assert not np.allclose(frames[0][1], frames[1][1], atol=1e-3)  # the middle frame turns once more
    np.testing.assert_allclose(frames[0][2], frames[1][2], atol=1e-6)  # the end pose is the same
    pictures = []
    for turns in ("0", "1"):
        code, *_ = run(capsys, "render", MAN, POSE, "--t", "0.5", "--size", "120x100", "--turns", turns,
                       "--out", tmp_path / f"r{turns}.png")
        assert code == 0
        pictures.append(np.asarray(Image.open(tmp_path / f"r{turns}.png")))
    assert not np.array_equal(*pictures)


# ----------------------------------------------------------------------------- item 17: the wireframe threshold


def edge_fraction(path):
    a = np.asarray(Image.open(path).convert("RGB")).astype(int)
    return float((np.abs(a - np.array(EDGE_COLOR)).max(axis=2) <= 40).mean())


def test_large_mesh_renders_without_its_wireframe_unless_asked(capsys, tmp_path):
    common = [LARGE, LARGE_POSE, "--color", "deviation", "--t", "0.5", "--size", "300x300"]
    for name, extra in (("default", []), ("on", ["--wireframe"])):
        code, *_ = run(capsys, "render", *common, *extra, "--out", tmp_path / f"{name}.png")
        assert code == 0
    # before the threshold the default drew all 49k edges: about 12% of the picture in the edge color
    assert edge_fraction(tmp_path / "default.png") < 0.01
    assert edge_fraction(tmp_path / "on.png") > 0.05


def test_small_mesh_keeps_its_wireframe_unless_told(capsys, tmp_path):
    for name, extra in (("default", []), ("off", ["--no-wireframe"])):
        code, *_ = run(capsys, "render", MAN, POSE, "--t", "0.5", "--size", "300x300", *extra,
                       "--out", tmp_path / f"{name}.png")
        assert code == 0
    assert edge_fraction(tmp_path / "default.png") > 2 * edge_fraction(tmp_path / "off.png")


def test_wireframe_threshold_is_the_one_limit():
    assert wireframe_default(WIREFRAME_MAX_TRIANGLES) and not wireframe_default(WIREFRAME_MAX_TRIANGLES + 1)


# ----------------------------------------------------------------------------- item 16: the progress bar


def render_with_stderr(tmp_path, pty, *extra, delay=None):
    """Run a render of the large mesh (several seconds) as a real process.

    ``delay`` replaces the progress bar's delay (``PROGRESS_DELAY_S``) in the child, so that a test
    of the bar does not depend on how fast this machine renders.
    Returns (seconds, stdout, what reached stderr): stderr is a pseudo-terminal with ``pty``, else a pipe.
    """
    start_cli = ["-m", "shapeinterp"] if delay is None else [
        "-c", f"import sys, shapeinterp.app.cli as c, shapeinterp.app.cli.jobs as j; "
              f"j.PROGRESS_DELAY_S = {float(delay)!r}; sys.exit(c.main(sys.argv[1:]))"]
    argv = [sys.executable, *start_cli, "render", LARGE, LARGE_POSE, "--frames", "6", "--size", "160x160",
            "--out", str(tmp_path / "a.gif"), *extra]
    if not pty:
        start = time.monotonic()
        result = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=240)
        assert result.returncode == 0, result.stderr
        return time.monotonic() - start, result.stdout, result.stderr
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 120, 0, 0))
    chunks = []

    def read():
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:  # EIO: the child closed the terminal
                return
            if not data:
                return
            chunks.append(data)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    start = time.monotonic()
    try:
        proc = subprocess.Popen(argv, cwd=ROOT, stdout=subprocess.PIPE, stderr=slave, text=True)
    finally:
        os.close(slave)
    stdout, _ = proc.communicate(timeout=240)
    elapsed = time.monotonic() - start
    reader.join(timeout=30)
    os.close(master)
    assert proc.returncode == 0
    return elapsed, stdout, b"".join(chunks).decode("utf-8", "replace")


@pytest.mark.slow
def test_progress_bar_on_a_terminal_shows_frames_rate_and_encoding(tmp_path):
    _, stdout, terminal = render_with_stderr(tmp_path, True, delay=0.0)  # any run is "long" now
    assert re.search(r"render:.*\b[1-6]/6\b", terminal), terminal
    assert "frame/s" in terminal or "s/frame" in terminal, terminal
    assert "render: encoding" in terminal, terminal
    assert stdout.startswith("shapeinterp: wrote ") and stdout.count("\n") == 1


@pytest.mark.slow
def test_progress_bar_is_quiet_on_a_pipe_and_with_quiet(tmp_path):
    _, stdout, stderr = render_with_stderr(tmp_path, False)
    assert stderr == "" and stdout.startswith("shapeinterp: wrote ") and stdout.count("\n") == 1
    _, stdout, terminal = render_with_stderr(tmp_path, True, "--quiet")
    assert terminal == "" and stdout.startswith("shapeinterp: wrote ")


def test_the_hand_made_bar_is_gone():
    assert not hasattr(cli, "_ProgressBar")


# ----------------------------------------------------------------------------- item 19: small things


def test_version_comes_from_the_package_metadata(capsys):
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.strip() == f"shapeinterp {importlib.metadata.version('shapeinterp')}"


@pytest.mark.parametrize("argv", [["bogus"], ["bogus", "x"], ["rendr", MAN, POSE]])
def test_unknown_command_names_it_and_lists_the_commands(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, *argv)
    assert code == 2
    one_error(err, f"unknown command '{argv[0]}'", "info, render, export")


def test_existing_file_or_path_still_opens_the_app(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bogus").write_text("v 0 0 0\n")
    code, _, err = run(capsys, "bogus")  # an existing file is the app's mesh
    assert code == 2
    one_error(err, "give both MESH and POSE")
    code, _, err = run(capsys, "missing.obj", POSE)  # a path: the app's missing mesh
    assert code == 2
    one_error(err, "missing.obj", "cannot read file")


def test_out_help_says_file_or_folder(capsys):
    for command, words in (("render", ("a .gif or .mp4 file", "folder of PNG frames", "with --t, a .png file")),
                           ("export", ("a folder of frame files", "a .json file"))):
        code, out, _ = run(capsys, command, "--help")
        text = " ".join(out.split())
        assert code == 0 and all(word in text for word in words), text


def test_samples_1_says_samples(capsys):
    code, _, err = run(capsys, "info", MAN, POSE, "--samples", "1")
    assert code == 2
    one_error(err, "--samples", "2..10001 samples, got 1")
    assert "frames" not in err[0]


# ----------------------------------------------------------------------------- item 18: the report's figures


def test_report_figures_script_on_the_bundled_man(tmp_path, capsys):
    from tests.support.scripts import load_script

    script = load_script("report_figures")
    assert script.main(["--bundled", "--out", str(tmp_path), "--size", "120"]) == 0
    assert "assets" in capsys.readouterr().out  # the bundled man, not the seed data
    names = [f"report_fig{i}.png" for i in (1, 2, 3)]
    assert sorted(os.listdir(tmp_path)) == names
    data = [(tmp_path / name).read_bytes() for name in names]
    assert len(set(data)) == 3
    assert size_of(tmp_path / names[0]) == (240, 120)
    assert size_of(tmp_path / names[1])[0] == 120 * len(script.STEPS)
    # figure 3: below the labels, the wrong angle's pictures differ from the correct ones at each time
    wrong_half, wrong_end, right_half, right_end = cells(tmp_path / names[2], 2, 2)
    for wrong, right in ((wrong_half, right_half), (wrong_end, right_end)):
        body = slice(30, None)
        assert np.abs(wrong[body].astype(int) - right[body].astype(int)).max(axis=2).astype(bool).mean() > 0.02


def test_arccos_angle_is_only_in_the_script_and_turns_the_wrong_way():
    from shapeinterp import core
    from shapeinterp.app.loading import load_input
    from tests.support.scripts import load_script

    script = load_script("report_figures")
    loaded = load_input(MAN, POSE)
    mesh, Q = loaded.mesh, loaded.pose.positions
    wrong = script.ArccosARAP(mesh.vertices, Q, mesh.faces)
    right = core.ARAPInterpolator(mesh.vertices, Q, mesh.faces)
    assert (wrong.ideal.theta >= 0).all() and (right.ideal.theta < 0).any()
    np.testing.assert_allclose(np.abs(right.at(1.0) - Q).max(), 0, atol=1e-6)
    assert np.abs(wrong.at(1.0) - Q).max() > 0.1 * np.ptp(Q, axis=0).max()
    assert not hasattr(core, "ArccosARAP")

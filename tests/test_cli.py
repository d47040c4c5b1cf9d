"""The shapeinterp command line (app.cli), in-process through main() and as a real process."""

from __future__ import annotations

import json
import logging
import os
import signal
import subprocess
import sys
import time
import types

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

from shapeinterp.app.cli import jobs
from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.state import AppState
from shapeinterp.core import read_mesh, read_pose
from tests.support.cli import one_error, run
from tests.support.paths import ROOT

MAN, POSE = (str(p) for p in default_files())
FAST = ["--frames", "5", "--size", "120x100"]


def python(*args, **kwargs):
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=60, **kwargs)


# ----------------------------------------------------------------------------- info


def test_info_text_on_the_bundled_man(capsys):
    code, out, err = run(capsys, "info", MAN, POSE)
    assert code == 0 and err == []
    for expected in ("vertices            379", "triangles           642", "components          1",
                     "unused vertices     0", "mirrored pose       no", "largest rotation    116.07 degrees",
                     "deviation", "conformal", "area_ratio", "ARAP max"):
        assert expected in out


def test_info_json_on_the_bundled_man(capsys):
    code, out, _ = run(capsys, "info", MAN, POSE, "--json")
    report = json.loads(out)
    assert code == 0
    assert (report["vertices"], report["triangles"], report["components"]) == (379, 642, 1)
    assert report["mirror"] == {"option": "auto", "applied": None, "detected": False}
    assert report["inverted_end_triangles"] == 0
    assert report["max_rotation"]["degrees"] == pytest.approx(116.07, abs=0.01)
    linear, arap = report["distortion"]["linear"], report["distortion"]["arap"]
    assert arap["deviation"]["max"] < linear["deviation"]["max"]
    assert set(linear) == {"deviation", "conformal", "area_ratio", "inverted_max"}


def test_info_on_the_seed_reports_the_corrected_mirror(capsys, seed_dir):
    code, out, err = run(capsys, "info", seed_dir / "man.obj", seed_dir / "keyframe.txt")
    assert code == 0 and err == []
    assert "vertices            214" in out and "triangles           332" in out
    assert "mirrored pose       yes: detected and corrected (flip-y, y -> -y)" in out
    assert "inverted end pose   1 of 332 triangles" in out
    code, out, _ = run(capsys, "info", seed_dir / "man.obj", seed_dir / "keyframe.txt", "--json")
    report = json.loads(out)
    assert report["mirror"] == {"option": "auto", "applied": "flip-y", "detected": True}
    assert report["inverted_end_triangles"] == 1
    assert any("mirrored" in w for w in report["warnings"])


def test_info_global_options_before_or_after_the_command(capsys, seed_dir):
    mesh, pose = seed_dir / "man.obj", seed_dir / "keyframe.txt"
    for argv in (["--mirror", "never", "info", mesh, pose], ["info", mesh, pose, "--mirror", "never"]):
        code, out, _ = run(capsys, *argv, "--json")
        assert code == 0 and json.loads(out)["mirror"]["applied"] is None
    code, out, _ = run(capsys, "info", seed_dir / "man_deform2d.obj", pose, "--mirror=flip-y")
    assert code == 0 and "reflected by --mirror flip-y" in out


def test_info_as_a_real_process(seed_dir):
    result = python("-m", "shapeinterp", "info", str(seed_dir / "man.obj"), str(seed_dir / "keyframe.txt"), "--json")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["mirror"]["detected"] is True


# ----------------------------------------------------------------------------- render and export


def test_render_gif_mp4_and_pngs(capsys, tmp_path):
    code, out, err = run(capsys, "render", MAN, POSE, "--out", tmp_path / "a.gif", *FAST, "--color", "deviation")
    assert code == 0 and err == [] and "wrote" in out
    with Image.open(tmp_path / "a.gif") as gif:
        assert gif.n_frames == 5 and gif.size == (120, 100)
    code, *_ = run(capsys, "render", MAN, POSE, "--out", tmp_path / "a.mp4", *FAST, "--method", "linear", "--fps", "12")
    assert code == 0 and imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "a.mp4"))[0] == 5
    code, *_ = run(capsys, "render", MAN, POSE, "--out", tmp_path / "pngs", *FAST, "--onion", "--anchor", "centroid")
    assert code == 0 and sorted(os.listdir(tmp_path / "pngs")) == [f"frame_{i:04d}.png" for i in range(5)]
    assert sorted(os.listdir(tmp_path)) == ["a.gif", "a.mp4", "pngs"]


def test_render_side_by_side_is_twice_as_wide(capsys, tmp_path):
    code, *_ = run(capsys, "render", MAN, POSE, "--out", tmp_path / "sbs", "--frames", "3", "--size", "300x200",
                   "--side-by-side", "--color", "conformal")
    assert code == 0
    with Image.open(tmp_path / "sbs" / "frame_0001.png") as image:
        assert image.size == (600, 200)
        header = np.asarray(image.convert("L"))[:14]
    assert (header[:, :300] < 100).any() and (header[:, 300:] < 100).any()  # both labels


@pytest.mark.parametrize("fmt", ["obj", "txt", "json"])
def test_export_round_trip(capsys, tmp_path, fmt):
    mesh = read_mesh(MAN)
    Q = read_pose(POSE, mesh)
    out = tmp_path / ("all.json" if fmt == "json" else "frames")
    code, stdout, err = run(capsys, "export", MAN, POSE, "--out", out, "--format", fmt, "--frames", "4")
    assert code == 0 and err == [] and str(out) in stdout
    if fmt == "json":
        frames = [np.array(f["vertices"]) for f in json.loads(out.read_text())["frames"]]
    elif fmt == "obj":
        frames = [read_mesh(out / f"frame_{i:04d}.obj").vertices for i in range(4)]
    else:
        frames = [read_pose(out / f"frame_{i:04d}.txt", mesh, mirror="never") for i in range(4)]
    assert len(frames) == 4
    np.testing.assert_allclose(frames[0], mesh.vertices, atol=1e-9)
    np.testing.assert_allclose(frames[-1], Q, atol=1e-9)


# ----------------------------------------------------------------------------- errors


def test_missing_file(capsys, tmp_path):
    code, _, err = run(capsys, "info", tmp_path / "nope.obj", POSE)
    assert code == 2
    one_error(err, "nope.obj", "cannot read file")


def test_bad_obj_line_names_file_and_line(capsys, tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 one 0\nf 1 2 3\n")
    for argv in (["info"], ["render"], ["export"], []):
        extra = ["--out", tmp_path / "x"] if argv and argv[0] != "info" else []
        code, _, err = run(capsys, *argv, bad, POSE, *extra)
        assert code == 2
        one_error(err, f"{bad}:3:")
    assert sorted(os.listdir(tmp_path)) == ["bad.obj"]


def test_pose_with_the_wrong_vertex_count(capsys, tmp_path):
    pose = tmp_path / "short.txt"
    pose.write_text("0 0\n1 0\n0 1\n")
    code, _, err = run(capsys, "render", MAN, pose, "--out", tmp_path / "a.gif")
    assert code == 2
    one_error(err, "short.txt", "3 vertices", "379")
    assert sorted(os.listdir(tmp_path)) == ["short.txt"]


@pytest.mark.parametrize(
    "argv,fragment",
    [
        (["render", MAN, POSE, "--out", "x.gif", "--size", "abc"], "--size"),
        (["render", MAN, POSE, "--out", "x.gif", "--frames", "1"], "--frames"),
        (["render", MAN, POSE, "--out", "x.gif", "--fps", "-3"], "--fps"),
        (["render", MAN, POSE, "--out", "x.gif", "--anchor", "99999"], "--anchor: anchor vertex 99999 is outside 0..378 (the mesh has 379 vertices)"),
        (["render", MAN, POSE, "--out", "x.gif", "--anchor", "left"], "--anchor"),
        (["render", MAN, POSE, "--out", "x.avi"], "unsupported output type '.avi'"),
        (["render", MAN, POSE], "--out"),
        (["render", MAN, POSE, "--out", "x.gif", "--color", "rainbow"], "--color"),
        (["export", MAN, POSE, "--out", "d", "--format", "gif"], "--format"),
        (["info", MAN, POSE, "--bogus"], "--bogus"),
        (["--log-level", "loud", "info", MAN, POSE], "--log-level"),
        ([MAN], "give both MESH and POSE"),
        (["a", "b", "c"], "unknown command 'a'"),
        (["a.obj", "b.txt", "c"], "unrecognized arguments"),
    ],
)
def test_bad_options_exit_2_with_one_line(capsys, tmp_path, monkeypatch, argv, fragment):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, *argv)
    assert code == 2
    one_error(err, fragment)
    assert os.listdir(tmp_path) == []


def test_output_dir_with_other_files_is_refused(capsys, tmp_path):
    (tmp_path / "keep.txt").write_text("mine")
    code, _, err = run(capsys, "export", MAN, POSE, "--out", tmp_path, "--format", "obj")
    assert code == 2
    one_error(err, "other files", "keep.txt")
    assert os.listdir(tmp_path) == ["keep.txt"]


def test_unexpected_error_is_one_line_unless_debugging(capsys, tmp_path, monkeypatch):
    def boom(job, progress=None, cancelled=None):
        raise RuntimeError("something broke\nsecond line")

    monkeypatch.setattr(jobs, "export_animation", boom)
    code, _, err = run(capsys, "render", MAN, POSE, "--out", tmp_path / "a.gif")
    assert code == 1
    one_error(err, "RuntimeError: something broke", "--log-level debug")
    code, _, err = run(capsys, "--log-level", "debug", "render", MAN, POSE, "--out", tmp_path / "a.gif")
    assert code == 1 and any("Traceback" in line for line in err)
    assert err[-1].startswith("shapeinterp: error: RuntimeError: something broke")


def test_interrupt_exits_130(capsys, tmp_path, monkeypatch):
    def interrupted(job, progress=None, cancelled=None):
        raise KeyboardInterrupt

    monkeypatch.setattr(jobs, "export_animation", interrupted)
    code, _, err = run(capsys, "export", MAN, POSE, "--out", tmp_path / "d")
    assert code == 130
    one_error(err, "interrupted")


@pytest.mark.slow  # real processes
def test_ctrl_c_in_a_real_process_leaves_nothing(tmp_path):
    """The child's SIGINT is reset to Python's default: a test runner started as a background job of a shell
    (``pytest & wait``) inherits it ignored, and the CLI keeps an inherited SIG_IGN."""
    from tests.test_signals import CLI

    out = tmp_path / "a.mp4"
    process = subprocess.Popen(
        [*CLI, "render", MAN, POSE, "--out", str(out), "--frames", "2000",
         "--size", "400x400"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    deadline = time.monotonic() + 60
    while not any(p.is_file() and p.stat().st_size > 0 for p in tmp_path.rglob("*")):  # frames being written
        assert process.poll() is None, process.communicate()[1]
        assert time.monotonic() < deadline, "no partial output after 60 s"
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=30)
    assert process.returncode == 130, stderr
    assert stderr.splitlines()[-1] == "shapeinterp: error: interrupted; no output was written"
    assert os.listdir(tmp_path) == []


def test_real_process_bad_input_is_one_line(tmp_path):
    result = python("-m", "shapeinterp", "render", str(tmp_path / "missing.obj"), POSE, "--out", str(tmp_path / "a.gif"))
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "missing.obj" in result.stderr and "Traceback" not in result.stderr


# ----------------------------------------------------------------------------- the app


def test_app_dispatch_uses_the_lazy_view(capsys, monkeypatch, seed_dir):
    calls = []
    fake = types.ModuleType("shapeinterp.app.gui.view")
    logger = logging.getLogger("shapeinterp")
    fake.run = lambda loaded, mesh_path, pose_path, mirror, scene=None: calls.append(
        (loaded, mesh_path, pose_path, logger.level, mirror, scene))
    monkeypatch.setitem(sys.modules, "shapeinterp.app.gui.view", fake)
    monkeypatch.setattr("shapeinterp.app.gui.screen.no_display_reason", lambda: None)  # as if a display were there
    assert run(capsys, "--log-level", "info")[0] == 0
    assert calls[-1][0].mesh.n_vertices == 379 and calls[-1][3] == logging.INFO  # the CLI set up logging
    assert run(capsys, seed_dir / "man.obj", seed_dir / "keyframe.txt")[0] == 0
    assert calls[-1][0].pose.mirrored == "flip-y" and calls[-1][1] == seed_dir / "man.obj"
    assert run(capsys, "--mirror", "never", seed_dir / "man.obj", seed_dir / "keyframe.txt")[0] == 0
    assert calls[-1][0].pose.mirrored is None and calls[-1][4] == "never"  # the app's mirror control starts there


def test_app_with_a_bad_file_exits_2(capsys, tmp_path):
    code, _, err = run(capsys, tmp_path / "missing.obj", POSE)
    assert code == 2
    one_error(err, "missing.obj")


def test_help_lists_the_commands(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and all(word in out for word in ("info", "render", "export", "MESH POSE"))
    code, out, _ = run(capsys, "render", "--help")
    assert code == 0 and "--side-by-side" in out


def test_info_on_a_mesh_whose_vertex_0_is_unused_takes_the_centroid(capsys, tmp_path):
    """The default anchor is the core's: vertex 0 if a triangle uses it, else the centroid (the app's too)."""
    mesh = tmp_path / "spare.obj"
    mesh.write_text("v 9 9\nv 0 0\nv 1 0\nv 0 1\nf 2 3 4\n")
    pose = tmp_path / "pose.txt"
    pose.write_text("9 9\n0 0\n0 1\n-1 0\n")
    code, out, err = run(capsys, "info", mesh, pose, "--json")
    assert code == 0, err
    assert json.loads(out)["distortion"]["anchor"] == "centroid"
    code, _, err = run(capsys, "info", mesh, pose, "--anchor", "0")
    message = "anchor vertex 0 is used by no triangle; pick a vertex of a triangle or 'centroid'"
    assert code == 2 and err == [f"shapeinterp: error: --anchor: {message}"]
    state = AppState(load_input(mesh, pose), mesh, pose)
    assert state.anchor == "centroid"
    assert not state.set_anchor_text("0") and state.status_message == message


def test_mirror_advice_is_worded_for_the_interface_in_use(capsys, seed_dir, recwarn):
    code, out, _ = run(capsys, "info", seed_dir / "man.obj", seed_dir / "keyframe.txt", "--json")
    notes = " ".join(json.loads(out)["warnings"])
    assert code == 0 and "(use --mirror never to keep it as it is)" in notes and "mirror='never'" not in notes
    read_pose(seed_dir / "keyframe.txt", read_mesh(seed_dir / "man.obj"))  # the API's own words
    assert any("(use mirror='never' to keep it as it is)" in str(w.message) for w in recwarn)


def sliver_strip(tmp_path, n=20, aspect=1e7):
    """A strip of slivers (ill-conditioned) and a turned copy, as files."""
    from shapeinterp import write_obj, write_pose

    x = np.linspace(0.0, 1.0, n)
    V = np.r_[np.c_[x, np.zeros(n)], np.c_[x, np.full(n, 1.0 / aspect)]]
    F = np.array([[i, i + 1, n + i + 1] for i in range(n - 1)] + [[i, n + i + 1, n + i] for i in range(n - 1)])
    turn = np.array([[np.cos(0.5), -np.sin(0.5)], [np.sin(0.5), np.cos(0.5)]])
    write_obj(tmp_path / "strip.obj", V, F)
    write_pose(tmp_path / "turned.txt", V @ turn.T)
    return tmp_path / "strip.obj", tmp_path / "turned.txt"


def test_an_ill_conditioned_system_is_named_by_info_export_and_the_app(capsys, tmp_path):
    mesh, pose = sliver_strip(tmp_path)
    code, out, err = run(capsys, "info", mesh, pose, "--json")
    notes = json.loads(out)["warnings"]
    assert code == 0 and err == [] and any("ill-conditioned" in n and "thinnest triangles" in n for n in notes)
    code, _, err = run(capsys, "export", mesh, pose, "--out", tmp_path / "frames", "--frames", "3")
    assert code == 0 and [line for line in err if "ill-conditioned" in line] == [
        line for line in err if line.startswith("shapeinterp: warning: the ARAP system is ill-conditioned")]
    assert len([line for line in err if "ill-conditioned" in line]) == 1
    state = AppState(load_input(mesh, pose, interface="app"), mesh, pose)
    assert "ill-conditioned" in state.warning_line()


def test_a_mirror_image_kept_with_mirror_never_is_named_in_the_words_of_the_command_line(capsys, seed_dir):
    code, out, _ = run(capsys, "info", seed_dir / "man.obj", seed_dir / "keyframe.txt", "--mirror", "never", "--json")
    notes = " ".join(json.loads(out)["warnings"])
    assert code == 0 and "mirror image" in notes and "--mirror auto" in notes and "mirror='auto'" not in notes


@pytest.mark.slow  # real processes
def test_odd_file_names_are_printed_escaped_and_never_fail_after_the_work(tmp_path):
    """A name with a non-UTF-8 byte and a newline: info and export exit 0 on a UTF-8 stdout."""
    folder = os.fsencode(tmp_path)
    mesh, pose = os.path.join(folder, b"m\xff\n.obj"), os.path.join(folder, b"p\xff.txt")
    for src, dst in ((MAN, mesh), (POSE, pose)):
        with open(src, "rb") as fh, open(dst, "wb") as out:
            out.write(fh.read())
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    out_dir = os.path.join(folder, b"o\xff")
    for args in (["info", mesh, pose], ["export", mesh, pose, "--out", out_dir, "--frames", "2"]):
        result = subprocess.run([sys.executable, "-m", "shapeinterp", *args], cwd=ROOT, env=env,
                                capture_output=True, timeout=120)
        assert result.returncode == 0, result.stderr
        text = result.stdout.decode("utf-8")  # valid UTF-8: every name escaped
        assert "m\\xff\\n.obj" in text or args[0] == "export"
    assert sorted(os.listdir(out_dir)) == [b"frame_0000.obj", b"frame_0001.obj"]
    assert b"o\\xff" in result.stdout

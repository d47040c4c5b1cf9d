"""SIGINT, SIGTERM and SIGHUP during a real export: exit 128 + signal, one line, nothing left behind."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from shapeinterp.app.loading import default_files
from tests.support.paths import ROOT

MAN, POSE = (str(p) for p in default_files())

#: Runs the CLI with SIGINT at its default even when the test runner inherited it ignored
#: (a background job of a non-interactive shell: ``pytest & wait``); the CLI itself keeps an
#: inherited SIG_IGN, as POSIX programs do.
CLI = [sys.executable, "-c", "import runpy, signal; signal.signal(signal.SIGINT, signal.default_int_handler); "
       "runpy.run_module('shapeinterp', run_name='__main__', alter_sys=True)"]


def start_export(out, *extra):
    return subprocess.Popen([*CLI, "render", MAN, POSE, "--out", str(out), "--frames", "2000", "--size", "300x300",
                             *extra], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def wait_for_partial_output(process, directory, timeout=120):
    """Wait (on state, polling) until a temporary output under ``directory`` has bytes."""
    deadline = time.monotonic() + timeout
    while not any(p.is_file() and p.stat().st_size > 0 for p in directory.rglob("*")):
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "no partial output in time"
        time.sleep(0.02)


@pytest.mark.parametrize("name", ["a.mp4", "pngs"])
@pytest.mark.parametrize("signum,code,said", [(signal.SIGTERM, 143, "interrupted by SIGTERM"),
                                              (signal.SIGHUP, 129, "interrupted by SIGHUP"),
                                              (signal.SIGINT, 130, "interrupted")])
def test_signal_during_an_export_leaves_nothing(tmp_path, name, signum, code, said):
    process = start_export(tmp_path / name)
    wait_for_partial_output(process, tmp_path)
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == code, stderr
    assert stderr.splitlines() == [f"shapeinterp: error: {said}; no output was written"]
    assert os.listdir(tmp_path) == []


def test_signal_keeps_the_old_output(tmp_path):
    old = tmp_path / "pngs"
    old.mkdir()
    (old / "frame_0000.png").write_bytes(b"old")
    process = start_export(old)
    wait_for_partial_output(process, tmp_path)  # the old frame has bytes: wait for the new one
    deadline = time.monotonic() + 120
    while not any(p.stat().st_size > 0 for p in tmp_path.glob(".pngs.*.tmp/*")):
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.02)
    process.send_signal(signal.SIGTERM)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 143, stderr
    assert stderr.splitlines() == ["shapeinterp: error: interrupted by SIGTERM; the old output is kept"]
    assert os.listdir(tmp_path) == ["pngs"] and os.listdir(old) == ["frame_0000.png"]


def test_an_ignored_sighup_stays_ignored(tmp_path):
    """``nohup shapeinterp render ...``: the hang-up is ignored, the export completes."""
    process = subprocess.Popen([sys.executable, "-c", "import runpy, signal; signal.signal(signal.SIGHUP, "
                                "signal.SIG_IGN); runpy.run_module('shapeinterp', run_name='__main__', alter_sys=True)",
                                "render", MAN, POSE, "--out", str(tmp_path / "pngs"), "--frames", "40",
                                "--size", "120x120"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    wait_for_partial_output(process, tmp_path)
    process.send_signal(signal.SIGHUP)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 0, stderr
    assert os.listdir(tmp_path) == ["pngs"] and len(os.listdir(tmp_path / "pngs")) == 40

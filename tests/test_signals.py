"""SIGINT, SIGTERM and SIGHUP during a real export: exit 128 + signal, one line, nothing left behind.

The tests wait on the export's state, never on time: each waits (polling)
until the export's temporary output holds bytes, freezes the process with
SIGSTOP, checks that it is still mid-export, and only then sends the signal
under test and lets it go on with SIGCONT. So the signal always arrives
while frames are being written, however busy the machine is (a loaded
machine may otherwise let a short export finish between two polls).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from shapeinterp.app.loading import default_files
from tests.support.paths import ROOT

pytestmark = [pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc to see a stopped process"),
              pytest.mark.slow]  # real processes, stopped and signalled

MAN, POSE = (str(p) for p in default_files())

#: Runs the CLI with SIGINT at its default even when the test runner inherited it ignored
#: (a background job of a non-interactive shell: ``pytest & wait``); the CLI itself keeps an
#: inherited SIG_IGN, as POSIX programs do.
CLI = [sys.executable, "-c", "import runpy, signal; signal.signal(signal.SIGINT, signal.default_int_handler); "
       "runpy.run_module('shapeinterp', run_name='__main__', alter_sys=True)"]
#: The same with SIGHUP ignored, as ``nohup`` starts it.
NOHUP = [sys.executable, "-c", "import runpy, signal; signal.signal(signal.SIGHUP, signal.SIG_IGN); "
         "runpy.run_module('shapeinterp', run_name='__main__', alter_sys=True)"]
#: How often a wait looks at the state again (seconds): the cadence of polling, not a deadline.
POLL = 0.02


def start_export(out, *extra, cli=CLI, frames=2000, size="300x300"):
    return subprocess.Popen([*cli, "render", MAN, POSE, "--out", str(out), "--frames", str(frames), "--size", size,
                             *extra], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def files_with_bytes(directory, pattern="**/*"):
    """The files under ``directory`` matching ``pattern`` that hold bytes (ones that vanish meanwhile left out)."""
    found = []
    for path in directory.glob(pattern):
        try:
            if path.is_file() and path.stat().st_size > 0:
                found.append(path)
        except OSError:  # renamed or removed by the export while we looked
            continue
    return found


def temporary_output(directory):
    """The export's temporaries under ``directory`` that hold bytes (``.NAME.PID-START.XXXXXXXX.tmp...``)."""
    return [p for p in files_with_bytes(directory) if any(".tmp" in part for part in p.relative_to(directory).parts)]


def is_stopped(pid):
    """True once the process is stopped (``T`` in /proc/PID/stat)."""
    with open(f"/proc/{pid}/stat", "rb") as fh:
        return fh.read().rsplit(b")", 1)[1].split()[0] in (b"T", b"t")


def freeze_mid_export(process, mid_export):
    """Wait until ``mid_export()``, then stop the process there (SIGSTOP); returns with it stopped.

    The condition is checked again once the process is stopped, so that it
    holds of the frozen process. Returns False if the export ended first
    (the caller starts a longer one).
    """
    while process.poll() is None:
        if mid_export():
            process.send_signal(signal.SIGSTOP)
            while not is_stopped(process.pid):
                if process.poll() is not None:
                    return False
                time.sleep(POLL)
            if mid_export():
                return True
            process.send_signal(signal.SIGCONT)
        time.sleep(POLL)
    return False


def signal_mid_export(process, signum, mid_export):
    """Deliver ``signum`` to the process while ``mid_export()`` holds; then wait for it to exit."""
    assert freeze_mid_export(process, mid_export), process.communicate()
    process.send_signal(signum)
    process.send_signal(signal.SIGCONT)
    return process.communicate()


@pytest.mark.parametrize("name", ["a.mp4", "pngs"])
@pytest.mark.parametrize("signum,code,said", [(signal.SIGTERM, 143, "interrupted by SIGTERM"),
                                              (signal.SIGHUP, 129, "interrupted by SIGHUP"),
                                              (signal.SIGINT, 130, "interrupted")])
def test_signal_during_an_export_leaves_nothing(tmp_path, name, signum, code, said):
    process = start_export(tmp_path / name)
    _, stderr = signal_mid_export(process, signum, lambda: temporary_output(tmp_path) != [])
    assert process.returncode == code, stderr
    assert stderr.splitlines() == [f"shapeinterp: error: {said}; no output was written"]
    assert os.listdir(tmp_path) == []


def test_signal_keeps_the_old_output(tmp_path):
    old = tmp_path / "pngs"
    old.mkdir()
    (old / "frame_0000.png").write_bytes(b"old")
    process = start_export(old)
    _, stderr = signal_mid_export(process, signal.SIGTERM, lambda: files_with_bytes(tmp_path, ".pngs.*.tmp/*") != [])
    assert process.returncode == 143, stderr
    assert stderr.splitlines() == ["shapeinterp: error: interrupted by SIGTERM; the old output is kept"]
    assert os.listdir(tmp_path) == ["pngs"] and os.listdir(old) == ["frame_0000.png"]


def test_an_ignored_sighup_stays_ignored(tmp_path):
    """``nohup shapeinterp render ...``: a hang-up that comes mid-export is ignored, the export completes."""
    for frames in (40, 400, 4000):  # a longer export if a short one ended before it could be frozen (bounded)
        attempt = tmp_path / str(frames)
        attempt.mkdir()
        out = attempt / "pngs"
        process = start_export(out, cli=NOHUP, frames=frames, size="120x120")
        if freeze_mid_export(process, lambda: temporary_output(attempt) != [] and not out.exists()):
            break
        process.communicate()
    else:
        pytest.fail("no export could be frozen mid-way")
    process.send_signal(signal.SIGHUP)
    process.send_signal(signal.SIGCONT)
    _, stderr = process.communicate()
    assert process.returncode == 0, stderr
    assert os.listdir(attempt) == ["pngs"] and len(os.listdir(out)) == frames

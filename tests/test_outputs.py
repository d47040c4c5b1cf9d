"""Outputs stay all-or-nothing: leftovers of killed runs, interrupts during a swap, failing encoders, parallel runs."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap

import pytest

from shapeinterp.app import cli
from shapeinterp.app.loading import default_files
from tests.support.paths import ROOT

MAN, POSE = (str(p) for p in default_files())


def listing(directory):
    return sorted(os.listdir(directory))


def run_cli(capsys, *argv):
    code = cli.main([str(a) for a in argv])
    _, err = capsys.readouterr()
    return code, err.splitlines()


def start_time(pid):
    """Field 22 of /proc/PID/stat: when the process started, in clock ticks after boot."""
    with open(f"/proc/{pid}/stat", "rb") as fh:
        return int(fh.read().rsplit(b")", 1)[1].split()[19])


def dead_pid():
    """The PID of a process that surely ran and is gone (spawned and reaped)."""
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait()
    return process.pid


# ----------------------------------------------------------------------------- 10: leftovers of kill -9


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs /proc")
def test_stale_temporaries_of_dead_runs_are_removed_and_live_ones_kept(capsys, tmp_path):
    me = f"{os.getpid()}-{start_time(os.getpid())}"
    gone = f"{dead_pid()}-12345"
    reused = f"{os.getpid()}-{start_time(os.getpid()) + 1}"  # a live PID, but not the process that made it
    stale = [f".objs.{gone}.0badc0de.tmp", f".objs.{gone}.0badc0df.tmp.old", f".objs.{reused}.00000001.tmp",
             f".a.gif.{gone}.0badc0de.tmp.gif"]
    live = [f".objs.{me}.0000beef.tmp", f".a.gif.{me}.0000beef.tmp.gif"]
    others = [f".other.{gone}.0badc0de.tmp", ".objs.0badc0de.tmp"]  # another target's; no owner recorded
    for name in stale + live + others:
        if name.endswith(".gif"):
            (tmp_path / name).write_bytes(b"x" * 1000)
        else:
            (tmp_path / name).mkdir()
            (tmp_path / name / "frame_0000.obj").write_text("partial")
    assert run_cli(capsys, "export", MAN, POSE, "--out", tmp_path / "objs", "--frames", "3")[0] == 0
    assert run_cli(capsys, "render", MAN, POSE, "--out", tmp_path / "a.gif", "--frames", "3", "--size", "60x60")[0] == 0
    assert listing(tmp_path) == sorted(["objs", "a.gif", *live, *others])


def test_a_swap_killed_between_its_renames_gets_the_old_output_back(tmp_path):
    """kill -9 after the old directory was moved aside: the next run puts it back before checking the target."""
    aside = tmp_path / f".objs.{dead_pid()}-1.0badc0de.tmp.old"
    aside.mkdir()
    (aside / "notes.txt").write_text("mine")  # the next run must see that and refuse, not delete it
    result = subprocess.run([sys.executable, "-m", "shapeinterp", "export", MAN, POSE, "--out", str(tmp_path / "objs")],
                            cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "notes.txt" in result.stderr
    assert listing(tmp_path) == ["objs"] and listing(tmp_path / "objs") == ["notes.txt"]


# ----------------------------------------------------------------------------- 11: interrupted swaps


def fail_once(monkeypatch, module, name, when, before=True):
    """Make ``module.name(*args)`` raise KeyboardInterrupt the first time ``when(*args)``, before or after the call."""
    real = getattr(module, name)
    fired = []

    def patched(*args, **kwargs):
        if fired or not when(*args):
            return real(*args, **kwargs)
        fired.append(args)
        if not before:
            real(*args, **kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(module, name, patched)
    return fired


def arg(i, test):
    return lambda *args: len(args) > i and test(os.fspath(args[i]))


OLD = "interrupted; the old output is kept"
NEW = "interrupted after the new output was in place"
DIR_STEPS = [  # (function, which call, interrupted before or after it, the output then)
    ("rename", arg(0, lambda p: p.endswith("/objs")), True, OLD),  # moving the old directory aside
    ("rename", arg(0, lambda p: p.endswith("/objs")), False, OLD),
    ("rename", arg(1, lambda p: p.endswith("/objs")), True, OLD),  # moving the new one in
    ("rename", arg(1, lambda p: p.endswith("/objs")), False, NEW),
    ("rmtree", arg(0, lambda p: p.endswith(".old")), True, NEW),   # removing the old one
    ("rmtree", arg(0, lambda p: p.endswith(".old")), False, NEW),
]


@pytest.mark.parametrize("name,when,before,said", DIR_STEPS)
def test_interrupt_at_each_step_of_a_directory_swap(capsys, tmp_path, monkeypatch, name, when, before, said):
    out = tmp_path / "objs"
    out.mkdir()
    for i in range(7):
        (out / f"frame_{i:04d}.obj").write_text("old")
    fired = fail_once(monkeypatch, os if name == "rename" else shutil, name, when, before)
    code, err = run_cli(capsys, "export", MAN, POSE, "--out", out, "--frames", "3")
    assert fired and code == 130
    assert err == [f"shapeinterp: error: {said}"]
    assert listing(tmp_path) == ["objs"]
    if said == OLD:
        assert listing(out) == [f"frame_{i:04d}.obj" for i in range(7)]
    else:
        assert listing(out) == [f"frame_{i:04d}.obj" for i in range(3)] and "shapeinterp" in (out / "frame_0000.obj").read_text()


@pytest.mark.parametrize("old", [False, True])
@pytest.mark.parametrize("before", [True, False])
def test_interrupt_while_a_file_is_moved_into_place(capsys, tmp_path, monkeypatch, old, before):
    out = tmp_path / "a.json"
    if old:
        out.write_text("old")
    fired = fail_once(monkeypatch, os, "replace", arg(1, lambda p: p.endswith("/a.json")), before)
    code, err = run_cli(capsys, "export", MAN, POSE, "--out", out, "--format", "json", "--frames", "3")
    assert fired and code == 130
    said = NEW if not before else OLD if old else "interrupted; no output was written"
    assert err == [f"shapeinterp: error: {said}"]
    assert listing(tmp_path) == (["a.json"] if old or not before else [])
    if not before:
        assert out.read_text().startswith("{")
    elif old:
        assert out.read_text() == "old"


# ----------------------------------------------------------------------------- 12: a failing encoder


def run_limited(script, *argv, limit):
    """Run ``script`` in a child Python whose files may not grow beyond ``limit`` bytes (RLIMIT_FSIZE)."""
    code = textwrap.dedent(f"""
        import resource, sys
        resource.setrlimit(resource.RLIMIT_FSIZE, ({limit}, {limit}))
    """) + textwrap.dedent(script)
    return subprocess.run([sys.executable, "-c", code, *map(str, argv)], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)


MAIN = """
    from shapeinterp.app.cli import main
    sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.slow  # real processes or encoders
@pytest.mark.parametrize("old", [False, True])
def test_mp4_whose_encoder_fails_is_an_error_and_leaves_nothing(tmp_path, old):
    out = tmp_path / "a.mp4"
    if old:
        out.write_bytes(b"old")
    result = run_limited(MAIN, "render", MAN, POSE, "--out", out, "--frames", "30", "--size", "200x200", limit=20_000)
    assert result.returncode == 1, result
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"shapeinterp: error: {out}: the MP4 encoder (ffmpeg) failed"), lines
    assert lines[0].endswith("the old output is kept" if old else "no output was written")
    assert "wrote" not in result.stdout
    assert listing(tmp_path) == (["a.mp4"] if old else [])
    if old:
        assert out.read_bytes() == b"old"


@pytest.mark.slow  # real processes or encoders
def test_an_mp4_is_checked_before_it_is_moved_into_place(tmp_path):
    """A truncated file (no moov atom) or one with too few frames is refused."""
    from shapeinterp.app.export.writers import check_mp4
    from shapeinterp.app.atomic import WriteError

    good = tmp_path / "good.mp4"
    assert subprocess.run([sys.executable, "-m", "shapeinterp", "render", MAN, POSE, "--out", str(good), "--frames",
                           "4", "--size", "64x64"], cwd=ROOT, capture_output=True, timeout=60).returncode == 0
    check_mp4(good, 4, good)
    with pytest.raises(WriteError, match="has 4 frames, expected 5"):
        check_mp4(good, 5, good)
    data = good.read_bytes()
    cut = tmp_path / "cut.mp4"
    cut.write_bytes(data[:-200])
    with pytest.raises(WriteError, match="incomplete"):
        check_mp4(cut, 4, cut)


# ----------------------------------------------------------------------------- 13: parallel runs


SWAPPER = """
    import sys
    from pathlib import Path
    from shapeinterp.app.atomic import atomic_dir
    out, failures = Path(sys.argv[1]), []
    for _ in range(50):
        try:
            with atomic_dir(out) as tmp:
                for i in range(200):
                    (tmp / f"frame_{i:04d}.txt").write_text("x")
        except Exception as exc:
            failures.append(exc)
    print(len(failures), "failures:", *failures[:1])
"""


@pytest.mark.slow  # real processes or encoders
def test_parallel_swaps_of_one_directory_never_see_foreign_files(tmp_path):
    """Four processes replacing one frame directory again and again: each replaces it whole, none refuses."""
    out = tmp_path / "frames"
    runs = [subprocess.Popen([sys.executable, "-c", textwrap.dedent(SWAPPER), str(out)], cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(4)]
    results = [p.communicate(timeout=300) for p in runs]
    assert [p.returncode for p in runs] == [0] * 4, results
    assert all(stdout.startswith("0 failures") for stdout, _ in results), results
    assert listing(tmp_path) == ["frames"] and listing(out) == [f"frame_{i:04d}.txt" for i in range(200)]


@pytest.mark.slow  # real processes or encoders
def test_parallel_exports_to_one_directory_all_succeed(tmp_path):
    out = tmp_path / "objs"
    for _ in range(3):
        runs = [subprocess.Popen([sys.executable, "-m", "shapeinterp", "export", MAN, POSE, "--out", str(out),
                                  "--frames", "60"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True) for _ in range(4)]
        results = [(p.wait(timeout=120), p.stderr.read()) for p in runs]
        for p in runs:
            p.stdout.close()
            p.stderr.close()
        assert all(code == 0 for code, _ in results), results
        assert listing(tmp_path) == ["objs"]
        assert listing(out) == [f"frame_{i:04d}.obj" for i in range(60)]


# ----------------------------------------------------------------------------- 14: no fork while threads run


THREADED_MP4 = """
    import os, sys, threading
    forks = []
    os.register_at_fork(before=lambda: forks.append(1))
    stop = threading.Event()
    workers = [threading.Thread(target=stop.wait) for _ in range(4)]
    for w in workers:
        w.start()
    from shapeinterp.app.cli import main
    code = main(sys.argv[1:])
    stop.set()
    for w in workers:
        w.join()
    print("forks", len(forks))
    sys.exit(code)
"""


@pytest.mark.slow  # real processes or encoders
def test_mp4_export_with_threads_running_starts_ffmpeg_without_fork(tmp_path):
    out = tmp_path / "a.mp4"
    result = run_limited(THREADED_MP4, "render", MAN, POSE, "--out", out, "--frames", "6", "--size", "64x64",
                         limit=-1)
    assert result.returncode == 0, result.stderr
    assert "Exception ignored" not in result.stderr and "Traceback" not in result.stderr, result.stderr
    assert "forks 0" in result.stdout, result.stdout  # a Python-level fork (preexec_fn) runs the at-fork hooks
    assert listing(tmp_path) == ["a.mp4"]

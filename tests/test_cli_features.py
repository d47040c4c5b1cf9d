"""Command-line features: frames at chosen times, --turns, the progress bar, the wireframe threshold,
--version and unknown commands, the report's figures, and the quick benchmark's targets line."""

from __future__ import annotations

import subprocess
import sys

import pytest

from shapeinterp.app import cli
from shapeinterp.app.loading import default_files
from tests.support.paths import ROOT

MAN, POSE = (str(p) for p in default_files())


def run(capsys, *argv):
    """main(argv) -> (exit code, stdout, stderr lines)."""
    code = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err.splitlines()


def one_error(err, *fragments):
    assert len(err) == 1, err
    assert err[0].startswith("shapeinterp: error: ") and "Traceback" not in err[0]
    for fragment in fragments:
        assert fragment in err[0], err[0]


# ----------------------------------------------------------------------------- item 20: the quick benchmark


@pytest.mark.slow
def test_quick_benchmark_judges_no_targets():
    result = subprocess.run([sys.executable, "benchmarks/bench_arap.py", "--quick", "--no-readme"], cwd=ROOT,
                            capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    assert "judged on the full run only" in result.stdout
    assert "NOT met" not in result.stdout and "(met)" not in result.stdout

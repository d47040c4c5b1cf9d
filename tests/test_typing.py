"""The type hints hold: ``scripts/typecheck.py`` (mypy, core/ strict, app/ default) passes, and they ship.

mypy is in the ``test`` extra; where it is not installed the check skips
(fails in CI, see :func:`tests.conftest.skip_or_fail`).
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import pytest

from tests.conftest import skip_or_fail
from tests.support.paths import ROOT

SCRIPT = ROOT / "scripts" / "typecheck.py"


@pytest.mark.slow
def test_mypy_passes_on_core_strict_and_app():
    if importlib.util.find_spec("mypy") is None:
        skip_or_fail("mypy is not installed (pip install -e '.[test]')")
    result = subprocess.run([sys.executable, str(SCRIPT)], capture_output=True, text=True, timeout=600,
                            stdin=subprocess.DEVNULL)
    if result.returncode != 0:
        pytest.fail(f"scripts/typecheck.py failed (exit {result.returncode}):\n{result.stdout}{result.stderr}",
                    pytrace=False)


def test_package_ships_its_type_hints():
    """PEP 561: the marker is in the package and named as package data, so the wheel carries it."""
    assert (ROOT / "shapeinterp" / "py.typed").is_file()
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert '"shapeinterp" = ["py.typed"]' in pyproject

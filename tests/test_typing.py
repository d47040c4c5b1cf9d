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


def test_no_module_of_the_package_is_left_unchecked():
    """No override switches mypy off for the project's own modules, so the check above covers all of them."""
    import tomllib

    overrides = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["mypy"]["overrides"]
    unchecked = [module for override in overrides if override.get("ignore_errors")
                 for module in ([override["module"]] if isinstance(override["module"], str) else override["module"])]
    assert [m for m in unchecked if m == "shapeinterp" or m.startswith("shapeinterp.")] == []
    strict = [override for override in overrides if "shapeinterp.core.*" in override["module"]]
    assert strict and all(strict[0].get(flag) for flag in ("disallow_untyped_defs", "disallow_any_generics",
                                                            "warn_return_any", "no_implicit_reexport"))

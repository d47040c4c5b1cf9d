"""Loading the repository's scripts (``scripts/*.py``, not a package) as modules."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

__all__ = ["SCRIPTS", "load_script"]

SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"


def load_script(name):
    """The module of ``scripts/NAME.py``, loaded once per process.

    Parameters
    ----------
    name : str
        File name without ``.py``.

    Returns
    -------
    module
    """
    key = f"_scripts_{name}"
    if key not in sys.modules:
        spec = importlib.util.spec_from_file_location(key, SCRIPTS / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[key] = module
        spec.loader.exec_module(module)
    return sys.modules[key]

"""Type-check the package with mypy: ``core/`` strictly, ``app/`` with the default settings.

The installed package maps its subpackages onto the repository's top-level
folders (``shapeinterp.core`` is ``core/``, ``shapeinterp.app`` is ``app/``,
see ``package-dir`` in pyproject.toml), a layout mypy cannot follow from the
source tree. This script builds the package as mypy expects it in a temporary
folder (``shapeinterp/`` holding copies of ``shapeinterp/*.py`` and links
``core``, ``app`` and ``assets`` to the repository's folders), then runs
mypy there with the ``[tool.mypy]`` settings of pyproject.toml:

- ``shapeinterp.core`` with ``--strict`` (set per module in pyproject.toml);
- ``shapeinterp.app`` with the default settings.

Usage::

    python scripts/typecheck.py          # both checks
    python scripts/typecheck.py core     # one of them

mypy runs as ``python -m mypy`` under the running interpreter (install it with
the ``test`` extra). The exit code is 0 when both checks pass, 1 when mypy
reports an error (its output is printed), 2 when mypy is not installed.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
LINKED = ("core", "app", "assets")  # the repository's folders that are subpackages of shapeinterp
TARGETS = {
    "core": ["--strict"],  # strict in pyproject.toml too (per module), so imports of core stay strict
    "app": [],  # the default settings (and the per-module overrides of pyproject.toml)
}


def build_tree(root: Path) -> Path:
    """Lay out the package under ``root`` as it is installed; return the ``shapeinterp`` folder."""
    package = root / "shapeinterp"
    package.mkdir()
    for source in (REPO / "shapeinterp").iterdir():
        if source.is_file():  # __init__.py, __main__.py, py.typed
            shutil.copy2(source, package / source.name)
    for name in LINKED:
        os.symlink(REPO / name, package / name, target_is_directory=True)
    return package


def run_mypy(root: Path, target: str, flags: list[str]) -> subprocess.CompletedProcess[str]:
    """Run mypy on ``shapeinterp/<target>`` in ``root`` with the settings of pyproject.toml."""
    command = [
        sys.executable, "-m", "mypy",
        "--config-file", str(REPO / "pyproject.toml"),
        "--cache-dir", str(root / ".mypy_cache"),
        *flags,
        "-p", f"shapeinterp.{target}",
    ]
    env = {**os.environ, "MYPYPATH": str(root)}
    return subprocess.run(command, cwd=root, env=env, capture_output=True, text=True)


def repository_paths(output: str) -> str:
    """mypy's messages with the repository's paths (``core/mesh.py``, not ``shapeinterp/core/mesh.py``)."""
    lines = []
    for line in output.splitlines():
        for name in LINKED:
            if line.startswith(f"shapeinterp/{name}/"):
                line = line[len("shapeinterp/"):]
        lines.append(line)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the checks named on the command line (all by default); return the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("targets", nargs="*", metavar="TARGET",
                        help=f"what to check: {', '.join(TARGETS)} (default: all)")
    args = parser.parse_args(argv)
    unknown = [name for name in args.targets if name not in TARGETS]
    if unknown:
        parser.error(f"unknown target {unknown[0]!r}; expected one of {', '.join(TARGETS)}")
    targets = args.targets or list(TARGETS)
    if importlib.util.find_spec("mypy") is None:
        print(f"mypy is not installed for {sys.executable} (pip install -e '.[test]')", file=sys.stderr)
        return 2
    failed = False
    with tempfile.TemporaryDirectory(prefix="shapeinterp-typecheck-") as tmp:
        root = Path(tmp)
        build_tree(root)
        for target in targets:
            result = run_mypy(root, target, TARGETS[target])
            status = "ok" if result.returncode == 0 else "FAILED"
            print(f"== mypy shapeinterp.{target} ({' '.join(TARGETS[target]) or 'default'}): {status}")
            output = (result.stdout + result.stderr).strip()
            if output:
                print(repository_paths(output))
            failed = failed or result.returncode != 0
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

"""Rules of the repository's layout that no single module's test sees."""

from __future__ import annotations

import re

import pytest

from tests.support.paths import ROOT

SCRIPTS = sorted([*(ROOT / "benchmarks").glob("*.py"), *(ROOT / "scripts").glob("*.py")])


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_benchmarks_and_scripts_neither_edit_sys_path_nor_import_the_tests(path):
    text = path.read_text()
    # a script's own folder is on sys.path already; the package is installed
    assert not re.search(r"sys\.path\s*(\.\s*(insert|append|extend)|\[|\s*=|\s*\+=)", text), path.name
    assert not re.search(r"^\s*(from|import)\s+tests\b", text, re.M), path.name


def test_there_are_scripts_to_check():
    assert len(SCRIPTS) >= 10

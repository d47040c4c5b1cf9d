"""The README's promises: its commands are the ones CI runs, it stays short, and the pages it
points to hold the benchmark tables and the app's key list."""

from __future__ import annotations

import re

from tests.support.paths import ROOT

README = (ROOT / "README.md").read_text()
DOCS = ROOT / "docs"

#: The README's two set-up commands: run the app, run the tests (as CI does).
APP_COMMAND = "python3 -m venv .venv && .venv/bin/pip install -e '.[test]' && .venv/bin/shapeinterp"
TEST_COMMAND = ("python3 -m venv .venv && .venv/bin/pip install -q -c .ci/constraints.txt -e '.[test]' "
                "&& .venv/bin/python -m pytest")
#: The benchmark scripts that write a table into docs/performance.md (``publish(NAME, ...)``).
BENCHMARK_TABLES = ("arap", "io", "keyframes", "deform", "mesh")
#: "At most about 300 lines".
README_MAX_LINES = 300


def shell_blocks(text):
    return re.findall(r"```sh\n(.*?)```", text, re.S)


def test_two_setup_commands_and_ci_runs_the_test_command():
    setup = [b.strip() for b in shell_blocks(README)[:2]]
    assert setup == [APP_COMMAND, TEST_COMMAND]
    assert TEST_COMMAND in (ROOT / ".ci" / "run").read_text()


def test_the_readme_names_the_fast_subset():
    assert 'pytest -m "not slow"' in README


def test_the_readme_is_short():
    assert len(README.splitlines()) <= README_MAX_LINES


def test_the_readme_shows_a_picture_and_the_licence_of_the_mesher():
    pictures = re.findall(r"!\[[^]]*\]\((docs/[^)]+\.(?:png|gif))\)", README)
    assert pictures and all((ROOT / p).is_file() for p in pictures)
    licence = README.split("## Licence")[1]
    assert "triangle" in licence and "non-commercial" in licence and "core/triangulate.py" in licence


def test_benchmark_tables_come_from_the_scripts():
    page = (DOCS / "performance.md").read_text()
    for name in BENCHMARK_TABLES:
        start, end = f"<!-- bench:{name}:start -->", f"<!-- bench:{name}:end -->"
        assert page.count(start) == 1 and page.count(end) == 1, f"no {name} table in docs/performance.md"
        block = page.split(start)[1].split(end)[0]
        assert f"benchmarks/bench_{name}.py" in block, f"no command in the {name} table"
        assert block.count("|") > 10, f"the {name} table is empty"
        assert start not in README, f"the {name} table is still in the README"


def bench_common():
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_common", ROOT / "benchmarks" / "common.py")
    common = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(common)
    return common


def test_the_benchmarks_write_into_the_performance_page():
    common = bench_common()
    assert common.PERFORMANCE == DOCS / "performance.md"
    for name in BENCHMARK_TABLES:
        assert f'publish("{name}"' in (ROOT / "benchmarks" / f"bench_{name}.py").read_text()


def test_a_table_replaces_only_its_block(tmp_path):
    page = tmp_path / "performance.md"
    page.write_text("# Performance\n\nprose\n\n<!-- bench:io:start -->\nold\n<!-- bench:io:end -->\n\nmore prose\n")
    bench_common().write_doc_block("io", "| new | table |\n", page=page)
    assert page.read_text() == ("# Performance\n\nprose\n\n<!-- bench:io:start -->\n| new | table |\n"
                                "<!-- bench:io:end -->\n\nmore prose\n")
    bench_common().write_doc_block("arap", "T", page=page)  # a new table: appended, the rest kept
    assert page.read_text().endswith("more prose\n\n## Other benchmarks\n\n<!-- bench:arap:start -->\nT\n"
                                     "<!-- bench:arap:end -->\n")


def test_key_table_is_the_apps_shortcut_list():
    from shapeinterp.app.keys import SHORTCUTS
    page = (DOCS / "app.md").read_text()
    table = page.split("| key | action |\n| --- | --- |\n")[1].split("\n\n")[0]
    rows = table.splitlines()
    assert rows == [f"| {key} | {text} |" for key, _, text in SHORTCUTS]

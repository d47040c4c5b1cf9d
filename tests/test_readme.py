"""The README's promises: its commands are the ones CI runs, its tables are filled in."""

from __future__ import annotations

import re

from tests.support.paths import ROOT

README = (ROOT / "README.md").read_text()


def shell_blocks():
    return re.findall(r"```sh\n(.*?)```", README, re.S)


def test_two_setup_commands_and_ci_runs_the_test_command():
    setup = [b.strip() for b in shell_blocks()[:2]]
    assert setup[0].endswith(".venv/bin/shapeinterp")
    assert setup[1].endswith("-m pytest")
    assert setup[1] in (ROOT / ".ci" / "run").read_text()


def test_benchmark_tables_come_from_the_scripts():
    for name in ("arap", "io"):
        block = README.split(f"<!-- bench:{name}:start -->")[1].split(f"<!-- bench:{name}:end -->")[0]
        assert "benchmarks/bench_" in block, f"no command in the {name} table"
        assert block.count("|") > 10, f"the {name} table is empty"


def test_key_table_is_the_apps_shortcut_list():
    from shapeinterp.app.keys import SHORTCUTS
    table = README.split("| key | action |\n| --- | --- |\n")[1].split("\n\n")[0]
    rows = table.splitlines()
    assert rows == [f"| {key} | {text} |" for key, _, text in SHORTCUTS]

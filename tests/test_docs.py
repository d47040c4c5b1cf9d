"""The documentation's examples run, its scene files read, and its links lead somewhere.

Every fenced block of README.md and docs/*.md is found with its page and line:

- a ```sh block whose lines start with ``shapeinterp `` is run line by line with the installed
  console script (beside this interpreter), and must exit 0 and write what its ``--out`` names;
- a ```python block is run as a script;
- a ```json block of docs/scene-format.md is read by ``read_scene``.

Each runs in a fresh temporary folder where ``assets/`` is a copy of the bundled assets, so the
examples' paths resolve and their outputs land there. A block preceded by
``<!-- not run: REASON -->`` (the GUI, long runs, pictures under docs/) is left out; other
```sh blocks (set-up, pytest, benchmark commands) are not CLI examples and are not run.
"""

from __future__ import annotations

import re
import runpy
import shlex
import shutil
import subprocess
import sys
import traceback
import warnings
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.support.paths import ASSETS, ROOT

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PROGRAM = "shapeinterp"
#: Longest a CLI example may take (they are meant to take a second or two).
TIMEOUT_S = 120
NOT_RUN = re.compile(r"<!--\s*not run:\s*(.*?)\s*-->")
FENCE = re.compile(r"```(\w*)\s*$")


@dataclass(frozen=True)
class Block:
    """One fenced block of a page: its language, its text and where it starts."""

    page: str  # relative to the repository
    line: int  # 1-based line of the opening fence
    lang: str
    text: str
    not_run: str | None  # the reason given in a <!-- not run: ... --> just before it

    @property
    def where(self):
        return f"{self.page}:{self.line}"

    def commands(self):
        """The command lines of a ```sh block (continuations joined, comments and blank lines left out)."""
        joined, pending = [], ""
        for line in self.text.splitlines():
            if line.rstrip().endswith("\\"):
                pending += line.rstrip()[:-1].strip() + " "
                continue
            joined.append(pending + line.strip())
            pending = ""
        if pending:
            joined.append(pending)
        return [c.strip() for c in joined if c.strip() and not c.strip().startswith("#")]

    @property
    def is_cli_example(self):
        return self.lang == "sh" and any(c.startswith(PROGRAM + " ") for c in self.commands())


def blocks_of(text, page="<page>"):
    """The fenced blocks of a Markdown text, in order.

    Parameters
    ----------
    text : str
    page : str
        The page's name, for messages.

    Returns
    -------
    list of Block
    """
    lines = text.splitlines()
    found, i = [], 0
    while i < len(lines):
        opening = FENCE.match(lines[i])
        if not opening:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        before = next((lines[k] for k in range(i - 1, -1, -1) if lines[k].strip()), "")
        marker = NOT_RUN.search(before)
        found.append(Block(page, i + 1, opening.group(1), "\n".join(lines[i + 1:j]) + "\n",
                           marker.group(1) if marker else None))
        i = j + 1
    return found


def all_blocks():
    return [b for page in PAGES for b in blocks_of(page.read_text(), str(page.relative_to(ROOT)))]


def runnable(lang):
    if lang == "sh":
        return [b for b in all_blocks() if b.is_cli_example and b.not_run is None]
    return [b for b in all_blocks() if b.lang == lang and b.not_run is None]


def ids(blocks):
    return [b.where for b in blocks]


def console_script():
    """The installed ``shapeinterp`` of this interpreter's environment, as a user would run it."""
    beside = Path(sys.executable).with_name(PROGRAM)
    if beside.exists():
        return [str(beside)]
    found = shutil.which(PROGRAM)
    return [found] if found else [sys.executable, "-m", PROGRAM]


@pytest.fixture(scope="module")
def assets_copy(tmp_path_factory):
    """One copy of the bundled assets for this module (examples never write into the repository)."""
    copy = tmp_path_factory.mktemp("docs_assets") / "assets"
    shutil.copytree(ASSETS, copy, ignore=shutil.ignore_patterns("__pycache__", "*.py"))
    return copy


@pytest.fixture
def workdir(tmp_path, assets_copy):
    """A fresh folder holding ``assets/`` (a link to the module's copy), as the examples expect."""
    (tmp_path / "assets").symlink_to(assets_copy, target_is_directory=True)
    return tmp_path


def output_of(args):
    """What ``--out`` names in a command's arguments, or None."""
    for k, word in enumerate(args):
        if word == "--out" and k + 1 < len(args):
            return args[k + 1]
        if word.startswith("--out="):
            return word.split("=", 1)[1]
    return None


# --------------------------------------------------------------------------- the examples


@pytest.mark.slow  # a real process per example line
@pytest.mark.parametrize("block", runnable("sh"), ids=ids(runnable("sh")))
def test_cli_example(block, workdir):
    commands = block.commands()
    others = [c for c in commands if not c.startswith(PROGRAM + " ")]
    assert not others, f"{block.where}: a CLI example block holds other commands too: {others}"
    for command in commands:
        args = shlex.split(command, comments=True)
        result = subprocess.run([*console_script(), *args[1:]], cwd=workdir, capture_output=True, text=True,
                                timeout=TIMEOUT_S, stdin=subprocess.DEVNULL)
        if result.returncode != 0:
            pytest.fail(f"{block.where}: `{command}` exited {result.returncode}:\n{result.stderr}", pytrace=False)
        assert "Traceback" not in result.stderr, f"{block.where}: `{command}`:\n{result.stderr}"
        out = output_of(args)
        if out is not None and not (workdir / out).exists():
            pytest.fail(f"{block.where}: `{command}` exited 0 but wrote no {out}", pytrace=False)


@pytest.mark.parametrize("block", runnable("python"), ids=ids(runnable("python")))
def test_python_example(block, workdir, monkeypatch):
    script = workdir / "example.py"
    script.write_text(block.text)
    monkeypatch.chdir(workdir)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an example may show a warning; it must not fail for one
        try:
            runpy.run_path(str(script), run_name="__main__")
        except Exception:  # noqa: BLE001  (any failure of the example is the page's)
            pytest.fail(f"{block.where}: the example failed:\n{traceback.format_exc()}", pytrace=False)


@pytest.mark.parametrize("block", [b for b in all_blocks() if b.page == "docs/scene-format.md" and b.lang == "json"],
                         ids=lambda b: b.where)
def test_scene_example_reads(block, tmp_path):
    from shapeinterp import read_scene

    path = tmp_path / "scene.json"
    path.write_text(block.text)
    try:
        read_scene(path)
    except Exception as exc:  # noqa: BLE001
        pytest.fail(f"{block.where}: the scene does not read: {exc}", pytrace=False)


# --------------------------------------------------------------------------- the finder itself


def test_the_pages_have_examples_to_run():
    """Guards the finder: were it to miss blocks, the tests above would pass on nothing."""
    by_page = {}
    for b in runnable("sh") + runnable("python"):
        by_page.setdefault(b.page, set()).add(b.lang)
    assert by_page["README.md"] == {"sh", "python"}
    assert by_page["docs/cli.md"] == {"sh"}
    assert by_page["docs/library.md"] == {"python"}
    assert "python" in by_page["docs/scene-format.md"]
    assert sum(len(b.commands()) for b in runnable("sh")) >= 10 and len(runnable("python")) >= 8
    assert len([b for b in all_blocks() if b.page == "docs/scene-format.md" and b.lang == "json"]) >= 2


def test_the_finder_reads_blocks_markers_and_lines():
    page = "\n".join([
        "# Title", "",
        "```sh", "shapeinterp info a.obj b.txt", "```", "",
        "<!-- not run: opens a window -->", "```sh", "shapeinterp", "```",
        "```sh", "python3 -m venv .venv", "```",
        "```python", "print(1)", "```",
        "```", "plain text", "```",
    ])
    found = blocks_of(page)
    assert [(b.line, b.lang, b.not_run) for b in found] == [
        (3, "sh", None), (8, "sh", "opens a window"), (11, "sh", None), (14, "python", None), (17, "", None)]
    assert [b.is_cli_example for b in found] == [True, False, False, False, False]  # "shapeinterp" alone: the app
    assert found[3].text == "print(1)\n"
    joined = Block("p", 1, "sh", "shapeinterp render a b \\\n  --out x.gif  # a comment\n\n# only a comment\n", None)
    assert joined.commands() == ["shapeinterp render a b --out x.gif  # a comment"]
    assert output_of(shlex.split(joined.commands()[0], comments=True)) == "x.gif"


def test_every_block_that_is_not_run_says_why():
    for b in all_blocks():
        if b.not_run is not None:
            assert b.not_run, f"{b.where}: <!-- not run: --> needs a reason"


# --------------------------------------------------------------------------- links

LINK = re.compile(r"\]\(([^)\s]+)\)")


def slug(heading):
    """GitHub's anchor of a Markdown heading: lower case, punctuation dropped, spaces as hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(page):
    return {slug(line.lstrip("#")) for line in page.read_text().splitlines() if re.match(r"#{1,6} ", line)}


def test_links_between_the_pages_lead_somewhere():
    broken = []
    for page in PAGES:
        for target in LINK.findall(page.read_text()):
            if re.match(r"[a-z]+:", target):  # http:, https:, mailto:
                continue
            path, _, anchor = target.partition("#")
            file = page if not path else (page.parent / path).resolve()
            if not file.exists():
                broken.append(f"{page.relative_to(ROOT)}: {target} (no such file)")
            elif anchor and file.suffix == ".md" and anchor not in anchors(file):
                broken.append(f"{page.relative_to(ROOT)}: {target} (no such heading)")
    assert not broken, "\n".join(broken)

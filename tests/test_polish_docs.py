"""The export command's formats, as the command line takes them, in its help epilog and on the command-line page."""

from __future__ import annotations

import re

from shapeinterp.app.cli.dispatch import build_parsers
from shapeinterp.app.cli.export import FRAME_FORMATS
from tests.support.paths import ROOT

PAGE = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")


def _export_section():
    return PAGE.split("## `shapeinterp export`", 1)[1].split("\n## ", 1)[0]


def test_the_page_lists_every_export_format_and_links_the_gltf_page():
    listed = re.findall(r"--format \{([a-z,]+)\}", _export_section())
    assert listed and all(tuple(choices.split(",")) == FRAME_FORMATS for choices in listed)
    synopsis = re.findall(r"\[--format ([a-z|]+)\]", PAGE.split("## ", 1)[0])
    export_line = [s for s in synopsis if "json" in s]
    assert export_line == ["|".join(FRAME_FORMATS)]
    assert "](gltf.md)" in _export_section()


def test_the_help_epilog_names_gltf_beside_the_other_exports():
    commands, app = build_parsers()
    for parser in (commands, app):
        line = next(row for row in parser.epilog.splitlines() if row.strip().startswith("export"))
        assert all(word in line for word in ("OBJ", "keyframe text", "JSON", "glTF")), line

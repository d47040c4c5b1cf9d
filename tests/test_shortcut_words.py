"""The shortcut list's E row and the app page's Exports paragraph name the export dialog's main formats."""

from __future__ import annotations

from shapeinterp.app.export.job import FORMATS
from shapeinterp.app.keys import SHORTCUTS
from tests.support.paths import ROOT

WORDS = {"gif": "GIF", "mp4": "MP4", "png": "PNG", "obj": "OBJ", "gltf": "glTF"}


def test_the_e_row_and_the_exports_paragraph_name_every_format():
    row = {key: words for key, _, words in SHORTCUTS}["E"]
    page = (ROOT / "docs" / "app.md").read_text(encoding="utf-8")
    exports = page[page.index("## Exports"):]
    assert set(WORDS) <= set(FORMATS)
    for fmt in WORDS:
        assert WORDS[fmt] in row, fmt
        assert WORDS[fmt] in exports.split("\n\n")[1], fmt

"""Where the tests find the repository, the report's seed data and the bundled assets."""

from __future__ import annotations

from pathlib import Path

__all__ = ["ROOT", "SEED", "ASSETS", "CORPUS"]

#: The repository's root folder.
ROOT = Path(__file__).resolve().parents[2]
#: The report's seed data, beside the repository (may be missing on a user's machine).
SEED = ROOT.parent / "shared" / "seed-data"
#: The bundled assets (``shapeinterp.assets``).
ASSETS = ROOT / "assets"
#: The malformed-input corpus of ``tests/corpus``.
CORPUS = ROOT / "tests" / "corpus"

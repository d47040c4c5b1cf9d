"""Write the README's GIF of the bundled waving scene, linear (left) and ARAP (right).

It renders ``assets/wave.json`` with the command line, so the picture is
what ``shapeinterp render`` gives:

    shapeinterp render assets/wave.json --side-by-side --color deviation --onion --size 320x320
        --fps 20 --out docs/wave_side_by_side.gif

Usage::

    .venv/bin/python scripts/scene_gif.py [--out docs/wave_side_by_side.gif]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shapeinterp.app import cli

ROOT = Path(__file__).resolve().parents[1]
#: The command line's arguments after ``render``, except ``--out``.
ARGS = ("--side-by-side", "--color", "deviation", "--onion", "--size", "320x320", "--fps", "20")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "wave_side_by_side.gif")
    args = parser.parse_args(argv)
    return cli.main(["render", str(ROOT / "assets" / "wave.json"), *ARGS, "--out", str(args.out), "--quiet"])


if __name__ == "__main__":
    sys.exit(main())

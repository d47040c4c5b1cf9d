"""``python -m shapeinterp``: the ``shapeinterp`` command line (the app without a command)."""

import sys

from .app.cli import main

if __name__ == "__main__":
    sys.exit(main())

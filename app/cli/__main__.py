"""``python -m shapeinterp.app.cli``: the command line, as ``shapeinterp`` and ``python -m shapeinterp``."""

import sys

from .dispatch import main

if __name__ == "__main__":
    sys.exit(main())

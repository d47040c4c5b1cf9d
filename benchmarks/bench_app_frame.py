"""Per-frame Python work of the app (solve + draw-item updates), headless.

See :mod:`app.gui_bench`. Usage::

    python benchmarks/bench_app_frame.py [--frames N] [--json] [--skip-large]
"""

import sys

from app.gui_bench import main

if __name__ == "__main__":
    sys.exit(main())

"""``reconfig-gui [A.obj B.obj] [--units U]``: the application's entry point.

The start-up itself is in startup.py (shared with selftest.py); its names are
importable from here as before.
"""

from __future__ import annotations

import sys
from typing import List, Optional

from .selftest import run_selftest
from .startup import (APPLICATION, DEFAULT_PAIR, ICON, ORGANIZATION, ROOT, build_parser, initial_paths, start,
                      warm_kernels_in_background)

__all__ = ["APPLICATION", "DEFAULT_PAIR", "ICON", "ORGANIZATION", "ROOT", "build_parser", "initial_paths", "main",
           "start", "warm_kernels_in_background"]


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if args.warm_kernels:  # the frozen app's own way of running engine.warm (see warm_kernels_in_background)
        from engine.warm import warm

        warm()
        return 0
    if args.selftest:  # check the installation: run the steps on the bundled pair, then exit
        return run_selftest(args)
    app, _window = start(argv)
    return app.exec()


if __name__ == "__main__":
    sys.exit(main())

"""``python -m reconfig_gui [A.obj B.obj] [--units U]``."""

import sys

from .app import main

# The guard matters: engine steps may use multiprocessing, whose spawned children
# import the main module again (as __mp_main__) and must not open a second window.
if __name__ == "__main__":
    sys.exit(main())

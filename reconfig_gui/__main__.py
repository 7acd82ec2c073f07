"""``python -m reconfig_gui [A.obj B.obj] [--units U]``."""

import sys

from .app import main

sys.exit(main())

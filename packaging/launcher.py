"""Entry point of the frozen application (PyInstaller runs this file)."""

import multiprocessing
import sys

if __name__ == "__main__":
    # Worker processes of the frozen app re-enter here; freeze_support lets them run.
    multiprocessing.freeze_support()
    from reconfig_gui.app import main

    sys.exit(main())

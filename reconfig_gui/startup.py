"""Starting the application: the command line, the QApplication and the main window.

Both the entry point (app.py) and the self-test (selftest.py) start the application
through :func:`start`; it lives here so that neither imports the other's module back.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import List, Optional

from PySide6.QtWidgets import QApplication

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_PAIR = (ROOT / "resources" / "samples" / "skirt.obj", ROOT / "resources" / "samples" / "crop_top.obj")
ICON = ROOT / "resources" / "icons" / "reconfig.svg"
ORGANIZATION, APPLICATION = "reconfig", "reconfig"


def build_parser() -> argparse.ArgumentParser:
    from .garment_io import UNITS

    p = argparse.ArgumentParser(prog="reconfig-gui", description="Design reconfigurable garments.")
    p.add_argument("garment_a", nargs="?", help="mesh of garment A (default: the bundled skirt)")
    p.add_argument("garment_b", nargs="?", help="mesh of garment B (default: the bundled crop top)")
    p.add_argument("--units", choices=UNITS, default="auto", help="units of the mesh files (default: guess)")
    p.add_argument("--design", help="open a saved design instead of two meshes")
    p.add_argument("--selftest", action="store_true",
                   help="check the installation: run the steps on the bundled pair, exit 0 if all went well")
    p.add_argument("--warm-kernels", action="store_true", help=argparse.SUPPRESS)
    return p


def warm_kernels_in_background() -> None:
    """Compile the engine's kernels in a separate process when they are not cached yet.

    The first Find matches after an install would otherwise compile them in the window's
    process (10-20 s), and the compiler holds the GIL: the window would freeze. A separate
    process fills numba's disk cache while the designer opens garments and decomposes;
    the window then loads the kernels from it.
    """
    import subprocess

    from engine.kernels.cache import kernels_cached

    if kernels_cached():
        return
    cmd = [sys.executable, "--warm-kernels"] if getattr(sys, "frozen", False) else [sys.executable, "-m", "engine.warm"]
    try:
        subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    except OSError:
        pass  # the window compiles them itself on first use


def initial_paths(args) -> dict:
    """The garments to open at start: the given ones, else the bundled pair if present."""
    if args.garment_a or args.garment_b:
        return {s: p for s, p in (("A", args.garment_a), ("B", args.garment_b)) if p}
    return {s: str(p) for s, p in zip("AB", DEFAULT_PAIR) if p.is_file()}


def start(argv: Optional[List[str]] = None):
    """Create the application and the window, and start opening the garments.
    Returns (app, window); :func:`main` then runs the event loop."""
    args = build_parser().parse_args(argv)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setOrganizationName(ORGANIZATION)
    app.setApplicationName(APPLICATION)
    app.setApplicationDisplayName("reconfig")
    if ICON.is_file():
        from PySide6.QtGui import QIcon

        app.setWindowIcon(QIcon(str(ICON)))
    from .main_window import MainWindow

    window = MainWindow(units=args.units)
    window.show()
    warm_kernels_in_background()
    if args.design:
        window.open_session(args.design)
    else:
        window.offer_recovery()
        paths = initial_paths(args)
        if paths:
            window.open_garments(paths, args.units)
    return app, window

"""Where numba caches the engine's compiled kernels, and whether they are there yet.

Apart from engine/kernels/jit.py so that the window can ask at start-up without importing numba
(0.7 s on the GUI thread).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

if getattr(sys, "frozen", False) and "NUMBA_CACHE_DIR" not in os.environ:
    # The frozen application's folder may be read-only: cache in the user's cache folder.
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(base, "reconfig", "numba")


def kernels_cached() -> bool:
    """Whether numba's cache holds the engine's kernels (compiled by an earlier run)."""
    if os.environ.get("NUMBA_CACHE_DIR"):  # then numba caches there only
        roots = [Path(os.environ["NUMBA_CACHE_DIR"])]
    else:  # beside the sources, or the user-wide folder when those are read-only
        roots = [Path(__file__).resolve().parent.parent, Path.home() / ".cache" / "numba"]
    wanted = ("turning_kernels", "enumeration_kernels", "flatten_kernels")
    found = {w for root in roots if root.is_dir() for f in root.rglob("*.nbi") for w in wanted
             if f.name.startswith(w + ".")}
    return len(found) == len(wanted)

"""How the engine's compiled kernels are built: numba, one decorator for all of them.

Why numba: the exact turning-distance sweep and the matching enumeration are loops over
millions of small, data-dependent steps (events of one window, nodes of a depth-first
search) that numpy can only batch with large temporaries and Python can only run at a few
microseconds a step. Compiled, they run 10-50x faster and release the GIL, so the
window's worker threads do not freeze the interface.

Kernels are cached on disk (numba's cache, beside the sources or in NUMBA_CACHE_DIR), so
the compile cost (seconds) is paid once per install, not once per run.
"""

from __future__ import annotations

import os
import sys

if getattr(sys, "frozen", False) and "NUMBA_CACHE_DIR" not in os.environ:
    # The frozen application's folder may be read-only: cache in the user's cache folder.
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(base, "reconfig", "numba")

import numba  # noqa: E402  (after NUMBA_CACHE_DIR is set)


def njit(func=None, **options):
    """numba.njit with the engine's defaults: cached on disk, GIL released.

    Use as ``@njit`` or ``@njit(fastmath=False, ...)``. A function whose source file numba
    cannot find (a frozen build without sources) is compiled uncached rather than refused.
    """
    options.setdefault("nogil", True)

    def build(f):
        try:
            return numba.njit(cache=True, **options)(f)
        except RuntimeError:  # "no locator available": no source file to key the cache on
            return numba.njit(cache=False, **options)(f)

    return build if func is None else build(func)

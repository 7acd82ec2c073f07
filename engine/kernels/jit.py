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
import threading

from . import cache as kernel_cache  # noqa: F401,E402  (sets NUMBA_CACHE_DIR for the frozen app first)
import numba  # noqa: E402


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


_POOL = None
_POOL_LOCK = threading.Lock()
_PREFIX = "engine-kernel"
THREADS = max(1, min(4, os.cpu_count() or 1))


def in_parallel(n: int, run, min_part: int = 64) -> None:
    """Calls run(lo, hi) over [0, n) in up to THREADS parts at once, in threads.

    For kernels that release the GIL and write disjoint parts of their outputs. Threads
    rather than numba's parallel=True: numba's thread pools are either not safe to enter
    from two threads at once (workqueue: it aborts the process) or not safe across fork
    (OpenMP), and the window runs engine work in worker threads while the segment
    flattening forks processes.
    """
    global _POOL
    parts = max(1, min(THREADS, n // min_part))
    if parts == 1:
        if n:
            run(0, n)
        return
    with _POOL_LOCK:
        if _POOL is None:
            from concurrent.futures import ThreadPoolExecutor

            _POOL = ThreadPoolExecutor(max_workers=THREADS, thread_name_prefix=_PREFIX)
    bounds = [n * k // parts for k in range(parts + 1)]
    futures = [_POOL.submit(run, lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:])]
    for f in futures:
        f.result()


def sole_thread() -> bool:
    """True when the caller is the process's only Python thread once the idle kernel pool
    is stopped, so it may fork (a forked child gets only the forking thread, and a pool
    whose threads did not come along would hang its first in_parallel). The pool is
    stopped only when no other thread exists that could be using it; the next
    in_parallel starts a new one (a millisecond)."""
    global _POOL
    with _POOL_LOCK:
        me = threading.current_thread()
        if any(t is not me and not t.name.startswith(_PREFIX) for t in threading.enumerate()):
            return False
        if _POOL is not None:
            _POOL.shutdown(wait=True)
            _POOL = None
        return threading.active_count() == 1

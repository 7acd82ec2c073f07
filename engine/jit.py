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

from . import kernel_cache  # noqa: F401,E402  (sets NUMBA_CACHE_DIR for the frozen app first)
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


def warm() -> float:
    """Compiles (or loads from the cache) every kernel of the engine on tiny inputs;
    returns the seconds it took. `make` runs it after installing, so the first design
    does not wait for the compiler (about 10-20 s on this machine)."""
    import time

    import numpy as np

    from .distance import turning_distance_matrices
    from .matching import enumeration
    from .matching.program import build_program, relax
    from .matching.synthetic import synthetic_instance

    t0 = time.perf_counter()
    rng = np.random.default_rng(0)
    polys = []
    for n in (6, 9, 40, 60):  # small pairs (the exact sweep) and large ones (bound + windows)
        ang = np.sort(rng.uniform(0.0, 2.0 * np.pi, n))
        polys.append(np.c_[np.cos(ang), np.sin(ang)] * rng.uniform(0.8, 1.2, (n, 1)))
    turning_distance_matrices(polys, polys, (False, True))
    sa, sb, D = synthetic_instance(8, 40, 4, seed=0)  # the enumeration's searches
    prog = build_program(sa, sb, 8, 8, D)
    enumeration.search(prog, relax(prog), None, time.perf_counter() + 30.0)
    from .panels.energy import reach_ratio  # E_reach's kernel

    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    reach_ratio(square * 1.5 - 0.25, square, 0.1)
    return time.perf_counter() - t0


if __name__ == "__main__":
    print(f"engine kernels ready ({warm():.1f} s)")

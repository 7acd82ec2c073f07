"""The engine's one way of running independent jobs in worker processes: the candidate
segments' flattening (step 2) and the panel fitting (step 5).

Start method: 'fork' when the caller is the process's only thread once the idle kernel
threads are stopped (kernels.jit.sole_thread: a script or the command line; instant,
nothing re-imported). From a threaded process (the application's worker threads, Qt,
BLAS) forking can deadlock the child, so then 'forkserver', whose server is a fresh
interpreter that has imported the job modules once, and 'spawn' where there is no fork
server. Spawn re-imports the main module in each worker, so an entry script must keep
its start-up under ``if __name__ == "__main__"``.

Callers fall back to running the jobs here when a pool cannot start or breaks.
"""

from __future__ import annotations

import multiprocessing
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Callable, Iterable, Optional, Sequence

from .errors import Cancelled
from .kernels.jit import sole_thread

POLL_S = 0.2  # how often a wait looks at the cancel flag


def start_method() -> str:
    """'fork', 'forkserver' or 'spawn' for a pool started now, from this thread."""
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.current_thread() is threading.main_thread() and sole_thread():
        return "fork"
    return "forkserver" if "forkserver" in methods else "spawn"


def process_pool(workers: int, preload: Sequence[str] = (), initializer: Optional[Callable] = None,
                 initargs: tuple = ()) -> ProcessPoolExecutor:
    """A pool of ``workers`` processes. preload: modules the fork server imports before it
    forks workers (the jobs' own modules), so each worker starts with them loaded."""
    ctx = multiprocessing.get_context(start_method())
    if ctx.get_start_method() == "forkserver" and preload:
        ctx.set_forkserver_preload(list(preload))
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=initializer, initargs=initargs)


def run_jobs(pool: ProcessPoolExecutor, fn: Callable, items: Iterable, on_done: Callable[[int, object], None],
             cancel=None, watchdog_s: Optional[float] = None) -> None:
    """fn(item) for every item on ``pool``; on_done(index, result) on the calling thread
    as each finishes (in the order they finish). A set cancel flag cancels what has not
    started and raises Cancelled; no job finishing for ``watchdog_s`` seconds raises
    TimeoutError (a worker that hangs). A job's exception is raised here."""
    futures = {pool.submit(fn, item): i for i, item in enumerate(items)}
    pending = set(futures)
    last = time.perf_counter()
    while pending:
        finished, pending = wait(pending, timeout=POLL_S, return_when=FIRST_COMPLETED)
        if finished:
            last = time.perf_counter()
        elif watchdog_s is not None and time.perf_counter() - last > watchdog_s:
            raise TimeoutError("the process pool stopped answering")
        for f in finished:
            on_done(futures[f], f.result())
        if cancel is not None and cancel.is_set():
            for f in pending:
                f.cancel()
            raise Cancelled("cancelled by the user")

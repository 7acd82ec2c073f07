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

One long call that cannot report progress or be interrupted itself (a C library's single
call, such as pymeshlab's remesh) runs in a child process of its own (run_in_process), so
the caller's thread keeps reporting and a cancel kills the child at once.
"""

from __future__ import annotations

import multiprocessing
import threading
import time
import traceback
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from multiprocessing.connection import wait as wait_ready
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
             cancel=None, watchdog_s: Optional[float] = None,
             tick: Optional[Callable[[float], None]] = None) -> None:
    """fn(item) for every item on ``pool``; on_done(index, result) on the calling thread
    as each finishes (in the order they finish). A set cancel flag cancels what has not
    started and raises Cancelled; no job finishing for ``watchdog_s`` seconds raises
    TimeoutError (a worker that hangs). A job's exception is raised here. tick(seconds
    since a job last finished, or since the start) is called on the calling thread every
    POLL_S while no job finishes, so a caller can say the work goes on."""
    futures = {pool.submit(fn, item): i for i, item in enumerate(items)}
    pending = set(futures)
    last = time.perf_counter()
    while pending:
        finished, pending = wait(pending, timeout=POLL_S, return_when=FIRST_COMPLETED)
        if finished:
            last = time.perf_counter()
        elif watchdog_s is not None and time.perf_counter() - last > watchdog_s:
            raise TimeoutError("the process pool stopped answering")
        elif tick is not None:
            tick(time.perf_counter() - last)
        for f in finished:
            on_done(futures[f], f.result())
        if cancel is not None and cancel.is_set():
            for f in pending:
                f.cancel()
            raise Cancelled("cancelled by the user")


class ChildDied(RuntimeError):
    """The child process of run_in_process ended without answering (killed, crashed in C
    code, out of memory). ``exitcode``: its exit code, negative for the signal."""

    def __init__(self, exitcode: Optional[int]):
        self.exitcode = exitcode
        self.how = f"killed by signal {-exitcode}" if exitcode is not None and exitcode < 0 else f"exit code {exitcode}"
        super().__init__(f"the child process stopped without an answer ({self.how})")


class ChildTimedOut(TimeoutError):
    """The child process of run_in_process ran past its time bound and was killed."""


def _answer(conn, fn: Callable, args: tuple) -> None:
    """The child's side of run_in_process: ("ok", result) or ("raise", exception)."""
    try:
        answer = ("ok", fn(*args))
    except BaseException as exc:  # the caller sees the error it would have seen in-process
        if hasattr(exc, "add_note"):  # Python 3.11+; the project supports 3.10 too
            exc.add_note("in the child process:\n" + "".join(traceback.format_exception(exc)))
        answer = ("raise", exc)
    try:
        conn.send(answer)
    except Exception as exc:  # an unpicklable exception or result: say so rather than die silently
        conn.send(("raise", RuntimeError(f"{answer[0]}: {answer[1]!r} could not be sent back ({exc})")))
    finally:
        conn.close()


def run_in_process(fn: Callable, args: tuple = (), tick: Optional[Callable[[float], None]] = None, cancel=None,
                   timeout_s: Optional[float] = None, preload: Sequence[str] = ()):
    """fn(*args) in a child process of its own; returns its result.

    fn must be a module-level function (a forkserver or spawn child imports it by name);
    args and the result travel pickled, so arrays come back bit for bit. tick(elapsed_s)
    is called on this thread every POLL_S while the child works. A set cancel flag kills
    the child and raises Cancelled; running past timeout_s kills it and raises
    ChildTimedOut; a child that dies without answering raises ChildDied; fn's own exception
    is raised here. No child outlives the call. preload: modules a fork server imports
    before it forks (fn's module, heavy libraries it uses).
    """
    ctx = multiprocessing.get_context(start_method())
    if ctx.get_start_method() == "forkserver":
        # This module too: the child runs _answer from it, and importing it (numba) costs
        # each child half a second when the server has not.
        ctx.set_forkserver_preload([__name__, *preload])
    mine, theirs = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_answer, args=(theirs, fn, args), daemon=True, name="engine-child")
    t0 = time.perf_counter()
    child.start()
    theirs.close()  # else a dead child's end stays open here and recv never sees EOF
    try:
        while True:
            ready = wait_ready([mine, child.sentinel], timeout=POLL_S)
            if mine in ready:
                try:
                    kind, value = mine.recv()
                except EOFError:
                    child.join(1.0)
                    raise ChildDied(child.exitcode) from None
                if kind == "raise":
                    raise value
                return value
            if child.sentinel in ready and not mine.poll(0):
                # Exited with nothing on the pipe: the answer, if any, would be there first.
                child.join(1.0)  # reaps it, else exitcode is still None
                raise ChildDied(child.exitcode)
            if cancel is not None and cancel.is_set():
                raise Cancelled("cancelled by the user")
            elapsed = time.perf_counter() - t0
            if timeout_s is not None and elapsed > timeout_s:
                raise ChildTimedOut(f"the child process ran for more than {timeout_s:.0f} s")
            if tick is not None:
                tick(elapsed)
    finally:
        mine.close()
        if child.is_alive():
            child.kill()  # SIGKILL: a C call in progress never looks at signals it could catch
        child.join()

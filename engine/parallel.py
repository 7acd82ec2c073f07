"""The engine's one way of running work in other processes: jobs on a pool (the candidate
segments' flattening, step 2, and the panel fitting, step 5; run_jobs for a fixed list,
JobStream when the next jobs depend on the first ones' results) and one call in a child
process of its own (Child, run_in_process: garment B's layout beside A's, pymeshlab's
remesh).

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


class JobStream:
    """Jobs on ``pool`` whose next ones are submitted as earlier ones finish (a search
    that decides what to do next from what it found). Each job carries a tag, handed back
    with its result."""

    def __init__(self, pool: ProcessPoolExecutor):
        self.pool = pool
        self.pending = {}  # future -> tag
        self.last = time.perf_counter()  # when a job last finished (or the stream started)

    def __len__(self) -> int:
        return len(self.pending)

    def submit(self, fn: Callable, item, tag) -> None:
        self.pending[self.pool.submit(fn, item)] = tag

    def finished(self, cancel=None, watchdog_s: Optional[float] = None,
                 tick: Optional[Callable[[float], None]] = None) -> list:
        """[(tag, result)] of the jobs finished, in the order they finished; waits until
        at least one has (none when none is pending). A set cancel flag cancels what has
        not started and raises Cancelled; no job finishing for ``watchdog_s`` seconds
        raises TimeoutError (a worker that hangs); a job's exception is raised here.
        tick(seconds since a job last finished) every POLL_S while none finishes."""
        while self.pending:
            done, _ = wait(self.pending, timeout=POLL_S, return_when=FIRST_COMPLETED)
            if cancel is not None and cancel.is_set():
                self.cancel()
                raise Cancelled("cancelled by the user")
            if done:
                self.last = time.perf_counter()
                return [(self.pending.pop(f), f.result()) for f in done]
            idle = time.perf_counter() - self.last
            if watchdog_s is not None and idle > watchdog_s:
                raise TimeoutError("the process pool stopped answering")
            if tick is not None:
                tick(idle)
        return []

    def cancel(self) -> None:
        """Cancel the jobs that have not started (the running ones finish in their worker)."""
        for f in self.pending:
            f.cancel()
        self.pending.clear()


def run_jobs(pool: ProcessPoolExecutor, fn: Callable, items: Iterable, on_done: Callable[[int, object], None],
             cancel=None, watchdog_s: Optional[float] = None,
             tick: Optional[Callable[[float], None]] = None) -> None:
    """fn(item) for every item on ``pool``; on_done(index, result) on the calling thread
    as each finishes (in the order they finish). A set cancel flag cancels what has not
    started and raises Cancelled; no job finishing for ``watchdog_s`` seconds raises
    TimeoutError (a worker that hangs). A job's exception is raised here. tick(seconds
    since a job last finished, or since the start) is called on the calling thread every
    POLL_S while no job finishes, so a caller can say the work goes on."""
    jobs = JobStream(pool)
    for i, item in enumerate(items):
        jobs.submit(fn, item, i)
    try:
        while jobs:
            for i, result in jobs.finished(cancel, watchdog_s, tick):
                on_done(i, result)
    finally:
        jobs.cancel()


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


class Child:
    """fn(*args) started now in a child process of its own, its answer taken later by
    :meth:`wait`, so the caller can work meanwhile (the second garment's layout beside the
    first). fn must be a module-level function (a forkserver or spawn child imports it by
    name); args and the result travel pickled, so arrays come back bit for bit. preload:
    modules a fork server imports before it forks (fn's module, heavy libraries it uses).
    :meth:`close` kills a child still running; use it as a context manager so that no
    child outlives its caller."""

    def __init__(self, fn: Callable, args: tuple = (), preload: Sequence[str] = ()):
        ctx = multiprocessing.get_context(start_method())
        if ctx.get_start_method() == "forkserver":
            # This module too: the child runs _answer from it, and importing it (numba) costs
            # each child half a second when the server has not.
            ctx.set_forkserver_preload([__name__, *preload])
        self.conn, theirs = ctx.Pipe(duplex=False)
        self.process = ctx.Process(target=_answer, args=(theirs, fn, args), daemon=True, name="engine-child")
        self.t0 = time.perf_counter()
        self.process.start()
        theirs.close()  # else a dead child's end stays open here and recv never sees EOF

    def wait(self, tick: Optional[Callable[[float], None]] = None, cancel=None, timeout_s: Optional[float] = None):
        """The child's result (fn's exception is raised here). tick(seconds since the start)
        every POLL_S while the child works. A set cancel flag kills the child and raises
        Cancelled; running past timeout_s (from the start) kills it and raises
        ChildTimedOut; a child that dies without answering raises ChildDied."""
        mine, child = self.conn, self.process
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
                elapsed = time.perf_counter() - self.t0
                if timeout_s is not None and elapsed > timeout_s:
                    raise ChildTimedOut(f"the child process ran for more than {timeout_s:.0f} s")
                if tick is not None:
                    tick(elapsed)
        finally:
            self.close()

    def close(self) -> None:
        self.conn.close()
        if self.process.is_alive():
            self.process.kill()  # SIGKILL: a C call in progress never looks at signals it could catch
        self.process.join()

    def __enter__(self) -> "Child":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_in_process(fn: Callable, args: tuple = (), tick: Optional[Callable[[float], None]] = None, cancel=None,
                   timeout_s: Optional[float] = None, preload: Sequence[str] = ()):
    """fn(*args) in a child process of its own (:class:`Child`); returns its result.
    tick(elapsed_s) is called on this thread every POLL_S while the child works. A set
    cancel flag kills the child and raises Cancelled; running past timeout_s kills it and
    raises ChildTimedOut; a child that dies without answering raises ChildDied; fn's own
    exception is raised here. No child outlives the call."""
    return Child(fn, args, preload).wait(tick, cancel, timeout_s)

"""engine.kernels.jit's kernel thread pool and forking: the pool is stopped before a fork only
when nothing else could be using it, and comes back for the next parallel call."""

import threading

import numpy as np

from engine.kernels import jit


def _fill(out):
    def run(lo, hi):
        out[lo:hi] = np.arange(lo, hi)
    return run


def test_sole_thread_stops_the_idle_pool_and_in_parallel_starts_it_again():
    out = np.zeros(1000)
    jit.in_parallel(len(out), _fill(out), min_part=10)  # starts the pool (2+ threads)
    assert np.array_equal(out, np.arange(1000))
    if jit.THREADS > 1:
        assert any(t.name.startswith("engine-kernel") for t in threading.enumerate())
    assert jit.sole_thread()
    assert threading.active_count() == 1
    again = np.zeros(1000)
    jit.in_parallel(len(again), _fill(again), min_part=10)
    assert np.array_equal(again, np.arange(1000))


def test_sole_thread_is_false_while_another_thread_runs_and_keeps_the_pool():
    out = np.zeros(1000)
    jit.in_parallel(len(out), _fill(out), min_part=10)
    release, seen = threading.Event(), {}
    t = threading.Thread(target=release.wait)
    t.start()
    try:
        seen["main"] = jit.sole_thread()
        kernels = [x for x in threading.enumerate() if x.name.startswith("engine-kernel")]
    finally:
        release.set()
        t.join()
    assert seen["main"] is False
    assert jit.THREADS == 1 or kernels  # the pool was left running
    checker = threading.Thread(target=lambda: seen.setdefault("worker", jit.sole_thread()))
    checker.start()
    checker.join()
    assert seen["worker"] is False  # the main thread is another thread

"""engine/parallel.py: the start method by caller, and run_jobs' results, errors and cancel."""

import math
import threading
import time

import pytest

from engine.errors import Cancelled
from engine.parallel import process_pool, run_jobs, start_method


def test_a_lone_main_thread_forks_and_a_worker_thread_never_does():
    assert start_method() == "fork"
    seen = {}
    t = threading.Thread(target=lambda: seen.setdefault("worker", start_method()))
    t.start()
    t.join()
    assert seen["worker"] in ("forkserver", "spawn")


def test_run_jobs_hands_every_result_back_and_raises_a_jobs_error():
    pool = process_pool(2)
    try:
        got = {}
        run_jobs(pool, math.sqrt, [4.0, 9.0, 16.0], lambda i, r: got.__setitem__(i, r))
        assert got == {0: 2.0, 1: 3.0, 2: 4.0}
        with pytest.raises(ValueError):
            run_jobs(pool, math.sqrt, [1.0, -1.0], lambda i, r: None)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def test_a_set_cancel_flag_stops_the_wait_at_once():
    pool = process_pool(1)
    flag = threading.Event()
    flag.set()
    t0 = time.perf_counter()
    try:
        with pytest.raises(Cancelled):
            run_jobs(pool, time.sleep, [0.5] * 20, lambda i, r: None, cancel=flag)
        assert time.perf_counter() - t0 < 5.0  # 20 jobs of 0.5 s were not all waited for
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def test_run_jobs_ticks_while_no_job_finishes():
    pool = process_pool(1)
    ticks = []
    try:
        run_jobs(pool, time.sleep, [1.0], lambda i, r: None, tick=ticks.append)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    assert len(ticks) >= 3  # every POLL_S (0.2 s) of the one-second job
    assert ticks == sorted(ticks) and ticks[-1] < 5.0

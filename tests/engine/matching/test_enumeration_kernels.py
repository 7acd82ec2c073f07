"""The compiled searches of the partition enumeration (engine/matching/enumeration_kernels.py)
against their Python reference in python_search.py: the same partitions with the same sums,
the same cheapest partners and bounds, the same search() results and node counts, the
same anytime results out of nodes, and prompt stops on cancel or past the deadline."""

import dataclasses
import threading
import time

import numpy as np
import pytest

from engine.matching import budget, compiled, reduced
from engine.matching import enumeration as en
from engine.matching import python_search as py
from engine.matching import enumeration_kernels as kernels
from engine.matching.program import build_program, relax
from engine.matching.synthetic import synthetic_instance


def _reduced(n, seed, random_rc=False, segments=5):
    sa, sb, D = synthetic_instance(n, segments * n, 4, seed=seed)
    prog = build_program(sa, sb, n, n, D)
    red = reduced.reduced_program(prog, relax(prog))
    if random_rc:  # random reduced costs on the same pairs (some exact zeros and ties)
        rng = np.random.default_rng(seed)
        rc = np.round(rng.exponential(0.05, red.rc.shape), 3)
        red = dataclasses.replace(red, rc=np.where(np.isfinite(red.rc), rc, np.inf))
    return prog, red


def _budget(limit=10 ** 8, seconds=60.0, cancel=None):
    return budget.Budget(limit, time.perf_counter() + seconds, cancel)


CASES = [(n, seed, rnd) for n, seed in ((8, 0), (10, 1), (11, 3), (12, 2)) for rnd in (False, True)]


@pytest.mark.parametrize("n,seed,random_rc", CASES)
def test_partitions_are_the_python_ones_at_every_level_with_the_same_memo(n, seed, random_rc):
    _, red = _reduced(n, seed, random_rc)
    scale = max(abs(red.S), 1.0) if not random_rc else 1.0
    for side in "AB":
        fast, ref = reduced.orient(red, side), reduced.orient(red, side)
        for gap in (0.02 * scale, 0.05 * scale, 0.1 * scale, 0.2 * scale):  # the memo persists across levels
            b1, b2 = _budget(), _budget()
            got = compiled.partitions(fast, gap, red.tol, b1)
            want = py.partitions_py(ref, gap, red.tol, b2)
            assert got == want  # the same sums, segments and order
            assert b1.used == b2.used
        keys, values = kernels.memo_to_arrays(fast.memo)
        assert dict(zip(keys.tolist(), values.tolist())) == ref.memo


@pytest.mark.parametrize("n,seed,random_rc", CASES)
def test_cheapest_partner_is_the_python_one(n, seed, random_rc):
    _, red = _reduced(n, seed, random_rc)
    scale = max(abs(red.S), 1.0) if not random_rc else 1.0
    o = reduced.orient(red, "A")
    parts = sorted(py.partitions_py(reduced.orient(red, "A"), 0.15 * scale, red.tol, _budget()))[:40]
    assert parts
    for limit in (0.05 * scale, 0.15 * scale) + ((np.inf,) if n <= 10 else ()):
        for base, part in parts:
            b1, b2 = _budget(), _budget()
            got = compiled.cheapest_partner(o, part, base, limit, red.tol, b1)
            want = py.cheapest_partner_py(o, part, base, limit, red.tol, b2)
            assert got == want  # bit for bit: cost, pairs in the order chosen, bound
            assert b1.used == b2.used


def test_pair_lists_are_pairs_of_for_every_segment():
    _, red = _reduced(12, 5)
    for side in "AB":
        o = reduced.orient(red, side)
        lists = compiled._pair_lists(o)
        for a in range(o.rc.shape[0]):
            ref = py.pairs_of(o, a)
            cheap = list(zip(lists.ch_e[lists.ch_off[a]:lists.ch_off[a + 1]].tolist(),
                             lists.ch_mask[lists.ch_off[a]:lists.ch_off[a + 1]].tolist()))
            assert cheap == ref.cheapest
            for p in range(o.n_o):
                lo, hi = lists.off[a * o.n_o + p], lists.off[a * o.n_o + p + 1]
                got = list(zip(lists.e[lo:hi].tolist(), lists.mask[lo:hi].tolist(), lists.b[lo:hi].tolist()))
                assert got == ref.by_patch[p]
            assert np.array_equal(lists.share[a], ref.share)


def test_root_bound_sums_as_numpy_bit_for_bit():
    rng = np.random.default_rng(0)
    for _ in range(300):
        n_o, k = int(rng.integers(1, 63)), int(rng.integers(1, 12))
        share = rng.exponential(1.0, (20, n_o)) * 10.0 ** rng.integers(-6, 3, (20, n_o))
        share[rng.random(share.shape) < 0.05] = np.inf
        part = rng.choice(20, k, replace=False).astype(np.int64)
        want = float(np.min([share[a] for a in part], axis=0).sum())
        assert kernels.root_bound(share, part, n_o, np.empty(n_o)) == want


KERNEL_PATCHES = compiled.MAX_COMPILED_PATCHES


def _use_kernels(monkeypatch, on):
    """Off: every garment is past the compiled searches' limit, so the Python ones run."""
    monkeypatch.setattr(compiled, "MAX_COMPILED_PATCHES", KERNEL_PATCHES if on else -1)


def _search(prog, use_kernels, monkeypatch, **kw):
    _use_kernels(monkeypatch, use_kernels)
    return en.search(prog, relax(prog), None, time.perf_counter() + 60, **kw)


@pytest.mark.parametrize("seed", range(6))
def test_search_is_the_python_one(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(6, 13))
    sa, sb, D = synthetic_instance(n, 4 * n, 4, seed=seed)
    prog = build_program(sa, sb, n, n, D)
    for limit in (3_000, en.NODE_LIMIT):
        got = _search(prog, True, monkeypatch, node_limit=limit)
        want = _search(prog, False, monkeypatch, node_limit=limit)
        assert (got.status, got.levels, got.nodes) == (want.status, want.levels, want.nodes)
        assert got.bound == want.bound
        assert (got.chosen is None) == (want.chosen is None)
        if got.chosen is not None:
            assert np.array_equal(got.chosen, want.chosen)


def test_out_of_nodes_partitions_anytime_returns_the_python_ones():
    _, red = _reduced(30, 0, segments=10)  # far too many partitions for the budget
    for limit in (1, 1500, 5000):
        b1, b2 = _budget(limit), _budget(limit)
        got = compiled.partitions(reduced.orient(red, "A"), 0.2 * abs(red.S), red.tol, b1, anytime=True)
        want = py.partitions_py(reduced.orient(red, "A"), 0.2 * abs(red.S), red.tol, b2, anytime=True)
        assert got == want and b1.used == b2.used
        # the node limit binds where Python's does: the first multiple of CHECK_EVERY past it
        assert b1.used == (limit // budget.CHECK_EVERY + 1) * budget.CHECK_EVERY
        with pytest.raises(budget.OutOfBudget):
            compiled.partitions(reduced.orient(red, "A"), 0.2 * abs(red.S), red.tol, _budget(limit))


def test_out_of_nodes_cheapest_partner_anytime_returns_the_python_best():
    _, red = _reduced(30, 1, segments=10)
    o = reduced.orient(red, "A")
    parts = sorted(compiled.partitions(reduced.orient(red, "A"), 0.3 * abs(red.S), red.tol, _budget(50_000),
                                       anytime=True))
    assert parts
    checked = 0
    for base, part in parts[-40:]:
        for limit in (1500, 4000):
            b1, b2 = _budget(limit), _budget(limit)
            got = compiled.cheapest_partner(o, part, base, np.inf, red.tol, b1, anytime=True)
            want = py.cheapest_partner_py(o, part, base, np.inf, red.tol, b2, anytime=True)
            assert got == want and b1.used == b2.used
            checked += b1.used > limit
    assert checked  # some searches did run out


def test_a_set_cancel_flag_stops_the_kernels_within_a_chunk():
    _, red = _reduced(30, 2, segments=10)
    cancel = threading.Event()
    cancel.set()
    b = _budget(cancel=cancel)
    with pytest.raises(budget.OutOfBudget):
        compiled.partitions(reduced.orient(red, "A"), 0.5 * abs(red.S), red.tol, b)
    assert b.used == compiled.CHUNK_NODES  # the first look at the flag
    b = _budget(seconds=-1.0)  # past the deadline
    got = compiled.partitions(reduced.orient(red, "B"), 0.5 * abs(red.S), red.tol, b, anytime=True)
    # the node counts are the outcome (no wall-clock bound on a shared CPU): each stop came
    # at the first look, one chunk in
    assert b.used == compiled.CHUNK_NODES and isinstance(got, list)


def test_cancel_during_search_returns_cancelled_promptly():
    sa, sb, D = synthetic_instance(30, 300, seed=1)
    prog = build_program(sa, sb, 30, 30, D)
    lp = relax(prog)
    en.search(prog, lp, None, time.perf_counter() + 0.01)  # compiled and cached before timing
    cancel = threading.Event()
    threading.Timer(0.3, cancel.set).start()
    limit = 60.0
    t0 = time.perf_counter()
    res = en.search(prog, lp, None, time.perf_counter() + limit, cancel)
    took = time.perf_counter() - t0
    assert res.status == "cancelled"  # stopped by the flag, not finished nor out of time
    assert took < 0.3 + 0.05 * limit, took  # promptly: a small share of the limit it ignored


def test_garments_past_the_int64_masks_fall_back_to_python(monkeypatch):
    _, red = _reduced(8, 0)
    o = reduced.orient(red, "A")
    assert compiled.Partners.fits(o, 5)
    assert not compiled.Partners.fits(dataclasses.replace(o, n_o=63), 1)  # more than 62 patches
    assert not compiled.Partners.fits(dataclasses.replace(o, n_o=40), 24)  # memo key of 64 bits
    calls = []
    monkeypatch.setattr(py, "partitions_py", lambda *a, **k: calls.append("p") or [])
    monkeypatch.setattr(py, "cheapest_partner_py", lambda *a, **k: calls.append("c") or (None, 0.0))
    compiled.partitions(dataclasses.replace(o, n=63), 1.0, red.tol, _budget())
    compiled.cheapest_partner(dataclasses.replace(o, n_o=40), tuple(range(24)), 0.0, 1.0, red.tol, _budget())
    assert calls == ["p", "c"]


@pytest.mark.parametrize("seed", range(3))
def test_many_pauses_and_full_buffers_change_nothing(seed, monkeypatch):
    # a pause every CHECK_EVERY nodes and a 3-partition output buffer: resumed all the time
    monkeypatch.setattr(compiled, "CHUNK_NODES", budget.CHECK_EVERY)
    monkeypatch.setattr(compiled, "OUT_ROWS", 3)
    sa, sb, D = synthetic_instance(12, 60, 4, seed=seed)
    prog = build_program(sa, sb, 12, 12, D)
    got = _search(prog, True, monkeypatch)
    want = _search(prog, False, monkeypatch)
    assert (got.status, got.levels, got.nodes, got.bound) == (want.status, want.levels, want.nodes, want.bound)
    assert want.nodes > 4 * budget.CHECK_EVERY  # several pauses
    assert np.array_equal(got.chosen, want.chosen)
    _, red = _reduced(12, seed)
    b1, b2 = _budget(), _budget()
    gap = 0.1 * abs(red.S)
    assert compiled.partitions(reduced.orient(red, "A"), gap, red.tol, b1) == py.partitions_py(
        reduced.orient(red, "A"), gap, red.tol, b2)
    assert b1.used == b2.used


def test_the_memo_carries_over_between_the_compiled_and_python_searches(monkeypatch):
    _, red = _reduced(12, 4)
    o, ref = reduced.orient(red, "B"), reduced.orient(red, "B")
    gaps = [0.03 * abs(red.S), 0.06 * abs(red.S), 0.12 * abs(red.S)]
    for step, gap in enumerate(gaps):  # compiled, Python, compiled again on the same memo
        _use_kernels(monkeypatch, step != 1)
        b1, b2 = _budget(), _budget()
        assert compiled.partitions(o, gap, red.tol, b1) == py.partitions_py(ref, gap, red.tol, b2)
        assert b1.used == b2.used

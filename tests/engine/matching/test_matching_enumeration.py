"""The exact partition enumeration (engine/matching/enumeration.py): against brute force
and HiGHS, infeasibility, bounds when out of budget, the completion heuristic, cancel."""

import threading
import time

import numpy as np
import pytest

from engine.matching import solve_matching
from engine.matching import enumeration
from engine.matching.incumbent import greedy_incumbent
from engine.matching.mip import solve_mip
from engine.matching.program import build_program, relax
from engine.matching.synthetic import synthetic_instance
from engine.model import ACCEPTED, REJECTED
from engine.progress import CancelToken

from matching_oracles import solve_paper_formulation
from test_matching_program import GROUPS_A, GROUPS_B, brute_force, covered_once, segs


def is_cover(prog, chosen):
    return np.all(np.asarray(prog.rows[:, chosen].sum(axis=1)).ravel() == 1)


def run(prog, incumbent=None, limit_s=30.0, **kw):
    return enumeration.search(prog, relax(prog), incumbent, time.perf_counter() + limit_s, **kw)


@pytest.mark.parametrize("seed", range(4))
def test_finds_the_brute_force_optimum_with_and_without_decisions(seed):
    rng = np.random.default_rng(seed)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    D = rng.uniform(0.1, 1.0, (len(sa), len(sb)))
    for dec in ({}, {(0, 0): REJECTED, (5, 5): REJECTED}, {(9, 10): ACCEPTED}):
        prog = build_program(sa, sb, 5, 5, D, dec)
        res = run(prog)
        assert res.status == "optimal" and is_cover(prog, res.chosen)
        cost = float(prog.cost[res.chosen].sum())
        assert np.isclose(res.bound, cost)
        assert np.isclose(cost, solve_mip(prog.cost, prog.rows, 10.0).objective, atol=1e-6)
        if ACCEPTED not in dec.values():  # brute force knows rejections, not fixed pairs
            best, _ = brute_force(GROUPS_A, GROUPS_B, 5, D, allowed=lambda a, b: dec.get((a, b)) != REJECTED)
            assert np.isclose(cost, best, atol=1e-6)


@pytest.mark.parametrize("seed", range(8))
def test_agrees_with_highs_on_random_instances_with_forbidden_pairs(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(6, 12))
    sa, sb, D = synthetic_instance(n, 4 * n, 4, seed=seed)
    D = np.where(rng.random(D.shape) < 0.3, np.inf, D)  # pairs that may never be chosen
    prog = build_program(sa, sb, n, n, D)
    # every seed here leaves each patch a pair and has a cover (infeasible programs are
    # the tests below): no seed may quietly skip or take another path
    assert not (prog.uncovered_a or prog.uncovered_b)
    ref = solve_mip(prog.cost, prog.rows, 30.0)
    res = run(prog)
    assert ref.status == "optimal" and res.status == "optimal"
    assert is_cover(prog, res.chosen)
    assert np.isclose(prog.cost[res.chosen].sum(), ref.objective, atol=1e-6)
    # started from the optimum it proves it; from a poor cover it still finds it
    again = run(prog, incumbent=ref.chosen)
    assert again.status == "optimal" and np.isclose(prog.cost[again.chosen].sum(), ref.objective, atol=1e-6)


def test_proves_infeasible_where_only_the_lp_is_feasible():
    # A splits only into 2 segments; B into 1 or 3: no cover pairs them, yet the LP mixes
    # B's two splits half and half (2 segments on average).
    sa = segs([(0, 2), (1, 3)], "A")
    sb = segs([(0,), (0, 1, 2, 3), (1,), (2, 3)], "B")
    D = np.full((2, 4), 0.5)
    prog = build_program(sa, sb, 4, 4, D)
    assert relax(prog).status == "optimal"
    assert run(prog).status == "infeasible"
    res = solve_matching(sa, sb, 4, 4, D, time_limit=10, on_infeasible="return")
    assert res.ip.status == "infeasible" and res.message


def test_a_cover_is_found_and_proven_where_the_greedy_fails():
    sa, sb, D = synthetic_instance(8, 30, 4, seed=163)
    prog = build_program(sa, sb, 8, 8, D)
    assert greedy_incumbent(prog, relax(prog)) is None  # the LP greedy cannot complete a cover here
    res = solve_matching(sa, sb, 8, 8, D, time_limit=30)
    status, obj, _ = solve_paper_formulation(sa, sb, 8, 8, D, time_limit=30)
    assert res.ip.status == status == "optimal"
    assert np.isclose(res.ip.objective, obj, atol=1e-5)
    assert covered_once(res.matches, sa, sb, 8)
    assert res.stats["enumeration"]["status"] == "optimal"


def test_out_of_nodes_the_bound_holds_and_the_completion_heuristic_gives_a_cover():
    sa, sb, D = synthetic_instance(30, 300, seed=0)  # far too wide a gap to enumerate
    prog = build_program(sa, sb, 30, 30, D)
    lp = relax(prog)
    res = enumeration.search(prog, lp, None, time.perf_counter() + 30, node_limit=150_000)
    assert res.status == "bounded" and res.levels >= 1
    assert res.bound > lp.bound  # each completed level raises it
    assert res.chosen is not None and is_cover(prog, res.chosen)  # from complete(), a heuristic
    assert prog.cost[res.chosen].sum() >= res.bound


def test_bound_is_below_the_optimum_when_out_of_nodes():
    sa, sb, D = synthetic_instance(12, 60, 4, seed=2)
    prog = build_program(sa, sb, 12, 12, D)
    # the reference proof: ~3 s alone, 25-35 s on a loaded 2-core machine (HiGHS 1.12 as
    # scipy's: 4.3-5.1 CPU s), so a cap, not a budget
    ref = solve_mip(prog.cost, prog.rows, 120.0)
    assert ref.status == "optimal"
    for limit in (2_000, 20_000):
        res = enumeration.search(prog, relax(prog), None, time.perf_counter() + 30, node_limit=limit)
        assert res.bound <= ref.objective + 1e-6
        if res.status == "optimal":
            assert np.isclose(prog.cost[res.chosen].sum(), ref.objective, atol=1e-6)


def test_cancel_stops_the_enumeration_at_once(monkeypatch):
    # nodes enough that the enumeration is still running at the cancel, however fast the machine
    monkeypatch.setattr(enumeration, "NODE_LIMIT", 50_000_000)
    sa, sb, D = synthetic_instance(30, 300, seed=1)
    token = CancelToken()
    threading.Timer(0.8, token.set).start()  # after the LP, inside the enumeration
    limit = 60.0
    t0 = time.perf_counter()
    res = solve_matching(sa, sb, 30, 30, D, time_limit=limit, cancel=token)
    took = time.perf_counter() - t0
    assert res.ip.status == "cancelled"
    assert res.stats["enumeration"]["status"] == "cancelled"  # inside the enumeration, as meant
    assert took < 0.8 + 0.05 * limit, took  # at once: a small share of the limit it ignored

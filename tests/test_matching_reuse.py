"""The enumeration's level growth, its root share bound and its reuse of a previous
search on a re-solve after a rejection (engine/matching/enumeration.py): against HiGHS."""

import time

import numpy as np
import pytest

from engine.matching import enumeration, solve_matching
from engine.matching.mip import solve_mip
from engine.matching.program import build_program, relax
from engine.matching.synthetic import synthetic_instance
from engine.model import ACCEPTED, REJECTED


def is_cover(prog, chosen):
    return np.all(np.asarray(prog.rows[:, chosen].sum(axis=1)).ravel() == 1)


def _instance(seed, n=10):
    sa, sb, D = synthetic_instance(n, 4 * n, 4, seed=seed)
    return sa, sb, D, n


def test_growth_extrapolates_the_partition_count_within_its_limits():
    g = enumeration._growth
    assert g([]) == enumeration.GROWTH
    assert g([("A", 0.1, 100)]) == enumeration.GROWTH
    assert g([("A", 0.1, 100), ("B", 0.2, 300)]) == enumeration.GROWTH  # other garment: no fit
    # count ~ gap^4: a factor 3 in count is 3^(1/4) in gap
    got = g([("A", 0.1, 100), ("A", 0.2, 1600)])
    assert np.isclose(got, 3.0 ** 0.25)
    assert g([("A", 0.1, 100), ("A", 0.11, 10 ** 6)]) == enumeration.MIN_GROWTH  # steep: the floor
    assert g([("A", 0.1, 100), ("A", 0.2, 101)]) == enumeration.GROWTH  # flat: the ceiling


@pytest.mark.parametrize("seed", range(6))
def test_root_share_bound_never_exceeds_the_partitions_cheapest_cover(seed):
    sa, sb, D, n = _instance(seed)
    prog = build_program(sa, sb, n, n, D)
    red = enumeration.reduced_program(prog, relax(prog))
    o = enumeration._orient(red, "A")
    budget = enumeration._Budget(10 ** 7, time.perf_counter() + 60)
    parts = enumeration.partitions(o, np.inf, red.tol, budget)[:60]
    for base, part in parts:
        found, low = enumeration.cheapest_partner(o, part, base, np.inf, red.tol, budget)
        root = float(np.min([enumeration._pairs_of(o, a).share for a in part], axis=0).sum())
        if found is not None:
            assert base + root <= found[0] + 1e-9
            assert low <= found[0] + 1e-9


@pytest.mark.parametrize("seed", range(6))
def test_reuse_after_a_rejection_agrees_with_highs(seed):
    sa, sb, D, n = _instance(seed)
    prog = build_program(sa, sb, n, n, D)
    enumeration._learned = None
    first = enumeration.search(prog, relax(prog), None, time.perf_counter() + 30, reuse=True)
    if first.status != "optimal":
        pytest.skip("no cover")
    assert enumeration._learned is not None
    # reject the dearest chosen pair, as the designer would
    k = int(first.chosen[np.argmax(prog.cost[first.chosen])])
    dec = {(int(prog.pair_a[k]), int(prog.pair_b[k])): REJECTED}
    prog2 = build_program(sa, sb, n, n, D, dec)
    lp2 = relax(prog2)
    red2 = enumeration.reduced_program(prog2, lp2)
    assert enumeration._reusable(red2, lp2) is not None or lp2.dual - enumeration._learned.red.S > 0
    ref = solve_mip(prog2.cost, prog2.rows, 30.0)
    again = enumeration.search(prog2, lp2, None, time.perf_counter() + 30, reuse=True)
    if ref.status == "infeasible":
        assert again.status == "infeasible"
        return
    assert ref.status == "optimal" and again.status == "optimal" and is_cover(prog2, again.chosen)
    assert np.isclose(prog2.cost[again.chosen].sum(), ref.objective, atol=1e-6)
    assert again.bound <= ref.objective + 1e-6
    # and a second rejection on top, reusing the re-solve's learning
    k2 = int(again.chosen[np.argmax(prog2.cost[again.chosen])])
    dec[(int(prog2.pair_a[k2]), int(prog2.pair_b[k2]))] = REJECTED
    prog3 = build_program(sa, sb, n, n, D, dec)
    ref3 = solve_mip(prog3.cost, prog3.rows, 30.0)
    third = enumeration.search(prog3, relax(prog3), None, time.perf_counter() + 30, reuse=True)
    if ref3.status == "optimal":
        assert third.status == "optimal"
        assert np.isclose(prog3.cost[third.chosen].sum(), ref3.objective, atol=1e-6)


@pytest.mark.parametrize("seed", range(4))
def test_reuse_from_a_search_out_of_nodes_keeps_the_proof_exact(seed):
    sa, sb, D = synthetic_instance(12, 60, 4, seed=seed)
    prog = build_program(sa, sb, 12, 12, D)
    enumeration._learned = None
    enumeration.search(prog, relax(prog), None, time.perf_counter() + 30, node_limit=3_000, reuse=True)
    ref = solve_mip(prog.cost, prog.rows, 30.0)
    res = enumeration.search(prog, relax(prog), None, time.perf_counter() + 30, reuse=True)  # same program
    assert res.status == "optimal" and np.isclose(prog.cost[res.chosen].sum(), ref.objective, atol=1e-6)


def test_no_reuse_when_costs_or_free_patches_change():
    sa, sb, D, n = _instance(3)
    prog = build_program(sa, sb, n, n, D)
    enumeration._learned = None
    first = enumeration.search(prog, relax(prog), None, time.perf_counter() + 30, reuse=True)
    assert first.status == "optimal"
    # other costs: the previous reduced costs are wrong for them
    prog_d = build_program(sa, sb, n, n, D * 1.5)
    lp_d = relax(prog_d)
    assert enumeration._reusable(enumeration.reduced_program(prog_d, lp_d), lp_d) is None
    # an accepted pair: other cover rows
    k = int(first.chosen[0])
    prog_a = build_program(sa, sb, n, n, D, {(int(prog.pair_a[k]), int(prog.pair_b[k])): ACCEPTED})
    if prog_a.rows.shape[0]:
        lp_a = relax(prog_a)
        assert enumeration._reusable(enumeration.reduced_program(prog_a, lp_a), lp_a) is None
    # the same program: reusable, and the answer is the same
    lp = relax(prog)
    assert enumeration._reusable(enumeration.reduced_program(prog, lp), lp) is not None


def test_solve_matching_re_solve_after_rejection_is_optimal():
    sa, sb, D, n = _instance(5, 12)
    res = solve_matching(sa, sb, n, n, D, time_limit=30)
    assert res.ip.status == "optimal"
    m = max(res.matches, key=lambda m: m.distance)
    dec = {(m.a, m.b): REJECTED}
    again = solve_matching(sa, sb, n, n, D, decisions=dec, hint=res.matches, time_limit=30)
    fresh_prog = build_program(sa, sb, n, n, D, dec)
    ref = solve_mip(fresh_prog.cost, fresh_prog.rows, 30.0)
    assert again.ip.status == "optimal" and np.isclose(again.ip.objective, ref.objective + fresh_prog.fixed_cost,
                                                       atol=1e-5)
    assert all((x.a, x.b) != (m.a, m.b) for x in again.matches)

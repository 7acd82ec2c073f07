"""The HiGHS path of the matching program (mip.py): restricted MIPs, the proof, cancel;
cross-checked against CP-SAT and the paper's formulation."""

import threading
import time

import numpy as np
import pytest

from engine.matching import solve_matching
from engine.matching.mip import prove, solve_mip
from engine.matching.program import build_program, relax
from engine.matching.segment_form import segment_form
from engine.matching.synthetic import synthetic_instance
from engine.model import REJECTED
from engine.progress import CancelToken

from matching_oracles import solve_paper_formulation
from test_matching_program import GROUPS_A, GROUPS_B, covered_once, segs


@pytest.mark.parametrize("seed", range(3))
def test_solve_matching_agrees_with_the_paper_formulation(seed):
    sa, sb, D = synthetic_instance(10, 40, 4, seed=seed)
    res_h = solve_matching(sa, sb, 10, 10, D, time_limit=30)
    status, obj, _ = solve_paper_formulation(sa, sb, 10, 10, D, time_limit=30)
    assert res_h.ip.status == status == "optimal"
    assert np.isclose(res_h.ip.objective, obj, atol=1e-5)
    assert covered_once(res_h.matches, sa, sb, 10)
    assert res_h.ip.gap == 0.0


def test_solve_mip_with_pair_count():
    rng = np.random.default_rng(0)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    D = rng.uniform(0.1, 1.0, (len(sa), len(sb)))
    prog = build_program(sa, sb, 5, 5, D)
    for k in (2, 3, 5):
        res = solve_mip(prog.cost, prog.rows, 10.0, count=k)
        assert res.status == "optimal" and len(res.chosen) == k
        cover = np.asarray(prog.rows[:, res.chosen].sum(axis=1)).ravel()
        assert np.all(cover == 1)
    assert solve_mip(prog.cost, prog.rows, 10.0, count=6).status == "infeasible"


def test_resolve_after_rejection_is_optimal_and_avoids_the_pair():
    sa, sb, D = synthetic_instance(10, 40, 4, seed=5)
    first = solve_matching(sa, sb, 10, 10, D, time_limit=120)
    bad = (first.matches[0].a, first.matches[0].b)
    res = solve_matching(sa, sb, 10, 10, D, decisions={bad: REJECTED}, hint=first.matches, time_limit=120)
    ref = solve_matching(sa, sb, 10, 10, D, decisions={bad: REJECTED}, time_limit=120)  # from scratch
    assert res.ip.status == ref.ip.status == "optimal"
    assert np.isclose(res.ip.objective, ref.ip.objective, atol=1e-5)
    assert res.ip.objective >= first.ip.objective - 1e-9
    assert bad not in {(m.a, m.b) for m in res.matches}


def _hard_program():
    """A program HiGHS needs far more than 10 s to prove in the segment formulation (40 + 40
    patches, 150 random candidates each: 22,500 columns; not proven in 40 s, where 30 + 30
    with 100 candidates was proven in 5.6 s), and the greedy's cover of it."""
    from engine.matching.incumbent import greedy_incumbent

    sa, sb, D = synthetic_instance(40, 150, seed=3)
    prog = build_program(sa, sb, 40, 40, D)
    return prog, greedy_incumbent(prog, relax(prog))


def test_solve_mip_cancel_returns_at_once_and_highs_stops():
    prog, _ = _hard_program()
    token = CancelToken()
    limit = 60.0
    threading.Timer(3.0, token.set).start()
    t0 = time.perf_counter()
    res = solve_mip(prog.cost, prog.rows, limit, cancel=token,  # the segment formulation, as solve.py
                    form=segment_form(prog.pair_a, prog.pair_b, len(prog.free_a)))
    took = time.perf_counter() - t0
    assert res.status == "cancelled"  # stopped by the cancel, not solved nor timed out
    assert took < 3.0 + 2.0, took  # within 2 s of the cancel
    # HiGHS itself stops at its next interrupt check (its thread ends), not at its time limit
    deadline = time.perf_counter() + 15.0
    while any(t.name == "highs" for t in threading.enumerate()) and time.perf_counter() < deadline:
        time.sleep(0.1)
    assert not any(t.name == "highs" for t in threading.enumerate())


@pytest.mark.parametrize("threads", [1, 2])  # one HiGHS call, or two halves at once (prove_halves)
def test_a_long_proof_reports_progress_every_two_seconds_and_cancels(threads):
    prog, best = _hard_program()
    token = CancelToken()
    heard = []
    t0 = time.perf_counter()
    threading.Timer(7.0, token.set).start()
    # the production path: the segment formulation (solve.py)
    form = segment_form(prog.pair_a, prog.pair_b, len(prog.free_a))
    status, chosen, bound = prove(prog.cost, prog.rows, best, t0 + 60.0, lambda c, o: None, lambda b: None,
                                  token, on_progress=lambda obj, b: heard.append((time.perf_counter(), obj, b)),
                                  form=form, threads=threads)
    took = time.perf_counter() - t0
    assert status == "cancelled" and took < 7.0 + 2.0, (status, took)
    times = [t0] + [t for t, _, _ in heard]
    assert times[-1] > t0 + 5.0  # heard from until the cancel
    assert max(np.diff(times)) <= 2.0, np.diff(times)
    # what it says is an incumbent no worse than the start and a bound no better than the cost of it
    assert all(obj <= prog.cost[best].sum() + 1e-9 and b <= obj + 1e-9 for _, obj, b in heard)
    assert prog.cost[chosen].sum() <= prog.cost[best].sum() + 1e-9


def test_time_limit_is_kept_on_a_program_too_hard_to_prove():
    sa, sb, D = synthetic_instance(30, 300, seed=1)

    def timed(limit):
        said = []
        t0 = time.perf_counter()
        res = solve_matching(sa, sb, 30, 30, D, time_limit=limit, progress=lambda f, m: said.append(m))
        return res, time.perf_counter() - t0, said

    # Stopped by the limit, not proved: the outcome says so whatever the machine's speed.
    _, short, _ = timed(1.0)
    res, took, said = timed(4.0)
    assert res.ip.status == "feasible" and res.ip.gap > 0
    assert said[-1].startswith("time limit reached"), said[-1]
    # 3 s more limit costs about 3 s more, not a proof's worth: compared with the 1 s run
    # on this machine (same setup and result costs), with generous slack for a shared CPU
    assert took < short + 2 * 3.0 + 1.0, (short, took)
    assert covered_once(res.matches, sa, sb, 30)
    assert res.ip.bound <= res.ip.objective + 1e-9


def test_singles_incumbent_is_a_cover_even_with_unequal_patch_counts():
    from engine.matching.incumbent import singles_incumbent
    from engine.matching.program import build_program
    from engine.matching.synthetic import synthetic_instance

    seg_a, _, _ = synthetic_instance(n_patches=12, n_segments=60, max_size=3, seed=3)
    _, seg_b, _ = synthetic_instance(n_patches=10, n_segments=50, max_size=3, seed=4)
    D = np.random.default_rng(0).uniform(0.1, 2.0, (len(seg_a), len(seg_b)))
    prog = build_program(seg_a, seg_b, 12, 10, D)
    chosen = singles_incumbent(prog)
    assert chosen is not None
    rows = prog.rows[:, chosen].toarray()
    assert (rows.sum(axis=1) == 1).all()  # every patch of both garments exactly once

"""Designer decisions: accepted, rejected, locked; contradictions; infeasibility; cancel."""

import time

import numpy as np
import pytest

from engine.errors import DecisionError, InfeasibleError
from engine.matching import check_decisions, solve_matching
from engine.matching.synthetic import synthetic_instance
from engine.model import ACCEPTED, LOCKED, PROPOSED, REJECTED, Match
from engine.progress import CancelToken

from test_matching_program import GROUPS_A, GROUPS_B, brute_force, covered_once, segs


def instance(seed=4):
    rng = np.random.default_rng(seed)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    return sa, sb, rng.uniform(0.1, 1.0, (len(sa), len(sb)))


def test_rejected_pair_is_never_chosen_and_resolve_uses_hint():
    sa, sb, D = instance()
    first = solve_matching(sa, sb, 5, 5, D, time_limit=10)
    bad = (first.matches[0].a, first.matches[0].b)
    res = solve_matching(sa, sb, 5, 5, D, decisions={bad: REJECTED}, hint=first.matches, time_limit=10)
    assert bad not in {(m.a, m.b) for m in res.matches}
    best, _ = brute_force(GROUPS_A, GROUPS_B, 5, D, allowed=lambda a, b: (a, b) != bad)
    assert res.ip.status == "optimal" and np.isclose(res.ip.objective, best, atol=1e-5)


@pytest.mark.parametrize("status", [ACCEPTED, LOCKED])
def test_accepted_and_locked_pairs_are_kept(status):
    sa, sb, D = instance()
    pair = (9, 10)  # A (0,1,2) with B (0,1,3): an expensive pair the optimum would not pick
    D[pair] = 5.0
    res = solve_matching(sa, sb, 5, 5, D, decisions={pair: status}, time_limit=10)
    got = {(m.a, m.b): m.status for m in res.matches}
    assert got[pair] == status
    assert covered_once(res.matches, sa, sb, 5)
    # the rest is the best completion: other pairs avoid patches A0-2 and B0,1,3
    best, _ = brute_force(GROUPS_A, GROUPS_B, 5, D,
                          allowed=lambda a, b: (a, b) == pair or (not set(GROUPS_A[a]) & {0, 1, 2}
                                                                  and not set(GROUPS_B[b]) & {0, 1, 3}))
    assert np.isclose(res.ip.objective, best, atol=1e-5)
    assert all(m.status == PROPOSED for m in res.matches if (m.a, m.b) != pair)


def test_contradictions_are_refused_by_name():
    sa, sb, _ = instance()
    with pytest.raises(DecisionError, match=r"\(A5, B0\).*\(A6, B4\).*A1"):
        check_decisions(sa, sb, {(5, 0): ACCEPTED, (6, 4): LOCKED})  # A (0,1) and (1,2) share A1
    with pytest.raises(DecisionError, match=r"B1"):
        check_decisions(sa, sb, {(0, 5): ACCEPTED, (1, 7): ACCEPTED})  # B (0,1) and (1,2) share B1
    with pytest.raises(DecisionError, match=r"both accepted and rejected"):
        check_decisions(sa, sb, [Match(0, 0, 0.0, ACCEPTED), Match(0, 0, 0.0, REJECTED)])
    with pytest.raises(DecisionError, match=r"no candidate"):
        check_decisions(sa, sb, {(99, 0): ACCEPTED})
    check_decisions(sa, sb, {(5, 0): ACCEPTED, (2, 2): LOCKED, (3, 3): REJECTED})  # compatible: no error
    with pytest.raises(DecisionError):
        solve_matching(sa, sb, 5, 5, np.ones((11, 12)), decisions={(5, 0): ACCEPTED, (6, 4): LOCKED})


def test_patch_no_segment_contains_is_named():
    sa = segs([(0,), (1,)], "A")  # patch 2 of A has no candidate
    sb = segs([(0,), (1,), (2,)], "B")
    with pytest.raises(InfeasibleError, match=r"contains patch A2"):
        solve_matching(sa, sb, 3, 3, np.ones((2, 3)))


def test_infeasible_because_of_decisions_is_blamed_on_them():
    sa, sb, D = instance()
    # Accept A (0,1) with B (2,), then reject every pair of the A segments that could
    # cover A2: feasible without decisions, infeasible with them, A2 to blame.
    dec = {(5, 2): ACCEPTED}
    for a in (2, 3, 4, 7, 8, 10):
        for b in range(len(sb)):
            if (a, b) != (5, 2):
                dec[(a, b)] = REJECTED
    res = solve_matching(sa, sb, 5, 5, D, decisions=dec, on_infeasible="return")
    assert res.ip.status == "infeasible" and res.matches == []
    assert "A2" in res.message and "decisions" in res.message
    with pytest.raises(InfeasibleError):
        solve_matching(sa, sb, 5, 5, D, decisions=dec)


def test_count_mismatch_is_explained():
    sa = segs([(0, 1)], "A")  # A can only be one segment
    sb = segs([(0,), (1,)], "B")  # B can only be two
    with pytest.raises(InfeasibleError, match=r"same number") as err:
        solve_matching(sa, sb, 2, 2, np.ones((1, 2)))
    # what to do: A has no finer candidates; B's regions could span both patches
    assert "give garment A candidate segments of fewer patches" in str(err.value)
    assert "let garment B's regions span several patches" in str(err.value)


def test_count_mismatch_asks_for_more_patches_where_each_is_a_segment_already():
    sa = segs([(0,), (1,), (2,)], "A")  # A: three single patches, exactly three segments
    sb = segs([(0,), (1,), (0, 1)], "B")  # B: one or two
    with pytest.raises(InfeasibleError) as err:
        solve_matching(sa, sb, 3, 2, np.ones((3, 3)))
    assert "give garment B at least 3 patches (patches_b)" in str(err.value), str(err.value)


def test_cancel_returns_promptly_with_best_so_far():
    sa, sb, D = synthetic_instance(30, 300, seed=3)
    token = CancelToken()
    first = []

    def progress(fraction, message):  # cancel as soon as a first solution is reported
        if message.startswith("objective") and not first:
            first.append((time.perf_counter(), float(message.split()[1].rstrip(","))))
            token.set()

    limit = 60.0
    res = solve_matching(sa, sb, 30, 30, D, time_limit=limit, cancel=token, progress=progress)
    after = time.perf_counter() - first[0][0]
    assert res.ip.status == "cancelled"
    # promptly: a small share of the limit it would otherwise have used (a shared CPU's
    # timing varies, so no absolute seconds)
    assert after < 0.05 * limit, after
    # with the best so far: a cover at least as good as the solution the cancel followed
    assert res.matches and covered_once(res.matches, sa, sb, 30)
    assert res.ip.objective <= first[0][1] + 1e-4

"""The matching program on small hand-built patch graphs, against brute force."""

import itertools

import numpy as np
import pytest

from engine.matching import solve_matching
from engine.model import PROPOSED, Segment

from matching_oracles import solve_paper_formulation


def segs(groups, garment):
    return [Segment(id=k, garment=garment, patches=tuple(g), flattening=None) for k, g in enumerate(groups)]


# Garment A: a path of 5 patches 0-1-2-3-4; garment B: a 2x3 grid minus one (5 patches).
GROUPS_A = [(0,), (1,), (2,), (3,), (4,), (0, 1), (1, 2), (2, 3), (3, 4), (0, 1, 2), (2, 3, 4)]
GROUPS_B = [(0,), (1,), (2,), (3,), (4,), (0, 1), (0, 3), (1, 2), (1, 4), (3, 4), (0, 1, 3), (1, 2, 4)]


def partitions(groups, n):
    """All exact covers of patches 0..n-1 by the groups, as lists of group indices."""
    out = []

    def rec(free, start, chosen):
        if not free:
            out.append(list(chosen))
            return
        p = min(free)
        for k, g in enumerate(groups):
            if p in g and set(g) <= free:
                rec(free - set(g), 0, chosen + [k])

    rec(set(range(n)), 0, [])
    return out


def brute_force(groups_a, groups_b, n, D, allowed=None):
    best = (np.inf, None)
    for pa in partitions(groups_a, n):
        for pb in partitions(groups_b, n):
            if len(pa) != len(pb):
                continue
            for perm in itertools.permutations(pb):
                pairs = list(zip(pa, perm))
                if allowed is not None and not all(allowed(a, b) for a, b in pairs):
                    continue
                c = sum(D[a, b] for a, b in pairs)
                if c < best[0]:
                    best = (c, sorted(pairs))
    return best


def covered_once(matches, sa, sb, n):
    ca = sorted(p for m in matches for p in sa[m.a].patches)
    cb = sorted(p for m in matches for p in sb[m.b].patches)
    return ca == list(range(n)) and cb == list(range(n))


@pytest.mark.parametrize("seed", range(4))
def test_finds_the_brute_force_optimum(seed):
    rng = np.random.default_rng(seed)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    D = rng.uniform(0.1, 1.0, (len(sa), len(sb)))
    best, _ = brute_force(GROUPS_A, GROUPS_B, 5, D)
    for reduce in (True, False):
        res = solve_matching(sa, sb, 5, 5, D, time_limit=20, reduce=reduce)
        assert res.ip.status == "optimal"
        assert np.isclose(res.ip.objective, best, atol=1e-5)
        assert covered_once(res.matches, sa, sb, 5)
        assert len({m.a for m in res.matches}) == len({m.b for m in res.matches}) == len(res.matches)
        assert all(m.status == PROPOSED for m in res.matches)
    status, obj, _ = solve_paper_formulation(sa, sb, 5, 5, D, time_limit=20)
    assert status == "optimal" and np.isclose(obj, best, atol=1e-5)


def test_history_reports_improving_solutions_and_bound():
    rng = np.random.default_rng(9)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    D = rng.uniform(0.1, 1.0, (len(sa), len(sb)))
    messages = []
    res = solve_matching(sa, sb, 5, 5, D, time_limit=20, progress=lambda f, m: messages.append(m))
    assert res.history, "at least one solution reported"
    objs = [h[1] for h in res.history]
    assert all(b <= o + 1e-9 for _, o, b in res.history)
    assert objs == sorted(objs, reverse=True)
    assert np.isclose(objs[-1], res.ip.objective)
    assert res.ip.bound <= res.ip.objective + 1e-9 and res.ip.gap is not None
    assert any("objective" in m for m in messages)


def test_unequal_garments_need_equal_counts():
    # A has 3 patches, B has 2. The cheap pairs would use 3 A segments, but B has at most 2.
    sa = segs([(0,), (1,), (2,), (0, 1, 2), (0, 1)], "A")
    sb = segs([(0, 1), (0,), (1,)], "B")
    D = np.full((5, 3), 1.0)
    D[:3, :] = 0.1  # single A patches are cheap to match
    D[3, 0] = 5.0
    res = solve_matching(sa, sb, 3, 2, D, time_limit=10)
    assert res.ip.status == "optimal"
    assert sorted(p for m in res.matches for p in sa[m.a].patches) == [0, 1, 2]
    assert sorted(p for m in res.matches for p in sb[m.b].patches) == [0, 1]
    # best: A (0,1) + (2,) with B (0,) + (1,): 1.0 + 0.1
    assert len(res.matches) == 2 and np.isclose(res.ip.objective, 1.1)


def test_nearest_partner_heuristic_is_never_called_optimal():
    rng = np.random.default_rng(2)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    D = rng.uniform(0.1, 1.0, (len(sa), len(sb)))
    best, _ = brute_force(GROUPS_A, GROUPS_B, 5, D)
    res = solve_matching(sa, sb, 5, 5, D, time_limit=10, nearest=3)
    assert res.ip.status == "feasible"
    assert res.ip.objective >= best - 1e-9
    assert covered_once(res.matches, sa, sb, 5)


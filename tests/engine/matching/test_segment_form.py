"""The segment formulation (segment_form.py): HiGHS on segment binaries with the pairs
continuous reaches the same optima as one binary per pair and as brute force."""

import time

import numpy as np
import pytest

from engine.matching.mip import prove, solve_mip
from engine.matching.program import build_program
from engine.matching.segment_form import segment_form
from engine.matching.synthetic import synthetic_instance

from test_matching_program import GROUPS_A, GROUPS_B, brute_force, segs


def _form(prog):
    return segment_form(prog.pair_a, prog.pair_b, len(prog.free_a))


def _is_cover(prog, chosen):
    return bool(np.all(np.asarray(prog.rows[:, chosen].sum(axis=1)).ravel() == 1))


@pytest.mark.parametrize("seed", range(4))
def test_segment_form_reaches_the_brute_force_optimum_at_every_pair_count(seed):
    rng = np.random.default_rng(seed)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    D = rng.uniform(0.1, 1.0, (len(sa), len(sb)))
    prog = build_program(sa, sb, 5, 5, D)
    form = _form(prog)
    got = solve_mip(prog.cost, prog.rows, 10.0, form=form)
    opt, _ = brute_force(GROUPS_A, GROUPS_B, 5, D)
    assert got.status == "optimal" and np.isclose(got.objective, opt) and _is_cover(prog, got.chosen)
    assert np.isclose(prog.cost[got.chosen].sum(), got.objective)
    for k in range(0, 7):
        pair = solve_mip(prog.cost, prog.rows, 10.0, count=k)
        seg = solve_mip(prog.cost, prog.rows, 10.0, count=k, form=form)
        assert seg.status == pair.status
        if pair.status == "optimal":
            assert len(seg.chosen) == k and _is_cover(prog, seg.chosen)
            assert np.isclose(seg.objective, pair.objective)


@pytest.mark.parametrize("seed", range(3))
def test_segment_form_agrees_with_the_pair_form_on_synthetic_programs(seed):
    sa, sb, D = synthetic_instance(10, 40, 4, seed=seed)
    prog = build_program(sa, sb, 10, 10, D)
    pair = solve_mip(prog.cost, prog.rows, 30.0)
    seg = solve_mip(prog.cost, prog.rows, 30.0, form=_form(prog))
    assert pair.status == seg.status == "optimal"
    assert np.isclose(seg.objective, pair.objective, atol=1e-6) and _is_cover(prog, seg.chosen)
    # below the optimum there is nothing; at it the start is kept (a proof from the optimum)
    assert solve_mip(prog.cost, prog.rows, 30.0, cutoff=seg.objective - 1e-4, form=_form(prog)).status == "infeasible"
    again = solve_mip(prog.cost, prog.rows, 30.0, start=seg.chosen, form=_form(prog), proof=True)
    assert again.status == "optimal" and np.isclose(again.objective, seg.objective)


def test_decode_matches_the_selected_segments_at_least_cost():
    sa, sb, D = synthetic_instance(8, 30, 4, seed=2)
    prog = build_program(sa, sb, 8, 8, D)
    form = _form(prog)
    best = solve_mip(prog.cost, prog.rows, 30.0, form=form).chosen
    assert np.array_equal(form.decode(form.start(best), prog.cost), best)
    # y and z as at the optimum, the pairs spread evenly over every column between the
    # selected segments (not an assignment): decoding still gives the optimum's pairs
    x = form.start(best)
    q = prog.n_columns
    ya = np.nonzero(x[q:q + form.n_a] > 0.5)[0]
    zb = np.nonzero(x[q + form.n_a:] > 0.5)[0]
    inside = np.isin(form.seg_a, ya) & np.isin(form.seg_b, zb)
    x[:q] = np.where(inside, 1.0 / len(ya), 0.0)
    got = form.decode(x, prog.cost)
    assert _is_cover(prog, got) and np.isclose(prog.cost[got].sum(), prog.cost[best].sum())


@pytest.mark.parametrize("threads", [1, 2])
def test_prove_in_the_segment_form_from_the_worst_start_reaches_the_optimum(threads):
    rng = np.random.default_rng(3)
    sa, sb = segs(GROUPS_A, "A"), segs(GROUPS_B, "B")
    D = rng.uniform(0.1, 1.0, (len(sa), len(sb)))
    prog = build_program(sa, sb, 5, 5, D)
    col = {(int(a), int(b)): k for k, (a, b) in enumerate(zip(prog.pair_a, prog.pair_b))}
    start = np.array([col[(i, i)] for i in range(5)])  # single patches in order
    found = []
    status, best, bound = prove(prog.cost, prog.rows, start, time.perf_counter() + 20,
                                lambda c, o: found.append(o), lambda b: None, form=_form(prog), threads=threads)
    opt, _ = brute_force(GROUPS_A, GROUPS_B, 5, D)
    assert status == "optimal" and np.isclose(prog.cost[best].sum(), opt) and np.isclose(bound, opt)
    assert found == sorted(found, reverse=True)


@pytest.mark.parametrize("seed", range(2))
def test_prove_in_two_halves_agrees_with_one_call(seed):
    from engine.matching.incumbent import singles_incumbent

    sa, sb, D = synthetic_instance(10, 40, 4, seed=seed)
    prog = build_program(sa, sb, 10, 10, D)
    start = singles_incumbent(prog)
    got = {}
    for threads in (1, 2):
        status, best, bound = prove(prog.cost, prog.rows, start, time.perf_counter() + 60, lambda c, o: None,
                                    lambda b: None, form=_form(prog), threads=threads)
        assert status == "optimal" and _is_cover(prog, best) and np.isclose(bound, prog.cost[best].sum())
        got[threads] = prog.cost[best].sum()
    assert np.isclose(got[1], got[2])


def test_the_proof_takes_two_cores_only_when_one_is_free(monkeypatch):
    from engine.matching import solve

    monkeypatch.setattr(solve.os, "cpu_count", lambda: 2)
    monkeypatch.setattr(solve.os, "getloadavg", lambda: (0.3, 0.3, 0.3))
    assert solve._proof_threads(2) == 2 and solve._proof_threads(1) == 1
    monkeypatch.setattr(solve.os, "getloadavg", lambda: (3.5, 3.0, 2.0))  # the other core is busy
    assert solve._proof_threads(2) == 1

"""Both garments' candidate searches on one pool (enumerate_pair): each garment gets
exactly the candidates of its own serial search, the bar never goes back, and a pool
that fails part-way leaves the searches to finish here with the same results."""

import numpy as np
import pytest

import engine.segments.candidates as candidates
import engine.segments.flattener as flattener
from engine.errors import Cancelled
from engine.model import Settings
from engine.progress import CancelToken, SharedProgress
from engine.segments.candidates import enumerate_pair, enumerate_segments

from meshes import grid_garment

SETTINGS = Settings(segment_max=3, candidate_cap=60)


def _same(a, b):
    assert [x.patches for x in a.segments] == [x.patches for x in b.segments]
    assert all(np.array_equal(x.flattening.uv, y.flattening.uv) for x, y in zip(a.segments, b.segments))
    assert a.stats["arap_iterations"] == b.stats["arap_iterations"]
    assert a.stats["flattened"] == b.stats["flattened"]


@pytest.fixture
def two_garments():
    return grid_garment(cells=4, bend=1.0), grid_garment(cells=3, quads_per_cell=3, bend=1.4)


def test_the_shared_pool_gives_each_garment_its_serial_candidates(monkeypatch, two_garments):
    (ga, la), (gb, lb) = two_garments
    serial = [enumerate_segments(g, lay, SETTINGS, label, parallel=False)
              for g, lay, label in ((ga, la, "A"), (gb, lb, "B"))]
    monkeypatch.setattr(candidates, "POOL_MIN_SECONDS", 0.0)  # small work: force the pool
    seen = []
    bar = SharedProgress(lambda f, m: seen.append((f, m)), {"A": ga.n_faces, "B": gb.n_faces})
    both = enumerate_pair([(ga, la, "A", bar.part("A", "A: ")), (gb, lb, "B", bar.part("B", "B: "))], SETTINGS)
    assert [s.stats["workers"] for s in both] == [2, 2]
    for got, want in zip(both, serial):
        _same(got, want)
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[-1] == pytest.approx(1.0)
    # the two searches really ran at the same time: their reports interleave
    order = [m[0] for _, m in seen if "flattened" in m]
    assert any(a != b for a, b in zip(order, order[1:-1])) and order.index("B") < len(order) - order[::-1].index("A")


def _broken_chunk(job):
    raise OSError("a worker lost its pipe")


def test_a_pool_that_fails_part_way_leaves_the_searches_to_finish_here(monkeypatch, two_garments):
    (ga, la), (gb, lb) = two_garments
    serial = [enumerate_segments(g, lay, SETTINGS, label, parallel=False)
              for g, lay, label in ((ga, la, "A"), (gb, lb, "B"))]
    monkeypatch.setattr(candidates, "POOL_MIN_SECONDS", 0.0)
    monkeypatch.setattr(flattener, "_flatten_chunk", _broken_chunk)  # the workers fork with it
    both = enumerate_pair([(ga, la, "A", None), (gb, lb, "B", None)], SETTINGS)
    assert [s.stats["workers"] for s in both] == [1, 1]
    for got, want in zip(both, serial):
        assert [x.patches for x in got.segments] == [x.patches for x in want.segments]
        assert all(np.array_equal(x.flattening.uv, y.flattening.uv) for x, y in zip(got.segments, want.segments))


def test_a_cancel_stops_the_shared_search(monkeypatch, two_garments):
    (ga, la), (gb, lb) = two_garments
    monkeypatch.setattr(candidates, "POOL_MIN_SECONDS", 0.0)
    token = CancelToken()
    calls = []

    def progress(f, m):
        calls.append(m)
        if len(calls) == 8:
            token.set()

    with pytest.raises(Cancelled):
        enumerate_pair([(ga, la, "A", progress), (gb, lb, "B", progress)], SETTINGS, cancel=token)


def test_shared_progress_weighs_the_parts_and_never_goes_back():
    seen = []
    bar = SharedProgress(lambda f, m: seen.append((f, m)), {"A": 3, "B": 1})
    a, b = bar.part("A", "A: "), bar.part("B", "B: ")
    a(0.5, "half")
    b(1.0, "done")
    a(0.25, "a part that goes back is held")
    a(1.0, "done")
    assert [f for f, _ in seen] == pytest.approx([0.375, 0.625, 0.625, 1.0])
    assert seen[1][1] == "B: done"


def _search_order(monkeypatch, failing, flag, batch=4, cap=40):
    """The batches of multi-patch groups a search flattens, in order, when
    ``failing(group)`` says which break the limits (the real limits pass everything on
    this flat grid)."""
    from engine.segments.shortfall import failure as real_failure

    monkeypatch.setattr(candidates, "FAILED_PARTS_LAST", flag)
    monkeypatch.setattr(candidates, "BATCH", batch)
    order = []
    seen_patches = {}

    def fake_failure(fl, settings):
        return "compression" if failing(seen_patches[id(fl)]) else real_failure(fl, settings)

    orig_take = candidates.CandidateSearch.take

    def take(self, results):
        results = list(results)
        for g, fl, _ in results:
            if fl is not None:
                seen_patches[id(fl)] = g
        if self.phase == "search":
            order.append(list(self.batch))
        return orig_take(self, results)

    monkeypatch.setattr(candidates, "failure", fake_failure)
    monkeypatch.setattr(candidates.CandidateSearch, "take", take)
    g, layout = grid_garment(cells=4)
    res = enumerate_segments(g, layout, Settings(segment_max=3, candidate_cap=cap), parallel=False)
    return order, res


def test_groups_holding_a_failed_patch_are_tried_last(monkeypatch):
    fails = lambda g: 5 in g  # noqa: E731  patch 5 alone breaks the limits, and so does every group with it
    order_off, off = _search_order(monkeypatch, fails, False)
    order_on, on = _search_order(monkeypatch, fails, True)
    order_off, order_on = sum(order_off, []), sum(order_on, [])
    assert sum(5 in g for g in order_off) > 0  # spread for coverage, the search tries them
    assert sum(5 in g for g in order_on) == 0  # known to fail from the patch alone: never needed
    assert len(order_on) < len(order_off)
    assert on.stats["kept"] == off.stats["kept"]


def test_groups_holding_a_failed_group_found_on_the_way_are_tried_last(monkeypatch):
    fails = lambda g: {5, 6} <= set(g)  # noqa: E731  the pair (5, 6) and what holds it
    batches, _ = _search_order(monkeypatch, fails, True, cap=90)
    first = next(k for k, b in enumerate(batches) if any(fails(g) for g in b))
    later = sum(batches[first + 1:], [])
    assert later  # the search went on after the failure was known
    for size in (2, 3):
        held = [fails(g) for g in later if len(g) == size]
        # within each size, every group holding (5, 6) comes after every group without it
        assert held == sorted(held)

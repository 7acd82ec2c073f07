"""Patch graph and candidate segments on small meshes with hand-made layouts."""

import itertools
import threading

import numpy as np
import pytest

from engine.errors import Cancelled, SettingsError
from engine.model import FREE_EDGE, PatchLayout, Settings
from engine.segments.patch_graph import connected_groups, count_groups, is_connected, patch_adjacency, patch_faces
from engine.progress import CancelToken
from engine.segments.candidates import enumerate_segments
from meshes import grid_garment

# Connected vertex subsets of the 3x3 grid graph by size (polyominoes fitting in 3x3;
# checked below by brute force too).
GRID3_COUNTS = {1: 9, 2: 12, 3: 22, 4: 36}  # 36 tetrominoes: 16 L, 8 T, 8 S/Z, 4 O


def brute_counts(adj, n, max_size):
    return {s: sum(1 for g in itertools.combinations(range(n), s) if is_connected(adj, g))
            for s in range(1, max_size + 1)}


def test_patch_adjacency_of_a_grid():
    g, layout = grid_garment()
    adj = patch_adjacency(g, layout.face_patch)
    assert adj[4] == {1, 3, 5, 7}  # the centre touches its 4 edge neighbours, not diagonals
    assert adj[0] == {1, 3}
    assert sum(len(a) for a in adj.values()) == 2 * 12
    faces = patch_faces(layout.face_patch)
    assert all(len(fs) == 8 for fs in faces)


def test_connected_groups_are_each_found_once():
    g, layout = grid_garment()
    adj = patch_adjacency(g, layout.face_patch)
    groups = list(connected_groups(adj, 5))
    assert len(groups) == len(set(groups))
    assert all(is_connected(adj, grp) for grp in groups)
    counts = count_groups(adj, 5, budget=10**6)
    assert counts == brute_counts(adj, 9, 5)
    assert {s: counts[s] for s in GRID3_COUNTS} == GRID3_COUNTS
    assert sum(count_groups(adj, 5, budget=30).values()) == 30


def test_enumerate_keeps_every_flat_group_when_the_cap_allows():
    g, layout = grid_garment()
    res = enumerate_segments(g, layout, Settings(segment_max=4, candidate_cap=1000), parallel=False)
    total = sum(GRID3_COUNTS.values())
    assert res.stats["counted"] == total
    assert res.stats["enumerated"] == total
    assert res.stats["kept"] == total == len(res.segments)
    assert [s.id for s in res.segments] == list(range(total))
    assert [s.patches for s in res.segments[:9]] == [(p,) for p in range(9)]
    assert len({s.patches for s in res.segments}) == total
    for s in res.segments:
        assert s.garment == "A"
        assert s.flattening.distortion < 1e-6
        assert np.isclose(s.area, len(s.patches) / 9.0)
        tags = set(s.flattening.boundary_tags.tolist())
        neighbours = {q for p in s.patches for q in patch_adjacency(g, layout.face_patch)[p]} - set(s.patches)
        assert tags - {FREE_EDGE} == neighbours


def test_cap_keeps_single_patches_and_hand_made_groups():
    g, layout = grid_garment(bend=1.2)
    res = enumerate_segments(g, layout, Settings(segment_max=3, candidate_cap=14), hand_made=[(0, 1, 2)],
                             parallel=False)
    assert len(res.segments) == 14 == res.stats["kept"]
    assert [s.patches for s in res.segments[:9]] == [(p,) for p in range(9)]
    assert res.segments[9].patches == (0, 1, 2) and res.segments[9].hand_made
    assert res.stats["measured"] > res.stats["kept"]  # the cap left groups out
    kept = [s.flattening.distortion for s in res.segments[10:]]
    assert kept == sorted(kept)
    with pytest.raises(SettingsError):
        enumerate_segments(g, layout, Settings(segment_max=2), hand_made=[(0, 8)], parallel=False)


def test_distortion_limit_drops_curved_groups_but_never_single_patches():
    g, layout = grid_garment(bend=2.5)
    loose = enumerate_segments(g, layout, Settings(segment_max=3, candidate_cap=1000, max_distortion=1.0,
                                                   max_compression=-1.0), parallel=False)
    limit = float(np.median([s.flattening.distortion for s in loose.segments if len(s.patches) > 1]))
    tight = enumerate_segments(g, layout, Settings(segment_max=3, candidate_cap=1000, max_distortion=limit,
                                                   max_compression=-1.0), parallel=False)
    assert tight.stats["dropped_distortion"] > 0
    assert all(s.flattening.distortion <= limit for s in tight.segments if len(s.patches) > 1)
    assert {(p,) for p in range(9)} <= {s.patches for s in tight.segments}
    # a cap below what passes: groups that fail are replaced by the next ones in priority order
    passing = len(tight.segments) - 9
    capped = enumerate_segments(g, layout, Settings(segment_max=3, candidate_cap=9 + passing - 3, max_distortion=limit,
                                                    max_compression=-1.0), parallel=False)
    assert len(capped.segments) == 9 + passing - 3
    assert all(s.flattening.distortion <= limit for s in capped.segments if len(s.patches) > 1)


def test_rings_of_patches_are_not_disks():
    from meshes import cylinder

    tube = cylinder(nu=16, nv=2, closed=True)
    c = tube.vertices[tube.faces].mean(axis=1)
    sector = (np.arctan2(c[:, 2], c[:, 0]) % (2 * np.pi) // (np.pi / 2)).astype(int)
    row = (c[:, 1] > 0.4).astype(int)
    layout = PatchLayout(face_patch=(row * 4 + sector).astype(np.int64), n_patches=8)
    res = enumerate_segments(tube, layout, Settings(segment_max=4, candidate_cap=1000), parallel=False)
    assert res.stats["dropped_not_disk"] >= 2  # each row of 4 sectors closes into a ring
    assert all(len(s.patches) < 4 or len({p // 4 for p in s.patches}) == 2 for s in res.segments)
    assert res.stats["enumerated"] == res.stats["counted"]


def test_enumeration_is_deterministic_and_cancellable():
    g, layout = grid_garment(bend=1.5)
    s = Settings(segment_max=3, candidate_cap=25)
    a = enumerate_segments(g, layout, s, parallel=False)
    b = enumerate_segments(g, layout, s, parallel=False)
    assert [x.patches for x in a.segments] == [x.patches for x in b.segments]
    assert all(np.array_equal(x.flattening.uv, y.flattening.uv) for x, y in zip(a.segments, b.segments))
    token = CancelToken()
    token.set()
    with pytest.raises(Cancelled):
        enumerate_segments(g, layout, s, cancel=token, parallel=False)


def test_parallel_from_a_worker_thread_matches_serial(monkeypatch):
    import engine.segments.candidates

    monkeypatch.setattr(engine.segments.candidates, "POOL_MIN_SECONDS", 0.0)  # small work: force the pool
    g, layout = grid_garment(cells=4, bend=1.0)
    s = Settings(segment_max=3, candidate_cap=60)
    serial = enumerate_segments(g, layout, s, parallel=False)
    out = {}
    t = threading.Thread(target=lambda: out.update(res=enumerate_segments(g, layout, s, parallel=True)))
    t.start()
    t.join(120)
    par = out["res"]
    assert par.stats["workers"] == 2
    assert [x.patches for x in par.segments] == [x.patches for x in serial.segments]
    assert np.allclose([x.flattening.distortion for x in par.segments],
                       [x.flattening.distortion for x in serial.segments])


def test_too_many_groups_lower_the_largest_size(monkeypatch):
    import engine.segments.candidates

    monkeypatch.setattr(engine.segments.candidates, "GROUP_BUDGET", 30)  # 3x3 grid: 43 groups up to 3, 21 up to 2
    g, layout = grid_garment()
    res = enumerate_segments(g, layout, Settings(segment_max=4, candidate_cap=1000), parallel=False)
    assert res.stats["max_size"] == 2 and res.stats["max_size_asked"] == 4
    assert res.stats["counted"] == 21
    assert max(len(s.patches) for s in res.segments) == 2
    assert any("lowered" in note for note in res.stats["notes"])


def test_group_table_measures_match_the_faces():
    from engine.segments.patch_graph import group_faces, group_table

    g, layout = grid_garment(cells=3, quads_per_cell=2)
    adj = patch_adjacency(g, layout.face_patch)
    t = group_table(g, layout.face_patch, adj, 4)
    assert len(t.groups) == sum(GRID3_COUNTS.values())
    per_patch = patch_faces(layout.face_patch)
    for i, grp in enumerate(t.groups):
        f = g.faces[group_faces(per_patch, grp)]
        edges = {tuple(sorted(e)) for tri in f for e in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0]))}
        assert t.euler[i] == len(np.unique(f)) - len(edges) + len(f) == 1
        assert np.isclose(t.area[i], len(grp) / 9.0)
        assert t.size[i] == len(grp)
    cell = 1.0 / 3.0
    assert np.isclose(t.perimeter[t.groups.index((0,))], 4 * cell)
    assert np.isclose(t.perimeter[t.groups.index((0, 1))], 6 * cell)
    assert np.isclose(t.perimeter[t.groups.index((0, 1, 3, 4))], 8 * cell)  # a 2x2 block
    assert np.isclose(t.perimeter[t.groups.index((0, 1, 2, 5))], 10 * cell)  # an L
    block, line = t.groups.index((0, 1, 3, 4)), t.groups.index((0, 1, 2))
    assert t.compactness[block] < t.compactness[line]
    assert np.allclose(t.curvature, 0.0, atol=1e-9)  # flat: developable everywhere
    curved, _ = grid_garment(cells=3, quads_per_cell=2, bend=2.0)
    tc = group_table(curved, layout.face_patch, adj, 4)
    assert tc.curvature[tc.groups.index((0, 1, 3, 4))] > tc.curvature[tc.groups.index((0, 1))] > 0


def test_rings_have_euler_characteristic_zero():
    from meshes import cylinder
    from engine.segments.patch_graph import group_table

    tube = cylinder(nu=16, nv=2, closed=True)
    c = tube.vertices[tube.faces].mean(axis=1)
    sector = (np.arctan2(c[:, 2], c[:, 0]) % (2 * np.pi) // (np.pi / 2)).astype(int)
    row = (c[:, 1] > 0.4).astype(int)
    fp = (row * 4 + sector).astype(np.int64)
    t = group_table(tube, fp, patch_adjacency(tube, fp), 4)
    ring = [i for i, grp in enumerate(t.groups) if grp in ((0, 1, 2, 3), (4, 5, 6, 7))]
    assert len(ring) == 2 and all(t.euler[i] == 0 for i in ring)
    assert all(t.euler[i] == 1 for i in range(len(t.groups)) if i not in ring)
    assert np.allclose(t.curvature, 0.0, atol=1e-6)  # a cylinder is developable


def test_quotas_split_evenly_and_pass_on_what_a_size_cannot_use():
    from engine.segments.choice import quotas as _quotas

    assert _quotas(50, {2: 100, 3: 100}) == {2: 25, 3: 25}
    assert _quotas(50, {2: 5, 3: 100, 4: 100}) == {2: 5, 3: 22, 4: 23}
    assert _quotas(10, {2: 3, 3: 2}) == {2: 3, 3: 2}
    assert _quotas(0, {2: 3}) == {2: 0}
    q = _quotas(37, {2: 12, 3: 40, 4: 90, 5: 0})
    assert sum(q.values()) == 37 and q[5] == 0 and q[2] == 12


def test_a_tight_cap_spreads_candidates_over_every_patch_and_size():
    g, layout = grid_garment(cells=5, quads_per_cell=2, bend=1.0)
    n, cap = 25, 25 + 60
    res = enumerate_segments(g, layout, Settings(segment_max=4, candidate_cap=cap), parallel=False)
    assert len(res.segments) == cap
    sizes = [len(s.patches) for s in res.segments]
    assert [sizes.count(k) for k in (2, 3, 4)] == [20, 20, 20]
    cov = res.stats["coverage"]
    # every patch is in candidates of 3 and 4 patches; pairs (20 for 25 patches) miss at most one
    assert cov["3"][0] >= 1 and cov["4"][0] >= 2 and cov["4"][1] > 3.0
    pair_cover = {p for s in res.segments if len(s.patches) == 2 for p in s.patches}
    assert len(pair_cover) >= n - 1
    assert res.stats["flattened"] < res.stats["measured"]
    # exact tilings: candidates of 3-4 patches partition most of the garment in several ways
    big = [set(s.patches) for s in res.segments if len(s.patches) >= 3]
    tilings = 0
    for first in big:
        used, parts = set(first), 1
        for other in big:
            if not other & used:
                used |= other
                parts += 1
        tilings += len(used) >= n - 4
    assert tilings >= 5


def _counting_flattener(monkeypatch):
    """Count the real flattenings of a serial enumeration: [number of calls so far]."""
    import engine.segments.flattener as S  # where the serial flattening calls it

    calls = [0]
    real = S.flatten_faces

    def counted(*args, **kw):
        calls[0] += 1
        return real(*args, **kw)

    monkeypatch.setattr(S, "flatten_faces", counted)
    return calls


def test_search_stops_at_its_budget_and_progress_tells_the_truth(monkeypatch):
    # A curled sheet under a distortion limit almost nothing passes: without a budget the
    # search would flatten every group of the pool looking for replacements.
    g, layout = grid_garment(cells=4, bend=3.0)
    settings = Settings(segment_max=4, candidate_cap=60, max_distortion=1e-4, max_compression=-1.0, segment_budget=25)
    calls = _counting_flattener(monkeypatch)
    seen = []
    res = enumerate_segments(g, layout, settings, parallel=False, progress=lambda f, m: seen.append((f, m)))
    assert calls[0] == 16 + 25  # every patch, then exactly the budget
    assert res.stats["flattened"] == 41 and res.stats["budget"] == 25 and res.stats["budget_spent"]
    assert any("budget of 25" in n for n in res.stats["notes"])
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    counts = [m for _, m in seen if m.startswith("flattened ")]
    assert counts and all("of at most 41 patch groups" in m for m in counts)  # the real bound
    # few candidates: the stats explain which patches' groups failed, why, what to try
    why = res.stats["shortfall"]
    assert why["cause"] == "distortion" and why["failed"]["distortion"] == 25 - why["kept"]
    assert why["patches"] and all(0 <= p["patch"] < 16 for p in why["patches"])
    assert "max_distortion" in why["message"] and "budget of 25" in why["message"]
    assert why["limit_faces"] == 0 and "sharp folds" not in why["message"]  # a smooth sheet has none


def test_default_budget_is_a_multiple_of_the_cap_and_unreached_on_a_flat_sheet(monkeypatch):
    from engine.segments.candidates import search_budget
    from engine.settings import BUDGET_PER_SLOT

    assert search_budget(Settings(candidate_cap=100)) == BUDGET_PER_SLOT * 100
    assert search_budget(Settings(candidate_cap=100, segment_budget=7)) == 7
    with pytest.raises(SettingsError, match="segment_budget"):
        search_budget(Settings(segment_budget=-1))
    g, layout = grid_garment(cells=3)
    res = enumerate_segments(g, layout, Settings(segment_max=3, candidate_cap=30), parallel=False)
    assert not res.stats["budget_spent"] and res.stats["shortfall"] is None


def test_pleated_skirt_search_stays_within_budget_and_says_why(monkeypatch, samples_dir):
    from engine.layout import compute_layout
    from engine.mesh import load_garment

    g = load_garment(samples_dir / "pleated_skirt.obj")
    layout = compute_layout(g, 20, Settings())
    calls = _counting_flattener(monkeypatch)
    # the paper's worst-face rule (no fold allowance), under which the folds fail nearly all
    settings = Settings(segment_max=4, candidate_cap=120, segment_budget=150, fold_allowance=0.0)
    res = enumerate_segments(g, layout, settings, parallel=False)
    n = layout.n_patches
    assert calls[0] <= n + 150 and res.stats["flattened"] == calls[0]
    why = res.stats["shortfall"]
    assert why is not None and why["kept"] < 0.5 * why["room"]
    # the folds are what fails: the flattenings overlap, or faces shrink past the limit
    assert why["cause"] in ("overlap", "compression")
    assert why["failed"]["overlap"] + why["failed"]["compression"] > 0.8 * sum(why["failed"].values())
    assert why["cause"] in why["message"] and "try" in why["message"]
    # and the faces that break those worst-face limits are the ones on the sharp folds
    assert why["limit_faces_on_sharp_folds"] > 0.5 * why["limit_faces"] and "sharp folds" in why["message"]
    assert "judge the worst face" in why["message"] and "try fold_allowance 0.0" in why["message"]
    assert why["message"].count("it would pass") == 1


def test_the_shortfall_reaches_the_report_and_the_windows_measures():
    from engine.model import Design
    from engine.measures.report import design_report

    g, layout = grid_garment(cells=4, bend=3.0)
    res = enumerate_segments(g, layout, Settings(segment_max=3, candidate_cap=40, max_distortion=1e-4,
                                                 max_compression=-1.0), parallel=False)
    layout.stats["segments"] = dict(res.stats)  # as pipeline.decompose stores them
    plain = PatchLayout(face_patch=layout.face_patch, n_patches=16, stats={"segments": {"shortfall": None}})
    design = Design(garment_a=g, garment_b=g, layout_a=layout, layout_b=plain)
    diag = design_report(design)["diagnostics"]
    assert diag["segments_a"]["message"] == res.stats["shortfall"]["message"] and diag["segments_b"] is None
    import PySide6  # noqa: F401  (the gui extra, installed by make venv: missing, this fails)
    from reconfig_gui.metrics_panel import metric_rows

    rows = {label: text for label, text, _tip in metric_rows(design)}
    assert rows["Few candidates (A)"] == res.stats["shortfall"]["message"] and "Few candidates (B)" not in rows


def test_search_stops_on_its_time_limit_and_says_so(monkeypatch):
    # A limit every search has passed by its first batch: no multi-patch group is
    # flattened (counted, not timed), and the stats and the explanation say why.
    g, layout = grid_garment(cells=4, bend=3.0)
    settings = Settings(segment_max=3, candidate_cap=40, max_distortion=1e-4, max_compression=-1.0,
                        segment_time_limit=1e-9)
    calls = _counting_flattener(monkeypatch)
    res = enumerate_segments(g, layout, settings, parallel=False)
    assert calls[0] == 16 and res.stats["time_limit_hit"] and not res.stats["budget_spent"]
    assert "time limit of 1e-09 s (segment_time_limit)" in res.stats["shortfall"]["message"]

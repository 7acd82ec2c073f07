"""The candidate search's speed-ups keep its candidates: ARAP stopping at convergence
(settings.arap_tolerance) and warm starts from the patches' flattenings."""

import dataclasses

import numpy as np

from engine.geometry.flatten import flatten_faces, garment_edges
from engine.model import Settings
from engine.segments import candidates
from engine.segments.candidates import enumerate_segments
from engine.segments.patch_graph import group_faces, patch_adjacency, patch_faces
from engine.segments.warm_start import group_warm_start, seam_order
from meshes import grid_garment


def _kept(res):
    return {s.patches: s.flattening for s in res.segments}


def _curled():
    # curled so that groups distort 0.04-0.06: some pass max_distortion 0.05, some fail it
    # by far (hopeless), some stop near it
    g, layout = grid_garment(cells=3, quads_per_cell=3, bend=4.0)
    return g, layout, Settings(segment_max=3, candidate_cap=20, max_distortion=0.05, max_compression=-0.2)


def test_convergence_stop_keeps_the_candidates_exactly_with_fewer_iterations():
    g, layout, base = _curled()
    full = enumerate_segments(g, layout, dataclasses.replace(base, arap_tolerance=0.0), parallel=False)
    fast = enumerate_segments(g, layout, dataclasses.replace(base, arap_tolerance=1e-6), parallel=False)
    assert full.stats["arap_iterations"] == 30 * full.stats["flattened"]
    assert fast.stats["arap_iterations"] < 0.9 * full.stats["arap_iterations"]  # the hopeless groups stopped
    a, b = _kept(full), _kept(fast)
    assert a.keys() == b.keys() and len(a) > layout.n_patches  # the same candidates, groups among them
    for k in a:  # flattened in full: the same to the last bit
        assert np.array_equal(a[k].uv, b[k].uv) and a[k].compression == b[k].compression
    assert full.stats["dropped_distortion"] == fast.stats["dropped_distortion"] > 0


def test_converged_candidates_stay_within_the_documented_distortion():
    g, layout, base = _curled()
    full = enumerate_segments(g, layout, dataclasses.replace(base, arap_tolerance=0.0), parallel=False)
    fast = enumerate_segments(g, layout, dataclasses.replace(base, arap_tolerance=1e-6,
                                                             arap_converged_candidates=True), parallel=False)
    exact = enumerate_segments(g, layout, base, parallel=False)
    assert fast.stats["arap_iterations"] < exact.stats["arap_iterations"] < full.stats["arap_iterations"]
    a, b = _kept(full), _kept(fast)
    assert a.keys() == b.keys()
    assert max(abs(a[k].distortion - b[k].distortion) for k in a) <= 0.0025
    assert full.stats["dropped_distortion"] == fast.stats["dropped_distortion"]


def test_a_group_warm_started_from_its_patches_flattens_as_from_lscm():
    g, layout = grid_garment(cells=3, quads_per_cell=3, bend=1.0)
    fp = layout.face_patch
    edges = garment_edges(g)
    per_patch = patch_faces(fp)
    adj = patch_adjacency(g, fp, edges)
    singles = {p: flatten_faces(g, per_patch[p], fp, edges=edges) for p in range(layout.n_patches)}
    group = (0, 2, 1)  # 0 and 2 do not touch: the breadth-first order places 1 between them
    assert seam_order(tuple(sorted(group)), adj) == [0, 1, 2]
    faces = group_faces(per_patch, sorted(group))
    warm = group_warm_start(np.asarray(g.faces), per_patch, (0, 1, 2), singles, adj)
    assert warm is not None and warm.shape == (len(np.unique(g.faces[faces])), 2)
    cold = flatten_faces(g, faces, fp, edges=edges)
    hot = flatten_faces(g, faces, fp, edges=edges, warm_start=warm)
    assert abs(hot.distortion - cold.distortion) <= 0.0025
    assert abs(hot.compression - cold.compression) <= 0.03
    assert not hot.overlapping


def test_the_search_with_warm_starts_keeps_the_candidates(monkeypatch):
    g, layout = grid_garment(cells=3, quads_per_cell=2, bend=1.0)
    s = Settings(segment_max=3, candidate_cap=25)
    cold = enumerate_segments(g, layout, s, parallel=False)
    monkeypatch.setattr(candidates, "WARM_START", True)
    hot = enumerate_segments(g, layout, s, parallel=False)
    a, b = _kept(cold), _kept(hot)
    assert a.keys() == b.keys()
    assert max(abs(a[k].distortion - b[k].distortion) for k in a) <= 0.0025

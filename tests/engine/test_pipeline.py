"""The pipeline's steps over a Design: pure functions, decisions, stale marks, hand-made
segments. Small settings on the bundled pair."""

import dataclasses

import numpy as np
import pytest

from engine import edits as E
from engine import pipeline as P
from engine.matching.cost import matching_cost
from engine.matching.decisions import decision_map
from engine.errors import DecisionError, SettingsError
from engine.mesh import load_garment
from engine.model import ACCEPTED, LOCKED, REJECTED, Settings

SMALL = Settings(patches_a=8, patches_b=8, segment_max=2, candidate_cap=30, time_limit=10)


@pytest.fixture(scope="module")
def decomposed():
    from conftest import SAMPLES

    d = P.new_design(load_garment(SAMPLES / "skirt.obj"), load_garment(SAMPLES / "crop_top.obj"), SMALL)
    return P.decompose(d)


@pytest.fixture(scope="module")
def matched(decomposed):
    return P.find_matches(decomposed)


def test_steps_never_mutate_their_input(decomposed, matched):
    assert decomposed.matches == [] and decomposed.distance is None
    assert matched is not decomposed and matched.matches
    assert matched.segments_a is not decomposed.segments_a


def test_decisions_are_honoured_and_contradictions_refused(matched):
    first, second = matched.matches[0], matched.matches[1]
    d = E.set_decision(matched, first.a, first.b, ACCEPTED)
    d = E.set_decision(d, second.a, second.b, REJECTED)
    assert decision_map(d.decisions) == {(first.a, first.b): ACCEPTED, (second.a, second.b): REJECTED}
    assert decision_map(matched.decisions) == {}  # the old design is untouched
    again = P.find_matches(d)
    pairs = {(m.a, m.b) for m in again.matches}
    assert (first.a, first.b) in pairs and (second.a, second.b) not in pairs
    # accepting a second pair that shares a patch of A with an accepted one is refused
    other = next(j for j in range(len(matched.segments_b)) if j != first.b)
    clash = E.set_decision(d, first.a, other, ACCEPTED)
    with pytest.raises(DecisionError):
        P.find_matches(clash)


def test_lock_marks_the_panel_and_clear_removes_the_decision(matched):
    m = matched.matches[0]
    d = E.set_decision(matched, m.a, m.b, LOCKED)
    assert decision_map(d.decisions)[(m.a, m.b)] == LOCKED
    d = E.set_decision(d, m.a, m.b, "proposed")
    assert decision_map(d.decisions) == {}
    with pytest.raises(DecisionError):
        E.set_decision(matched, 10_000, 0, ACCEPTED)


def test_settings_change_marks_later_steps_stale(matched):
    d = E.with_settings(matched, dataclasses.replace(matched.settings, beta=2.0))
    assert d.stale == ["match", "fit"]
    d = E.with_settings(matched, dataclasses.replace(matched.settings, patches_a=9))
    assert d.stale[0] == "decompose"
    assert matched.stale == []


def test_hand_made_segment_joins_the_candidates(matched):
    layout = matched.layout_a
    nb = layout.neighbours()
    existing = {tuple(sorted(s.patches)) for s in matched.segments_a}
    # grow a connected group larger than any candidate (segment_max is 2)
    group = [0]
    while len(group) < 3:
        group.append(min(p for q in group for p in nb[q] if p not in group))
    assert tuple(sorted(group)) not in existing
    d = E.add_hand_segment(matched, "A", group)
    seg = d.segments_a[-1]
    assert seg.hand_made and tuple(seg.patches) == tuple(sorted(group))
    assert d.distance.shape == (len(d.segments_a), len(d.segments_b))
    assert np.isfinite(d.distance[-1]).all()
    assert len(matched.segments_a) == len(d.segments_a) - 1
    with pytest.raises(SettingsError, match="not connected"):
        far = max(range(layout.n_patches), key=lambda p: 0 if p in nb[0] or p == 0 else p)
        E.add_hand_segment(matched, "A", [0, far])


def test_the_matching_cost_adds_the_misfits_to_d_and_the_matches_report_d(matched):
    D = matched.distance
    assert all(s.misfit is not None and 0.0 <= s.misfit <= 1.0 for s in matched.segments_a + matched.segments_b)
    paper = dataclasses.replace(matched, settings=dataclasses.replace(matched.settings, w_misfit=0.0))
    assert matching_cost(paper, D) is D
    cost = matching_cost(matched, D)
    assert cost.shape == D.shape and (cost >= D).all() and (cost > D).any()
    heavier = dataclasses.replace(matched, settings=dataclasses.replace(matched.settings,
                                                                       w_misfit=2.0 * matched.settings.w_misfit))
    np.testing.assert_allclose(matching_cost(heavier, D) - D, 2.0 * (cost - D))
    for m in matched.matches:
        assert m.distance == pytest.approx(D[m.a, m.b])


def test_decompose_cuts_along_smoothed_seams_on_the_input_surface(decomposed):
    import igl

    for side in "AB":
        g = decomposed.garment_a if side == "A" else decomposed.garment_b
        cut = decomposed.cut_garment(side)
        assert cut is not g and np.array_equal(cut.faces, g.faces)
        moved = np.linalg.norm(cut.vertices - g.vertices, axis=1)
        assert (moved > 0).sum() > 20
        d2, _, _ = igl.point_mesh_squared_distance(cut.vertices, g.vertices, g.faces)
        assert np.sqrt(d2).max() < 1e-6
        assert abs(cut.area() - g.area()) < 0.01 * g.area()


def test_evaluate_keeps_its_reconstructions_for_the_same_design_only(decomposed):
    d = P.fit_panels(P.find_matches(decomposed))
    first = P.reconstruct(d, "A")
    assert P.reconstruct(d, "A") is first  # built once, by evaluate
    assert P.reconstruct(d, "A", fold_excess=True) is not first
    changed = dataclasses.replace(d, panels=d.panels[:-1])
    assert P.reconstruct(changed, "A") is not first
    assert len(np.unique(P.reconstruct(changed, "A").face_panel)) < len(np.unique(first.face_panel))


def test_panels_are_refitted_leaner_only_above_the_oversize_limit(matched):
    free = P.fit_panels(E.with_settings(matched, dataclasses.replace(matched.settings, max_oversize=5.0)))  # no limit
    d_p = free.metrics["D_p"]
    assert d_p > 1.0
    # a limit the free fit meets changes nothing
    loose = P.fit_panels(E.with_settings(matched, dataclasses.replace(matched.settings, max_oversize=d_p - 1 + 0.01)))
    assert all(np.array_equal(p.corners, q.corners) for p, q in zip(free.panels, loose.panels))
    # a limit it misses: leaner panels, less oversize, at most a little less coverage
    tight = P.fit_panels(E.with_settings(matched, dataclasses.replace(matched.settings, max_oversize=0.0)))
    assert tight.metrics["D_p"] < d_p - 0.01
    assert tight.metrics["R_A"] <= free.metrics["R_A"] + 1e-3
    assert sorted(p.label for p in tight.panels) == sorted(p.label for p in free.panels)


def test_hand_placed_corners_are_kept_until_the_panel_is_refitted(matched):
    fitted = P.fit_panels(matched)
    p = fitted.panels[0]
    moved = np.asarray(p.corners, float) * 0.97 + 0.001  # a little smaller, shifted
    hand = E.set_panel_corners(fitted, p.id, moved)
    q = next(x for x in hand.panels if x.id == p.id)
    assert q.edited and not fitted.panels[0].edited  # the input design is untouched
    np.testing.assert_allclose(q.corners, moved)
    assert hand.metrics["panels"] == fitted.metrics["panels"]  # measures recomputed
    others = [(x.id, np.asarray(x.corners).tolist()) for x in hand.panels if x.id != p.id]
    assert others == [(x.id, np.asarray(x.corners).tolist()) for x in fitted.panels if x.id != p.id]
    back = E.refit_panel(hand, p.id)
    r = next(x for x in back.panels if x.id == p.id)
    assert not r.edited and not r.locked
    # the optimiser's panel again: off the hand-placed corners, close to the first fit's
    # (which may have come from the leaner oversize pass, so not equal to it)
    assert len(r.corners) in (4, 5)
    if len(r.corners) == len(moved):
        assert np.abs(np.asarray(r.corners) - moved).max() > 1e-3
    assert abs(abs(_area(r.corners)) - abs(_area(p.corners))) < 0.1 * abs(_area(p.corners))


def _area(corners) -> float:
    from engine.geometry.polygon import signed_area

    return signed_area(np.asarray(corners, float))


def test_every_step_reports_at_its_start_and_its_fraction_never_goes_back(decomposed):
    """The progress of a step opens with a message (before its first import, which can take
    seconds) and its fraction only moves forwards, through the fit and the measures."""
    for step, design in ((P.find_matches, decomposed), (P.fit_panels, P.find_matches(decomposed))):
        seen = []
        step(design, progress=lambda f, m: seen.append((f, m)))
        assert seen[0][0] == 0.0, step.__name__
        fractions = [f for f, _ in seen if f is not None]
        assert fractions == sorted(fractions), step.__name__
        assert fractions[-1] == pytest.approx(1.0)
        if step is P.fit_panels:
            messages = " | ".join(m for _, m in seen)
            for part in ("rebuilding garment A", "assembly plans", "seam lengths", "connectors"):
                assert part in messages

import numpy as np
import pytest

from engine.model import Settings
from engine.panels.energy import PanelEnergy, Target
from engine.panels.fit import fit_panel, oriented_box, split_longest
from engine.geometry.polygon import signed_area
from engine.panels.shape import edge_lengths, is_simple
from panel_fixtures import polygon_segment

RECT = np.array([[0, 0], [0.4, 0], [0.4, 0.6], [0, 0.6]])
# an asymmetric pentagon: a mirror image of it cannot be matched by rotation alone
PENT = np.array([[0, 0], [0.35, 0], [0.42, 0.3], [0.3, 0.55], [0, 0.5]])
QUICK = Settings(fit_iterations=120, fit_restarts=0)


def _placed_matches(panel, seg, atol):
    placed = getattr(panel, "placement_" + seg.garment.lower()).apply(panel.corners)
    poly = seg.flattening.polygon
    return all(np.min(np.linalg.norm(poly - c, axis=1)) < atol for c in placed)


def test_identical_rectangles_give_the_rectangle():
    a = polygon_segment(RECT, 0, "A")
    b = polygon_segment(RECT + [1.0, 2.0], 3, "B")
    p = fit_panel(a, b, QUICK, panel_id=7, label="x")
    assert (p.id, p.label, p.seg_a, p.seg_b) == (7, "x", 0, 3)
    assert p.energy < 1e-3
    assert len(p.corners) == 4  # the 5-gon cannot do better: the simpler panel is kept
    assert np.allclose(np.sort(edge_lengths(p.corners)), [0.4, 0.4, 0.6, 0.6], atol=3e-3)
    assert _placed_matches(p, a, 3e-3) and _placed_matches(p, b, 3e-3)
    assert p.gap_a < 1e-4 and p.gap_b < 1e-4 and p.excess_a < 1e-4 and p.excess_b < 1e-4
    assert np.allclose(p.corners[0], [0, 0], atol=1e-9)  # panel frame: bbox from the origin


def test_mirrored_pair_needs_a_mirrored_placement():
    a = polygon_segment(PENT, 0, "A")
    b = polygon_segment((PENT * [-1, 1])[::-1] + [0.5, 0.0], 1, "B")
    p = fit_panel(a, b, QUICK)
    assert p.placement_a.mirror != p.placement_b.mirror
    assert p.gap_a / 0.19 < 0.01 and p.gap_b / 0.19 < 0.01
    no_mirror = fit_panel(a, b, Settings(fit_iterations=120, fit_restarts=0, allow_mirror=False))
    assert not no_mirror.placement_a.mirror and not no_mirror.placement_b.mirror
    assert no_mirror.energy > p.energy


def test_different_segments_give_a_valid_compromise():
    trap = np.array([[0, 0], [0.5, 0], [0.42, 0.6], [0.08, 0.6]])
    a, b = polygon_segment(RECT, 0, "A"), polygon_segment(trap, 1, "B")
    s = Settings(fit_iterations=150, fit_restarts=0, min_edge=0.05)
    p = fit_panel(a, b, s)
    c = p.corners
    assert len(c) in (4, 5) and is_simple(c) and signed_area(c) > 0
    assert edge_lengths(c).min() >= 0.05 - 2e-3
    # the optimum is no worse than the starting box, on the same energy
    ta = Target.of(RECT, RECT)
    tb = Target.of(trap, trap)
    e = PanelEnergy(ta, tb, s)
    start = oriented_box(RECT, trap)
    assert p.energy <= min(e(start), e(split_longest(start))) + 1e-9
    for key in ("shape", "balance", "gap", "e_a", "e_b"):
        assert key in p.terms
    assert p.terms["balance"] == pytest.approx(abs(p.terms["e_a"] - p.terms["e_b"]))


def test_fixed_corners_are_only_placed():
    a = polygon_segment(RECT, 0, "A")
    b = polygon_segment(RECT + [2, 0], 1, "B")
    drawn = np.array([[0, 0], [0.3, 0], [0.3, 0.5], [0, 0.5]])
    p = fit_panel(a, b, QUICK, fixed_corners=drawn)
    assert p.edited and np.array_equal(p.corners, drawn)
    assert p.gap_a == pytest.approx(0.24 - 0.15, abs=1e-6)
    assert p.excess_b == pytest.approx(0.0, abs=1e-6)


def _on_grain(angle, tol=np.radians(15) + 1e-9):
    a = (angle + np.pi) % (2 * np.pi) - np.pi
    return min(abs(a), np.pi - abs(a)) <= tol


def test_upside_down_region_is_reached_by_half_a_turn():
    trap = np.array([[0, 0], [0.5, 0], [0.4, 0.6], [0.1, 0.6]])
    a = polygon_segment(trap, 0, "A")
    b = polygon_segment(np.array([0.5, 0.6]) - trap, 1, "B")  # turned by 180 degrees
    p = fit_panel(a, b, Settings(fit_iterations=300, fit_restarts=0))
    assert p.energy < 0.05  # the turning distance grows like sqrt(corner error)
    placed = p.placement_a.apply(p.corners)
    assert all(np.min(np.linalg.norm(trap - c, axis=1)) < 2e-3 for c in placed)
    turns = sorted(abs((pl.angle + np.pi) % (2 * np.pi) - np.pi) for pl in (p.placement_a, p.placement_b))
    assert turns[0] < 0.02 and abs(turns[1] - np.pi) < 0.02


def test_grain_stays_vertical_for_a_region_turned_sideways():
    a = polygon_segment(RECT, 0, "A")
    b = polygon_segment(RECT[:, ::-1][::-1].copy(), 1, "B")  # 0.6 wide, 0.4 high
    p = fit_panel(a, b, QUICK)
    assert _on_grain(p.placement_a.angle) and _on_grain(p.placement_b.angle)
    # on grain, one panel cannot fit both: the misfit shows as gap or excess on the
    # regions (how it is split depends on w_gap against the oversize weight), never as a
    # quarter turn
    assert p.gap_a + p.excess_a + p.gap_b + p.excess_b > 0.1
    assert max(p.excess_a, p.excess_b) > 0.05


def test_reduce_polygon_and_starts():
    from engine.panels.fit import initial_panels, reduce_polygon

    th = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    # a rounded rectangle: its 4-gon reduction keeps the four corners' neighbourhood
    sq = np.c_[np.sign(np.cos(th)) * np.abs(np.cos(th)) ** 0.2 * 0.2,
               np.sign(np.sin(th)) * np.abs(np.sin(th)) ** 0.2 * 0.3]
    q = reduce_polygon(sq, 4)
    assert len(q) == 4 and is_simple(q) and signed_area(q) > 0
    assert 0.8 < signed_area(q) / signed_area(sq) < 1.05
    starts = initial_panels(Target.of(RECT, RECT), Target.of(RECT + [0.02, 0], RECT + [0.02, 0]), 5)
    assert starts and all(len(s) == 5 for s in starts)


def test_panels_hug_their_regions():
    """The oversize term: for two regions that differ (a rectangle and a tall trapezoid,
    aligned), the panel covers them without growing far past both (D_p-like ratio)."""
    trap = np.array([[0, 0], [0.5, 0], [0.4, 0.65], [0.1, 0.65]])
    a, b = polygon_segment(RECT, 0, "A"), polygon_segment(trap + [3, 0], 1, "B")
    p = fit_panel(a, b, Settings(fit_restarts=0))
    area = signed_area(p.corners)
    assert area / 0.24 < 1.2 and area / signed_area(trap) < 1.2
    assert p.gap_a / 0.24 < 0.08 and p.gap_b / signed_area(trap) < 0.08
    for key in ("excess", "excess_ratio_a", "excess_ratio_b", "cpu_s"):
        assert key in p.terms
    # speed guard: tolerance-stopped runs from a good start, the 5-gon only if needed
    assert p.terms["evaluations"] <= 3 * Settings().fit_iterations
    # the excess term is priced: the same panel grown by 20% scores worse
    e = PanelEnergy(Target.of(RECT, RECT), Target.of(RECT, RECT), Settings())
    assert e(RECT.ravel()) < e((RECT * 1.1 - [0.02, 0.03]).ravel())


def test_a_good_four_gon_is_not_split():
    a = polygon_segment(RECT, 0, "A")
    b = polygon_segment(RECT * [1.02, 0.99] + [1, 0], 1, "B")
    p = fit_panel(a, b, Settings(fit_restarts=0))
    assert len(p.corners) == 4 and "energy_5" not in p.terms

"""Gap weights per region and the oversize limit: hand-made cases, then the pipeline."""

import numpy as np

from engine.model import Settings
from engine.panels import fit_panel
from engine.panels.gap_weights import region_gap_weights
from engine.panels.oversize import PanelShares, choose_lean, panel_shares
from engine.geometry.polygon import signed_area
from panel_fixtures import polygon_segment


def test_an_average_region_gets_w_gap_a_larger_one_more_and_none_less_than_the_excess_weight():
    # four panels: shares 1/4 are average (n f = 1); 1/2 counts twice; 1/40 would go negative
    shares = np.array([[0.25, 0.25], [0.5, 0.025], [0.225, 0.725]])
    w = region_gap_weights(shares, w_gap=5.0, w_excess=1.0)
    n = 3
    assert np.allclose(w[0], 6.0 * n * 0.25 - 1.0)
    assert np.isclose(w[1, 0], 6.0 * n * 0.5 - 1.0) and w[1, 1] == 1.0
    assert w[2, 1] > w[2, 0] > 1.0
    one = region_gap_weights(np.array([[1.0, 1.0]]), w_gap=5.0)
    assert np.allclose(one, 5.0)  # a single panel covering both garments: the plain weight


def test_choose_lean_gives_up_the_least_coverage_per_oversize_saved():
    full = [PanelShares(0.30, 0.40), PanelShares(0.20, 0.36), PanelShares(0.40, 0.38)]
    lean = [PanelShares(0.29, 0.35), PanelShares(0.10, 0.30), PanelShares(0.40, 0.37)]
    # total 1.14; limit 1.12: panel 2 first (free), then panel 0 (0.01 per 0.05), not 1
    assert choose_lean(full, lean, 1.12) == [True, False, True]
    assert choose_lean(full, lean, 1.15) == [False, False, False]  # already within
    assert choose_lean(full, lean, 1.0) == [True, True, True]  # cannot be met: all lean


def test_panel_shares_add_up_to_the_measures_for_one_exact_panel():
    rect = np.array([[0, 0], [0.4, 0], [0.4, 0.5], [0, 0.5]])
    a, b = polygon_segment(rect, 0, "A"), polygon_segment(rect, 0, "B")
    p = fit_panel(a, b, Settings(fit_iterations=200))
    area = a.flattening.area_3d
    s = panel_shares(p, a, b, area_a=area, area_b=area, n=1)
    assert abs(s.coverage - 1.0) < 1e-3  # R_A of a garment made of this one region
    assert abs(s.oversize - 1.0) < 1e-3  # D_p


def test_a_warm_start_with_lower_gap_weights_gives_a_leaner_panel():
    small = np.array([[0, 0], [0.4, 0], [0.4, 0.3], [0, 0.3]])
    a, b = polygon_segment(small, 0, "A"), polygon_segment(small * 1.2, 0, "B")  # B 44% larger
    s = Settings(fit_iterations=200)
    full = fit_panel(a, b, s, gap_weights=(8.0, 8.0))
    start = full.placement_a.apply(full.corners)
    again = fit_panel(a, b, s, gap_weights=(8.0, 8.0), start=start)
    lean = fit_panel(a, b, s, gap_weights=(1.0, 1.0), start=start)
    assert len(lean.corners) == len(full.corners)
    assert again.energy <= full.energy + 1e-3  # descending from its own optimum keeps it
    area = lambda p: abs(signed_area(np.asarray(p.corners)))
    assert area(lean) < 0.97 * area(full)
    assert lean.gap_a + lean.gap_b > full.gap_a + full.gap_b

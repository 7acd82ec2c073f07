"""E_reach: seam points beyond the reach outside a panel, checked against shapely, and
the fit's use of it: a panel that leaves a seam out of reach pays for it."""

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from engine.panels.energy import reach_ratio, seam_points
from panel_fixtures import split_sheet


def test_reach_ratio_matches_shapely_distances():
    rng = np.random.default_rng(3)
    poly = np.array([[0.0, 0.0], [0.4, 0.0], [0.45, 0.3], [0.2, 0.45], [-0.05, 0.3]])
    pts = rng.uniform(-0.2, 0.6, (300, 2))
    shape = Polygon(poly)
    reach = 0.02
    want = np.mean([max(0.0, shape.exterior.distance(Point(p)) - reach) if not shape.contains(Point(p)) else 0.0
                    for p in pts]) / reach
    assert reach_ratio(pts, poly, reach) == pytest.approx(want, rel=1e-9)
    assert reach_ratio(pts[:0], poly, reach) == 0.0


def test_seam_points_lie_on_the_sewn_edges_only():
    _, _, _, (left, right) = split_sheet()
    pts = seam_points(left.flattening)
    # the left half is sewn to the right along x = 0.2 only (hem, top and side are free)
    assert len(pts) >= 60 and np.allclose(pts[:, 0], 0.2)
    assert pts[:, 1].min() == pytest.approx(0.0) and pts[:, 1].max() < 0.6
    panel = np.array([[0, 0], [0.19, 0], [0.19, 0.6], [0, 0.6]])  # 1 cm short of the seam
    assert reach_ratio(pts, panel, 0.005) == pytest.approx((0.01 - 0.005) / 0.005)
    assert reach_ratio(pts, panel, 0.01 + 1e-9) == 0.0

import numpy as np
import pytest

from engine.measures.metrics import chamfer, compute_metrics, relative_area_difference, sample_surface
from engine.model import Design, Panel, Placement
from panel_fixtures import flat_sheet, make_segment


def _design():
    ga, uva = flat_sheet(1.0, 1.0, 10, 10, "square")
    gb, uvb = flat_sheet(0.5, 1.0, 5, 10, "half")
    sa = make_segment(ga, np.arange(ga.n_faces), np.zeros(ga.n_faces, np.int64), uva, 0, "A", (0,))
    sb = make_segment(gb, np.arange(gb.n_faces), np.zeros(gb.n_faces, np.int64), uvb, 0, "B", (0,))
    half = np.array([[0, 0], [0.5, 0], [0.5, 1.0], [0, 1.0]])
    ident = Placement(False, 0.0, (0.0, 0.0))
    panel = Panel(0, "1", half, 0, 0, ident, ident, gap_a=0.5)
    return Design(ga, gb, segments_a=[sa], segments_b=[sb], panels=[panel])


def test_relative_area_difference():
    assert relative_area_difference(1.0, 0.8) == pytest.approx(0.2)
    assert relative_area_difference(0.8, 1.0) == pytest.approx(0.2)


def test_hand_computed_measures():
    m = compute_metrics(_design(), samples=30000)
    assert m["panels"] == 1 and m["patches_a"] == 1 and m["segments_b"] == 1
    assert m["R_D"] == pytest.approx(0.5)
    # half of A covered, all of B covered
    assert m["R_A_a"] == pytest.approx(0.5) and m["R_A_b"] == pytest.approx(1.0)
    assert m["R_A"] == pytest.approx(0.75)
    assert m["D_p"] == pytest.approx((0.5 / 1.0 + 0.5 / 0.5) / 2)
    # A: points on the bare half are (x - 0.5) from the panel, mean 0.25 over half the
    # samples; the panel's own points lie on A: Chamfer = (0 + 0.125) / 2 over diag sqrt 2
    assert m["E_rec_a"] == pytest.approx(0.0625 / np.sqrt(2), rel=0.02)
    assert m["E_rec_b"] < 1e-9
    assert m["E_rec"] == pytest.approx(0.5 * m["E_rec_a"], rel=1e-9)
    pp = m["per_panel"][0]
    assert pp["area"] == pytest.approx(0.5) and pp["gap_a"] == 0.5 and pp["corners"] == 4


def test_chamfer_is_stable_and_seeded():
    ga, _ = flat_sheet(1.0, 1.0, 4, 4)
    moved = ga.vertices + [0, 0, 0.01]
    d1 = chamfer(ga.vertices, ga.faces, moved, ga.faces, 20000)
    assert d1 == pytest.approx(0.01, abs=1e-9)
    s1 = sample_surface(ga.vertices, ga.faces, 100)
    assert np.array_equal(s1, sample_surface(ga.vertices, ga.faces, 100))


def test_worn_error_folds_the_excess_away():
    d = _design()
    m = compute_metrics(d, samples=20000)
    # no excess anywhere: the worn garment is the sewn one
    assert m["E_rec_worn"] == pytest.approx(m["E_rec"], rel=0.05)
    wide = np.array([[0, 0], [0.7, 0], [0.7, 1.0], [0, 1.0]])  # 0.2 m past B's edge
    d.panels[0].corners = wide
    m = compute_metrics(d, samples=20000)
    # E_rec counts the excess extrapolated past B; as worn it is folded in
    assert m["E_rec_b"] > 0.01 and m["E_rec_worn_b"] < 1e-6
    assert m["E_rec_worn"] < m["E_rec"]
    assert "E_rec_worn" not in compute_metrics(d, samples=2000, worn=False)

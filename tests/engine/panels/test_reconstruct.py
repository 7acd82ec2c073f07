import numpy as np
import pytest

from engine.measures.metrics import reconstruction_error
from engine.model import Panel, Placement
from engine.panels.reconstruct import lift, reconstruct_garment, triangulate_polygon
from meshes import cylinder_strip
from panel_fixtures import make_segment

R, ANGLE, H = 0.2, 1.5, 0.5


def _strip_segment():
    g, uv = cylinder_strip(R, ANGLE, H)
    seg = make_segment(g, np.arange(g.n_faces), np.zeros(g.n_faces, np.int64), uv, 0, "A", (0,))
    return g, seg


def _outward(v, f):
    """(m,) bool: does each face's normal point away from the cylinder axis?"""
    t = v[f]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    c = t.mean(axis=1)
    return np.sum(n * np.c_[c[:, 0], np.zeros(len(c)), c[:, 2]], axis=1) > 0


def _exact_panel(mirror=False):
    w = R * ANGLE
    corners = np.array([[0, 0], [w, 0], [w, H], [0, H]])
    if mirror:  # cut face down: x -> -x, then placed back by a mirrored placement
        pl = Placement(True, 0.0, (0.0, 0.0))
        corners = (corners * [-1, 1])[::-1]
    else:
        pl = Placement(False, 0.0, (0.0, 0.0))
    return Panel(0, "1", corners, 0, 0, pl, pl)


def test_triangulation_covers_the_polygon():
    poly = np.array([[0, 0], [0.3, 0], [0.3, 0.2], [0.15, 0.05], [0, 0.2]])  # concave
    pts, tri = triangulate_polygon(poly, 0.02)
    p = pts[tri]
    area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                        - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    assert area.sum() == pytest.approx(0.3 * 0.2 - 0.5 * 0.3 * 0.15, rel=1e-9)
    assert area.min() > 1e-7  # no slivers


def test_exact_panels_rebuild_a_developable_strip():
    g, seg = _strip_segment()
    for mirror in (False, True):
        rec = reconstruct_garment(g, [seg], [_exact_panel(mirror)], "A", resolution=0.01)
        assert rec.faces.shape[1] == 3 and len(rec.face_panel) == len(rec.faces)
        r = np.hypot(rec.vertices[:, 0], rec.vertices[:, 2])
        assert np.abs(r - R).max() < 2e-3  # on the (faceted) cylinder
        assert rec.area() == pytest.approx(g.area(), rel=2e-3)
        assert reconstruction_error(g, rec, 20000) < 1e-3
        # faces keep the garment's orientation (outward normals) even when mirrored
        assert np.all(_outward(rec.vertices, rec.faces) == _outward(g.vertices, g.faces)[0])


def test_points_outside_the_flattening_are_extrapolated():
    g, seg = _strip_segment()
    # beyond the top edge the strip continues upwards (barycentric extrapolation)
    p = lift(seg.flattening, g, np.array([[0.1, H + 0.05], [0.1, H / 2]]))
    assert p[0, 1] == pytest.approx(H + 0.05, abs=1e-9)
    assert np.hypot(p[1, 0], p[1, 2]) == pytest.approx(R, abs=1e-3)


def test_a_misplaced_panel_has_a_larger_error():
    g, seg = _strip_segment()
    good = reconstruct_garment(g, [seg], [_exact_panel()], "A")
    bad_panel = _exact_panel()
    bad_panel.placement_a = Placement(False, 0.0, (0.1, 0.0))
    bad = reconstruct_garment(g, {0: seg}, [bad_panel], "A")
    assert reconstruction_error(g, bad, 20000) > 10 * reconstruction_error(g, good, 20000)


def test_fitted_panel_rebuilds_two_bent_strips():
    """Two strips of different cylinders with the same unrolled shape: one fitted panel
    rebuilds both (fit -> placement -> reconstruction -> measures)."""
    from engine.measures.metrics import compute_metrics
    from engine.model import Design, Settings
    from engine.panels import fit_panel

    ga, uva = cylinder_strip(0.2, 1.5, 0.5, nx=20, ny=8, name="a")
    gb, uvb = cylinder_strip(0.3, 1.0, 0.5, nx=20, ny=8, name="b")
    sa = make_segment(ga, np.arange(ga.n_faces), np.zeros(ga.n_faces, np.int64), uva, 0, "A", (0,))
    sb = make_segment(gb, np.arange(gb.n_faces), np.zeros(gb.n_faces, np.int64), uvb, 0, "B", (0,))
    panel = fit_panel(sa, sb, Settings(fit_iterations=100, fit_restarts=0))
    design = Design(ga, gb, segments_a=[sa], segments_b=[sb], panels=[panel])
    m = compute_metrics(design, samples=20000)
    assert m["R_A"] > 0.995
    assert m["E_rec"] < 1e-3
    assert m["D_p"] == pytest.approx(1.0, abs=0.01)


def test_folded_excess_stays_on_the_region():
    g, seg = _strip_segment()
    big = _exact_panel()
    big.corners = np.array([[-0.05, -0.05], [R * ANGLE + 0.05, -0.05], [R * ANGLE + 0.05, H + 0.05], [-0.05, H + 0.05]])
    spread = reconstruct_garment(g, [seg], [big], "A")
    folded = reconstruct_garment(g, [seg], [big], "A", fold_excess=True)
    assert spread.area() > 1.3 * g.area()
    assert folded.area() == pytest.approx(g.area(), rel=2e-3)
    assert reconstruction_error(g, folded, 20000) < 1e-3 < reconstruction_error(g, spread, 20000)

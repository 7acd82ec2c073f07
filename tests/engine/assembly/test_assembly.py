"""Assembly plans on a flat sheet cut in two, whose regions are exact rectangles: the
sewing lines, seams, junctions, notches and the 3D meeting check have known answers."""

import numpy as np
import pytest
from shapely.geometry import LineString, Polygon

from engine.assembly.plan import assembly_plan
from engine.geometry.polyline import arc_lengths, point_at
from engine.assembly.sewing.meet import to_garment
from assembly_fixtures import H, W, _design


@pytest.mark.parametrize("side", ["A", "B"])
def test_exact_regions_give_sewing_lines_on_the_outline_and_no_mismatch(side):
    design = _design()
    plan = assembly_plan(design, side)
    assert plan.garment == side and plan.regions == {0: 0, 1: 1}
    for p in design.panels:
        line = plan.line(p.id)
        outline = LineString(np.vstack([p.corners, p.corners[:1]]))
        assert max(outline.distance(Polygon(line.points).exterior.interpolate(t, normalized=True))
                   for t in np.linspace(0, 1, 50)) < 1e-9
        assert arc_lengths(line.points)[-1] == pytest.approx(2 * (W / 2 + H))
        assert np.all(line.off < 1e-9)
    assert len(plan.seams) == 1  # the hem, sides and top are free edges, not seams
    seam = plan.seams[0]
    assert seam.label == f"{side}1"
    assert seam.length_3d == pytest.approx(H)
    assert seam.length_first == pytest.approx(H) and seam.length_second == pytest.approx(H)
    assert seam.mismatch == pytest.approx(0.0, abs=1e-9) and plan.worst_mismatch == pytest.approx(0.0, abs=1e-9)
    assert seam.gap == pytest.approx(0.0, abs=1e-9) and seam.meet_3d == pytest.approx(0.0, abs=1e-6)
    # the seam ends where the cut meets the hem and the top: two named junctions
    assert seam.ends[0] != seam.ends[1] and set(seam.ends) == set(plan.junctions)
    assert all(plan.junctions[j] == [0, 1] for j in seam.ends)


@pytest.mark.parametrize("side", ["A", "B"])
def test_notches_sit_at_equal_arc_length_and_meet_on_the_garment(side):
    design = _design()
    plan = assembly_plan(design, side)
    seam = plan.seams[0]
    segs = design.segments_a if side == "A" else design.segments_b
    by_panel = {}
    for n in plan.notches:
        assert n.label == seam.label
        by_panel.setdefault(n.panel, []).append(n)
    assert set(by_panel) == {0, 1}
    # both ends and every 10 cm along the 60 cm seam
    assert [len(v) for v in by_panel.values()] == [7, 7]
    assert sum(n.end for n in by_panel[0]) == 2
    pts = {}
    for pid, notches in by_panel.items():
        p = design.panels[pid]
        placement = p.placement_a if side == "A" else p.placement_b
        xy = np.array([point_at(plan.line(pid).points, n.position)[0] for n in notches])
        pts[pid] = to_garment(xy, placement, segs[pid], design.garment_a.vertices)
    # the k-th notch of one side lands on the garment where the k-th of the other does
    assert np.allclose(pts[0], pts[1], atol=1e-9)
    steps = np.linalg.norm(np.diff(pts[0], axis=0), axis=1)
    assert np.allclose(steps, 0.1)


def test_a_short_panel_shows_as_mismatch_gap_and_a_seam_that_does_not_meet():
    design = _design(height_right=0.5)
    design.settings.seam_extension = 0.0  # the paper's simple panels: no piece reaches further
    plan = assembly_plan(design, "A")
    seam = plan.seams[0]
    assert seam.length_first == pytest.approx(H)
    # the right piece reaches half the 1 cm allowance past its 50 cm edge, then its line
    # cuts across to the seam: shorter than the left one's 60 cm by about 4.6 cm
    assert 0.5 < seam.length_second < 0.56
    assert seam.mismatch > 0.05 and plan.worst_mismatch == pytest.approx(seam.mismatch)
    # the garment's line is 9.5 cm beyond the top of the line, more where the seam end moved
    assert 0.095 - 1e-3 < seam.gap < 0.12
    assert seam.meet_3d > 0.05


def test_an_extension_lets_the_short_panel_reach_the_seam_line_and_the_cut_line_follows():
    from engine.export import ExportOptions
    from engine.export.pieces import piece_drawings

    design = _design(height_right=0.5)
    design.settings.seam_extension = 0.1  # 10 cm: past the 5 cm the region pokes out
    design.assembly = {g: assembly_plan(design, g) for g in ("A", "B")}
    seam = design.assembly["A"].seams[0]
    assert seam.length_second == pytest.approx(H) and seam.mismatch == pytest.approx(0.0, abs=1e-9)
    assert seam.gap == pytest.approx(0.0, abs=1e-9) and seam.meet_3d == pytest.approx(0.0, abs=1e-6)
    right = [p for p in piece_drawings(design, ExportOptions()) if p.panel_id == 1][0]
    # the cut line bulges to keep half the 1 cm allowance beyond both garments' lines
    for line in right.lines.values():
        assert Polygon(line).buffer(4.7).difference(Polygon(right.cut)).area < 1e-3  # to 0.3 mm: simplified
    # garment A needs 10 cm more at the top of the 50 cm piece, B (it is upside down there)
    # 10 cm more at the bottom; half the allowance beyond each
    assert np.ptp(right.cut[:, 1]) == pytest.approx(500 + 2 * 100 + 2 * 5, abs=0.5)

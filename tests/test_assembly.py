import numpy as np
import pytest

from engine.assembly import assembly_plan, boundary_arclength, panel_stretch
from engine.model import Design, Panel, Placement
from test_panels_meshes import split_sheet

W, H = 0.4, 0.6
HALF = np.array([[0, 0], [W / 2, 0], [W / 2, H], [0, H]])


def _design(height_right=H):
    g, uv, face_patch, segs = split_sheet(W, H)
    segs_b = [type(s)(s.id, "B", s.patches, s.flattening) for s in segs]
    right = HALF.copy()
    right[2:, 1] = height_right
    left_panel = Panel(0, "1", HALF.copy(), 0, 0, Placement(False, 0.0, (0.0, 0.0)),
                       Placement(True, 0.0, (W / 2, 0.0)))  # face down in garment B
    right_panel = Panel(1, "2", right, 1, 1, Placement(False, 0.0, (W / 2, 0.0)),
                        Placement(False, np.pi, (W, height_right)))  # upside down in B
    return Design(g, g, segments_a=segs, segments_b=segs_b, panels=[left_panel, right_panel])


def _same_arc(got, want, perimeter=2 * (W / 2 + H)):
    d = (np.asarray(got) - np.asarray(want) + perimeter / 2) % perimeter - perimeter / 2
    return np.allclose(d, 0.0, atol=1e-9)


def test_arclength_projection():
    s = boundary_arclength(HALF, np.array([[0.1, -0.01], [0.21, 0.3], [0.0, 0.6]]))
    assert np.allclose(s, [0.1, 0.5, 1.0])
    st, length = panel_stretch(HALF, np.array([[0.2, 0.0], [0.2, 0.3], [0.2, 0.6]]), 5)
    assert (st.panel, st.start, st.end, length) == (5, pytest.approx(0.2), pytest.approx(0.8), pytest.approx(0.6))
    back, length = panel_stretch(HALF, np.array([[0.2, 0.6], [0.2, 0.0]]), 5)
    assert back.start == pytest.approx(0.2) and length == pytest.approx(0.6)


@pytest.mark.parametrize("side", ["A", "B"])
def test_seam_of_a_split_sheet_has_the_3d_length_on_both_panels(side):
    plan = assembly_plan(_design(), side)
    assert plan.garment == side and plan.regions == {0: 0, 1: 1}
    assert len(plan.seams) == 1  # the hem, sides and top are free edges, not seams
    seam = plan.seams[0]
    assert seam.label == f"{side}1"
    assert seam.length_3d == pytest.approx(H)
    assert seam.length_first == pytest.approx(H) and seam.length_second == pytest.approx(H)
    assert seam.mismatch == pytest.approx(0.0, abs=1e-9) and plan.worst_mismatch == pytest.approx(0.0, abs=1e-9)
    # the seam is the panels' inner edges: x = W/2 of the left piece, x = 0 of the right
    # one, except where garment B has them turned over
    inner_left, inner_right = (0.2, 0.8), (1.0, 0.0)  # perimeter 1.6: the right one wraps
    first = (seam.first.start, seam.first.end)
    second = (seam.second.start, seam.second.end)
    if side == "B":
        inner_left, inner_right = inner_right, inner_left
    assert _same_arc(first, inner_left) and _same_arc(second, inner_right)
    assert len(plan.notches) == 4 and {n.label for n in plan.notches} == {seam.label}
    assert {n.panel for n in plan.notches} == {0, 1}


def test_mismatch_is_reported():
    plan = assembly_plan(_design(height_right=0.5), "A")
    seam = plan.seams[0]
    assert seam.length_second == pytest.approx(0.5)
    assert seam.mismatch == pytest.approx(0.1 / 0.6)
    assert plan.worst_mismatch == pytest.approx(seam.mismatch)

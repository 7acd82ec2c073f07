"""Which seams stay sewn, the connectors on the others, and the steps from A to B: on the
flat sheet cut in two (assembly_fixtures._design) sewn the same way in both garments
(permanent) and turned over in B (switching), and on the seven-panel skirt / crop top
whose plans are built by hand (export_fixtures.make_design: one seam shared, the rest
different)."""

import dataclasses

import numpy as np
import pytest

from engine.assembly.reconfiguration.classify import FINISHED, HEM, PERMANENT, SWITCHING
from engine.assembly.reconfiguration.connectors import (
    DEFAULT_TABLE, HOOK, SNAP_TAPE, SNAPS, ZIPPER, ConnectorTable, bill_of_materials, choose, offsets)
from engine.assembly.reconfiguration.geometry import line_points
from engine.assembly.reconfiguration.measures import plan_measures
from engine.assembly.reconfiguration.plan import reconfiguration_plan
from engine.assembly.reconfiguration.steps import CLOSE, OPEN, closed_set, replay
from engine.geometry.polyline import arc_lengths
from engine.assembly.sewing.meet import to_garment
from assembly_fixtures import H, W, _design, _sheet_same_in_both, _sheet_slid, _sheet_switching
from export_fixtures import make_design


CASES = {"same": _sheet_same_in_both, "switching": _sheet_switching, "seven panels": make_design,
         "slid": lambda: _sheet_slid(0.2, 0.2)}


def test_the_same_seam_in_both_garments_is_permanent_and_needs_nothing():
    d = _sheet_same_in_both()
    plan = reconfiguration_plan(d)
    assert plan.classes.seams[("A", "A1")].kind == PERMANENT and plan.classes.partner("A", "A1") == "B1"
    assert plan.classes.partner("B", "B1") == "A1"
    assert plan.connectors == [] and plan.a_to_b == [] and plan.b_to_a == []
    m = plan_measures(plan)
    assert m["permanent_share"] == pytest.approx(1.0) and m["connector_count"] == 0
    # each panel: one 60 cm long edge sewn for good, the rest hem
    for pid in (0, 1):
        kinds = {}
        for b in plan.classes.boundary:
            if b.panel == pid:
                kinds[b.kind] = kinds.get(b.kind, 0.0) + b.length
        assert kinds[PERMANENT] == pytest.approx(H, abs=0.006)
        assert kinds[HEM] == pytest.approx(H + W, abs=0.006)


def test_a_seam_moved_to_other_edges_switches_and_leaves_finished_edges():
    d = _sheet_switching()
    plan = reconfiguration_plan(d)
    assert {k: c.kind for k, c in plan.classes.seams.items()} == {("A", "A1"): SWITCHING, ("B", "B1"): SWITCHING}
    assert [(c.seam, c.of_seam) for c in plan.connectors] == [("A1", "A1"), ("B1", "B1")]
    # a straight 60 cm seam in each garment: one 60 cm separating zipper each
    assert [(c.garment, c.seam, c.type, c.stock) for c in plan.connectors] == [
        ("A", "A1", ZIPPER, 0.60), ("B", "B1", ZIPPER, 0.60)]
    assert all(c.length == pytest.approx(H) for c in plan.connectors)
    # each panel's two long edges are sewn in one garment and free in the other
    for pid in (0, 1):
        fin = sum(b.length for b in plan.classes.boundary if b.panel == pid and b.kind == FINISHED)
        assert fin == pytest.approx(2 * H, abs=0.011)
    assert plan_measures(plan)["permanent_share"] == 0.0


def test_the_seven_panels_share_one_seam_and_switch_the_rest():
    from engine.assembly.reconfiguration.measures import neighbours_kept

    # A and B sew 17 different pairs of panels, 5 of them in both (1-3, 2-4, 5-6, 6-7, 5-7),
    # but only 2-4 along the same edges
    assert neighbours_kept(make_design()) == pytest.approx(5 / 17)
    plan = reconfiguration_plan(make_design())
    kinds = {k: c.kind for k, c in plan.classes.seams.items()}
    # A3 and B2 both sew 2 edge b to 4 edge d
    assert [k for k, v in kinds.items() if v == PERMANENT] == [("A", "A3"), ("B", "B2")]
    assert plan.classes.partner("A", "A3") == "B2"
    assert len(plan.connectors) == 20 and all(c.type == ZIPPER for c in plan.connectors)


@pytest.mark.parametrize("case", sorted(CASES))
def test_every_seam_and_every_bit_of_every_outline_is_classified(case):
    d = CASES[case]()
    plan = reconfiguration_plan(d)
    assert set(plan.classes.seams) == {(g, s.label) for g in ("A", "B") for s in d.assembly[g].seams}
    for p in d.panels:
        mine = [b for b in plan.classes.boundary if b.panel == p.id]
        assert all(b.kind in (PERMANENT, SWITCHING, FINISHED, HEM) for b in mine)
        assert sum(b.length for b in mine) == pytest.approx(arc_lengths(np.asarray(p.corners))[-1])
    # a switching seam (or switching piece of one) has a connector, a permanent one has none
    with_conn = {(c.garment, c.seam) for c in plan.connectors}
    assert with_conn == {(g, pc.label) for g in ("A", "B") for pc in plan.classes.pieces(g) if pc.kind == SWITCHING}
    assert {(g, c.label) for (g, _), c in plan.classes.seams.items() if c.kind == SWITCHING} <= with_conn


@pytest.mark.parametrize("case", sorted(CASES))
def test_connector_halves_sit_at_equal_arc_length_on_both_sides(case):
    d = CASES[case]()
    plan = reconfiguration_plan(d)
    panels = {p.id: p for p in d.panels}
    for c in plan.connectors:
        # the piece of its seam the connector is on (the whole seam unless part is permanent)
        seam = next(pc.seam for pc in plan.classes.seams[(c.garment, c.of_seam)].pieces if pc.label == c.seam)
        expect = offsets(c.type, c.length, c.count)
        for half, st in zip(c.halves, (seam.first, seam.second)):
            per = arc_lengths(line_points(d, d.assembly[c.garment], panels[half.panel]))[-1]
            along = ((half.positions - half.start) * half.direction) % per
            along[np.isclose(along, per)] = 0.0
            assert np.allclose(along, expect, atol=1e-9)
            # every mark lies on the seam's own stretch of that side
            inside = (half.positions - st.start) % per
            span = (st.end - st.start) % per or per
            assert np.all(inside <= span + 1e-9)
        assert {h.part for h in c.halves} in ({"pin", "box"}, {"stud", "socket"}, {"hook", "eye"})


@pytest.mark.parametrize("case", ["same", "switching"])
def test_matching_halves_meet_on_the_garment(case):
    """On the sheet the lines are real: each mark of one half, put back on the garment,
    lands where the matching mark of the other half does."""
    d = CASES[case]()
    plan = reconfiguration_plan(d)
    from engine.geometry.polyline import point_at

    for c in plan.connectors:
        segs = d.segments_a if c.garment == "A" else d.segments_b
        pts = []
        for half in c.halves:
            p = next(q for q in d.panels if q.id == half.panel)
            placement = p.placement_a if c.garment == "A" else p.placement_b
            xy = np.array([point_at(d.assembly[c.garment].line(p.id).points, s)[0] for s in half.positions])
            pts.append(to_garment(xy, placement, segs[p.seg_a if c.garment == "A" else p.seg_b], d.garment_a.vertices))
        assert np.allclose(pts[0], pts[1], atol=1e-6)


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_bill_of_materials_adds_up_to_the_placements(case):
    plan = reconfiguration_plan(CASES[case]())
    bill = plan.bill
    assert sum(row["connectors"] for row in bill.values()) == len(plan.connectors)
    for kind, row in bill.items():
        mine = [c for c in plan.connectors if c.type == kind]
        assert row["connectors"] == len(mine)
        assert row["length"] == pytest.approx(sum(c.length for c in mine))
        assert row["pieces"] == sum(c.count for c in mine)
        if kind == ZIPPER:
            assert sum(row["buy"].values()) == len(mine)
            for c in mine:  # the shortest stock zipper that is long enough
                assert c.stock >= c.length - 1e-9
                assert all(s < c.length - 1e-9 for s in DEFAULT_TABLE.zipper_stock if s < c.stock)
        elif kind == SNAP_TAPE:
            assert row["buy"]["tape m"] == pytest.approx(sum(c.stock for c in mine))
            assert all(c.stock >= c.length for c in mine)
        else:
            assert row["buy"]["pairs"] == sum(c.count for c in mine)
        for c in mine:
            assert all(len(h.positions) == (2 if kind == ZIPPER else c.count) for h in c.halves)


@pytest.mark.parametrize("case", sorted(CASES))
def test_replaying_the_steps_turns_garment_a_into_garment_b_and_back(case):
    plan = reconfiguration_plan(CASES[case]())
    in_a, in_b = closed_set(plan.classes, "A"), closed_set(plan.classes, "B")
    assert replay(in_a, plan.a_to_b, plan.connectors) == in_b
    assert replay(in_b, plan.b_to_a, plan.connectors) == in_a
    assert [s.action for s in plan.a_to_b] == sorted((s.action for s in plan.a_to_b), key=lambda a: a != OPEN)
    assert sum(s.action == OPEN for s in plan.a_to_b) == sum(c.garment == "A" for c in plan.connectors)
    assert sum(s.action == CLOSE for s in plan.a_to_b) == sum(c.garment == "B" for c in plan.connectors)
    assert plan_measures(plan)["steps_a_to_b"] == len(plan.a_to_b)


def test_a_replay_refuses_to_open_a_permanent_seam():
    plan = reconfiguration_plan(make_design())
    bad = [dataclasses.replace(plan.a_to_b[0], seam="A3")]
    with pytest.raises(ValueError, match="sewn"):
        replay(closed_set(plan.classes, "A"), bad, plan.connectors)


def test_the_table_decides_the_connector_and_another_table_changes_it():
    assert choose(0.58, 0.0) == (ZIPPER, 0.60, 1)
    assert choose(0.61, 0.0)[:2] == (ZIPPER, 0.70)
    assert choose(0.58, 0.2)[0] == SNAPS  # curved: sewn-on snaps
    kind, stock, count = choose(0.10, 0.0)  # short and straight: snap tape by the 10 cm
    assert kind == SNAP_TAPE and stock == pytest.approx(0.10) and count == 3
    assert choose(0.02, 0.0)[0] == HOOK
    assert choose(0.95, 0.0)[0] == SNAPS  # longer than any stock zipper
    short_stock = ConnectorTable(zipper_stock=(0.20, 0.30, 0.40, 0.50))
    assert choose(0.58, 0.0, short_stock)[0] == SNAPS
    # the sheet's straight 60 cm seams take snap tape (4 cm pitch) when zippers must be longer
    d = _sheet_switching()
    strict = reconfiguration_plan(d, ConnectorTable(zipper_min=0.7))
    assert {c.type for c in strict.connectors} == {SNAP_TAPE}
    assert strict.connectors[0].count == int(np.ceil((H - 0.02) / 0.04)) + 1
    bill = bill_of_materials(strict.connectors)[SNAP_TAPE]
    assert bill["pieces"] == 2 * strict.connectors[0].count and bill["buy"]["tape m"] == pytest.approx(1.2)


def test_evaluate_puts_the_figures_in_report_json():
    import json

    from engine.pipeline import evaluate
    from engine.measures.report import design_report

    rec = design_report(evaluate(_design()))["metrics"]["reconfiguration"]
    rec = json.loads(json.dumps(rec))  # plain JSON, as report.json holds it
    assert rec["permanent_share"] == 0.0 and rec["connector_count"] == 2 and rec["steps_a_to_b"] == 2
    assert rec["connectors"]["separating zipper"]["buy"] == {"60 cm": 2}
    assert rec["connector_length"] == pytest.approx(2 * H)
    assert rec["neighbours_kept"] == 1.0  # the two panels are sewn together in both, on other edges
    # the sheet's outline: both long edges of both panels finished for a connector, the rest hem
    assert rec["boundary"]["finished"] == pytest.approx(4 * H, abs=0.02)
    assert sum(rec["boundary"].values()) == pytest.approx(2 * 2 * (W / 2 + H))


def test_a_seam_slid_along_both_panels_is_sewn_once_where_the_partners_coincide():
    """Both panels sit 20 cm higher on their regions in B: B sews the same points of the
    two panels together over 40 cm of A's 60 cm seam. That part is sewn once; connectors
    go on the rest only, and the parts of each seam tile it."""
    from engine.assembly.reconfiguration.classify import PARTIAL
    from engine.assembly.reconfiguration.common import sides_at

    d = _sheet_slid(0.2, 0.2)
    plan = reconfiguration_plan(d)
    a, b = plan.classes.seams[("A", "A1")], plan.classes.seams[("B", "B1")]
    assert a.kind == PARTIAL and b.kind == PARTIAL and a.partner == "B1" and b.partner == "A1"
    assert a.permanent_length == pytest.approx(H - 0.2, abs=0.01)
    pa = next(pc for pc in a.pieces if pc.kind == PERMANENT)
    pb = next(pc for pc in b.pieces if pc.kind == PERMANENT)
    assert (pa.label, pa.partner, pb.label, pb.partner) == ("A1", "B1", "B1", "A1")
    # on both panels, each point of the permanent part and its partner are where B has them
    f = np.linspace(0.0, 1.0, 41)
    for panel in (0, 1):
        pts_a, partners_a = sides_at(d, pa.seam, panel, f)
        pts_b, partners_b = sides_at(d, pb.seam, panel, f)
        assert np.linalg.norm(pts_a - pts_b, axis=1).max() < 0.015
        assert np.linalg.norm(partners_a - partners_b, axis=1).max() < 0.015
    for c in (a, b):  # the pieces tile the seam
        seam = next(s for s in d.assembly[c.garment].seams if s.label == c.label)
        assert sum(pc.seam.length_first for pc in c.pieces) == pytest.approx(seam.length_first)
        assert sum(pc.seam.length_second for pc in c.pieces) == pytest.approx(seam.length_second)
    # a connector on each switching piece, none on the permanent parts
    assert sorted((c.seam, c.of_seam) for c in plan.connectors) == [("A1.1", "A1"), ("B1.1", "B1")]
    assert plan.connectors[0].length == pytest.approx(0.2, abs=0.01)
    m = plan_measures(plan)
    assert m["partial_seams"] == 1 and m["permanent_seams"] == 0
    assert m["permanent_share"] == pytest.approx((a.permanent_length + b.permanent_length) / (a.length + b.length))
    # where both garments sew the panels the same way, the outline is permanent
    perm = sum(x.length for x in plan.classes.boundary if x.kind == PERMANENT)
    assert perm == pytest.approx(2 * (H - 0.2), abs=0.03)


def test_a_seam_slid_on_one_panel_only_is_not_permanent():
    """Only the left panel sits 10 cm higher in B: both garments sew the same edges of the
    same two panels, and on each panel most of A's stretch lies on B's, but each point is
    sewn to a point 10 cm away from its partner in A: nothing is the same sewing."""
    from engine.geometry.polyline import distance_to_polyline
    from engine.assembly.reconfiguration.common import sides_at

    d = _sheet_slid(0.1, 0.0)
    f = np.linspace(0.0, 1.0, 61)
    sa, sb = d.assembly["A"].seams[0], d.assembly["B"].seams[0]
    for panel in (0, 1):
        on = distance_to_polyline(sides_at(d, sa, panel, f)[0], sides_at(d, sb, panel, f)[0]) < 0.015
        assert on.mean() > 0.8
    plan = reconfiguration_plan(d)
    assert {k: c.kind for k, c in plan.classes.seams.items()} == {("A", "A1"): SWITCHING, ("B", "B1"): SWITCHING}
    assert len(plan.connectors) == 2 and plan_measures(plan)["permanent_share"] == 0.0

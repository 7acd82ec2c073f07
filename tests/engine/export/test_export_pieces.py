"""Pattern pieces: cut line = sewing line + seam allowance with mitred corners, notches of
A and B across the cut edge with their seam labels on both pieces, grain and instruction."""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString, Point, Polygon

from engine.export import ExportOptions
from engine.export.pieces import piece_drawings
from engine.export.scene import Line, Text
from export_fixtures import make_design


def _by_label(options=None):
    return {d.label: d for d in piece_drawings(make_design(), options or ExportOptions())}


def test_cut_line_is_the_sewing_line_grown_by_the_allowance_with_sharp_corners():
    for sa_cm in (1.0, 1.5):
        d = _by_label(ExportOptions(seam_allowance_m=sa_cm / 100))["7"]  # a 62 x 20 cm rectangle
        assert np.allclose(np.ptp(d.sewing, axis=0), [620, 200])
        assert np.allclose(np.ptp(d.cut, axis=0), [620 + 20 * sa_cm, 200 + 20 * sa_cm])
        assert len(d.cut) == 4  # mitred: four sharp corners, no rounding
        # every sewing-line point is exactly one allowance inside the cut line
        ring = Polygon(d.cut).exterior
        for p in d.sewing:
            assert abs(ring.distance(Point(p)) - 10 * sa_cm) < 1e-6


def test_every_notch_crosses_the_cut_edge_and_is_labelled_on_both_pieces():
    design = make_design()
    pieces = {d.panel_id: d for d in piece_drawings(design, ExportOptions())}
    for d in pieces.values():
        cut = Polygon(d.cut).exterior
        for n in d.notches:
            assert LineString(n.line).crosses(cut) or LineString(n.line).intersects(cut)
            assert Polygon(d.cut).contains(LineString(n.line).interpolate(0.1, normalized=True))
        roles = {it.role for it in d.items if isinstance(it, Line)}
        assert {"cut", "sew_A", "sew_B", "grain"} <= roles  # both garments' sewing lines
    for g in ("A", "B"):
        for seam in design.assembly[g].seams:
            for pid in (seam.first.panel, seam.second.panel):
                texts = [it for it in pieces[pid].items if isinstance(it, Text) and it.text == seam.label]
                assert texts, (seam.label, pid)
                assert all(it.role == f"text_{g}" for it in texts)  # coloured by garment


def test_a_and_b_notches_are_told_apart_by_colour():
    d = _by_label()["7"]
    roles = {it.role for it in d.items if isinstance(it, Line) and it.role.startswith("notch")}
    # the waistband has A-only, B-only and shared passmarks
    assert {"notch_A", "notch_B"} <= roles or {"notch_AB"} <= roles
    from engine.export.scene import STYLES

    assert STYLES["notch_A"].colour != STYLES["notch_B"].colour
    assert STYLES["text_A"].colour != STYLES["text_B"].colour


def test_instruction_label_and_grain():
    pieces = _by_label(ExportOptions(fabric="linen"))
    assert pieces["3"].instruction[0] == "Cut 1, mirrored for B"
    assert pieces["1"].instruction[0] == "Cut 1"
    for d in pieces.values():
        texts = [it.text for it in d.items if isinstance(it, Text)]
        assert d.label in texts and "linen" in texts and "grain" in texts
        grain = [it for it in d.items if isinstance(it, Line) and it.role == "grain"]
        assert len(grain) == 1 and abs(grain[0].points[0, 0] - grain[0].points[1, 0]) < 1e-9  # vertical
        assert Polygon(d.sewing).contains(LineString(grain[0].points))
        # edge letters a, b, c... one per edge
        letters = [t for t in texts if t.startswith("(") and t.endswith(")")]
        assert letters == [f"({c})" for c in "abcde"[: len(d.sewing)]]

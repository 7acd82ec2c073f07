"""Connector placements on the pieces (every format) and the bill of materials on the
assembly sheets, read back from the files: on the sheet cut in two whose 60 cm seam
moves to the panels' other long edges in garment B (one 60 cm zipper per garment), and
on the seven-panel skirt / crop top (export_fixtures)."""

from __future__ import annotations

import re

import ezdxf
import numpy as np
import pytest

from engine.export import ExportOptions, export_design
from engine.export.pieces import piece_drawings
from engine.export.scene import STYLES, Line, Text
from engine.assembly.reconfiguration.plan import reconfiguration_plan
from export_fixtures import make_design
from export_pdfcheck import PT_PER_MM, page_paths, read
from assembly_fixtures import H, _sheet_switching

STOP_MM = 10.0  # a stop mark: 8 mm into the piece and 2 mm out


def _stop_pairs(segments, length_mm, tol=0.3):
    """Pairs of stop marks ((2, 2) mm each) whose on-line points lie ``length_mm`` apart."""
    on_line = [s[0] + (s[1] - s[0]) * 2.0 / STOP_MM for s in segments]
    return [(i, j) for i in range(len(on_line)) for j in range(i + 1, len(on_line))
            if abs(np.linalg.norm(on_line[i] - on_line[j]) - length_mm) < tol]


def test_each_piece_carries_its_zipper_halves_with_stops_at_the_seam_length():
    d = _sheet_switching()
    for piece in piece_drawings(d, ExportOptions()):
        for g in ("A", "B"):
            stops = [it.points for it in piece.items if isinstance(it, Line) and it.role == f"stop_{g}"]
            assert len(stops) == 2
            assert all(abs(np.linalg.norm(s[1] - s[0]) - STOP_MM) < 1e-6 for s in stops)
            assert _stop_pairs(stops, H * 1000) == [(0, 1)]
            tape = [it.points for it in piece.items if isinstance(it, Line) and it.role == f"zip_{g}"]
            assert len(tape) == 1
            assert np.linalg.norm(np.diff(tape[0], axis=0), axis=1).sum() == pytest.approx(H * 1000, abs=0.5)
            labels = [it.text for it in piece.items if isinstance(it, Text) and it.role == f"conn_{g}"]
            assert len(labels) == 1 and re.fullmatch(rf"ZIP {g}1 60 cm (pin|box)", labels[0])
    assert all(STYLES[f"{r}_{g}"].layer == "8" for r in ("zip", "stop", "snap", "conn") for g in "AB")


def test_the_dxf_names_every_connector_on_the_internal_line_layer(tmp_path):
    d = _sheet_switching()
    path = tmp_path / "p.dxf"
    export_design(d, "dxf", path, ExportOptions())
    doc = ezdxf.readfile(path)
    for p in d.panels:
        blk = doc.blocks[p.label]
        texts = [e.dxf.text for e in blk if e.dxf.layer == "8" and e.dxftype() == "TEXT"]
        assert sorted(t.split()[1] for t in texts) == ["A1", "B1"]
        stops = [np.array([tuple(e.dxf.start)[:2], tuple(e.dxf.end)[:2]]) for e in blk
                 if e.dxf.layer == "8" and e.dxftype() == "LINE"
                 and abs(np.linalg.norm(np.subtract(e.dxf.end, e.dxf.start)) - STOP_MM) < 1e-6]
        assert len(stops) == 4 and len(_stop_pairs(stops, H * 1000)) == 2


def test_the_pdf_sheet_prints_the_zipper_stops_at_true_scale(tmp_path):
    path = tmp_path / "s.pdf"
    export_design(_sheet_switching(), "pdf-sheet", path, ExportOptions())
    page = read(path).pages[0]
    stops = [pts / PT_PER_MM for pts, closed, op in page_paths(page)
             if len(pts) == 2 and not closed and abs(np.linalg.norm(pts[1] - pts[0]) / PT_PER_MM - STOP_MM) < 0.05]
    # two pieces, each with A's and B's zipper: eight stops, four 600 mm apart on the page
    assert len(stops) == 8
    assert len(_stop_pairs(stops, H * 1000, tol=0.2)) == 4


def test_snaps_are_drawn_one_circle_each_at_the_pitch():
    from engine.assembly.reconfiguration.connectors import SNAP_TAPE, ConnectorTable
    import engine.export.connector_marks as marks

    d = _sheet_switching()
    plan = reconfiguration_plan(d, ConnectorTable(zipper_min=0.7))  # no zippers: snap tape
    conn = plan.connectors[0]
    assert conn.type == SNAP_TAPE
    from engine.export.pieces import sewing_lines_mm

    panel = next(p for p in d.panels if p.id == conn.halves[0].panel)
    items = marks.connector_items(panel, d, sewing_lines_mm(panel, d), plan)
    circles = [it.points.mean(axis=0) for it in items if isinstance(it, Line) and it.closed and it.role == "snap_A"]
    assert len(circles) == conn.count
    steps = np.linalg.norm(np.diff(np.array(circles), axis=0), axis=1)
    assert np.allclose(steps, steps[0], atol=0.05) and steps[0] <= 40.0 + 1e-6


def test_the_assembly_sheets_carry_a_bill_of_materials_that_adds_up(tmp_path):
    d = make_design()
    path = tmp_path / "a.pdf"
    result = export_design(d, "assembly", path, ExportOptions())
    plan = reconfiguration_plan(d)
    assert result.details["connectors"] == len(plan.connectors) == 20
    text = "\n".join(p.extract_text() for p in read(path).pages)
    assert "Connectors - bill of materials" in text
    zips = {int(cm): int(n) for cm, n in re.findall(r"separating zipper, (\d+) cm\s+(\d+)", text)}
    assert sum(zips.values()) == 20
    assert zips == {round(c.stock * 100): sum(1 for o in plan.connectors if o.stock == c.stock)
                    for c in plan.connectors}
    for c in plan.connectors:
        assert re.search(rf"^{c.seam}: ", text, re.M)


def test_the_tiled_cover_says_which_connectors_to_buy(tmp_path):
    path = tmp_path / "t.pdf"
    export_design(make_design(), "pdf-tiled", path, ExportOptions())
    cover = " ".join(read(path).pages[0].extract_text().split())
    assert "Connectors to buy:" in cover
    counts = {int(cm): int(n) for cm, n in re.findall(r"separating zipper, (\d+) cm x (\d+)", cover)}
    assert counts == {20: 6, 30: 4, 35: 4, 60: 6} and sum(counts.values()) == 20


def test_rasterised_the_zipper_tape_lies_at_true_scale(tmp_path):
    """At 50 dpi on the printed sheet: garment B's zipper tape edge (orange, dashed) runs
    15 mm inside B's sewing line (orange, dotted), as long as the 60 cm seam."""
    import subprocess

    from PIL import Image

    from engine.export.connector_marks import TAPE_MM
    from engine.export.scene import COLOUR_B
    from export_pdfcheck import need_pdftoppm

    path = tmp_path / "s.pdf"
    export_design(_sheet_switching(), "pdf-sheet", path, ExportOptions())
    dpi = 50
    subprocess.run([need_pdftoppm(), "-r", str(dpi), "-png", "-singlefile", str(path), str(tmp_path / "r")],
                   check=True, capture_output=True)
    img = np.asarray(Image.open(tmp_path / "r.png").convert("RGB")).astype(int)
    orange = np.abs(img - np.array(COLOUR_B) * 255).max(axis=-1) <= 60
    px_mm = 25.4 / dpi
    seam_px = H * 1000 / px_mm
    cols = np.flatnonzero(orange.sum(axis=0) > 0.3 * seam_px)  # long vertical orange lines
    bands = np.split(cols, np.flatnonzero(np.diff(cols) > 2) + 1)
    centres = [b.mean() * px_mm for b in bands]
    # on each piece one B line runs beside its tape edge: pairs of bands 15 mm apart
    apart = [(i, j) for i in range(len(bands)) for j in range(i + 1, len(bands))
             if abs(abs(centres[j] - centres[i]) - (TAPE_MM + 3.0)) < 1.0]
    assert len(apart) == 2
    for i, j in apart:
        for b in (bands[i], bands[j]):
            rows = np.flatnonzero(orange[:, b].any(axis=1))
            # the tape spans the seam; the sewing line the panel's long edge (the seam too)
            assert abs(np.ptp(rows) * px_mm - H * 1000) < 3.0

"""SVG at real size, DXF in the AAMA layers (read back with ezdxf), the one-sheet PDF."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest

from engine.errors import ReconfigError
from engine.export import ExportOptions, export_design
from export_fixtures import make_design, make_small_design
from export_pdfcheck import page_size_mm, read, squares

NS = {"s": "http://www.w3.org/2000/svg"}


def _points(el):
    return np.array([[float(v) for v in p.split(",")] for p in el.get("points").split()])


def test_svg_is_real_size_in_mm(tmp_path):
    path = tmp_path / "p.svg"
    result = export_design(make_design(), "svg", path, ExportOptions())
    root = ET.parse(path).getroot()
    w, h = root.get("width"), root.get("height")
    assert w.endswith("mm") and h.endswith("mm")
    vb = [float(v) for v in root.get("viewBox").split()]
    assert vb[:2] == [0, 0] and abs(vb[2] - float(w[:-2])) < 1e-3 and abs(vb[3] - float(h[:-2])) < 1e-3
    assert abs(vb[2] - result.page_size_mm[0]) < 1e-3
    group = root.find("s:g[@id='piece-7']", NS)
    cut = _points(group.find("s:polygon[@class='cut']", NS))
    sew = _points(group.find("s:polygon[@class='sew_A']", NS))  # the fixture has no regions: lines = outline
    assert np.allclose(np.ptp(cut, axis=0), [640, 220], atol=1e-3)
    assert np.allclose(np.ptp(sew, axis=0), [620, 200], atol=1e-3)
    labels = {g.get("id") for g in root.findall("s:g", NS)}
    assert labels == {f"piece-{i}" for i in range(1, 8)}


def _extent(entities):
    pts = []
    for e in entities:
        if e.dxftype() == "POLYLINE":
            pts += [tuple(v.dxf.location)[:2] for v in e.vertices]
        elif e.dxftype() == "LINE":
            pts += [tuple(e.dxf.start)[:2], tuple(e.dxf.end)[:2]]
    p = np.array(pts)
    return np.ptp(p, axis=0)


@pytest.mark.parametrize("version", ["R12", "R2000"])
def test_dxf_layers_blocks_and_sizes(tmp_path, version):
    path = tmp_path / "p.dxf"
    design = make_design()
    export_design(design, "dxf", path, ExportOptions(dxf_version=version))
    doc = ezdxf.readfile(path)
    assert doc.dxfversion == ("AC1009" if version == "R12" else "AC1015")
    layers = {l.dxf.name for l in doc.layers}
    assert {"1", "4", "7", "8", "14", "15"} <= layers
    blocks = {b.name for b in doc.blocks if not b.name.startswith("*")}
    assert blocks == {p.label for p in design.panels}
    inserts = [e for e in doc.modelspace() if e.dxftype() == "INSERT"]
    assert sorted(e.dxf.name for e in inserts) == sorted(blocks)
    blk = doc.blocks["7"]
    by_layer = lambda name: [e for e in blk if e.dxf.layer == name]
    assert np.allclose(_extent([e for e in by_layer("1")]), [640, 220], atol=1e-6)
    assert np.allclose(_extent([e for e in by_layer("14")]), [620, 200], atol=1e-6)
    grain = by_layer("7")
    assert any(e.dxftype() == "LINE" and abs(e.dxf.start[0] - e.dxf.end[0]) < 1e-9 for e in grain)
    notches = [e for e in by_layer("4") if e.dxftype() == "LINE"]
    assert len(notches) >= 6
    # AAMA notches start on the cut line and run 6 mm into the piece
    from shapely.geometry import Point, Polygon

    cut = Polygon([tuple(v.dxf.location)[:2] for v in by_layer("1")[0].vertices])
    for e in notches:
        ends = [Point(tuple(e.dxf.start)[:2]), Point(tuple(e.dxf.end)[:2])]
        assert min(cut.exterior.distance(p) for p in ends) < 1e-6
        assert all(cut.buffer(1e-6).contains(p) for p in ends)
        assert abs(ends[0].distance(ends[1]) - 6.0) < 0.5
    texts = [e.dxf.text for e in by_layer("15") if e.dxftype() == "TEXT"]
    assert "7" in texts and any(t.startswith("PIECE NAME: 7") for t in texts)
    if version == "R2000":
        assert doc.header["$INSUNITS"] == 4
    else:
        assert any(e.dxftype() == "TEXT" and "UNITS = METRIC" in e.dxf.text for e in doc.modelspace())


def test_pdf_sheet_is_one_large_page_with_a_true_scale_square(tmp_path):
    path = tmp_path / "s.pdf"
    result = export_design(make_design(), "pdf-sheet", path, ExportOptions())
    pages = read(path).pages
    assert len(pages) == 1
    w, h = page_size_mm(pages[0])
    assert (abs(w - 841) < 0.1 and abs(h - 1189) < 0.1) or abs(w - 914) < 0.1 or abs(w - 1067) < 0.1
    assert abs(w - result.page_size_mm[0]) < 0.1 and abs(h - result.page_size_mm[1]) < 0.1
    assert any(abs(a - 100) < 0.1 and abs(b - 100) < 0.1 for a, b in squares(pages[0], 100.0))
    text = pages[0].extract_text()
    for label in map(str, range(1, 8)):
        assert label in text
    # the 64 cm waistband does not fit a 61 cm roll: said, not clipped
    with pytest.raises(ReconfigError, match="do not fit on roll610"):
        export_design(make_design(), "pdf-sheet", tmp_path / "r.pdf", ExportOptions(sheet="roll610"))
    # a few pieces go on A0
    small = export_design(make_small_design((4, 6, 5)), "pdf-sheet", tmp_path / "a0.pdf", ExportOptions())
    assert small.details["sheet"] == "a0"
    page = read(tmp_path / "a0.pdf").pages[0]
    w, h = page_size_mm(page)
    assert abs(w - 841) < 0.1 and abs(h - 1189) < 0.1
    # the pieces sit right under the title; the free room is left at the bottom, to cut off
    from export_pdfcheck import PT_PER_MM, page_paths
    ys = [pts[:, 1] / PT_PER_MM for pts, _, _ in page_paths(page) if len(pts) > 2]
    top, bottom = max(y.max() for y in ys), min(y.min() for y in ys)
    assert top > h - 60.0 and bottom > 100.0

"""The marker, read back from its SVG: no overlaps, within the fabric, grain kept (0 or
180 degree turns only), mirroring only when allowed, utilisation and length reported."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from shapely.geometry import Polygon

from engine.errors import ReconfigError
from engine.export import ExportOptions, export_design
from engine.export.pieces import piece_drawings
from export_fixtures import make_design
from export_pdfcheck import read

NS = {"s": "http://www.w3.org/2000/svg"}
PAD = 20.0  # the marker SVG's border


def _svg_pieces(path, height):
    root = ET.parse(path).getroot()
    h = float(root.get("viewBox").split()[3])
    out = []
    for el in root.findall(".//s:polygon[@class='cut']", NS):
        p = np.array([[float(v) for v in q.split(",")] for q in el.get("points").split()])
        out.append(np.column_stack([p[:, 0] - PAD, h - p[:, 1] - PAD]))  # back to fabric mm, y up
    grains = []
    for el in root.findall(".//s:polyline[@class='grain']", NS):
        p = np.array([[float(v) for v in q.split(",")] for q in el.get("points").split()])
        grains.append(p)
    return out, grains


def _same_shape(a, b):
    """True when polygon a equals b up to a translation (vertex sets, any start)."""
    a, b = a - a.min(axis=0), b - b.min(axis=0)
    return len(a) == len(b) and all(np.min(np.linalg.norm(b - p, axis=1)) < 1e-3 for p in a)


@pytest.mark.parametrize("allow_mirror", [False, True])
def test_marker_no_overlap_within_width_grain_kept(tmp_path, allow_mirror):
    design, width, gap = make_design(), 1500.0, 10.0
    result = export_design(design, "marker", tmp_path / "m.svg",
                           ExportOptions(fabric_width_mm=width, marker_gap_mm=gap, allow_mirror=allow_mirror,
                                         marker_seconds=2))
    pdf, svg = result.paths
    assert pdf.endswith(".pdf") and svg.endswith(".svg")
    polys, grains = _svg_pieces(svg, result.fabric_length_mm)
    originals = [d.cut for d in piece_drawings(design, ExportOptions())]
    assert len(polys) == len(originals)
    shapes = [Polygon(p) for p in polys]
    for i in range(len(shapes)):  # the SVG keeps 3 decimals of a mm
        assert polys[i][:, 0].min() >= -1e-3 and polys[i][:, 0].max() <= width + 1e-3
        assert polys[i][:, 1].min() >= -1e-3 and polys[i][:, 1].max() <= result.fabric_length_mm + 1e-3
        for j in range(i):
            assert shapes[i].distance(shapes[j]) >= gap - 0.01
    # each laid piece is its template as drawn or turned 180 degrees (mirrored only if allowed)
    for p in polys:
        ok = [o for o in originals if _same_shape(p, o) or _same_shape(p, -o)]
        mirrored = [o for o in originals if _same_shape(p, o * [-1, 1]) or _same_shape(p, o * [1, -1])]
        assert ok or (allow_mirror and mirrored)
    for g in grains:  # grainlines parallel to the selvage
        assert abs(g[0, 0] - g[-1, 0]) < 1e-6
    area = sum(s.area for s in shapes)
    assert 0 < result.utilisation <= 1
    assert abs(result.utilisation - area / (width * result.fabric_length_mm)) < 1e-6
    text = read(pdf).pages[0].extract_text()
    assert f"{result.fabric_length_mm / 10:.1f} cm used" in text and "utilisation" in text


def test_narrower_fabric_needs_more_length_too_narrow_is_refused_and_packing_is_decent(tmp_path):
    from engine.export.marker import nest

    drawings = piece_drawings(make_design(), ExportOptions())
    wide = nest(drawings, 1500.0, 10.0, allow_mirror=False)
    narrow = nest(drawings, 1100.0, 10.0, allow_mirror=False)
    assert narrow.length > wide.length
    # decent: 84% here; the pieces one above the other would use 3.6 m
    assert wide.utilisation > 0.75
    assert wide.length < sum(d.size[1] for d in drawings) / 3
    with pytest.raises(ReconfigError, match="wider than"):
        export_design(make_design(), "marker", tmp_path / "c.pdf", ExportOptions(fabric_width_mm=600))

"""Both garments' sewing lines on the printed pieces: where they are, that the cut line
leaves them an allowance, and that the tiled PDF, rasterised, shows them at true scale."""

from __future__ import annotations

import subprocess

import numpy as np
from shapely.geometry import Polygon

from engine.assembly.plan import assembly_plan
from engine.export import ExportOptions, export_design
from engine.export.pieces import piece_drawings
from engine.model import Design, Garment, Panel, Placement
from export_pdfcheck import need_pdftoppm
from panel_fixtures import polygon_segment

PANEL = np.array([[0, 0], [0.2, 0], [0.2, 0.6], [0, 0.6]])
INNER = np.array([[0, 0], [0.1, 0], [0.1, 0.4], [0, 0.4]])  # garment B's region, smaller


def _garment(poly, name):
    n = len(poly)
    faces = np.array([[0, i, i + 1] for i in range(1, n - 1)], dtype=np.int64)
    return Garment(name, np.c_[poly, np.zeros(n)], faces)


def _design():
    """One panel: in A it is its region exactly, in B a 10 x 40 cm region lies inside it
    (panel point (5, 10) cm is B's corner 0)."""
    seg_a, seg_b = polygon_segment(PANEL, 0, "A"), polygon_segment(INNER, 0, "B")
    panel = Panel(0, "1", PANEL.copy(), 0, 0, Placement(), Placement(translation=(-0.05, -0.1)))
    d = Design(_garment(PANEL, "a"), _garment(INNER, "b"), segments_a=[seg_a], segments_b=[seg_b], panels=[panel])
    d.assembly = {g: assembly_plan(d, g) for g in ("A", "B")}
    return d


def test_each_garment_has_its_own_line_and_the_cut_line_leaves_an_allowance():
    (piece,) = piece_drawings(_design(), ExportOptions())
    a, b = piece.lines["A"], piece.lines["B"]
    assert np.allclose(np.ptp(a, axis=0), [200, 600], atol=1e-6)
    assert np.allclose(np.ptp(b, axis=0), [100, 400], atol=1e-6)
    assert np.allclose(b.min(axis=0) - a.min(axis=0), [50, 100], atol=1e-6)
    cut = Polygon(piece.cut)
    for line in (a, b):
        assert cut.contains(Polygon(line).buffer(9.99))  # the full 1 cm beyond both


def _orange_columns(img: np.ndarray) -> np.ndarray:
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return np.flatnonzero(((r > 170) & (g > 40) & (g < 130) & (b < 60)).any(axis=0))


def _blue_columns(img: np.ndarray) -> np.ndarray:
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return np.flatnonzero(((b > 150) & (r < 60) & (g > 50) & (g < 130)).sum(axis=0) > 40)


def test_tiled_pdf_rasterised_shows_both_sewing_lines_at_true_scale(tmp_path):
    exe = need_pdftoppm()
    pdf = tmp_path / "p.pdf"
    export_design(_design(), "pdf-tiled", pdf, ExportOptions(paper="a3"))
    dpi = 200
    subprocess.run([exe, "-r", str(dpi), "-aaVector", "no", "-png", str(pdf), str(tmp_path / "pg")], check=True)
    from PIL import Image

    px_mm = dpi / 25.4
    widths = {"B": [], "A": []}
    for f in sorted(tmp_path.glob("pg-*.png")):
        img = np.asarray(Image.open(f).convert("RGB"))
        for key, cols in (("B", _orange_columns(img)), ("A", _blue_columns(img))):
            if len(cols) < 2:
                continue
            # the line's two vertical edges: the first and last column clusters
            left = cols[cols < cols.min() + 5].mean()
            right = cols[cols > cols.max() - 5].mean()
            widths[key].append((right - left) / px_mm)
    # garment B's line is 10 cm wide, A's (the panel's outline) 20 cm: true to 0.5 mm
    assert widths["B"] and any(abs(w - 100.0) <= 0.5 for w in widths["B"]), widths["B"]
    assert widths["A"] and any(abs(w - 200.0) <= 0.5 for w in widths["A"]), widths["A"]


def test_dxf_puts_both_sewing_lines_on_layer_14_told_apart_by_linetype_and_name(tmp_path):
    import ezdxf

    path = tmp_path / "p.dxf"
    export_design(_design(), "dxf", path, ExportOptions())
    blk = ezdxf.readfile(str(path)).blocks["1"]
    lines = [e for e in blk if e.dxf.layer == "14"]
    by_type = {e.dxf.linetype: e for e in lines}
    assert set(by_type) == {"DASHED", "DOT"}

    def extent(e):
        pts = np.array([tuple(v.dxf.location)[:2] for v in e.vertices])
        return np.ptp(pts, axis=0)

    assert np.allclose(extent(by_type["DASHED"]), [200, 600], atol=1e-6)  # garment A's
    assert np.allclose(extent(by_type["DOT"]), [100, 400], atol=1e-6)  # garment B's
    names = {e.dxf.text for e in blk if e.dxftype() == "TEXT" and e.dxf.layer == "15"}
    assert {"SEW LINE A", "SEW LINE B"} <= names

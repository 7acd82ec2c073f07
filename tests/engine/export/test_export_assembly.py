"""Assembly sheets: one per garment, seam list in the tailor's words, ease flags, and
the front/back picture when a reconstruction is given (none otherwise)."""

from __future__ import annotations

import numpy as np

from engine.export import ExportOptions, export_design
from engine.export.render import render_garment
from export_fixtures import make_design, reconstruction
from export_pdfcheck import read


def test_sheet_per_garment_with_seam_list_and_flags(tmp_path):
    path = tmp_path / "a.pdf"
    result = export_design(make_design(), "assembly", path, ExportOptions(reconstruction=reconstruction))
    pages = read(path).pages
    assert len(pages) == 3  # A, B and the connectors' bill of materials
    a, b = pages[0].extract_text(), pages[1].extract_text()
    assert "Garment A: skirt" in a and "Garment B: crop top" in b
    assert "sew 1 edge b to 3 edge d" in a and "sew 1 edge b to 2 edge d" in b
    assert "sew 7 edge a (from 0.0 to 34.0 cm along it) to 1 edge c" in a
    # A7: 36 cm sewn to 34 cm is 5.6%: flagged; A1 (0.1%) is not
    assert "EASE 5.6%: 5 is 2.0 cm longer, ease it into 2" in a
    assert result.details["flagged"]["A"] == ["A4", "A7", "A9", "A11"]
    assert "(0.1%)" in a
    assert "Face down in this garment (mirrored): 3." in b and "mirrored" not in a
    assert all(len(p.images) == 1 for p in pages[:2])
    assert "Connectors - bill of materials" in pages[2].extract_text()


def test_without_reconstruction_the_sheet_has_the_seams_and_no_picture(tmp_path):
    path = tmp_path / "a.pdf"
    export_design(make_design(), "assembly", path, ExportOptions())
    pages = read(path).pages
    assert all(len(p.images) == 0 for p in pages)
    assert "no reconstruction given" in pages[0].extract_text()
    assert "sew 3 edge b to 2 edge d" in pages[0].extract_text()


def test_picture_front_and_back_show_the_right_panels():
    v, f, fp = reconstruction("A")
    # panel 1 lies at the front of the skirt, panel 2 at the back (fixture layout)
    colours = {pid: (40, 40, 40) for pid in set(fp.tolist())}
    colours[1], colours[2] = (250, 0, 0), (0, 0, 250)
    img = np.asarray(render_garment(v, f, fp, {1: "1", 2: "2"}, size=(200, 240), colours=colours)).astype(int)
    front, back = img[40:, :200], img[40:, 200:]
    red = lambda im: ((im[..., 0] > 100) & (im[..., 2] < 60)).sum()
    blue = lambda im: ((im[..., 2] > 100) & (im[..., 0] < 60)).sum()
    assert red(front) > 5 * max(blue(front), 1)
    assert blue(back) > 5 * max(red(back), 1)


def test_without_a_reconstruction_the_target_garment_coloured_by_panel_is_shown(tmp_path):
    from engine.export.target_picture import target_reconstruction
    from engine.model import Flattening, Garment, Segment

    design = make_design()
    v, f, fp = reconstruction("A")
    design.garment_a = Garment("skirt", v, f)
    empty = np.zeros((0,), np.int64)
    for p in design.panels:  # one segment per panel, holding that panel's faces
        faces = np.nonzero(fp == p.id)[0]
        flat = Flattening(faces, empty, np.zeros((0, 3), np.int64), np.zeros((0, 2)), np.zeros((0, 2)),
                          empty, empty, empty, 0.0, 0.0, 0.0, 0.0)
        design.segments_a.append(Segment(p.seg_a, "A", (p.id,), flat))
    rec = target_reconstruction(design, "A")
    assert rec is not None and np.array_equal(rec.face_panel, fp)
    assert target_reconstruction(design, "B") is None  # no segments for B
    path = tmp_path / "a.pdf"
    export_design(design, "assembly", path, ExportOptions())
    pages = read(path).pages
    assert len(pages[0].images) == 1 and len(pages[1].images) == 0
    assert "target shape" in pages[0].extract_text()

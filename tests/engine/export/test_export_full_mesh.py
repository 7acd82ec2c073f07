"""A garment the method worked on as a remeshed copy is drawn on the assembly sheet and in
the reconfiguration guide as the window's 3D views draw it: on its file's full mesh, each
full face in the colour of the working face under it; with the file gone or changed, on
the working copy, and the export's notes say why in the views' words."""

from __future__ import annotations

import numpy as np

from engine.export import ExportOptions, export_design
from engine.export.render import render_garment
from engine.export.target_picture import target_reconstruction
from engine.mesh import load_garment_with_report
from engine.model import Flattening, Segment
from export_fixtures import make_design
from export_pdfcheck import read
from meshes import tube, write_obj

PANELS = 7  # make_design's panels 1..7, one sector of the tube each


def _sector(points: np.ndarray) -> np.ndarray:
    """(k,) panel id 1..7 of the sector around the tube (y axis) each point (k, 3) is in."""
    angle = np.mod(np.arctan2(points[:, 2], points[:, 0]), 2 * np.pi)
    return np.minimum((angle / (2 * np.pi) * PANELS).astype(np.int64), PANELS - 1) + 1


def _remeshed_design(tmp_path):
    """make_design() with garment A a small tube skirt (1536 faces) loaded with the working
    resolution lowered to 400 faces, so the method works on a remeshed copy of it; each
    panel's region is one sector of the copy's faces."""
    v, f = tube(0.22, 0.30, 0.6, rings=16, around=48)
    path = write_obj(tmp_path / "skirt.obj", v, f)
    g, _ = load_garment_with_report(path, units="m", working_faces=400)
    assert g.source_faces == len(f) == 1536 and g.n_faces < 700
    design = make_design()
    design.garment_a = g
    sector = _sector(g.vertices[g.faces].mean(axis=1))
    empty = np.zeros((0,), np.int64)
    for p in design.panels:
        flat = Flattening(np.flatnonzero(sector == p.id), empty, np.zeros((0, 3), np.int64), np.zeros((0, 2)),
                          np.zeros((0, 2)), empty, empty, empty, 0.0, 0.0, 0.0, 0.0)
        design.segments_a.append(Segment(p.seg_a, "A", (p.id,), flat))
    return design, path


def _sheet_picture(path) -> np.ndarray:
    """The picture on the assembly PDF's first page (garment A), as pixels."""
    (image,) = read(path).pages[0].images
    return np.asarray(image.image.convert("RGB")).astype(int)


def test_the_assembly_picture_is_the_files_full_mesh_in_the_working_faces_colours(tmp_path):
    design, path = _remeshed_design(tmp_path)
    rec = target_reconstruction(design, "A")
    # the file's 1536 faces, not the copy's ~400; each in its own sector's panel, but for
    # the few along a sector border that lie over the neighbour's working faces
    assert len(rec.faces) == 1536 and rec.note == ""
    truth = _sector(rec.vertices[rec.faces].mean(axis=1))
    assert np.mean(rec.face_panel == truth) > 0.9
    assert set(rec.face_panel.tolist()) == set(range(1, PANELS + 1))
    # the sheet draws exactly that mesh, not the working copy
    pdf = tmp_path / "a.pdf"
    result = export_design(design, "assembly", pdf, ExportOptions())
    assert result.notes == []
    labels = {p.id: p.label for p in design.panels}
    drawn = _sheet_picture(pdf)
    expected = np.asarray(render_garment(rec.vertices, rec.faces, rec.face_panel, labels, size=(520, 560))).astype(int)
    assert drawn.shape == expected.shape and np.array_equal(drawn, expected)
    g = design.garment_a
    working_panel = _sector(g.vertices[g.faces].mean(axis=1))
    working = np.asarray(render_garment(g.vertices, g.faces, working_panel, labels, size=(520, 560))).astype(int)
    assert np.mean(np.any(drawn != working, axis=-1)) > 0.01


def test_without_the_file_the_working_copy_is_drawn_and_the_notes_say_why(tmp_path):
    design, path = _remeshed_design(tmp_path)
    path.rename(tmp_path / "moved.obj")
    rec = target_reconstruction(design, "A")
    assert len(rec.faces) == design.garment_a.n_faces
    assert rec.note.startswith("garment A: ") and "no longer there" in rec.note
    assert f"showing and measuring the working copy of {design.garment_a.n_faces} faces" in rec.note
    result = export_design(design, "assembly", tmp_path / "a.pdf", ExportOptions())
    assert result.notes == [rec.note]
    assert _sheet_picture(tmp_path / "a.pdf").shape[:2] == (600, 1040)  # still drawn, from the copy


def test_a_changed_file_is_not_drawn(tmp_path):
    design, path = _remeshed_design(tmp_path)
    assert len(target_reconstruction(design, "A").faces) == 1536
    v, f = tube(0.22, 0.31, 0.6, rings=16, around=48)  # another skirt in the same file
    write_obj(path, v, f)
    rec = target_reconstruction(design, "A")
    assert len(rec.faces) == design.garment_a.n_faces and "changed since the garment was loaded" in rec.note


def _remeshed_sheet(tmp_path):
    """The assembly tests' sheet cut in two (tests/assembly_fixtures.py), from a file of
    1728 faces loaded with the working resolution lowered to 400, its regions and
    assembly plans made on the working copy."""
    from engine.assembly.plan import assembly_plan
    from engine.model import Design, Panel, Placement
    from panel_fixtures import flat_sheet, make_segment

    w, h = 0.4, 0.6
    g0, _ = flat_sheet(w, h, 24, 36)
    path = write_obj(tmp_path / "sheet.obj", g0.vertices, g0.faces)
    g, _ = load_garment_with_report(path, units="m", working_faces=400)
    assert g.source_faces == 1728 and g.n_faces < 700
    face_patch = (g.vertices[g.faces].mean(axis=1)[:, 0] > w / 2).astype(np.int64)
    segs = [make_segment(g, np.flatnonzero(face_patch == k), face_patch, g.vertices[:, :2], k, "A", (k,))
            for k in (0, 1)]
    half = np.array([[0, 0], [w / 2, 0], [w / 2, h], [0, h]])
    panels = [Panel(0, "1", half.copy(), 0, 0, Placement(False, 0.0, (0.0, 0.0)), Placement(True, 0.0, (w / 2, 0.0))),
              Panel(1, "2", half.copy(), 1, 1, Placement(False, 0.0, (w / 2, 0.0)), Placement(False, np.pi, (w, h)))]
    design = Design(g, g, segments_a=segs, segments_b=[Segment(s.id, "B", s.patches, s.flattening) for s in segs],
                    panels=panels)
    design.assembly = {side: assembly_plan(design, side) for side in ("A", "B")}
    return design, path


def test_the_guide_draws_the_full_mesh_and_says_when_it_cannot(tmp_path):
    from engine.export.guide_pdf import Pictures

    design, path = _remeshed_sheet(tmp_path)
    pictures = Pictures(design)
    for side in ("A", "B"):
        rec = pictures.rec[side]
        assert len(rec.faces) == 1728 and rec.note == ""
        # the left half's file faces are panel 0's, the right half's panel 1's
        x = rec.vertices[rec.faces].mean(axis=1)[:, 0]
        assert np.mean(rec.face_panel == (x > 0.2)) > 0.95
    result = export_design(design, "guide", tmp_path / "g.pdf", ExportOptions())
    assert result.notes == [] and result.pages == 3
    path.unlink()
    assert len(Pictures(design).rec["A"].faces) == design.garment_a.n_faces
    result = export_design(design, "guide", tmp_path / "g.pdf", ExportOptions())
    assert [n[:11] for n in result.notes] == ["garment A: ", "garment B: "]
    assert all("no longer there" in n for n in result.notes)

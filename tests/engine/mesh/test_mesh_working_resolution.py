"""Garments with more faces than the method needs (CAD exports) are worked on as a
remeshed copy, and the loader, the report and inspect say so."""

import numpy as np

from engine.mesh import inspect_mesh, load_garment_with_report
from engine.mesh import validate
from meshes import square_sheet, write_obj


def test_a_fine_mesh_is_worked_on_as_a_remeshed_copy(tmp_path):
    v, f = square_sheet(n=41, size=0.6)  # 3200 faces
    path = write_obj(tmp_path / "fine.obj", v, f)
    g, report = load_garment_with_report(path, units="m", working_faces=800)
    assert g.source_faces == 3200
    assert 500 < g.n_faces < 1200
    assert any("works on a copy remeshed" in w and "3200 faces" in w for w in report.warnings)
    # the same surface: the copy spans the same sheet, with the same area
    assert np.allclose(g.vertices.min(axis=0), v.min(axis=0), atol=5e-3)
    assert np.allclose(g.vertices.max(axis=0), v.max(axis=0), atol=5e-3)
    assert abs(g.area() - 0.36) < 0.36 * 0.01


def test_a_mesh_at_the_working_resolution_is_left_as_it_is(tmp_path):
    v, f = square_sheet(n=21, size=0.6)
    g, _ = load_garment_with_report(write_obj(tmp_path / "ok.obj", v, f), units="m", working_faces=800)
    assert g.source_faces == 0 and g.n_faces == len(f)


def test_inspect_says_the_method_will_work_on_a_copy(tmp_path, monkeypatch):
    monkeypatch.setattr(validate, "WORKING_FACES", 1000)
    v, f = square_sheet(n=31, size=0.6)
    report = inspect_mesh(write_obj(tmp_path / "fine.obj", v, f), units="m")
    assert report.usable
    assert any("more than the method needs" in w and "1000 faces" in w for w in report.warnings)

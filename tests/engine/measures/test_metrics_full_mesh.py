"""A garment the method worked on as a remeshed copy is measured on its file's full mesh:
E_rec against the full surface (and the working copy's figure beside it), R_A and the
areas on the full faces, and report.json says which surface was used."""

import json

import numpy as np
import pytest
import trimesh

from engine.measures.metrics import compute_metrics
from engine.measures.report import design_report
from engine.mesh.full import file_digest
from engine.model import Design, Panel, Placement
from meshes import write_obj
from panel_fixtures import flat_sheet, make_segment

LIFT = 0.02  # the file's sheet lies this far above the working copy's (z)


def _design(tmp_path, lift=LIFT):
    """The metrics tests' square A (1 x 1 m, half covered by the panel) and half-width B;
    A's "file" is its sheet subdivided twice (3200 faces) and lifted by ``lift``."""
    ga, uva = flat_sheet(1.0, 1.0, 10, 10, "square")
    gb, uvb = flat_sheet(0.5, 1.0, 5, 10, "half")
    v, f = ga.vertices, ga.faces
    for _ in range(2):
        v, f = trimesh.remesh.subdivide(v, f)
    path = write_obj(tmp_path / "square_fine.obj", v + [0.0, 0.0, lift], f)
    ga.source, ga.source_faces = str(path), len(f)
    ga.source_digest, ga.source_size = file_digest(path), path.stat().st_size
    sa = make_segment(ga, np.arange(ga.n_faces), np.zeros(ga.n_faces, np.int64), uva, 0, "A", (0,))
    sb = make_segment(gb, np.arange(gb.n_faces), np.zeros(gb.n_faces, np.int64), uvb, 0, "B", (0,))
    half = np.array([[0, 0], [0.5, 0], [0.5, 1.0], [0, 1.0]])
    ident = Placement(False, 0.0, (0.0, 0.0))
    panel = Panel(0, "1", half, 0, 0, ident, ident, gap_a=0.5)
    return Design(ga, gb, segments_a=[sa], segments_b=[sb], panels=[panel]), path


def test_reconstruction_error_is_measured_against_the_full_surface(tmp_path):
    design, path = _design(tmp_path)
    m = compute_metrics(design, samples=30000, worn=False)
    fa, fb = m["full_mesh"]["A"], m["full_mesh"]["B"]
    assert fa["remeshed"] and fa["surface"] == "full" and fa["file_faces"] == 3200 and fa["working_faces"] == 200
    assert fb["surface"] == "file" and not fb["remeshed"]
    # against the working copy: the hand value of the plain metrics test (the bare half
    # is (x - 0.5) from the panel, mean 0.25 over half the samples), over diag sqrt 2
    assert fa["E_rec_working"] == pytest.approx(0.0625 / np.sqrt(2), rel=0.02)
    # against the file's sheet, LIFT above: the panel's points are LIFT from it; its points
    # over the panel LIFT from the panel, over the bare half sqrt((x - 0.5)^2 + LIFT^2)
    x = np.linspace(0.5, 1.0, 20001)
    bare = float(np.mean(np.hypot(x - 0.5, LIFT)))
    expected = 0.5 * (LIFT + 0.5 * LIFT + 0.5 * bare) / np.sqrt(2)  # the full sheet's diagonal: flat
    assert fa["E_rec_full"] == pytest.approx(expected, rel=0.02)
    assert fa["E_rec_full"] > fa["E_rec_working"] * 1.1
    assert m["E_rec_a"] == fa["E_rec_full"]  # the headline measure is the file's
    # areas and R_A on the full faces (the same sheet: the same area and coverage)
    assert fa["area_full"] == pytest.approx(1.0) and fa["area_ratio"] == pytest.approx(1.0)
    assert fa["R_A_full"] == pytest.approx(0.5) and m["R_A_a"] == fa["R_A_full"]
    assert fa["offset_mean"] == pytest.approx(LIFT) and fa["offset_max"] == pytest.approx(LIFT)
    # report.json says it, with clean JSON numbers
    design.metrics = m
    rep = json.loads(json.dumps(design_report(design), allow_nan=False))
    assert rep["metrics"]["full_mesh"]["A"]["surface"] == "full"
    assert "carried back to the file's 3200 faces" in rep["metrics"]["full_mesh"]["A"]["message"]


def test_without_the_file_the_working_copy_is_measured_and_the_report_says_why(tmp_path):
    design, path = _design(tmp_path)
    path.unlink()
    m = compute_metrics(design, samples=30000, worn=False)
    fa = m["full_mesh"]["A"]
    assert fa["surface"] == "working" and "no longer there" in fa["message"]
    assert m["E_rec_a"] == pytest.approx(0.0625 / np.sqrt(2), rel=0.02) == fa["E_rec_working"]
    assert m["R_A_a"] == pytest.approx(0.5)

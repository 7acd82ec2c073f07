"""Garment files as CAD and scanning tools write them: in inches, unwelded (every face with
its own vertices), with a small separate trim (a button). Each opens, with a warning that
says what was done, instead of being refused or read at the wrong size."""

import numpy as np
import pytest
import trimesh

from engine.errors import GarmentError
from engine.mesh import choose_units, inspect_mesh, load_garment, load_garment_with_report
from engine.mesh.topology import stray_piece_faces
from meshes import plain_tube, write_obj


def _tube():
    return plain_tube(n=32, rows=12, radius=0.2, height=0.6)  # 704 faces, 0.6 m tall


def _button(centre, radius=0.006, sections=48):
    """A closed flat disc (trimesh cylinder): 4 * sections faces, a tiny area."""
    b = trimesh.creation.cylinder(radius=radius, height=0.002, sections=sections)
    b.apply_translation(centre)
    return b.vertices, b.faces


@pytest.mark.parametrize("extent, units", [(30.0, "in"), (23.0, "in"), (40.0, "in"), (60.0, "cm"), (19.0, "in")])
def test_an_adult_garment_in_inches_is_not_read_as_a_small_one_in_cm(extent, units):
    c = choose_units(extent)
    assert c.units == units and c.guessed
    if units == "in" and extent >= 20:
        assert "cm" in c.alternatives and c.typical


def test_inch_file_warns_that_cm_would_also_fit(tmp_path):
    v, f = _tube()
    p = write_obj(tmp_path / "skirt_in.obj", v / 0.0254, f)
    g, r = load_garment_with_report(p)
    assert (g.units, g.scale) == ("in", 0.0254)
    assert np.allclose(g.vertices, v)
    assert any("units guessed as in" in w and "--units cm" in w for w in r.warnings), r.warnings


def test_an_adult_garment_in_cm_gives_no_units_warning(tmp_path):
    v, f = _tube()
    r = inspect_mesh(write_obj(tmp_path / "skirt_cm.obj", v * 100, f))
    assert r.units == "cm" and not any("units" in w for w in r.warnings)


def test_unwelded_export_is_welded_not_taken_for_panels(tmp_path):
    v, f = _tube()
    soup_v = v[f].reshape(-1, 3)
    soup_f = np.arange(len(soup_v)).reshape(-1, 3)
    p = write_obj(tmp_path / "soup.obj", soup_v, soup_f, digits=6)
    r = inspect_mesh(p)
    assert r.usable, r.problems
    assert r.vertices == len(v) and r.components == 1 and r.file_pieces is None
    assert any("unwelded export" in w for w in r.warnings)
    assert load_garment(p).n_faces == len(f)


def test_a_garment_cut_into_a_few_touching_pieces_is_still_named_as_such(tmp_path):
    v, f = _tube()
    # two halves, each with its own copy of the vertices on the cut: panels, not a soup
    half = len(f) // 2
    va, fa = v, f[:half]
    vb, fb = v.copy(), f[half:] + len(v)
    p = write_obj(tmp_path / "two_panels.obj", np.vstack([va, vb]), np.vstack([fa, fb]))
    r = inspect_mesh(p)
    assert not r.usable and r.file_pieces == 2 and r.repairable
    assert any("only touch along their edges" in x for x in r.problems)


def test_stray_pieces_are_small_by_faces_or_by_area():
    v, f = _tube()
    bv, bf = _button([0.0, 0.3, 0.205])
    vv, ff = np.vstack([v, bv]), np.vstack([f, bf + len(v)])
    assert len(bf) > 0.01 * len(ff)  # more than 1% of the faces: only its area says it is a trim
    stray = stray_piece_faces(vv, ff)
    assert stray.sum() == len(bf) and not stray[: len(f)].any()
    # two halves of a garment: neither is stray
    assert not stray_piece_faces(np.vstack([v, v + [1.0, 0, 0]]), np.vstack([f, f + len(v)])).any()


def test_a_shirt_with_a_button_is_refused_plainly_and_repaired_on_opening(tmp_path):
    v, f = _tube()
    bv, bf = _button([0.0, 0.3, 0.205])
    p = write_obj(tmp_path / "with_button.obj", np.vstack([v, bv]), np.vstack([f, bf + len(v)]))
    r = inspect_mesh(p)
    assert not r.usable and r.repairable
    assert any("debris or trims" in x and "inspect --repair" in x for x in r.problems)
    with pytest.raises(GarmentError, match="2 separate pieces"):
        load_garment(p)  # the engine's default: no repair unless asked
    g, rep = load_garment_with_report(p, repair="auto")
    assert g.n_faces == len(f) and g.area() == pytest.approx(trimesh.Trimesh(v, f).area, rel=1e-9)
    assert rep.warnings[0].startswith("repaired when opened")
    assert any(f"removed 1 small separate piece ({len(bf)} faces" in w for w in rep.warnings), rep.warnings
    assert not any("touch along their edges" in w for w in rep.warnings)


def test_auto_repair_leaves_a_usable_mesh_and_an_unfixable_one_alone(tmp_path):
    v, f = _tube()
    clean = write_obj(tmp_path / "clean.obj", v, f)
    g, r = load_garment_with_report(clean, repair="auto")
    assert not r.repaired and r.warnings == [] and np.array_equal(g.faces, load_garment(clean).faces)
    # a top and a belt: two real pieces, repair cannot choose; the refusal says what to do
    belt = v * [1.0, 0.1, 1.0] + [0.0, -0.2, 0.0]
    two = write_obj(tmp_path / "top_and_belt.obj", np.vstack([v, belt]), np.vstack([f, f + len(v)]))
    assert not inspect_mesh(two).repairable
    with pytest.raises(GarmentError, match="open one piece on its own"):
        load_garment(two, repair="auto")


def test_a_garment_exported_with_thickness_is_named_as_such(tmp_path):
    # a tube of cloth 3 mm thick: outer and inner layers joined at both rims, closed
    shell = trimesh.creation.annulus(r_min=0.197, r_max=0.2, height=0.6, sections=64)
    r = inspect_mesh(write_obj(tmp_path / "skirt_thick.obj", shell.vertices, shell.faces))
    assert not r.usable and r.boundary_loops == 0
    assert any("about 3.0 mm thick" in p and "without thickness" in p for p in r.problems), r.problems
    body = trimesh.creation.icosphere(subdivisions=3, radius=0.3)  # a closed body: the other message
    r = inspect_mesh(write_obj(tmp_path / "body.obj", body.vertices, body.faces))
    assert any("no opening" in p for p in r.problems) and not any("thick" in p for p in r.problems)


def test_a_garment_exported_with_its_avatar_opens_without_the_body(tmp_path):
    v, f = _tube()
    body = trimesh.creation.icosphere(subdivisions=3, radius=0.15)  # closed, 1280 faces: more than the garment
    body.apply_translation([0.0, 0.3, 0.0])
    p = tmp_path / "skirt_and_avatar.glb"
    trimesh.Scene([trimesh.Trimesh(v, f, process=False), body]).export(p)
    r = inspect_mesh(p, units="m")
    assert not r.usable and r.repairable
    assert any("1280 faces) is a closed surface" in x and "avatar" in x for x in r.problems), r.problems
    g, rep = load_garment_with_report(p, units="m", repair="auto")
    assert g.n_faces == len(f)
    assert any("removed 1 closed piece (1280 faces" in w and "avatar" in w for w in rep.warnings), rep.warnings

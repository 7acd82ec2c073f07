"""Which way is up: a Z-up (or X-up) export is turned to the method's y up, from its
openings, with a warning; an upright garment and a flat piece are left as they are, and
the user's up axis is obeyed."""

import numpy as np
import pytest
import trimesh

from engine.errors import GarmentError
from engine.mesh import full, inspect_mesh, load_garment, load_garment_with_report
from engine.mesh.full import full_surface
from engine.mesh.upright import TURN_TO_Y_UP, guess_up
from conftest import SAMPLES
from meshes import square_sheet, tube, write_obj

ZUP = np.linalg.inv(TURN_TO_Y_UP["z"])  # y-up -> the same garment as a Z-up file
XUP = np.linalg.inv(TURN_TO_Y_UP["x"])


def _skirt():
    return tube(0.16, 0.30, 0.55, rings=12, around=32)  # waist and hem: two openings across y


def _shirt():
    """The bundled short-sleeved shirt: hem and neck across y, the sleeves' cuffs across x."""
    g = load_garment(SAMPLES / "short_sleeve_shirt.obj", up="y")
    return g.vertices, g.faces


@pytest.mark.parametrize("make", [_skirt, _shirt])
def test_upright_garments_are_left_as_they_are(make):
    v, f = make()
    assert guess_up(v, f).axis == "y"


@pytest.mark.parametrize("make", [_skirt, _shirt])
@pytest.mark.parametrize("axis, turn", [("z", ZUP), ("x", XUP)])
def test_a_garment_standing_along_another_axis_is_found(make, axis, turn):
    v, f = make()
    assert guess_up(v @ turn.T, f).axis == axis


def test_a_z_up_file_is_turned_to_y_up_with_a_warning(tmp_path):
    v, f = _skirt()
    p = write_obj(tmp_path / "skirt_zup.obj", v @ ZUP.T, f)
    g, r = load_garment_with_report(p)
    assert (r.up, r.up_guessed, g.up) == ("z", True, "z")
    assert np.allclose(g.vertices, v)  # the garment as it was made, y up
    assert any("stands along z" in w and "--up y" in w for w in r.warnings), r.warnings
    # the user's word is obeyed: as in the file, or turned from the axis given
    kept = load_garment(p, up="y")
    assert kept.up == "y" and np.allclose(kept.vertices, v @ ZUP.T)
    assert np.allclose(load_garment(write_obj(tmp_path / "skirt.obj", v, f), up="z").vertices, v @ TURN_TO_Y_UP["z"].T)


def test_a_flat_piece_and_a_sheet_are_not_turned(tmp_path):
    v, f = square_sheet(n=16)  # in the x-y plane: its one loop is its outline, across z
    r = inspect_mesh(write_obj(tmp_path / "front_panel.obj", v, f))
    assert r.up == "y" and not any("stands along" in w for w in r.warnings)


def test_an_unknown_up_axis_is_refused(tmp_path):
    v, f = _skirt()
    with pytest.raises(GarmentError, match="unknown up axis 'w'"):
        load_garment(write_obj(tmp_path / "skirt.obj", v, f), up="w")


def test_the_full_mesh_of_a_turned_file_is_read_again_turned(tmp_path):
    v, f = _skirt()
    v, f = trimesh.remesh.subdivide(v, f)  # 3072 faces: worked on as a copy of about 1500
    p = write_obj(tmp_path / "cad_skirt_zup.obj", v @ ZUP.T, f)
    g = load_garment(p, working_faces=1500)
    assert g.source_faces == len(f) and g.up == "z"
    full._meshes.clear()  # as in a new session: read from the file again
    s = full_surface(g)
    assert s.available and np.allclose(s.garment.vertices, v)

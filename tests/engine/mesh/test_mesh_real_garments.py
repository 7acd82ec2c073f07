"""Reports and loads of the real garment meshes in ../shared/garments (README table)."""

from functools import lru_cache

import numpy as np
import pytest

from engine.errors import GarmentError
from engine.mesh import inspect_mesh, load_garment

pytestmark = pytest.mark.shared

# file: (units, welded vertices, faces, surface area m^2, boundary loops), from the README.
EXPECTED = {
    "skirt_fixed.obj": ("cm", 1417, 2762, 0.7542, 2),
    "leggins.ply": ("m", 3804, 7525, 0.774, 3),
    "shirt_tpose.obj": ("m", 1742, 3418, 0.973, 4),
    "shirt_robert.obj": ("m", 3244, 6390, 0.965, 4),
    "pants_02703.obj": ("m", 7855, 15504, 0.848, 3),
    "shirtfront_00041.obj": ("m", 3743, 7177, 0.395, 1),
}


@lru_cache(maxsize=None)
def _report(path):
    return inspect_mesh(path)


def _each_edge_once_per_direction(faces):
    half = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    return len(np.unique(half, axis=0)) == len(half)


def test_every_shared_garment_file_is_reported(shared_garments):
    files = sorted(p for p in shared_garments.iterdir() if p.suffix in (".obj", ".ply"))
    assert {p.name for p in files} >= set(EXPECTED) | {"bad_skirt_precut_4parts.obj"}
    for p in files:
        r = _report(str(p))
        assert r.faces > 0 and r.surface_area > 0, p.name
        assert r.to_text().startswith("Garment mesh:")
        assert r.to_dict()["usable"] == r.usable


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_report_matches_readme(shared_garments, name):
    units, n_v, n_f, area, loops = EXPECTED[name]
    r = _report(str(shared_garments / name))
    assert r.usable, r.problems
    assert r.units == units and r.units_guessed
    assert (r.vertices, r.faces) == (n_v, n_f)
    assert r.surface_area == pytest.approx(area, rel=0.01)
    assert r.boundary_loops == loops == len(r.boundary_lengths)
    assert r.components == 1 and r.non_manifold_edges == 0 and r.non_manifold_vertices == 0
    assert 0.2 <= max(r.extent) <= 2.5


def test_shirtfront_is_welded_from_normal_split_vertices(shared_garments):
    r = _report(str(shared_garments / "shirtfront_00041.obj"))
    assert r.file_vertices == 21521
    assert r.vertices == 3743


def test_precut_skirt_is_refused_naming_four_pieces(shared_garments):
    path = shared_garments / "bad_skirt_precut_4parts.obj"
    r = _report(str(path))
    assert not r.usable
    assert r.file_pieces == 4
    assert any("has 4 separate pieces" in p and "one connected garment" in p for p in r.problems)
    with pytest.raises(GarmentError) as err:
        load_garment(path)
    msg = str(err.value)
    assert "bad_skirt_precut_4parts.obj" in msg and "has 4 separate pieces" in msg
    assert "join them" in msg and "open one piece" in msg


def test_precut_skirt_repaired_equals_the_whole_skirt(shared_garments):
    whole = load_garment(shared_garments / "skirt_fixed.obj")
    joined = load_garment(shared_garments / "bad_skirt_precut_4parts.obj", repair=True)
    assert len(joined.vertices) == len(whole.vertices)
    assert joined.area() == pytest.approx(whole.area(), rel=1e-6)


def test_loaded_garments_are_metres_and_consistently_oriented(shared_garments):
    for name in ("skirt_fixed.obj", "leggins.ply"):
        g = load_garment(shared_garments / name)
        assert g.units == EXPECTED[name][0]
        assert g.area() == pytest.approx(EXPECTED[name][3], rel=0.01)
        assert g.faces.dtype == np.int64 and g.vertices.dtype == np.float64
        assert _each_edge_once_per_direction(g.faces)
        assert g.name == name.rsplit(".", 1)[0] and g.source.endswith(name)


def test_wetsuit_has_no_plausible_unit_but_explicit_units_are_obeyed(shared_garments):
    path = shared_garments / "reference-layouts" / "wetsuit.obj"
    if not path.exists():
        pytest.skip("reference-layouts/wetsuit.obj is absent")
    r = inspect_mesh(path)
    assert not r.usable and any("not that of a garment" in p for p in r.problems)
    r = inspect_mesh(path, units="m")
    assert r.usable and r.units == "m" and not r.units_guessed
    assert any("check the units" in w for w in r.warnings)
    assert r.surface_area == pytest.approx(13.36, rel=0.01)

"""Reading every supported format, welding, unit guessing and orientation."""

import numpy as np
import pytest
import trimesh

from engine.errors import GarmentError
from engine.mesh import choose_units, inspect_mesh, load_garment, weld_vertices
from engine.mesh.orient import orient_faces
from meshes import plain_tube


@pytest.mark.parametrize("ext", ["obj", "ply", "off", "stl", "glb"])
def test_every_format_reads_to_the_same_garment(tmp_path, ext):
    v, f = plain_tube()
    mesh = trimesh.Trimesh(v, f, process=False)
    p = tmp_path / f"tube.{ext}"
    mesh.export(p)
    r = inspect_mesh(p, units="m")
    assert r.usable, r.problems
    assert (r.vertices, r.faces, r.boundary_loops) == (len(v), len(f), 2)
    assert r.surface_area == pytest.approx(mesh.area, rel=1e-6)
    if ext == "stl":  # STL stores every triangle on its own: welding restores the sharing
        assert r.file_vertices == 3 * len(f)
    g = load_garment(p, units="m")
    assert g.vertices.shape == (len(v), 3) and g.faces.shape == (len(f), 3)
    assert max(g.vertices[:, 1]) - min(g.vertices[:, 1]) == pytest.approx(0.6, rel=1e-6)  # y-up kept


def test_glb_scene_nodes_are_placed_by_their_transforms(tmp_path):
    v, f = plain_tube()
    half = len(f) // 2
    shift = np.array([0.0, 0.0, 5.0])
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.Trimesh(v, f[:half], process=False), node_name="front")
    moved = trimesh.Trimesh(v - shift, f[half:], process=False)
    scene.add_geometry(moved, node_name="back", transform=trimesh.transformations.translation_matrix(shift))
    p = tmp_path / "scene.glb"
    scene.export(p)
    r = inspect_mesh(p, units="m")
    assert r.usable, r.problems
    assert r.components == 1 and r.vertices == len(v) and r.faces == len(f)


def test_obj_with_several_objects_is_concatenated(tmp_path):
    v, f = plain_tube()
    half = len(f) // 2
    lines = [f"v {x} {y} {z}" for x, y, z in v] + ["o front"]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in f[:half]] + ["o back"]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in f[half:]]
    p = tmp_path / "objects.obj"
    p.write_text("\n".join(lines) + "\n")
    r = inspect_mesh(p)
    assert r.usable and r.faces == len(f) and r.components == 1


def test_weld_merges_near_coincident_vertices_only():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1e-9, 0, 0], [1, 1e-9, 0], [1, 1, 0], [0.5, 0.5, 1e-4]])
    f = np.array([[0, 1, 2], [3, 5, 4], [0, 1, 6]])
    w = weld_vertices(v, f)
    assert len(w.vertices) == 5  # 3 -> 0 and 4 -> 1 (1e-9 < 1e-7 * diag); 6 stays
    assert w.index_map[3] == w.index_map[0] and w.index_map[4] == w.index_map[1]
    assert w.index_map[6] not in (w.index_map[0], w.index_map[1], w.index_map[2])
    assert np.array_equal(w.faces, w.index_map[f])


@pytest.mark.parametrize(
    "extent, units",
    [(0.92, "m"), (60.0, "cm"), (150.0, "cm"), (600.0, "mm"), (2400.0, "mm"), (1.9, "m")],
)
def test_units_guess(extent, units):
    c = choose_units(extent)
    assert c.units == units and c.guessed and c.plausible
    assert 0.2 <= c.extent_m <= 2.5


def test_units_explicit_and_absurd():
    c = choose_units(40.0, "in")
    assert (c.units, c.scale, c.guessed) == ("in", 0.0254, False)
    assert choose_units(40.0, "m").plausible is False  # obeyed, but flagged
    ambiguous = choose_units(230.0)  # 2.3 m in cm or 0.23 m in mm
    assert ambiguous.units == "cm" and ambiguous.alternatives == ["mm"]
    with pytest.raises(GarmentError, match="not that of a garment"):
        choose_units(1e6)
    with pytest.raises(GarmentError, match="unknown units"):
        choose_units(1.0, "yards")


def test_cm_file_is_read_in_metres(tmp_path):
    v, f = plain_tube()
    p = tmp_path / "tube_cm.ply"
    trimesh.Trimesh(v * 100, f, process=False).export(p)
    g = load_garment(p)
    assert (g.units, g.scale) == ("cm", 0.01)
    assert np.allclose(g.vertices, v)


def test_orientation_is_made_consistent_and_outward(tmp_path):
    v, f = plain_tube()
    scrambled = f.copy()
    scrambled[::3] = scrambled[::3, ::-1]
    p = tmp_path / "scrambled.obj"
    trimesh.Trimesh(v, scrambled, process=False).export(p)
    g = load_garment(p)
    half = np.stack([g.faces, np.roll(g.faces, -1, axis=1)], axis=2).reshape(-1, 2)
    assert len(np.unique(half, axis=0)) == len(half)  # every edge once per direction
    p3 = g.vertices[g.faces]
    normals = np.cross(p3[:, 1] - p3[:, 0], p3[:, 2] - p3[:, 0])
    radial = p3.mean(axis=1) * [1, 0, 1]
    assert (np.einsum("ij,ij->i", normals, radial) > 0).all()  # away from the tube's axis


def test_moebius_strip_is_not_orientable():
    n, v, f = 40, [], []
    for i in range(n):
        t = 2 * np.pi * i / n
        for w in (-0.1, 0.1):
            v.append([(1 + w * np.cos(t / 2)) * np.cos(t), (1 + w * np.cos(t / 2)) * np.sin(t), w * np.sin(t / 2)])
    for i in range(n):
        a, b, c, d = 2 * i, 2 * i + 1, (2 * i + 2) % (2 * n), (2 * i + 3) % (2 * n)
        if i == n - 1:
            c, d = d, c  # the half twist
        f += [[a, b, c], [b, d, c]]
    assert not orient_faces(np.array(v), np.array(f)).orientable
    v2, f2 = plain_tube()
    assert orient_faces(v2, f2).orientable

"""Small hand-made bad garment files: each is refused with a message naming the file and
the problem, or reported as unusable."""

import os

import numpy as np
import pytest
import trimesh

from engine.errors import GarmentError
from engine.mesh import inspect_mesh, load_garment
from engine.mesh.validate import MIN_FACES
from meshes import square_sheet, write_obj


def refused(path, *fragments, **kw):
    with pytest.raises(GarmentError) as err:
        load_garment(path, **kw)
    msg = str(err.value)
    assert path.name in msg
    for frag in fragments:
        assert frag in msg, msg
    return msg


def test_missing_file(tmp_path):
    refused(tmp_path / "nope.obj", "no such file")


def test_empty_file(tmp_path):
    p = tmp_path / "empty.obj"
    p.write_bytes(b"")
    refused(p, "empty")
    with pytest.raises(GarmentError):
        inspect_mesh(p)


@pytest.mark.parametrize("suffix", [".obj", ".ply", ".stl"])
def test_garbage_bytes(tmp_path, suffix):
    p = tmp_path / f"garbage{suffix}"
    p.write_bytes(np.random.default_rng(1).integers(0, 256, 3000, dtype=np.uint8).tobytes())
    msg = refused(p)
    assert "damaged" in msg or "no vertices" in msg


def test_unsupported_suffix(tmp_path):
    p = tmp_path / "garment.fbx"
    p.write_text("x")
    refused(p, "unsupported file type", ".obj")


def test_point_cloud(tmp_path):
    pts = np.random.default_rng(0).random((40, 3))
    p = tmp_path / "cloud.obj"
    p.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in pts))
    refused(p, "no faces", "point cloud")
    assert not inspect_mesh(p).usable
    ply = tmp_path / "cloud.ply"
    trimesh.PointCloud(pts).export(ply)
    refused(ply, "40 vertices but no faces", "point cloud")


def test_nan_coordinates(tmp_path):
    v, f = square_sheet()
    v[3, 1] = np.nan
    p = write_obj(tmp_path / "nan.obj", v, f)
    refused(p, "NaN")
    r = inspect_mesh(p)
    assert r.non_finite_vertices == 1 and not r.usable


def test_closed_sphere(tmp_path):
    s = trimesh.creation.icosphere(subdivisions=2, radius=0.3)
    p = write_obj(tmp_path / "sphere.obj", s.vertices, s.faces)
    r = inspect_mesh(p)
    assert r.boundary_loops == 0 and r.components == 1
    refused(p, "closed surface", "no opening")
    refused(p, "closed surface", repair=True)  # repair cannot open it


def test_two_disjoint_squares(tmp_path):
    va, fa = square_sheet()
    vb, fb = square_sheet(offset=(1.0, 0.0, 0.0))
    p = write_obj(tmp_path / "two.obj", np.vstack([va, vb]), np.vstack([fa, fb + len(va)]))
    assert inspect_mesh(p).components == 2
    refused(p, "has 2 separate pieces", "one connected garment", "open one piece")
    refused(p, "2 separate pieces", repair=True)  # neither piece is stray debris


def test_non_manifold_edge(tmp_path):
    # Three triangles sharing the edge (0, 1): a fin.
    v = [[0, 0, 0], [0, 0.5, 0], [0.5, 0, 0], [-0.5, 0, 0], [0, 0, 0.5]]
    f = [[0, 1, 2], [1, 0, 3], [0, 1, 4]]
    p = write_obj(tmp_path / "fin.obj", v, f)
    r = inspect_mesh(p)
    assert r.non_manifold_edges == 1 and r.non_manifold_vertices == 0
    refused(p, "not manifold", "repair")


def test_non_manifold_fin_on_sheet_is_repaired(tmp_path):
    v, f = square_sheet(n=12)
    a, b = f[40][0], f[40][1]
    p = write_obj(tmp_path / "sheet_fin.obj", np.vstack([v, [[0.2, 0.2, 0.3]]]), np.vstack([f, [[a, b, len(v)]]]))
    assert inspect_mesh(p).non_manifold_edges == 1
    g = load_garment(p, repair=True)
    # The fin goes, the sheet stays whole.
    assert len(g.faces) == len(f) and len(g.vertices) == len(v)
    assert g.area() == pytest.approx(0.25, rel=1e-9)


def test_bow_tie_vertex_is_non_manifold(tmp_path):
    # Two triangles touching at one vertex only.
    v = [[0, 0, 0], [0.4, 0, 0], [0.4, 0.4, 0], [-0.4, 0, 0], [-0.4, -0.4, 0]]
    p = write_obj(tmp_path / "bowtie.obj", v, [[0, 1, 2], [0, 3, 4]])
    r = inspect_mesh(p)
    assert r.non_manifold_vertices == 1 and r.components == 1
    refused(p, "not manifold")


def test_absurd_size(tmp_path):
    v, f = square_sheet(n=12, size=5000.0)  # 5 km in m, 50 m in cm, 5 m in mm, 127 m in inches
    p = write_obj(tmp_path / "huge.obj", v, f)
    refused(p, "not that of a garment", "units")
    g = load_garment(p, units="mm")  # explicit units are obeyed
    assert g.units == "mm" and g.area() == pytest.approx(25.0, rel=1e-9)


def test_unknown_units(tmp_path):
    v, f = square_sheet()
    p = write_obj(tmp_path / "sheet.obj", v, f)
    with pytest.raises(GarmentError, match="unknown units"):
        load_garment(p, units="furlong")


def test_degenerate_and_duplicate_faces_are_removed(tmp_path):
    v, f = square_sheet(n=12)
    bad = np.vstack([f, f[:3], [[0, 0, 1]], [[0, 1, 2]]])  # 3 duplicates, 1 repeated index, 1 flat
    p = write_obj(tmp_path / "dirty.obj", v, bad)
    r = inspect_mesh(p)
    assert r.duplicate_faces == 3 and r.degenerate_faces == 2 and r.faces == len(f)
    assert r.usable and any("removed" in w for w in r.warnings)
    os.remove(p)


def test_face_index_out_of_range(tmp_path):
    p = tmp_path / "badindex.ply"
    p.write_text(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n0.5 0 0\n0 0.5 0\n3 0 1 99\n"
    )
    refused(p, "not in the file", "damaged")


@pytest.mark.parametrize("n", [2, 6])
def test_too_few_faces_is_refused_with_the_minimum(tmp_path, n):
    v, f = square_sheet(n=n)  # 2 and 50 faces: fewer than the ten patches of 20 faces the method needs
    p = write_obj(tmp_path / f"coarse{n}.obj", v, f)
    r = inspect_mesh(p)
    assert not r.usable and r.faces == len(f)
    refused(p, f"only {len(f)} faces", f"at least {MIN_FACES} faces", "Remesh")


def test_one_triangle_is_refused(tmp_path):
    p = write_obj(tmp_path / "one.obj", [[0, 0, 0], [0.5, 0, 0], [0, 0.5, 0]], [[0, 1, 2]])
    assert not inspect_mesh(p).usable
    refused(p, "only 1 face;")

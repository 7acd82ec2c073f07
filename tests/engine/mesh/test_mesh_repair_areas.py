"""Repair and remeshing with pymeshlab; area comparison and scaling of two garments."""

import numpy as np
import pytest

from engine.errors import Cancelled, GarmentError
from engine.mesh import compare_areas, repair_mesh, scale_to_area
from engine.mesh.topology import analyse
from engine.model import Garment
from engine.progress import CancelToken
from meshes import plain_tube


def garment(scale=1.0, name="g"):
    v, f = plain_tube()
    return Garment(name=name, vertices=v * scale, faces=f)


def _triangles(v, f):
    """The surface as a set of oriented triangles of vertex positions (each starting at its
    smallest vertex, so the same triangle in another order of vertices or faces compares
    equal, and a flipped one does not)."""
    out = set()
    for tri in np.asarray(v)[np.asarray(f)]:
        keys = [tuple(np.round(p, 9)) for p in tri]
        k = keys.index(min(keys))
        out.add(tuple(keys[k:] + keys[:k]))
    return out


def test_repair_keeps_a_clean_mesh():
    v, f = plain_tube()
    rv, rf = repair_mesh(v, f)
    assert rv.shape == v.shape and rf.shape == f.shape
    # the same surface: every vertex where it was, the same triangles, the same orientation
    np.testing.assert_array_equal(np.unique(rv, axis=0), np.unique(v, axis=0))
    assert _triangles(rv, rf) == _triangles(v, f)


def test_repair_removes_duplicates_and_stray_pieces():
    v, f = plain_tube()
    stray = np.array([[2.0, 0, 0], [2.1, 0, 0], [2.0, 0.1, 0]])
    vv = np.vstack([v, v[:5], stray])  # 5 duplicate vertices (unused) and a lone triangle
    ff = np.vstack([f, f[:4], [[len(vv) - 3, len(vv) - 2, len(vv) - 1]]])
    rv, rf = repair_mesh(vv, ff)
    assert (len(rv), len(rf)) == (len(v), len(f))
    # what is left is the tube itself: the duplicates merged, the stray triangle gone
    np.testing.assert_array_equal(np.unique(rv, axis=0), np.unique(v, axis=0))
    assert _triangles(rv, rf) == _triangles(v, f)


@pytest.mark.parametrize("edge", [0.02, 0.08])
def test_remesh_to_target_edge(edge):
    v, f = plain_tube()
    rv, rf = repair_mesh(v, f, target_edge=edge)
    e = rv[rf] - rv[np.roll(rf, -1, axis=1)]
    mean_edge = np.linalg.norm(e, axis=2).mean()
    assert mean_edge == pytest.approx(edge, rel=0.3)
    t = analyse(rf, len(rv))
    assert t.n_components == 1 and t.non_manifold_edges == 0 and len(t.boundary_loops) == 2
    p = rv[rf]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum()
    assert area == pytest.approx(garment().area(), rel=0.03)


def test_remesh_to_target_face_count():
    v, f = plain_tube()
    _, rf = repair_mesh(v, f, target_faces=2000)
    assert 1400 <= len(rf) <= 2600


def test_repair_refuses_bad_targets_and_unfixable_meshes():
    v, f = plain_tube()
    with pytest.raises(GarmentError, match="positive length"):
        repair_mesh(v, f, target_edge=-1.0)
    two_v = np.vstack([v, v + [1.0, 0, 0]])
    two_f = np.vstack([f, f + len(v)])
    with pytest.raises(GarmentError, match="2 separate pieces"):
        repair_mesh(two_v, two_f)


def test_compare_areas_definition_and_warning():
    a, b = garment(1.0, "skirt"), garment(0.9, "leggings")
    c = compare_areas(a, b)
    assert c.area_a == pytest.approx(a.area()) and c.ratio == pytest.approx(1 / 0.81)
    assert c.relative_difference == pytest.approx(1 - 0.81)  # |Aa - Ab| / max(Aa, Ab)
    assert c.warning and "skirt" in c.warning and "19%" in c.warning and not c.ok
    near = compare_areas(a, garment(0.97))
    assert near.warning is None and near.relative_difference == pytest.approx(1 - 0.97**2)


def test_scale_to_area_about_the_centroid():
    g = garment(1.0)
    g.vertices = g.vertices + [3.0, 1.0, -2.0]
    centroid = np.average(g.vertices[g.faces].mean(axis=1), axis=0, weights=g.face_areas())
    s = scale_to_area(g, 2.0 * g.area())
    assert s.area() == pytest.approx(2.0 * g.area())
    new_centroid = np.average(s.vertices[s.faces].mean(axis=1), axis=0, weights=s.face_areas())
    assert np.allclose(new_centroid, centroid)
    assert s.scale == pytest.approx(np.sqrt(2.0)) and g.scale == 1.0  # the input is untouched
    with pytest.raises(GarmentError, match="positive area"):
        scale_to_area(g, 0.0)


def test_load_garment_reports_progress_and_cancels(tmp_path):
    import trimesh

    from engine.mesh import load_garment

    v, f = plain_tube()
    p = tmp_path / "tube.ply"
    trimesh.Trimesh(v, f, process=False).export(p)
    seen = []
    g = load_garment(p, progress=lambda x, msg: seen.append((x, msg)), repair=True, target_edge=0.05)
    assert seen[0][0] == 0.0 and seen[-1][0] == 1.0 and len(g.faces) > 0
    fractions = [x for x, _ in seen if x is not None]
    assert fractions == sorted(fractions)
    token = CancelToken()
    token.set()
    with pytest.raises(Cancelled):
        load_garment(p, cancel=token)

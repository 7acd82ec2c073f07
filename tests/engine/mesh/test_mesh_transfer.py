"""A garment remeshed to a working copy: its full mesh is read again from the file and each
full face takes the label of the working face under it (engine.mesh.transfer, engine.mesh.full)."""

import numpy as np
import pytest
import trimesh

from engine.mesh import load_garment
from engine.mesh import full as full_module
from engine.mesh.full import full_surface
from engine.mesh.transfer import face_areas, map_faces, surface_distance
from meshes import tube, write_obj

SECTORS, BANDS = 6, 3


def _fine_tube(tmp_path, subdivisions=2):
    v, f = tube(0.16, 0.30, 0.55, rings=12, around=32, y0=0.45)  # 768 faces
    for _ in range(subdivisions):
        v, f = trimesh.remesh.subdivide(v, f)  # x4 faces each
    return write_obj(tmp_path / "fine_tube.obj", v, f), v, f


def _region(points):
    """(k,) the label of the region (angular sector x height band) of points (k, 3), and
    their distance to the region's nearest border along the surface (approximately)."""
    ang = np.mod(np.arctan2(points[:, 2], points[:, 0]), 2 * np.pi)
    r = np.hypot(points[:, 0], points[:, 2])
    s = ang / (2 * np.pi) * SECTORS
    b = (points[:, 1] - 0.45) / 0.55 * BANDS
    label = np.minimum(s.astype(int), SECTORS - 1) * BANDS + np.clip(b.astype(int), 0, BANDS - 1)
    to_border = np.minimum(np.abs(s - np.round(s)) * 2 * np.pi * r / SECTORS, np.abs(b - np.round(b)) * 0.55 / BANDS)
    return label, to_border


@pytest.fixture(scope="module")
def remeshed(tmp_path_factory):
    path, v, f = _fine_tube(tmp_path_factory.mktemp("transfer"))
    g = load_garment(path, units="m", working_faces=1500)
    return path, g, full_surface(g)


def test_every_full_face_takes_the_label_of_the_working_face_under_it(remeshed):
    path, g, surface = remeshed
    assert g.source_faces == 12288 and 1000 < g.n_faces < 2000
    assert surface.available and surface.message == ""
    full, t = surface.garment, surface.transfer
    assert full.n_faces == t.n_full == 12288 and t.n_working == g.n_faces
    # the mesh the loader kept is the one a later session reads again from the file
    again = full_module._read(g)
    assert np.array_equal(again.vertices, full.vertices) and np.array_equal(again.faces, full.faces)
    # the working face chosen is the nearest to the full face's centroid (brute force over all faces)
    centroids = full.vertices[full.faces].mean(axis=1)
    rng = np.random.default_rng(0)
    for i in rng.choice(t.n_full, 200, replace=False):
        tris = g.vertices[g.faces]
        closest = trimesh.triangles.closest_point(tris, np.repeat(centroids[i][None], len(tris), axis=0))
        d = np.linalg.norm(closest - centroids[i], axis=1)
        assert d[t.working_face[i]] == pytest.approx(d.min(), abs=1e-9)
        assert t.offset[i] == pytest.approx(d.min(), abs=1e-9)
    # regions labelled on the working copy come back as the same regions of the full mesh
    work_label, _ = _region(g.vertices[g.faces].mean(axis=1))
    full_label = t.labels(work_label)
    truth, to_border = _region(centroids)
    edge = np.sqrt(g.area() / g.n_faces * 4 / np.sqrt(3))  # the working copy's edge length
    inside = to_border > edge
    assert inside.mean() > 0.3  # (the garment's own hem and waist count as borders here)
    assert np.array_equal(full_label[inside], truth[inside])
    # each label's area on the full mesh agrees with its area on the working copy
    work_areas = np.bincount(work_label, weights=g.face_areas(), minlength=SECTORS * BANDS)
    full_areas = np.bincount(full_label, weights=t.full_areas, minlength=SECTORS * BANDS)
    assert np.allclose(full_areas, work_areas, rtol=0.04)
    assert t.area_of(np.flatnonzero(work_label == 0)) == pytest.approx(full_areas[0])
    # the copy lies on the file's surface within half its edge length
    assert t.offset.max() < 0.5 * edge
    assert face_areas(full.vertices, full.faces).sum() == pytest.approx(g.area(), rel=0.01)


def test_labels_of_the_wrong_length_are_refused(remeshed):
    _, g, surface = remeshed
    with pytest.raises(ValueError, match="working copy of"):
        surface.transfer.labels(np.zeros(g.n_faces + 1))


def test_surface_distance_is_the_distance_to_the_triangles():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.0]])
    f = np.array([[0, 1, 2]])
    d = surface_distance(np.array([[0.2, 0.2, 0.5], [2.0, 0.0, 0.0]]), v, f)
    assert d == pytest.approx([0.5, 1.0])
    t = map_faces(v, f, v, f)
    assert t.working_face.tolist() == [0] and t.offset[0] == pytest.approx(0.0)


def test_a_moved_or_changed_file_falls_back_to_the_working_copy(tmp_path):
    path, v, f = _fine_tube(tmp_path, subdivisions=1)  # 3072 faces
    g = load_garment(path, units="m", working_faces=1500)
    assert g.source_faces == 3072 and g.source_size == path.stat().st_size and len(g.source_digest) == 64
    # changed in place, same size: the digest notices
    text = path.read_text()
    path.write_text(text.replace("v 0.", "v 1.", 1))
    assert path.stat().st_size == g.source_size
    changed = full_surface(g)
    assert not changed.available and "changed since the garment was loaded" in changed.message
    assert f"working copy of {g.n_faces} faces" in changed.message
    path.write_text(text)  # put back: found again (failures are not cached)
    assert full_surface(g).available
    path.rename(tmp_path / "elsewhere.obj")
    moved = full_surface(g)
    assert not moved.available and "no longer there" in moved.message and str(path) in moved.message


def test_a_garment_that_is_its_files_own_mesh_has_nothing_to_carry_back(tmp_path):
    v, f = tube(0.16, 0.30, 0.55, rings=12, around=32)
    g = load_garment(write_obj(tmp_path / "t.obj", v, f), units="m", working_faces=1500)
    assert g.source_faces == 0 and full_surface(g) is None

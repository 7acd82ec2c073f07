"""flatten_faces: isometry on developable surfaces, grainline, area, orientation, seams."""

import numpy as np
import pytest

from engine.geometry.flatten import NotADiskError, flatten_faces, union_warm_start
from engine.model import FREE_EDGE, Garment
from meshes import cylinder, plane


def shoelace(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def test_open_cylinder_flattens_without_stretch():
    g = cylinder(closed=False, wrap=0.9)
    fl = flatten_faces(g, np.arange(g.n_faces))
    assert np.abs(fl.stretch).max() < 1e-3
    assert fl.distortion < 1e-3
    assert not fl.overlapping
    # the 2D width is the unrolled (polygonal) circumference, the height the tube's
    chord = 2 * 0.3 * np.sin(np.pi * 0.9 / 24)
    assert np.isclose(np.ptp(fl.uv[:, 0]), 24 * chord, rtol=1e-3)
    assert np.isclose(np.ptp(fl.uv[:, 1]), 0.8, rtol=1e-3)  # the tube's axis is y: vertical


def sphere_cap(n=14, radius=0.2, opening=np.radians(70)):
    """A grid laid on a sphere (azimuthal equidistant): a cap reaching ``opening`` from
    the top pole, which is +y."""
    v, f = plane(n, n, size=(2.0, 2.0))
    p = v[:, :2] - 1.0
    rho = np.linalg.norm(p, axis=1)
    th = rho * opening
    d = p / np.maximum(rho, 1e-12)[:, None]
    xyz = np.column_stack([radius * np.sin(th) * d[:, 0], radius * np.cos(th), radius * np.sin(th) * d[:, 1]])
    return Garment("cap", xyz, f[:, ::-1].copy())


def test_area_is_preserved_and_boundary_is_ccw_on_a_curved_cap():
    g = sphere_cap()
    keep = np.arange(g.n_faces)
    fl = flatten_faces(g, keep)
    assert np.isclose(fl.area_2d, fl.area_3d, rtol=1e-9)
    assert np.isclose(fl.area_3d, g.face_areas()[keep].sum())
    assert shoelace(fl.polygon) > 0
    assert not fl.overlapping
    assert 0.005 < fl.distortion < 0.2  # a sphere cap cannot flatten exactly; ARAP keeps it low
    lscm_only = flatten_faces(g, keep, iterations=0)
    assert fl.distortion < lscm_only.distortion
    assert np.all(fl.boundary_tags == FREE_EDGE)
    assert 3 <= len(fl.corners) <= 8


def _image_of_vertical(fl, vertices):
    """The 2D image of the 3D vertical for a planar piece: fit the affine map 3D -> 2D."""
    x = np.column_stack([vertices[fl.vertex_ids], np.ones(len(fl.vertex_ids))])
    a, *_ = np.linalg.lstsq(x, fl.uv, rcond=None)
    return a[1]  # coefficient row of y


@pytest.mark.parametrize("normal", [(0.0, 0.0, 1.0), (0.3, 0.5, 0.8), (-0.7, -0.2, 0.4)])
def test_grainline_maps_3d_vertical_to_plus_v(normal):
    v, f = plane(12, 3, size=(1.2, 0.2))
    # tilt the strip in its plane by 35 degrees, then turn the plane to face ``normal``
    t = np.radians(35)
    v = v @ np.array([[np.cos(t), np.sin(t), 0], [-np.sin(t), np.cos(t), 0], [0, 0, 1]])
    n = np.asarray(normal) / np.linalg.norm(normal)
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, n)
    if np.linalg.norm(axis) > 1e-12:
        axis /= np.linalg.norm(axis)
        ang = np.arccos(np.clip(z @ n, -1, 1))
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        rot = np.eye(3) + np.sin(ang) * k + (1 - np.cos(ang)) * k @ k
        v = v @ rot.T
    g = Garment("strip", v, f)
    fl = flatten_faces(g, np.arange(len(f)))
    up = _image_of_vertical(fl, v)
    assert up[1] > 0
    assert abs(np.arctan2(up[0], up[1])) < 1e-6
    assert np.abs(fl.stretch).max() < 1e-6


def test_mirrored_input_is_mirrored_back_to_ccw():
    v, f = plane(6, 4)
    g = Garment("flipped", v, f[:, ::-1].copy())  # faces seen from -z: orientation reversing
    fl = flatten_faces(g, np.arange(len(f)))
    assert shoelace(fl.polygon) > 0
    assert not fl.overlapping
    assert np.isclose(fl.area_2d, 1.0)
    up = _image_of_vertical(fl, v)
    assert abs(np.arctan2(up[0], up[1])) < 1e-6 and up[1] > 0


def _three_patch_grid():
    v, f = plane(8, 8)
    c = v[f].mean(axis=1)
    patch = np.where(c[:, 0] < 0.5, 0, np.where(c[:, 1] < 0.5, 1, 2))
    return Garment("three", v, f), patch, v


def test_boundary_tags_name_neighbours_and_corners_are_seam_ends():
    g, patch, v = _three_patch_grid()
    fl = flatten_faces(g, np.nonzero(patch == 0)[0], face_patch=patch)
    assert set(fl.boundary_tags.tolist()) == {1, 2, FREE_EDGE}
    corner_xyz = {tuple(np.round(v[fl.vertex_ids[fl.boundary[c]]], 6)) for c in fl.corners}
    assert corner_xyz == {(0.5, 0.0, 0.0), (0.5, 0.5, 0.0), (0.5, 1.0, 0.0)}
    # each tagged edge really lies on the seam with that neighbour
    b = fl.boundary
    for i, tag in enumerate(fl.boundary_tags):
        p, q = v[fl.vertex_ids[b[i]]], v[fl.vertex_ids[b[(i + 1) % len(b)]]]
        if tag == FREE_EDGE:
            assert not (np.isclose(p[0], 0.5) and np.isclose(q[0], 0.5))
        else:
            assert np.isclose(p[0], 0.5) and np.isclose(q[0], 0.5)
            assert (tag == 1) == (max(p[1], q[1]) <= 0.5 + 1e-9)


def test_two_patch_segment_corners_include_seam_ends_and_sharp_turns():
    g, patch, v = _three_patch_grid()
    fl = flatten_faces(g, np.nonzero(patch > 0)[0], face_patch=patch)
    assert set(fl.boundary_tags.tolist()) == {0, FREE_EDGE}
    corner_xyz = {tuple(np.round(v[fl.vertex_ids[fl.boundary[c]]], 6)) for c in fl.corners}
    # two seam ends, plus the rectangle's two other corners found as sharp turns
    assert corner_xyz == {(0.5, 0.0, 0.0), (0.5, 1.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0)}
    assert list(fl.corners) == sorted(fl.corners)


def test_non_disks_are_refused():
    tube = cylinder(closed=True)
    with pytest.raises(NotADiskError):
        flatten_faces(tube, np.arange(tube.n_faces))
    v, f = plane(6, 6)
    c = v[f].mean(axis=1)
    ring = np.nonzero(np.abs(c[:, :2] - 0.5).max(axis=1) > 0.2)[0]  # a square annulus
    with pytest.raises(NotADiskError):
        flatten_faces(Garment("g", v, f), ring)
    apart = np.nonzero((c[:, 0] < 0.3) | (c[:, 0] > 0.7))[0]  # two strips
    with pytest.raises(NotADiskError):
        flatten_faces(Garment("g", v, f), apart)


def test_warm_start_from_parts_reaches_the_same_flattening():
    g, patch, v = _three_patch_grid()
    parts = []
    for p in (0, 1):
        fl = flatten_faces(g, np.nonzero(patch == p)[0])
        parts.append((fl.vertex_ids, fl.uv))
    faces = np.nonzero(patch < 2)[0]
    ids = np.unique(g.faces[faces])
    warm = union_warm_start(ids, parts)
    assert warm is not None
    fl = flatten_faces(g, faces, face_patch=patch, iterations=5, warm_start=warm)
    assert np.abs(fl.stretch).max() < 1e-6
    assert not fl.overlapping


def test_fold_rings_widen_the_faces_counted_on_a_fold(monkeypatch):
    """A sheet creased at x = 0: with FOLD_RINGS 0 only the faces touching the crease count
    as on the fold; each ring adds the faces touching those."""
    import engine.geometry.flatten as flatten_mod
    from engine.geometry.flatten import fold_faces, garment_edges

    n = 8
    xs = np.linspace(-1.0, 1.0, n + 1)
    v = np.array([[x, y, abs(x) * 1.5] for y in np.linspace(0, 1, 5) for x in xs])  # a V: 113 deg crease
    f = []
    for j in range(4):
        for i in range(n):
            a = j * (n + 1) + i
            f += [[a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]]
    g = Garment("creased", v, np.array(f))
    everything = np.arange(len(f))
    counts = []
    for rings in (0, 1, 2):
        monkeypatch.setattr(flatten_mod, "FOLD_RINGS", rings)
        on = fold_faces(g, everything, garment_edges(g))
        x = v[np.array(f)][:, :, 0]
        assert on[np.isclose(np.abs(x).min(axis=1), 0.0)].all()  # the faces at the crease, always
        counts.append(int(on.sum()))
    assert counts[0] < counts[1] < counts[2]
    assert counts[0] == 2 * 2 * 4  # one column of quads each side of the crease, 4 rows, 2 triangles each

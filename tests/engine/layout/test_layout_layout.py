"""compute_layout on small synthetic garments (and the real skirt when present)."""

import numpy as np
import pytest

from engine.errors import SettingsError
from engine.layout import compute_layout, layout_stats
from engine.layout.dual_graph import build_dual_graph
from engine.layout.patch_topology import corners_per_patch, patch_boundaries, patch_topology
from engine.model import FREE_EDGE, Garment, PatchLayout, Settings
from meshes import symmetric_cylinder


def dome(n_around: int = 40, n_up: int = 14, radius: float = 0.2) -> Garment:
    """A spherical cap (doubly curved: no patch flattens exactly), opening downwards."""
    t = np.arange(n_around) * 2 * np.pi / n_around
    phi = np.linspace(0.25, 1.3, n_up + 1)  # polar angle from +y, a hole at the top
    v = np.array([[radius * np.sin(p) * np.cos(a), radius * np.cos(p), radius * np.sin(p) * np.sin(a)]
                  for p in phi for a in t])
    f = []
    for j in range(n_up):
        for i in range(n_around):
            a, b = j * n_around + i, j * n_around + (i + 1) % n_around
            c, d = a + n_around, b + n_around
            f += [[a, c, b], [b, c, d]]
    return Garment("dome", v, np.asarray(f, dtype=np.int64))


@pytest.fixture(scope="module")
def cylinder_layout():
    g = symmetric_cylinder()
    return g, compute_layout(g, 12)


def test_cylinder_patches_are_disks_with_few_corners(cylinder_layout):
    g, lay = cylinder_layout
    assert abs(lay.n_patches - 12) <= 0.15 * 12
    assert lay.face_patch.shape == (g.n_faces,)
    assert set(np.unique(lay.face_patch)) == set(range(lay.n_patches))
    graph = build_dual_graph(g.vertices, g.faces)
    top = patch_topology(graph, lay.face_patch)
    assert top.is_disk.all() and (top.loops == 1).all()
    corners = corners_per_patch(patch_boundaries(graph, lay.face_patch), lay.n_patches)
    assert corners.max() <= 8 and corners.min() >= 3
    # the statistics describe the cut as smoothed (sharp turns are geometric corners)
    cut = build_dual_graph(lay.vertices, g.faces)
    cut_corners = corners_per_patch(patch_boundaries(cut, lay.face_patch), lay.n_patches)
    assert cut_corners.max() <= 8 and cut_corners.min() >= 3
    assert lay.stats["all_disks"] and lay.stats["corners_max"] == cut_corners.max()


def test_cylinder_is_developable_so_patches_flatten_without_stretch(cylinder_layout):
    _g, lay = cylinder_layout
    assert lay.stats["within_2.5pct"] == 1.0
    assert lay.stats["worst_stretch"] < 0.01


def test_seams_cover_every_patch_boundary(cylinder_layout):
    g, lay = cylinder_layout
    nb = lay.neighbours()
    assert all(len(nb[p]) >= 1 for p in range(lay.n_patches))
    for s in lay.seams:
        assert s.patch_a != s.patch_b and s.length > 0
        assert s.patch_b == FREE_EDGE or s.patch_a < s.patch_b
    # total free-edge length = the two rims
    free = sum(s.length for s in lay.seams if s.patch_b == FREE_EDGE)
    rims = 2 * 40 * 2 * 0.15 * np.sin(np.pi / 40)
    assert np.isclose(free, rims)


def test_layout_is_deterministic():
    g = symmetric_cylinder(32, 12)
    a = compute_layout(g, 8)
    b = compute_layout(g, 8)
    assert np.array_equal(a.face_patch, b.face_patch)


def test_doubly_curved_dome_meets_the_stretch_target():
    g = dome()
    lay = compute_layout(g, 14)
    assert abs(lay.n_patches - 14) <= 0.15 * 14
    assert lay.stats["within_5pct"] >= 0.95
    assert lay.stats["all_disks"] and lay.stats["corners_max"] <= 8


def test_too_small_garment_is_refused_with_a_clear_message():
    g = symmetric_cylinder(10, 5)  # 100 faces
    with pytest.raises(SettingsError, match=r"100 faces, too few for 30 patches.*at most 5 patches"):
        compute_layout(g, 30)


def test_symmetric_layout_mirrors_about_x0():
    g = symmetric_cylinder(40, 12)
    lay = compute_layout(g, 10, Settings(symmetric=True))
    c = g.vertices[g.faces].mean(axis=1)
    from scipy.spatial import cKDTree

    _d, mirror = cKDTree(c).query(c * np.array([-1.0, 1.0, 1.0]))
    pairs = set(zip(lay.face_patch.tolist(), lay.face_patch[mirror].tolist()))
    # the mirror of a patch is one patch: the face pairs define a bijection of patches
    assert len(pairs) == lay.n_patches
    assert lay.stats["mirror_agreement"] == 1.0 and lay.stats["all_disks"]


def test_asymmetric_garment_refuses_symmetry():
    g = symmetric_cylinder()
    g.vertices = g.vertices + np.array([0.05, 0.0, 0.0])
    with pytest.raises(SettingsError, match="not mirror-symmetric"):
        compute_layout(g, 10, Settings(symmetric=True))


def test_layout_stats_counts_failing_faces_of_a_non_disk_patch():
    g = symmetric_cylinder(24, 8)
    stats = layout_stats(g, PatchLayout(face_patch=np.zeros(g.n_faces, dtype=np.int64), n_patches=1))
    assert stats["n_patches"] == 1 and not stats["all_disks"] and stats["loops_max"] == 2
    assert stats["within_5pct"] == 0.0 and stats["failed_faces"] == g.n_faces


def test_cancel_stops_the_layout():
    import threading

    from engine.errors import Cancelled

    ev = threading.Event()
    ev.set()
    with pytest.raises(Cancelled):
        compute_layout(symmetric_cylinder(24, 8), 4, cancel=ev)


def test_real_skirt_layout(shared_garments):
    from engine.mesh import load_garment

    g = load_garment(shared_garments / "skirt_fixed.obj", units="cm")
    lay = compute_layout(g, 30)
    s = lay.stats
    assert abs(s["n_patches"] - 30) <= 4
    assert s["all_disks"] and s["corners_max"] <= 8
    assert s["within_5pct"] >= 0.95

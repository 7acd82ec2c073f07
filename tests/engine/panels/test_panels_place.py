import numpy as np

from engine.model import Placement
from engine.panels.align import align_polygons
from engine.panels.place import GRAIN_TOLERANCE, cover_areas, place_panel
from engine.panels.rigid import compose, from_matrix, inverse
from engine.panels.shape import edge_lengths

L_SHAPE = np.array([[0, 0], [0.3, 0], [0.3, 0.1], [0.1, 0.1], [0.1, 0.5], [0, 0.5]])  # no symmetry


def _grain_ok(angle):
    a = (angle + np.pi) % (2 * np.pi) - np.pi
    return min(abs(a), np.pi - abs(a)) <= GRAIN_TOLERANCE + 1e-9


def test_placement_algebra_is_rigid():
    pts = np.random.default_rng(0).random((6, 2))
    for mirror in (False, True):
        p = Placement(mirror, 0.9, (0.3, -1.2))
        q = Placement(not mirror, -0.4, (2.0, 0.5))
        assert np.allclose(inverse(p).apply(p.apply(pts)), pts)
        assert np.allclose(compose(q, p).apply(pts), q.apply(p.apply(pts)))
        assert from_matrix(p.matrix()).mirror == mirror
        d0 = np.linalg.norm(pts[:, None] - pts[None], axis=-1)
        d1 = np.linalg.norm(p.apply(pts)[:, None] - p.apply(pts)[None], axis=-1)
        assert np.allclose(d0, d1)


def test_place_panel_recovers_a_known_placement():
    truth = Placement(False, np.radians(8), (0.7, 0.2))
    # the L shape is not convex: its segment is a fan of triangles from one corner
    target = truth.apply(L_SHAPE)
    from panel_fixtures import make_segment
    from engine.model import Garment
    tris = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]])
    g = Garment("L", np.c_[target, np.zeros(6)], tris)
    seg = make_segment(g, np.arange(4), np.zeros(4, np.int64), target, 0, "A", (0,))
    pl, gap, excess = place_panel(L_SHAPE, seg)
    assert gap < 1e-4 * 0.07 and excess < 1e-4 * 0.07
    assert np.allclose(pl.apply(L_SHAPE), target, atol=2e-3)
    assert np.allclose(edge_lengths(pl.apply(L_SHAPE)), edge_lengths(L_SHAPE))


def test_grain_limits_rotation_and_mirror_flag():
    # the target is the L turned by 90 degrees: the grain policy must refuse that turn
    turned = Placement(False, np.pi / 2, (0, 0)).apply(L_SHAPE)
    al = align_polygons(L_SHAPE, turned, allow_mirror=True, windows=(0.0, np.pi), half_width=GRAIN_TOLERANCE)
    assert _grain_ok(al.placement.angle)
    free = align_polygons(L_SHAPE, turned, allow_mirror=False, windows=None)
    assert free.overlap > 0.99 * 0.07
    mirrored = L_SHAPE * [-1, 1]
    no_mirror = align_polygons(L_SHAPE, mirrored[::-1], allow_mirror=False)
    assert not no_mirror.placement.mirror
    with_mirror = align_polygons(L_SHAPE, mirrored[::-1], allow_mirror=True)
    assert with_mirror.placement.mirror and with_mirror.overlap > 0.99 * 0.07 > no_mirror.overlap


def test_cover_areas_of_half_overlap():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    inter, gap, excess = cover_areas(sq, Placement(False, 0, (0.5, 0)), sq)
    assert np.allclose([inter, gap, excess], [0.5, 0.5, 0.5])

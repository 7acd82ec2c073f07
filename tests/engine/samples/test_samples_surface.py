"""The surface machinery under the sample garments: marching tetrahedra, cuts, tubes."""

from __future__ import annotations

import numpy as np
import pytest

from engine.samples.body import BodyMeasurements
from engine.samples.clip import Cut, EllipsoidCut, clip
from engine.samples.implicit import ProfileTube, SegmentTube, smooth_union
from engine.samples.isosurface import march
from engine.samples.surface import sample_grid
from samples_checks import boundary_loops, directed_edges_unique, edge_face_counts, n_components


def _area(v, f):
    t = v[f]
    return 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1).sum()


def _sphere(r=0.1, h=0.01):
    field = lambda p: np.linalg.norm(p, axis=1) - r
    values, origin = sample_grid(field, np.full(3, -r), np.full(3, r), h)
    return march(values, origin, h)


def test_march_makes_a_closed_outward_sphere():
    v, f = _sphere()
    _, counts = edge_face_counts(f)
    assert (counts == 2).all() and n_components(f) == 1
    assert directed_edges_unique(f)
    assert _area(v, f) == pytest.approx(4 * np.pi * 0.01, rel=0.03)
    t = v[f]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    assert ((n * t.mean(axis=1)).sum(axis=1) > 0).all()


def test_plane_and_ellipsoid_cuts_open_holes_along_their_edge():
    v, f = _sphere()
    hv, hf = clip(v, f, [Cut((0, 0, 0), (0, 1, 0))])
    assert boundary_loops(hf) == 1 and directed_edges_unique(hf)
    assert _area(hv, hf) == pytest.approx(0.5 * _area(v, f), rel=0.02)
    assert hv[:, 1].max() <= 1e-12  # nothing left above the plane
    ev, ef = clip(v, f, [EllipsoidCut((0.1, 0, 0), (0.05, 0.05, 0.05)), EllipsoidCut((-0.1, 0, 0), (0.05, 0.05, 0.05))])
    assert boundary_loops(ef) == 2 and n_components(ef) == 1


def test_limited_cut_leaves_the_far_surface_alone():
    v, f = _sphere()
    # A plane through the centre, but only within 0.06 of a point on the +x side.
    cv, cf = clip(v, f, [Cut((0.1, 0, 0), (1, 0, 0.0), radius=0.06)])
    assert boundary_loops(cf) == 0  # the plane x > 0.1 misses the sphere but for a point
    cv, cf = clip(v, f, [Cut((0.08, 0, 0), (1, 0, 0), radius=0.08)])
    assert boundary_loops(cf) == 1
    assert cv[:, 0].min() < -0.099  # the far side is still there


def test_tubes_have_the_asked_sections():
    t = ProfileTube(ys=[0, 0.5, 1.0], cx=[0, 0, 0], cz=[0, 0, 0], a=[0.2, 0.1, 0.2], b=[0.1, 0.05, 0.1])
    on = np.array([[0.1, 0.5, 0.0], [0.0, 0.5, 0.05], [0.2, 0.0, 0.0]])
    assert np.allclose(t(on), 0.0, atol=1e-12)
    assert t(np.array([[0.0, 0.5, 0.0]]))[0] < 0 < t(np.array([[0.0, 1.2, 0.0]]))[0]
    s = SegmentTube((0, 0, 0), (1, 0, 0), 0.1, 0.05, 0.1, 0.05)  # end cap as deep as the narrow axis
    assert np.allclose(s(np.array([[0.5, 0.1, 0.0], [0.5, 0.0, 0.05], [1.05, 0.0, 0.0]])), 0.0, atol=1e-12)
    u = smooth_union([t, s], 0.03)
    p = np.random.default_rng(0).uniform(-1, 1, (500, 3))
    assert (u(p) <= np.minimum(t(p), s(p)) + 1e-12).all()  # a fillet only adds material


@pytest.mark.parametrize("height", [1.5, 1.7, 1.95])
def test_body_landmarks_are_in_order(height):
    b = BodyMeasurements(height=height)
    ys = [0, b.ankle_y, b.knee_y, b.crotch_y, b.hip_y, b.waist_y, b.underbust_y, b.bust_y, b.armpit_y,
          b.shoulder_y, b.neck_y, b.height]
    assert ys == sorted(ys)
    assert 0.3 < 2 * b.shoulder_half_width / height * 1.7 < 0.45

"""Seam smoothing: cut lines slide along the surface onto smooth curves."""

import igl
import numpy as np

from engine.layout import compute_layout, seams_from_labels
from engine.layout.seam_smoothing import smooth_seams
from engine.model import Garment, Settings


def grid(n=24, bend=0.0):
    """A unit square of 2 n^2 triangles (alternating diagonals), rolled into a partial
    cylinder of curvature ``bend`` (0: flat, z = 0)."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    x, y = i.ravel() / n, j.ravel() / n
    if bend:
        v = np.c_[np.sin(bend * x) / bend, y, (1 - np.cos(bend * x)) / bend]
    else:
        v = np.c_[x, y, np.zeros_like(x)]
    f = []
    for a in range(n):
        for b in range(n):
            p, q, r, s = a * (n + 1) + b, (a + 1) * (n + 1) + b, (a + 1) * (n + 1) + b + 1, a * (n + 1) + b + 1
            f += [[p, q, r], [p, r, s]] if (a + b) % 2 == 0 else [[p, q, s], [q, r, s]]
    return Garment("grid", v.astype(float), np.asarray(f, dtype=np.int64))


def line_labels(g, n=24):
    """Two patches split by the line y = 0.3 + 0.4 x (face centroids in the unit square)."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    uv = np.c_[i.ravel() / n, j.ravel() / n]
    c = uv[g.faces].mean(axis=1)
    return (c[:, 1] > 0.3 + 0.4 * c[:, 0]).astype(np.int64), uv


def seam_offsets(vertices_uv, seam):
    """Distance of a seam's interior vertices from the line y = 0.3 + 0.4 x."""
    p = vertices_uv[seam.vertices[1:-1]]
    return np.abs(p[:, 1] - 0.3 - 0.4 * p[:, 0]) / np.hypot(1.0, 0.4)


def test_a_staircase_seam_becomes_nearly_straight_and_stays_in_the_plane():
    g = grid()
    labels, _ = line_labels(g)
    seams = [s for s in seams_from_labels(g, labels) if s.patch_b >= 0]
    assert len(seams) == 1
    v = smooth_seams(g.vertices, g.faces, seams)
    before = seam_offsets(g.vertices[:, :2], seams[0])
    after = seam_offsets(v[:, :2], seams[0])
    h = 1 / 24
    assert before.max() > 0.3 * h  # the mesh path zig-zags by a fair share of an edge
    assert after.max() < 0.6 * before.max() and after.mean() < 0.5 * before.mean()
    np.testing.assert_allclose(v[:, 2], 0.0, atol=1e-12)  # on the surface
    path = lambda x: np.linalg.norm(np.diff(x[seams[0].vertices], axis=0), axis=1).sum()  # noqa: E731
    assert path(v) < path(g.vertices)


def test_end_points_free_edges_and_faces_stay_valid_on_a_curved_surface():
    g = grid(bend=2.0)
    labels, _ = line_labels(g)
    seams = seams_from_labels(g, labels)
    v = smooth_seams(g.vertices, g.faces, seams)
    bnd = np.unique(igl.boundary_facets(g.faces)[0] if isinstance(igl.boundary_facets(g.faces), tuple)
                    else igl.boundary_facets(g.faces))
    np.testing.assert_array_equal(v[bnd], g.vertices[bnd])
    for s in seams:
        np.testing.assert_array_equal(v[s.vertices[[0, -1]]], g.vertices[s.vertices[[0, -1]]])
    moved = np.linalg.norm(v - g.vertices, axis=1) > 0
    assert moved.sum() > 10
    d2, _, _ = igl.point_mesh_squared_distance(v, g.vertices, g.faces)
    assert np.sqrt(d2).max() < 1e-9  # projected back onto the input surface
    e0, e1 = g.vertices[g.faces], v[g.faces]
    n0 = np.cross(e0[:, 1] - e0[:, 0], e0[:, 2] - e0[:, 0])
    n1 = np.cross(e1[:, 1] - e1[:, 0], e1[:, 2] - e1[:, 0])
    assert (np.einsum("ij,ij->i", n0, n1) > 0).all()  # no face flipped


def test_the_layout_carries_the_smoothed_cut_and_can_do_without():
    g = grid(n=20, bend=1.5)
    lay = compute_layout(g, 4)
    assert lay.vertices is not None and lay.vertices.shape == g.vertices.shape
    assert np.abs(lay.vertices - g.vertices).max() > 0
    for s in lay.seams:  # lengths measured on the cut that is sewn
        length = np.linalg.norm(np.diff(lay.vertices[s.vertices], axis=0), axis=1).sum()
        assert abs(s.length - length) < 1e-12
    raw = compute_layout(g, 4, Settings(smooth_seams=False))
    assert raw.vertices is None

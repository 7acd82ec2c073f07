"""The flattening's speed-ups keep its results: ARAP stopping at convergence, the
near-limit guard that gives such flattenings their full iterations, warm starts, and the
compiled polygon reduction."""

import numpy as np

from engine.geometry import flatten as F
from engine.geometry.flatten import flatten_faces, near_limits
from engine.geometry.polygon import ensure_ccw, reduce_polygon
from engine.model import Garment
from meshes import plane


def curved_sheet(n=14, bend=1.2):
    """A square sheet curled onto part of a sphere: ARAP has real work to do."""
    v, f = plane(n, n)
    p = v[:, :2] - 0.5
    r = 1.0 / bend
    rho = np.linalg.norm(p, axis=1)
    th = rho / r
    d = p / np.maximum(rho, 1e-12)[:, None]
    xyz = np.column_stack([0.5 + d[:, 0] * r * np.sin(th), r * (1 - np.cos(th)), 0.5 + d[:, 1] * r * np.sin(th)])
    return Garment("sheet", xyz, f)


def _iterations(run):
    before = F.ARAP_WORK["iterations"]
    out = run()
    return out, F.ARAP_WORK["iterations"] - before


def test_arap_stops_early_at_convergence_within_the_documented_distortion():
    g = curved_sheet()
    faces = np.arange(g.n_faces)
    full, n_full = _iterations(lambda: flatten_faces(g, faces, iterations=30))
    long, _ = _iterations(lambda: flatten_faces(g, faces, iterations=200))
    early, n_early = _iterations(lambda: flatten_faces(g, faces, iterations=30, tolerance=1e-6))
    assert n_full == 30
    assert 0 < n_early < 15  # an easy patch converges well before 30 iterations
    assert abs(early.distortion - long.distortion) <= 0.0025
    assert abs(early.distortion - full.distortion) <= 0.0025
    assert abs(early.compression - full.compression) <= F.NEAR_COMPRESSION
    assert not early.overlapping


def test_a_flattening_not_kept_early_gets_all_its_iterations_exactly():
    g = curved_sheet()
    faces = np.arange(g.n_faces)
    full = flatten_faces(g, faces, iterations=30)
    # limits the flattening is near (its own distortion and compression): the full run, exactly
    near = (full.distortion, full.compression - 0.01)
    assert near_limits(full, *near)
    judged = []

    def keep(fl):
        judged.append(fl)
        return not near_limits(fl, *near)

    guarded, n = _iterations(lambda: flatten_faces(g, faces, iterations=30, tolerance=1e-6, keep_early=keep))
    assert n == 30 and len(judged) == 1  # stopped early, judged, then given the rest
    assert np.array_equal(guarded.uv, full.uv) and guarded.compression == full.compression
    # far from the limits it stays stopped
    far = (full.distortion + 0.1, full.compression - 0.5)
    assert not near_limits(full, *far)
    _, n = _iterations(lambda: flatten_faces(g, faces, iterations=30, tolerance=1e-6,
                                             keep_early=lambda fl: not near_limits(fl, *far)))
    assert n < 30


def test_a_warm_start_from_the_parts_reaches_the_cold_flattening():
    g = curved_sheet()
    c = g.vertices[g.faces].mean(axis=1)
    patch = np.where(c[:, 0] < 0.5, 0, np.where(c[:, 2] < 0.5, 1, 2))
    parts = [flatten_faces(g, np.nonzero(patch == p)[0]) for p in (0, 1, 2)]
    faces = np.arange(g.n_faces)
    ids = np.unique(g.faces.reshape(-1))
    warm = F.union_warm_start(ids, [(fl.vertex_ids, fl.uv) for fl in parts])
    assert warm is not None
    cold = flatten_faces(g, faces, iterations=30)
    hot = flatten_faces(g, faces, iterations=30, warm_start=warm)
    assert abs(hot.distortion - cold.distortion) <= 0.0025
    assert abs(hot.compression - cold.compression) <= F.NEAR_COMPRESSION
    assert abs(hot.area_2d - cold.area_2d) <= 1e-3 * cold.area_2d


def _reduce_reference(poly, k):
    """The numpy Visvalingam reduction the compiled kernel replaced."""
    p = ensure_ccw(np.asarray(poly, dtype=float))
    while len(p) > k:
        prev, nxt = np.roll(p, 1, axis=0), np.roll(p, -1, axis=0)
        tri = np.abs((p[:, 0] - prev[:, 0]) * (nxt[:, 1] - prev[:, 1])
                     - (nxt[:, 0] - prev[:, 0]) * (p[:, 1] - prev[:, 1]))
        p = np.delete(p, int(np.argmin(tri)), axis=0)
    return p


def test_polygon_reduction_is_the_numpy_one():
    rng = np.random.default_rng(3)
    for n in (5, 12, 80):
        ang = np.sort(rng.uniform(0, 2 * np.pi, n))
        poly = np.c_[np.cos(ang), np.sin(ang)] * rng.uniform(0.5, 1.5, (n, 1))
        for k in (3, 4, 5, n + 1):
            assert np.array_equal(reduce_polygon(poly[::-1], k), _reduce_reference(poly[::-1], k))
    square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1], [0.5, 1.0]])  # a tie: the first goes
    assert np.array_equal(reduce_polygon(square, 4), _reduce_reference(square, 4))

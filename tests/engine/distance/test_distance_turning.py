"""Turning-function distance: exact vs fast, invariances, mirroring."""

import numpy as np
import pytest

from engine.distance import (mirror_polygon, turning_distance_exact, turning_distance_matrices, turning_distance_matrix,
                             turning_function)
from engine.distance.exact import critical_shifts, shift_objective
from engine.distance.turning_function import merged_turning, mirrored_turning, turning_functions


def random_polygon(rng, n):
    """A random star-shaped (hence simple) counter-clockwise polygon."""
    gaps = rng.uniform(0.3, 1.0, n)
    ang = np.cumsum(gaps) / gaps.sum() * 2 * np.pi
    r = rng.uniform(0.5, 1.5, n)
    return np.c_[r * np.cos(ang), r * np.sin(ang)]


L_SHAPE = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 3], [0, 3]], dtype=float)


def test_turning_function_of_a_square():
    tf = turning_function(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float))
    assert np.allclose(tf.breaks, [0, 0.25, 0.5, 0.75, 1.0])
    assert np.allclose(tf.values, [0, np.pi / 2, np.pi, 3 * np.pi / 2])
    assert np.isclose(tf.total, 2 * np.pi)


def test_clockwise_input_is_reoriented():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert np.isclose(turning_function(sq[::-1]).total, 2 * np.pi)


def test_fast_agrees_with_exact_on_random_polygons():
    rng = np.random.default_rng(7)
    A = [random_polygon(rng, int(rng.integers(3, 13))) for _ in range(12)]
    B = [random_polygon(rng, int(rng.integers(3, 13))) for _ in range(12)]
    exact = np.array([[turning_distance_exact(a, b) for b in B] for a in A])
    fast = turning_distance_matrix(A, B)
    assert np.abs(fast - exact).max() < 1e-3
    assert exact.min() > 0.01  # the polygons do differ: the test is not vacuous


def test_exact_minimum_lies_at_a_critical_shift():
    # h is concave between events, so no dense shift beats the best event.
    rng = np.random.default_rng(3)
    P, Q = random_polygon(rng, 6), random_polygon(rng, 5)
    A, B = turning_function(P), turning_function(Q)
    events = shift_objective(A, B, critical_shifts(A, B)).min()
    dense = shift_objective(A, B, np.linspace(0, 1, 20001, endpoint=False)).min()
    assert events <= dense + 1e-12


def test_zero_for_rotated_shifted_scaled_and_restarted_copies():
    rng = np.random.default_rng(11)
    P = random_polygon(rng, 9)
    c, s = np.cos(0.7), np.sin(0.7)
    Q = 3.5 * P @ np.array([[c, -s], [s, c]]).T + [4.0, -2.0]
    Q = np.roll(Q, 4, axis=0)
    assert turning_distance_exact(P, Q) < 1e-9
    assert turning_distance_matrix([P], [Q])[0, 0] < 1e-6
    # resampled copies too (their straight vertices are dropped), and on the grid path
    big = np.vstack([np.linspace(P[i], P[(i + 1) % 9], 8, endpoint=False) for i in range(9)])
    big_q = np.roll(2.0 * big @ np.array([[c, -s], [s, c]]).T, 17, axis=0)
    assert turning_distance_matrix([big], [big_q])[0, 0] < 1e-6
    assert turning_distance_matrix([P], [Q], refine_max_vertices=3)[0, 0] < 1e-6


def test_mirror_of_an_l_shape():
    M = mirror_polygon(L_SHAPE)
    assert turning_function(M).total > 0  # still counter-clockwise
    assert turning_distance_exact(L_SHAPE, M) > 0.1
    assert turning_distance_matrix([L_SHAPE], [M])[0, 0] > 0.1
    assert turning_distance_matrix([L_SHAPE], [M], mirror=True)[0, 0] < 1e-6


def test_distance_is_symmetric():
    rng = np.random.default_rng(5)
    P, Q = random_polygon(rng, 7), random_polygon(rng, 4)
    assert np.isclose(turning_distance_exact(P, Q), turning_distance_exact(Q, P), atol=1e-9)


def test_mixed_sizes_up_to_20_vertices_agree_with_exact_with_the_coarse_settings():
    # Real coarse polygons have 3..20 corners; tiles group them by vertex count and pad
    # the shorter ones with zero-weight vertices: results must still be the exact ones.
    from engine.distance.segment_distance import COARSE_REFINE_MAX_VERTICES

    rng = np.random.default_rng(21)
    A = [random_polygon(rng, int(n)) for n in rng.integers(3, 21, 14)]
    B = [random_polygon(rng, int(n)) for n in rng.integers(3, 21, 11)]
    exact = np.array([[turning_distance_exact(a, b) for b in B] for a in A])
    fast = turning_distance_matrix(A, B, refine_max_vertices=COARSE_REFINE_MAX_VERTICES)
    assert np.abs(fast - exact).max() < 1e-9
    exact_m = np.array([[turning_distance_exact(mirror_polygon(a), b) for b in B] for a in A])
    fast_m = turning_distance_matrix(A, B, mirror=True, refine_max_vertices=COARSE_REFINE_MAX_VERTICES)
    assert np.abs(fast_m - exact_m).max() < 1e-9


def test_direct_and_mirrored_together_equal_the_separate_calls():
    rng = np.random.default_rng(4)
    small = [random_polygon(rng, int(n)) for n in rng.integers(3, 10, 5)]
    big = [np.vstack([np.linspace(p[i], p[(i + 1) % len(p)], 9, endpoint=False) for i in range(len(p))])
           for p in small[:2]]
    A, B = small[:3] + big[:1], small[2:] + big[1:]  # small x small, small x large, large x all
    direct, mirrored = turning_distance_matrices(A, B, (False, True))
    assert np.allclose(direct, turning_distance_matrix(A, B), atol=1e-12)
    assert np.allclose(mirrored, turning_distance_matrix(A, B, mirror=True), atol=1e-12)
    assert np.allclose(mirrored[:3, :3], [[turning_distance_exact(mirror_polygon(a), b) for b in B[:3]] for a in A[:3]],
                       atol=1e-9)


def test_resampled_polygons_are_exact_as_their_corner_polygons():
    # Straight vertices are dropped before choosing a method: a resampled outline is as
    # small, and as exact, as its corner polygon.
    rng = np.random.default_rng(8)
    P = [random_polygon(rng, int(n)) for n in rng.integers(4, 9, 6)]
    dense = [np.vstack([np.linspace(p[i], p[(i + 1) % len(p)], 6, endpoint=False) for i in range(len(p))]) for p in P]
    exact = np.array([[turning_distance_exact(a, b) for b in P[3:]] for a in P[:3]])
    assert np.abs(turning_distance_matrix(dense[:3], dense[3:]) - exact).max() < 1e-9


def convex_polygon(rng, n):
    """A random convex counter-clockwise polygon (an ellipse's points at random angles)."""
    ang = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    return np.c_[rng.uniform(1.0, 2.0) * np.cos(ang), np.sin(ang)]


def test_default_path_agrees_with_exact_within_1e3_on_random_polygons_up_to_100_vertices():
    # Jagged (star-shaped) and convex polygons of 17-100 vertices take the large-pair path
    # (the grid bound and exact local sweeps), a few of them against near copies of
    # themselves: every distance within 1e-3 of the reference and never below it.
    rng = np.random.default_rng(17)
    for make in (random_polygon, convex_polygon):
        A = [make(rng, int(n)) for n in rng.integers(17, 101, 6)]
        B = [make(rng, int(n)) for n in rng.integers(17, 101, 5)] + [A[0] + 1e-6 * rng.standard_normal(A[0].shape)]
        direct, mirrored = turning_distance_matrices(A, B, (False, True))
        for fast, mir in ((direct, False), (mirrored, True)):
            exact = np.array([[turning_distance_exact(mirror_polygon(a) if mir else a, b) for b in B] for a in A])
            assert (fast - exact).max() <= 1e-3 and (fast - exact).min() > -1e-9
        assert direct[0, -1] < 1e-2  # the near copy


def test_a_looser_tolerance_is_kept():
    rng = np.random.default_rng(19)
    A = [random_polygon(rng, int(n)) for n in rng.integers(40, 81, 4)]
    B = [random_polygon(rng, int(n)) for n in rng.integers(40, 81, 4)]
    exact = np.array([[turning_distance_exact(a, b) for b in B] for a in A])
    loose = turning_distance_matrix(A, B, tolerance=2e-2)
    assert (loose - exact).max() <= 2e-2 and (loose - exact).min() > -1e-9


def test_batched_turning_functions_equal_the_single_ones():
    rng = np.random.default_rng(9)
    polys = [random_polygon(rng, int(n)) for n in rng.integers(3, 30, 20)]
    polys += [p[::-1] for p in polys[:5]]  # clockwise: reversed
    polys += [np.vstack([L_SHAPE, L_SHAPE[:1]]), np.repeat(L_SHAPE, 2, axis=0)]  # closing copy, repeats
    for a, b in zip((turning_function(p) for p in polys), turning_functions(polys)):
        assert a.n == b.n and np.isclose(a.total, b.total, atol=1e-12)
        assert np.allclose(a.breaks, b.breaks, atol=1e-14) and np.allclose(a.values, b.values, atol=1e-12)
        assert np.allclose(a.jumps, b.jumps, atol=1e-12)
    with pytest.raises(ValueError, match="at least 3 distinct vertices"):
        turning_functions([L_SHAPE, np.array([[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]])])


def test_mirrored_and_merged_turning_functions_keep_the_distance():
    rng = np.random.default_rng(10)
    P, Q = random_polygon(rng, 7), random_polygon(rng, 5)
    A, B = turning_function(P), turning_function(Q)
    derived, recomputed = mirrored_turning(A), turning_function(mirror_polygon(P))
    h_derived = shift_objective(derived, B, critical_shifts(derived, B)).min()
    assert np.isclose(h_derived, shift_objective(recomputed, B, critical_shifts(recomputed, B)).min(), atol=1e-12)
    dense = np.vstack([np.linspace(P[i], P[(i + 1) % 7], 5, endpoint=False) for i in range(7)])
    M = merged_turning(turning_function(dense))
    assert M.n == 7 and np.isclose(M.total, A.total)
    s = np.linspace(0, 1, 50, endpoint=False)
    assert np.allclose(shift_objective(M, B, s), shift_objective(turning_function(dense), B, s), atol=1e-12)


def test_progress_reaches_one_and_cancel_stops():
    from engine.errors import Cancelled
    from engine.progress import CancelToken

    rng = np.random.default_rng(12)
    A = [random_polygon(rng, int(n)) for n in rng.integers(3, 40, 10)]
    seen = []
    turning_distance_matrices(A, A, (False, True), progress=lambda f, m: seen.append(f))
    assert seen and seen[-1] == pytest.approx(1.0) and all(b >= a for a, b in zip(seen, seen[1:]))
    token = CancelToken()
    token.cancel()
    with pytest.raises(Cancelled):
        turning_distance_matrices(A, A, (False, True), cancel=token)


def test_pairs_with_unequal_total_turning_fall_back_to_the_reference():
    # A bow tie turns by 0, not 2 pi: phi is not periodic and the sweep does not apply.
    bow_tie = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], dtype=float)
    assert abs(turning_function(bow_tie).total) < 1e-9
    A, B = [bow_tie, L_SHAPE], [L_SHAPE, bow_tie]
    for mirror in (False, True):
        exact = [[turning_distance_exact(mirror_polygon(a) if mirror else a, b) for b in B] for a in A]
        assert np.allclose(turning_distance_matrix(A, B, mirror=mirror), exact, atol=1e-6)  # sqrt of 1e-15 noise


def test_candidate_windows_merge_close_cells_and_wrap_around():
    from engine.distance.turning_kernels import candidate_windows
    N = 16
    M = np.ones((3, N))
    M[0, [0, 15]] = 0.0         # points 0 and 15: cells 14, 15 and 15, 0 -> one window 14 .. 16
    M[1, [4, 6, 11]] = 0.0      # cells 3-4 and 5-6 merge (gap 0); 10-11 apart
    M[2, 9] = 0.5               # only between lo and hi
    wp, d0, d1 = candidate_windows(M, np.array([-np.inf, -np.inf, 0.4]), np.array([0.1, 0.1, 0.6]),
                                   np.array([-1, 4, -1]), 1)
    assert list(zip(wp, d0, d1)) == [(0, 14, 16), (1, 3, 6), (1, 10, 11), (2, 8, 9)]
    # The extra point alone makes a window; no candidate, no window.
    wp, d0, d1 = candidate_windows(np.ones((2, N)), np.full(2, -np.inf), np.full(2, 0.1), np.array([7, -1]), 1)
    assert list(zip(wp, d0, d1)) == [(0, 6, 7)]


def test_two_threads_at_once_get_the_serial_results():
    # The window runs engine work in worker threads; the kernels split their work over
    # a shared thread pool: two matrices computed at once must equal one at a time.
    import threading
    rng = np.random.default_rng(23)
    A = [random_polygon(rng, int(n)) for n in rng.integers(17, 80, 8)]
    B = [random_polygon(rng, int(n)) for n in rng.integers(17, 80, 9)]
    want = turning_distance_matrices(A, B, (False, True))
    got = [None, None]

    def work(k):
        got[k] = turning_distance_matrices(A, B, (False, True))

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g in got:
        assert all(np.array_equal(x, y) for x, y in zip(g, want))


# ------------------------------------------------------------------ an independent oracle
# Written from the definition alone (Arkin et al. 1991), sharing no code with
# engine/distance/turning.py: its own turning function, the integrals evaluated exactly at
# each of a dense set of shifts (between the merged breakpoints both step functions are
# constant), the best rotation in closed form, then the best shifts refined on finer grids.


def _own_turning(poly):
    """(breaks (n + 1,), directions (n,), total turning) of a counter-clockwise polygon."""
    p = np.asarray(poly, dtype=float)
    edges = np.roll(p, -1, axis=0) - p  # edge i runs from vertex i to vertex i + 1
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    heading = np.arctan2(edges[:, 1], edges[:, 0])
    turn = np.angle(np.exp(1j * (np.roll(heading, -1) - heading)))  # at the end of each edge, in (-pi, pi]
    directions = heading[0] + np.r_[0.0, np.cumsum(turn[:-1])]
    breaks = np.r_[0.0, np.cumsum(lengths)] / lengths.sum()
    return breaks, directions, float(turn.sum())


def _own_theta(tf, x):
    """theta at arc lengths x in [0, 2): theta(x + 1) = theta(x) + total."""
    breaks, directions, total = tf
    whole = np.floor(x)
    i = np.clip(np.searchsorted(breaks, x - whole, side="right") - 1, 0, len(directions) - 1)
    return directions[i] + total * whole


def _own_objective(ta, tb, shifts):
    """min over the rotation c of integral_0^1 (thetaA(s + t) - thetaB(s) + c)^2 ds, at each shift t."""
    t = np.asarray(shifts, dtype=float)[:, None]
    cuts = np.sort(np.hstack([np.mod(ta[0][None, :] - t, 1.0), np.broadcast_to(tb[0], (len(t), len(tb[0])))]), axis=1)
    width = np.diff(cuts, axis=1)
    mid = (cuts[:, :-1] + cuts[:, 1:]) / 2
    f = _own_theta(ta, mid + t) - _own_theta(tb, mid)
    mean = (width * f).sum(axis=1)
    return (width * f * f).sum(axis=1) - mean ** 2  # c = -mean is the best rotation


def _oracle_distance(P, Q, coarse=20000, keep=12, levels=3):
    ta, tb = _own_turning(P), _own_turning(Q)
    shifts = (np.arange(coarse) + 0.5) / coarse
    h = _own_objective(ta, tb, shifts)
    step = 1.0 / coarse
    best = h.min()
    starts = shifts[np.argsort(h)[:keep]]
    for _ in range(levels):  # finer and finer grids around the best shifts found so far
        fine = (starts[:, None] + np.linspace(-1.5 * step, 1.5 * step, 61)[None, :]).ravel() % 1.0
        hf = _own_objective(ta, tb, fine)
        best = min(best, hf.min())
        starts = fine[np.argsort(hf)[:keep]]
        step /= 20
    return float(np.sqrt(max(best, 0.0)))


def _own_mirror(P):
    Q = np.array(P, dtype=float)
    Q[:, 0] = -Q[:, 0]
    return Q[::-1]


def test_fast_distance_agrees_with_an_independent_brute_force_oracle():
    rng = np.random.default_rng(29)
    small = [random_polygon(rng, int(n)) for n in rng.integers(3, 13, 6)]  # the exact small-pair path
    large = [random_polygon(rng, int(n)) for n in rng.integers(17, 45, 3)]  # the grid-bound path
    A, B = small[:3] + large[:1], small[3:] + large[1:]
    direct, mirrored = turning_distance_matrices(A, B, (False, True))
    oracle = np.array([[_oracle_distance(a, b) for b in B] for a in A])
    oracle_m = np.array([[_oracle_distance(_own_mirror(a), b) for b in B] for a in A])
    assert oracle.min() > 0.05  # the polygons differ: the comparison is not vacuous
    # the oracle's refined shifts reach the minimum to ~1e-8; the fast path is exact on
    # small pairs and never below, at most its 1e-3 tolerance above, on large ones
    for fast, want in ((direct, oracle), (mirrored, oracle_m)):
        assert np.abs(fast[:3, :3] - want[:3, :3]).max() < 1e-6, np.abs(fast - want)
        assert (fast - want).min() > -1e-6 and (fast - want).max() < 1e-3 + 1e-6, fast - want

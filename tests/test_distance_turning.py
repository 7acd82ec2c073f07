"""Turning-function distance: exact vs fast, invariances, mirroring."""

import numpy as np

from engine.distance.turning import (critical_shifts, mirror_polygon, shift_objective, turning_distance_exact,
                                     turning_distance_matrix, turning_function)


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
    # large polygons (grid path, no exact refinement) also see the copy as identical
    big = np.vstack([np.linspace(P[i], P[(i + 1) % 9], 8, endpoint=False) for i in range(9)])
    big_q = np.roll(2.0 * big @ np.array([[c, -s], [s, c]]).T, 17, axis=0)
    assert turning_distance_matrix([big], [big_q])[0, 0] < 1e-3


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
    # Real coarse polygons have 3..20 corners; blocks are processed in order of vertex
    # count with the padding corners masked: results must still be the exact ones.
    from engine.distance.segment_distance import COARSE_REFINE_MAX_VERTICES, COARSE_WINDOW

    rng = np.random.default_rng(21)
    A = [random_polygon(rng, int(n)) for n in rng.integers(3, 21, 14)]
    B = [random_polygon(rng, int(n)) for n in rng.integers(3, 21, 11)]
    exact = np.array([[turning_distance_exact(a, b) for b in B] for a in A])
    fast = turning_distance_matrix(A, B, refine_max_vertices=COARSE_REFINE_MAX_VERTICES, window=COARSE_WINDOW)
    assert np.abs(fast - exact).max() < 1e-3
    assert np.all(fast >= exact - 1e-9)  # refined values are achieved by a shift: never below the optimum
    exact_m = np.array([[turning_distance_exact(mirror_polygon(a), b) for b in B] for a in A])
    fast_m = turning_distance_matrix(A, B, mirror=True, refine_max_vertices=COARSE_REFINE_MAX_VERTICES,
                                     window=COARSE_WINDOW)
    assert np.abs(fast_m - exact_m).max() < 1e-3

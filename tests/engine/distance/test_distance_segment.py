"""Seam-aware segment distance D over Segments."""

import numpy as np

from engine.distance import distance_matrix, distance_matrix_with_mirror, scale_distance
from engine.distance import mirror_polygon
from segment_fixtures import segment

L_SHAPE = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 3], [0, 3]], dtype=float)


def test_scale_term_is_symmetric_and_zero_on_equal_areas():
    a, b = np.array([1.0, 2.0, 0.5]), np.array([2.0, 1.0])
    S = scale_distance(a, b)
    assert np.allclose(S, scale_distance(b, a).T)
    assert S[0, 1] == 0.0 and np.isclose(S[0, 0], np.log(2.0))


def test_mirrored_l_shape_matches_only_with_mirror_allowed():
    mirrored = L_SHAPE.copy()
    mirrored[:, 0] *= -1
    mirrored = mirrored[::-1]
    A, B = [segment(L_SHAPE, 0)], [segment(mirrored + 5.0, 0, "B")]
    D, flip = distance_matrix_with_mirror(A, B, allow_mirror=True)
    assert D[0, 0] < 1e-6 and flip[0, 0]
    D2, flip2 = distance_matrix_with_mirror(A, B, allow_mirror=False)
    assert D2[0, 0] > 0.1 and not flip2[0, 0]


def test_blend_of_levels_and_scale_penalty():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    A = [segment(square, 0), segment(L_SHAPE, 1)]
    B = [segment(2.0 * square, 0, "B"), segment(L_SHAPE, 1, "B")]
    D = distance_matrix(A, B, lam=0.2, beta=1.0)
    assert np.isclose(D[0, 0], np.log(4.0), atol=1e-6)  # same shape, 4x area
    assert D[1, 1] < 1e-6
    D0 = distance_matrix(A, B, lam=0.2, beta=0.0)
    assert D0[0, 0] < 1e-6 and D0[0, 1] > 0.1
    # lam weights the coarse level: the blend lies between the two levels' values
    fine = distance_matrix(A, B, lam=0.0, beta=0.0)
    coarse = distance_matrix(A, B, lam=1.0, beta=0.0)
    mid = distance_matrix(A, B, lam=0.5, beta=0.0)
    assert np.allclose(mid, 0.5 * (fine + coarse), atol=1e-9)


def wavy_outline(rng, n):
    """A lobed outline of n unevenly spaced, slightly noisy points (like a flattened
    region's boundary at mesh resolution): the FFT estimate alone is off by more than 1e-3
    on most pairs of these (measured: 72%, up to 1e-2)."""
    t = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    r = 1.0 + sum(rng.uniform(-0.15, 0.15) * np.cos(k * t + rng.uniform(0, 2 * np.pi)) for k in range(2, 6))
    r += 0.01 * rng.standard_normal(n)
    return np.c_[rng.uniform(0.6, 1.4) * r * np.cos(t), r * np.sin(t)]


def test_segment_distance_is_within_1e3_of_the_exact_turning_distance():
    # The production path (both levels, both placements) on outlines of 40-120 points:
    # D_shape within (1 - lam) 1e-3 + lam 1e-3 of the same blend of exact distances.
    from engine.distance import turning_distance_exact
    rng = np.random.default_rng(5)
    A = [segment(wavy_outline(rng, int(n)), k, "A", per_edge=1) for k, n in enumerate(rng.integers(40, 121, 5))]
    B = [segment(wavy_outline(rng, int(n)), k, "B", per_edge=1) for k, n in enumerate(rng.integers(40, 121, 4))]
    lam = 0.2
    D, mirrored = distance_matrix_with_mirror(A, B, lam=lam, beta=0.0)
    for i, a in enumerate(A):
        for j, b in enumerate(B):
            pa, pb = a.flattening.polygon, b.flattening.polygon
            ca, cb = a.flattening.coarse_polygon, b.flattening.coarse_polygon
            best = min((1 - lam) * turning_distance_exact(mirror_polygon(pa) if m else pa, pb)
                       + lam * turning_distance_exact(mirror_polygon(ca) if m else ca, cb) for m in (False, True))
            assert -1e-9 < D[i, j] - best <= 1e-3, (i, j, D[i, j], best)

import numpy as np
import pytest

from engine.geometry.polygon import ensure_ccw, signed_area

from engine.panels.shape import canonical_order, is_simple, problems, validity_penalty
from engine.panels.turning import TurningSet, TurningTarget, step_function

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
BOWTIE = np.array([[0, 0], [1, 1], [1, 0], [0, 1.0]])


def test_simplicity():
    assert is_simple(SQUARE)
    assert not is_simple(BOWTIE)
    assert not is_simple(np.array([[0, 0], [2, 0], [1, 0], [1, 1.0]]))  # folds back on itself
    assert is_simple(np.array([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2.0]]))  # concave is fine


def test_penalties():
    assert validity_penalty(SQUARE, 0.03) == 0.0
    assert validity_penalty(SQUARE[::-1], 0.03) >= 1e3  # clockwise
    assert validity_penalty(BOWTIE, 0.03) >= 1e3
    short = np.array([[0, 0], [1, 0], [1, 1], [0.99, 1], [0, 1.0]])
    assert 0 < validity_penalty(short, 0.03) < 1e3
    assert any("shorter" in p for p in problems(short, 0.03))
    assert problems(SQUARE, 0.03) == []


def test_orientation_helpers():
    assert signed_area(SQUARE) == pytest.approx(1.0)
    assert signed_area(ensure_ccw(SQUARE[::-1])) == pytest.approx(1.0)
    rolled = canonical_order(np.roll(SQUARE, 2, axis=0))
    assert np.allclose(rolled[0], [0, 0])


def turning_distance(p, q):
    """The fit's exact turning distance from polygon p to target q."""
    return TurningTarget.of(q).exact_distance(step_function(p))


def test_turning_distance_invariances():
    rect = np.array([[0, 0], [0.4, 0], [0.4, 0.6], [0, 0.6]])
    c, s = np.cos(0.7), np.sin(0.7)
    moved = rect @ np.array([[c, -s], [s, c]]).T * 3.0 + [5, -2]
    assert turning_distance(np.roll(moved, 1, axis=0), rect) < 1e-6  # exact shift refinement
    assert turning_distance(rect, rect) < 1e-9
    tri = np.array([[0, 0], [1, 0], [0.5, 1.0]])
    assert turning_distance(tri, rect) > 0.3


def test_step_function_total_turn():
    breaks, values = step_function(np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]]))
    assert breaks[0] == 0.0 and breaks[-1] == 1.0
    assert values[-1] - values[0] == pytest.approx(1.5 * np.pi)  # four sides, last one at 3/2 pi


def test_the_fits_turning_distance_matches_the_reference():
    from engine.distance import turning_distance_exact

    rng = np.random.default_rng(1)
    th = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    for trial in range(4):
        r = 0.3 * (1 + 0.3 * np.sin(3 * th + trial))
        seg = np.c_[r * np.cos(th), 1.5 * r * np.sin(th)]
        panel = np.array([[0, 0], [0.5, 0.02], [0.55, 0.7], [0.2, 0.9], [-0.1, 0.5]]) + rng.normal(0, 0.05, (5, 2))
        assert turning_distance(panel, seg) == pytest.approx(turning_distance_exact(panel, seg), abs=1e-9)


def test_turning_set_equals_the_single_exact_distances():
    from engine.distance import turning_distance_exact

    rng = np.random.default_rng(3)
    th = np.linspace(0, 2 * np.pi, 120, endpoint=False)
    polys = []
    for i in range(4):
        r = 0.3 * (1 + 0.25 * np.sin(3 * th + i))
        polys.append(np.c_[r * np.cos(th), 1.3 * r * np.sin(th)][:: (1 if i % 2 == 0 else 12)])
    tset = TurningSet([TurningTarget.of(p) for p in polys])
    for k in (4, 5):
        panel = np.array([[0, 0], [0.5, 0.02], [0.55, 0.7], [0.2, 0.9], [-0.1, 0.5]])[:k] + rng.normal(0, 0.03, (k, 2))
        d = tset.distances(step_function(panel))
        for di, p in zip(d, polys):
            assert di == pytest.approx(turning_distance_exact(panel, p), abs=1e-9)

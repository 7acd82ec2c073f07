"""Misfit of an outline to a simple panel, and the grain-true mismatch of a pair."""

import numpy as np

from engine.distance import turning_distance_exact
from engine.segments.misfit import outline_misfit, pair_mismatch, segment_misfits
from segment_fixtures import segment


def rect(w, h, x=0.0, y=0.0):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])


L_SHAPE = np.array([[0, 0], [0.3, 0], [0.3, 0.1], [0.1, 0.1], [0.1, 0.3], [0, 0.3]])
# a right-angled "flag": a unit square with a triangle cut from its top-right
FLAG = np.array([[0, 0], [0.2, 0], [0.2, 0.12], [0.12, 0.2], [0, 0.2]])


def test_simple_panels_have_no_misfit_and_an_l_shape_has_much():
    assert outline_misfit(rect(0.3, 0.2)) < 1e-9
    assert outline_misfit(np.array([[0, 0], [0.4, 0], [0.3, 0.2], [0.1, 0.25]])) < 1e-9  # any convex 4-gon
    assert outline_misfit(FLAG) < 1e-9  # a convex 5-gon
    m = outline_misfit(L_SHAPE)
    assert 0.15 < m < 1.0
    # a wavy edge costs in proportion to its waves
    x = np.linspace(0, 0.3, 61)
    wavy = np.vstack([np.c_[x, 0.01 * np.sin(x * 80)], [[0.3, 0.2], [0, 0.2]]])
    assert 0.0 < outline_misfit(wavy) < 0.1


def test_segment_misfits_use_the_stored_value_when_there_is_one():
    s = segment(L_SHAPE, 0)
    assert segment_misfits([s])[0] == outline_misfit(s.flattening.polygon)
    s.misfit = 0.123
    assert segment_misfits([s])[0] == 0.123


def test_a_tall_and_a_wide_rectangle_are_alike_to_the_turning_distance_but_not_on_the_grain():
    tall, wide = rect(0.1, 0.3), rect(0.3, 0.1)
    assert turning_distance_exact(tall, wide) < 1e-9  # rotation-blind
    x = pair_mismatch([segment(tall, 0)], [segment(wide, 0, "B"), segment(rect(0.1, 0.3, 1.0, 2.0), 1, "B")])
    # overlap of the centred rectangles: 0.1 x 0.1 of 0.03 each -> 1 - 2 * 0.01 / 0.06
    assert abs(x[0, 0] - (1 - 0.01 / 0.03)) < 0.05
    assert x[0, 1] < 0.03  # the same rectangle elsewhere in its flattening


def test_upside_down_always_and_face_down_only_when_mirroring_is_allowed():
    flag = segment(FLAG, 0)
    upside_down = segment(-FLAG, 0, "B")
    mirrored = segment((FLAG * [-1, 1])[::-1], 1, "B")
    x = pair_mismatch([flag], [upside_down, mirrored], allow_mirror=True)
    assert x.max() < 0.03
    x = pair_mismatch([flag], [upside_down, mirrored], allow_mirror=False)
    assert x[0, 0] < 0.03 and x[0, 1] > 0.05

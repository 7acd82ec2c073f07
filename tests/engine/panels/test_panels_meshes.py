"""Checks that the hand-built garments and flattenings of the panel, reconstruction,
metrics and assembly tests are right (tests/panel_fixtures.py: planar sheets, whose
flattening is the identity; meshes.cylinder_strip, whose flattening is the unrolled strip)."""

from __future__ import annotations

import numpy as np

from engine.model import FREE_EDGE
from meshes import cylinder_strip
from panel_fixtures import flat_sheet, make_flattening, split_sheet


def test_flat_sheet_flattening_is_ccw_and_free():
    g, uv = flat_sheet()
    fl = make_flattening(g, np.arange(g.n_faces), np.zeros(g.n_faces, np.int64), uv)
    poly = fl.polygon
    area = 0.5 * np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    assert np.isclose(area, 0.24) and np.isclose(fl.area_3d, 0.24)
    assert np.all(fl.boundary_tags == FREE_EDGE) and len(fl.corners) == 0


def test_split_sheet_tags_point_across_the_cut():
    g, uv, face_patch, (left, right) = split_sheet()
    assert np.isclose(left.area, 0.12) and np.isclose(right.area, 0.12)
    cut = left.flattening.boundary_tags == 1
    assert cut.sum() == 12  # the cut runs along 12 grid edges
    assert set(right.flattening.boundary_tags) == {FREE_EDGE, 0}
    assert len(left.flattening.corners) == 2


def test_cylinder_strip_flattening_is_isometric():
    g, uv = cylinder_strip()
    fl = make_flattening(g, np.arange(g.n_faces), np.zeros(g.n_faces, np.int64), uv)
    e2 = np.linalg.norm(uv[g.faces[:, 1]] - uv[g.faces[:, 0]], axis=1)
    e3 = np.linalg.norm(g.vertices[g.faces[:, 1]] - g.vertices[g.faces[:, 0]], axis=1)
    assert np.allclose(e2, e3, rtol=2e-3)  # chord vs arc over 1/24 of 1.5 rad
    assert abs(fl.area_2d - fl.area_3d) / fl.area_3d < 1e-3

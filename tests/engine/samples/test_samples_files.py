"""The bundled sample garments in resources/samples: one clean surface per type."""

from __future__ import annotations

import numpy as np
import pytest

from engine.samples import GARMENT_TYPES, garment_types, read_obj
from samples_checks import (
    boundary_loops,
    directed_edges_unique,
    edge_face_counts,
    min_angles_deg,
    n_components,
    vertex_manifold,
)

# Plausible surface areas (m^2) for the default 1.70 m body.
AREA = {
    "skirt": (0.15, 0.4),
    "straight_skirt": (0.4, 1.2),
    "long_skirt": (0.7, 1.6),
    "gathered_skirt": (0.6, 1.1),
    "crop_top": (0.15, 0.4),
    "short_sleeve_shirt": (0.5, 1.1),
    "vest": (0.3, 0.7),
    "shorts": (0.3, 0.8),
    "long_pants": (0.7, 1.5),
    "dress": (0.7, 1.5),
}
LOOPS = {name: gt.openings for name, gt in GARMENT_TYPES.items()} | {"skirt": 2}


def test_every_type_has_a_bundled_file(samples_dir):
    assert set(garment_types()) >= {
        "straight_skirt", "long_skirt", "crop_top", "short_sleeve_shirt", "vest", "shorts", "long_pants", "dress"
    }
    for name in list(garment_types()) + ["skirt"]:
        path = samples_dir / f"{name}.obj"
        assert path.is_file(), path
        assert path.stat().st_size < 1_000_000


@pytest.mark.parametrize("name", sorted(AREA))
def test_bundled_garment_is_one_clean_surface(samples_dir, name):
    g = read_obj(samples_dir / f"{name}.obj")
    v, f = g.vertices, g.faces
    assert 2000 <= len(f) <= 10000
    assert n_components(f) == 1
    _, counts = edge_face_counts(f)
    assert counts.max() == 2, "an edge shared by more than two faces"
    assert vertex_manifold(f)
    assert directed_edges_unique(f), "faces not consistently oriented"
    assert boundary_loops(f) == LOOPS[name]
    assert (min_angles_deg(v, f) > 20).mean() >= 0.99
    lo, hi = AREA[name]
    assert lo <= g.area() <= hi


@pytest.mark.parametrize("name", sorted(AREA))
def test_bundled_garment_stands_on_the_body_axes(samples_dir, name):
    v = read_obj(samples_dir / f"{name}.obj").vertices
    # y-up, above the floor, below the head; centred on x = 0 and z = 0, left-right symmetric.
    assert v[:, 1].min() > 0.0 and v[:, 1].max() < 1.5
    assert abs(v[:, 0].mean()) < 0.01 and abs(v[:, 2].mean()) < 0.05
    assert abs(v[:, 0].max() + v[:, 0].min()) < 0.01


def test_bundled_pair_areas_within_five_percent(samples_dir):
    a = read_obj(samples_dir / "skirt.obj").area()
    b = read_obj(samples_dir / "crop_top.obj").area()
    assert abs(a - b) / max(a, b) < 0.05


@pytest.mark.parametrize("name", sorted(AREA))
def test_bundled_garment_normals_point_outwards(samples_dir, name):
    from engine.samples import PAIR_STYLE, BodyMeasurements

    g = read_obj(samples_dir / f"{name}.obj")
    kind = "straight_skirt" if name == "skirt" else name
    style = PAIR_STYLE[kind] if name in ("skirt", "crop_top") else GARMENT_TYPES[kind].defaults
    field = GARMENT_TYPES[kind].build(BodyMeasurements(), kind, **style).field
    t = g.vertices[g.faces]
    c = t.mean(axis=1)
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    # The solid the garment wraps is negative inside: outward normals climb the field.
    assert (field(c + 0.003 * n) > field(c - 0.003 * n)).mean() > 0.99

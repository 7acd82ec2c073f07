"""seams_from_labels and the patch topology on hand-made grids."""

import numpy as np

from engine.layout import seams_from_labels
from engine.layout.dual_graph import build_dual_graph
from engine.layout.patch_topology import corners_per_patch, patch_boundaries, patch_topology
from engine.model import FREE_EDGE, Garment


def grid(nx: int, ny: int, h: float = 0.1) -> Garment:
    """A flat (nx x ny)-cell grid in the x-y plane, two triangles per cell, counter-clockwise."""
    xs, ys = np.meshgrid(np.arange(nx + 1) * h, np.arange(ny + 1) * h, indexing="xy")
    v = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)
    idx = lambda i, j: j * (nx + 1) + i  # noqa: E731
    f = []
    for j in range(ny):
        for i in range(nx):
            f.append([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)])
            f.append([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)])
    return Garment("grid", v, np.asarray(f, dtype=np.int64))


def left_right_labels(g: Garment, nx: int) -> np.ndarray:
    cx = g.vertices[g.faces].mean(axis=1)[:, 0]
    return (cx > nx * 0.1 / 2).astype(np.int64)


def test_two_patch_grid_has_one_shared_seam_in_order():
    g = grid(4, 3)
    labels = left_right_labels(g, 4)
    seams = seams_from_labels(g, labels)
    shared = [s for s in seams if s.patch_b != FREE_EDGE]
    assert len(shared) == 1
    s = shared[0]
    assert (s.patch_a, s.patch_b) == (0, 1)
    # the middle column x = 0.2, all 4 vertices, in order (monotone in y), length 0.3 m
    pts = g.vertices[s.vertices]
    assert np.allclose(pts[:, 0], 0.2)
    assert len(s.vertices) == 4
    assert np.all(np.diff(pts[:, 1]) > 0) or np.all(np.diff(pts[:, 1]) < 0)
    assert np.isclose(s.length, 0.3)


def test_two_patch_grid_free_edge_runs():
    g = grid(4, 3)
    labels = left_right_labels(g, 4)
    free = [s for s in seams_from_labels(g, labels) if s.patch_b == FREE_EDGE]
    # each patch: one run of garment edge: 2 cells wide at top and bottom, 3 tall at the side
    assert sorted(s.patch_a for s in free) == [0, 1]
    for s in free:
        assert np.isclose(s.length, 0.2 + 0.3 + 0.2)
        assert s.vertices[0] != s.vertices[-1]
        steps = np.linalg.norm(np.diff(g.vertices[s.vertices], axis=0), axis=1)
        assert np.allclose(steps, 0.1)  # consecutive vertices are mesh neighbours


def test_whole_boundary_in_one_patch_is_a_closed_run():
    g = grid(3, 3)
    seams = seams_from_labels(g, np.zeros(g.n_faces, dtype=np.int64))
    assert len(seams) == 1
    s = seams[0]
    assert s.patch_b == FREE_EDGE and s.vertices[0] == s.vertices[-1]
    assert np.isclose(s.length, 1.2)


def test_topology_of_disk_ring_and_pieces():
    g = grid(5, 5)
    graph = build_dual_graph(g.vertices, g.faces)
    c = g.vertices[g.faces].mean(axis=1)
    cell = np.floor(c[:, :2] / 0.1).astype(int)
    centre = np.all((cell >= 1) & (cell <= 3), axis=1)  # a 3 x 3 block of cells
    ring = centre.astype(np.int64)  # patch 0 surrounds patch 1: an annulus
    top = patch_topology(graph, ring)
    assert not top.is_disk[0] and top.loops[0] == 2
    assert top.is_disk[1]
    split = (c[:, 0] < 0.1).astype(np.int64) + 2 * (c[:, 0] > 0.4)  # patch 1 in between
    top = patch_topology(graph, split)
    assert top.is_disk.all()
    pieces = np.where((c[:, 0] < 0.1) | (c[:, 0] > 0.4), 0, 1)  # patch 0 in two pieces
    assert patch_topology(graph, pieces).pieces[0] == 2


def test_corners_of_a_square_patch_in_a_square_garment():
    # a 4 x 4 grid quartered: each quarter has 2 neighbours and the free edge, with a sharp
    # turn at the garment's corner: 4 corners each
    g = grid(8, 8)
    graph = build_dual_graph(g.vertices, g.faces)
    c = g.vertices[g.faces].mean(axis=1)
    labels = (c[:, 0] > 0.4).astype(np.int64) + 2 * (c[:, 1] > 0.4)
    corners = corners_per_patch(patch_boundaries(graph, labels), 4)
    assert corners.tolist() == [4, 4, 4, 4]


def test_straighten_seams_turns_a_zigzag_into_a_straight_seam():
    from engine.layout.boundaries import straighten_seams
    from engine.layout.crossfield import solve_cross_field
    from engine.layout.curvature import face_curvature
    from engine.layout.frames import face_frames

    g = grid(8, 8)
    graph = build_dual_graph(g.vertices, g.faces)
    c = g.vertices[g.faces].mean(axis=1)
    row = np.floor(c[:, 1] / 0.1).astype(int)
    split = np.where((row > 0) & (row < 7), 0.4 + 0.1 * ((row % 2) * 2 - 1), 0.4)  # teeth
    labels = (c[:, 0] > split).astype(np.int64)

    def seam_length(lab):
        return sum(s.length for s in seams_from_labels(g, lab) if s.patch_b != FREE_EDGE)

    assert seam_length(labels) > 0.8 + 1e-9
    frames = face_frames(graph)
    field = solve_cross_field(graph, frames, face_curvature(graph, frames))
    out = straighten_seams(graph, labels, frames, field)
    assert np.isclose(seam_length(out), 0.8)
    assert patch_topology(graph, out).is_disk.all()


def test_a_square_garment_in_one_patch_has_its_four_corners():
    g = grid(10, 10)
    graph = build_dual_graph(g.vertices, g.faces)
    (pb,) = patch_boundaries(graph, np.zeros(g.n_faces, dtype=np.int64))
    pts = g.vertices[pb.vertices[pb.corners]][:, :2]
    assert sorted(map(tuple, np.round(pts, 6))) == [(0, 0), (0, 1), (1, 0), (1, 1)]

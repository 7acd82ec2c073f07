"""The field-aware distance between neighbouring faces, used to grow patches.

A step between two faces costs its length in the L-infinity norm of the local cross
field frame (plus a little of the other component so that ties break): unit balls are
squares aligned with the field, so Voronoi-like regions get boundaries that run along the
field's two directions, i.e. along the principal curvature lines. Steps are also made
dearer where the surface is doubly curved, so that patches shrink where a flat piece of
fabric fits worse (flattening distortion grows like |K| r^2).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse

from .crossfield import CrossField
from .curvature import FaceCurvature
from .dual_graph import DualGraph

MINOR_WEIGHT = 0.15  # share of the smaller frame component in a step's cost
CURVATURE_GAIN = 1.0  # how strongly Gaussian curvature shrinks patches


def face_density(graph: DualGraph, curv: FaceCurvature, n_patches: int) -> np.ndarray:
    """(m,) >= 1: the metric's scale factor per face.

    |K| is compared with 1 / (typical patch area): a patch whose integrated curvature
    |K| * area reaches ~1 would flatten badly, so the density is sqrt(1 + g |K| A_patch)."""
    k = np.abs(np.nan_to_num(curv.gaussian))
    # the curvature estimate is noisy: clip its tail so a few spikes do not dominate
    if len(k):
        k = np.minimum(k, np.percentile(k, 98))
    patch_area = graph.areas.sum() / max(n_patches, 1)
    return np.sqrt(1.0 + CURVATURE_GAIN * k * patch_area)


def vertex_neighbour_pairs(graph: DualGraph) -> tuple[np.ndarray, np.ndarray]:
    """(p,) pairs of faces sharing at least one vertex (f < g).

    Steps between edge neighbours only would make distances zig-zag along the mesh's
    edge directions (a staircase on meshes of long thin triangles); faces sharing a vertex
    give about twelve step directions per face instead of three."""
    m, nv = graph.n_faces, len(graph.vertices)
    inc = scipy.sparse.csr_matrix(
        (np.ones(3 * m), (np.repeat(np.arange(m), 3), graph.faces.ravel())), shape=(m, nv)
    )
    adj = scipy.sparse.triu(inc @ inc.T, k=1).tocoo()
    return adj.row.astype(np.int64), adj.col.astype(np.int64)


def step_costs(
    graph: DualGraph, field: CrossField, density: np.ndarray, pairs: tuple[np.ndarray, np.ndarray]
) -> np.ndarray:
    """(p,) cost of each step between the face pairs ``pairs``."""
    f, g = pairs
    d = graph.centroids[g] - graph.centroids[f]
    cost = np.zeros(len(f))
    for face in (f, g):
        a = np.abs(np.einsum("ij,ij->i", d, field.d1[face]))
        b = np.abs(np.einsum("ij,ij->i", d, field.d2[face]))
        cost += 0.5 * (np.maximum(a, b) + MINOR_WEIGHT * np.minimum(a, b))
    # never zero: coincident centroids would make Dijkstra ties arbitrary
    cost = np.maximum(cost, 1e-9 * graph.edge_len.mean())
    return cost * 0.5 * (density[f] + density[g])


def metric_graph(graph: DualGraph, pairs: tuple[np.ndarray, np.ndarray], costs: np.ndarray) -> scipy.sparse.csr_matrix:
    """(m, m) symmetric sparse step costs."""
    f, g = pairs
    m = graph.n_faces
    return scipy.sparse.coo_matrix(
        (np.concatenate([costs, costs]), (np.concatenate([f, g]), np.concatenate([g, f]))), shape=(m, m)
    ).tocsr()

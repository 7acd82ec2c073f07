"""Principal curvature of a garment, carried to its faces.

The cross field wants, per face, the direction of maximal curvature (as a 4-RoSy
representative, so the sign and the 90-degree ambiguity of principal directions vanish)
and how much that direction can be trusted (the anisotropy Q = (kmax - kmin) / 2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dual_graph import DualGraph
from .frames import FaceFrames, angle_in_frame

# The reference normalises anisotropy at its 90th percentile: the most curved tenth of a
# garment counts as fully anisotropic, whatever the garment's size.
ANISOTROPY_PERCENTILE = 90.0
CURVATURE_RING = 3


@dataclass
class FaceCurvature:
    """rosy: (m,) complex, sum of exp(4i phi) of the vertices' max-curvature directions in
    each face's frame, normalised to |rosy| <= 1 (1 = all vertices agree);
    anisotropy: (m,) float in [0, 1]; gaussian: (m,) float, 1/m^2."""

    rosy: np.ndarray
    anisotropy: np.ndarray
    gaussian: np.ndarray


def face_curvature(graph: DualGraph, frames: FaceFrames) -> FaceCurvature:
    import igl  # heavy import, only when a layout is computed

    v, f = graph.vertices, graph.faces
    m = len(f)
    try:
        pd1, _pd2, k1, k2, _bad = igl.principal_curvature(v, f, CURVATURE_RING, True)
    except Exception:  # libigl fails on tiny or degenerate meshes: treat as flat
        zero = np.zeros(m)
        return FaceCurvature(np.zeros(m, dtype=complex), zero, zero.copy())
    k1 = np.nan_to_num(k1)
    k2 = np.nan_to_num(k2)
    pd1 = np.nan_to_num(pd1)
    q_vert = 0.5 * np.abs(k1 - k2)
    ref = np.percentile(q_vert, ANISOTROPY_PERCENTILE) if len(q_vert) else 0.0
    q_vert = np.clip(q_vert / ref, 0.0, 1.0) if ref > 0 else np.zeros_like(q_vert)

    acc = np.zeros(m, dtype=complex)
    for k in range(3):
        d = pd1[f[:, k]]
        phi = angle_in_frame(d, frames)
        acc += q_vert[f[:, k]] * np.exp(4j * phi)
    weight = q_vert[f].sum(axis=1)
    rosy = np.where(weight > 0, acc / np.maximum(weight, 1e-300), 0.0)
    anisotropy = q_vert[f].mean(axis=1) * np.abs(rosy)
    gaussian = (k1 * k2)[f].mean(axis=1)
    return FaceCurvature(rosy=rosy, anisotropy=anisotropy, gaussian=gaussian)

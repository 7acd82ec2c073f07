"""A smooth 4-RoSy cross field on the faces, aligned with principal curvature.

Each face holds u = exp(4i theta) in its own frame; neighbours are compared through the
rotation between their frames across the shared edge (the discrete Levi-Civita
connection). Hard constraints: faces on the garment boundary follow their boundary edge
(so cuts meet hems at right angles or run along them) and strongly anisotropic faces follow
their max-curvature direction; the rest pull softly towards it, weighted by anisotropy,
and very softly towards the grainline so flat regions get a sensible, deterministic field.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from .curvature import FaceCurvature
from .dual_graph import DualGraph
from .frames import FaceFrames, angle_in_frame

HARD_ANISOTROPY = 0.3  # the reference's threshold for a hard curvature constraint
SMOOTHNESS = 1000.0  # the reference's smoothness weight against soft weights in [0, 1]
GRAIN_WEIGHT = 1e-3


@dataclass
class CrossField:
    """theta: (m,) angle of one of the four directions in each face's frame;
    d1, d2: (m, 3) unit tangent vectors of the two field directions."""

    theta: np.ndarray
    d1: np.ndarray
    d2: np.ndarray


def edge_angles(graph: DualGraph, frames: FaceFrames) -> tuple[np.ndarray, np.ndarray]:
    """(i,) angles of each interior edge in the frame of its first and second face."""
    ie = graph.interior
    f, g = graph.edge_faces[ie].T
    ev = graph.vertices[graph.edge_verts[ie, 1]] - graph.vertices[graph.edge_verts[ie, 0]]
    af = np.arctan2(np.einsum("ij,ij->i", ev, frames.e2[f]), np.einsum("ij,ij->i", ev, frames.e1[f]))
    ag = np.arctan2(np.einsum("ij,ij->i", ev, frames.e2[g]), np.einsum("ij,ij->i", ev, frames.e1[g]))
    return af, ag


def solve_cross_field(graph: DualGraph, frames: FaceFrames, curv: FaceCurvature) -> CrossField:
    m = graph.n_faces
    ie = graph.interior
    f, g = graph.edge_faces[ie].T
    af, ag = edge_angles(graph, frames)
    r = np.exp(4j * (ag - af))  # u_g ~ u_f * r

    # Grainline: the 3D vertical, everywhere, very softly.
    up = np.zeros((m, 3))
    up[:, 1] = 1.0
    grain = np.exp(4j * angle_in_frame(up, frames))
    tangent_up = np.linalg.norm(up - frames.n * frames.n[:, 1:2], axis=1)
    weight = GRAIN_WEIGHT * tangent_up
    target = GRAIN_WEIGHT * tangent_up * grain

    # Curvature: soft by anisotropy, hard above the threshold.
    q = curv.anisotropy
    rosy = np.where(np.abs(curv.rosy) > 0, curv.rosy / np.maximum(np.abs(curv.rosy), 1e-300), 0.0)
    hard = q > HARD_ANISOTROPY
    u = np.zeros(m, dtype=complex)
    u[hard] = rosy[hard]
    weight = weight + np.where(hard, 0.0, q)
    target = target + np.where(hard, 0.0, q) * rosy

    # Boundary faces follow their boundary edge (the last boundary edge wins on a corner
    # face with two; either is a valid constraint there).
    be = np.flatnonzero(graph.edge_faces[:, 1] < 0)
    bf = graph.edge_faces[be, 0]
    ev = graph.vertices[graph.edge_verts[be, 1]] - graph.vertices[graph.edge_verts[be, 0]]
    ab = np.arctan2(np.einsum("ij,ij->i", ev, frames.e2[bf]), np.einsum("ij,ij->i", ev, frames.e1[bf]))
    u[bf] = np.exp(4j * ab)
    hard[bf] = True

    free = np.flatnonzero(~hard)
    if len(free):
        # Normal equations of SMOOTHNESS * sum |u_f r - u_g|^2 + sum w |u - target|^2
        # (Hermitian), with the hard faces eliminated: a smaller, better conditioned system.
        diag = np.zeros(m)
        np.add.at(diag, f, SMOOTHNESS)
        np.add.at(diag, g, SMOOTHNESS)
        off = scipy.sparse.csr_matrix(
            (SMOOTHNESS * np.concatenate([-np.conj(r), -r]), (np.concatenate([f, g]), np.concatenate([g, f]))),
            shape=(m, m),
        )
        a = (off[free][:, free] + scipy.sparse.diags(diag[free] + weight[free] + 1e-12)).tocsc()
        rhs = target[free] - off[free][:, np.flatnonzero(hard)] @ u[hard]
        u[free] = scipy.sparse.linalg.spsolve(a, rhs)
    u = np.where(np.abs(u) > 1e-12, u, grain)
    theta = np.angle(u) / 4.0
    d1 = frames.direction(theta)
    d2 = np.cross(frames.n, d1)
    return CrossField(theta=theta, d1=d1, d2=d2)

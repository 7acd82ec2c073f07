"""Per-face tangent frames: how tangent directions of a triangle become angles."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dual_graph import DualGraph


@dataclass
class FaceFrames:
    """e1, e2, n: (m, 3) orthonormal, e1 along the face's first edge, n its normal."""

    e1: np.ndarray
    e2: np.ndarray
    n: np.ndarray

    def direction(self, theta: np.ndarray) -> np.ndarray:
        """(m,) angles -> (m, 3) unit tangent vectors."""
        return np.cos(theta)[:, None] * self.e1 + np.sin(theta)[:, None] * self.e2


def face_frames(graph: DualGraph) -> FaceFrames:
    v, f = graph.vertices, graph.faces
    e1 = v[f[:, 1]] - v[f[:, 0]]
    e1 /= np.maximum(np.linalg.norm(e1, axis=1), 1e-300)[:, None]
    n = graph.normals
    e2 = np.cross(n, e1)
    return FaceFrames(e1=e1, e2=e2, n=n)


def angle_in_frame(d: np.ndarray, frames: FaceFrames) -> np.ndarray:
    """(m, 3) vectors -> (m,) angle of their tangent part in each face's frame."""
    return np.arctan2(np.einsum("ij,ij->i", d, frames.e2), np.einsum("ij,ij->i", d, frames.e1))

"""Triangle shape quality: needle triangles make flattening and stretch measures noisy."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NEEDLE_ANGLE_DEG = 10.0


@dataclass
class TriangleQuality:
    """needles: faces whose smallest angle is below NEEDLE_ANGLE_DEG; share in [0, 1]."""

    min_angle_deg: float
    needles: int
    needle_share: float


def triangle_angles(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(m, 3) float angles in degrees at each face corner; vertices (n, 3), faces (m, 3)."""
    p = np.asarray(vertices, dtype=np.float64)[np.asarray(faces, dtype=np.int64)]
    out = np.empty(p.shape[:2])
    for k in range(3):
        u = p[:, (k + 1) % 3] - p[:, k]
        w = p[:, (k + 2) % 3] - p[:, k]
        # atan2 of |cross| and dot stays accurate for the tiny angles we look for.
        out[:, k] = np.degrees(np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), np.einsum("ij,ij->i", u, w)))
    return out


def triangle_quality(vertices: np.ndarray, faces: np.ndarray) -> TriangleQuality:
    if len(faces) == 0:
        return TriangleQuality(0.0, 0, 0.0)
    smallest = triangle_angles(vertices, faces).min(axis=1)
    needles = int((smallest < NEEDLE_ANGLE_DEG).sum())
    return TriangleQuality(float(smallest.min()), needles, needles / len(faces))

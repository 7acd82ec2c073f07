"""Segments built from outlines for the distance and segment tests: a fine boundary that
resamples a polygon's edges, whose corners are its vertices."""

import numpy as np

from engine.model import Flattening, Segment


def shoelace(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def segment(poly, k, garment="A", per_edge=5):
    """A Segment whose fine boundary resamples ``poly``'s edges and whose corners are its vertices."""
    poly = np.asarray(poly, float)
    n = len(poly)
    fine = np.vstack([np.linspace(poly[i], poly[(i + 1) % n], per_edge, endpoint=False) for i in range(n)])
    m = len(fine)
    fl = Flattening(faces=np.zeros(0, np.int64), vertex_ids=np.arange(m), local_faces=np.zeros((0, 3), np.int64),
                    uv=fine, stretch=np.zeros((0, 2)), boundary=np.arange(m), boundary_tags=np.zeros(m, np.int64),
                    corners=np.arange(0, m, per_edge), area_2d=shoelace(fine), area_3d=shoelace(fine),
                    distortion=0.0, compression=0.0)
    return Segment(id=k, garment=garment, patches=(k,), flattening=fl)

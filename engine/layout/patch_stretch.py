"""The stretch test of one patch, through engine.geometry.flatten, remembered per face set.

Refinement asks for the same patches and unions many times; flattening dominates the
layout's run time, so results are kept by the patch's exact face set.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Optional

import numpy as np

from ..geometry.flatten import NotADiskError, flatten_faces, garment_edges
from ..model import Garment

# ARAP iterations while refining; the final statistics use engine.geometry.flatten's default.
REFINE_ITERATIONS = 10


@dataclass
class PatchStretch:
    """faces: (k,) sorted garment face ids; worst: (k,) max |stretch| over u and v per face
    (None when the faces are not a disk, which fails the test by definition)."""

    faces: np.ndarray
    worst: Optional[np.ndarray]

    def n_over(self, limit: float) -> int:
        return len(self.faces) if self.worst is None else int(np.count_nonzero(self.worst > limit))


class StretchCache:
    def __init__(self, garment: Garment, iterations: int = REFINE_ITERATIONS):
        self.garment = garment
        self.iterations = iterations
        self.edges = garment_edges(garment)
        self._memo: Dict[bytes, PatchStretch] = {}

    def measure(self, face_ids: np.ndarray) -> PatchStretch:
        ids = np.unique(np.asarray(face_ids, dtype=np.int64))
        key = ids.tobytes()
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        try:
            fl = flatten_faces(self.garment, ids, iterations=self.iterations, edges=self.edges)
            worst = np.abs(fl.stretch).max(axis=1)
            t = fl.uv[fl.local_faces]
            a, b = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
            # stretch is measured through |det J|: a face turned over must fail explicitly
            worst = np.where(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0] > 0, worst, np.inf)
            res = PatchStretch(ids, worst)
        except NotADiskError:
            res = PatchStretch(ids, None)
        except (ValueError, RuntimeError, np.linalg.LinAlgError):
            res = PatchStretch(ids, None)
        self._memo[key] = res
        return res

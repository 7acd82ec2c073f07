"""Segment distance: turning functions (exact and batched) and the seam-aware D."""

from .exact import turning_distance_exact
from .matrices import turning_distance_matrices, turning_distance_matrix
from .segment_distance import (distance_matrix, distance_matrix_with_mirror, scale_distance, shape_distance,
                               shape_distances)
from .turning_function import mirror_polygon, turning_function

__all__ = ["distance_matrix", "distance_matrix_with_mirror", "scale_distance", "shape_distance", "shape_distances",
           "mirror_polygon", "turning_distance_exact", "turning_distance_matrices", "turning_distance_matrix",
           "turning_function"]

"""Patch layout (step 1 of the method): a garment cut into disk patches that flatten with
little stretch, with seams along principal curvature directions.

Public API: :func:`compute_layout`, :func:`seams_from_labels`, :func:`layout_stats`.
"""

from .layout import compute_layout, layout_stats
from .seams import seams_from_labels

__all__ = ["compute_layout", "layout_stats", "seams_from_labels"]

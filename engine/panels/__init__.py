"""Shared panels (paper Section 4.3): fit a 4- or 5-sided panel to each matched pair of
segments and place it on both.

- align: rigid alignment of two polygons maximising overlap
- shape: validity of a panel polygon (simple, CCW, minimum edge)
- turning: fast exact turning-function distance against precomputed targets
- energy: E_shape + E_balance + w_g E_gap + w_x E_excess (oversize)
- fit: best of several starting panels, then Nelder-Mead; 5-gon only when the 4-gon is poor
- place: grain-respecting placement of a panel on a segment
- batch: all pairs, in parallel
"""

from .batch import assign_labels, fit_panels
from .fit import fit_panel
from .place import GRAIN_TOLERANCE, cover_areas, place_panel

__all__ = ["fit_panel", "fit_panels", "place_panel", "cover_areas", "assign_labels", "GRAIN_TOLERANCE"]

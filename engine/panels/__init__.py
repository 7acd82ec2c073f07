"""Shared panels (paper Section 4.3): fit a 4- or 5-sided panel to each matched pair of
segments and place it on both.

- align: rigid alignment of two polygons maximising overlap
- shape: validity of a panel polygon (simple, CCW, minimum edge)
- turning: fast exact turning-function distance against precomputed targets
- energy: E_shape + E_balance + w_g E_gap + w_x E_excess (oversize)
- fit: best of several starting panels, then Nelder-Mead; 5-gon only when the 4-gon is poor
- place: grain-respecting placement of a panel on a segment
- batch: all pairs, in parallel (fit_pairs)
- gap_weights, oversize: each region's gap weight; the leaner refit above Settings.max_oversize
- reach_kernel: E_reach's compiled inner loop
- reconstruct: both garments rebuilt from the panels
"""

from .batch import assign_labels, fit_pairs
from .fit import fit_panel
from .place import GRAIN_TOLERANCE, cover_areas, place_panel

__all__ = ["fit_panel", "fit_pairs", "place_panel", "cover_areas", "assign_labels", "GRAIN_TOLERANCE"]

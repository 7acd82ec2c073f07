"""Every colour the application uses, in one place, so both viewports, the match table
and the panel canvas agree on what a colour means."""

from __future__ import annotations

import colorsys

import numpy as np

from engine.model import ACCEPTED, LOCKED, PROPOSED, REJECTED

# Viewport background: tests count pixels that differ from it to prove a frame is not blank.
BACKGROUND = (0.93, 0.94, 0.96)
# A garment before it has been cut into patches.
FABRIC = (0.62, 0.70, 0.86)
# Faces that belong to no chosen segment / no panel.
UNMATCHED = (0.80, 0.80, 0.80)
HIGHLIGHT_DIM = 0.65  # how far faces outside the selection fade towards white
OUTLINE = (0.10, 0.10, 0.12)  # the boundary of hand-made segments in the 3D views
SELECTION_OUTLINE = (1.0, 1.0, 1.0)  # the boundary of the designer's patch selection
# View > Seams: sewn once / connector: seams sewn for both garments (thin, dark) and the
# seams that open and close (thick, red), so they read apart on any panel colour
SEAM_PERMANENT = (0.15, 0.15, 0.18)
SEAM_CONNECTOR = (0.80, 0.05, 0.05)

# Panel canvas: the two garments' segment outlines.
SIDE_A = "#d1495b"
SIDE_B = "#2e86ab"
PANEL_FILL = "#f4e9d8"

STATUS = {
    PROPOSED: "#ffffff",
    ACCEPTED: "#c8f0c8",
    REJECTED: "#f3c4c4",
    LOCKED: "#c9d8f5",
}

# Hand-picked, clearly distinct hues (tab20-like) for matched pairs; beyond them,
# golden-ratio hues keep neighbouring ids apart.
_QUALITATIVE = [
    (0.12, 0.47, 0.71), (1.00, 0.50, 0.05), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16),
    (0.58, 0.40, 0.74), (0.55, 0.34, 0.29), (0.89, 0.47, 0.76), (0.74, 0.74, 0.13),
    (0.09, 0.75, 0.81), (0.68, 0.78, 0.91), (1.00, 0.73, 0.47), (0.60, 0.87, 0.54),
    (1.00, 0.60, 0.59), (0.77, 0.69, 0.84), (0.77, 0.61, 0.58), (0.97, 0.71, 0.82),
]


def categorical(i: int) -> tuple:
    """RGB in [0, 1] for category ``i`` (a match, a panel, a patch)."""
    if 0 <= i < len(_QUALITATIVE):
        return _QUALITATIVE[i]
    h = (i * 0.618033988749895) % 1.0
    return colorsys.hsv_to_rgb(h, 0.55 + 0.3 * ((i * 7) % 3) / 2, 0.85)


def categorical_array(ids: np.ndarray, missing=UNMATCHED) -> np.ndarray:
    """(m,) int ids (negative = none) -> (m, 3) uint8 RGB."""
    ids = np.asarray(ids, dtype=np.int64)
    out = np.empty((len(ids), 3), dtype=float)
    out[:] = missing
    for k in np.unique(ids[ids >= 0]):
        out[ids == k] = categorical(int(k))
    return (out * 255).round().astype(np.uint8)


def hex_color(rgb: tuple) -> str:
    return "#%02x%02x%02x" % tuple(int(round(c * 255)) for c in rgb[:3])

"""The seams of both garments on their 3D views, sewn once or opening with a connector
(View > Seams), from the engine's classification (engine/reconfiguration). They are put
back on each garment's target shape (its cut mesh), so in Reconstruction mode they lie on
the target, within the reconstruction error of the rebuilt surface."""

from __future__ import annotations

from typing import Dict, List

from engine.errors import ReconfigError


def connector_seam_paths(design) -> Dict[str, List]:
    """Garment -> [(label, "permanent" or "connector", (k, 3) points)]; {} when the design
    has no assembly plans for both garments yet (the panels are not fitted)."""
    if design is None or not all(g in (design.assembly or {}) for g in ("A", "B")) or not design.panels:
        return {}
    from engine.assembly.reconfiguration.classify import classify
    from engine.assembly.reconfiguration.on_garment import seam_paths

    try:
        classes = classify(design)
    except (ReconfigError, KeyError, ValueError, StopIteration):
        return {}  # a plan that does not fit the panels (an old file): nothing to draw
    return {g: seam_paths(design, g, classes) for g in ("A", "B")}

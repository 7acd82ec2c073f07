"""Comparing the surface areas of the two garments, and scaling one to the other.

The method maps one set of panels onto both garments, so their areas must be close;
the paper assumes they differ by 10% at most.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from ..errors import GarmentError
from ..model import Garment

AREA_TOLERANCE = 0.10


@dataclass
class AreaComparison:
    """area_a, area_b in m^2; relative_difference R_D = |A_a - A_b| / max(A_a, A_b), in
    [0, 1]; ratio = A_a / A_b; warning is set when R_D > AREA_TOLERANCE."""

    area_a: float
    area_b: float
    relative_difference: float
    ratio: float
    warning: Optional[str] = None

    @property
    def ok(self) -> bool:
        return self.warning is None


def compare_areas(garment_a: Garment, garment_b: Garment) -> AreaComparison:
    a, b = garment_a.area(), garment_b.area()
    if not (a > 0 and b > 0):
        empty = garment_a.name if not a > 0 else garment_b.name
        raise GarmentError(f"{empty}: has no surface area; load a garment with faces.")
    rd = abs(a - b) / max(a, b)
    warning = None
    if rd > AREA_TOLERANCE:
        big, small = (garment_a, garment_b) if a > b else (garment_b, garment_a)
        warning = (
            f"{big.name} ({max(a, b):.3f} m^2) is {100 * rd:.0f}% larger in area than {small.name} "
            f"({min(a, b):.3f} m^2); the method assumes at most {100 * AREA_TOLERANCE:.0f}%. "
            "Check the units of both, or scale one to the other's area."
        )
    return AreaComparison(a, b, rd, a / b, warning)


def scale_to_area(garment: Garment, area: float) -> Garment:
    """A copy of ``garment`` scaled uniformly about its area centroid to ``area`` m^2.

    ``scale`` is updated so that metres = file * scale still holds.
    """
    current = garment.area()
    if not (np.isfinite(area) and area > 0):
        raise GarmentError(f"{garment.name}: target area {area!r} must be a positive area in m^2.")
    if not current > 0:
        raise GarmentError(f"{garment.name}: has no surface area to scale; load a garment with faces.")
    s = float(np.sqrt(area / current))
    v = garment.vertices
    p = v[garment.faces]
    centres = p.mean(axis=1)
    centroid = np.average(centres, axis=0, weights=garment.face_areas())
    return replace(garment, vertices=centroid + (v - centroid) * s, faces=garment.faces.copy(),
                   scale=garment.scale * s)

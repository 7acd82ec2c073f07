"""Skirts: one tube from the waist to the hem, fitted over the hips, flaring below."""

from __future__ import annotations

import numpy as np

from .body import BodyMeasurements
from .clip import Cut
from .implicit import union_bounds
from .parts import Section, girth_at, lower_torso_sections, profile_tube
from .spec import GarmentSpec, check_range


def skirt(body: BodyMeasurements, kind: str, length: float, flare: float) -> GarmentSpec:
    """length: waist to hem, metres; flare: hem girth / fitted girth at the hem - 1
    (0 = straight)."""
    b = body
    length = check_range(kind, "length", length, 0.15, round(b.waist_y - 0.03, 3))
    flare = check_range(kind, "flare", flare, 0.0, 3.0)
    hem_y = b.waist_y - length
    fitted = lower_torso_sections(b, 0.02, 0.04)  # waist, high hip, hip
    hip = fitted[-1]
    # The flare opens from the high hip down, growing linearly to the hem, so a mini
    # skirt and a maxi skirt of the same flare both fall as a smooth A-line.
    start = fitted[1].y

    def section(y: float) -> Section:
        s = max((start - y) / (start - hem_y), 0.0)  # goes on past the hem: no kink there
        g = girth_at(fitted, min(y, b.waist_y)) if y > hip.y else hip.girth
        ratio = 1.3 - 0.12 * min(flare, 1.0) * s
        cz = float(np.interp(y, [hip.y, b.waist_y], [hip.cz, 0.0]))
        return Section(y, g * (1 + flare * s), ratio, cz)

    ys = [b.waist_y + 0.05, b.waist_y]
    ys += [s.y for s in fitted[1:] if s.y > hem_y + 0.03]
    ys += [y for y in np.linspace(ys[-1] - 0.05, hem_y, 5)[:-1] if y > hem_y + 0.03]
    ys += [hem_y, hem_y - 0.05]
    tube = profile_tube([section(y) for y in sorted(set(ys))])
    lo, hi = union_bounds([tube], 0.01)
    lo[1], hi[1] = hem_y - 0.02, b.waist_y + 0.02
    cuts = [Cut((0.0, b.waist_y, 0.0), (0.0, 1.0, 0.0)), Cut((0.0, hem_y, 0.0), (0.0, -1.0, 0.0))]
    return GarmentSpec(tube, lo, hi, cuts)

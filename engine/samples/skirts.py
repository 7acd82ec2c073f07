"""Skirts: one tube from the waist to the hem, fitted over the hips, flaring below."""

from __future__ import annotations

from .body import BodyMeasurements
from .clip import Cut
from .implicit import union_bounds
from .parts import Section, lower_torso_sections, profile_tube
from .spec import GarmentSpec, check_range


def skirt(body: BodyMeasurements, kind: str, length: float, flare: float) -> GarmentSpec:
    """length: waist to hem, metres; flare: hem girth / hip girth - 1 (0 = straight)."""
    b = body
    length = check_range(kind, "length", length, 0.15, b.waist_y - 0.03)
    flare = check_range(kind, "flare", flare, 0.0, 3.0)
    hem_y = b.waist_y - length
    secs = [Section(b.waist_y + 0.05, b.waist + 0.02, 1.35)] + lower_torso_sections(b, 0.02, 0.04)
    hip = secs[-1]
    if hem_y > hip.y - 0.05:
        # A mini skirt: hem above the widest hip, the flare taken from there.
        secs = [s for s in secs if s.y > hem_y + 0.03]
        base = secs[-1].girth
        hem = Section(hem_y, base * (1 + flare), 1.3)
    else:
        hem = Section(hem_y, hip.girth * (1 + flare), 1.3 - 0.12 * min(flare, 1.0), -0.01)
        mid_y = 0.5 * (hip.y + hem_y)
        secs.append(Section(mid_y, 0.5 * (hip.girth + hem.girth), 0.5 * (hip.ratio + hem.ratio), -0.012))
    below = Section(hem_y - 0.05, hem.girth * (1 + 0.05 * flare / max(length, 0.2)), hem.ratio, hem.cz)
    tube = profile_tube(secs + [hem, below])
    lo, hi = union_bounds([tube], 0.01)
    lo[1], hi[1] = hem_y - 0.02, b.waist_y + 0.02
    cuts = [Cut((0.0, b.waist_y, 0.0), (0.0, 1.0, 0.0)), Cut((0.0, hem_y, 0.0), (0.0, -1.0, 0.0))]
    return GarmentSpec(tube, lo, hi, cuts)

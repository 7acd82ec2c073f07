"""Shorts and trousers: a pelvis tube from the waist to the crotch with two leg tubes
blended into it, so the legs part smoothly at the crotch."""

from __future__ import annotations

from .body import BodyMeasurements
from .clip import Cut
from .implicit import smooth_union, union, union_bounds
from .parts import Section, legs, lower_torso_sections, profile_tube
from .spec import GarmentSpec, check_range

BLEND = 0.05  # fillet radius of the crotch, metres


def bottoms(body: BodyMeasurements, kind: str, length: float, flare: float) -> GarmentSpec:
    """length: outside leg, waist to hem, metres; flare: widening of the leg opening."""
    b = body
    shortest = round(b.waist_y - b.crotch_y + 0.06, 3)  # the leg must be a tube below the crotch
    length = check_range(kind, "length", length, shortest, round(b.waist_y - 0.02, 3))
    flare = check_range(kind, "flare", flare, 0.0, 2.0)
    hem_y = b.waist_y - length
    ease = 0.04
    pelvis_secs = [Section(b.waist_y + 0.05, b.waist + 0.02, 1.35)] + lower_torso_sections(b, 0.02, ease)
    # Below the hips the pelvis narrows front to back: the legs take over the seat.
    pelvis_secs.append(Section(b.crotch_y + 0.05, 0.88 * (b.hip + ease), 1.4, -0.01))
    pelvis = profile_tube(pelvis_secs, cap_low=0.06)
    parts = [pelvis] + legs(b, hem_y, ease, flare)
    lo, hi = union_bounds(parts, BLEND)
    lo[1], hi[1] = hem_y - 0.02, b.waist_y + 0.02
    cuts = [Cut((0.0, b.waist_y, 0.0), (0.0, 1.0, 0.0)), Cut((0.0, hem_y, 0.0), (0.0, -1.0, 0.0))]
    # The legs meet only the pelvis: a fillet between the legs would bridge the gap.
    return GarmentSpec(smooth_union([pelvis, union(parts[1:])], BLEND), lo, hi, cuts)

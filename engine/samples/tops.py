"""Garments hung from the shoulders: crop top, vest, short-sleeve shirt, dress.

One torso tube from the hem to a rounded shoulder line, a neck tube and two arm tubes
blended into it; the neckline, the hem and the sleeve ends (or armholes) are cut open.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from .body import BodyMeasurements
from .clip import Cut, EllipsoidCut
from .implicit import smooth_union, union_bounds
from .parts import Section, arm, girth_at, lower_torso_sections, neckline, profile_tube, upper_body_sections
from .spec import GarmentSpec, check_range

BLEND = 0.035  # fillet radius where a sleeve meets the torso, metres


def torso_sections(body: BodyMeasurements, hem_y: float, ease: float, flare: float) -> list[Section]:
    """Sections from just below the hem to the shoulders; below the hips the tube flares
    so that the hem girth is hip girth * (1 + flare)."""
    b = body
    secs = lower_torso_sections(b, ease, ease) + upper_body_sections(b, ease)
    hip = secs[2]
    if hem_y < hip.y - 0.05:
        hem_g = hip.girth * (1 + flare)
        ratio = 1.3 - 0.12 * min(flare, 1.0)
        secs += [
            Section(0.5 * (hip.y + hem_y), 0.5 * (hip.girth + hem_g), 0.5 * (1.3 + ratio), -0.012),
            Section(hem_y, hem_g, ratio, -0.01),
            Section(hem_y - 0.05, hem_g * (1 + 0.05 * flare), ratio, -0.01),
        ]
    else:
        g = girth_at(secs, hem_y) * (1 + flare)
        secs = [s for s in secs if s.y > hem_y + 0.03]
        secs += [Section(hem_y, g, 1.33), Section(hem_y - 0.05, g * (1 + 0.1 * flare), 1.33)]
    return secs


def top(
    body: BodyMeasurements,
    kind: str,
    length: float,
    ease: float,
    flare: float,
    sleeve_length: Optional[float],
    neck_ease: float,
    scoop: float,
) -> GarmentSpec:
    """length: from the neck base down to the hem; sleeve_length: from the shoulder point
    along the arm, or None for armholes; flare: hem girth over fitted girth - 1."""
    b = body
    # A hem above the underbust would cut through the bust.
    shortest = round(b.neck_y - b.underbust_y - 0.03, 3)
    length = check_range(kind, "length", length, shortest, round(b.neck_y - 0.05, 3))
    flare = check_range(kind, "flare", flare, 0.0, 3.0)
    if sleeve_length is not None:
        sleeve_length = check_range(kind, "sleeve_length", sleeve_length, 0.05, 0.65)
    hem_y = b.neck_y - length
    torso = profile_tube(torso_sections(b, hem_y, ease, flare), cap_high=0.06)
    parts = [torso]
    cuts = neckline(b, neck_ease, scoop) + [Cut((0.0, hem_y, 0.0), (0.0, -1.0, 0.0))]
    r_arm = (b.upper_arm_girth + ease) / (2 * np.pi)
    for side in (1, -1):
        if sleeve_length is None:
            # Armhole: scooped out of the side of the torso, leaving a shoulder strap;
            # sized for the default body and scaled with its girth and stature.
            wide, tall = b.bust / 0.9, b.height / 1.7
            centre = (side * (b.shoulder_half_width + 0.01), b.armpit_y + 0.07 * tall, -0.005)
            cuts.append(EllipsoidCut(centre, (0.075 * wide, 0.105 * tall, 0.13 * wide)))
            continue
        reach = 0.065 + sleeve_length
        tube, j, d = arm(b, side, 40.0, reach + 0.04, root=(0.085, 0.065), end=(r_arm, r_arm))
        # Limited to a ball round the sleeve end so the plane spares the torso; any bit of
        # the tube's end cap left outside the ball is a separate piece, dropped later.
        cuts.append(Cut(tuple(j + reach * d), tuple(d), radius=0.1))
        parts.append(tube)
    lo, hi = union_bounds(parts, BLEND)
    lo[1] = max(lo[1], hem_y - 0.03)
    return GarmentSpec(smooth_union(parts, BLEND), lo, hi, cuts)

"""Body-following parts shared by the garment families: torso sections, shoulders and
neck, sleeves, legs. Each returns implicit solids (see implicit.py) and the cuts that
open them (see clip.py)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .body import BodyMeasurements, ellipse_axes
from .clip import EllipsoidCut
from .implicit import ProfileTube, SegmentTube


@dataclass(frozen=True)
class Section:
    """A horizontal elliptical section: height y, girth (circumference), width/depth
    ratio, centre (cx, cz). Metres."""

    y: float
    girth: float
    ratio: float = 1.3
    cz: float = 0.0
    cx: float = 0.0


def profile_tube(sections: Sequence[Section], cap_low: float = 0.05, cap_high: float = 0.05) -> ProfileTube:
    """The vertical tube through ``sections`` (any order; sorted by height)."""
    secs = sorted(sections, key=lambda s: s.y)
    axes = [ellipse_axes(s.girth, s.ratio) for s in secs]
    return ProfileTube(
        ys=[s.y for s in secs],
        cx=[s.cx for s in secs],
        cz=[s.cz for s in secs],
        a=[a for a, _ in axes],
        b=[b for _, b in axes],
        cap_low=cap_low,
        cap_high=cap_high,
    )


def girth_at(sections: Sequence[Section], y: float) -> float:
    """Girth linearly interpolated at height y (for a hem that falls between sections)."""
    secs = sorted(sections, key=lambda s: s.y)
    return float(np.interp(y, [s.y for s in secs], [s.girth for s in secs]))


def upper_body_sections(body: BodyMeasurements, ease: float) -> list[Section]:
    """Underbust to shoulders: the bust forward, the shoulder line wide and shallow."""
    b = body
    bust = b.bust + ease
    return [
        Section(b.underbust_y, 0.5 * (b.waist + b.bust) + ease, 1.35, 0.0),
        Section(b.bust_y, bust, 1.3, 0.012),
        Section(b.armpit_y, 0.97 * bust, 1.4, 0.0),
        # Over the shoulder blades the body is wide and flat; the cap above closes it.
        Section(b.shoulder_y - 0.045, 0.93 * bust, 2.0, -0.01),
    ]


def lower_torso_sections(body: BodyMeasurements, waist_ease: float, hip_ease: float) -> list[Section]:
    """Waist to widest hip, the seat slightly behind."""
    b = body
    return [
        Section(b.waist_y, b.waist + waist_ease, 1.35, 0.0),
        Section(0.5 * (b.waist_y + b.hip_y), 0.45 * (b.waist + waist_ease) + 0.55 * (b.hip + hip_ease), 1.32, -0.006),
        Section(b.hip_y, b.hip + hip_ease, 1.3, -0.012),
    ]


def neckline(body: BodyMeasurements, ease: float, scoop: float) -> list[EllipsoidCut]:
    """Cuts that open the neckline in the rounded top of the torso.

    An ellipsoid around the neck base takes the top of the shoulder line off, so the
    neckline follows the shoulder slope; ``scoop`` > 0 also scoops the front down by that
    many metres. ease: neckline girth beyond the neck's, metres.
    """
    b = body
    rn = (b.neck_girth + ease) / (2 * math.pi)
    top = b.shoulder_y + 0.015
    cuts = [EllipsoidCut((0.0, top, -0.015), (rn, 0.06, 0.85 * rn))]
    if scoop > 0:
        cuts.append(EllipsoidCut((0.0, top, 0.1), (0.95 * rn, scoop + 0.02, 0.1)))
    return cuts


def arm(
    body: BodyMeasurements, side: int, droop_deg: float, reach: float, root: tuple[float, float],
    end: tuple[float, float],
) -> tuple[SegmentTube, np.ndarray, np.ndarray]:
    """One arm tube from inside the shoulder outwards and down.

    side: +1 right (x > 0) or -1; droop_deg: angle below horizontal; reach: length of the
    tube from its root; root, end: (vertical, across) semi-axes there.
    Returns the tube, its root point (3,) and unit direction (3,).
    """
    b = body
    t = math.radians(droop_deg)
    d = np.array([side * math.cos(t), -math.sin(t), 0.0])
    j = np.array([side * (b.shoulder_half_width - 0.06), b.shoulder_y - 0.075, -0.01])
    tube = SegmentTube(tuple(j), tuple(j + reach * d), root[0], root[1], end[0], end[1])
    return tube, j, d


def legs(body: BodyMeasurements, hem_y: float, ease: float, flare: float) -> list[ProfileTube]:
    """Two leg tubes from inside the pelvis to below the hem, just apart at the crotch and
    parting slowly towards the feet; ``flare`` widens the leg opening by that fraction."""
    b = body
    top = b.crotch_y + 0.06
    thigh = b.thigh_girth + ease
    knee_g = b.knee_girth + 0.8 * ease
    ankle_g = b.ankle_girth + ease + 0.12  # trousers fall straight past the ankle
    secs = [(top, thigh + 0.03), (b.crotch_y - 0.03, thigh), (b.knee_y, knee_g), (b.ankle_y, ankle_g)]
    ys = [y for y, _ in secs][::-1]
    gs = [g for _, g in secs][::-1]
    hem_g = float(np.interp(hem_y, ys, gs)) * (1.0 + flare)
    kept = [(y, g) for y, g in secs if y > hem_y + 0.04]
    if flare > 0 and hem_y < b.knee_y - 0.08:
        # Flare grows from the knee down to the hem.
        kept = [(y, g) for y, g in kept if y >= b.knee_y]
    kept += [(hem_y, hem_g), (hem_y - 0.05, hem_g * 1.02)]
    # Width/depth of the leg: deeper than wide at the top, where it fills the seat.
    ratio_at = lambda y: float(np.interp(y, [b.knee_y, b.crotch_y - 0.03, top], [1.05, 0.85, 0.8]))
    thigh_half_width = ellipse_axes(thigh, ratio_at(b.crotch_y))[0]
    out = []
    for side in (1, -1):
        sections = []
        for y, g in kept:
            # Legs part slowly downwards, and a flared opening pushes them further apart.
            half_width = ellipse_axes(g, ratio_at(y))[0]
            cx = side * max(thigh_half_width + 0.015 + 0.03 * (b.crotch_y - y), half_width + 0.015)
            cz = -0.012 * float(np.clip((y - b.knee_y) / (top - b.knee_y), 0, 1))
            sections.append(Section(y, g, ratio_at(y), cz, cx))
        out.append(profile_tube(sections, cap_high=0.1))
    return out

"""Body-following parts shared by the garment families: torso sections, shoulders and
neck, sleeves, legs. Each returns implicit solids (see implicit.py) and the cuts that
open them (see clip.py)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .body import BodyMeasurements, ellipse_axes
from .clip import Cut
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
        Section(b.shoulder_y - 0.035, 0.93 * bust, 2.0, -0.01),
    ]


def lower_torso_sections(body: BodyMeasurements, waist_ease: float, hip_ease: float) -> list[Section]:
    """Waist to widest hip, the seat slightly behind."""
    b = body
    return [
        Section(b.waist_y, b.waist + waist_ease, 1.35, 0.0),
        Section(0.5 * (b.waist_y + b.hip_y), 0.45 * (b.waist + waist_ease) + 0.55 * (b.hip + hip_ease), 1.32, -0.006),
        Section(b.hip_y, b.hip + hip_ease, 1.3, -0.012),
    ]


def neck(body: BodyMeasurements, ease: float, drop: float, scoop: float) -> tuple[SegmentTube, Cut]:
    """The neck tube rising from the shoulders and the neckline that opens it.

    drop: how far below the neck base the neckline sits at the back; scoop: how much lower
    it sits at the front than at the back (metres over the depth of the neck).
    """
    b = body
    r = (b.neck_girth + ease) / (2 * math.pi)
    tube = SegmentTube((0.0, b.shoulder_y - 0.08, -0.015), (0.0, b.neck_y + 0.06, -0.015), r * 1.1, r, r * 1.1, r, up=(1, 0, 0))
    slope = scoop / (2 * r)
    cut = Cut((0.0, b.neck_y - drop - 0.5 * scoop, 0.0), (0.0, 1.0, slope))
    return tube, cut


def arm(body: BodyMeasurements, side: int, droop_deg: float, reach: float, root: tuple[float, float], end: tuple[float, float]) -> tuple[SegmentTube, np.ndarray, np.ndarray]:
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
    """Two leg tubes from the hip joints to below the hem; ``flare`` widens the leg
    opening by that fraction of its fitted girth."""
    b = body
    top = b.hip_y
    knee_g = max(b.knee_girth + 0.8 * ease, 0.0)
    ankle_g = b.ankle_girth + ease + 0.12  # trousers fall straight past the ankle
    secs = [
        (top, b.thigh_girth + ease),
        (b.crotch_y - 0.03, b.thigh_girth + ease),
        (b.knee_y, knee_g),
        (b.ankle_y, ankle_g),
    ]
    ys = [y for y, _ in secs]
    gs = [g for _, g in secs]
    hem_g = float(np.interp(hem_y, ys[::-1], gs[::-1])) * (1.0 + flare)
    kept = [(y, g) for y, g in secs if y > hem_y + 0.04]
    if flare > 0:
        # Flare grows from the knee (or from the top of a short leg) down to the hem.
        start = max(b.knee_y, hem_y + 0.08) if hem_y < b.knee_y else kept[-1][0]
        kept = [(y, g) for y, g in kept if y >= start]
        if kept[-1][0] > start + 1e-9:
            kept.append((start, float(np.interp(start, ys[::-1], gs[::-1]))))
    kept += [(hem_y, hem_g), (hem_y - 0.05, hem_g * 1.02)]
    out = []
    for side in (1, -1):
        sections = [
            Section(y, g, 1.08, 0.0 if y < top else -0.01, side * (b.leg_spacing + 0.02 * (top - y)))
            for y, g in kept
        ]
        out.append(profile_tube(sections, cap_high=0.12))
    return out

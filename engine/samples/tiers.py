"""A tiered skirt: gathered tiers, each hanging over the seam of the next in a tuck, so
the surface folds back on itself down its length (a ray down the side crosses it three
times under each tier's hem) as well as round it (the gathers)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .body import BodyMeasurements
from .clip import Cut
from .parts import Section, profile_tube
from .skirts import GATHER_COUNT, GATHER_DROP, WAISTBAND, _gather_wave, gather_depth
from .spec import GarmentSpec, check_range

TIER_COUNT = 3  # tiers below the waistband
TUCK_RADIUS = 0.02  # metres: half the gap between the layers of a tuck (3 layers, 4 radii thick)
TIER_OVERLAP = 0.06  # metres: how far a tier's hem hangs below the top of the tuck it folds into
TIER_STEP = 0.035  # metres: how much further out each tier stands than the one above
_SAMPLE = 0.001  # metres between the samples of the profile curve


def _arc(centre: tuple[float, float], r: float, a0: float, a1: float) -> np.ndarray:
    """(k, 2) points of the circle arc from angle a0 to a1 (radians), one every _SAMPLE."""
    n = max(int(abs(a1 - a0) * r / _SAMPLE), 2)
    t = np.linspace(a0, a1, n)
    return np.column_stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)])


def _line(p: tuple[float, float], q: tuple[float, float]) -> np.ndarray:
    n = max(int(np.hypot(q[0] - p[0], q[1] - p[1]) / _SAMPLE), 2)
    return np.linspace(p, q, n)


def tier_profile(top: float, bottom: float, hems: list[float], step: float, r: float) -> np.ndarray:
    """(k, 2) points (u, y) of the skirt's profile from ``top`` down to ``bottom``: u is
    metres out from the base tube, y the height. Tier i stands at u = i * step; above each
    tier hem h in ``hems`` (but the last) the profile turns back up inside the tier in a
    tuck to h + TIER_OVERLAP, turns down again 4 r further in, and once clear of the
    tuck's bottom, flares out to the next tier's u. C1: lines and half circles."""
    parts, u, y = [], 0.0, top
    for i, h in enumerate(hems):
        parts.append(_line((u, y), (u, h + r)))
        parts.append(_arc((u - r, h + r), r, 0.0, -np.pi))  # turning in under the hem
        t = h + TIER_OVERLAP
        parts.append(_line((u - 2 * r, h + r), (u - 2 * r, t - r)))
        parts.append(_arc((u - 3 * r, t - r), r, 0.0, np.pi))  # the top of the tuck, turning down
        inner, nxt = u - 4 * r, (i + 1) * step
        # down past the tuck's bottom (a radius clear of it), then out to the next tier (smoothstep)
        ys = np.arange(t - r, h - r - 0.06, -_SAMPLE)
        s = np.clip((h - r - ys) / 0.06, 0.0, 1.0)
        parts.append(np.column_stack([inner + (nxt - inner) * s * s * (3 - 2 * s), ys]))
        u, y = nxt, float(ys[-1])
    parts.append(_line((u, y), (u, bottom)))
    return np.concatenate(parts)


class TieredTube:
    """The solid inside a tiered profile (tier_profile) around a base tube, its surface
    gathered in GATHER_COUNT soft folds of ``depth(y)`` metres. Field: metres from the
    profile in (u, y), signed by the side of the nearest profile point (negative inside),
    less the gathers' wave."""

    def __init__(self, tube, profile: np.ndarray, depth):
        self.tube, self.depth = tube, depth
        self.points = profile
        tangent = np.gradient(profile, axis=0)
        tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
        self.normals = np.column_stack([-tangent[:, 1], tangent[:, 0]])  # outwards, for a curve going down
        self.tree = cKDTree(profile)

    def __call__(self, p: np.ndarray) -> np.ndarray:
        cx, cz, a, b = self.tube.at(p[:, 1])
        theta = np.arctan2((p[:, 2] - cz) / b, (p[:, 0] - cx) / a)
        q = np.column_stack([self.tube(p), p[:, 1]])
        dist, nearest = self.tree.query(q)
        side = np.einsum("ij,ij->i", q - self.points[nearest], self.normals[nearest])
        out = np.where(side < 0, -dist, dist)
        return out - self.depth(p[:, 1]) * (_gather_wave(GATHER_COUNT * theta / (2 * np.pi)) - 0.5)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = self.tube.bounds()
        d = float(self.points[:, 0].max()) + float(self.depth(np.linspace(lo[1], hi[1], 200)).max())
        return lo - [d, 0.0, d], hi + [d, 0.0, d]


def tiered_skirt(body: BodyMeasurements, kind: str, length: float, fullness: float) -> GarmentSpec:
    """TIER_COUNT gathered tiers under a fitted waistband, each standing TIER_STEP further
    out than the one above and hanging over the next one's seam in a tuck. length: waist
    to hem, metres; fullness: each tier's fabric width over its girth (1 = no gathers)."""
    b = body
    length = check_range(kind, "length", length, 0.35, round(b.waist_y - 0.03, 3))
    fullness = check_range(kind, "fullness", fullness, 1.0, 2.5)
    hem_y, seam_y = b.waist_y - length, b.waist_y - WAISTBAND
    band = b.waist + 0.02
    hip = max(b.hip + 0.10, band)
    full_y = min(b.hip_y, seam_y - 0.4 * (seam_y - hem_y))
    # the base tube: the band, then a bell out to the hips (the tiers stand out from it)
    tube = profile_tube([Section(b.waist_y + 0.05, band, 1.35), Section(b.waist_y, band, 1.35),
                         Section(seam_y, band, 1.35),
                         Section(seam_y - 0.4 * (seam_y - full_y), band + 0.75 * (hip - band), 1.32),
                         Section(full_y, hip, 1.3), Section(hem_y - 0.05, hip, 1.3)])
    tier = (seam_y - hem_y) / TIER_COUNT
    hems = [seam_y - (i + 1) * tier for i in range(TIER_COUNT - 1)]
    profile = tier_profile(b.waist_y + 0.05, hem_y - 0.05, hems, TIER_STEP, TUCK_RADIUS)
    ratio = float(gather_depth(np.array([fullness]))[0])

    def depth(y: np.ndarray) -> np.ndarray:
        _, _, ax, bx = tube.at(y)
        girth = np.pi * (3 * (ax + bx) - np.sqrt((3 * ax + bx) * (ax + 3 * bx)))  # Ramanujan
        t = np.clip((seam_y - y) / GATHER_DROP, 0.0, 1.0)
        return ratio * girth / GATHER_COUNT * t * t * (3 - 2 * t)

    field = TieredTube(tube, profile, depth)
    lo, hi = field.bounds()
    lo[1], hi[1] = hem_y - 0.02, b.waist_y + 0.02
    cuts = [Cut((0.0, b.waist_y, 0.0), (0.0, 1.0, 0.0)), Cut((0.0, hem_y, 0.0), (0.0, -1.0, 0.0))]
    return GarmentSpec(field, lo - [0.01, 0, 0.01], hi + [0.01, 0, 0.01], cuts)

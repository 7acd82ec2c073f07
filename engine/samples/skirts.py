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


PLEAT_COUNT = 12  # knife pleats around the skirt
PLEAT_UNDERLAY = 0.3  # share of each pleat's width taken by the fold that goes back in
PLEAT_LEAN = 0.35  # how far (in pleat widths) the fold leans over its neighbour from inside to out


def _knife_wave(phase: np.ndarray) -> np.ndarray:
    """(n,) -> (n,) in [0, 1]: a knife pleat's profile over one period, the face rising
    slowly outwards, the underlay falling steeply back in."""
    t = np.mod(phase, 1.0)
    rise = 1.0 - PLEAT_UNDERLAY
    return np.where(t < rise, t / rise, (1.0 - t) / PLEAT_UNDERLAY)


class PleatedTube:
    """A skirt tube with deep knife pleats: its radius zig-zags out by up to ``depth(y)``
    metres around the waist, PLEAT_COUNT times. The phase of the zig-zag shifts with the
    distance from the inner surface, so each fold leans over the next and the surface
    folds back on itself (a ray from the axis crosses it three times), as pressed pleats
    do. Field in metres near the surface, negative inside."""

    def __init__(self, tube, depth):
        self.tube, self.depth = tube, depth

    def __call__(self, p: np.ndarray) -> np.ndarray:
        cx, cz, a, b = self.tube.at(p[:, 1])
        theta = np.arctan2((p[:, 2] - cz) / b, (p[:, 0] - cx) / a)
        out = self.tube(p)  # metres outside the fitted tube
        d = self.depth(p[:, 1])
        lean = PLEAT_LEAN * np.clip(out / np.maximum(d, 1e-3), 0.0, 1.0)
        return out - d * _knife_wave(PLEAT_COUNT * theta / (2 * np.pi) - lean)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = self.tube.bounds()
        d = float(self.depth(np.linspace(lo[1], hi[1], 200)).max())
        return lo - [d, 0.0, d], hi + [d, 0.0, d]


def pleated_skirt(body: BodyMeasurements, kind: str, length: float, flare: float, pleat_depth: float) -> GarmentSpec:
    """A skirt with PLEAT_COUNT deep knife pleats, stitched flat over the hips and open
    from the hip line down. length: waist to hem, metres; flare: as for ``skirt``;
    pleat_depth: how far each fold stands out, metres (0 = a plain skirt)."""
    spec = skirt(body, kind, length, flare)
    depth = check_range(kind, "pleat_depth", pleat_depth, 0.0, 0.12)
    start, full = 0.5 * (body.waist_y + body.hip_y), body.hip_y - 0.04

    def depth_at(y: np.ndarray) -> np.ndarray:
        return depth * np.clip((start - y) / (start - full), 0.0, 1.0)

    field = PleatedTube(spec.field, depth_at)
    lo, hi = field.bounds()
    lo[1], hi[1] = spec.lo[1], spec.hi[1]
    return GarmentSpec(field, lo - [0.01, 0, 0.01], hi + [0.01, 0, 0.01], spec.cuts)

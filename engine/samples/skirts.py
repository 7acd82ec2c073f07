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


GATHER_COUNT = 16  # soft folds around a gathered skirt
GATHER_DROP = 0.05  # metres below the waistband seam over which the folds grow from flat to full
GATHER_LEAN = 0.45  # how far (in fold widths) a fold as deep as it is wide leans over its neighbour
WAISTBAND = 0.035  # the fitted band's height, metres


def _gather_wave(t: np.ndarray) -> np.ndarray:
    """(n,) -> (n,) in [0, 1]: a soft fold's profile over one period, a cosine."""
    return 0.5 - 0.5 * np.cos(2 * np.pi * t)


# The length of one period of the fold _gather_wave(x / w) * d over its width w, as a
# function of k = pi d / w: (1 / 2 pi) integral of sqrt(1 + k^2 sin^2 u) over a period.
_K = np.linspace(0.0, 12.0, 241)
_U = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)  # the mean over a period of a periodic integrand
_LENGTH = np.sqrt(1 + np.outer(_K**2, np.sin(_U) ** 2)).mean(axis=1)


def gather_depth(fullness: np.ndarray) -> np.ndarray:
    """(n,) fabric length / girth -> (n,) fold depth / fold width: the depth at which soft
    folds take up that much fabric (0 where there is no more fabric than girth)."""
    return np.interp(np.maximum(fullness, 1.0), _LENGTH, _K) / np.pi


class GatheredTube:
    """A tube whose fabric is wider than its girth, taken up by GATHER_COUNT soft folds:
    its radius waves in and out around the tube by ``depth(y)`` metres (peak to trough).
    A fold leans over its neighbour in proportion to its depth over its width (its phase
    shifts with the distance from its trough; ``lean(y)`` fold widths at the crest), as
    deep gathers fall: past a lean of 1/pi the surface folds back on itself (at the
    defaults, only the deepest folds, just under the band); shallow folds stand upright.
    Field in metres near the surface, negative inside."""

    def __init__(self, tube, depth, lean):
        self.tube, self.depth, self.lean = tube, depth, lean

    def __call__(self, p: np.ndarray) -> np.ndarray:
        cx, cz, a, b = self.tube.at(p[:, 1])
        theta = np.arctan2((p[:, 2] - cz) / b, (p[:, 0] - cx) / a)
        out = self.tube(p)  # metres outside the mean tube
        d = self.depth(p[:, 1])
        # 0 at a fold's trough, 1 at its crest: how far up the fold the point lies
        s = np.clip(out / np.maximum(d, 1e-4) + 0.5, 0.0, 1.0)
        phase = GATHER_COUNT * theta / (2 * np.pi) - self.lean(p[:, 1]) * s
        return out - d * (_gather_wave(phase) - 0.5)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = self.tube.bounds()
        d = float(self.depth(np.linspace(lo[1], hi[1], 200)).max())
        return lo - [d, 0.0, d], hi + [d, 0.0, d]


def gathered_skirt(body: BodyMeasurements, kind: str, length: float, flare: float, fullness: float) -> GarmentSpec:
    """A skirt gathered onto a fitted waistband: a width of fabric ``fullness`` times the
    band's girth, taken up by GATHER_COUNT soft folds that are deep and close under the
    band and open out towards the hem as the skirt widens. length: waist to hem, metres;
    flare: the hem's mean girth over the mean girth at the hip, minus 1."""
    b = body
    length = check_range(kind, "length", length, 0.25, round(b.waist_y - 0.03, 3))
    flare = check_range(kind, "flare", flare, 0.0, 1.0)
    fullness = check_range(kind, "fullness", fullness, 1.0, 3.0)
    hem_y, seam_y = b.waist_y - length, b.waist_y - WAISTBAND
    band = b.waist + 0.02
    hip = max(b.hip + 0.10, band)  # the gathers stand off the hips
    # The mean surface: the band, then a bell that stands out to the hips within a
    # hand's width of the seam and widens by ``flare`` from the hip line to the hem.
    full_y = min(b.hip_y, seam_y - 0.5 * (seam_y - hem_y))
    sections = [Section(b.waist_y + 0.05, band, 1.35), Section(b.waist_y, band, 1.35), Section(seam_y, band, 1.35),
                Section(seam_y - 0.4 * (seam_y - full_y), band + 0.75 * (hip - band), 1.32),
                Section(full_y, hip, 1.3)]
    sections += [Section(y, hip * (1 + flare * (full_y - y) / (full_y - hem_y)), 1.3)
                 for y in np.linspace(full_y, hem_y - 0.05, 5)[1:]]
    tube = profile_tube(sections)
    width = fullness * band

    def shape(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Fold depth (metres) and depth / fold width at heights y (n,)."""
        _, _, ax, bx = tube.at(y)
        girth = np.pi * (3 * (ax + bx) - np.sqrt((3 * ax + bx) * (ax + 3 * bx)))  # Ramanujan
        fold = girth / GATHER_COUNT
        ratio = gather_depth(width / girth)
        # from flat at the stitching to full over GATHER_DROP (smoothstep)
        t = np.clip((seam_y - y) / GATHER_DROP, 0.0, 1.0)
        return ratio * fold * t * t * (3 - 2 * t), ratio

    field = GatheredTube(tube, lambda y: shape(y)[0], lambda y: GATHER_LEAN * np.minimum(shape(y)[1], 1.0))
    lo, hi = field.bounds()
    lo[1], hi[1] = hem_y - 0.02, b.waist_y + 0.02
    cuts = [Cut((0.0, b.waist_y, 0.0), (0.0, 1.0, 0.0)), Cut((0.0, hem_y, 0.0), (0.0, -1.0, 0.0))]
    return GarmentSpec(field, lo - [0.01, 0, 0.01], hi + [0.01, 0, 0.01], cuts)

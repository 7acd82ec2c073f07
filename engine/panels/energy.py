"""The panel fitting energy: the paper's Eq. (7)-(11), an oversize term, validity penalties.

    E = E_shape + E_balance + w_g E_gap + w_x E_excess + w_r E_reach + penalty
    E_shape = e_A + e_B,  e_X = D(p, s_X)
    D(p, s) = (1 - lam) turn(p, fine s) + lam turn(p, coarse s) + beta |log(area p / area s)|
    E_balance = |e_A - e_B|
    E_gap = G(p, s_A) + G(p, s_B),      G = (area s - area(p n s)) / area s
    E_excess = X(p, s_A) + X(p, s_B),   X = (area p - area(p n s)) / area s

E_excess (the reference implementation's "oversize penalty"): the paper lets a panel carry
"a small amount of excess" as seam allowance (Fig. 5), but E_gap alone rewards growing a
panel until it covers everything: the turning and area terms are weak next to
w_g E_gap, so panels came out up to 2.5x their regions (D_p 1.7). With the excess priced
at EXCESS_WEIGHT per unit area ratio, below w_g, fabric lying on one region but not the
other still pays for itself (it closes a gap: w_g > w_x), fabric outside both regions
does not (it costs 2 w_x and closes nothing): the panel hugs the union of the two
regions. E_shape and E_balance are kept as the paper has them.

G and X are normalised by the segment's (flattened) area so the weights are scale free: the
same weight means the same thing for a 10 cm gusset and a 60 cm skirt panel. During
fitting the panel lives in segment A's flattening frame and s_B has been rigidly aligned
into that frame (see fit.py), so G and X use that fixed frame; the final placements are
then re-optimised. The area in D is the flattened (2D) area, as the panel is 2D.

Cost of one evaluation (what Nelder-Mead calls a few hundred times per panel): one step
function of the panel, the four exact turning distances in one vectorised pass (every
critical shift, see turning.TurningSet, against outlines simplified to TURN_TOLERANCE), and
one vectorised shapely intersection of the panel with both regions (outlines simplified
to ENERGY_TOLERANCE).
"""

from __future__ import annotations

from dataclasses import dataclass, asdict
from typing import Dict, Optional

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..model import FREE_EDGE, Flattening, Settings
from ..geometry.polygon import signed_area
from .shape import ENERGY_TOLERANCE, TURN_TOLERANCE, simplified, validity_penalty
from .turning import TurningSet, TurningTarget, step_function

# share of the seam allowance a sewing line may reach past the panel (engine.assembly.sewing.lines
# imports it from here: the fit and the lines must agree on it)
REACH_SHARE = 0.5
SEAM_STEP = 0.01  # metres between the seam points of E_reach


def fit_reach(settings: Settings) -> float:
    """The reach E_reach asks the panel to give every seam point: half the seam allowance.
    The extension (line_reach) is left for what the fit could not reach, so it stays
    small."""
    return REACH_SHARE * float(settings.seam_allowance)


def line_reach(settings: Settings) -> float:
    """How far past the panel's edge a sewing line may follow its garment's seam line:
    half the seam allowance, plus the extension the designer allows (the piece's cut line
    then bulges there)."""
    return REACH_SHARE * float(settings.seam_allowance) + max(float(settings.seam_extension), 0.0)


def seam_points(fl: Flattening) -> np.ndarray:
    """(m, 2) points every SEAM_STEP or closer along the flattening's boundary edges that
    are sewn to a neighbour patch outside it (boundary_tags != FREE_EDGE)."""
    pts = np.asarray(fl.uv, float)[fl.boundary]
    nxt = np.roll(pts, -1, axis=0)
    out = []
    for a, b, t in zip(pts, nxt, np.asarray(fl.boundary_tags)):
        if t == FREE_EDGE:
            continue
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / SEAM_STEP)))
        out.append(a + np.linspace(0.0, 1.0, n, endpoint=False)[:, None] * (b - a))
    return np.vstack(out) if out else np.zeros((0, 2))


# Weight of the excess (oversize) area ratio; see the module docstring. Below the gap
# weight on purpose (a gap stretches the fabric, an excess is folded in as seam
# allowance), so panels cover both regions, yet above zero, so they stop there.
EXCESS_WEIGHT = 1.0


@dataclass
class Target:
    """One segment as a fitting target, in the fitting frame.

    fine: (n, 2) CCW boundary; coarse: (c, 2) CCW corner polygon; outline: the
    simplified boundary used for areas.
    """

    fine: np.ndarray
    coarse: np.ndarray
    fine_turn: TurningTarget
    coarse_turn: TurningTarget
    geom: object
    area: float
    outline: np.ndarray = None
    seam_points: Optional[np.ndarray] = None  # (m, 2) points of the edges sewn to a neighbour

    @classmethod
    def of(cls, fine: np.ndarray, coarse: np.ndarray, seam_points: Optional[np.ndarray] = None) -> "Target":
        """Targets use the outline simplified far below cutting precision (see shape.py)."""
        outline = simplified(fine, ENERGY_TOLERANCE)
        g = Polygon(outline)
        if not g.is_valid:
            g = shapely.make_valid(g)
        shapely.prepare(g)
        turn_fine = TurningTarget.of(simplified(fine, TURN_TOLERANCE))
        return cls(fine, coarse, turn_fine, TurningTarget.of(simplified(coarse, TURN_TOLERANCE)), g,
                   float(g.area), outline, seam_points)

    def distance(self, poly: np.ndarray, settings: Settings, step=None, area=None) -> float:
        """D(poly, this segment), exact; ``step`` = step_function(poly) and ``area`` its
        area when already known."""
        step = step_function(poly) if step is None else step
        turn = ((1 - settings.lam) * self.fine_turn.exact_distance(step)
                + settings.lam * self.coarse_turn.exact_distance(step))
        area = abs(signed_area(poly)) if area is None else area
        return turn + settings.beta * abs(np.log(max(area, 1e-12) / self.area))

    def intersection_area(self, poly: np.ndarray) -> float:
        try:
            return float(shapely.area(shapely.intersection(shapely.polygons(poly), self.geom)))
        except shapely.errors.GEOSException:
            return 0.0

    def gap_ratio(self, poly: np.ndarray) -> float:
        return float((self.area - self.intersection_area(poly)) / self.area)

    def excess_ratio(self, poly: np.ndarray) -> float:
        return float(max(abs(signed_area(poly)) - self.intersection_area(poly), 0.0) / self.area)


def reach_ratio(points: Optional[np.ndarray], poly: np.ndarray, reach: float) -> float:
    """Mean, over a region's seam points, of how far beyond ``reach`` outside the panel
    they lie, in units of the reach (E_reach's R)."""
    if points is None or len(points) == 0 or reach <= 0:
        return 0.0
    from .reach_kernel import beyond_reach_sum

    pts = np.ascontiguousarray(points, dtype=np.float64)
    return float(beyond_reach_sum(pts, np.ascontiguousarray(poly, dtype=np.float64), float(reach)) / (len(pts) * reach))


@dataclass
class EnergyTerms:
    total: float
    shape: float
    balance: float
    gap: float  # E_gap (sum of the two uncovered area ratios)
    e_a: float
    e_b: float
    gap_ratio_a: float
    gap_ratio_b: float
    penalty: float
    excess: float = 0.0  # E_excess (sum of the two excess area ratios)
    excess_ratio_a: float = 0.0
    excess_ratio_b: float = 0.0
    reach: float = 0.0  # E_reach (sum over the two regions)

    def as_dict(self) -> Dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}


def combine(e_a: float, e_b: float, g_a: float, g_b: float, penalty: float, w_gap,
            x_a: float = 0.0, x_b: float = 0.0, w_excess: Optional[float] = None,
            reach: float = 0.0, w_reach: float = 0.0) -> EnergyTerms:
    """w_gap: one weight for both gaps, or (w_a, w_b), one per region."""
    w_excess = EXCESS_WEIGHT if w_excess is None else w_excess
    w_a, w_b = (w_gap, w_gap) if np.isscalar(w_gap) else w_gap
    shape = e_a + e_b
    balance = abs(e_a - e_b)
    gap = g_a + g_b
    excess = x_a + x_b
    return EnergyTerms(shape + balance + w_a * g_a + w_b * g_b + w_excess * excess + w_reach * reach + penalty,
                       shape, balance, gap, e_a, e_b, g_a, g_b, penalty, excess, x_a, x_b, reach)


def _invalid(pen: float) -> EnergyTerms:
    return EnergyTerms(pen, 0, 0, 0, 0, 0, 1, 1, pen, 0, 0, 0)


class PanelEnergy:
    """Callable energy of a flat corner vector (2k,) for Nelder-Mead."""

    def __init__(self, target_a: Target, target_b: Target, settings: Settings,
                 w_excess: Optional[float] = None, gap_weights=None):
        self.a, self.b, self.settings = target_a, target_b, settings
        self.gap_weights = settings.w_gap if gap_weights is None else tuple(gap_weights)
        self.w_excess = EXCESS_WEIGHT if w_excess is None else w_excess
        self.reach = fit_reach(settings)
        self.w_reach = settings.w_reach
        self._geoms = np.array([target_a.geom, target_b.geom], dtype=object)
        self._areas = np.array([target_a.area, target_b.area])
        self._turn = TurningSet([target_a.fine_turn, target_a.coarse_turn, target_b.fine_turn, target_b.coarse_turn])
        lam = settings.lam
        self._mix = np.array([1.0 - lam, lam, 1.0 - lam, lam])
        self.evaluations = 0

    def terms(self, corners: np.ndarray) -> EnergyTerms:
        p = np.asarray(corners, dtype=float).reshape(-1, 2)
        pen = validity_penalty(p, self.settings.min_edge)
        if pen >= 1.0e3:  # no meaningful shape terms for a crossing / clockwise polygon
            return _invalid(pen)
        area = signed_area(p)
        turn = self._turn.distances(step_function(p)) * self._mix
        logs = self.settings.beta * np.abs(np.log(max(area, 1e-12) / self._areas))
        e_a = float(turn[0] + turn[1] + logs[0])
        e_b = float(turn[2] + turn[3] + logs[1])
        try:
            inter = shapely.area(shapely.intersection(shapely.polygons(p), self._geoms))
        except shapely.errors.GEOSException:
            return _invalid(pen + 1.0e3)
        g = (self._areas - inter) / self._areas
        x = np.maximum(area - inter, 0.0) / self._areas
        r = 0.0
        if self.w_reach > 0:
            r = reach_ratio(self.a.seam_points, p, self.reach) + reach_ratio(self.b.seam_points, p, self.reach)
        return combine(e_a, e_b, float(g[0]), float(g[1]), pen, self.gap_weights,
                       float(x[0]), float(x[1]), self.w_excess, r, self.w_reach)

    def __call__(self, x: np.ndarray) -> float:
        self.evaluations += 1
        return self.terms(x).total

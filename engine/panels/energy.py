"""The panel fitting energy of the paper's Eq. (7)-(11), plus validity penalties.

    E = E_shape + E_balance + w_g E_gap + penalty
    E_shape = e_A + e_B,  e_X = D(p, s_X)
    D(p, s) = (1 - lam) turn(p, fine s) + lam turn(p, coarse s) + beta |log(area p / area s)|
    E_balance = |e_A - e_B|
    E_gap = G(p, s_A) + G(p, s_B),  G = (area s - area(p n s)) / area s

G is normalised by the segment's (flattened) area so w_g is scale free: the same weight
means the same thing for a 10 cm gusset and a 60 cm skirt panel. During fitting the panel
lives in segment A's flattening frame and s_B has been rigidly aligned into that frame
(see fit.py), so G uses that fixed frame; the final placements are then re-optimised,
which can only lower G. The area in D is the flattened (2D) area, as the panel is 2D.
"""

from __future__ import annotations

from dataclasses import dataclass, asdict
from typing import Dict

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..model import Settings
from .shape import FIT_TOLERANCE, TURN_TOLERANCE, signed_area, simplified, validity_penalty
from .turning import TurningTarget, step_function, turning_cells


@dataclass
class Target:
    """One segment as a fitting target, in the fitting frame.

    fine: (n, 2) CCW boundary; coarse: (c, 2) CCW corner polygon.
    """

    fine: np.ndarray
    coarse: np.ndarray
    fine_turn: TurningTarget
    coarse_turn: TurningTarget
    geom: object
    area: float

    @classmethod
    def of(cls, fine: np.ndarray, coarse: np.ndarray) -> "Target":
        """Targets use the outline simplified far below cutting precision (see shape.py)."""
        g = Polygon(simplified(fine, FIT_TOLERANCE))
        if not g.is_valid:
            g = shapely.make_valid(g)
        shapely.prepare(g)
        turn_fine = TurningTarget.of(simplified(fine, TURN_TOLERANCE))
        return cls(fine, coarse, turn_fine, TurningTarget.of(simplified(coarse, TURN_TOLERANCE)), g, float(g.area))

    def distance(self, poly: np.ndarray, settings: Settings, cells=None) -> float:
        """D(poly, this segment); ``cells`` = turning_cells(poly) when already known."""
        f = turning_cells(poly) if cells is None else cells
        step = step_function(poly)
        turn = ((1 - settings.lam) * self.fine_turn.distance_cells(f, step)
                + settings.lam * self.coarse_turn.distance_cells(f, step))
        area = abs(signed_area(poly))
        return turn + settings.beta * abs(np.log(max(area, 1e-12) / self.area))

    def gap_ratio(self, poly: np.ndarray) -> float:
        try:
            inter = shapely.area(shapely.intersection(shapely.polygons(poly), self.geom))
        except shapely.errors.GEOSException:
            inter = 0.0
        return float((self.area - inter) / self.area)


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

    def as_dict(self) -> Dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}


def combine(e_a: float, e_b: float, g_a: float, g_b: float, penalty: float, w_gap: float) -> EnergyTerms:
    shape = e_a + e_b
    balance = abs(e_a - e_b)
    gap = g_a + g_b
    return EnergyTerms(shape + balance + w_gap * gap + penalty, shape, balance, gap, e_a, e_b, g_a, g_b, penalty)


class PanelEnergy:
    """Callable energy of a flat corner vector (2k,) for Nelder-Mead."""

    def __init__(self, target_a: Target, target_b: Target, settings: Settings):
        self.a, self.b, self.settings = target_a, target_b, settings
        self.evaluations = 0

    def terms(self, corners: np.ndarray) -> EnergyTerms:
        p = np.asarray(corners, dtype=float).reshape(-1, 2)
        pen = validity_penalty(p, self.settings.min_edge)
        if pen >= 1.0e3:  # no meaningful shape terms for a crossing / clockwise polygon
            return EnergyTerms(pen, 0, 0, 0, 0, 0, 1, 1, pen)
        f = turning_cells(p)
        e_a = self.a.distance(p, self.settings, f)
        e_b = self.b.distance(p, self.settings, f)
        return combine(e_a, e_b, self.a.gap_ratio(p), self.b.gap_ratio(p), pen, self.settings.w_gap)

    def __call__(self, x: np.ndarray) -> float:
        self.evaluations += 1
        return self.terms(x).total

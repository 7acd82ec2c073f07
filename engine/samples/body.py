"""Body measurements and the landmarks a garment is built around.

Heights are fractions of the stature taken from adult anthropometric tables (a woman
of about 1.70 m); girths are circumferences in metres, turned into ellipses whose
width/depth ratio follows the body (a torso is wider than it is deep).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import SettingsError


def ellipse_axes(circumference: float, ratio: float) -> tuple[float, float]:
    """Semi-axes (a, b), a = ratio * b, of the ellipse with this perimeter.

    Uses Ramanujan's perimeter formula, exact to 1e-4 for the ratios of a body.
    """
    k = ratio
    b = circumference / (math.pi * (3 * (k + 1) - math.sqrt((3 * k + 1) * (k + 3))))
    return k * b, b


@dataclass(frozen=True)
class BodyMeasurements:
    """An adult body: stature and three girths, metres."""

    height: float = 1.70
    bust: float = 0.90
    waist: float = 0.72
    hip: float = 0.96

    def __post_init__(self) -> None:
        for name in ("height", "bust", "waist", "hip"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise SettingsError(f"body {name} must be a positive length in metres, got {value!r}")
        if not 1.0 <= self.height <= 2.3:
            raise SettingsError(
                f"body height {self.height:.3f} m is outside 1.0-2.3 m: give the stature in metres"
            )
        for name in ("bust", "waist", "hip"):
            value = getattr(self, name)
            if not 0.3 * self.height <= value <= 1.2 * self.height:
                raise SettingsError(
                    f"body {name} girth {value:.3f} m does not fit a {self.height:.2f} m body "
                    f"(expected {0.3 * self.height:.2f}-{1.2 * self.height:.2f} m): "
                    "give the circumference in metres"
                )

    # Landmark heights above the floor.
    @property
    def neck_y(self) -> float:
        return 0.845 * self.height

    @property
    def shoulder_y(self) -> float:
        return 0.815 * self.height

    @property
    def armpit_y(self) -> float:
        return 0.745 * self.height

    @property
    def bust_y(self) -> float:
        return 0.715 * self.height

    @property
    def underbust_y(self) -> float:
        return 0.675 * self.height

    @property
    def waist_y(self) -> float:
        return 0.625 * self.height

    @property
    def hip_y(self) -> float:
        return 0.52 * self.height

    @property
    def crotch_y(self) -> float:
        return 0.465 * self.height

    @property
    def knee_y(self) -> float:
        return 0.285 * self.height

    @property
    def ankle_y(self) -> float:
        return 0.05 * self.height

    # Widths and limb girths, scaled from the torso girths they correlate with.
    @property
    def shoulder_half_width(self) -> float:
        return 0.1 * self.bust + 0.053 * self.height

    @property
    def neck_girth(self) -> float:
        return 0.37 * self.bust

    @property
    def upper_arm_girth(self) -> float:
        return 0.31 * self.bust

    @property
    def thigh_girth(self) -> float:
        return 0.6 * self.hip

    @property
    def knee_girth(self) -> float:
        return 0.39 * self.hip

    @property
    def ankle_girth(self) -> float:
        return 0.24 * self.hip

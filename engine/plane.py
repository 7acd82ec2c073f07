"""Plane geometry shared by the two turning-function codes (the segment distance in
engine/distance/ and the panel fit's in engine/panels/turning.py) and the panel checks:
one definition, so an orientation or angle convention cannot drift between them."""

from __future__ import annotations

import numpy as np

TWO_PI = 2.0 * np.pi


def signed_area(poly: np.ndarray) -> float:
    """Shoelace area of (n, 2), positive when counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))

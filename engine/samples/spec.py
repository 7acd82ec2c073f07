"""What a garment family hands to the surface builder, and checks of style values."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Union

import numpy as np

from ..errors import SettingsError
from .clip import Cut, EllipsoidCut
from .implicit import Field


@dataclass
class GarmentSpec:
    """An implicit solid (field), the box to sample it in (lo, hi: (3,) metres), and the
    cuts that open it."""

    field: Field
    lo: np.ndarray
    hi: np.ndarray
    cuts: List[Union[Cut, EllipsoidCut]] = field(default_factory=list)


def check_range(kind: str, name: str, value: float, low: float, high: float) -> float:
    """``value`` as a float if low <= value <= high, else a SettingsError for the user."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise SettingsError(f"{kind}: {name} must be a number in metres, got {value!r}") from None
    if not math.isfinite(v) or not low <= v <= high:
        raise SettingsError(
            f"{kind}: {name} = {v:g} is out of range; use a value from {low:g} to {high:g}"
        )
    return v

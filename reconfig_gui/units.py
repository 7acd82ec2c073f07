"""The window's one unit system for lengths and areas.

The engine stores metres (and square metres); the window shows every length in the
designer's unit (centimetres unless they chose another, kept in QSettings) and every
area in its square. Conversions happen here and only here, so the settings, the match
table, the metrics and the hover text always agree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from engine.mesh import UNIT_SCALES

KEY = "units/length"
DEFAULT = "cm"


@dataclass(frozen=True)
class Units:
    name: str  # "cm", "mm", "in"
    per_metre: float  # how many of this unit make a metre
    decimals: int  # for lengths as a designer measures them (a seam allowance)
    area_decimals: int
    title: str  # for the menu

    @property
    def area_name(self) -> str:
        return f"{self.name}²"

    def length(self, metres: float) -> float:
        return metres * self.per_metre

    def to_metres(self, value: float) -> float:
        return value / self.per_metre

    def area(self, square_metres: float) -> float:
        return square_metres * self.per_metre ** 2

    def length_text(self, metres: float) -> str:
        if not math.isfinite(metres):
            return "?"
        return f"{self.length(metres):.{self.decimals}f} {self.name}"

    def area_text(self, square_metres: float) -> str:
        if not math.isfinite(square_metres):
            return "?"
        return f"{self.area(square_metres):,.{self.area_decimals}f} {self.area_name}"


# The engine's unit names and sizes (engine.mesh.UNIT_SCALES); the metre is left out: a
# designer measures seam allowances in the smaller units.
UNITS = {
    "cm": Units("cm", 1 / UNIT_SCALES["cm"], 1, 0, "Centimetres (cm)"),
    "mm": Units("mm", 1 / UNIT_SCALES["mm"], 0, 0, "Millimetres (mm)"),
    "in": Units("in", 1 / UNIT_SCALES["in"], 2, 1, "Inches (in)"),
}


def get(name: str) -> Units:
    return UNITS.get(name, UNITS[DEFAULT])


def load(qsettings) -> Units:
    """The designer's unit from QSettings (centimetres when none or unknown)."""
    return get(str(qsettings.value(KEY, DEFAULT) or DEFAULT))


def save(qsettings, units: Units) -> None:
    qsettings.setValue(KEY, units.name)

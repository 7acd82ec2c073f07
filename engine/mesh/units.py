"""Length units of a garment file, given by the user or guessed from its size.

No common mesh format records its units. A garment worn by a person has a largest
bounding-box extent between 0.2 m (a glove, a collar) and 2.5 m (a long dress, a T-pose
shirt with sleeves out); of the units that put the file in that range we take the one
that makes it the size of an adult's garment (:data:`TYPICAL_EXTENT`) if there is one,
else the most common one in garment files, in the order of :data:`GUESS_ORDER`.

Why the typical size matters: an adult garment in inches is 18 to 60 file units across,
which in centimetres is also a garment-sized 0.18 to 0.6 m. Taking centimetres whenever
they fit read every inch file of an adult garment as a child's one, 2.54 times too
small. Now a file 20 to 45 units across is read in inches (0.5 to 1.15 m) rather than
as a 0.2 to 0.45 m garment in centimetres, and the load warns that centimetres would
also fit (engine.mesh.validate), so a child's garment in centimetres is one flag away.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from ..errors import GarmentError

UNIT_SCALES = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254}
UNIT_CHOICES = ("auto",) + tuple(UNIT_SCALES)
GUESS_ORDER = ("m", "cm", "mm", "in")  # every unit of UNIT_SCALES, the likeliest first
PLAUSIBLE_EXTENT = (0.2, 2.5)  # metres, largest bounding-box extent of a garment
# metres: an adult's skirt, top, dress or trousers (a crop top 0.45 m wide to a maxi dress
# 1.6 m long); preferred over a smaller or larger reading that is merely plausible
TYPICAL_EXTENT = (0.45, 1.6)


@dataclass
class UnitChoice:
    """How file coordinates become metres: metres = file * scale.

    guessed: the units came from the size, not from the user; plausible: the size in
    metres lies in PLAUSIBLE_EXTENT; typical: it lies in TYPICAL_EXTENT (an adult's
    garment); alternatives: other units that would also give a plausible size.
    """

    units: str
    scale: float
    guessed: bool
    plausible: bool
    extent_m: float
    alternatives: List[str] = field(default_factory=list)
    typical: bool = False


def choose_units(largest_extent: float, units: str = "auto", source: str = "the garment") -> UnitChoice:
    """Pick the units of a file whose largest bounding-box extent is ``largest_extent``.

    Raises GarmentError for an unknown unit name, and for ``auto`` when no unit gives a
    plausible garment size (explicit units are always obeyed; ``plausible`` tells).
    """
    name = (units or "auto").strip().lower()
    if name not in UNIT_CHOICES:
        raise GarmentError(
            f"{source}: unknown units '{units}'. Use one of {', '.join(UNIT_CHOICES)}."
        )
    lo, hi = PLAUSIBLE_EXTENT
    fits = [u for u in GUESS_ORDER if lo <= largest_extent * UNIT_SCALES[u] <= hi]
    if name != "auto":
        size = largest_extent * UNIT_SCALES[name]
        return UnitChoice(name, UNIT_SCALES[name], False, lo <= size <= hi, size, [u for u in fits if u != name],
                          is_typical(size))
    if not fits:
        sizes = ", ".join(f"{largest_extent * UNIT_SCALES[u]:.3g} m in {u}" for u in GUESS_ORDER)
        raise GarmentError(
            f"{source}: its size ({largest_extent:.4g} file units across) is not that of a garment "
            f"in any unit ({sizes}; a garment is {lo} to {hi} m across). "
            f"Give the units explicitly (--units {'|'.join(UNIT_SCALES)}) or scale the mesh."
        )
    typical = [u for u in fits if is_typical(largest_extent * UNIT_SCALES[u])]
    best = (typical or fits)[0]
    size = largest_extent * UNIT_SCALES[best]
    return UnitChoice(best, UNIT_SCALES[best], True, True, size, [u for u in fits if u != best], is_typical(size))


def is_typical(extent_m: float) -> bool:
    """Whether a garment ``extent_m`` metres across is the size of an adult's garment."""
    return TYPICAL_EXTENT[0] <= extent_m <= TYPICAL_EXTENT[1]

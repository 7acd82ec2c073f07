"""Passmarks that make the two sides of a seam meet: at both ends of every seam and
about every NOTCH_STEP along it, at equal shares of the two sides' lengths, so whatever
the tailor eases is spread evenly between two marks. Each carries its seam's label."""

from __future__ import annotations

from typing import List

from ...model import Notch, SewnSeam

NOTCH_STEP = 0.10  # metres between passmarks along a seam


def seam_notches(seam: SewnSeam, perimeter_first: float, perimeter_second: float) -> List[Notch]:
    """The passmarks of one seam on both its panels (positions along their lines)."""
    longer = max(seam.length_first, seam.length_second)
    parts = max(1, int(round(longer / NOTCH_STEP)))
    out: List[Notch] = []
    for k in range(parts + 1):
        f = k / parts
        end = k in (0, parts)
        out.append(Notch(seam.garment, seam.first.panel,
                         (seam.first.start + f * seam.length_first) % perimeter_first, seam.label, end))
        g = f if seam.aligned else 1.0 - f
        out.append(Notch(seam.garment, seam.second.panel,
                         (seam.second.start + g * seam.length_second) % perimeter_second, seam.label, end))
    return out


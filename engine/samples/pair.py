"""The bundled default pair: a skirt and a crop top of about the same surface area,
like the paper's Figure 1 (the method needs the two garments within ~10% in area)."""

from __future__ import annotations

from ..model import Garment
from .garments import make_garment

# A flared mini skirt and the default crop top (waist length); the skirt length was
# found with scripts/make_samples.py --tune so that the two areas agree within 0.5%.
PAIR_STYLE = {
    "straight_skirt": {"length": 0.217, "flare": 0.25},
    "crop_top": {"length": 0.34, "flare": 0.05},
}


def default_pair() -> tuple[Garment, Garment]:
    """(skirt, crop top) on the default body, named "skirt" and "crop_top"."""
    skirt = make_garment("straight_skirt", **PAIR_STYLE["straight_skirt"])
    top = make_garment("crop_top", **PAIR_STYLE["crop_top"])
    skirt.name, top.name = "skirt", "crop_top"
    return skirt, top

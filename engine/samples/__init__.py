"""Procedural sample garments built on body measurements, and the bundled sample pair.

    make_garment("crop_top", BodyMeasurements(height=1.65), length=0.3) -> Garment
"""

from .body import BodyMeasurements
from .garments import GARMENT_TYPES, garment_types, make_garment
from .obj import read_obj, write_obj
from .pair import PAIR_STYLE, default_pair

__all__ = [
    "BodyMeasurements",
    "GARMENT_TYPES",
    "PAIR_STYLE",
    "default_pair",
    "garment_types",
    "make_garment",
    "read_obj",
    "write_obj",
]

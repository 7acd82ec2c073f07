"""Procedural sample garments built on body measurements, and the bundled sample pair.

    make_garment("crop_top", BodyMeasurements(height=1.65), length=0.3) -> Garment

How: each family (skirts.py, tops.py, bottoms.py) wraps the body in implicit tubes of
elliptical section (implicit.py: torso, sleeves, legs, smoothly blended where they
join) and names its openings as cuts (clip.py); surface.py samples the solid,
extracts its boundary (isosurface.py), cuts the openings and remeshes with pymeshlab.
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

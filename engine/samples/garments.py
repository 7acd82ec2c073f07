"""The garment families, by name, with their default style, and ``make_garment``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Dict

from ..errors import SettingsError
from ..model import Garment
from .body import BodyMeasurements
from .bottoms import bottoms
from .skirts import gathered_skirt, pleated_skirt, skirt
from .spec import GarmentSpec
from .surface import garment_surface
from .tops import top


# Style values that are ratios, not lengths: kept as they are on a taller or shorter body.
RATIOS = frozenset({"flare", "fullness"})


@dataclass(frozen=True)
class GarmentType:
    """A family's builder (body, kind, **style) -> GarmentSpec, how many openings
    (boundary loops) its garments have, and its default style."""

    build: Callable[..., GarmentSpec]
    openings: int
    defaults: Dict[str, float] = field(default_factory=dict)
    description: str = ""


def _top(ease: float, neck_ease: float, scoop: float, sleeved: bool) -> Callable[..., GarmentSpec]:
    """A top family: girth ease over the body, neckline ease over the neck girth, front
    scoop depth (metres), and sleeves or armholes."""

    def build(body, kind, length, flare, sleeve_length=None):
        return top(body, kind, length, ease, flare, sleeve_length if sleeved else None, neck_ease, scoop)

    return build


GARMENT_TYPES: Dict[str, GarmentType] = {
    "straight_skirt": GarmentType(skirt, 2, {"length": 0.58, "flare": 0.08}, "knee-length straight skirt"),
    "long_skirt": GarmentType(skirt, 2, {"length": 0.92, "flare": 0.6}, "ankle-length A-line skirt"),
    "pleated_skirt": GarmentType(
        pleated_skirt, 2, {"length": 0.6, "flare": 0.1, "pleat_depth": 0.05}, "knee-length skirt with deep knife pleats"
    ),
    "gathered_skirt": GarmentType(
        gathered_skirt, 2, {"length": 0.6, "flare": 0.15, "fullness": 2.0},
        "knee-length skirt gathered onto a waistband in soft folds",
    ),
    "crop_top": GarmentType(
        _top(0.03, 0.12, 0.05, False), 4, {"length": 0.34, "flare": 0.05}, "sleeveless top ending above the waist"
    ),
    "short_sleeve_shirt": GarmentType(
        _top(0.08, 0.10, 0.06, True), 4, {"length": 0.66, "flare": 0.05, "sleeve_length": 0.22},
        "hip-length shirt with short sleeves",
    ),
    "vest": GarmentType(
        _top(0.06, 0.10, 0.14, False), 4, {"length": 0.56, "flare": 0.05}, "hip-length sleeveless vest, deep neckline"
    ),
    "shorts": GarmentType(bottoms, 3, {"length": 0.42, "flare": 0.1}, "mid-thigh shorts"),
    "long_pants": GarmentType(bottoms, 3, {"length": 0.98, "flare": 0.0}, "full-length straight trousers"),
    "dress": GarmentType(
        _top(0.04, 0.12, 0.08, False), 4, {"length": 1.0, "flare": 0.35}, "sleeveless knee-length dress"
    ),
}


def garment_types() -> list[str]:
    """Names of the garment families, in a fixed order."""
    return list(GARMENT_TYPES)


def make_garment(kind: str, body: BodyMeasurements | None = None, target_faces: int = 5000, **style) -> Garment:
    """A sample garment of family ``kind`` on ``body`` (default: a 1.70 m adult).

    style: the family's style values (``length``, ``sleeve_length`` in metres, ``flare`` a
    ratio); None means the default, whose lengths are scaled to the body's height. Raises
    SettingsError for an unknown family, an unknown style name or a value out of range.
    """
    gt = GARMENT_TYPES.get(kind)
    if gt is None:
        raise SettingsError(f"unknown garment type {kind!r}; choose one of: {', '.join(GARMENT_TYPES)}")
    unknown = sorted(k for k, v in style.items() if v is not None and k not in gt.defaults)
    if unknown:
        raise SettingsError(
            f"{kind} has no style setting {', '.join(unknown)}; its settings are: {', '.join(gt.defaults)}"
        )
    # Remeshing lands within a few percent of the target: keep the result in 2k-10k faces.
    if not 2500 <= target_faces <= 9000:
        raise SettingsError(f"target_faces = {target_faces} is out of range; use 2500 to 9000")
    body = body or BodyMeasurements()
    # Default lengths are for a 1.70 m body: scale them with the stature (flare is a ratio).
    scale = body.height / 1.70
    defaults = {k: (v if k in RATIOS else round(v * scale, 4)) for k, v in gt.defaults.items()}
    values = {**defaults, **{k: v for k, v in style.items() if v is not None}}
    spec = gt.build(body, kind, **values)
    v, f = garment_surface(spec.field, spec.lo, spec.hi, spec.cuts, target_faces)
    return Garment(name=kind, vertices=v, faces=f, source="reconfig samples (procedural)", units="m", scale=1.0)

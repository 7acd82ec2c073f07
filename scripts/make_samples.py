"""Write the bundled sample garments to resources/samples/.

    .venv/bin/python scripts/make_samples.py            # skirt.obj, crop_top.obj, <type>.obj
    .venv/bin/python scripts/make_samples.py --tune     # print a skirt length matching the crop top's area

The output is deterministic: running it again gives the same bytes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from engine.samples import PAIR_STYLE, default_pair, garment_types, make_garment, write_obj  # noqa: E402

OUT = ROOT / "resources" / "samples"


def write_pair(out: Path) -> list[Path]:
    """The default pair as out/skirt.obj and out/crop_top.obj."""
    out.mkdir(parents=True, exist_ok=True)
    return [write_obj(g, out / f"{g.name}.obj") for g in default_pair()]


def write_types(out: Path) -> list[Path]:
    """One garment per type with its default style, as out/<type>.obj; the crop top is
    the pair's (same style), written by ``write_pair``."""
    out.mkdir(parents=True, exist_ok=True)
    kinds = [k for k in garment_types() if k != "crop_top"]
    return [write_obj(make_garment(kind), out / f"{kind}.obj") for kind in kinds]


def tune_skirt_length(tol: float = 0.005) -> float:
    """Skirt length (metres) whose area matches the pair's crop top, by bisection."""
    target = make_garment("crop_top", **PAIR_STYLE["crop_top"]).area()
    flare = PAIR_STYLE["straight_skirt"]["flare"]
    lo, hi = 0.15, 0.6
    while hi - lo > 0.002:
        mid = 0.5 * (lo + hi)
        area = make_garment("straight_skirt", length=mid, flare=flare).area()
        print(f"  length {mid:.3f}: skirt {area:.4f} m^2, crop top {target:.4f} m^2")
        if abs(area / target - 1) < tol:
            return mid
        lo, hi = (mid, hi) if area < target else (lo, mid)
    return 0.5 * (lo + hi)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--tune", action="store_true", help="search the pair's skirt length and print it")
    args = ap.parse_args()
    if args.tune:
        print(f"skirt length: {tune_skirt_length():.3f} m")
        return
    for path in write_pair(args.out) + write_types(args.out):
        print(f"{path} ({path.stat().st_size // 1024} KiB)")


if __name__ == "__main__":
    main()

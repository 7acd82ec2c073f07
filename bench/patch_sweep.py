"""How the design's quality moves with the patch count: panels, R_A and D_p of the pairs
of table1.py at several patch counts (default 26, 30, 34), all other settings default.
The issue's targets are for "about 30 patches"; this shows how far that holds. Each
cell is marked against the targets (R_A >= 0.95, D_p <= 1.10) and the paper's panel
count for a pair of the same kind (PANEL_LIMITS).

    .venv/bin/python bench/patch_sweep.py [--patches 26,30,34] [--only NAME]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from table1 import PAIRS, fmt_table  # noqa: E402

from engine.mesh import compare_areas, load_garment, scale_to_area  # noqa: E402
from engine.model import Settings  # noqa: E402
from engine.pipeline import run_all  # noqa: E402

# The paper's panel count for its pair of the nearest kind (Table 1).
PANEL_LIMITS = {
    "Skirt + Crop top (bundled)": 7,  # Skirt 1 + Crop Top 1
    "Skirt + Leggings (shared)": 14,  # Pants + Shorts
    "Shirt T-pose + Shirt arms out (shared)": 13,  # Shorts + Shirts
    "Pants + Leggings (shared)": 14,  # Pants + Shorts
}


def cell(name: str, metrics: dict) -> str:
    misses = []
    if metrics["R_A"] < 0.95:
        misses.append("R_A")
    if metrics["D_p"] > 1.10:
        misses.append("D_p")
    if metrics["panels"] > PANEL_LIMITS.get(name, metrics["panels"]):
        misses.append("panels")
    mark = "ok" if not misses else "MISS " + ",".join(misses)
    return f"{metrics['panels']}, {metrics['R_A']:.3f} / {metrics['D_p']:.3f} {mark}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--patches", default="26,30,34", help="comma-separated patch counts")
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--only", default=None, help="run only pairs whose name contains this")
    args = ap.parse_args()
    counts = [int(x) for x in args.patches.split(",")]
    pairs = [p for p in PAIRS if not args.only or args.only.lower() in p[0].lower()]
    rows = [("patches",) + tuple(f"{p[0]} (paper: {PANEL_LIMITS.get(p[0], '?')})" for p in pairs)]
    for n in counts:
        row = [str(n)]
        for name, fa, ua, fb, ub in pairs:
            if not (fa.exists() and fb.exists()):
                row.append("skipped: garments not found")
                continue
            ga, gb = load_garment(fa, units=ua), load_garment(fb, units=ub)
            if compare_areas(ga, gb).warning:
                gb = scale_to_area(gb, ga.area())
            t0 = time.perf_counter()
            d = run_all(ga, gb, Settings(patches_a=n, patches_b=n, time_limit=args.time_limit))
            row.append(cell(name, d.metrics) + f" ({time.perf_counter() - t0:.0f} s)")
            print(f"{n} patches, {name}: {row[-1]}", flush=True)
        rows.append(tuple(row))
    print()
    print("cells: panels, R_A / D_p, against R_A >= 0.95, D_p <= 1.10 and the paper's panel count")
    print(fmt_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

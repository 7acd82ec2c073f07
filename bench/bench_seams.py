"""Seams that sew: per garment of each Table-1 pair, how many seams, the share whose two
sides agree within 3% or 1 cm, the median and worst mismatch, how far the garment's own
seam line lies beyond the fabric (gap p95 / worst, mm) and the seams whose sides do not
meet on the garment (> 5 mm), beside R_A and D_p. Targets (issue 14): within >= 95%,
worst <= 8%, gap p95 <= 10 mm and worst <= 20 mm, R_A >= 0.95, D_p <= 1.10.

    .venv/bin/python bench/bench_seams.py [--patches 30] [--only NAME] [--save DIR | --load DIR]

--save DIR keeps each design as DIR/<n>.json; --load DIR re-measures saved designs
(their assembly plans rebuilt by the current code) without solving again.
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

from engine.files.design_io import load_design, save_design  # noqa: E402
from engine.mesh import compare_areas, load_garment, scale_to_area  # noqa: E402
from engine.model import Settings  # noqa: E402
from engine.pipeline import evaluate, run_all  # noqa: E402

HEADER = ("pair", "garment", "seams", "within 3%/1cm", "median", "worst", "worst cm", "gap p95 mm",
          "gap worst mm", "not meeting", "R_A", "D_p", "design s")


def _design(i, name, fa, ua, fb, ub, patches, save, load):
    if load:
        return evaluate(load_design(Path(load) / f"{i}.json")), float("nan")
    ga, gb = load_garment(fa, units=ua), load_garment(fb, units=ub)
    if compare_areas(ga, gb).warning:
        gb = scale_to_area(gb, ga.area())
    t0 = time.perf_counter()
    d = run_all(ga, gb, Settings(patches_a=patches, patches_b=patches))
    elapsed = time.perf_counter() - t0
    if save:
        Path(save).mkdir(parents=True, exist_ok=True)
        save_design(d, Path(save) / f"{i}.json")
    return d, elapsed


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--only", default=None)
    ap.add_argument("--save", default=None)
    ap.add_argument("--load", default=None)
    args = ap.parse_args()
    rows = [HEADER]
    for i, (name, fa, ua, fb, ub) in enumerate(PAIRS):
        if args.only and args.only.lower() not in name.lower():
            continue
        if not (Path(fa).exists() and Path(fb).exists()):
            print(f"skipped {name}: {fa.parent} is not here", file=sys.stderr)
            continue
        d, elapsed = _design(i, name, fa, ua, fb, ub, args.patches, args.save, args.load)
        for g in ("A", "B"):
            s = d.metrics["seams"][g]
            rows.append((name if g == "A" else "", g, s["count"], f"{s['within']:.0%}",
                         f"{s['median_mismatch']:.1%}", f"{s['worst_mismatch']:.1%}", f"{s['worst_cm']:.1f}",
                         f"{s['gap_p95_mm']:.1f}", f"{s['gap_worst_mm']:.1f}", len(s["not_meeting"]),
                         f"{d.metrics['R_A']:.3f}" if g == "A" else "", f"{d.metrics['D_p']:.3f}" if g == "A" else "",
                         f"{elapsed:.1f}" if g == "A" else ""))
        print(fmt_table(rows), flush=True)
    print(fmt_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

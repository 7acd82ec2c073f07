"""Whole designs on every pair we have, with the time of each step and how the progress
behaved (issue 16: a design in <= 30 s for garments under 20k faces at 30 + 30 patches;
progress that never goes backwards and never stalls for more than 5 s).

    .venv/bin/python bench/bench_designs.py [--patches 30] [--only NAME] [--repeat 1]

Pairs: the bundled one, the procedural pairs modelled on the paper's Table 1 rows (every
garment from resources/samples, made by `reconfig samples`), and the shared real pairs
when ../shared/garments is there. A pair whose areas differ by more than the method
assumes is scaled as bench/table1.py does (B to A's area), and the table says so.

Columns: times of the steps (s), the whole design (s), the longest wait between two
progress reports (s) and the number of times the fraction went backwards, then panels,
R_A and D_p. With --repeat N the times are medians of N runs.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from engine.measures.report import design_report  # noqa: E402
from engine.mesh import compare_areas, load_garment, scale_to_area  # noqa: E402
from engine.model import Settings  # noqa: E402
from engine.pipeline import run_all  # noqa: E402
from table1 import fmt_table  # noqa: E402  (bench/ is the script's folder)

SHARED = ROOT.parent / "shared" / "garments"
SAMPLES = ROOT / "resources" / "samples"
TARGET_S = 30.0
STALL_S = 5.0

# name, file A, units A, file B, units B
PAIRS = [
    ("Skirt + Crop top (bundled)", SAMPLES / "skirt.obj", "m", SAMPLES / "crop_top.obj", "m"),
    ("Dress + Long pants", SAMPLES / "dress.obj", "m", SAMPLES / "long_pants.obj", "m"),
    ("Long skirt + Straight skirt", SAMPLES / "long_skirt.obj", "m", SAMPLES / "straight_skirt.obj", "m"),
    ("Shorts + Short-sleeve shirt", SAMPLES / "shorts.obj", "m", SAMPLES / "short_sleeve_shirt.obj", "m"),
    ("Vest + Crop top", SAMPLES / "vest.obj", "m", SAMPLES / "crop_top.obj", "m"),
    ("Pleated skirt + Short-sleeve shirt", SAMPLES / "pleated_skirt.obj", "m",
     SAMPLES / "short_sleeve_shirt.obj", "m"),
    ("Gathered skirt + Crop top", SAMPLES / "gathered_skirt.obj", "m", SAMPLES / "crop_top.obj", "m"),
    ("Skirt + Leggings (shared)", SHARED / "skirt_fixed.obj", "cm", SHARED / "leggins.ply", "m"),
    ("Shirt T-pose + Shirt arms out (shared)", SHARED / "shirt_tpose.obj", "m", SHARED / "shirt_robert.obj", "m"),
    ("Pants + Leggings (shared)", SHARED / "pants_02703.obj", "m", SHARED / "leggins.ply", "m"),
]


class ProgressLog:
    """A progress callback that keeps when each report came and what fraction it said."""

    def __init__(self):
        self.t0 = time.perf_counter()
        self.events: list[tuple[float, float | None, str]] = []

    def __call__(self, fraction, message):
        self.events.append((time.perf_counter() - self.t0, fraction, message))

    def longest_wait(self) -> tuple[float, str]:
        """The longest time between two reports (and the message that ended it), the
        start and the end of the run included."""
        times = [0.0] + [e[0] for e in self.events] + [time.perf_counter() - self.t0]
        gaps = [(b - a, i) for i, (a, b) in enumerate(zip(times, times[1:]))]
        gap, i = max(gaps)
        message = self.events[i][2] if i < len(self.events) else "(end)"
        return gap, message

    def backwards(self) -> int:
        fractions = [f for _, f, _ in self.events if f is not None]
        return sum(1 for a, b in zip(fractions, fractions[1:]) if b < a - 1e-9)


def run_pair(fa, ua, fb, ub, patches):
    ga = load_garment(fa, units=ua)
    gb = load_garment(fb, units=ub)
    scaled = bool(compare_areas(ga, gb).warning)
    if scaled:
        gb = scale_to_area(gb, ga.area())
    log = ProgressLog()
    t0 = time.perf_counter()
    d = run_all(ga, gb, Settings(patches_a=patches, patches_b=patches), progress=log)
    total = time.perf_counter() - t0
    m = design_report(d)["metrics"]
    t = d.timings_s
    wait, wait_message = log.longest_wait()
    return {
        "faces": f"{len(ga.faces)}+{len(gb.faces)}", "scaled": scaled,
        "layout": t.get("layout", 0.0), "segments": t.get("segments", 0.0),
        "match": t.get("distance", 0.0) + t.get("ip", 0.0), "fit": t.get("fit", 0.0), "total": total,
        "wait": wait, "wait_message": wait_message, "backwards": log.backwards(),
        "panels": m["panels"], "patches": f"{m['patches_a']}+{m['patches_b']}", "R_A": m["R_A"], "D_p": m["D_p"],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--only", default=None, help="run only pairs whose name contains this")
    ap.add_argument("--repeat", type=int, default=1, help="runs per pair; times are their medians")
    args = ap.parse_args()
    rows = [("pair", "faces", "layout s", "segments s", "match s", "fit s", "total s", f"<= {TARGET_S:g} s",
             "longest wait s", "backwards", "panels", "R_A", "D_p")]
    notes = []
    for name, fa, ua, fb, ub in PAIRS:
        if args.only and args.only.lower() not in name.lower():
            continue
        missing = [f for f in (fa, fb) if not f.exists()]
        if missing:
            notes.append(f"- {name}: skipped, {missing[0]} not found")
            continue
        try:
            runs = [run_pair(fa, ua, fb, ub, args.patches) for _ in range(max(args.repeat, 1))]
        except Exception as exc:  # a benchmark reports a failure and goes on
            notes.append(f"- {name}: FAILED: {exc.__class__.__name__}: {exc}")
            continue
        med = {k: statistics.median(r[k] for r in runs) for k in ("layout", "segments", "match", "fit", "total")}
        r = max(runs, key=lambda r: r["wait"])
        rows.append((name + (" (B scaled)" if r["scaled"] else ""), r["faces"], f"{med['layout']:.1f}",
                     f"{med['segments']:.1f}", f"{med['match']:.1f}", f"{med['fit']:.1f}", f"{med['total']:.1f}",
                     "yes" if med["total"] <= TARGET_S else "NO", f"{r['wait']:.1f}", r["backwards"],
                     f"{r['panels']} of {r['patches']}", f"{r['R_A']:.3f}", f"{r['D_p']:.3f}"))
        if r["wait"] > STALL_S:
            notes.append(f"- {name}: the longest wait ({r['wait']:.1f} s) ended at '{r['wait_message']}'")
        print(fmt_table(rows), flush=True)
    print()
    print(f"Whole designs at {args.patches} + {args.patches} patches, default settings "
          f"(medians of {args.repeat} run(s)).\n")
    print(fmt_table(rows))
    if notes:
        print("\n" + "\n".join(notes))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The marker: fabric used by bottom-left fill (the instant preview, best of its three
piece orders as the export runs it) and by sparrow (the export's nester) on the
cut-line pieces of real designs, 150 cm fabric, 1 cm gap, 1 cm seam allowance.

Designs: the pairs of table1.py whose garments are here (the bundled skirt + crop top;
the shared pairs when ../shared/garments exists), each run through the whole method at
the default settings, as ``reconfig design A B`` does; then one marker of every pair's
pieces together, as a cutting room lays several garments at once. Per marker: pieces,
fabric length (mm), utilisation (piece area / fabric area used), time (s). Every marker is
checked (inside the fabric, gaps kept) before it is counted.

    .venv/bin/python bench/bench_marker.py [--seconds 20] [--only NAME] [--design design.json ...]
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
from engine.export import ExportOptions  # noqa: E402
from engine.export.marker import bottom_left_marker  # noqa: E402
from engine.export.marker_sparrow import SparrowFailed, marker_problems, nest_sparrow  # noqa: E402
from engine.export.pieces import piece_drawings  # noqa: E402
from engine.mesh import compare_areas, load_garment, scale_to_area  # noqa: E402
from engine.model import Settings  # noqa: E402
from engine.pipeline import run_all  # noqa: E402

WIDTH_MM, GAP_MM = 1500.0, 10.0
HEADER = ("design", "pieces", "BLF length mm", "BLF util", "BLF s", "sparrow length mm", "sparrow util",
          "sparrow s", "saved")


def design_of_pair(fa: Path, ua: str, fb: Path, ub: str, time_limit: float):
    """The whole method on one pair at the default settings (as table1.py loads them)."""
    ga, gb = load_garment(fa, units=ua), load_garment(fb, units=ub)
    if compare_areas(ga, gb).warning:
        gb = scale_to_area(gb, ga.area())
    return run_all(ga, gb, Settings(time_limit=time_limit))


def measure(name: str, drawings, seconds: float, allow_mirror: bool) -> tuple:
    """One table row: bottom-left fill and sparrow on the same pieces, both checked."""
    t0 = time.perf_counter()
    blf = bottom_left_marker(drawings, WIDTH_MM, GAP_MM, allow_mirror)
    t_blf = time.perf_counter() - t0
    for problem in marker_problems(blf.pieces, WIDTH_MM, GAP_MM, blf.length):
        print(f"{name}: bottom-left fill: {problem}", flush=True)
    t0 = time.perf_counter()
    try:
        sp = nest_sparrow(drawings, WIDTH_MM, GAP_MM, seconds, seed=0)
    except SparrowFailed as exc:  # a row that says so, not a crash of the whole bench
        return (name, len(drawings), f"{blf.length:.0f}", f"{blf.utilisation:.3f}", f"{t_blf:.1f}",
                f"failed: {exc}", "", f"{time.perf_counter() - t0:.1f}", "")
    t_sp = time.perf_counter() - t0
    saved = 1.0 - sp.length / blf.length
    return (name, len(drawings), f"{blf.length:.0f}", f"{blf.utilisation:.3f}", f"{t_blf:.1f}",
            f"{sp.length:.0f}", f"{sp.utilisation:.3f}", f"{t_sp:.1f}", f"{100 * saved:.1f}%")


def relabel(drawings, prefix: str):
    """The pieces with labels and ids unique across designs (for the joint marker)."""
    for d in drawings:
        d.label = f"{prefix}{d.label}"
    return drawings


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=20.0, help="sparrow's time per marker (the export's default)")
    ap.add_argument("--time-limit", type=float, default=30.0, help="the method's IP time limit per design")
    ap.add_argument("--only", default=None, help="run only pairs whose name contains this")
    ap.add_argument("--design", nargs="*", default=[], help="design.json files to measure instead of the pairs")
    ap.add_argument("--save-designs", default=None, metavar="DIR", help="also write each pair's design.json here")
    args = ap.parse_args()
    designs = []
    if args.design:
        designs = [(Path(p).parent.name or p, load_design(p)) for p in args.design]  # named by folder
    else:
        for name, fa, ua, fb, ub in PAIRS:
            if args.only and args.only.lower() not in name.lower():
                continue
            if not (fa.exists() and fb.exists()):
                print(f"{name}: skipped, garments not found", flush=True)
                continue
            t0 = time.perf_counter()
            designs.append((name, design_of_pair(fa, ua, fb, ub, args.time_limit)))
            if args.save_designs:
                folder = Path(args.save_designs) / name.split(" (")[0].replace(" + ", "_").replace(" ", "-")
                folder.mkdir(parents=True, exist_ok=True)
                save_design(designs[-1][1], folder / "design.json")
            print(f"{name}: designed in {time.perf_counter() - t0:.0f} s", flush=True)
    rows, together = [HEADER], []
    options = ExportOptions(fabric_width_mm=WIDTH_MM, marker_gap_mm=GAP_MM)
    for k, (name, design) in enumerate(designs):
        drawings = piece_drawings(design, options)
        rows.append(measure(name, drawings, args.seconds, design.settings.allow_mirror))
        print(" | ".join(map(str, rows[-1])), flush=True)
        together += relabel(piece_drawings(design, options), f"{k + 1}.")
    if len(designs) > 1:
        rows.append(measure("all of the above in one marker", together, args.seconds,
                            all(d.settings.allow_mirror for _, d in designs)))
        print(" | ".join(map(str, rows[-1])), flush=True)
    print()
    print(f"Fabric {WIDTH_MM / 10:.0f} cm wide, gap {GAP_MM / 10:g} cm; BLF: bottom-left fill, best of its three "
          f"piece orders; sparrow: {args.seconds:g} s budget, seed 0, every core; saved: fabric length saved.")
    print(fmt_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

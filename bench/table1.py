"""The paper's Table 1, measured on the bundled pair and the real pairs of
../shared/garments, beside the paper's own rows. Prints a table and writes
bench/RESULTS.md.

    .venv/bin/python bench/table1.py [--patches 30] [--time-limit 60] [--only NAME]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from engine.mesh import compare_areas, load_garment, scale_to_area  # noqa: E402
from engine.model import Settings  # noqa: E402
from engine.pipeline import run_all  # noqa: E402
from engine.measures.report import design_report  # noqa: E402

SHARED = ROOT.parent / "shared" / "garments"
SAMPLES = ROOT / "resources" / "samples"

# name, file A, units A, file B, units B
PAIRS = [
    ("Skirt + Crop top (bundled)", SAMPLES / "skirt.obj", "m", SAMPLES / "crop_top.obj", "m"),
    ("Skirt + Leggings (shared)", SHARED / "skirt_fixed.obj", "cm", SHARED / "leggins.ply", "m"),
    ("Shirt T-pose + Shirt arms out (shared)", SHARED / "shirt_tpose.obj", "m", SHARED / "shirt_robert.obj", "m"),
    ("Pants + Leggings (shared)", SHARED / "pants_02703.obj", "m", SHARED / "leggins.ply", "m"),
]

# The paper's Table 1: patches, segments, panels, R_D, R_A, E_rec, D_p, T_IP, T_Fit, T_total (minutes)
PAPER = [
    ("Skirt 1 + Crop Top 1", "30+34", "181+135", 7, 0.02, 0.96, 0.011, 1.05, 1.1, 1.3, 2.4),
    ("Jacket + Skirt 2", "22+30", "75+140", 9, 0.01, 0.96, 0.012, 1.08, 0.2, 1.5, 1.7),
    ("Vest + Crop Top 2", "34+28", "126+127", 13, 0.03, 0.92, 0.014, 1.21, 0.8, 1.3, 2.1),
    ("Shorts + Shirts", "36+40", "163+176", 13, 0.06, 0.90, 0.017, 1.32, 1.5, 1.6, 3.1),
    ("Pants + Dress", "54+46", "300+277", 16, 0.07, 0.91, 0.015, 1.25, 5.6, 2.5, 8.1),
    ("Dress2 + Skirt 2", "60+30", "292+140", 15, 0.05, 0.95, 0.012, 1.06, 5.6, 2.5, 8.1),
    ("Pants + Shorts", "54+36", "300+236", 14, 0.05, 0.93, 0.013, 1.41, 3.1, 2.1, 5.2),
    ("Skirt 2 + Long Skirt", "30+50", "140+268", 6, 0.01, 0.97, 0.011, 1.05, 3.2, 1.8, 5.0),
]

HEADER = ("pair", "patches", "segs", "panels", "R_D", "R_A", "E_rec", "D_p", "T_IP s", "T_Fit s", "T_total s")
# the seam figures (engine/assembly/sewing/measures.py), A / B: share of seams within 3% or 1 cm,
# worst mismatch of seams of 10 cm or more, seams whose sides do not meet in 3D
SEAM_HEADER = ("seams ok A/B", "worst A/B", "not meeting A/B")
# what changing form takes (engine/assembly/reconfiguration/measures.py): share of seam length sewn
# once, connectors (count, total length) and connector actions from A to B
RECONF_HEADER = ("permanent", "connectors", "connector m", "steps A->B")


def run_pair(name, fa, ua, fb, ub, patches, time_limit):
    ga = load_garment(fa, units=ua)
    gb = load_garment(fb, units=ub)
    if compare_areas(ga, gb).warning:
        gb = scale_to_area(gb, ga.area())
    t0 = time.perf_counter()
    d = run_all(ga, gb, Settings(patches_a=patches, patches_b=patches, time_limit=time_limit))
    d.timings_s["total"] = time.perf_counter() - t0
    rep = design_report(d)
    m, t = rep["metrics"], rep["timings_s"]
    sa, sb = m["seams"]["A"], m["seams"]["B"]
    rc = m["reconfiguration"]
    return (name, f"{m['patches_a']}+{m['patches_b']}", f"{m['segments_a']}+{m['segments_b']}", m["panels"],
            f"{m['R_D']:.3f}", f"{m['R_A']:.3f}", f"{m['E_rec']:.4f}", f"{m['D_p']:.3f}",
            f"{t['ip']:.1f}", f"{t['fit']:.1f}", f"{t['total']:.1f}",
            f"{sa['within']:.0%} / {sb['within']:.0%}", f"{sa['worst_mismatch']:.0%} / {sb['worst_mismatch']:.0%}",
            f"{len(sa['not_meeting'])}/{sa['count']} / {len(sb['not_meeting'])}/{sb['count']}",
            f"{rc['permanent_share']:.0%}", rc["connector_count"], f"{rc['connector_length']:.2f}",
            rc["steps_a_to_b"]), rep["ip"]


def write_section(path: Path, text: str) -> None:
    """Replace the file's section that starts with ``text``'s first line (up to the next
    top-level heading), keeping the other benchmarks' sections; append it if missing."""
    head = text.splitlines()[0]
    old = path.read_text(encoding="utf-8") if path.exists() else ""
    if head not in old:
        path.write_text((old.rstrip() + "\n\n" if old else "") + text, encoding="utf-8")
        return
    start = old.index(head)
    nxt = old.find("\n# ", start + len(head))
    rest = old[nxt + 1:] if nxt >= 0 else ""
    path.write_text(old[:start] + text.rstrip() + "\n" + ("\n" + rest if rest else ""), encoding="utf-8")


def fmt_table(rows):
    rows = [tuple(str(c) for c in r) for r in rows]
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["| " + " | ".join(c.ljust(w) for c, w in zip(r, widths)) + " |" for r in rows]
    lines.insert(1, "|" + "|".join("-" * (w + 2) for w in widths) + "|")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--time-limit", type=float, default=60.0)
    ap.add_argument("--only", default=None, help="run only pairs whose name contains this")
    ap.add_argument("--out", default=str(ROOT / "bench" / "RESULTS.md"),
                    help="where to write the tables (not written with --only)")
    args = ap.parse_args()
    ours = [HEADER + SEAM_HEADER + RECONF_HEADER]
    notes = []
    for name, fa, ua, fb, ub in PAIRS:
        if args.only and args.only.lower() not in name.lower():
            continue
        if not (fa.exists() and fb.exists()):
            notes.append(f"- {name}: skipped, {fa if not fa.exists() else fb} not found")
            continue
        try:
            row, ip = run_pair(name, fa, ua, fb, ub, args.patches, args.time_limit)
        except Exception as exc:  # a benchmark reports a failure and goes on
            notes.append(f"- {name}: FAILED: {exc.__class__.__name__}: {exc}")
            continue
        ours.append(row)
        gap = "n/a (no bound)" if ip["gap"] is None else f"{ip['gap']:.4f}"
        notes.append(f"- {name}: IP {ip['status']}, objective {ip['objective']:.4f}, gap {gap}")
        print(fmt_table(ours), flush=True)
    paper = [HEADER] + [(r[0], r[1], r[2], r[3], f"{r[4]:.2f}", f"{r[5]:.2f}", f"{r[6]:.3f}", f"{r[7]:.2f}",
                         f"{r[8] * 60:.0f}", f"{r[9] * 60:.0f}", f"{r[10] * 60:.0f}") for r in PAPER]
    text = (
        "# Table 1, measured\n\n"
        f"`bench/table1.py --patches {args.patches} --time-limit {args.time_limit:g}` on this machine "
        "(2 cores). Times in seconds; T_total includes the patch layout, which the paper's total does not.\n\n"
        "## Ours\n\n" + fmt_table(ours) + "\n\n" + "\n".join(notes) + "\n\n"
        "## The paper (times converted from minutes to seconds)\n\n" + fmt_table(paper) + "\n"
    )
    print()
    print(text)
    if not args.only:
        write_section(Path(args.out), text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

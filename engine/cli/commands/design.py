"""``reconfig design A B -o OUTDIR``: the whole method, start to end."""

from __future__ import annotations

import json
import shutil
import tempfile
import time
from pathlib import Path

from ...files.output_paths import check_output_file, check_output_folder
from ..setting_flags import add_setting, in_flags
from .pair_args import add_pair_arguments, load_pair, pair_settings

RESULT_FILES = ("design.json", "report.json", "panels.svg", "preview.png")


def register(sub) -> None:
    p = sub.add_parser(
        "design",
        help="run the whole method on two garments and write design.json, report.json, panels.svg, preview.png",
        description="Design a reconfigurable garment from garments A and B. Writes OUTDIR/design.json "
        "(everything, readable back), report.json (measures, timings, solver status), panels.svg "
        "(real size, mm) and preview.png (both garments rebuilt from the panels).",
    )
    add_pair_arguments(p)
    p.add_argument("-o", "--out", required=True, help="output folder (created if missing)")
    p.add_argument("--scale-to-match", action="store_true",
                   help="scale garment B to garment A's surface area when they differ")
    add_setting(p, "--no-mirror", "allow_mirror", help="the fabric has a face side: never cut a panel face down")
    add_setting(p, "--max-oversize", "max_oversize")
    p.set_defaults(func=run)


def run(args) -> int:
    from ...files.design_io import save_design
    from ...mesh import compare_areas, scale_to_area
    from ...pipeline import reconstruct, run_all
    from ...measures.report import design_report
    from ..terminal_progress import TerminalProgress

    settings = pair_settings(args)
    out = check_output_folder(args.out, "the results folder")
    for name in RESULT_FILES:  # a folder (or read-only file) where a result goes would fail at the end
        if (out / name).exists():
            check_output_file(out / name, "a result file")
    ga, gb = load_pair(args)
    cmp_ = compare_areas(ga, gb)
    if cmp_.warning:
        print(f"warning: {cmp_.warning}" + ("" if args.scale_to_match else " (--scale-to-match scales B to A's area.)"))
        if args.scale_to_match:
            gb = scale_to_area(gb, ga.area())
            print(f"garment B scaled to {ga.area():.4f} m^2")
    progress = TerminalProgress(bar=args.progress)
    t0 = time.perf_counter()
    try:
        design = run_all(ga, gb, settings, progress=progress)
    finally:
        progress.close()
    design.timings_s["total"] = time.perf_counter() - t0

    # Everything is written into a temporary folder beside OUTDIR, then moved in, so a
    # failure never leaves half-written results.
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".reconfig-", dir=out))
    try:
        from ...export import ExportOptions, export_design
        from ...export.preview import render_preview

        save_design(design, tmp / "design.json")
        with open(tmp / "report.json", "w", encoding="utf-8") as fh:
            json.dump(design_report(design), fh, indent=2)
        export_design(design, "svg", tmp / "panels.svg", ExportOptions())
        render_preview(design, {s: reconstruct(design, s, fold_excess=True) for s in ("A", "B")},
                       tmp / "preview.png")
        for f in RESULT_FILES:
            (tmp / f).replace(out / f)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    rep = design_report(design)
    m, t, ip = rep["metrics"], rep["timings_s"], rep["ip"]
    print(f"panels {m['panels']}  patches {m['patches_a']}+{m['patches_b']}  "
          f"segments {m['segments_a']}+{m['segments_b']}")
    print(f"R_D {m['R_D']:.3f}  R_A {m['R_A']:.3f}  E_rec {m['E_rec']:.4f}  D_p {m['D_p']:.3f}")
    for g, s in sorted((m.get("seams") or {}).items()):
        if s.get("count"):
            apart = s.get("not_meeting") or {}
            print(f"seams {g}: {round(s['within'] * s['count'])} of {s['count']} within 3% or 1 cm, worst "
                  f"{s['worst_mismatch']:.0%}; {len(apart)} not meeting on the garment"
                  + (f" ({', '.join(sorted(apart))})" if apart else ""))
    gap = "n/a (no bound)" if ip["gap"] is None else f"{ip['gap']:.4f}"
    print(f"IP {ip['status']} objective {ip['objective']:.4f} gap {gap}")
    print("times (s): " + "  ".join(f"{k} {v:.1f}" for k, v in t.items()))
    for key, why in rep["diagnostics"].items():
        if why:
            print(f"note: garment {key[-1].upper()} has few candidates: {in_flags(args, why['message'])}")
    print(f"written to {out}/: design.json report.json panels.svg preview.png")
    return 0

"""``reconfig design A B -o OUTDIR``: the whole method, start to end."""

from __future__ import annotations

import json
import shutil
import tempfile
import time
from pathlib import Path

from ..errors import SettingsError


def register(sub) -> None:
    p = sub.add_parser(
        "design",
        help="run the whole method on two garments and write design.json, report.json, panels.svg, preview.png",
        description="Design a reconfigurable garment from garments A and B. Writes OUTDIR/design.json "
        "(everything, readable back), report.json (measures, timings, solver status), panels.svg "
        "(real size, mm) and preview.png (both garments rebuilt from the panels).",
    )
    p.add_argument("garment_a", help="mesh of garment A (OBJ, PLY, OFF, STL, glTF)")
    p.add_argument("garment_b", help="mesh of garment B")
    p.add_argument("-o", "--out", required=True, help="output folder (created if missing)")
    p.add_argument("--patches-a", type=int, default=30, help="patches for garment A (default 30)")
    p.add_argument("--patches-b", type=int, default=30, help="patches for garment B (default 30)")
    p.add_argument("--time-limit", type=float, default=60.0, help="integer program time limit, s (default 60)")
    p.add_argument("--units", default="auto", choices=["auto", "mm", "cm", "m", "in"],
                   help="units of both files (default: guessed from their size)")
    p.add_argument("--units-b", default=None, choices=["auto", "mm", "cm", "m", "in"],
                   help="units of garment B when they differ from --units")
    p.add_argument("--segment-max", type=int, default=None, help="largest candidate segment, in patches (default 6)")
    p.add_argument("--cap", type=int, default=None, help="candidate segments kept per garment (default 300)")
    p.add_argument("--scale-to-match", action="store_true",
                   help="scale garment B to garment A's surface area when they differ")
    p.add_argument("--no-mirror", action="store_true", help="the fabric has a face side: never cut a panel face down")
    p.add_argument("--progress", action="store_true", help="show a progress bar per step")
    p.set_defaults(func=run)


def _check_settings(args) -> None:
    for name in ("patches_a", "patches_b"):
        n = getattr(args, name)
        if not 2 <= n <= 200:
            raise SettingsError(f"--{name.replace('_', '-')} {n}: use 2 to 200 patches (20 to 60 is typical)")
    if args.time_limit <= 0:
        raise SettingsError(f"--time-limit {args.time_limit}: give a positive number of seconds")
    if args.segment_max is not None and not 1 <= args.segment_max <= 8:
        raise SettingsError(f"--segment-max {args.segment_max}: use 1 to 8 patches")
    if args.cap is not None and args.cap < 1:
        raise SettingsError(f"--cap {args.cap}: keep at least one candidate per garment")


def run(args) -> int:
    from ..design_io import save_design
    from ..mesh import compare_areas, load_garment, scale_to_area
    from ..model import Settings
    from ..pipeline import reconstruct, run_all
    from ..report import design_report
    from ..terminal_progress import TerminalProgress

    _check_settings(args)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise SettingsError(f"{out}: exists and is not a folder; give a folder for the results")
    ga = load_garment(args.garment_a, units=args.units)
    gb = load_garment(args.garment_b, units=args.units_b or args.units)
    cmp_ = compare_areas(ga, gb)
    if cmp_.warning:
        print(f"warning: {cmp_.warning}")
        if args.scale_to_match:
            gb = scale_to_area(gb, ga.area())
            print(f"garment B scaled to {ga.area():.4f} m^2")
    settings = Settings(patches_a=args.patches_a, patches_b=args.patches_b, time_limit=args.time_limit,
                        allow_mirror=not args.no_mirror)
    if args.segment_max is not None:
        settings.segment_max = args.segment_max
    if args.cap is not None:
        settings.candidate_cap = args.cap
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
        from ..export import ExportOptions, export_design
        from ..preview import render_preview

        save_design(design, tmp / "design.json")
        with open(tmp / "report.json", "w", encoding="utf-8") as fh:
            json.dump(design_report(design), fh, indent=2)
        export_design(design, "svg", tmp / "panels.svg", ExportOptions())
        render_preview(design, {s: reconstruct(design, s, fold_excess=True) for s in ("A", "B")},
                       tmp / "preview.png")
        for f in ("design.json", "report.json", "panels.svg", "preview.png"):
            (tmp / f).replace(out / f)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    rep = design_report(design)
    m, t, ip = rep["metrics"], rep["timings_s"], rep["ip"]
    print(f"panels {m['panels']}  patches {m['patches_a']}+{m['patches_b']}  segments {m['segments_a']}+{m['segments_b']}")
    print(f"R_D {m['R_D']:.3f}  R_A {m['R_A']:.3f}  E_rec {m['E_rec']:.4f}  D_p {m['D_p']:.3f}")
    gap = "n/a (no bound)" if ip["gap"] is None else f"{ip['gap']:.4f}"
    print(f"IP {ip['status']} objective {ip['objective']:.4f} gap {gap}")
    print("times (s): " + "  ".join(f"{k} {v:.1f}" for k, v in t.items()))
    print(f"written to {out}/: design.json report.json panels.svg preview.png")
    return 0

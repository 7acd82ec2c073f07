"""``reconfig segments MESH --patches N``: the candidate segments of one garment (step 2)."""

from __future__ import annotations

import time

from ...errors import SettingsError
from ...files.output_paths import check_output_file
from ...mesh.units import UNIT_CHOICES
from .pair_args import add_reading_arguments, load_reporting, reading_repair
from ..setting_flags import add_setting, settings_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "segments",
        help="cut one garment into patches and list its candidate segments",
        description="Cut a garment into about N patches, then enumerate connected groups of 1 to K patches, "
        "flatten each and keep the least distorted (at most C in all; single patches always). Prints the "
        "candidate statistics and time; writes the candidates as JSON (-o).",
    )
    p.add_argument("mesh", help="garment mesh (OBJ, PLY, OFF, STL, glTF)")
    add_setting(p, "--patches", "patches_a", dest="patches",
                help="Requested patch count: the garment is cut into about this many patches (20 to 60 is usual).")
    add_setting(p, "--max-size", "segment_max")
    add_setting(p, "--cap", "candidate_cap")
    add_setting(p, "--budget", "segment_budget")
    add_setting(p, "--search-time", "segment_time_limit", metavar="S")
    add_setting(p, "--max-distortion", "max_distortion")
    add_setting(p, "--fold-allowance", "fold_allowance")
    p.add_argument("--units", default="auto", choices=UNIT_CHOICES,
                   help="units of the file (default: guessed from its size)")
    add_reading_arguments(p)
    p.add_argument("--serial", action="store_true", help="use one process only")
    p.add_argument("--progress", action="store_true", help="show a progress bar")
    p.add_argument("-o", "--out", default=None, help="write the candidate segments (and the layout) to this JSON file")
    p.set_defaults(func=run)


def run(args) -> int:
    try:
        from ...layout import compute_layout
        from ...mesh import load_garment  # noqa: F401  (the loader is there)
    except ImportError as exc:
        raise SettingsError(f"this build has no patch layout or mesh loader yet ({exc}); "
                            "the segments command needs both")
    from ...files.jsonio import to_jsonable, write_json_atomic
    from ...segments.candidates import enumerate_segments
    from ..terminal_progress import TerminalProgress

    settings = settings_from_args(args)
    if args.out:
        check_output_file(args.out, "the segments file")
    garment = load_reporting(args.mesh, args.units, args.up, reading_repair(args), "garment")
    bar = TerminalProgress(bar=args.progress) if args.progress else None
    t0 = time.perf_counter()
    layout = compute_layout(garment, args.patches, settings, progress=bar)
    t_layout = time.perf_counter() - t0
    res = enumerate_segments(garment, layout, settings, progress=bar, parallel=not args.serial)
    s = res.stats
    sizes = {}
    for seg in res.segments:
        sizes[len(seg.patches)] = sizes.get(len(seg.patches), 0) + 1
    print(f"{garment.name}: {garment.n_faces} faces, {layout.n_patches} patches (layout {t_layout:.2f} s)")
    print(f"connected groups of up to {s['max_size']} patches: {s['counted']}; examined {s['enumerated']}, "
          f"disks {s['disk']}")
    print(f"kept {s['kept']} (by size: " + ", ".join(f"{k}: {v}" for k, v in sorted(sizes.items())) + ")")
    print(f"dropped: not a disk {s['dropped_not_disk']}, distortion {s['dropped_distortion']}, "
          f"compression {s['dropped_compression']}, overlap {s['dropped_overlap']}, over the cap {s['dropped_cap']}")
    print(f"search: {s['flattened']} groups flattened, budget {s['budget']} multi-patch groups"
          + (" (spent: the search stopped on it)" if s["budget_spent"] else "")
          + (f"; stopped on its time limit of {settings.segment_time_limit:g} s" if s["time_limit_hit"] else ""))
    for note in s["notes"]:
        print(f"note: {note}")
    if s["shortfall"]:
        print(f"few candidates: {s['shortfall']['message']}")
    print(f"time: {s['time_s']:.2f} s on {s['workers']} process(es)")
    if args.out:
        write_json_atomic(args.out, {"garment": garment.name, "source": garment.source, "layout": to_jsonable(layout),
                                     "segments": to_jsonable(res.segments), "stats": to_jsonable(s)})
        print(f"wrote {args.out}")
    return 0

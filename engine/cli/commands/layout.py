"""``reconfig layout MESH --patches N``: the patch layout of one garment (step 1)."""

from __future__ import annotations

import time

from ...files.output_paths import check_output_file
from ...mesh.units import UNIT_CHOICES
from .pair_args import add_reading_arguments, load_reporting, reading_repair
from ..setting_flags import add_setting, settings_from_args


def register(sub) -> None:
    p = sub.add_parser(
        "layout",
        help="cut one garment into patches and print their stretch statistics",
        description="Cut a garment into about N disk patches that flatten with little stretch, seams along "
        "principal curvature directions. Prints the patch count, stretch statistics and time; writes the "
        "layout as JSON (-o) and a front/back picture (--png).",
    )
    p.add_argument("mesh", help="garment mesh (OBJ, PLY, OFF, STL, glTF)")
    add_setting(p, "--patches", "patches_a", dest="patches",
                help="Requested patch count: the garment is cut into about this many patches (20 to 60 is usual).")
    p.add_argument("-o", "--out", default=None, help="write the layout (PatchLayout + statistics) to this JSON file")
    p.add_argument("--png", default=None, help="write a picture of the layout (front and back) to this PNG file")
    p.add_argument("--units", default="auto", choices=UNIT_CHOICES,
                   help="units of the file (default: guessed from its size)")
    add_reading_arguments(p)
    add_setting(p, "--symmetric", "symmetric")
    add_setting(p, "--max-stretch", "max_stretch")
    p.add_argument("--progress", action="store_true", help="show a progress bar")
    p.set_defaults(func=run)


def run(args) -> int:
    from ...files.jsonio import to_jsonable, write_json_atomic
    from ...layout import compute_layout
    from ..terminal_progress import TerminalProgress

    settings = settings_from_args(args)
    if args.out:
        check_output_file(args.out, "the layout file")
    if args.png:
        check_output_file(args.png, "the picture", make_folders=False)
    garment = load_reporting(args.mesh, args.units, args.up, reading_repair(args), "garment")
    t0 = time.perf_counter()
    progress = TerminalProgress(bar=args.progress) if args.progress else None
    layout = compute_layout(garment, args.patches, settings, progress=progress)
    dt = time.perf_counter() - t0
    s = layout.stats
    print(f"{garment.name}: {garment.n_faces} faces, {layout.n_patches} patches (asked {args.patches})")
    worst = f"{100 * s['worst_stretch']:.1f}%" if s["worst_stretch"] is not None else "n/a (no patch flattens)"
    print(f"stretch: {100 * s['within_2.5pct']:.1f}% of faces within +-2.5%, {100 * s['within_5pct']:.1f}% within "
          f"+-5%, worst {worst}")
    print(f"corners per patch: max {s['corners_max']}, mean {s['corners_mean']:.1f}; "
          f"boundary loops per patch: max {s['loops_max']}; seams: {len(layout.seams)}")
    print(f"time: {dt:.2f} s")
    if args.out:
        write_json_atomic(args.out, {"garment": garment.name, "source": garment.source, "layout": to_jsonable(layout)})
        print(f"wrote {args.out}")
    if args.png:
        from ...layout.picture import render_layout

        render_layout(garment.vertices, garment.faces, layout.face_patch, args.png)
        print(f"wrote {args.png}")
    return 0

"""``reconfig export DESIGN.json --format F -o FILE``: the tailor's files."""

from __future__ import annotations

import argparse

from ...files.design_io import load_design
from ...errors import SettingsError
from ...settings import SCHEMA


def _paper(text: str) -> str:
    from ...export.options import parse_paper

    try:
        parse_paper(text)
    except SettingsError as exc:
        raise argparse.ArgumentTypeError(str(exc))
    return text


def register(subparsers) -> None:
    from ...export import FORMATS

    p = subparsers.add_parser(
        "export", help="write patterns, assembly sheets or a marker for the tailor",
        description="Write the design's pieces for printing and cutting. Print PDFs at 100% / actual size; "
                    "measure the 10 cm test square and, if it is off, pass --scale-x/--scale-y = 100 / measured mm.",
    )
    p.add_argument("design", help="design file (design.json)")
    p.add_argument("--format", "-f", required=True, choices=sorted(FORMATS))
    p.add_argument("-o", "--output", required=True, help="file to write")
    p.add_argument("--paper", type=_paper, default="a4", help="a4, letter, a3 or WxH in mm (pdf-tiled)")
    p.add_argument("--landscape", action="store_true")
    p.add_argument("--margin", type=float, default=10.0, metavar="MM")
    p.add_argument("--seam-allowance", type=float, default=None, metavar="CM",
                   help=f"seam allowance in cm (default: the design's; a new design's is "
                        f"{SCHEMA['seam_allowance'].default * 100:g} cm)")
    p.add_argument("--fabric", default="main fabric", help="fabric name printed on each piece")
    p.add_argument("--fabric-width", type=float, default=150.0, metavar="CM", help="marker fabric width")
    p.add_argument("--gap", type=float, default=1.0, metavar="CM", help="marker gap between pieces")
    p.add_argument("--no-mirror", action="store_true", help="marker: the fabric has a face side, never flip pieces")
    p.add_argument("--marker-seconds", type=float, default=20.0, metavar="S",
                   help="marker: seconds the nester (sparrow) may take; 0 for the instant bottom-left fill")
    p.add_argument("--sheet", default="auto", help="pdf-sheet: auto, a0, roll610, roll914, roll1067")
    p.add_argument("--dxf-version", default="R12", choices=["R12", "R2000"])
    p.add_argument("--scale-x", type=float, default=1.0, metavar="F", help="printer correction across")
    p.add_argument("--scale-y", type=float, default=1.0, metavar="F", help="printer correction down")
    p.add_argument("--title", default="")
    p.set_defaults(func=run)


def run(args) -> int:
    from ...export import ExportOptions, export_design
    from ...files.output_paths import check_output_file

    # the export writes no folders: its folder must exist
    check_output_file(args.output, f"the {args.format} file", make_folders=False)
    design = load_design(args.design)
    options = ExportOptions(
        paper=args.paper, landscape=args.landscape, margin_mm=args.margin,
        seam_allowance_m=None if args.seam_allowance is None else args.seam_allowance / 100.0,
        fabric=args.fabric, fabric_width_mm=args.fabric_width * 10.0, marker_gap_mm=args.gap * 10.0,
        allow_mirror=False if args.no_mirror else None, marker_seconds=args.marker_seconds,
        sheet=args.sheet, dxf_version=args.dxf_version,
        scale_x=args.scale_x, scale_y=args.scale_y, title=args.title,
    )
    result = export_design(design, args.format, args.output, options)
    print(f"wrote {', '.join(result.paths)}" + (f" ({result.pages} pages)" if result.pages > 1 else ""))
    if result.fabric_length_mm is not None:
        print(f"fabric used: {result.fabric_length_mm / 10:.1f} cm of {options.fabric_width_mm / 10:.0f} cm width, "
              f"utilisation {result.utilisation * 100:.1f}%")
    for note in result.notes:
        print(f"note: {note}")
    return 0

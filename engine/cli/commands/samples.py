"""``reconfig samples``: list the procedural garment types, or make one as an OBJ file."""

from __future__ import annotations

import argparse

from ...files.output_paths import check_output_file
from ...samples import GARMENT_TYPES, BodyMeasurements, make_garment, write_obj


def _list(args: argparse.Namespace) -> int:
    for name, gt in GARMENT_TYPES.items():
        style = ", ".join(f"{k}={v:g}" for k, v in gt.defaults.items())
        print(f"{name:20s} {gt.description} ({style})")
    return 0


def _make(args: argparse.Namespace) -> int:
    defaults = BodyMeasurements()
    body = BodyMeasurements(
        height=args.height if args.height is not None else defaults.height,
        bust=args.bust if args.bust is not None else defaults.bust,
        waist=args.waist if args.waist is not None else defaults.waist,
        hip=args.hip if args.hip is not None else defaults.hip,
    )
    check_output_file(args.output, "the OBJ file", make_folders=False)
    style = {"length": args.length, "flare": args.flare, "sleeve_length": args.sleeve_length,
             "pleat_depth": args.pleat_depth, "fullness": args.fullness}
    g = make_garment(args.type, body, target_faces=args.faces, **style)
    write_obj(g, args.output)
    print(f"{args.output}: {args.type}, {len(g.vertices)} vertices, {g.n_faces} faces, {g.area():.3f} m^2")
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser("samples", help="procedural sample garments (skirt, crop top, pants...)")
    sub = p.add_subparsers(dest="samples_command", metavar="ACTION", required=True)
    lp = sub.add_parser("list", help="list the garment types and their default style")
    lp.set_defaults(func=_list)
    mp = sub.add_parser("make", help="make one garment and write it as an OBJ file (metres, y-up)")
    mp.add_argument("type", help="garment type, see 'reconfig samples list'")
    mp.add_argument("-o", "--output", required=True, help="OBJ file to write")
    for name in ("height", "bust", "waist", "hip"):
        mp.add_argument(f"--{name}", type=float, help=f"body {name} in metres (girths are circumferences)")
    mp.add_argument("--length", type=float,
                    help="garment length in metres (skirts/pants from the waist, tops from the neck)")
    mp.add_argument("--flare", type=float, help="hem widening as a fraction of the fitted girth (0 = straight)")
    mp.add_argument("--sleeve-length", dest="sleeve_length", type=float, help="sleeve length from the shoulder, metres")
    mp.add_argument("--pleat-depth", dest="pleat_depth", type=float,
                    help="pleated_skirt: how far each fold stands out, metres (0 to 0.12)")
    mp.add_argument("--fullness", type=float,
                    help="gathered_skirt: width of the fabric gathered onto the band over the band's girth (1 to 3)")
    mp.add_argument("--faces", type=int, default=5000, help="target triangle count, 2500-9000 (default 5000)")
    mp.set_defaults(func=_make)

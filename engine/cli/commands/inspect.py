"""``reconfig inspect MESH``: check a garment file and say whether the method can use it."""

from __future__ import annotations

import sys

from ...mesh.units import UNIT_CHOICES
from ...mesh.upright import UP_CHOICES


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "inspect",
        help="check a garment mesh file (units, pieces, manifoldness, openings, quality)",
        description="Read a garment mesh, weld it, and report what it holds and whether the method can use it. "
        "Exit status 0 for a usable garment, 2 otherwise.",
    )
    p.add_argument("mesh", metavar="MESH", help="garment file: OBJ, PLY, OFF, STL, glTF or GLB")
    p.add_argument("--units", default="auto", choices=UNIT_CHOICES,
                   help="length units of the file (default: guess from the size)")
    p.add_argument("--up", default="auto", choices=UP_CHOICES,
                   help="the file's up axis (default: guessed from the openings; a Z-up export is turned to y up)")
    p.add_argument("--repair", action="store_true",
                   help="when the mesh is unusable, repair it (duplicates, non-manifold spots, stray pieces, "
                   "touching pieces) and report on the result")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.set_defaults(func=run)


def run(args) -> int:
    from ...mesh import inspect_mesh, load_garment_with_report
    from ...errors import GarmentError

    report = inspect_mesh(args.mesh, units=args.units, up=args.up)
    if args.repair and not report.usable:
        try:
            _, report = load_garment_with_report(args.mesh, units=args.units, repair=True, up=args.up)
        except GarmentError:
            pass  # the unrepaired report below says what is wrong
    print(report.to_json() if args.json else report.to_text())
    if not report.usable:
        print(f"reconfig: {report.error_message()}", file=sys.stderr)
        return 2
    return 0

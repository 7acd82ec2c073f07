"""The arguments and settings every command on a pair of garments shares (design, match), and
how every command reads a garment file (repair, up axis, warnings to stderr; layout and segments too)."""

from __future__ import annotations

import sys
from pathlib import Path

from ...mesh.units import UNIT_CHOICES
from ...mesh.upright import UP_CHOICES
from ..setting_flags import add_setting, settings_from_args


def add_pair_arguments(p) -> None:
    """Garments A and B, their patch counts, the time limit, units, candidate limits, progress."""
    p.add_argument("garment_a", help="mesh of garment A (OBJ, PLY, OFF, STL, glTF)")
    p.add_argument("garment_b", help="mesh of garment B")
    add_setting(p, "--patches-a", "patches_a")
    add_setting(p, "--patches-b", "patches_b")
    add_setting(p, "--time-limit", "time_limit")
    p.add_argument("--units", default="auto", choices=UNIT_CHOICES,
                   help="units of both files (default: guessed from their size)")
    p.add_argument("--units-b", default=None, choices=UNIT_CHOICES,
                   help="units of garment B when they differ from --units")
    p.add_argument("--up-b", default=None, choices=UP_CHOICES, help="up axis of garment B when it differs from --up")
    add_setting(p, "--segment-max", "segment_max")
    add_setting(p, "--cap", "candidate_cap")
    add_setting(p, "--segment-budget", "segment_budget")
    add_setting(p, "--segment-time", "segment_time_limit", metavar="S")
    add_setting(p, "--max-distortion", "max_distortion")
    add_setting(p, "--max-compression", "max_compression")
    add_setting(p, "--fold-allowance", "fold_allowance")
    add_setting(p, "--arap-tolerance", "arap_tolerance")
    add_setting(p, "--fast-flattening", "arap_converged_candidates")
    add_reading_arguments(p)
    p.add_argument("--progress", action="store_true", help="show a progress bar per step")


def pair_settings(args, **extra):
    """The Settings these arguments ask for; impossible values are refused with their flag."""
    return settings_from_args(args, **extra)


def add_reading_arguments(p) -> None:
    """How a garment file is read, beyond its units: repair (on by default) and the up axis
    (for a single garment: --up; design and match add --up-b)."""
    p.add_argument("--no-repair", action="store_true",
                   help="refuse a garment file that needs repair (stray pieces such as buttons, pieces touching "
                   "along their edges, non-manifold spots) instead of repairing it when it is read")
    p.add_argument("--up", default="auto", choices=UP_CHOICES,
                   help="up axis of the garment files (default: guessed from each garment's openings; a Z-up "
                   "export is turned to y up)")


def load_reporting(path, units: str, up: str, repair, label: str):
    """A Garment from ``path``; what the loader warns about (a units guess another unit
    would also fit, a repair, a turn to y up, a remeshed copy) is printed to stderr, so a
    garment read 2.54 times too small or lying on its back does not pass unnoticed."""
    from ...mesh import load_garment_with_report

    garment, report = load_garment_with_report(path, units=units, repair=repair, up=up)
    for w in report.warnings:
        print(f"{label} ({Path(path).name}): warning: {w}", file=sys.stderr)
    return garment


def reading_repair(args):
    """The loader's repair argument for these arguments: "auto" unless --no-repair."""
    return False if getattr(args, "no_repair", False) else "auto"


def load_pair(args):
    """(garment A, garment B) from the arguments' files, units and up axes (load_reporting)."""
    up_a = getattr(args, "up", "auto")
    sides = (("A", args.garment_a, args.units, up_a),
             ("B", args.garment_b, args.units_b or args.units, getattr(args, "up_b", None) or up_a))
    return tuple(load_reporting(path, units, up, reading_repair(args), f"garment {side}")
                 for side, path, units, up in sides)

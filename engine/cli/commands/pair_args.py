"""The arguments and settings every command on a pair of garments shares (design, match)."""

from __future__ import annotations

from ...errors import SettingsError

UNITS = ["auto", "mm", "cm", "m", "in"]


def add_pair_arguments(p) -> None:
    """Garments A and B, their patch counts, the time limit, units, candidate limits, progress."""
    p.add_argument("garment_a", help="mesh of garment A (OBJ, PLY, OFF, STL, glTF)")
    p.add_argument("garment_b", help="mesh of garment B")
    p.add_argument("--patches-a", type=int, default=30, help="patches for garment A (default 30)")
    p.add_argument("--patches-b", type=int, default=30, help="patches for garment B (default 30)")
    p.add_argument("--time-limit", type=float, default=60.0, help="integer program time limit, s (default 60)")
    p.add_argument("--units", default="auto", choices=UNITS, help="units of both files (default: guessed from their size)")
    p.add_argument("--units-b", default=None, choices=UNITS, help="units of garment B when they differ from --units")
    p.add_argument("--segment-max", type=int, default=None, help="largest candidate segment, in patches (default 6)")
    p.add_argument("--cap", type=int, default=None, help="candidate segments kept per garment (default 300)")
    p.add_argument("--segment-budget", type=int, default=None,
                   help="most patch groups flattened per garment in the candidate search (default 3 x the cap)")
    p.add_argument("--segment-time", type=float, default=None, metavar="S",
                   help="most seconds of candidate search per garment after its single patches (default 120; 0 = none)")
    p.add_argument("--progress", action="store_true", help="show a progress bar per step")


def pair_settings(args, **extra):
    """The Settings these arguments ask for; impossible values are refused with their flag."""
    from ...model import Settings

    for name in ("patches_a", "patches_b"):
        n = getattr(args, name)
        if not 2 <= n <= 200:
            raise SettingsError(f"--{name.replace('_', '-')} {n}: use 2 to 200 patches (20 to 60 is typical)")
    if not args.time_limit > 0:
        raise SettingsError(f"--time-limit {args.time_limit}: give a positive number of seconds")
    if args.segment_max is not None and not 1 <= args.segment_max <= 8:
        raise SettingsError(f"--segment-max {args.segment_max}: use 1 to 8 patches")
    if args.cap is not None and args.cap < 1:
        raise SettingsError(f"--cap {args.cap}: keep at least one candidate per garment")
    if args.segment_budget is not None and args.segment_budget < 1:
        raise SettingsError(f"--segment-budget {args.segment_budget}: flatten at least 1 patch group per garment")
    if args.segment_time is not None and not args.segment_time >= 0:
        raise SettingsError(f"--segment-time {args.segment_time}: give seconds, or 0 for no limit")
    settings = Settings(patches_a=args.patches_a, patches_b=args.patches_b, time_limit=args.time_limit, **extra)
    if args.segment_max is not None:
        settings.segment_max = args.segment_max
    if args.cap is not None:
        settings.candidate_cap = args.cap
    if args.segment_budget is not None:
        settings.segment_budget = args.segment_budget
    if args.segment_time is not None:
        settings.segment_time_limit = args.segment_time
    return settings


def load_pair(args):
    """(garment A, garment B) from the arguments' files and units."""
    from ...mesh import load_garment

    return (load_garment(args.garment_a, units=args.units),
            load_garment(args.garment_b, units=args.units_b or args.units))

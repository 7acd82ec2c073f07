"""``reconfig match A B -o matches.json``: the candidate segments of both garments and
the matching integer program (steps 1-4), with the designer's decisions as flags."""

from __future__ import annotations

import re
import time
from typing import List, Tuple

from ..errors import SettingsError

_PAIR = re.compile(r"^\s*(\d+)\s*:\s*(\d+)\s*$")


def register(sub) -> None:
    p = sub.add_parser(
        "match",
        help="decompose two garments and match their candidate segments (the integer program)",
        description="Cut garments A and B into patches, build their candidate segments, score every pair "
        "(segment distance D) and solve the matching program. Prints each matched pair (segment ids, "
        "patches, D, areas) and the solver status; writes them to -o as JSON. Segment ids are those of "
        "this decomposition: the same inputs and settings give the same ids, so a second run can "
        "--accept, --reject or --lock pairs of the first.",
    )
    p.add_argument("garment_a", help="mesh of garment A (OBJ, PLY, OFF, STL, glTF)")
    p.add_argument("garment_b", help="mesh of garment B")
    p.add_argument("-o", "--out", required=True, help="JSON file for the matches and the solver status")
    p.add_argument("--patches-a", type=int, default=30, help="patches for garment A (default 30)")
    p.add_argument("--patches-b", type=int, default=30, help="patches for garment B (default 30)")
    p.add_argument("--accept", action="append", default=[], metavar="I:J",
                   help="pair A segment I with B segment J in the solution (repeatable)")
    p.add_argument("--reject", action="append", default=[], metavar="I:J", help="never pair I with J (repeatable)")
    p.add_argument("--lock", action="append", default=[], metavar="I:J",
                   help="keep the pair I:J, its patches out of play for all others (repeatable)")
    p.add_argument("--time-limit", type=float, default=60.0, help="integer program time limit, s (default 60)")
    p.add_argument("--units", default="auto", choices=["auto", "mm", "cm", "m", "in"],
                   help="units of both files (default: guessed from their size)")
    p.add_argument("--units-b", default=None, choices=["auto", "mm", "cm", "m", "in"],
                   help="units of garment B when they differ from --units")
    p.add_argument("--segment-max", type=int, default=None, help="largest candidate segment, in patches (default 6)")
    p.add_argument("--cap", type=int, default=None, help="candidate segments kept per garment (default 300)")
    p.add_argument("--progress", action="store_true", help="show a progress bar per step")
    p.set_defaults(func=run)


def parse_pairs(values: List[str], flag: str) -> List[Tuple[int, int]]:
    """["3:17", ...] -> [(3, 17), ...]; a malformed value is refused with its flag named."""
    out = []
    for v in values:
        m = _PAIR.match(v)
        if not m:
            raise SettingsError(f"{flag} {v!r}: give a pair as I:J, the A and B segment ids (e.g. {flag} 3:17)")
        out.append((int(m.group(1)), int(m.group(2))))
    return out


def run(args) -> int:
    from ..jsonio import write_json_atomic
    from ..mesh import load_garment
    from ..model import ACCEPTED, LOCKED, REJECTED, Settings
    from ..pipeline import decompose, find_matches, new_design, set_decision
    from ..terminal_progress import TerminalProgress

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
    decisions = ([(a, b, ACCEPTED) for a, b in parse_pairs(args.accept, "--accept")]
                 + [(a, b, REJECTED) for a, b in parse_pairs(args.reject, "--reject")]
                 + [(a, b, LOCKED) for a, b in parse_pairs(args.lock, "--lock")])
    seen = {}
    for a, b, status in decisions:
        if seen.get((a, b), status) != status:
            raise SettingsError(f"pair {a}:{b} is given as both {seen[(a, b)]} and {status}: give it once")
        seen[(a, b)] = status

    ga = load_garment(args.garment_a, units=args.units)
    gb = load_garment(args.garment_b, units=args.units_b or args.units)
    settings = Settings(patches_a=args.patches_a, patches_b=args.patches_b, time_limit=args.time_limit)
    if args.segment_max is not None:
        settings.segment_max = args.segment_max
    if args.cap is not None:
        settings.candidate_cap = args.cap
    progress = TerminalProgress(bar=args.progress)
    t0 = time.perf_counter()
    try:
        design = decompose(new_design(ga, gb, settings), progress=progress)
        for a, b, status in decisions:
            design = set_decision(design, a, b, status)
        design = find_matches(design, progress=progress)
    finally:
        progress.close()
    total = time.perf_counter() - t0

    sa, sb = design.segments_a, design.segments_b
    rows = []
    for m in sorted(design.matches, key=lambda m: (m.a, m.b)):
        rows.append({
            "a": m.a, "b": m.b, "status": m.status,
            "patches_a": list(map(int, sa[m.a].patches)), "patches_b": list(map(int, sb[m.b].patches)),
            "D": float(m.distance),
            "mirrored": bool(design.mirrored[m.a, m.b]) if design.mirrored is not None else False,
            "area_a_m2": float(sa[m.a].flattening.area_3d), "area_b_m2": float(sb[m.b].flattening.area_3d),
        })
    ip = design.ip
    result = {
        "garment_a": ga.name, "garment_b": gb.name,
        "patches_a": design.layout_a.n_patches, "patches_b": design.layout_b.n_patches,
        "segments_a": len(sa), "segments_b": len(sb),
        "decisions": [{"a": a, "b": b, "status": s} for a, b, s in decisions],
        "matches": rows,
        "ip": {"status": ip.status, "objective": ip.objective, "bound": ip.bound, "gap": ip.gap,
               "time_s": ip.time_s},
        "timings_s": {**{k: float(v) for k, v in design.timings_s.items()}, "total": total},
    }
    write_json_atomic(args.out, result, indent=2)

    print(f"{ga.name}: {design.layout_a.n_patches} patches, {len(sa)} candidate segments; "
          f"{gb.name}: {design.layout_b.n_patches} patches, {len(sb)} candidate segments")
    print(f"{'A seg':>6} {'B seg':>6}  {'D':>6}  {'area A':>8} {'area B':>8}  status    patches A | patches B")
    for r in rows:
        print(f"{r['a']:>6} {r['b']:>6}  {r['D']:6.3f}  {r['area_a_m2']:7.4f}m2 {r['area_b_m2']:7.4f}m2  "
              f"{r['status']:<9} {' '.join(map(str, r['patches_a']))} | {' '.join(map(str, r['patches_b']))}"
              + ("  (mirrored)" if r["mirrored"] else ""))
    gap = "n/a" if ip.gap is None else f"{ip.gap:.4f}"
    bound = "n/a" if ip.bound is None else f"{ip.bound:.4f}"
    print(f"solver: {ip.status}, objective {ip.objective:.4f}, bound {bound}, gap {gap}, {ip.time_s:.1f} s "
          f"(objective: the program's cost, D plus the shape term; D above is the segment distance)")
    print("times (s): " + "  ".join(f"{k} {v:.1f}" for k, v in result["timings_s"].items()))
    print(f"wrote {args.out}")
    return 0

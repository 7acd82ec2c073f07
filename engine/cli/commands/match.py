"""``reconfig match A B -o matches.json``: the candidate segments of both garments and
the matching integer program (steps 1-4), with the designer's decisions as flags."""

from __future__ import annotations

import re
import time
from typing import List, Tuple

from ...errors import SettingsError
from ...files.output_paths import check_output_file
from .pair_args import add_pair_arguments, load_pair, pair_settings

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
    add_pair_arguments(p)
    p.add_argument("-o", "--out", required=True, help="JSON file for the matches and the solver status")
    p.add_argument("--accept", action="append", default=[], metavar="I:J",
                   help="pair A segment I with B segment J in the solution (repeatable)")
    p.add_argument("--reject", action="append", default=[], metavar="I:J", help="never pair I with J (repeatable)")
    p.add_argument("--lock", action="append", default=[], metavar="I:J",
                   help="keep the pair I:J, its patches out of play for all others (repeatable)")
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
    from ...files.jsonio import write_json_atomic
    from ...model import ACCEPTED, LOCKED, REJECTED
    from ...edits import set_decision
    from ...pipeline import decompose, find_matches, new_design
    from ..terminal_progress import TerminalProgress

    settings = pair_settings(args)
    decisions = ([(a, b, ACCEPTED) for a, b in parse_pairs(args.accept, "--accept")]
                 + [(a, b, REJECTED) for a, b in parse_pairs(args.reject, "--reject")]
                 + [(a, b, LOCKED) for a, b in parse_pairs(args.lock, "--lock")])
    seen = {}
    for a, b, status in decisions:
        if seen.get((a, b), status) != status:
            raise SettingsError(f"pair {a}:{b} is given as both {seen[(a, b)]} and {status}: give it once")
        seen[(a, b)] = status

    check_output_file(args.out, "the matches file")
    ga, gb = load_pair(args)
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

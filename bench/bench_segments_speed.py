"""Time and work of the segments step (candidate search) on the Table-1 pairs, and the
quality of its flattenings against a reference run.

    .venv/bin/python bench/bench_segments_speed.py [--only NAME] [--repeat 3] [--save OUT.pkl]
        [--compare REF.pkl] [--profile]

Layouts are computed once per pair and cached in /tmp (they are not what is measured).
For each garment it prints the segments time (median of --repeat, serial and with the
pool as the pipeline runs it), the flattenings done, the ARAP iterations spent, and with
--compare the largest per-group distortion change against the saved run, the groups
whose pass/fail flipped and whether the kept candidates are the same.
"""

from __future__ import annotations

import argparse
import dataclasses
import cProfile
import os
import pickle
import pstats
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.table1 import PAIRS  # noqa: E402
from engine.geometry import flatten as flatten_mod  # noqa: E402
from engine.mesh import compare_areas, load_garment, scale_to_area  # noqa: E402
from engine.model import Design, Settings  # noqa: E402
from engine.segments import candidates as cand  # noqa: E402
from engine.segments.shortfall import failure  # noqa: E402

CACHE = Path("/tmp/reconfig_segments_speed")


def inputs(name, fa, ua, fb, ub, patches):
    """[(label, cut garment, layout, settings)] of a pair, cached."""
    from engine.layout import compute_layout

    CACHE.mkdir(exist_ok=True)
    path = CACHE / (name.split(" (")[0].replace(" ", "_").replace("+", "") + f"_{patches}.pkl")
    if path.exists():
        return pickle.loads(path.read_bytes())
    ga, gb = load_garment(str(fa), units=ua), load_garment(str(fb), units=ub)
    if compare_areas(ga, gb).warning:
        gb = scale_to_area(gb, ga.area())
    s = Settings(patches_a=patches, patches_b=patches)
    la, lb = compute_layout(ga, patches, s), compute_layout(gb, patches, s)
    d = Design(garment_a=ga, garment_b=gb, settings=s).with_changes(layout_a=la, layout_b=lb)
    out = [("A", d.cut_garment("A"), la, s), ("B", d.cut_garment("B"), lb, s)]
    path.write_bytes(pickle.dumps(out))
    return out


def run_one(g, layout, settings, parallel):
    records = {}
    orig = cand.CandidateSearch.take

    def take(self, results):
        results = list(results)
        for grp, fl, _ in results:
            records[grp] = None if fl is None else (fl.distortion, failure(fl, settings), fl.compression)
        return orig(self, results)

    cand.CandidateSearch.take = take
    work = getattr(flatten_mod, "ARAP_WORK", {"calls": 0, "iterations": 0})
    it0 = work["iterations"]
    try:
        t, c = time.perf_counter(), time.process_time()
        res = cand.enumerate_segments(g, layout, settings, parallel=parallel)
        dt, cpu = time.perf_counter() - t, time.process_time() - c
    finally:
        cand.CandidateSearch.take = orig
    res.stats.setdefault("arap_iterations", work["iterations"] - it0 if not parallel else None)
    res.stats["cpu_s"] = cpu
    return dt, res, records


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--only", default=None)
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--serial", action="store_true", help="no process pool")
    ap.add_argument("--save", default=None)
    ap.add_argument("--compare", default=None)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--tolerance", type=float, default=None, help="settings.arap_tolerance (default: the default)")
    ap.add_argument("--warm", action="store_true", help="warm starts from the patches' flattenings")
    ap.add_argument("--converged", action="store_true", help="settings.arap_converged_candidates")
    args = ap.parse_args()
    cand.WARM_START = args.warm
    ref = pickle.loads(Path(args.compare).read_bytes()) if args.compare else {}
    saved = {}
    print(f"load {os.getloadavg()[0]:.2f}")
    for name, fa, ua, fb, ub in PAIRS:
        if args.only and args.only.lower() not in name.lower():
            continue
        if not (Path(fa).exists() and Path(fb).exists()):
            continue
        for label, g, layout, settings in inputs(name, fa, ua, fb, ub, args.patches):
            if args.tolerance is not None:
                settings = dataclasses.replace(settings, arap_tolerance=args.tolerance)
            if args.converged:
                settings = dataclasses.replace(settings, arap_converged_candidates=True)
            key = f"{name.split(' (')[0]} {label}"
            if args.profile:
                prof = cProfile.Profile(time.process_time)  # CPU time: the machine is shared
                prof.enable()
                dt, res, rec = run_one(g, layout, settings, False)
                prof.disable()
                print(res.stats.get("arap_iterations"), "ARAP iterations,", res.stats["flattened"], "flattened")
                print(f"== {key}: {dt:.2f} s serial, profiled")
                pstats.Stats(prof).sort_stats("cumulative").print_stats(25)
                pstats.Stats(prof).sort_stats("tottime").print_stats(20)
                continue
            times, cpus = [], []
            for _ in range(args.repeat):
                dt, res, rec = run_one(g, layout, settings, not args.serial)
                times.append(dt)
                cpus.append(res.stats["cpu_s"])
            st = res.stats
            kept = sorted(s.patches for s in res.segments)
            saved[key] = dict(records=rec, kept=kept, time=statistics.median(times), cpu=statistics.median(cpus),
                              misfit={s.patches: s.misfit for s in res.segments}, stats={
                k: st.get(k) for k in ("flattened", "kept", "arap_iterations", "workers")})
            line = (f"{key:28s} {statistics.median(times):6.2f} s (runs {' '.join(f'{t:.1f}' for t in times)}) "
                    f"cpu {statistics.median(cpus):6.2f} s "
                    f"flattened {st['flattened']:4d} kept {st['kept']:3d} arap_it {st.get('arap_iterations', '-')} "
                    f"workers {st['workers']} load {os.getloadavg()[0]:.2f}")
            if key in ref:
                r = ref[key]
                both = [k for k in rec if k in r["records"]]
                dd = [abs(rec[k][0] - r["records"][k][0]) for k in both if rec[k] and r["records"][k]]
                dc = [abs(rec[k][2] - r["records"][k][2]) for k in both if rec[k] and r["records"][k]
                      and len(r["records"][k]) > 2]
                kept_dd = max((abs(rec[k][0] - r["records"][k][0]) for k in kept if k in rec and k in r["records"]
                               and rec[k] and r["records"][k]), default=0.0)
                flips = sum(1 for k in both if (rec[k] is None) != (r["records"][k] is None)
                            or (rec[k] and r["records"][k] and bool(rec[k][1]) != bool(r["records"][k][1])))
                line += (f"\n    vs ref: {r['time']:.2f} s -> x{r['time'] / statistics.median(times):.2f}, cpu "
                         f"{r['cpu']:.2f} s -> x{r['cpu'] / statistics.median(cpus):.2f}; "
                         f"groups in both {len(both)} of {len(rec)}/{len(r['records'])}, max |d distortion| "
                         f"{max(dd, default=0):.5f}, max |d compression| {max(dc, default=0):.4f}, "
                         f"pass/fail flips {flips}, same kept {kept == r['kept']} "
                         f"(kept diff {len(set(kept) ^ set(r['kept']))}), kept max |d distortion| {kept_dd:.2e}")
            print(line, flush=True)
            if args.save:  # after every garment: a long run can be read while it goes on
                Path(args.save).write_bytes(pickle.dumps(saved))


if __name__ == "__main__":
    main()

"""Easy reconfiguration (issue 15) on the Table-1 pairs: how much of the seam length is
sewn once (the partial-permanent classification at its 1.5 cm tolerance and looser), and
what two preference terms buy against what they cost:
- nudge: bench/easy_reconf_nudge.py, each panel's placement on a region moved (coverage
  budget per region) where that makes neighbours' seams coincide;
- alternatives (--alternatives, slow): the near-optimal matchings obtained by rejecting
  each matched pair of the optimum in turn, re-solved, refitted and scored by connector
  length.

    .venv/bin/python bench/bench_easy_reconf.py [--designs DIR] [--budgets 0.01,0.03] [--alternatives]

DIR: where each pair's design.json is read from (<slug>.json), or written to after a run
of the whole method at the defaults (30 + 30 patches) when missing.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from easy_reconf_nudge import prefer_kept_neighbours  # noqa: E402
from table1 import PAIRS, fmt_table  # noqa: E402

from engine.assembly.reconfiguration.classify import classify_seams  # noqa: E402
from engine.files.design_io import load_design, save_design  # noqa: E402
from engine.mesh import compare_areas, load_garment, scale_to_area  # noqa: E402
from engine.model import REJECTED, Match, Settings  # noqa: E402
from engine.pipeline import evaluate, find_matches, fit_panels, run_all  # noqa: E402

NOISE_R_A, NOISE_D_P = 0.003, 0.005  # what "within noise" means for R_A (down) and D_p (up)
HEADER = ("pair", "variant", "objective", "R_A", "D_p", "panels", "connectors", "connector m", "permanent",
          "seams ok A/B")


def slug(name: str) -> str:
    return name.split(" (")[0].replace(" + ", "_").replace(" ", "-")


def design_of(name, fa, ua, fb, ub, where: Path):
    path = where / f"{slug(name)}.json"
    if path.exists():
        return evaluate(load_design(path))
    ga, gb = load_garment(fa, units=ua), load_garment(fb, units=ub)
    if compare_areas(ga, gb).warning:
        gb = scale_to_area(gb, ga.area())
    d = run_all(ga, gb, Settings(patches_a=30, patches_b=30, time_limit=60))
    where.mkdir(parents=True, exist_ok=True)
    save_design(d, path)
    return d


def row(name, variant, d):
    m = d.metrics
    rc, sa, sb = m["reconfiguration"], m["seams"]["A"], m["seams"]["B"]
    return (name, variant, f"{d.ip.objective:.3f}" if d.ip else "", f"{m['R_A']:.4f}", f"{m['D_p']:.4f}",
            len(d.panels), rc["connector_count"], f"{rc['connector_length']:.2f}", f"{rc['permanent_share']:.1%}",
            f"{sa['within']:.0%} / {sb['within']:.0%}")


def permanent_at(d, tol: float) -> str:
    c = classify_seams(d, tol=tol)
    total = sum(x.length for x in c.values())
    return f"{sum(x.permanent_length for x in c.values()) / total:.1%}" if total else "-"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--designs", default=str(ROOT / "bench" / "designs"))
    ap.add_argument("--budgets", default="0.01,0.03")
    ap.add_argument("--alternatives", action="store_true")
    ap.add_argument("--only", default=None)
    args = ap.parse_args()
    rows, tols = [HEADER], [("pair", "1.5 cm", "2 cm", "3 cm", "5 cm")]
    for name, fa, ua, fb, ub in PAIRS:
        if args.only and args.only.lower() not in name.lower():
            continue
        if not (fa.exists() and fb.exists()):
            continue
        d = design_of(name, fa, ua, fb, ub, Path(args.designs))
        rows.append(row(name, "as fitted", d))
        tols.append((name,) + tuple(permanent_at(d, t) for t in (0.015, 0.02, 0.03, 0.05)))
        for budget in (float(b) for b in args.budgets.split(",") if b):
            t0 = time.perf_counter()
            pref = prefer_kept_neighbours(d, budget=budget)
            nudged = evaluate(pref.design)
            rows.append(row(name, f"nudge {budget:.0%}: {len(pref.nudges)} of {pref.tried} kept "
                                  f"({time.perf_counter() - t0:.0f} s)", nudged))
            print(fmt_table(rows), flush=True)
        if args.alternatives:
            base = d.metrics
            seen, best = {frozenset((x.a, x.b) for x in d.matches)}, None
            for m in d.matches:
                alt = find_matches(d.with_changes(decisions=[Match(m.a, m.b, m.distance, REJECTED)]))
                key = frozenset((x.a, x.b) for x in alt.matches)
                if key in seen:
                    continue  # rejecting another pair gave this matching already
                seen.add(key)
                alt = fit_panels(alt)
                r = row(name, f"without pair A{m.a}-B{m.b}", alt)
                print(" ", r, flush=True)
                am = alt.metrics
                # within noise of the optimum's R_A and D_p (the bar), shortest connectors
                if am["R_A"] >= base["R_A"] - NOISE_R_A and am["D_p"] <= base["D_p"] + NOISE_D_P:
                    if best is None or am["reconfiguration"]["connector_length"] < best[0]:
                        best = (am["reconfiguration"]["connector_length"], r)
            rows.append(best[1][:1] + (f"best of {len(seen) - 1} alternatives: " + best[1][1],) + best[1][2:]
                        if best else (name, f"{len(seen) - 1} alternatives: none within noise") + ("",) * 8)
        print(fmt_table(rows), flush=True)
    print()
    print(fmt_table(rows))
    print()
    print("permanent share at looser tolerances (classification only):")
    print(fmt_table(tols))
    return 0


if __name__ == "__main__":
    sys.exit(main())

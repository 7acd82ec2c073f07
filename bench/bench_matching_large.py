"""The matching program at the paper's larger patch counts (issue 16): 50 + 50 and 60 + 30.

Per pair and patch count: decompose (300 candidates per garment, the defaults), then the
production solver (engine.matching.solve_matching on the pipeline's cost) at each time
limit, and HiGHS on the paper's formulation as written (one binary per pair, every patch
covered once) as the reference optimum. Prints status, objective, bound and seconds; the
machine is shared, so the load average is printed too, and beside each wall time the
process's CPU seconds (every thread, HiGHS's included) and the 1-minute load average
after it.

Decompose at 50 + 50 takes minutes: each decomposed design is saved in ``--designs``
(default /tmp/m_large, ``<pair>_<na>_<nb>.json``) with its cost matrix beside it
(``.C.npy``) and read from there on the next run; delete them after changing the
decompose, distance or cost code.

    .venv/bin/python bench/bench_matching_large.py [--limits 60 200] [--reference-limit 600] [--no-reference]
        [--designs DIR] [--only 0 2]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from engine import pipeline  # noqa: E402
from engine.distance import distance_matrix_with_mirror  # noqa: E402
from engine.files.design_io import load_design, save_design  # noqa: E402
from engine.matching import solve_matching  # noqa: E402
from engine.matching.cost import matching_cost  # noqa: E402
from engine.mesh import load_garment  # noqa: E402
from engine.model import Settings  # noqa: E402
from matching_oracles import exact_paper_milp  # noqa: E402

SHARED = Path(os.environ.get("RECONFIG_SHARED", ROOT.parent / "shared")) / "garments"
PAIRS = [  # name, (mesh A, units), (mesh B, units), (patches A, patches B)
    ("Pants + Leggings", ("pants_02703.obj", "m"), ("leggins.ply", "m"), (50, 50)),
    ("Pants + Leggings", ("pants_02703.obj", "m"), ("leggins.ply", "m"), (60, 30)),
    ("Skirt + Leggings", ("skirt_fixed.obj", "cm"), ("leggins.ply", "m"), (50, 50)),
]


def instance(cache: Path, fa, ua, fb, ub, na: int, nb: int):
    """(design after decompose, pipeline cost (na, nb)), from the cache when there."""
    path = cache / f"{Path(fa).stem}_{Path(fb).stem}_{na}_{nb}.json"
    cost_path = path.with_suffix(".C.npy")
    if path.exists() and cost_path.exists():
        return load_design(path), np.load(cost_path)
    s = Settings(patches_a=na, patches_b=nb)
    d = pipeline.new_design(load_garment(SHARED / fa, units=ua), load_garment(SHARED / fb, units=ub), s)
    d = pipeline.decompose(d)
    D, _ = distance_matrix_with_mirror(d.segments_a, d.segments_b, lam=s.lam, beta=s.beta,
                                       allow_mirror=s.allow_mirror)
    cost = matching_cost(d, D)
    cache.mkdir(parents=True, exist_ok=True)
    save_design(d, path)
    np.save(cost_path, cost)
    return d, cost


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--limits", type=float, nargs="+", default=[60.0, 200.0])
    ap.add_argument("--reference-limit", type=float, default=600.0)
    ap.add_argument("--no-reference", action="store_true", help="skip the paper formulation's MIP")
    ap.add_argument("--designs", type=Path, default=Path("/tmp/m_large"), help="cache of decomposed designs")
    ap.add_argument("--only", type=int, nargs="+", help="indices into the pairs (0: pants+leggings 50+50, ...)")
    args = ap.parse_args()
    if not SHARED.is_dir():
        sys.exit(f"needs the shared garments at {SHARED}")
    print(f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'pair':18s} {'patches':>7s} {'solver':>14s} {'status':>9s} {'objective':>10s} {'bound':>10s} {'s':>7s} "
          f"{'cpu s':>7s} {'load':>5s}")
    for index, (name, (fa, ua), (fb, ub), (na, nb)) in enumerate(PAIRS):
        if args.only is not None and index not in args.only:
            continue
        d, cost = instance(args.designs, fa, ua, fb, ub, na, nb)
        pa, pb = d.layout_a.n_patches, d.layout_b.n_patches
        for limit in args.limits:
            t, cpu = time.perf_counter(), time.process_time()
            r = solve_matching(d.segments_a, d.segments_b, pa, pb, cost, time_limit=limit)
            print(f"{name:18s} {pa:>3d}+{pb:<3d} {f'ours, {limit:g} s':>14s} {r.ip.status:>9s} "
                  f"{r.ip.objective:10.4f} {r.ip.bound:10.4f} {time.perf_counter() - t:7.1f} "
                  f"{time.process_time() - cpu:7.1f} {os.getloadavg()[0]:5.1f}", flush=True)
        if args.no_reference:
            continue
        st, obj, _, sec = exact_paper_milp(d, cost, time_limit=args.reference_limit)
        print(f"{name:18s} {pa:>3d}+{pb:<3d} {'HiGHS, paper':>14s} {st:>9s} {obj:10.4f} {'':>10s} {sec:7.1f}",
              flush=True)


if __name__ == "__main__":
    main()

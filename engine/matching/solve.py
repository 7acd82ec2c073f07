"""solve_matching: the matching program under a time limit, with progress, cancel, hints.

Phases (see program.py and mip.py for why each is exact):
1. build the pair-column program after the designer's decisions;
2. LP relaxation -> lower bound and reduced costs (an integral LP optimum is proven
   optimal at once);
3-4. incumbent = the previous solution if still a cover, else the LP-guided greedy; then
   the exact partition enumeration (enumeration.py: every cover costs LP bound + its
   reduced costs, so the covers within a reduced-cost gap G use partitions of each
   garment whose segments' least reduced costs sum to <= G, and those are few; G grows
   until a cover within it is found, which is then optimal).
   Measured on the real designs (30 patches, 300 x 300 candidates, D alone): pants +
   leggings, skirt + leggings, the two shirts and the bundled pair all proven optimal in
   0.6-2.5 s, re-solves after one rejection in 1-2.5 s (before: pants + leggings had no
   cover in 30 s, skirt + leggings and the shirts 5% gaps at 30 s). Where it runs out of
   its share of the time (the synthetic instances: random distances, a far wider gap) its
   last level's bound stands, an LP dive gives an incumbent if it has none better
   (HEURISTIC), and HiGHS goes on: MIPs on the 500, 1000, ... columns of smallest reduced
   cost (their optimum proves global optimality when every column that could improve is
   inside); then reduced-cost fixing against the incumbent and the proof with HiGHS
   (mip.py), both on the segment formulation (segment_form.py).
"""

from __future__ import annotations

import os
import time
from typing import Iterable, Optional, Sequence

import numpy as np

from ..errors import InfeasibleError
from ..model import PROPOSED, IPResult, Match, Segment
from ..progress import CancelFlag, ProgressFn, no_progress
from . import enumeration
from .decisions import DecisionsLike, check_decisions, normalise_decisions
from .enumeration import EnumerationResult
from .incumbent import greedy_incumbent, lp_dive, singles_incumbent
from .infeasible import explain_infeasible
from .mip import prove, solve_mip
from .program import Program, Reporter, build_program, relax, solve_cover
from .result import MatchingResult
from .segment_form import segment_form

RC_TOL = 1e-5  # slack on reduced-cost fixing for LP tolerances and cost rounding
RESTRICTION_START = 500  # columns in the first restricted HiGHS MIP
RESTRICTION_SLICE_S = 2.0  # time for each restricted HiGHS MIP
# A cover that leaves more columns than this to prove gets longer restricted slices (the
# bound above which the old pair formulation could not split its proof by pair count;
# kept at the value the 50 + 50 programs were measured with)
LONG_SLICE_COLUMNS = 30_000
# Of the time left after the LP, what the partition enumeration may use:
# on the real designs it needs 0.2-2 s; where it runs out HiGHS gets the rest.
ENUMERATION_SHARE = 0.5
DIVE_S = 2.0  # at most this for the LP dive when the enumeration did not prove


def _hint_columns(prog: Program, hint: Optional[Iterable]) -> np.ndarray:
    """(q,) bool: the previous solution's pairs that are still columns."""
    mask = np.zeros(prog.n_columns, dtype=bool)
    if not hint:
        return mask
    pairs = set()
    for h in hint:
        a, b = (h.a, h.b) if isinstance(h, Match) else (h[0], h[1])
        pairs.add((int(a), int(b)))
    if not pairs:
        return mask
    key = {(int(a), int(b)): k for k, (a, b) in enumerate(zip(prog.pair_a, prog.pair_b))}
    for p in pairs:
        if p in key:
            mask[key[p]] = True
    return mask


def _nearest_only(D: np.ndarray, k: int, decisions, hint) -> np.ndarray:
    """D with every pair set to inf that is not among the k nearest of either segment."""
    keep = np.zeros(D.shape, dtype=bool)
    k = max(1, min(k, D.shape[0], D.shape[1]))
    rows = np.argpartition(D, k - 1, axis=1)[:, :k]
    keep[np.arange(D.shape[0])[:, None], rows] = True
    cols = np.argpartition(D, k - 1, axis=0)[:k, :]
    keep[cols, np.arange(D.shape[1])[None, :]] = True
    for a, b in list(decisions) + [((h.a, h.b) if isinstance(h, Match) else tuple(h[:2])) for h in (hint or [])]:
        keep[a, b] = True
    return np.where(keep, D, np.inf)


def _is_cover(prog: Program, chosen: np.ndarray) -> bool:
    if prog.rows.shape[0] == 0:
        return len(chosen) == 0
    if len(chosen) == 0:
        return False
    cover = np.asarray(prog.rows[:, chosen].sum(axis=1)).ravel()
    return bool(np.all(cover == 1))


def solve_matching(segments_a: Sequence[Segment], segments_b: Sequence[Segment], n_patches_a: int, n_patches_b: int,
                   D: np.ndarray, decisions: DecisionsLike = None, time_limit: float = 60.0,
                   hint: Optional[Iterable] = None, progress: Optional[ProgressFn] = None,
                   cancel: Optional[CancelFlag] = None, workers: int = 2, reduce: bool = True,
                   on_infeasible: str = "raise", nearest: Optional[int] = None) -> MatchingResult:
    """Best matching of segments_a to segments_b (paper eqs. 4-6) honouring decisions.

    D: (na, nb) segment distances (inf = never pair); decisions: {(a, b): status} or
    Matches; hint: the previous matches (Match or (a, b)), used where still allowed;
    time_limit: seconds for the whole call; reduce: LP reduced-cost fixing (exact);
    workers: threads (CP-SAT's when not reducing; 2 or more: HiGHS's proof in two halves at once).
    nearest: HEURISTIC, off by default: keep only each segment's ``nearest`` closest
    partners (either side), plus decided and hinted pairs. The result is then never
    reported "optimal" (at best "feasible"), since pairs were left out unproven.
    Infeasible programs raise InfeasibleError with the diagnosis, or with
    ``on_infeasible="return"`` give status "infeasible" and the diagnosis in ``message``.
    """
    t0 = time.perf_counter()
    progress = progress or no_progress
    dec = normalise_decisions(decisions)
    check_decisions(segments_a, segments_b, dec)
    D = np.asarray(D, dtype=float)
    D_prog = D if nearest is None else _nearest_only(D, int(nearest), dec, hint)
    prog = build_program(segments_a, segments_b, n_patches_a, n_patches_b, D_prog, dec)
    report = Reporter(t0, prog.fixed_cost, progress, time_limit)
    stats = {"columns": prog.n_columns, "rows": int(prog.rows.shape[0])}

    def remaining() -> float:
        return time_limit - (time.perf_counter() - t0)

    def finish(status: str, chosen: Optional[np.ndarray], bound: Optional[float], message: str = "") -> MatchingResult:
        if nearest is not None and status == "optimal":
            status = "feasible"  # optimal only among the kept nearest pairs
        matches = [] if status == "infeasible" else [Match(a, b, float(D[a, b]), dec[(a, b)]) for a, b in prog.fixed]
        objective = None
        if chosen is not None:
            matches += [Match(int(prog.pair_a[k]), int(prog.pair_b[k]), float(prog.cost[k]), PROPOSED) for k in chosen]
            objective = float(sum(m.distance for m in matches))
            if bound is not None:
                bound = min(bound, objective)
        matches.sort(key=lambda m: (m.a, m.b))
        gap = None if objective is None or bound is None else max(0.0, objective - bound) / max(abs(objective), 1e-9)
        ip = IPResult(status=status, objective=objective, bound=bound, gap=gap, time_s=time.perf_counter() - t0)
        if status == "infeasible" and on_infeasible == "raise":
            raise InfeasibleError(message)
        done = {"optimal": "optimal", "feasible": "time limit reached", "cancelled": "cancelled"}.get(status, status)
        shown = f", objective {objective:.4f}" if objective is not None else ""
        progress(1.0, f"{done}: {len(matches)} pairs{shown}")
        return MatchingResult(matches=matches, ip=ip, history=list(report.history), message=message, stats=stats)

    def infeasible() -> MatchingResult:
        return finish("infeasible", None, None,
                      explain_infeasible(segments_a, segments_b, n_patches_a, n_patches_b, D, dec, prog))

    def stopped(chosen, bound) -> MatchingResult:
        cancelled = cancel is not None and cancel.is_set()
        if chosen is None and not cancelled:
            # Out of time with no cover found: a plain mostly-singles matching is still
            # an answer the designer can work from (reported as feasible, with its gap).
            # Only here, as a last resort: as an early incumbent it steers the restricted
            # programs away from the large segments.
            chosen = singles_incumbent(prog)
        if chosen is None:
            return finish("cancelled" if cancelled else "timeout", None, None)
        return finish("cancelled" if cancelled else "feasible", chosen, bound)

    if prog.rows.shape[0] == 0:  # the decided pairs cover both garments
        report.solution(0.0, 0.0)
        return finish("optimal", np.zeros(0, dtype=np.int64), prog.fixed_cost)
    if prog.uncovered_a or prog.uncovered_b:
        return infeasible()
    hinted = _hint_columns(prog, hint)
    if cancel is not None and cancel.is_set():
        return stopped(None, None)

    if not reduce:
        progress(None, f"solving {prog.n_columns} pair columns")
        res = solve_cover(prog.cost, prog.rows, remaining(), workers, hinted, report, True, cancel)
        if res.status == "infeasible":
            return infeasible()
        bound = res.bound + prog.fixed_cost if np.isfinite(res.bound) else None
        if res.status == "optimal":
            return finish("optimal", res.chosen, res.objective + prog.fixed_cost)
        return stopped(res.chosen, bound)

    progress(None, f"LP relaxation of {prog.n_columns} pair columns")
    t_lp = time.perf_counter()
    lp = relax(prog, cancel=cancel)
    stats["lp_s"] = time.perf_counter() - t_lp
    if lp.status == "cancelled":
        return stopped(None, None)
    if lp.status == "infeasible":
        return infeasible()
    stats["lp_bound"] = lp.bound + prog.fixed_cost
    report.floor = lp.bound + prog.fixed_cost
    if np.all(np.minimum(np.abs(lp.x), np.abs(lp.x - 1.0)) < 1e-7):
        chosen = np.nonzero(lp.x > 0.5)[0]
        if _is_cover(prog, chosen):  # an integral LP optimum is the IP optimum
            report.solution(float(prog.cost[chosen].sum()), lp.bound)
            stats["kept_columns"] = int(len(chosen))
            return finish("optimal", chosen, lp.bound + prog.fixed_cost)

    return _highs_search(prog, lp, hinted, report, stats, remaining, finish, stopped, infeasible, cancel, workers)


def _proof_threads(workers: int) -> int:
    """HiGHS calls for the proof at once: ``workers`` while the machine has a core to spare.

    Two halves at once (mip.prove_halves) cost more work in all than one call and win only
    with a second core free. bench_matching_large, back to back: at load average 1.2-1.3
    (this process's own thread is one of it) pants + leggings 50 + 50 took 24.2 s against
    29.9 s, skirt + leggings 15.9 s against 16.0 s; with the cores busy (load 5-6 on 2
    cores) the pants proof alone took 34.2 s against 25.2 s. Hence two only below
    ``cores - 0.5``.
    """
    cores = os.cpu_count() or 1
    if workers < 2 or cores < 2 or os.getloadavg()[0] >= cores - 0.5:
        return 1
    return min(workers, 2)


def _first_incumbent(prog: Program, lp, hinted: np.ndarray) -> Optional[np.ndarray]:
    """Column indices of a quick cover, or None: the hinted previous solution when still a
    cover, else the better of the LP greedy repairing it and the plain LP greedy."""
    if hinted.any() and _is_cover(prog, np.nonzero(hinted)[0]):
        return np.nonzero(hinted)[0]
    best = greedy_incumbent(prog, lp, np.nonzero(hinted)[0] if hinted.any() else None)
    if hinted.any():
        plain = greedy_incumbent(prog, lp)
        if plain is not None and (best is None or prog.cost[plain].sum() < prog.cost[best].sum()):
            best = plain
    return best


def _enumerate(prog: Program, lp, best: Optional[np.ndarray], report: Reporter, stats: dict, remaining,
               cancel) -> EnumerationResult:
    """The exact partition enumeration (enumeration.py) on a share of the time left.

    Measured on the real designs (30 patches, 300 x 300 candidates) it proves the optimum
    in 0.2-2 s after the LP where HiGHS had no proof in 30 s; on the synthetic instances
    (random distances, a wider gap) it runs out, and HiGHS goes on with its bound.
    """
    t_en = time.perf_counter()

    def on_better(chosen: np.ndarray, cost: float) -> None:
        report.solution(cost, -np.inf)

    def on_bound(bound: float) -> None:
        report.floor = max(report.floor, bound + prog.fixed_cost)

    report.progress(None, "enumerating partitions for the proof")
    en = enumeration.search(prog, lp, best, t_en + ENUMERATION_SHARE * max(0.0, remaining()), cancel,
                            on_better, on_bound, node_limit=enumeration.NODE_LIMIT, beat=report.beat)
    stats["enumeration"] = {"status": en.status, "levels": en.levels, "nodes": en.nodes,
                            "s": time.perf_counter() - t_en}
    return en


def _highs_search(prog: Program, lp, hinted: np.ndarray, report: Reporter, stats: dict, remaining, finish, stopped,
                  infeasible, cancel, workers: int = 2) -> MatchingResult:
    """Phases 3-4: the partition enumeration (enumeration.py); where it does not finish,
    HiGHS (see mip.py): restricted MIPs for the incumbent, then fixing and the proof in
    the segment formulation. Every "optimal" is a proof (to 1e-6)."""
    q, r = prog.n_columns, prog.rows.shape[0]
    best = _first_incumbent(prog, lp, hinted)
    if best is not None:
        report.solution(float(prog.cost[best].sum()), -np.inf)
    en = _enumerate(prog, lp, best, report, stats, remaining, cancel)
    if en.status == "optimal":
        stats["incumbent_s"] = stats["proof_s"] = time.perf_counter() - report.t0
        return finish("optimal", en.chosen, float(prog.cost[en.chosen].sum()) + prog.fixed_cost)
    if en.status == "infeasible":
        return infeasible()
    best = en.chosen
    if en.status == "cancelled":
        return stopped(best, report.floor)
    # HEURISTIC incumbent for HiGHS: an LP dive (~0.5 s; on the synthetic instances it
    # halves the cost of the greedy's cover, and every restricted program below then
    # holds a cover).
    dive = lp_dive(prog, lp, time.perf_counter() + min(DIVE_S, 0.5 * max(0.0, remaining())), cancel, report.beat)
    if dive is not None and (best is None or prog.cost[dive].sum() < prog.cost[best].sum() - 1e-12):
        best = dive
        report.solution(float(prog.cost[best].sum()), -np.inf)
    form = segment_form(prog.pair_a, prog.pair_b, len(prog.free_a))  # HiGHS branches on segments
    order = np.argsort(lp.reduced, kind="stable")
    support = np.nonzero((lp.x > 1e-9) | hinted)[0]
    size = min(q, max(RESTRICTION_START, 10 * r))
    tol = RC_TOL * (1 + r)

    def threshold_of(ub: float) -> float:
        return ub - lp.bound + tol

    # Restricted programs on the columns of smallest reduced cost, growing while each
    # is solved quickly and fixing would still keep many more columns than it has.
    slice_s = RESTRICTION_SLICE_S
    while True:
        if cancel is not None and cancel.is_set() or remaining() <= 0.05:
            return stopped(best, report.floor)
        sub = np.union1d(order[:size], support if best is None else np.union1d(support, best))
        start = None if best is None else np.searchsorted(sub, best)

        def shown(primal: float, dual: float) -> None:  # a restricted program's bound is not global
            report.proving(min(primal, np.inf if best is None else float(prog.cost[best].sum())), -np.inf)

        res = solve_mip(prog.cost[sub], prog.rows[:, sub], min(remaining(), slice_s), None, cancel,
                        start=start, on_progress=shown, form=form.subset(sub))
        improved = res.chosen is not None and (best is None or res.objective < prog.cost[best].sum() - 1e-12)
        if improved:  # (also when cancelled: HiGHS's best cover so far)
            best = sub[res.chosen]
            report.solution(float(res.objective), -np.inf)
        if res.status == "cancelled":
            return stopped(best, report.floor)
        if best is None:
            if size >= q:
                return infeasible() if res.status == "infeasible" else stopped(None, None)
            size = min(q, size * 2)
            continue
        ub = float(prog.cost[best].sum())
        first_out = float(lp.reduced[order[size]]) if size < q else np.inf
        if res.status == "optimal" and threshold_of(ub) < first_out:
            stats["kept_columns"] = int(np.count_nonzero(lp.reduced <= threshold_of(ub)))
            stats["incumbent_s"] = stats["proof_s"] = time.perf_counter() - report.t0
            return finish("optimal", best, ub + prog.fixed_cost)
        n_keep = int(np.count_nonzero(lp.reduced <= threshold_of(ub)))
        if res.status != "optimal" and n_keep > LONG_SLICE_COLUMNS and remaining() > 3 * slice_s:
            # Out of time with a cover that leaves too many columns to prove: a longer
            # slice, HiGHS starting from the cover it had, and once more columns when it
            # found nothing better. (Pants + leggings at 50 + 50
            # under load: the enumeration's cover, 24% above the optimum, kept 89,779 of
            # 90,000 columns, the restricted program of 1,009 held no other cover, and
            # the whole program's proof found nothing in the rest of the 60 s. Restricted
            # to 2,000 columns HiGHS finds a cover 0.01% above the optimum in 15-25 s on
            # the loaded machine; to 4,000, none in 60 s; doubling the columns with the
            # slices found nothing in 200 s.)
            slice_s *= 2
            if not improved and size < 20 * r:
                size = min(q, size * 2)
            continue
        if res.status != "optimal" or n_keep <= 5 * size or size >= q:
            break
        size = min(q, size * 2)
    stats["incumbent_s"] = time.perf_counter() - report.t0

    keep = np.union1d(np.nonzero(lp.reduced <= threshold_of(ub))[0], best)
    stats["kept_columns"] = int(len(keep))
    report.progress(None, f"{len(keep)} of {q} columns can still improve; proving optimality")
    pos = np.searchsorted(keep, best)

    def on_better(chosen, obj):
        report.solution(float(obj), -np.inf)

    def on_bound(b):
        if np.isfinite(b):
            report.floor = max(report.floor, b + prog.fixed_cost)

    status, chosen, bound = prove(prog.cost[keep], prog.rows[:, keep], pos, report.t0 + report.time_limit,
                                  on_better, on_bound, cancel, on_progress=report.proving, form=form.subset(keep),
                                  threads=_proof_threads(workers))
    best = keep[chosen]
    stats["proof_s"] = time.perf_counter() - report.t0
    ub = float(prog.cost[best].sum())
    if status == "optimal":
        return finish("optimal", best, ub + prog.fixed_cost)
    return stopped(best, report.floor)

"""Exact proof of the matching program with HiGHS branch and cut (scipy.optimize.milp).

Measured on the real instances (design files after decompose, 300 x 300 candidates),
HiGHS's MIP is far stronger than CP-SAT on this set-partitioning program, both for
finding good covers and for closing the gap, once reduced-cost fixing has shrunk it.

solve.py runs this only where the partition enumeration (enumeration.py, which proves the
real designs in seconds) ran out of its share of the time; its bound and any cover it
found carry over.

Flow (every step exact; tolerances: HiGHS mip_rel_gap = 0, absolute gap 1e-6):
1. restricted MIPs on the columns of smallest LP reduced cost (500, 1000, ...): each
   optimum is an incumbent UB; if the restricted program holds every column with reduced
   cost <= UB - LB, its optimum is the global one;
2. otherwise the columns with reduced cost > UB - LB are dropped and the rest is split
   by the number of pairs k: LP(k) (the LP with sum x = k) is a bound for covers of k
   pairs, so a k with LP(k) >= UB is pruned, and within k a column is also dropped when
   its LP(k) reduced cost exceeds UB - LP(k); each surviving k is solved with HiGHS (the
   cheapest LP(k) first; for k other than the incumbent's, with the cutoff cost <= UB),
   a better cover lowering UB for the next ones.

scipy's milp cannot be interrupted: on Linux it runs in a forked child process that is
killed on cancel or when it overruns its time limit; elsewhere in a worker thread (it
releases the GIL), the caller returning at once and the thread finishing on its own time
limit (doubling slices bound that).
"""

from __future__ import annotations

import multiprocessing
import sys
import threading
import time
from dataclasses import dataclass
from typing import Callable, List, Optional, Tuple

import numpy as np
from scipy import sparse
from scipy.optimize import Bounds, LinearConstraint, linprog, milp

POLL_S = 0.05
ABS_TOL = 1e-6  # HiGHS's absolute MIP gap: "optimal" means within this of the optimum
OVERRUN_S = 0.5  # a HiGHS call that overruns its time limit by this much is abandoned
# On Linux each HiGHS call runs in a forked child process, killed on cancel or overrun
# (scipy's milp cannot be interrupted; an abandoned thread would keep a core busy until
# its own time limit, which HiGHS overruns under load). Elsewhere: a thread.
USE_PROCESS = sys.platform.startswith("linux")
FIRST_PROOF_SLICE_S = 4.0  # first time slice of a proof (see prove: what comes after it)
SPLIT_MAX_COLUMNS = 30_000  # larger programs are proved whole (their count LPs are slow)
SPLIT_LP_S = 2.0  # time limit of each LP of the split


@dataclass
class MipResult:
    status: str  # optimal / feasible / infeasible / unknown / cancelled
    chosen: Optional[np.ndarray]  # column indices into the columns passed
    objective: Optional[float]
    bound: float  # lower bound (valid when status is not cancelled)


class _Res:
    """What the caller reads of scipy's OptimizeResult (picklable, small)."""

    def __init__(self, r):
        self.status, self.x, self.fun = r.status, r.x, r.fun
        self.mip_dual_bound = r.get("mip_dual_bound")


def _milp(args) -> _Res:
    c, A, lo, hi, limit = args
    return _Res(milp(c, constraints=LinearConstraint(A, lo, hi), integrality=np.ones(len(c)), bounds=Bounds(0, 1),
                     options={"time_limit": limit, "mip_rel_gap": 0.0}))


def _in_thread(args, cancel, deadline):
    out = {}

    def run():
        try:
            out["res"] = _milp(args)
        except Exception as exc:  # re-raised in the caller's thread
            out["error"] = exc

    worker = threading.Thread(target=run, daemon=True)
    worker.start()
    while worker.is_alive():
        worker.join(POLL_S)
        if cancel is not None and cancel.is_set():
            return MipResult("cancelled", None, None, -np.inf)
        if time.perf_counter() > deadline:
            return MipResult("unknown", None, None, -np.inf)
    if "error" in out:
        raise out["error"]
    return out["res"]


def _child(conn, args):
    try:
        conn.send(("ok", _milp(args)))
    except Exception as exc:
        conn.send(("error", repr(exc)))
    finally:
        conn.close()


def _in_process(args, cancel, deadline):
    """HiGHS in a forked child: killed (its CPU freed at once) on cancel or overrun."""
    ctx = multiprocessing.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(child, args), daemon=True)
    proc.start()
    child.close()
    try:
        while True:
            if parent.poll(POLL_S):
                try:
                    kind, payload = parent.recv()
                except EOFError:
                    return MipResult("unknown", None, None, -np.inf)
                if kind == "error":
                    raise RuntimeError(f"HiGHS failed on the matching program: {payload}")
                return payload
            if cancel is not None and cancel.is_set():
                return MipResult("cancelled", None, None, -np.inf)
            if time.perf_counter() > deadline or not proc.is_alive() and not parent.poll(0):
                return MipResult("unknown", None, None, -np.inf)
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join(1.0)
        parent.close()


def solve_mip(cost: np.ndarray, rows: sparse.spmatrix, time_limit: float, count: Optional[int] = None,
              cancel=None, cutoff: Optional[float] = None) -> MipResult:
    """min cost . x, rows x = 1 (and sum x = count), x binary, with HiGHS in a thread.

    cutoff: only covers with cost . x <= cutoff (one more row); "infeasible" then means
    no cover that cheap exists, and the bound returned is min(bound, cutoff).

    Returns "cancelled" at once on cancel, and "unknown" when HiGHS overruns its time
    limit by more than OVERRUN_S (under load its clock checks are coarse); in both cases
    the thread is left to finish on its own time limit.
    """
    deadline = time.perf_counter() + max(0.05, float(time_limit)) + OVERRUN_S
    q = len(cost)
    if q == 0:
        ok = rows.shape[0] == 0 and not count
        return MipResult("optimal" if ok else "infeasible", np.zeros(0, np.int64) if ok else None,
                         0.0 if ok else None, 0.0 if ok else np.inf)
    A = sparse.csr_matrix(rows)
    lo = hi = np.ones(A.shape[0])
    if count is not None:
        A = sparse.vstack([A, sparse.csr_matrix(np.ones((1, q)))], format="csr")
        lo = hi = np.concatenate([np.ones(rows.shape[0]), [float(count)]])
    if cutoff is not None:
        A = sparse.vstack([A, sparse.csr_matrix(np.asarray(cost, float)[None, :])], format="csr")
        lo, hi = np.concatenate([lo, [-np.inf]]), np.concatenate([hi, [float(cutoff)]])
    args = (np.asarray(cost, float), A, lo, hi, max(0.05, float(time_limit)))
    res = (_in_process if USE_PROCESS else _in_thread)(args, cancel, deadline)
    if isinstance(res, MipResult):  # cancelled or overrun
        return res
    bound = getattr(res, "mip_dual_bound", None)
    bound = float(bound) if bound is not None and np.isfinite(bound) else -np.inf
    if res.status == 2:
        return MipResult("infeasible", None, None, np.inf if cutoff is None else float(cutoff))
    if res.x is None:
        return MipResult("unknown", None, None, bound)
    chosen = np.nonzero(res.x > 0.5)[0]
    obj = float(np.asarray(cost)[chosen].sum())
    if res.status == 0:
        return MipResult("optimal", chosen, obj, obj)
    return MipResult("feasible", chosen, obj, min(bound, obj))


def count_lp(cost: np.ndarray, rows: sparse.spmatrix, k: int,
             time_limit: float = np.inf) -> Tuple[float, Optional[np.ndarray]]:
    """LP(k): (optimum, reduced costs) of the cover LP with sum x = k; (inf, None) if
    infeasible; (nan, None) when out of time."""
    q = len(cost)
    A = sparse.vstack([sparse.csr_matrix(rows), sparse.csr_matrix(np.ones((1, q)))], format="csc")
    res = linprog(cost, A_eq=A, b_eq=np.concatenate([np.ones(rows.shape[0]), [float(k)]]), bounds=(0, None),
                  method="highs-ds", options={"time_limit": max(0.05, float(time_limit))})
    if res.status == 1:
        return np.nan, None
    if res.status != 0:
        return np.inf, None
    return float(res.fun), cost - A.T @ res.eqlin.marginals


def count_range(cost: np.ndarray, rows: sparse.spmatrix, time_limit: float = np.inf) -> Optional[Tuple[int, int]]:
    """(kmin, kmax): the integer pair counts the cover LP allows (covers have one of
    them); (1, 0) when the LP is infeasible, None when out of time."""
    q = len(cost)
    out = []
    for sign in (1.0, -1.0):
        res = linprog(np.full(q, sign), A_eq=rows, b_eq=np.ones(rows.shape[0]), bounds=(0, None), method="highs-ds",
                      options={"time_limit": max(0.05, float(time_limit))})
        if res.status == 1:
            return None
        if res.status != 0:
            return 1, 0
        out.append(sign * res.fun)
    return int(np.ceil(out[0] - 1e-6)), int(np.floor(out[1] + 1e-6))


@dataclass
class Part:
    """The covers with ``k`` pairs: their LP bound and the columns that can still improve."""

    k: Optional[int]  # None: the whole program, not split
    lp: float
    reduced: np.ndarray  # LP(k) reduced costs over the kept columns
    bound: float  # best known lower bound for covers of k pairs


def prove(cost: np.ndarray, rows: sparse.spmatrix, best: np.ndarray, deadline: float,
          on_better: Callable[[np.ndarray, float], None], on_bound: Callable[[float], None], cancel=None,
          first_slice: float = FIRST_PROOF_SLICE_S) -> Tuple[str, np.ndarray, float]:
    """Prove ``best`` (columns into ``cost``) optimal or improve it, split by pair count.

    cost, rows: the columns left after reduced-cost fixing (they must hold every cover
    better than ``best``). Returns (status "optimal" / "feasible" / "cancelled", best,
    lower bound).
    """
    rows = sparse.csr_matrix(rows)
    ub = float(cost[best].sum())
    rc_tol = 1e-5 * (1 + rows.shape[0])  # LP tolerances on the reduced costs, as in solve.py
    q = len(cost)
    whole = [Part(None, -np.inf, np.full(q, -np.inf), -np.inf)]  # no split: every column, no count row
    rng = count_range(cost, rows, min(SPLIT_LP_S, deadline - time.perf_counter())) if q <= SPLIT_MAX_COLUMNS else None
    parts: List[Part] = [] if rng is not None else whole
    for k in range(rng[0], rng[1] + 1) if rng is not None else ():
        if cancel is not None and cancel.is_set():
            return "cancelled", best, -np.inf
        v, rc = count_lp(cost, rows, k, min(SPLIT_LP_S, deadline - time.perf_counter()))
        if np.isnan(v):  # out of time: prove without the split
            parts = whole
            break
        if rc is not None and v < ub - ABS_TOL:
            parts.append(Part(k, v, rc, v))
    parts.sort(key=lambda p: p.lp)

    def floor() -> float:
        return min([p.bound for p in parts] + [ub])

    on_bound(floor())
    slice_s = first_slice
    while parts:
        if cancel is not None and cancel.is_set():
            return "cancelled", best, floor()
        left = deadline - time.perf_counter()
        if left <= 0.05:
            return "feasible", best, floor()
        part = parts[0]
        if part.bound >= ub - ABS_TOL:
            parts.pop(0)
            continue
        cols = np.nonzero(part.reduced <= ub - part.lp + rc_tol)[0]
        # A pair count other than the incumbent's rarely holds a better cover: asking
        # HiGHS for one below UB (a cutoff row) proves that much faster (measured 0.4 s
        # vs 2.5 s); at the incumbent's count the plain program is faster (3.9 s vs 10 s).
        cut = None if part.k is None or part.k == len(best) else ub - ABS_TOL
        res = solve_mip(cost[cols], rows[:, cols], min(left, slice_s), part.k, cancel, cut)
        if res.status == "cancelled":
            return "cancelled", best, floor()
        if res.chosen is not None and res.objective < ub - 1e-12:
            best, ub = cols[res.chosen], res.objective
            on_better(best, ub)
        if res.status in ("optimal", "infeasible"):
            parts.pop(0)
        else:
            part.bound = max(part.bound, min(res.bound, ub))
            # Out of time on this part: it gets the rest of the time in one call. Restarting
            # it with doubled slices threw away HiGHS's search tree each time: on pants +
            # leggings at 50 + 50 patches the doubled slices never proved the optimum in
            # 300 s and at the default 60 s kept a cover 3% above it (24% with another job
            # on the machine), where one call per part comes within 0.001% in 60 s and
            # proves it in 142 s (bench/bench_matching_large.py). The parts are taken most
            # promising (lowest bound) first, so the time goes where a better cover is
            # likeliest.
            slice_s = np.inf
        parts = [p for p in parts if p.bound < ub - ABS_TOL]
        parts.sort(key=lambda p: p.bound)
        on_bound(floor())
    return "optimal", best, ub

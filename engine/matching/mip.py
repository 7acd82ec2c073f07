"""Exact proof of the matching program with HiGHS branch and cut (scipy.optimize.milp).

Measured on the real instances (design files after decompose, 300 x 300 candidates),
HiGHS's MIP is far stronger than CP-SAT on this set-partitioning program, both for
finding good covers and for closing the gap, once reduced-cost fixing has shrunk it.

Flow (every step exact; tolerances: HiGHS mip_rel_gap = 0, absolute gap 1e-6):
1. restricted MIPs on the columns of smallest LP reduced cost (500, 1000, ...): each
   optimum is an incumbent UB; if the restricted program holds every column with reduced
   cost <= UB - LB, its optimum is the global one;
2. otherwise the columns with reduced cost > UB - LB are dropped and the rest is split
   by the number of pairs k: LP(k) (the LP with sum x = k) is a bound for covers of k
   pairs, so a k with LP(k) >= UB is pruned, and within k a column is also dropped when
   its LP(k) reduced cost exceeds UB - LP(k); each surviving k is solved with HiGHS (the
   cheapest LP(k) first), a better cover lowering UB for the next ones.

scipy's milp cannot be interrupted, but it releases the GIL: it runs in a worker thread
and the caller returns at once on cancel; its time limit (doubling slices) bounds how
long an abandoned thread keeps computing.
"""

from __future__ import annotations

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
FIRST_PROOF_SLICE_S = 4.0  # first time slice of a proof; doubled after each unfinished one


@dataclass
class MipResult:
    status: str  # optimal / feasible / infeasible / unknown / cancelled
    chosen: Optional[np.ndarray]  # column indices into the columns passed
    objective: Optional[float]
    bound: float  # lower bound (valid when status is not cancelled)


def solve_mip(cost: np.ndarray, rows: sparse.spmatrix, time_limit: float, count: Optional[int] = None,
              cancel=None) -> MipResult:
    """min cost . x, rows x = 1 (and sum x = count), x binary, with HiGHS in a thread.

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
    out = {}

    def run():
        try:
            out["res"] = milp(np.asarray(cost, float), constraints=LinearConstraint(A, lo, hi),
                              integrality=np.ones(q), bounds=Bounds(0, 1),
                              options={"time_limit": max(0.05, float(time_limit)), "mip_rel_gap": 0.0})
        except Exception as exc:  # reported in the caller's thread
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
    res = out["res"]
    bound = getattr(res, "mip_dual_bound", None)
    bound = float(bound) if bound is not None and np.isfinite(bound) else -np.inf
    if res.status == 2:
        return MipResult("infeasible", None, None, np.inf)
    if res.x is None:
        return MipResult("unknown", None, None, bound)
    chosen = np.nonzero(res.x > 0.5)[0]
    obj = float(np.asarray(cost)[chosen].sum())
    if res.status == 0:
        return MipResult("optimal", chosen, obj, obj)
    return MipResult("feasible", chosen, obj, min(bound, obj))


def count_lp(cost: np.ndarray, rows: sparse.spmatrix, k: int) -> Tuple[float, Optional[np.ndarray]]:
    """LP(k): (optimum, reduced costs) of the cover LP with sum x = k; (inf, None) if infeasible."""
    q = len(cost)
    A = sparse.vstack([sparse.csr_matrix(rows), sparse.csr_matrix(np.ones((1, q)))], format="csc")
    res = linprog(cost, A_eq=A, b_eq=np.concatenate([np.ones(rows.shape[0]), [float(k)]]), bounds=(0, None),
                  method="highs-ds")
    if res.status != 0:
        return np.inf, None
    return float(res.fun), cost - A.T @ res.eqlin.marginals


def count_range(cost: np.ndarray, rows: sparse.spmatrix) -> Tuple[int, int]:
    """(kmin, kmax): the integer pair counts the cover LP allows (covers have one of them)."""
    q = len(cost)
    out = []
    for sign in (1.0, -1.0):
        res = linprog(np.full(q, sign), A_eq=rows, b_eq=np.ones(rows.shape[0]), bounds=(0, None), method="highs-ds")
        if res.status != 0:
            return 1, 0
        out.append(sign * res.fun)
    return int(np.ceil(out[0] - 1e-6)), int(np.floor(out[1] + 1e-6))


@dataclass
class Part:
    """The covers with ``k`` pairs: their LP bound and the columns that can still improve."""

    k: int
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
    kmin, kmax = count_range(cost, rows)
    parts: List[Part] = []
    for k in range(kmin, kmax + 1):
        if cancel is not None and cancel.is_set():
            return "cancelled", best, -np.inf
        if time.perf_counter() > deadline:
            return "feasible", best, -np.inf  # not every k bounded yet: the caller keeps the LP bound
        v, rc = count_lp(cost, rows, k)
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
        cols = np.nonzero(part.reduced <= ub - part.lp + ABS_TOL)[0]
        res = solve_mip(cost[cols], rows[:, cols], min(left, slice_s), part.k, cancel)
        if res.status == "cancelled":
            return "cancelled", best, floor()
        if res.chosen is not None and res.objective < ub - 1e-12:
            best, ub = cols[res.chosen], res.objective
            on_better(best, ub)
        if res.status in ("optimal", "infeasible"):
            parts.pop(0)
        else:
            part.bound = max(part.bound, min(res.bound, ub))
            slice_s *= 2.0  # restart with more time: the abandoned work is at most half
        parts = [p for p in parts if p.bound < ub - ABS_TOL]
        parts.sort(key=lambda p: p.bound)
        on_bound(floor())
    return "optimal", best, ub

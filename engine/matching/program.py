"""The matching integer program of paper Section 4.2.2, built and solved with CP-SAT.

The paper's program has binaries x_i^A, x_j^B, m_ij with an exact cover of each garment's
patches by the selected segments (eq. 4), sum_j m_ij = x_i^A and sum_i m_ij = x_j^B
(eq. 5), minimising sum D_ij m_ij (eq. 6). Substituting x by eq. 5 gives the same
optimum with the pair variables only: one column per allowed pair (i, j), and one
exact-cover row per patch of either garment (the pair covers the patches of its A
segment and of its B segment). That is the production formulation; the tests check it
against the paper's as written (tests/matching_oracles.py).

Exact reduction (on by default): the LP relaxation (HiGHS) gives a lower bound LB and
reduced costs rc >= 0 with cost(x) = LB + sum rc_q x_q for every cover x. With any
feasible incumbent of cost UB, a column with rc_q > UB - LB cannot be in a solution
better than UB, so it is dropped; the optimum of what is left is the global optimum.
The incumbent comes from solve.py's heuristics (previous solution, LP greedy, LP dive,
the partition enumeration, restricted HiGHS MIPs on the columns of smallest reduced cost).

Decisions: accepted and locked pairs are fixed; their patches leave the cover rows and
every column touching them (or re-using their segments) is dropped; rejected pairs are
dropped. Everything else is exact.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from ortools.sat.python import cp_model
from scipy import sparse
from scipy.optimize import linprog

from ..model import REJECTED, Segment
from ..progress import CancelFlag, ProgressFn, no_progress
from .decisions import fixed_pairs

# CP-SAT needs integer costs: D is scaled and rounded (1e-6 resolution).
COST_SCALE = 1_000_000
POLL_S = 0.05  # how often the watchdog looks at the cancel flag
BEAT_S = 1.0  # Reporter.beat: the longest silence of the searches that call it


@dataclass
class Program:
    """The pair-column program left after the designer's decisions.

    pair_a, pair_b: (q,) segment index of each column; cost: (q,) D of each column;
    rows: (r, q) sparse 0/1 exact-cover matrix, rows = free patches of A then of B;
    free_a, free_b: the patch ids of the rows; fixed: the decided pairs (always kept).
    """

    pair_a: np.ndarray
    pair_b: np.ndarray
    cost: np.ndarray
    rows: sparse.csr_matrix
    free_a: np.ndarray
    free_b: np.ndarray
    fixed: List[Tuple[int, int]]
    fixed_cost: float
    uncovered_a: List[int]
    uncovered_b: List[int]

    @property
    def n_columns(self) -> int:
        return int(len(self.cost))


def incidence(segments: Sequence[Segment], n_patches: int) -> sparse.csr_matrix:
    """(n_segments, n_patches) 0/1: segment s contains patch p."""
    r, c = [], []
    for k, s in enumerate(segments):
        for p in set(int(x) for x in s.patches):
            if not 0 <= p < n_patches:
                raise ValueError(f"segment {s.id} of garment {s.garment} names patch {p}, "
                                 f"outside 0..{n_patches - 1}")
            r.append(k)
            c.append(p)
    return sparse.csr_matrix((np.ones(len(r)), (r, c)), shape=(len(segments), n_patches))


def build_program(segments_a: Sequence[Segment], segments_b: Sequence[Segment], n_patches_a: int,
                  n_patches_b: int, D: np.ndarray, decisions: Optional[Dict[Tuple[int, int], str]] = None) -> Program:
    """The pair-column program (see module doc); D: (na, nb), non-finite = not allowed."""
    decisions = decisions or {}
    D = np.asarray(D, dtype=float)
    na, nb = len(segments_a), len(segments_b)
    if D.shape != (na, nb):
        raise ValueError(f"distance matrix is {D.shape}, expected ({na}, {nb})")
    IA, IB = incidence(segments_a, n_patches_a), incidence(segments_b, n_patches_b)
    fixed = fixed_pairs(decisions)
    taken_a = np.zeros(n_patches_a, bool)
    taken_b = np.zeros(n_patches_b, bool)
    for a, b in fixed:
        taken_a[list(segments_a[a].patches)] = True
        taken_b[list(segments_b[b].patches)] = True
    # A segment is still in play if it avoids every patch the fixed pairs took.
    ok_a = np.asarray(IA[:, taken_a].sum(axis=1)).ravel() == 0
    ok_b = np.asarray(IB[:, taken_b].sum(axis=1)).ravel() == 0
    allowed = ok_a[:, None] & ok_b[None, :] & np.isfinite(D)
    for (a, b), s in decisions.items():
        if s == REJECTED:
            allowed[a, b] = False
    pa, pb = np.nonzero(allowed)
    free_a = np.nonzero(~taken_a)[0]
    free_b = np.nonzero(~taken_b)[0]
    # Column q covers the free patches of segment pa[q] (rows 0..) and of pb[q] (rows after).
    ca = IA[:, free_a][pa]
    cb = IB[:, free_b][pb]
    rows = sparse.hstack([ca, cb], format="csr").T.tocsr()
    cover = np.asarray(rows.sum(axis=1)).ravel()
    uncovered_a = [int(p) for p, c in zip(free_a, cover[:len(free_a)]) if c == 0]
    uncovered_b = [int(p) for p, c in zip(free_b, cover[len(free_a):]) if c == 0]
    fixed_cost = float(sum(D[a, b] for a, b in fixed))
    return Program(pa.astype(np.int64), pb.astype(np.int64), D[pa, pb], rows, free_a, free_b, fixed, fixed_cost,
                   uncovered_a, uncovered_b)


# ---------------------------------------------------------------- LP relaxation
@dataclass
class Relaxation:
    status: str  # "optimal", "infeasible" or "cancelled"
    bound: float  # LP optimum (without the fixed pairs' cost)
    reduced: np.ndarray  # (q,) reduced costs, >= 0 up to tolerance
    x: np.ndarray  # (q,) LP solution
    # Sum of the row duals y behind ``reduced`` (= cost - rows^T y): every cover x costs
    # exactly dual + reduced . x, which enumeration.py prunes on. nan when not solved.
    dual: float = float("nan")


def _lp(cost, rows):
    res = linprog(cost, A_eq=rows, b_eq=np.ones(rows.shape[0]), bounds=(0, None), method="highs-ds")
    return res


def relax(prog: Program, start: int = 40, cancel: Optional[CancelFlag] = None) -> Relaxation:
    """LP relaxation of the cover program (HiGHS) by column generation.

    x <= 1 is implied by the cover rows. The LP is solved on a subset of columns (the
    ``start`` cheapest per row) plus one expensive slack per row that keeps it feasible;
    columns with negative reduced cost under its duals are added until there are none,
    which makes it the full LP's optimum. A slack left in use means the full LP is
    infeasible (confirmed on the full LP).
    """
    q, r = prog.n_columns, prog.rows.shape[0]
    if r == 0:
        return Relaxation("optimal", 0.0, prog.cost.copy(), np.zeros(q), 0.0)
    big = 10.0 * (float(np.abs(prog.cost).max(initial=1.0)) * r + 1.0)
    cols_of_row = prog.rows.tocsr()
    pick = set()
    for k in range(r):
        cols = cols_of_row.indices[cols_of_row.indptr[k]:cols_of_row.indptr[k + 1]]
        if len(cols):
            pick.update(cols[np.argsort(prog.cost[cols], kind="stable")[:start]].tolist())
    sub = np.array(sorted(pick), dtype=np.int64)
    rows_t = prog.rows.T.tocsr()
    slack = sparse.identity(r, format="csr")
    for _ in range(200):
        if cancel is not None and cancel.is_set():
            return Relaxation("cancelled", -np.inf, np.zeros(q), np.zeros(q))
        A = sparse.hstack([prog.rows[:, sub], slack], format="csc")
        res = _lp(np.concatenate([prog.cost[sub], np.full(r, big)]), A)
        if res.status != 0:
            break
        y = res.eqlin.marginals
        rc = prog.cost - rows_t @ y
        add = np.setdiff1d(np.nonzero(rc < -1e-9)[0], sub)
        if len(add) == 0:
            if np.any(res.x[len(sub):] > 1e-9):
                break  # slack in use: let the full LP decide
            x = np.zeros(q)
            x[sub] = res.x[:len(sub)]
            return Relaxation("optimal", float(prog.cost @ x), rc, x, float(np.sum(y)))
        # Add the most negative ones first, a bounded number per round.
        add = add[np.argsort(rc[add])[:max(200, 4 * r)]]
        sub = np.union1d(sub, add)
    res = _lp(prog.cost, prog.rows)
    if res.status != 0:
        return Relaxation("infeasible", np.inf, np.zeros(q), np.zeros(q))
    y = res.eqlin.marginals
    return Relaxation("optimal", float(res.fun), prog.cost - prog.rows.T @ y, res.x, float(np.sum(y)))


# ---------------------------------------------------------------- CP-SAT
class _Watch(cp_model.CpSolverSolutionCallback):
    """Records each better solution, reports it, and stops the search on cancel."""

    def __init__(self, report: "Reporter", cancel, trust_bound: bool):
        super().__init__()
        self.report, self.cancel, self.trust_bound = report, cancel, trust_bound

    def on_solution_callback(self) -> None:
        self.report.solution(self.ObjectiveValue() / COST_SCALE,
                             self.BestObjectiveBound() / COST_SCALE if self.trust_bound else -np.inf)
        if self.cancel is not None and self.cancel.is_set():
            self.StopSearch()


class Reporter:
    """History and progress messages for one solve_matching call.

    offset: cost of the fixed pairs (outside the model); floor: a valid global lower
    bound (the LP's), combined with the solver's bound when that bound is global.
    """

    def __init__(self, t0: float, offset: float, progress: ProgressFn, time_limit: float):
        self.t0, self.offset, self.progress, self.time_limit = t0, offset, progress, time_limit
        self.floor = -np.inf
        self.history: List[Tuple[float, float, float]] = []
        self.shown = t0  # when the last objective or "proving" line went out

    def solution(self, objective: float, bound: float) -> None:
        obj = objective + self.offset
        bound = min(max(bound + self.offset, self.floor), obj)
        t = time.perf_counter() - self.t0
        if self.history and obj >= self.history[-1][1] - 1e-9 * max(1.0, abs(obj)):
            return
        self.history.append((t, obj, bound))
        self.shown = time.perf_counter()
        gap = _gap(obj, bound)
        self.progress(min(1.0, t / self.time_limit) if self.time_limit > 0 else None,
                      f"objective {obj:.4f}, bound {bound:.4f}, gap {100 * gap:.2f}%")

    def proving(self, objective: float, bound: float) -> None:
        """A progress line during a long proof: the incumbent (inf: none yet), the bound, the time."""
        if np.isfinite(bound):
            self.floor = max(self.floor, bound + self.offset)
        self.shown = time.perf_counter()
        t = self.shown - self.t0
        best = f"best {objective + self.offset:.4f}" if np.isfinite(objective) else "no cover yet"
        shown = self.floor if not np.isfinite(objective) else min(self.floor, objective + self.offset)
        self.progress(min(1.0, t / self.time_limit) if self.time_limit > 0 else None,
                      f"proving: {best}, bound {shown:.4f}, {t:.0f} s of {self.time_limit:.0f} s")


    def beat(self) -> None:
        """A "proving" line with the best cover so far, if nothing was said for BEAT_S: the
        heartbeat of the searches that do not report on their own (the enumeration, the LP dive)."""
        if time.perf_counter() - self.shown >= BEAT_S:
            best = self.history[-1][1] - self.offset if self.history else np.inf
            self.proving(best, -np.inf)


def _gap(obj: float, bound: float) -> float:
    return max(0.0, obj - bound) / max(abs(obj), 1e-9)


@dataclass
class _Solve:
    status: str  # optimal / feasible / infeasible / unknown
    chosen: Optional[np.ndarray]  # column indices (into the columns passed)
    objective: Optional[float]  # cost of chosen columns (unscaled, without offset)
    bound: float  # lower bound (unscaled, without offset)


def solve_cover(cost: np.ndarray, rows: sparse.csr_matrix, time_limit: float, workers: int = 2,
                hint: Optional[np.ndarray] = None, report: Optional[Reporter] = None, trust_bound: bool = True,
                cancel: Optional[CancelFlag] = None) -> _Solve:
    """min cost . x s.t. rows x = 1, x binary, with CP-SAT.

    cost: (q,); rows: (r, q); hint: (q,) bool, a previous solution (may be partial or
    infeasible). report: where each better solution goes; trust_bound: the solver's bound
    is a global one (false when the columns are a heuristic restriction).
    """
    started = time.perf_counter()
    q = len(cost)
    cancelled = _Solve("unknown", None, None, -np.inf)  # also: out of time while building
    model = cp_model.CpModel()
    x = []
    for lo in range(0, q, 5000):
        # Building a large model takes a while: stay responsive to cancel.
        if (cancel is not None and cancel.is_set()) or time.perf_counter() > started + time_limit:
            return cancelled
        x.extend(model.NewBoolVar(f"m{k}") for k in range(lo, min(q, lo + 5000)))
    rows = rows.tocsr()
    for r in range(rows.shape[0]):
        cols = rows.indices[rows.indptr[r]:rows.indptr[r + 1]]
        if len(cols) == 0:
            return _Solve("infeasible", None, None, np.inf)
        model.AddExactlyOne([x[c] for c in cols])
    if (cancel is not None and cancel.is_set()) or time.perf_counter() > started + time_limit:
        return cancelled
    icost = np.rint(np.asarray(cost) * COST_SCALE).astype(np.int64)
    model.Minimize(cp_model.LinearExpr.WeightedSum(x, icost.tolist()))
    if hint is not None:
        for k in np.nonzero(hint)[0]:
            model.AddHint(x[k], 1)
    solver = cp_model.CpSolver()
    # The time limit counts from the call: building a large model is part of it.
    solver.parameters.max_time_in_seconds = max(0.01, float(time_limit) - (time.perf_counter() - started))
    solver.parameters.num_workers = max(1, int(workers))
    stop = threading.Event()
    deadline = started + float(time_limit)

    # A long search can go without new solutions, and CP-SAT's own clock starts after
    # the model is built: a thread stops it on cancel or at the caller's deadline.
    def poll():
        while not stop.wait(POLL_S):
            if (cancel is not None and cancel.is_set()) or time.perf_counter() > deadline:
                solver.StopSearch()
                return

    watchdog = threading.Thread(target=poll, daemon=True)
    watchdog.start()
    try:
        if report is not None or cancel is not None:
            code = solver.Solve(model, _Watch(report or Reporter(0.0, 0.0, no_progress, 0.0), cancel, trust_bound))
        else:
            code = solver.Solve(model)
    finally:
        stop.set()
        watchdog.join()
    if code in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        vals = np.array([solver.BooleanValue(v) for v in x], dtype=bool)
        chosen = np.nonzero(vals)[0]
        status = "optimal" if code == cp_model.OPTIMAL else "feasible"
        return _Solve(status, chosen, float(np.asarray(cost)[chosen].sum()),
                      solver.BestObjectiveBound() / COST_SCALE)
    if code == cp_model.INFEASIBLE:
        return _Solve("infeasible", None, None, np.inf)
    if code == cp_model.MODEL_INVALID:
        raise RuntimeError(f"CP-SAT rejected the matching model: {solver.ResponseStats()}")
    return _Solve("unknown", None, None, -np.inf)

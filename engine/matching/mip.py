"""Exact proof of the matching program with HiGHS branch and cut (highspy, in process).

Measured on the real instances (design files after decompose, 300 x 300 candidates),
HiGHS's MIP is far stronger than CP-SAT on this set-partitioning program, both for
finding good covers and for closing the gap, once reduced-cost fixing has shrunk it.

solve.py runs this only where the partition enumeration (enumeration.py, which proves the
real designs in seconds) ran out of its share of the time; its bound and any cover it
found carry over.

Flow (every step exact; tolerances: HiGHS mip_rel_gap = 0, absolute gap 1e-6). solve.py
hands HiGHS the segment formulation (segment_form.py: a binary per segment, the pairs
continuous), on which it proves the 50 + 50 patch programs that the pair formulation
(one binary per pair) did not prove in 60 s:
1. restricted MIPs on the columns of smallest LP reduced cost (500 or 10 a cover row, doubling;
   solve.py),
   each starting from the incumbent: each optimum is an incumbent UB; if the restricted
   program holds every column with reduced cost <= UB - LB, its optimum is the global one;
2. otherwise the columns with reduced cost > UB - LB are dropped and the rest is proved
   in one HiGHS call starting from the incumbent, or, with a core to spare, in two at
   once: the covers of at most the incumbent's pair count and those of more
   (prove_halves).
HiGHS runs through its own binding (highspy) in a thread of this process, the caller
watching it (solve_mip): HiGHS's callbacks give its incumbents (kept if the designer
cancels) and its bound, reported at least every PROGRESS_S ("proving: best ..., bound
..., 23 s of 60 s"); cancel and overrunning the time limit set HiGHS's user interrupt,
which it obeys at its next check, and the caller returns within STOP_WAIT_S either way.
A thread, not calls from the caller's: HiGHS does not call back inside presolve or a
sub-MIP heuristic (measured 5.5 s without a callback on a 10,000-column synthetic
program, 22 s under load on 90,000 columns), and the progress and cancel must not wait
for it. No child process: nothing is forked from the GUI's worker thread; the price is
that after a cancel HiGHS may compute on until that next check.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Callable, List, Optional, Tuple, Union

import numpy as np
from scipy import sparse

# ortools (CP-SAT, program.py) ships its own libhighs.so.1 (HiGHS 1.12.0): a process holds
# one library of that name, so highspy must be the same HiGHS release (pyproject pins it).
import highspy

from .segment_form import SegmentForm

POLL_S = 0.05  # the caller's look at cancel, the clock and HiGHS's bounds
PROGRESS_S = 1.0  # during a HiGHS call, its incumbent and bound are reported this often
STOP_WAIT_S = 1.0  # after a cancel, the caller waits this long for HiGHS to stop
OVERRUN_S = 0.5  # past its time limit by this much, HiGHS is asked to stop ...
OVERRUN_WAIT_S = 0.2  # ... and waited for this long (pants + leggings at 200 s ended 2 s late with 1 + 1 s)
ABS_TOL = 1e-6  # HiGHS's absolute MIP gap: "optimal" means within this of the optimum

# HiGHS options for the segment formulation, measured on the 50 + 50 programs (one HiGHS
# thread, CPU s): no strong branching before pseudocosts are trusted (the default's 8
# trials per binary spend most of the work there: the restricted pants program of 3,579
# columns 17.0 s -> 7.2 s, its proof from the optimum 71.6 s -> 39.2 s).
SEGMENT_OPTIONS = {"mip_pscost_minreliable": 0}
# ... and for a proof from a cover already near-optimal, none of the sub-MIP and
# reduced-cost heuristics (pants proof 39.2 s -> 26.2 s, of which they took 42,823 of
# 75,382 LP iterations); improvements still come from the branch and bound.
PROOF_OPTIONS = {"mip_heuristic_run_rins": False, "mip_heuristic_run_rens": False,
                 "mip_heuristic_run_root_reduced_cost": False, "mip_heuristic_run_feasibility_jump": False}

Count = Union[None, int, Tuple[int, int]]  # the number of pairs: any, exactly k, or lo..hi
ProgressHook = Callable[[float, float], None]  # (HiGHS's incumbent cost or inf, its lower bound)


@dataclass
class MipResult:
    status: str  # optimal / feasible / infeasible / unknown / cancelled
    chosen: Optional[np.ndarray]  # column indices into the columns passed (cancelled: the best found, if any)
    objective: Optional[float]
    bound: float  # lower bound (valid when status is not cancelled)


class _Watch:
    """What HiGHS's callbacks saw, for the caller's thread; ``stop`` asks HiGHS to stop.

    HiGHS calls back from its own thread at its interrupt checks (every few tenths of a
    second in the branch and bound, but not inside presolve or a sub-MIP heuristic:
    measured 5.5 s without one on a 10,000-column synthetic program), so the caller never
    waits on a callback to report progress or to return on cancel.
    """

    def __init__(self):
        self.stop = False
        self.primal, self.dual = np.inf, -np.inf
        self.x: Optional[np.ndarray] = None  # HiGHS's best solution so far
        self.lock = threading.Lock()

    def interrupt(self, event) -> None:
        out = event.data_out
        self.primal, self.dual = float(out.mip_primal_bound), float(out.mip_dual_bound)
        if self.stop:
            event.interrupt()

    def improving(self, event) -> None:
        x = np.array(event.data_out.mip_solution, dtype=float)
        with self.lock:
            self.x = x
            self.primal = float(event.data_out.objective_function_value)


def _model(cost: np.ndarray, rows: sparse.spmatrix, count: Count,
           form: Optional[SegmentForm] = None) -> highspy.Highs:
    """min cost . x, rows x = 1 (and the pair count), x binary, as a HiGHS model: one binary
    per pair column, or with ``form`` the segment formulation (segment_form.py)."""
    span = None if count is None else (count if isinstance(count, tuple) else (count, count))
    if form is not None:
        obj, A, lo, hi, integrality = form.arrays(cost, rows, span)
    else:
        q = len(cost)
        A = sparse.csr_matrix(rows)
        lo = hi = np.ones(A.shape[0])
        if span is not None:
            A = sparse.vstack([A, sparse.csr_matrix(np.ones((1, q)))], format="csr")
            lo, hi = np.concatenate([lo, [float(span[0])]]), np.concatenate([hi, [float(span[1])]])
        A = sparse.csc_matrix(A, dtype=np.float64)
        A.sort_indices()
        obj = np.asarray(cost, dtype=np.float64)
        integrality = np.full(q, int(highspy.HighsVarType.kInteger), dtype=np.int32)
    n = len(obj)
    h = highspy.Highs()
    h.silent()
    h.passModel(n, A.shape[0], A.nnz, int(highspy.MatrixFormat.kColwise), int(highspy.ObjSense.kMinimize), 0.0,
                obj, np.zeros(n), np.ones(n), lo, hi, A.indptr.astype(np.int32), A.indices.astype(np.int32),
                A.data.astype(np.float64), integrality)
    return h


def _chosen(x: Optional[np.ndarray], cost: np.ndarray, form: Optional[SegmentForm]) -> Optional[np.ndarray]:
    """Pair column indices of the cover at HiGHS's point x (None: no point, or no cover)."""
    if x is None:
        return None
    if form is not None:
        return form.decode(x, cost)
    return np.nonzero(x > 0.5)[0]


def _result(h: highspy.Highs, watch: _Watch, cost: np.ndarray, cutoff: Optional[float],
            form: Optional[SegmentForm] = None) -> MipResult:
    status = h.getModelStatus()
    info = h.getInfo()
    bound = float(info.mip_dual_bound) if np.isfinite(info.mip_dual_bound) else -np.inf
    x = None
    if info.primal_solution_status == 2:  # a feasible solution
        x = np.asarray(h.getSolution().col_value, dtype=float)
    elif watch.x is not None:
        x = watch.x
    chosen = _chosen(x, cost, form)
    obj = None if chosen is None else float(np.asarray(cost)[chosen].sum())
    if cutoff is not None and obj is not None and obj >= cutoff:
        # HiGHS's objective_bound keeps only covers below it; what it reports above it
        # (even as "optimal", from a heuristic before the bound applied) is no answer.
        chosen = obj = None
    if cutoff is not None:
        bound = min(bound, float(cutoff))
    M = highspy.HighsModelStatus
    if status == M.kInfeasible or (status == M.kOptimal and chosen is None):
        return MipResult("infeasible", None, None, np.inf if cutoff is None else float(cutoff))
    if status == M.kOptimal:
        return MipResult("optimal", chosen, obj, obj)
    if chosen is None:
        return MipResult("unknown", None, None, bound)
    return MipResult("feasible", chosen, obj, min(bound, obj))


class _Run:
    """One HiGHS solve in a thread of its own (HiGHS releases the GIL), watched by the
    caller: see solve_mip."""

    def __init__(self, cost: np.ndarray, rows: sparse.spmatrix, time_limit: float, count: Count,
                 cutoff: Optional[float], start: Optional[np.ndarray], form: Optional[SegmentForm], proof: bool):
        self.cost, self.cutoff, self.form = cost, cutoff, form
        self.time_limit = max(0.05, float(time_limit))
        q = len(cost)
        h = self.h = _model(cost, rows, count, form)
        h.setOptionValue("time_limit", self.time_limit)
        h.setOptionValue("mip_rel_gap", 0.0)
        h.setOptionValue("mip_abs_gap", ABS_TOL)
        if cutoff is not None:
            h.setOptionValue("objective_bound", float(cutoff))
        for name, value in (SEGMENT_OPTIONS if form is not None else {}).items():
            h.setOptionValue(name, value)
        for name, value in (PROOF_OPTIONS if form is not None and proof else {}).items():
            h.setOptionValue(name, value)
        if start is not None and len(start):
            if form is not None:
                x0 = form.start(start)
            else:
                x0 = np.zeros(q)
                x0[np.asarray(start)] = 1.0
            h.setSolution(len(x0), np.arange(len(x0), dtype=np.int32), x0)
        self.watch = _Watch()
        h.cbMipInterrupt.subscribe(self.watch.interrupt)
        h.cbMipImprovingSolution.subscribe(self.watch.improving)
        self.failed: List[BaseException] = []
        self.verdict: Optional[str] = None  # set when the caller stops HiGHS: "cancelled" or "unknown"
        self.thread = threading.Thread(target=self._run, name="highs", daemon=True)
        self.t0 = time.perf_counter()
        self.thread.start()

    def _run(self) -> None:
        try:
            self.h.run()
        except BaseException as exc:  # re-raised in the caller's thread
            self.failed.append(exc)

    def alive(self) -> bool:
        return self.thread.is_alive()

    def overrun(self, now: float) -> bool:
        return now > self.t0 + self.time_limit + OVERRUN_S

    def stop(self, verdict: str) -> None:
        """Ask HiGHS to stop at its next check; the result will say ``verdict``."""
        self.verdict = verdict
        self.watch.stop = True

    def result(self) -> MipResult:
        if self.failed:
            raise RuntimeError(f"HiGHS failed on the matching program: {self.failed[0]!r}")
        cost, cutoff, form = self.cost, self.cutoff, self.form
        if self.alive():  # HiGHS has not reached its next check: its last cover stands
            with self.watch.lock:
                x = self.watch.x
            chosen = _chosen(x, cost, form)
            obj = None if chosen is None else float(np.asarray(cost)[chosen].sum())
            if cutoff is not None and obj is not None and obj >= cutoff:
                chosen = obj = None
            if self.verdict == "cancelled":
                return MipResult("cancelled", chosen, obj, -np.inf)
            return MipResult("unknown" if chosen is None else "feasible", chosen, obj, -np.inf)
        res = _result(self.h, self.watch, cost, cutoff, form)
        if self.verdict == "cancelled":
            return MipResult("cancelled", res.chosen, res.objective, -np.inf)
        return res


def _watch_runs(runs: List[_Run], cancel, on_progress: Optional[Callable[[List[_Run]], None]]) -> List[MipResult]:
    """Wait for every run, from the caller's thread: on cancel each is asked to stop and
    the wait ends within STOP_WAIT_S; a run past its time limit by OVERRUN_S is asked to
    stop and waited for OVERRUN_WAIT_S; on_progress(runs) at once, then every PROGRESS_S."""
    shown = -np.inf  # the first report at once: the gap since the caller's last one is unknown
    while any(r.alive() and r.verdict is None for r in runs):
        for r in runs:
            if r.alive() and r.verdict is None:
                r.thread.join(POLL_S / len(runs))
        now = time.perf_counter()
        if cancel is not None and cancel.is_set():
            for r in runs:
                r.stop("cancelled")
            end = time.perf_counter() + STOP_WAIT_S
            for r in runs:
                r.thread.join(max(0.0, end - time.perf_counter()))
            break
        late = [r for r in runs if r.alive() and r.verdict is None and r.overrun(now)]
        for r in late:
            r.stop("unknown")
        if late:
            end = time.perf_counter() + OVERRUN_WAIT_S
            for r in late:
                r.thread.join(max(0.0, end - time.perf_counter()))
        if on_progress is not None and now - shown >= PROGRESS_S and any(r.alive() for r in runs):
            shown = now
            on_progress(runs)
    return [r.result() for r in runs]


def solve_mip(cost: np.ndarray, rows: sparse.spmatrix, time_limit: float, count: Count = None,
              cancel=None, cutoff: Optional[float] = None, start: Optional[np.ndarray] = None,
              on_progress: Optional[ProgressHook] = None, form: Optional[SegmentForm] = None,
              proof: bool = False) -> MipResult:
    """min cost . x, rows x = 1 (and sum x = count, or lo <= sum x <= hi), x binary, with
    HiGHS (highspy).

    form: the segment formulation of these columns (segment_form.py; HiGHS branches on
    segments), else one binary per column. proof: the call is to prove ``start`` (see
    SEGMENT_OPTIONS, PROOF_OPTIONS).

    cutoff: only covers with cost . x < cutoff (HiGHS's objective_bound: it prunes every
    node whose bound reaches it); "infeasible" then means no cover that cheap exists, and
    the bound returned is min(bound, cutoff). start: column indices of a cover (of
    ``count`` pairs when given), HiGHS's first incumbent. on_progress(incumbent, bound):
    called from the caller's thread as HiGHS starts, then at least every PROGRESS_S.

    HiGHS runs in a thread (it releases the GIL) while the caller watches: on cancel it
    asks HiGHS to stop and returns "cancelled" within STOP_WAIT_S (with HiGHS's best
    cover so far, if any) whether or not HiGHS has reached its next check; past the time
    limit by OVERRUN_S the same (waiting OVERRUN_WAIT_S), returning what HiGHS has found
    ("feasible" / "unknown").
    """
    q = len(cost)
    if q == 0:
        lo, hi = (0, 0) if count is None else (count if isinstance(count, tuple) else (count, count))
        ok = rows.shape[0] == 0 and lo <= 0 <= hi
        return MipResult("optimal" if ok else "infeasible", np.zeros(0, np.int64) if ok else None,
                         0.0 if ok else None, 0.0 if ok else np.inf)
    run = _Run(cost, rows, time_limit, count, cutoff, start, form, proof)
    hook = None if on_progress is None else (lambda runs: on_progress(run.watch.primal, run.watch.dual))
    return _watch_runs([run], cancel, hook)[0]


def prove(cost: np.ndarray, rows: sparse.spmatrix, best: np.ndarray, deadline: float,
          on_better: Callable[[np.ndarray, float], None], on_bound: Callable[[float], None], cancel=None,
          on_progress: Optional[ProgressHook] = None, *, form: SegmentForm, threads: int = 1
          ) -> Tuple[str, np.ndarray, float]:
    """Prove ``best`` (columns into ``cost``) optimal or improve it, in the segment
    formulation ``form`` of the columns: one HiGHS call starting from ``best``, or with
    threads >= 2 two at once (prove_halves).

    cost, rows: the columns left after reduced-cost fixing (they must hold every cover
    better than ``best``). on_progress(best cost, lower bound): at least every PROGRESS_S.
    Returns (status "optimal" / "feasible" / "cancelled", best, lower bound).

    One call, not split by pair count as the pair formulation was: the segment
    formulation's branching already splits by segments, and each part of a split would
    redo the root's cuts (pants + leggings 50 + 50 proven whole in 26 CPU s, where its
    pair counts 14 and 15 alone took ~50 s each in the pair formulation).
    """
    if threads >= 2:
        return prove_halves(cost, rows, best, deadline, on_better, on_bound, cancel, on_progress, form)
    ub = float(cost[best].sum())
    tell = on_progress or (lambda best_cost, bound: None)
    if cancel is not None and cancel.is_set():
        return "cancelled", best, -np.inf

    def hook(primal: float, dual: float) -> None:
        tell(min(ub, primal), min(dual, ub))

    res = solve_mip(cost, rows, max(0.0, deadline - time.perf_counter()), None, cancel, None, best, hook, form,
                    proof=True)
    if res.chosen is not None and res.objective < ub - 1e-12:
        best, ub = res.chosen, res.objective
        on_better(best, ub)
    if res.status == "cancelled":
        return "cancelled", best, -np.inf
    if res.status in ("optimal", "infeasible"):
        return "optimal", best, ub
    bound = min(res.bound, ub)
    on_bound(bound)
    return "feasible", best, bound


def prove_halves(cost: np.ndarray, rows: sparse.spmatrix, best: np.ndarray, deadline: float,
                 on_better: Callable[[np.ndarray, float], None], on_bound: Callable[[float], None], cancel,
                 on_progress: Optional[ProgressHook], form: SegmentForm) -> Tuple[str, np.ndarray, float]:
    """prove() in the segment formulation on two cores: the covers of at most len(best)
    pairs (HiGHS starting from ``best``) and those of more (asked only for one below it,
    objective_bound) in two HiGHS calls at once, each in its own thread.

    The two halves cover every pair count, so the better of their answers is the optimum
    once both are solved. Measured (one HiGHS each, CPU s, quiet machine): pants + leggings
    50 + 50 whole 20.0 s; halves 12.7 s (<= 15 pairs, from the optimum) and 9.5 s (> 15),
    so 12.7 s of wall time on two free cores; skirt + leggings 7.7 s whole, 4.9 and 4.3 s.
    """
    ub = float(cost[best].sum())
    k = len(best)
    runs = [_Run(cost, rows, deadline - time.perf_counter(), (0, k), None, best, form, True),
            _Run(cost, rows, deadline - time.perf_counter(), (k + 1, len(cost)), ub - ABS_TOL, None, form, True)]
    tell = on_progress or (lambda best_cost, bound: None)

    def progress(runs: List[_Run]) -> None:
        primal = min([ub] + [r.watch.primal for r in runs])
        tell(primal, min(min(r.watch.dual, primal) for r in runs))

    results = _watch_runs(runs, cancel, progress)
    found = [r for r in results if r.chosen is not None and r.objective < ub - 1e-12]
    if found:
        win = min(found, key=lambda r: r.objective)
        best, ub = win.chosen, float(win.objective)
        on_better(best, ub)
    if any(r.status == "cancelled" for r in results):
        return "cancelled", best, -np.inf
    if all(r.status in ("optimal", "infeasible") for r in results):
        on_bound(ub)
        return "optimal", best, ub
    # each half's bound: its own (an unsolved half's), else its optimum or the cutoff
    bound = min([ub] + [r.bound for r in results])
    on_bound(bound)
    return "feasible", best, bound

"""Improve a matching by re-solving small neighbourhoods of it exactly.

Free a few of the current pairs (their patches in both garments), and solve the cover
of just those patches exactly with the columns lying entirely inside them; keep the
result when it is cheaper. The rest of the solution is untouched, so every result is
feasible. CP-SAT on the whole program is slow to improve a solution of this set
partitioning structure, and has ~0.5 s of fixed cost per call; these sub-programs have
hundreds to a few thousand columns and HiGHS's MIP (scipy.optimize.milp) solves them in
milliseconds. This only finds better solutions; it proves nothing (the bound stays the
LP's or CP-SAT's).
"""

from __future__ import annotations

import time
from typing import Optional

import numpy as np

from scipy.optimize import Bounds, LinearConstraint, milp

from .program import Program, Reporter


def improve(prog: Program, best: np.ndarray, deadline: float, report: Optional[Reporter] = None, cancel=None,
            seed: int = 0, max_free: int = 4) -> np.ndarray:
    """A cover at most as costly as ``best`` (column indices), searching until ``deadline``."""
    rng = np.random.default_rng(seed)
    rows_t = prog.rows.T.tocsr()  # (q, r)
    best = np.array(sorted(best), dtype=np.int64)
    cost = float(prog.cost[best].sum())
    stale = 0
    while time.perf_counter() < deadline and not (cancel is not None and cancel.is_set()):
        if len(best) < 2:
            break
        k = int(rng.integers(2, min(max_free, len(best)) + 1))
        freed_cols = rng.choice(best, size=k, replace=False)
        freed = np.zeros(prog.rows.shape[0], dtype=bool)
        for c in freed_cols:
            freed[rows_t.indices[rows_t.indptr[c]:rows_t.indptr[c + 1]]] = True
        # Columns lying entirely inside the freed rows.
        outside = np.asarray(rows_t @ (~freed).astype(np.float64)).ravel()
        cand = np.nonzero(outside == 0)[0]
        sub_rows = prog.rows[np.nonzero(freed)[0]][:, cand]
        left = min(1.0, deadline - time.perf_counter())
        if left <= 0.02:
            break
        res = milp(prog.cost[cand], constraints=LinearConstraint(sub_rows, 1, 1), integrality=np.ones(len(cand)),
                   bounds=Bounds(0, 1), options={"time_limit": left})
        if res.x is not None and res.fun < float(prog.cost[freed_cols].sum()) - 1e-9:
            chosen = cand[res.x > 0.5]
            best = np.array(sorted(set(best.tolist()) - set(freed_cols.tolist()) | set(chosen.tolist())),
                            dtype=np.int64)
            cost = float(prog.cost[best].sum())
            if report is not None:
                report.solution(cost, -np.inf)
            stale = 0
        else:
            stale += 1
            if stale > 50:  # the small neighbourhoods have been tried many times over
                break
    return best

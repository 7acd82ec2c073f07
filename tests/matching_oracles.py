"""Oracles for the matching tests: independent formulations the production solver is
checked against (never run by the product)."""

from typing import List, Optional, Tuple

import numpy as np
from ortools.sat.python import cp_model
from scipy.optimize import Bounds, LinearConstraint, milp
from scipy.sparse import csr_matrix, vstack

from engine.matching.program import COST_SCALE


def solve_paper_formulation(segments_a, segments_b, n_patches_a, n_patches_b, D, time_limit=60.0,
                            workers=2) -> Tuple[str, Optional[float], List[Tuple[int, int]]]:
    """The paper's x/m program as written (eqs. 4-6), no decisions, no reduction.

    Returns (status, objective, pairs); for cross-checking the production formulation.
    """
    D = np.asarray(D, dtype=float)
    na, nb = D.shape
    model = cp_model.CpModel()
    xa = [model.NewBoolVar(f"xa{i}") for i in range(na)]
    xb = [model.NewBoolVar(f"xb{j}") for j in range(nb)]
    m = [[model.NewBoolVar(f"m{i}_{j}") for j in range(nb)] for i in range(na)]
    for side, segs, x, n in (("A", segments_a, xa, n_patches_a), ("B", segments_b, xb, n_patches_b)):
        for k in range(n):
            model.Add(sum(x[i] for i, s in enumerate(segs) if k in s.patches) == 1)
    for i in range(na):
        model.Add(sum(m[i]) == xa[i])
    for j in range(nb):
        model.Add(sum(m[i][j] for i in range(na)) == xb[j])
    icost = np.rint(D * COST_SCALE).astype(np.int64)
    model.Minimize(sum(int(icost[i, j]) * m[i][j] for i in range(na) for j in range(nb)))
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = time_limit
    solver.parameters.num_workers = workers
    code = solver.Solve(model)
    if code not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return ("infeasible" if code == cp_model.INFEASIBLE else "unknown"), None, []
    pairs = [(i, j) for i in range(na) for j in range(nb) if solver.BooleanValue(m[i][j])]
    return ("optimal" if code == cp_model.OPTIMAL else "feasible"), float(sum(D[i, j] for i, j in pairs)), pairs


def exact_paper_milp(design, cost: np.ndarray, banned=(), time_limit: float = 300.0):
    """HiGHS on the paper's program as written: min sum c_ab m_ab, every patch of A in
    exactly one chosen pair's A segment, the same for B; ``banned`` pairs left out.
    Returns (status "optimal" / "feasible" / "unknown", objective, sorted pairs, seconds)."""
    import time

    cost = np.array(cost, dtype=float)
    for a, b in banned:
        cost[a, b] = np.inf
    cover = []
    for segs, n in ((design.segments_a, design.layout_a.n_patches), (design.segments_b, design.layout_b.n_patches)):
        m = np.zeros((n, len(segs)))
        for i, s in enumerate(segs):
            m[list(s.patches), i] = 1
        cover.append(m)
    ia, ib = np.nonzero(np.isfinite(cost))
    rows = vstack([csr_matrix(cover[0][:, ia]), csr_matrix(cover[1][:, ib])])
    t0 = time.perf_counter()
    res = milp(cost[ia, ib], constraints=LinearConstraint(rows, 1, 1), integrality=np.ones(len(ia)),
               bounds=Bounds(0, 1), options={"time_limit": time_limit})
    seconds = time.perf_counter() - t0
    if res.x is None:
        return "unknown", float("nan"), [], seconds
    chosen = np.flatnonzero(res.x > 0.5)
    status = "optimal" if res.status == 0 else "feasible"
    return status, float(res.fun), sorted(zip(ia[chosen].tolist(), ib[chosen].tolist())), seconds

"""Why a matching program has no solution, in the designer's terms."""

from __future__ import annotations

from typing import Dict, List, Sequence, Tuple

import numpy as np
from ortools.sat.python import cp_model
from scipy import sparse

from ..model import Segment
from .decisions import fixed_pairs
from .program import Program, build_program, incidence

CHECK_S = 5.0  # time for each diagnostic sub-solve


def _names(side: str, patches: Sequence[int]) -> str:
    return ", ".join(f"{side}{p}" for p in patches)


def _count_range(rows: sparse.csr_matrix) -> Tuple[str, int, int]:
    """Exact cover of the rows (patches) by the columns (segments): feasible? and the
    fewest / most segments a cover can use."""
    out = []
    for sense in (1, -1):
        model = cp_model.CpModel()
        x = [model.NewBoolVar(f"s{k}") for k in range(rows.shape[1])]
        for r in range(rows.shape[0]):
            cols = rows.indices[rows.indptr[r]:rows.indptr[r + 1]]
            model.AddExactlyOne([x[c] for c in cols])
        model.Minimize(sense * sum(x))
        solver = cp_model.CpSolver()
        solver.parameters.max_time_in_seconds = CHECK_S
        solver.parameters.num_workers = 2
        code = solver.Solve(model)
        if code == cp_model.INFEASIBLE:
            return "infeasible", 0, 0
        if code not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return "unknown", 0, 0
        out.append(int(round(sense * solver.ObjectiveValue())))
    return "feasible", out[0], out[1]


def _garment_rows(segments: Sequence[Segment], n_patches: int, used: np.ndarray, free: np.ndarray):
    I = incidence(segments, n_patches)[np.asarray(used, dtype=np.int64)][:, free]
    return I.T.tocsr()


def explain_infeasible(segments_a: Sequence[Segment], segments_b: Sequence[Segment], n_patches_a: int,
                       n_patches_b: int, D: np.ndarray, decisions: Dict[Tuple[int, int], str], prog: Program) -> str:
    """A message naming the patches or decisions that make ``prog`` infeasible."""
    fixed = fixed_pairs(decisions)
    blamed = ", ".join(f"{decisions[p]} (A{p[0]}, B{p[1]})" for p in fixed)
    rejected = [p for p, s in decisions.items() if s == "rejected"]
    parts: List[str] = []
    for side, unc, segs in (("A", prog.uncovered_a, segments_a), ("B", prog.uncovered_b, segments_b)):
        if not unc:
            continue
        none = [p for p in unc if not any(p in s.patches for s in segs)]
        blocked = [p for p in unc if p not in none]
        if none:
            parts.append(f"no candidate segment of garment {side} contains patch{'es' if len(none) > 1 else ''} "
                         f"{_names(side, none)}: draw one by hand")
        if blocked:
            why = []
            if fixed:
                why.append(f"overlap the decided pairs {blamed}")
            if rejected:
                why.append("are only in rejected pairs")
            why.append("or have no allowed partner")
            parts.append(f"patch{'es' if len(blocked) > 1 else ''} {_names(side, blocked)} of garment {side}: "
                         f"every candidate containing them would {' / '.join(why)}")
    if not parts:
        used_a, used_b = np.unique(prog.pair_a), np.unique(prog.pair_b)
        ra = _count_range(_garment_rows(segments_a, n_patches_a, used_a, prog.free_a))
        rb = _count_range(_garment_rows(segments_b, n_patches_b, used_b, prog.free_b))
        for side, r, free in (("A", ra, prog.free_a), ("B", rb, prog.free_b)):
            if r[0] == "infeasible":
                parts.append(f"the remaining patches of garment {side} ({len(free)} of them) cannot be split "
                             f"exactly by the remaining candidate segments")
        if not parts and ra[0] == rb[0] == "feasible":
            if ra[2] < rb[1] or rb[2] < ra[1]:
                parts.append(f"garment A's remaining patches split into {ra[1]} to {ra[2]} segments and B's into "
                             f"{rb[1]} to {rb[2]}: a one-to-one matching needs the same number on both sides")
                # The garment that cannot be split finely enough needs more patches, or the
                # other one larger regions; the numbers say how many.
                few, many, need, most = (("b", "a", ra[1], rb[2]) if rb[2] < ra[1] else ("a", "b", rb[1], ra[2]))
                free = len(prog.free_b if few == "b" else prog.free_a)
                if most >= free:  # already one segment per patch: only more patches split it finer
                    finer = f"give garment {few.upper()} at least {need} patches (patches_{few})"
                else:
                    finer = f"give garment {few.upper()} candidate segments of fewer patches"
                parts.append(f"{finer}, or let garment {many.upper()}'s regions span several patches (fewer "
                             f"patches_{many}, a higher max_distortion or fold_allowance, a larger segment_budget)")
            else:
                parts.append(f"both garments can be split ({ra[1]}-{ra[2]} segments for A, {rb[1]}-{rb[2]} for B) "
                             f"but no two splits with the same number of segments use only allowed pairs")
        if not parts:
            parts.append("no exact cover of both garments by allowed pairs exists")
    if decisions:
        # Would the program be feasible without any decision? Then the decisions are to blame.
        free_prog = build_program(segments_a, segments_b, n_patches_a, n_patches_b, D, {})
        from .program import solve_cover

        ok = (not free_prog.uncovered_a and not free_prog.uncovered_b
              and solve_cover(free_prog.cost * 0.0, free_prog.rows, CHECK_S).chosen is not None)
        if ok:
            names = [f"{decisions[p]} (A{p[0]}, B{p[1]})" for p in sorted(decisions)]
            parts.append("without the designer's decisions a matching exists, so the decisions cause this: "
                         + ", ".join(names) + ". Release some of them")
        else:
            parts.append("even without the designer's decisions no matching exists: add candidate segments")
    elif not any("draw one by hand" in p for p in parts):
        parts.append("add candidate segments (or draw them by hand)")
    return "The matching program has no solution: " + "; ".join(parts) + "."

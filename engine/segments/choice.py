"""Which connected patch groups the candidate search flattens, and in what order.

The matching program must tile both garments exactly with candidates, so the candidates
must be spread over the garment at every size, not crowded around its flattest patches.
Every connected group is scored without flattening (patch_graph.group_table) by the rank,
within its size, of its |Gaussian curvature| (developability) and its compactness
(blocky groups match the 4- and 5-gon panels best); each size then takes groups chosen
greedily for coverage.
"""

from __future__ import annotations

from typing import Dict, List, Tuple

import numpy as np

from ..progress import check
from .patch_graph import GroupTable

CURVATURE_WEIGHT = 0.5  # share of the |Gaussian curvature| rank in the proxy score (rest: compactness)
SCORE_WEIGHT = 2.0  # proxy score (0..1) against mean coverage count in the greedy choice


def quotas(total: int, available: Dict[int, int]) -> Dict[int, int]:
    """Split ``total`` slots evenly over the sizes, never more than a size has (water
    filling: what a small size cannot use goes to the others)."""
    quota = {s: 0 for s in available}
    left = {s for s, a in available.items() if a > 0}
    rest = int(total)
    while left and rest > 0:
        share = rest // len(left)
        if share == 0:
            for s in sorted(left, reverse=True)[:rest]:  # the remainder to the largest sizes
                quota[s] += 1
            break
        full = {s for s in left if available[s] - quota[s] <= share}
        if not full:
            for s in left:
                quota[s] += share
            rest -= share * len(left)
            continue
        for s in full:
            rest -= available[s] - quota[s]
            quota[s] = available[s]
        left -= full
    return quota


def _percentile_within_size(values: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Rank of each value among the groups of its size, scaled to [0, 1] (ties by index)."""
    out = np.zeros(len(values))
    for s in np.unique(size):
        idx = np.where(size == s)[0]
        order = idx[np.argsort(values[idx], kind="stable")]
        out[order] = np.arange(len(idx)) / max(len(idx) - 1, 1)
    return out


def group_scores(table: GroupTable) -> np.ndarray:
    """Proxy cost of every group in [0, 1] (lower is better), within its size: the rank of
    its |Gaussian curvature| (developability) and of its compactness (blocky groups match
    the 4- and 5-gon panels best)."""
    return CURVATURE_WEIGHT * _percentile_within_size(table.curvature, table.size) + (
        1.0 - CURVATURE_WEIGHT
    ) * _percentile_within_size(table.compactness, table.size)


def select(table: GroupTable, adjacency, eligible: np.ndarray, sizes: Tuple[int, int], total: int,
            cancel) -> Dict[int, List[int]]:
    """Table rows to flatten, per size, in priority order: a greedy that balances
    coverage, each next group of a size being the one whose patches are the least covered
    by the groups of that size chosen so far (mean count), plus SCORE_WEIGHT times its
    proxy score. (Forcing the least covered patch in first raised the minimum coverage a
    little but gave worse matchings on both test pairs.) ``total`` slots are split evenly
    over the sizes."""
    lo, hi = sizes
    members = table.members
    score = group_scores(table)
    available = {s: int((eligible & (table.size == s)).sum()) for s in range(lo, hi + 1)}
    quota = quotas(total, available)
    chosen: Dict[int, List[int]] = {s: [] for s in quota}
    taken = np.zeros(len(table.groups), dtype=bool)
    for s in sorted(quota):
        check(cancel)
        rows = np.where(eligible & (table.size == s))[0]
        if not len(rows):
            continue
        sub = members[rows]
        cover = members[chosen[s]].sum(axis=0) if chosen[s] else np.zeros(members.shape[1])
        free = ~taken[rows]
        while len(chosen[s]) < quota[s] and free.any():
            key = (sub @ cover) / s + SCORE_WEIGHT * score[rows]
            key[~free] = np.inf
            i = int(np.argmin(key))
            chosen[s].append(int(rows[i]))
            free[i] = False
            cover += sub[i]
    return chosen

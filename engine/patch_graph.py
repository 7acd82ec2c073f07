"""The patch adjacency graph of a layout, and its connected patch groups.

Two patches are neighbours when they share a mesh edge (touching at a vertex only is not
a seam). Groups are tuples of patch ids, sorted, so a group has one spelling.
"""

from __future__ import annotations

from typing import Dict, Iterable, Iterator, List, Optional, Sequence, Set, Tuple

import numpy as np

from .model import Garment
from .progress import check

Group = Tuple[int, ...]


def patch_adjacency(garment: Garment, face_patch: np.ndarray, edges=None) -> Dict[int, Set[int]]:
    """Neighbour patches of every patch id in ``face_patch`` (m,) (ids 0..max)."""
    from .flatten import garment_edges

    fp = np.asarray(face_patch, dtype=np.int64)
    n = int(fp.max(initial=-1)) + 1
    out: Dict[int, Set[int]] = {p: set() for p in range(n)}
    ef = (edges or garment_edges(garment)).edge_faces
    inner = ef[(ef >= 0).all(axis=1)]
    pa, pb = fp[inner[:, 0]], fp[inner[:, 1]]
    diff = pa != pb
    for a, b in np.unique(np.sort(np.stack([pa[diff], pb[diff]], axis=1), axis=1), axis=0):
        out[int(a)].add(int(b))
        out[int(b)].add(int(a))
    return out


def patch_faces(face_patch: np.ndarray) -> List[np.ndarray]:
    """Face ids (sorted, int64) of every patch 0..max."""
    fp = np.asarray(face_patch, dtype=np.int64)
    order = np.argsort(fp, kind="stable")
    n = int(fp.max(initial=-1)) + 1
    bounds = np.searchsorted(fp[order], np.arange(n + 1))
    return [order[bounds[p] : bounds[p + 1]] for p in range(n)]


def group_faces(per_patch: Sequence[np.ndarray], group: Iterable[int]) -> np.ndarray:
    """(k,) int64 sorted face ids of a patch group, from :func:`patch_faces`."""
    parts = [per_patch[p] for p in group]
    return np.sort(np.concatenate(parts)) if parts else np.zeros(0, dtype=np.int64)


def is_connected(adjacency: Dict[int, Set[int]], group: Iterable[int]) -> bool:
    nodes = set(group)
    if not nodes:
        return False
    start = next(iter(nodes))
    seen, stack = {start}, [start]
    while stack:
        for n in adjacency[stack.pop()] & nodes:
            if n not in seen:
                seen.add(n)
                stack.append(n)
    return len(seen) == len(nodes)


def connected_groups(
    adjacency: Dict[int, Set[int]], max_size: int, cancel=None, limit: Optional[int] = None
) -> Iterator[Group]:
    """Every connected group of 1..max_size patches, once each (ESU, Wernicke 2006).

    A group is grown only from its smallest patch v, with patches > v that are neighbours
    of the group but not of the part grown before them: that makes each group's growth
    order unique, so nothing is produced twice and no set of seen groups is needed.
    Stops after ``limit`` groups when given.
    """
    produced = 0
    for v in sorted(adjacency):
        check(cancel)
        stack = [((v,), frozenset(n for n in adjacency[v] if n > v), frozenset(adjacency[v]) | {v})]
        while stack:
            group, extension, closed = stack.pop()
            yield tuple(sorted(group))
            produced += 1
            if limit is not None and produced >= limit:
                return
            if len(group) >= max_size:
                continue
            ext = sorted(extension, reverse=True)
            remaining = set(extension)
            for w in ext:
                remaining.discard(w)
                new_ext = set(remaining)
                new_ext.update(n for n in adjacency[w] if n > v and n not in closed)
                stack.append((group + (w,), frozenset(new_ext), closed | adjacency[w]))


def count_groups(adjacency: Dict[int, Set[int]], max_size: int, budget: int, cancel=None) -> Dict[int, int]:
    """Number of connected groups of each size 1..max_size, counting at most ``budget``
    groups in all (the counts are then lower bounds; their sum reaches the budget)."""
    counts = {s: 0 for s in range(1, max_size + 1)}
    for i, g in enumerate(connected_groups(adjacency, max_size, limit=budget)):
        counts[len(g)] += 1
        if i % 2048 == 0:
            check(cancel)
    return counts

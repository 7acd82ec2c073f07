"""The seams of a labelling: every connected run of boundary shared by two patches, and
every run of a patch's garment free edge (``patch_b == FREE_EDGE``).

Runs are chained from the directed boundary edges of ``patch_a`` (following its faces'
orientation), so a seam's vertices run along patch_a's boundary counter-clockwise seen
from the faces' front side. A run that closes on itself (a whole hem in one patch, or a
patch enclosed by another) lists its first vertex again at the end.
"""

from __future__ import annotations

from collections import defaultdict
from typing import Dict, List, Tuple

import numpy as np

from ..model import FREE_EDGE, Garment, Seam
from .dual_graph import DualGraph, build_dual_graph
from .patch_topology import boundary_half_edges


def seams_from_labels(garment: Garment, face_patch: np.ndarray, graph: DualGraph | None = None) -> List[Seam]:
    """One Seam per connected run, sorted by (patch_a, patch_b, first vertex)."""
    if graph is None:
        graph = build_dual_graph(garment.vertices, garment.faces)
    labels = np.asarray(face_patch, dtype=np.int64)
    start, end, owner, tag = boundary_half_edges(graph, labels)
    # each shared edge appears twice (once per side): keep the side with the lower patch id
    keep = (tag == FREE_EDGE) | (owner < tag)
    groups: Dict[Tuple[int, int], List[Tuple[int, int]]] = defaultdict(list)
    for s, e, a, b in zip(start[keep], end[keep], owner[keep], tag[keep]):
        groups[(int(a), int(b))].append((int(s), int(e)))
    v = np.asarray(garment.vertices, dtype=float)
    out: List[Seam] = []
    for (a, b), edges in sorted(groups.items()):
        for run in _chain(edges):
            arr = np.asarray(run, dtype=np.int64)
            length = float(np.linalg.norm(np.diff(v[arr], axis=0), axis=1).sum())
            out.append(Seam(patch_a=a, patch_b=b, vertices=arr, length=length))
    return out


def _chain(edges: List[Tuple[int, int]]) -> List[List[int]]:
    """Directed edges -> maximal paths (open runs first from their start, then loops).

    Where a vertex has several outgoing edges (a pinch), runs are cut there."""
    nxt: Dict[int, List[int]] = defaultdict(list)
    indeg: Dict[int, int] = defaultdict(int)
    for s, e in sorted(edges):
        nxt[s].append(e)
        indeg[e] += 1
    used = set()
    runs: List[List[int]] = []

    def walk(s0: int, e0: int) -> List[int]:
        run = [s0, e0]
        used.add((s0, e0))
        cur = e0
        while len(nxt.get(cur, [])) == 1 and indeg[cur] == 1:
            n2 = nxt[cur][0]
            if (cur, n2) in used:
                break
            used.add((cur, n2))
            run.append(n2)
            cur = n2
        return run

    # open runs start where a vertex is not the end of exactly one edge
    for s in sorted(nxt):
        if indeg.get(s, 0) != 1 or len(nxt[s]) != 1:
            for e in nxt[s]:
                if (s, e) not in used:
                    runs.append(walk(s, e))
    for s, e in sorted(edges):
        if (s, e) not in used:
            runs.append(walk(s, e))
    return runs

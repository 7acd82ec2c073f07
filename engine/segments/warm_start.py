"""Start maps for the flattening of a patch group from its patches' own flattenings.

Every single patch is flattened before any group (candidates.py), and a group's
flattening is close to its patches' flattenings laid side by side: each patch's map is
moved rigidly (Procrustes fit, no scale: each keeps its area) onto the vertices it shares
with the patches placed before it, in breadth-first order over the group's seams so that
every next patch shares a seam with one already placed. ARAP then starts from that map
instead of LSCM (geometry.flatten.union_warm_start, flatten_faces(warm_start=...)).
"""

from __future__ import annotations

from typing import Dict, List, Optional, Sequence, Set

import numpy as np

from ..geometry.flatten import union_warm_start
from ..model import Flattening
from .patch_graph import Group, group_faces


def seam_order(group: Group, adjacency: Dict[int, Set[int]]) -> List[int]:
    """The group's patches breadth first from its first over shared seams (all of them
    when the group is connected; neighbours in id order, so the order is one)."""
    members = set(group)
    order, seen = [group[0]], {group[0]}
    i = 0
    while i < len(order):
        for p in sorted(adjacency.get(order[i], ())):
            if p in members and p not in seen:
                seen.add(p)
                order.append(p)
        i += 1
    return order


def group_warm_start(faces: np.ndarray, per_patch: Sequence[np.ndarray], group: Group,
                     singles: Dict[int, Flattening], adjacency: Dict[int, Set[int]]) -> Optional[np.ndarray]:
    """(q, 2) start map of the group's local vertices (np.unique order of its faces'
    vertex ids, as flatten_faces numbers them), or None when a patch has no flattening
    or the parts do not chain (then the flattening starts from LSCM).

    faces: (m, 3) the garment's faces; per_patch: face ids of every patch
    (patch_graph.patch_faces); singles: patch id -> its flattening.
    """
    order = seam_order(group, adjacency)
    if len(order) != len(group) or any(p not in singles for p in order):
        return None
    vertex_ids = np.unique(faces[group_faces(per_patch, group)].reshape(-1))
    return union_warm_start(vertex_ids, [(singles[p].vertex_ids, singles[p].uv) for p in order])

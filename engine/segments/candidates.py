"""Candidate segments (Section 4.1): connected groups of patches, flattened and scored.

Every single patch is a candidate and is always kept (so that some choice of candidates
partitions the garment), and so is every group the designer picked by hand. Connected
groups of ``segment_min..segment_max`` patches are kept when they are disks, do not
overlap in 2D, and stay within ``max_distortion`` and ``max_compression``, up to
``candidate_cap`` in all (faces on sharp folds, up to ``fold_allowance`` of a group's
area, may break the last two and the overlap test: shortfall.failure).

Which groups: the matching program must tile both garments exactly with candidates, so
the candidates must be spread over the garment at every size, not crowded around its
flattest patches (the authors' rule, keep the least distorted, does that). All connected
groups (10^3..10^4 for 30 patches) are measured without flattening (patch_graph.group_table:
Euler characteristic, |Gaussian curvature| inside, compactness perimeter^2 / area) and
ranked within their size by curvature and compactness. The free slots are split evenly
over the sizes 2..segment_max. Each size takes groups chosen greedily for coverage: the
next group is the one whose patches the groups of its size chosen so far cover least, plus
its score (choice.py). See flattener.py for the pool, shortfall.py for the explanation of few candidates.
FLATTEN_FACTOR times the slots are chosen; they are flattened in priority order until
each size has its share passing the limits, and groups that fail leave room to the next.
When there are more than GROUP_BUDGET connected groups of up to ``segment_max`` patches,
the largest size is lowered and the stats say so.

Flattening: single patches and hand-made groups get all ITERATIONS of ARAP; the other
groups stop at convergence (settings.arap_tolerance) only when they then fail the limits
by more than more iterations could change, so every candidate kept is flattened exactly
as with all iterations (flattener.early_judge; settings.arap_converged_candidates lets the
kept ones stop early too). Work counts in stats["arap_iterations"].

The search is bounded: at most ``segment_budget`` multi-patch groups are flattened
(default BUDGET_PER_SLOT x candidate_cap), for at most ``segment_time_limit`` seconds
(checked between batches), and progress counts against those bounds. When
the garment yields few multi-patch candidates, stats["shortfall"] says which patches'
groups failed, why (overlap, compression, distortion, not a disk) and what to try.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Tuple

import numpy as np

from ..errors import SettingsError
from ..geometry.flatten import GarmentEdges, NotADiskError, garment_edges
from ..model import Flattening, Garment, PatchLayout, Segment, Settings
from ..settings import BUDGET_PER_SLOT
from ..progress import check
from .choice import group_scores, quotas, select
from .flattener import ITERATIONS, POOL_MIN_SECONDS, Flattener
from .misfit import with_misfits
from .patch_graph import Group, count_groups, group_table, is_connected, patch_adjacency, patch_faces
from .shortfall import BOUNDS, failure, sharp_fold_faces, shortfall
from .warm_start import group_warm_start

GROUP_BUDGET = 20000  # connected groups counted before the largest size is lowered
FLATTEN_FACTOR = 1.4  # groups chosen for flattening per free candidate slot (reserve for rejects)
# Groups flattened per round, the same with or without a pool so results do not depend on
# it: big enough to keep two workers busy, small enough to stop soon after the cap is met.
BATCH = 64
# Multi-patch groups start ARAP from their patches' flattenings (warm_start.py) instead of
# LSCM: off, as it took more ARAP iterations to converge than LSCM on the Table-1 garments
# (bench/RESULTS.md "Segments speed"); read at call time, so the benchmarks can compare.
WARM_START = False


@dataclass
class SegmentSet:
    """The candidates of one garment.

    segments: ids 0..n-1 in list order: single patches (by patch id), then hand-made
    groups (as given), then the other kept groups, least distorted first.
    stats: measured (connected groups measured without flattening), flattened,
    enumerated (groups examined: flattened, or found not to be disks by their Euler
    characteristic), disk (flattened as disks), kept, dropped_not_disk, dropped_distortion,
    dropped_compression, dropped_overlap, dropped_cap (passed the limits but over the
    cap), max_size (the largest group size used; max_size_asked is settings.segment_max),
    counted (connected groups up to that size), coverage ({size: [min, mean]} over patches
    of the kept candidates of that size containing the patch), time_s, workers (1 or 2
    processes), notes (for the user), budget (most multi-patch groups flattened),
    budget_spent (the search stopped on it), time_limit_hit (it stopped on
    segment_time_limit), arap_iterations (of every flattening), shortfall (None, or the explanation of few
    multi-patch candidates: see :func:`shortfall`).
    """

    segments: List[Segment] = field(default_factory=list)
    stats: Dict[str, Any] = field(default_factory=dict)


def _normalise_hand_made(hand_made: Iterable[Iterable[int]], n_patches: int, adjacency) -> List[Group]:
    out: List[Group] = []
    for g in hand_made:
        group = tuple(sorted({int(p) for p in g}))
        if not group or group[0] < 0 or group[-1] >= n_patches:
            raise SettingsError(f"hand-made segment {list(group)}: patch ids must be in 0..{n_patches - 1}")
        if not is_connected(adjacency, group):
            raise SettingsError(f"hand-made segment {list(group)}: its patches are not connected; pick neighbours")
        if group not in out:
            out.append(group)
    return out


def _choose_max_size(adjacency, settings: Settings, cancel) -> Tuple[int, int, List[str]]:
    notes = []
    size = max(1, int(settings.segment_max))
    while True:
        counts = count_groups(adjacency, size, GROUP_BUDGET + 1, cancel)
        total = sum(counts.values())
        if total <= GROUP_BUDGET or size <= 2:
            return size, total, notes
        notes.append(f"more than {GROUP_BUDGET} connected groups of up to {size} patches: "
                     f"largest group size lowered to {size - 1}")
        size -= 1


def search_budget(settings: Settings) -> int:
    """Most multi-patch groups the search flattens: ``settings.segment_budget``, or
    BUDGET_PER_SLOT x candidate_cap when it is 0."""
    b = int(settings.segment_budget)
    if b < 0:
        raise SettingsError(f"segment_budget = {b}: give a number of patch groups, or 0 for "
                            f"{BUDGET_PER_SLOT} x the candidate cap")
    return b or BUDGET_PER_SLOT * int(settings.candidate_cap)


def _bound_reached(spent: int, budget: int, elapsed: float, settings: Settings) -> str:
    """"budget" when ``spent`` groups use the budget up, "time" when ``elapsed`` seconds of
    search pass settings.segment_time_limit (when set), else ""."""
    if spent >= budget:
        return "budget"
    if settings.segment_time_limit > 0 and elapsed >= settings.segment_time_limit:
        return "time"
    return ""


def coverage(segments: Iterable[Segment], n_patches: int) -> Dict[int, Tuple[int, float]]:
    """(min, mean) over patches of the number of candidates of each size containing it."""
    counts: Dict[int, np.ndarray] = {}
    for seg in segments:
        c = counts.setdefault(len(seg.patches), np.zeros(n_patches, dtype=np.int64))
        c[list(seg.patches)] += 1
    return {s: (int(c.min()), float(c.mean())) for s, c in sorted(counts.items())}


def enumerate_segments(
    garment: Garment,
    layout: PatchLayout,
    settings: Settings,
    garment_label: str = "A",
    hand_made: Iterable[Iterable[int]] = (),
    progress=None,
    cancel=None,
    parallel: bool = True,
) -> SegmentSet:
    """Candidate segments of one garment from its patch layout (see the module text).

    hand_made: groups of patch ids picked by the designer; always kept (raises
    SettingsError if one is not connected, NotADiskError if it does not flatten as a disk).
    parallel: allow a 2-process pool (it is used only when there is enough work).
    """
    t0 = time.perf_counter()
    report = progress or (lambda f, m: None)
    face_patch = np.asarray(layout.face_patch, dtype=np.int64)
    if len(face_patch) != garment.n_faces:
        raise SettingsError(f"the layout has {len(face_patch)} face labels for a garment of {garment.n_faces} faces")
    n = int(layout.n_patches)
    edges: GarmentEdges = garment_edges(garment)
    adjacency = patch_adjacency(garment, face_patch, edges)
    for p in range(n):
        adjacency.setdefault(p, set())
    hand = _normalise_hand_made(hand_made, n, adjacency)
    report(0.0, "counting connected patch groups")
    max_size, counted, notes = _choose_max_size(adjacency, settings, cancel)
    min_size = max(2, int(settings.segment_min))
    report(0.0, f"measuring {counted} connected patch groups")
    table = group_table(garment, face_patch, adjacency, max_size, edges, cancel)
    hand_set = set(hand)
    in_range = (table.size >= min_size) & (table.size <= max_size)
    in_range &= np.array([g not in hand_set for g in table.groups], dtype=bool)
    eligible = in_range & (table.euler == 1)  # V - E + F = 1: a disk (connected groups)

    room = max(0, int(settings.candidate_cap) - n - len(hand))
    flatten_slots = int(np.ceil(FLATTEN_FACTOR * room))
    report(0.0, "choosing patch groups spread over the garment")
    chosen = select(table, adjacency, eligible, (min_size, max_size), flatten_slots, cancel)
    planned = quotas(room, {s: len(rows) for s, rows in chosen.items()})
    budget = search_budget(settings)
    # the real bound on flattenings: every patch, the hand-made groups, the budget (or
    # the pool, when it is smaller)
    bound = n + len(hand) + min(budget, int(eligible.sum()))
    done_count = [0]
    found = [0]  # multi-patch groups passing the limits so far
    shown = [0.0]
    t_search = [None]  # when the multi-patch search started

    def done(k: int) -> None:
        # Work against the bound, time against the time limit, or candidates found
        # against the room, whichever is furthest: each only grows, so the bar never goes back, and it reaches the end
        # whether the search stops on its goal or on its budget.
        done_count[0] += k
        limit = settings.segment_time_limit
        timed = (time.perf_counter() - t_search[0]) / limit if t_search[0] is not None and limit > 0 else 0.0
        shown[0] = max(shown[0], min(0.99, max(done_count[0] / max(bound, 1), timed,
                                               min(found[0], room) / room if room else 0.0)))
        report(shown[0], f"flattened {done_count[0]} of at most {bound} patch groups, "
                         f"{found[0]} of {room} candidates found")

    flattener = Flattener(garment, face_patch, ITERATIONS, False, settings.arap_tolerance, settings)
    results: Dict[Group, Optional[Flattening]] = {}
    reasons: Dict[Group, str] = {}
    per_patch = patch_faces(face_patch)
    faces = np.asarray(garment.faces, dtype=np.int64)

    def task(g: Group, full: bool):
        if not WARM_START or len(g) < 2:
            return g, None, full
        singles = {p: results[(p,)] for p in g if results.get((p,)) is not None}
        return g, group_warm_start(faces, per_patch, g, singles, adjacency), full

    def flatten(groups: List[Group], full: bool = False) -> None:
        """full: all ARAP iterations (the groups always kept), else it may stop at
        convergence where that cannot change which groups are kept (flattener.early_judge)."""
        for g, fl, why in flattener.run([task(g, full) for g in groups], cancel, done):
            results[g] = fl
            if fl is None:
                reasons[g] = why

    def passes(fl: Optional[Flattening]) -> bool:
        return fl is not None and not failure(fl, settings)

    try:
        report(0.0, f"flattening {n} patches")
        t_single = time.perf_counter()
        flatten([(p,) for p in range(n)] + [g for g in hand if len(g) > 1], full=True)
        # A group of s patches costs about s patches to flatten.
        per_patch_s = (time.perf_counter() - t_single) / max(n, 1)
        estimate = per_patch_s * sum(size * k for size, k in planned.items())
        flattener.parallel = parallel and estimate >= POOL_MIN_SECONDS and (os.cpu_count() or 1) > 1
        # Each size's groups in priority order, a batch at a time, until every size has its
        # share of the room passing the limits (batches do not depend on the pool: same
        # results). When groups fail, the next ones of their size take their place: first
        # the reserve chosen above, then the groups not chosen, best proxy score first.
        score = group_scores(table)
        queue: Dict[int, List[int]] = {}
        for s in chosen:
            picked = set(chosen[s])
            rest = [int(r) for r in np.flatnonzero(eligible & (table.size == s)) if int(r) not in picked]
            queue[s] = list(chosen[s]) + sorted(rest, key=lambda r: (score[r], r))
        head = {s: 0 for s in chosen}
        passed = {s: 0 for s in chosen}
        spent = 0  # multi-patch groups flattened, against the budget
        stopped = ""  # "budget" or "time" when the search stopped on a bound, not its goal
        t_search[0] = time.perf_counter()
        while True:
            check(cancel)
            # a size whose groups run out before its share passes gives the rest away
            room_quota = quotas(room, {s: passed[s] + len(queue[s]) - head[s] for s in chosen})
            want = {s: min(room_quota[s] - passed[s], len(queue[s]) - head[s]) for s in chosen}
            if not any(w > 0 for w in want.values()):
                break
            stopped = _bound_reached(spent, budget, time.perf_counter() - t_search[0], settings)
            if stopped:
                notes.append(f"the candidate search stopped at its {BOUNDS[stopped].format(budget=budget, s=settings)} "
                             f"with {sum(passed.values())} of {room} candidates found")
                break
            batch: List[Group] = []
            while len(batch) < min(BATCH, budget - spent) and any(w > 0 for w in want.values()):
                for s in sorted(want):  # round robin over the sizes
                    if want[s] > 0 and len(batch) < min(BATCH, budget - spent):
                        batch.append(table.groups[queue[s][head[s]]])
                        head[s] += 1
                        want[s] -= 1
            flatten(batch)
            spent += len(batch)
            for g in batch:
                if passes(results[g]):
                    passed[len(g)] += 1
            found[0] = sum(passed.values())
    finally:
        flattener.close()

    not_disk = int((in_range & (table.euler != 1)).sum())
    stats: Dict[str, Any] = dict(
        enumerated=len(results) + not_disk,
        measured=len(table.groups),
        flattened=len(results),
        disk=sum(1 for fl in results.values() if fl is not None),
        kept=0,
        dropped_not_disk=not_disk,
        dropped_distortion=0,
        dropped_compression=0,
        dropped_overlap=0,
        dropped_cap=0,
        max_size=max_size,
        max_size_asked=int(settings.segment_max),
        counted=counted,
        workers=flattener.workers,
        arap_iterations=flattener.arap_iterations,
        notes=notes,
    )
    unflattened = int(eligible.sum()) - sum(1 for g in results if len(g) >= min_size and g not in hand_set)
    if unflattened > 0:
        notes.append(
            f"flattened {len(results)} of {counted} connected groups, chosen for coverage from cheap measures "
            f"of all of them; the cap is {settings.candidate_cap}"
        )

    singles = []
    for p in range(n):
        fl = results.get((p,))
        if fl is None:
            notes.append(f"patch {p} is not a disk ({reasons.get((p,), '?')}): it has no candidate of its own")
        else:
            singles.append(((p,), fl))
    handed = []
    for g in hand:
        fl = results[g]
        if fl is None:
            raise NotADiskError(f"hand-made segment {list(g)} cannot be flattened: {reasons[g]}")
        handed.append((g, fl))
    fixed = {g for g, _ in singles} | set(hand)

    # Keep, per size, the first passing groups in priority order up to the size's share of
    # the room; room a size cannot use goes to the others' next passing groups.
    passing: List[Group] = []
    failed: Dict[Group, str] = {}  # multi-patch group -> why it was dropped
    for r in (r for sz in sorted(queue) for r in queue[sz][: head[sz]]):
        g = table.groups[r]
        if g in fixed:
            continue
        why = failure(results[g], settings)
        if why:
            stats[f"dropped_{why}"] += 1
            failed[g] = why
        else:
            passing.append(g)
    room = max(0, int(settings.candidate_cap) - len(singles) - len(handed))
    final_quota = quotas(room, {s: sum(1 for g in passing if len(g) == s) for s in chosen})
    keep: List[Group] = []
    used = {s: 0 for s in chosen}
    for g in passing:
        if used[len(g)] < final_quota[len(g)]:
            keep.append(g)
            used[len(g)] += 1
    stats["dropped_cap"] = len(passing) - len(keep)
    stats["budget"] = budget
    stats["budget_spent"] = stopped == "budget"
    stats["time_limit_hit"] = stopped == "time"
    sharp = sharp_fold_faces(garment, edges) if failed else np.zeros(garment.n_faces, dtype=bool)
    stats["shortfall"] = shortfall(failed, results, sharp, len(keep), room, n, settings, spent, stopped, budget)
    keep.sort(key=lambda g: (results[g].distortion, len(g), g))

    segments: List[Segment] = []
    for g, fl in singles:
        segments.append(Segment(id=len(segments), garment=garment_label, patches=g, flattening=fl, hand_made=g in hand))
    for g, fl in handed:
        if len(g) > 1:
            segments.append(Segment(id=len(segments), garment=garment_label, patches=g, flattening=fl, hand_made=True))
    for g in keep:
        segments.append(Segment(id=len(segments), garment=garment_label, patches=g, flattening=results[g]))
    segments = with_misfits(segments)
    stats["kept"] = len(segments)
    stats["coverage"] = {str(s): list(v) for s, v in coverage(segments, n).items()}
    stats["time_s"] = time.perf_counter() - t0
    report(1.0, f"{len(segments)} candidate segments kept of {len(results)} groups flattened")
    return SegmentSet(segments=segments, stats=stats)

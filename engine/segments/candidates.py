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
A group that holds a patch or a group already found to break the limits goes after the
others of its size (FAILED_PARTS_LAST): such groups nearly always fail too, and on
garments with pleats or folds most of the search went to them.
When there are more than GROUP_BUDGET connected groups of up to ``segment_max`` patches,
the largest size is lowered and the stats say so.

Flattening: single patches and hand-made groups get all ITERATIONS of ARAP; the other
groups stop at convergence (settings.arap_tolerance) only when they then fail the limits
by more than more iterations could change, so every candidate kept is flattened exactly
as with all iterations (flattener.early_judge; settings.arap_converged_candidates lets the
kept ones stop early too). Work counts in stats["arap_iterations"].

Both garments' searches run at once on one 2-process pool (enumerate_pair; the design's
decompose step): a search is a sequence of batches (CandidateSearch), each decided from
the results of the ones before, so while one garment waits for the end of its batch the
other's keep the second worker busy; each garment's candidates are exactly those of its
search alone.

The search is bounded: at most ``segment_budget`` multi-patch groups are flattened
(default BUDGET_PER_SLOT x candidate_cap), for at most ``segment_time_limit`` seconds
(checked between batches), and progress counts against those bounds. When
the garment yields few multi-patch candidates, stats["shortfall"] says which patches'
groups failed, why (overlap, compression, distortion, not a disk) and what to try.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from ..errors import Cancelled, SettingsError
from ..geometry.flatten import GarmentEdges, NotADiskError, garment_edges
from ..model import Flattening, Garment, PatchLayout, Segment, Settings
from ..settings import BUDGET_PER_SLOT
from ..progress import check
from .choice import group_scores, quotas, select
from .flattener import ITERATIONS, POOL_MIN_SECONDS, SECONDS_PER_FACE, Flattener, GarmentJob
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
# A group that holds a group (or a patch) found to break the limits is tried after those
# that do not: on the gathered skirt 87% of such groups failed, against 23% of the others
# (bench/RESULTS.md "Segments speed"). Read at call time, so the benchmarks can compare.
FAILED_PARTS_LAST = True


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


class CandidateSearch:
    """One garment's candidate search (see the module text) as a sequence of batches, so
    that both garments' searches can share one pool (:func:`run_searches`):
    :meth:`next_batch` gives the tasks to flatten next (None when the search is over),
    :meth:`take` hands their flattenings back, :meth:`result` builds the SegmentSet. The
    batches depend only on what was found, never on the pool or the timing, so a search
    gives the same candidates however it is run.

    hand_made: groups of patch ids picked by the designer; always kept (raises
    SettingsError if one is not connected, NotADiskError if it does not flatten as a disk).
    """

    def __init__(self, garment: Garment, layout: PatchLayout, settings: Settings, garment_label: str = "A",
                 hand_made: Iterable[Iterable[int]] = (), progress=None, cancel=None):
        self.t0 = time.perf_counter()
        self.garment, self.settings, self.label, self.cancel = garment, settings, garment_label, cancel
        self.report = progress or (lambda f, m: None)
        face_patch = np.asarray(layout.face_patch, dtype=np.int64)
        if len(face_patch) != garment.n_faces:
            raise SettingsError(f"the layout has {len(face_patch)} face labels for a garment of "
                                f"{garment.n_faces} faces")
        self.face_patch = face_patch
        self.n = n = int(layout.n_patches)
        self.edges: GarmentEdges = garment_edges(garment)
        adjacency = patch_adjacency(garment, face_patch, self.edges)
        for p in range(n):
            adjacency.setdefault(p, set())
        self.hand = _normalise_hand_made(hand_made, n, adjacency)
        self.report(0.0, "counting connected patch groups")
        self.max_size, self.counted, self.notes = _choose_max_size(adjacency, settings, cancel)
        self.min_size = min_size = max(2, int(settings.segment_min))
        self.report(0.0, f"measuring {self.counted} connected patch groups")
        self.table = table = group_table(garment, face_patch, adjacency, self.max_size, self.edges, cancel)
        self.hand_set = set(self.hand)
        in_range = (table.size >= min_size) & (table.size <= self.max_size)
        in_range &= np.array([g not in self.hand_set for g in table.groups], dtype=bool)
        self.in_range = in_range
        self.eligible = eligible = in_range & (table.euler == 1)  # V - E + F = 1: a disk (connected groups)

        self.room = max(0, int(settings.candidate_cap) - n - len(self.hand))
        flatten_slots = int(np.ceil(FLATTEN_FACTOR * self.room))
        self.report(0.0, "choosing patch groups spread over the garment")
        self.chosen = select(table, adjacency, eligible, (min_size, self.max_size), flatten_slots, cancel)
        self.planned = quotas(self.room, {s: len(rows) for s, rows in self.chosen.items()})
        self.budget = search_budget(settings)
        # the real bound on flattenings: every patch, the hand-made groups, the budget (or
        # the pool, when it is smaller)
        self.bound = n + len(self.hand) + min(self.budget, int(eligible.sum()))
        self.done_count = 0
        self.found = 0  # multi-patch groups passing the limits so far
        self.shown = 0.0
        self.t_search: Optional[float] = None  # when the multi-patch search started
        self.results: Dict[Group, Optional[Flattening]] = {}
        self.reasons: Dict[Group, str] = {}
        self.why: Dict[Group, str] = {}  # failure() of each flattening ("" passes), judged once
        self.queue: Dict[int, List[int]] = {}  # per size, rows of the table in the order tried
        self.head: Dict[int, int] = {}  # per size, how many of its queue were given
        self.per_patch = patch_faces(face_patch)
        self.faces = np.asarray(garment.faces, dtype=np.int64)
        self.adjacency = adjacency
        self.phase = "start"  # then "singles" (in flight), "search", "over"
        self.batch: List[Group] = []
        self.spent = 0  # multi-patch groups flattened, against the budget
        self.stopped = ""  # "budget" or "time" when the search stopped on a bound, not its goal

    def estimate_s(self) -> float:
        """Seconds the whole search would take serially, from the faces it will flatten
        (SECONDS_PER_FACE): whether a pool pays."""
        per_patch = self.garment.n_faces / max(self.n, 1)
        planned = self.n + sum(size * k for size, k in self.planned.items())
        return SECONDS_PER_FACE * per_patch * planned

    def done(self, k: int) -> None:
        """k more groups flattened. The bar shows work against the bound, time against
        the time limit, or candidates found against the room, whichever is furthest:
        each only grows, so it never goes back, and it reaches the end whether the
        search stops on its goal or on its budget."""
        self.done_count += k
        limit = self.settings.segment_time_limit
        timed = (time.perf_counter() - self.t_search) / limit if self.t_search is not None and limit > 0 else 0.0
        found = min(self.found, self.room) / self.room if self.room else 0.0
        self.shown = max(self.shown, min(0.99, max(self.done_count / max(self.bound, 1), timed, found)))
        self.report(self.shown, f"flattened {self.done_count} of at most {self.bound} patch groups, "
                                f"{self.found} of {self.room} candidates found")

    def _task(self, g: Group, full: bool):
        """full: all ARAP iterations (the groups always kept), else it may stop at
        convergence where that cannot change which groups are kept (flattener.early_judge)."""
        if not WARM_START or len(g) < 2:
            return g, None, full
        singles = {p: self.results[(p,)] for p in g if self.results.get((p,)) is not None}
        return g, group_warm_start(self.faces, self.per_patch, g, singles, self.adjacency), full

    def next_batch(self) -> Optional[List[Any]]:
        """The tasks to flatten next, or None when the search is over."""
        check(self.cancel)
        if self.phase == "start":
            self.phase = "singles"
            self.report(0.0, f"flattening {self.n} patches")
            self.batch = [(p,) for p in range(self.n)] + [g for g in self.hand if len(g) > 1]
            return [self._task(g, True) for g in self.batch]
        if self.phase == "singles":
            self.phase = "search"
            self.score = group_scores(self.table)
            # Each size's groups in priority order, a batch at a time, until every size has
            # its share of the room passing the limits. When groups fail, the next ones of
            # their size take their place: first the reserve chosen above, then the groups
            # not chosen, best proxy score first.
            for s in self.chosen:
                picked = set(self.chosen[s])
                rest = [int(r) for r in np.flatnonzero(self.eligible & (self.table.size == s)) if int(r) not in picked]
                self.queue[s] = list(self.chosen[s]) + sorted(rest, key=lambda r: (self.score[r], r))
            self.head = {s: 0 for s in self.chosen}
            self.passed = {s: 0 for s in self.chosen}
            self.members = self.table.members > 0.5  # (N, n) bool
            self.tainted = np.zeros(len(self.table.groups), dtype=bool)  # holds a group known to fail
            for p in range(self.n):
                if self.results.get((p,)) is not None and self.why[(p,)]:
                    self._taint((p,))
            self.t_search = time.perf_counter()
        if self.phase != "search":
            return None
        queue, head, passed, chosen = self.queue, self.head, self.passed, self.chosen
        # a size whose groups run out before its share passes gives the rest away
        room_quota = quotas(self.room, {s: passed[s] + len(queue[s]) - head[s] for s in chosen})
        want = {s: min(room_quota[s] - passed[s], len(queue[s]) - head[s]) for s in chosen}
        if not any(w > 0 for w in want.values()):
            self.phase = "over"
            return None
        self.stopped = _bound_reached(self.spent, self.budget, time.perf_counter() - self.t_search, self.settings)
        if self.stopped:
            self.notes.append(f"the candidate search stopped at its "
                              f"{BOUNDS[self.stopped].format(budget=self.budget, s=self.settings)} "
                              f"with {sum(passed.values())} of {self.room} candidates found")
            self.phase = "over"
            return None
        if FAILED_PARTS_LAST:
            for s in chosen:  # stable: each part keeps its priority order
                rest = queue[s][head[s]:]
                if self.tainted[rest].any():
                    queue[s][head[s]:] = [r for r in rest if not self.tainted[r]] + [r for r in rest if self.tainted[r]]
        batch: List[Group] = []
        size = min(BATCH, self.budget - self.spent)
        while len(batch) < size and any(w > 0 for w in want.values()):
            for s in sorted(want):  # round robin over the sizes
                if want[s] > 0 and len(batch) < size:
                    batch.append(self.table.groups[queue[s][head[s]]])
                    head[s] += 1
                    want[s] -= 1
        self.batch = batch
        self.spent += len(batch)
        return [self._task(g, False) for g in batch]

    def take(self, results: Iterable[Tuple[Group, Optional[Flattening], str]]) -> None:
        """The flattenings of the last batch (in any order)."""
        for g, fl, why in results:
            self.results[g] = fl
            self.why[g] = failure(fl, self.settings)
            if fl is None:
                self.reasons[g] = why
        if self.phase == "search":
            for g in self.batch:
                if self.results[g] is None:
                    continue
                if self.why[g]:
                    self._taint(g)
                else:
                    self.passed[len(g)] += 1
            self.found = sum(self.passed.values())

    def _taint(self, group: Group) -> None:
        """Mark the groups holding ``group`` (which breaks the limits) to be tried last."""
        self.tainted |= self.members[:, list(group)].all(axis=1)

    def result(self, workers: int, arap_iterations: int) -> SegmentSet:
        """The candidates, once :meth:`next_batch` has said the search is over."""
        settings, garment, n, results, notes = self.settings, self.garment, self.n, self.results, self.notes
        table, hand, hand_set = self.table, self.hand, self.hand_set
        not_disk = int((self.in_range & (table.euler != 1)).sum())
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
            max_size=self.max_size,
            max_size_asked=int(settings.segment_max),
            counted=self.counted,
            workers=workers,
            arap_iterations=arap_iterations,
            notes=notes,
        )
        unflattened = int(self.eligible.sum()) - sum(1 for g in results
                                                     if len(g) >= self.min_size and g not in hand_set)
        if unflattened > 0:
            notes.append(
                f"flattened {len(results)} of {self.counted} connected groups, chosen for coverage from cheap "
                f"measures of all of them; the cap is {settings.candidate_cap}"
            )

        singles = []
        for p in range(n):
            fl = results.get((p,))
            if fl is None:
                notes.append(f"patch {p} is not a disk ({self.reasons.get((p,), '?')}): it has no candidate of its own")
            else:
                singles.append(((p,), fl))
        handed = []
        for g in hand:
            fl = results[g]
            if fl is None:
                raise NotADiskError(f"hand-made segment {list(g)} cannot be flattened: {self.reasons[g]}")
            handed.append((g, fl))
        fixed = {g for g, _ in singles} | set(hand)

        # Keep, per size, the first passing groups in priority order up to the size's share of
        # the room; room a size cannot use goes to the others' next passing groups.
        passing: List[Group] = []
        failed: Dict[Group, str] = {}  # multi-patch group -> why it was dropped
        queue, head = self.queue, self.head
        for r in (r for sz in sorted(queue) for r in queue[sz][: head[sz]]):
            g = table.groups[r]
            if g in fixed:
                continue
            why = self.why[g]
            if why:
                stats[f"dropped_{why}"] += 1
                failed[g] = why
            else:
                passing.append(g)
        room = max(0, int(settings.candidate_cap) - len(singles) - len(handed))
        final_quota = quotas(room, {s: sum(1 for g in passing if len(g) == s) for s in self.chosen})
        keep: List[Group] = []
        used = {s: 0 for s in self.chosen}
        for g in passing:
            if used[len(g)] < final_quota[len(g)]:
                keep.append(g)
                used[len(g)] += 1
        stats["dropped_cap"] = len(passing) - len(keep)
        stats["budget"] = self.budget
        stats["budget_spent"] = self.stopped == "budget"
        stats["time_limit_hit"] = self.stopped == "time"
        sharp = sharp_fold_faces(garment, self.edges) if failed else np.zeros(garment.n_faces, dtype=bool)
        stats["shortfall"] = shortfall(failed, results, sharp, len(keep), room, n, settings, self.spent, self.stopped,
                                       self.budget)
        keep.sort(key=lambda g: (results[g].distortion, len(g), g))

        label = self.label
        segments: List[Segment] = []
        for g, fl in singles:
            segments.append(Segment(id=len(segments), garment=label, patches=g, flattening=fl, hand_made=g in hand))
        for g, fl in handed:
            if len(g) > 1:
                segments.append(Segment(id=len(segments), garment=label, patches=g, flattening=fl, hand_made=True))
        for g in keep:
            segments.append(Segment(id=len(segments), garment=label, patches=g, flattening=results[g]))
        segments = with_misfits(segments)
        stats["kept"] = len(segments)
        stats["coverage"] = {str(s): list(v) for s, v in coverage(segments, n).items()}
        stats["time_s"] = time.perf_counter() - self.t0
        self.report(1.0, f"{len(segments)} candidate segments kept of {len(results)} groups flattened")
        return SegmentSet(segments=segments, stats=stats)


def _serially(search: CandidateSearch, flattener: Flattener, cancel, tasks=None) -> None:
    """Run ``search`` to its end on ``flattener``, here; tasks: a batch already given and
    not yet taken."""
    tasks = search.next_batch() if tasks is None else tasks
    while tasks is not None:
        search.take(flattener.run(search.label, tasks, cancel, search.done))
        tasks = search.next_batch()


def _interleaved(searches: List[CandidateSearch], flattener: Flattener, cancel, in_flight) -> None:
    """Run the searches to their end on the flattener's pool, each with one batch in
    flight: when a search's batch is all back it gets its next one, while the others'
    chunks keep the workers busy. in_flight: {search index: [tasks, results so far,
    chunks still out]}, filled here (what is left in it when the pool fails is redone)."""

    def give(i: int) -> None:
        tasks = searches[i].next_batch()
        while tasks is not None and not tasks:  # nothing to flatten (a garment of no patches)
            searches[i].take([])
            tasks = searches[i].next_batch()
        if tasks is not None:
            in_flight[i] = [tasks, [], flattener.submit(searches[i].label, tasks, i)]

    for i in range(len(searches)):
        give(i)
    while in_flight:
        for i, results, k in flattener.finished(cancel):
            entry = in_flight[i]
            entry[1].extend(results)
            entry[2] -= 1
            searches[i].done(k)
            if entry[2] == 0:
                del in_flight[i]
                searches[i].take(entry[1])
                give(i)


def run_searches(searches: List[CandidateSearch], flattener: Flattener, cancel=None) -> None:
    """Run the searches to their end: together on the flattener's pool when it has one,
    else one after the other here. A pool that fails is given up, and the searches go
    on here from where they were (the batches in flight are flattened again)."""
    in_flight: Dict[int, list] = {}
    if flattener.parallel and flattener.start_pool():
        try:
            _interleaved(searches, flattener, cancel, in_flight)
            return
        except Cancelled:
            raise
        except Exception:
            flattener.close()
            flattener.workers = 1
    for i, search in enumerate(searches):
        _serially(search, flattener, cancel, in_flight[i][0] if i in in_flight else None)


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
    """Candidate segments of one garment from its patch layout (see the module text and
    :class:`CandidateSearch`). parallel: allow a 2-process pool (it is used only when
    there is enough work)."""
    search = CandidateSearch(garment, layout, settings, garment_label, hand_made, progress, cancel)
    return _run([search], settings, cancel, parallel)[0]


def enumerate_pair(garments: Sequence[Tuple[Garment, PatchLayout, str, Any]], settings: Settings, cancel=None,
                   parallel: bool = True) -> List[SegmentSet]:
    """Candidate segments of several garments at once: (garment, layout, label,
    progress) each. Their searches share one pool, so neither garment's batch ends leave
    a worker idle; each garment's candidates are those :func:`enumerate_segments` gives."""
    searches = [CandidateSearch(g, lay, settings, label, (), prog, cancel) for g, lay, label, prog in garments]
    return _run(searches, settings, cancel, parallel)


def _run(searches: List[CandidateSearch], settings: Settings, cancel, parallel: bool) -> List[SegmentSet]:
    pool_pays = sum(s.estimate_s() for s in searches) >= POOL_MIN_SECONDS
    jobs = {s.label: GarmentJob.of(s.garment, s.face_patch) for s in searches}
    flattener = Flattener(jobs, ITERATIONS, parallel and pool_pays, settings.arap_tolerance, settings)
    try:
        run_searches(searches, flattener, cancel)
    finally:
        flattener.close()
    return [s.result(flattener.workers, flattener.arap_iterations[s.label]) for s in searches]

"""Candidate segments (Section 4.1): connected groups of patches, flattened and scored.

Every single patch is a candidate and is always kept (so that some choice of candidates
partitions the garment), and so is every group the designer picked by hand. Connected
groups of ``segment_min..segment_max`` patches are kept when they are disks, do not
overlap in 2D, and stay within ``max_distortion`` and ``max_compression``; the least
distorted are kept up to ``candidate_cap`` in all (the paper's and the authors' rule).

Search: flattening every connected group of up to 6 of 30 patches (10^4 groups) is far
too slow, so groups are grown best first. A group waits in a queue with the distortion
of the parent it was grown from (a parent plus one neighbour patch); the least distorted
are flattened first, warm-started from the parent's and the new patch's flattenings. The
search stops when 1.5x the free slots have passed the limits, or after
FLATTEN_BUDGET_PER_CAP flattenings per slot. A group that is not a disk is grown, but
only by a patch it encloses (filling a one-patch hole gives a disk; a ring of patches
around a leg never becomes one; holes of several patches are missed); a group beyond
WEAK_FACTOR times a limit is not (adding patches seldom makes a surface more developable). When there are
more than GROUP_BUDGET connected groups of up to ``segment_max`` patches, the largest
size is lowered and the stats say so.
"""

from __future__ import annotations

import heapq
import multiprocessing
import os
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Tuple

import numpy as np

from .errors import Cancelled, SettingsError
from .flatten import GarmentEdges, NotADiskError, flatten_faces, garment_edges, union_warm_start
from .model import Flattening, Garment, PatchLayout, Segment, Settings
from .patch_graph import Group, count_groups, group_faces, is_connected, patch_adjacency, patch_faces
from .progress import check

GROUP_BUDGET = 20000  # connected groups counted before the largest size is lowered
WEAK_FACTOR = 2.0  # groups beyond this multiple of the limits are not grown further
ITERATIONS = 30  # ARAP iterations from LSCM (single patches, hand-made groups)
WARM_ITERATIONS = 10  # ARAP iterations from the parent group + added patch start map
FLATTEN_BUDGET_PER_CAP = 4  # flatten at most this many groups per candidate slot
NON_DISK_COST = 0.2  # budget share of a group found not to be a disk (no flattening)
STOP_MARGIN = 1.5  # stop growing once this many times the free slots pass the limits
POOL_MIN_SECONDS = 6.0  # estimated serial work below which a process pool costs more than it saves
WORKERS = 2
WATCHDOG_S = 90.0  # a pool with no chunk done for this long is given up for serial work
CHUNK = 8
# Groups flattened per round, the same with or without a pool so results do not depend on
# it: big enough to keep two workers busy, small enough to follow the best-first order.
BATCH = 64


@dataclass
class SegmentSet:
    """The candidates of one garment.

    segments: ids 0..n-1 in list order: single patches (by patch id), then hand-made
    groups (as given), then the other kept groups, least distorted first.
    stats: enumerated (groups examined: flattened, or found not to be disks), disk (of
    those, flattened as disks), kept, dropped_not_disk, dropped_distortion,
    dropped_compression, dropped_overlap, dropped_cap (passed the limits but over the
    cap), unexplored (groups still queued when the search stopped), max_size (the largest
    group size used; max_size_asked is settings.segment_max), counted (connected groups up to that size: what exhaustive
    enumeration would examine), time_s, workers (1 or 2 processes), notes (for the user).
    """

    segments: List[Segment] = field(default_factory=list)
    stats: Dict[str, Any] = field(default_factory=dict)


# --- flattening a group, in this process or in a pool worker --------------------------

_STATE: Dict[str, Any] = {}


def _init_state(vertices: np.ndarray, faces: np.ndarray, face_patch: np.ndarray, iterations: int) -> None:
    garment = Garment(name="worker", vertices=vertices, faces=faces)
    _STATE.update(
        garment=garment,
        face_patch=face_patch,
        per_patch=patch_faces(face_patch),
        edges=garment_edges(garment),
        iterations=iterations,
    )


def _flatten_group(task) -> Tuple[Group, Optional[Flattening], str]:
    """task: (group, parts) where parts are (vertex_ids, uv) flattenings covering the
    group (its parent and the added patch) for a warm start, or None for a cold start."""
    group, parts = task
    s = _STATE
    faces = group_faces(s["per_patch"], group)
    try:
        warm, iterations = None, s["iterations"]
        if parts:
            ids = np.unique(s["garment"].faces[faces].reshape(-1))
            warm = union_warm_start(ids, parts)
            if warm is not None:
                iterations = WARM_ITERATIONS
        fl = flatten_faces(s["garment"], faces, s["face_patch"], iterations=iterations, warm_start=warm, edges=s["edges"])
    except NotADiskError as exc:
        return group, None, str(exc)
    return group, fl, ""


def _flatten_chunk(tasks) -> List[Tuple[Group, Optional[Flattening], str]]:
    return [_flatten_group(t) for t in tasks]


class _Flattener:
    """Flattens lists of groups, on a 2-process pool when there is enough work, else here.
    A pool that fails (no fork server, pickling, a killed worker) falls back to serial."""

    def __init__(self, garment: Garment, face_patch: np.ndarray, iterations: int, parallel: bool):
        self.args = (
            np.asarray(garment.vertices, dtype=float),
            np.asarray(garment.faces, dtype=np.int64),
            np.asarray(face_patch, dtype=np.int64),
            iterations,
        )
        self.local_ready = False
        self.pool: Optional[ProcessPoolExecutor] = None
        self.parallel = parallel and (os.cpu_count() or 1) > 1
        self.workers = 1

    def _start_pool(self) -> None:
        self.parallel = False  # one attempt only
        try:
            methods = multiprocessing.get_all_start_methods()
            if "fork" in methods and threading.current_thread() is threading.main_thread() and threading.active_count() == 1:
                ctx = multiprocessing.get_context("fork")  # one thread: forking is safe and instant
            elif "forkserver" in methods:
                # Called from a worker thread (the GUI): never fork a threaded process.
                ctx = multiprocessing.get_context("forkserver")
                ctx.set_forkserver_preload(["engine.segments"])
            else:
                ctx = multiprocessing.get_context("spawn")
            self.pool = ProcessPoolExecutor(max_workers=WORKERS, mp_context=ctx, initializer=_init_state, initargs=self.args)
            self.workers = WORKERS
        except Exception:
            self.pool = None

    def _local(self, groups, cancel, done):
        if not self.local_ready:
            _init_state(*self.args)
            self.local_ready = True
        out = []
        for g in groups:
            check(cancel)
            out.append(_flatten_group(g))
            done(1)
        return out

    def run(self, groups: List[Group], cancel, done) -> List[Tuple[Group, Optional[Flattening], str]]:
        if self.pool is None and self.parallel and len(groups) >= 2 * CHUNK:
            self._start_pool()
        if self.pool is None or len(groups) < 2 * CHUNK:
            return self._local(groups, cancel, done)
        chunks = [groups[i : i + CHUNK] for i in range(0, len(groups), CHUNK)]
        try:
            pending = {self.pool.submit(_flatten_chunk, c): len(c) for c in chunks}
            out = []
            last = time.perf_counter()
            while pending:
                finished, _ = wait(list(pending), timeout=0.2, return_when=FIRST_COMPLETED)
                if finished:
                    last = time.perf_counter()
                elif time.perf_counter() - last > WATCHDOG_S:
                    raise TimeoutError("the process pool stopped answering")
                if cancel is not None and cancel.is_set():
                    for f in pending:
                        f.cancel()
                    raise Cancelled("cancelled by the user")
                for f in finished:
                    out.extend(f.result())
                    done(pending.pop(f))
            return out
        except Cancelled:
            raise
        except Exception:
            self.close()
            self.workers = 1
            return self._local(groups, cancel, done)

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=False, cancel_futures=True)
            self.pool = None


# --- the enumeration ------------------------------------------------------------------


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
        notes.append(f"more than {GROUP_BUDGET} connected groups of up to {size} patches: largest group size lowered to {size - 1}")
        size -= 1


def _is_weak(fl: Flattening, settings: Settings) -> bool:
    return fl.distortion > WEAK_FACTOR * settings.max_distortion or fl.compression < WEAK_FACTOR * settings.max_compression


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

    room = max(0, int(settings.candidate_cap) - n - len(hand))
    budget = n + len(hand) + FLATTEN_BUDGET_PER_CAP * max(room, 1)
    expected = min(counted, budget)
    done_count = [0]

    def done(k: int) -> None:
        done_count[0] += k
        report(min(0.99, done_count[0] / max(expected, 1)), f"flattened {done_count[0]} of at most {expected} patch groups")

    flattener = _Flattener(garment, face_patch, ITERATIONS, False)
    results: Dict[Group, Optional[Flattening]] = {}
    reasons: Dict[Group, str] = {}

    def flatten(tasks) -> List[Tuple[Group, Optional[Flattening], str]]:
        out = sorted(flattener.run(tasks, cancel, done), key=lambda r: r[0])
        for g, fl, why in out:
            results[g] = fl
            if fl is None:
                reasons[g] = why
        return out

    # Best first: a group waits with the distortion of the parent that found it (a
    # non-disk parent passes on its own priority); the least distorted are flattened
    # first, so the enumeration can stop once the cap is filled with room to spare.
    heap: List[Tuple[float, Group, Optional[Group]]] = []
    queued = set()
    accepted = 0
    exhausted = False

    def grow(g: Group, priority: float, disk: bool = True) -> None:
        if len(g) >= max_size:
            return
        members = set(g)
        for p in sorted({q for m in g for q in adjacency[m]} - members):
            if not disk and not adjacency[p] <= members:
                continue  # a non-disk is grown only by a patch it encloses (filling its hole)
            child = tuple(sorted(members | {p}))
            if child not in queued:
                queued.add(child)
                heapq.heappush(heap, (priority, child, g))

    def passes(fl: Optional[Flattening]) -> bool:
        return (
            fl is not None
            and not fl.overlapping
            and fl.distortion <= settings.max_distortion
            and fl.compression >= settings.max_compression
        )

    try:
        report(0.0, f"flattening {n} patches")
        priority_of: Dict[Group, float] = {}
        t_single = time.perf_counter()
        singles_out = flatten([((p,), None) for p in range(n)])
        # Estimate the rest from the patches' time: a group of s patches costs ~s patches
        # (warm-started groups run a third of the iterations; count them as half).
        per_patch_s = (time.perf_counter() - t_single) / max(n, 1)
        mean_size = 0.5 * (2 + max_size)
        estimate = 0.5 * per_patch_s * mean_size * max(expected - n, 0)
        flattener.parallel = parallel and estimate >= POOL_MIN_SECONDS and (os.cpu_count() or 1) > 1
        for g, fl, _ in singles_out:
            priority_of[g] = fl.distortion if fl is not None else 0.0
            if fl is None or not _is_weak(fl, settings):
                grow(g, priority_of[g], fl is not None)
        while heap:
            check(cancel)
            flattened = sum(1 for fl in results.values() if fl is not None)
            # Non-disks cost a topology check only, so they count against the budget
            # lightly; rings of patches around a leg otherwise stop the search early.
            spent = flattened + NON_DISK_COST * (len(results) - flattened)
            if accepted >= STOP_MARGIN * room or spent >= budget:
                exhausted = True
                break
            batch = []
            while heap and len(batch) < min(BATCH, max(1, int(budget - spent))):
                _, child, parent = heapq.heappop(heap)
                added = (set(child) - set(parent)).pop()
                parts = None
                if results.get(parent) is not None and results.get((added,)) is not None:
                    pf, af = results[parent], results[(added,)]
                    parts = [(pf.vertex_ids, pf.uv), (af.vertex_ids, af.uv)]
                batch.append((child, parts, priority_of[parent]))
            for (g, fl, _), (_, _, inherited) in zip(flatten([(c, p) for c, p, _ in batch]), sorted(batch, key=lambda t: t[0])):
                priority_of[g] = fl.distortion if fl is not None else inherited
                if len(g) >= min_size and passes(fl):
                    accepted += 1
                if fl is None or not _is_weak(fl, settings):
                    grow(g, priority_of[g], fl is not None)
        extra = [(g, None) for g in hand if g not in results]
        flatten(extra)
    finally:
        flattener.close()
    if exhausted and heap:
        notes.append(
            f"stopped after {len(results)} of {counted} connected groups: the least distorted fill the cap of {settings.candidate_cap}"
        )

    stats: Dict[str, Any] = dict(
        enumerated=len(results),
        disk=sum(1 for fl in results.values() if fl is not None),
        kept=0,
        dropped_not_disk=0,
        dropped_distortion=0,
        dropped_compression=0,
        dropped_overlap=0,
        dropped_cap=0,
        max_size=max_size,
        max_size_asked=int(settings.segment_max),
        counted=counted,
        workers=flattener.workers,
        notes=notes,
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

    pool = []
    for g, fl in results.items():
        if g in fixed or len(g) < min_size:
            continue
        if fl is None:
            stats["dropped_not_disk"] += 1
        elif fl.overlapping:
            stats["dropped_overlap"] += 1
        elif fl.distortion > settings.max_distortion:
            stats["dropped_distortion"] += 1
        elif fl.compression < settings.max_compression:
            stats["dropped_compression"] += 1
        else:
            pool.append((fl.distortion, g, fl))
    pool.sort(key=lambda item: (item[0], len(item[1]), item[1]))
    room = max(0, int(settings.candidate_cap) - len(singles) - len(handed))
    stats["unexplored"] = len(heap)
    stats["dropped_cap"] = max(0, len(pool) - room)
    chosen = [(g, fl) for _, g, fl in pool[:room]]

    segments: List[Segment] = []
    for g, fl in singles:
        segments.append(Segment(id=len(segments), garment=garment_label, patches=g, flattening=fl, hand_made=g in hand))
    for g, fl in handed:
        if len(g) > 1:
            segments.append(Segment(id=len(segments), garment=garment_label, patches=g, flattening=fl, hand_made=True))
    for g, fl in chosen:
        segments.append(Segment(id=len(segments), garment=garment_label, patches=g, flattening=fl))
    stats["kept"] = len(segments)
    stats["time_s"] = time.perf_counter() - t0
    report(1.0, f"{len(segments)} candidate segments kept of {len(results)} groups")
    return SegmentSet(segments=segments, stats=stats)

"""Candidate segments (Section 4.1): connected groups of patches, flattened and scored.

Every single patch is a candidate and is always kept (so that some choice of candidates
partitions the garment), and so is every group the designer picked by hand. Connected
groups of ``segment_min..segment_max`` patches are kept when they are disks, do not
overlap in 2D, and stay within ``max_distortion`` and ``max_compression``, up to
``candidate_cap`` in all.

Which groups: the matching program must tile both garments exactly with candidates, so
the candidates must be spread over the garment at every size, not crowded around its
flattest patches (the authors' rule, keep the least distorted, does that). All connected
groups (10^3..10^4 for 30 patches) are measured without flattening (patch_graph.group_table:
Euler characteristic, |Gaussian curvature| inside, compactness perimeter^2 / area) and
ranked within their size by curvature and compactness. The free slots are split evenly
over the sizes 2..segment_max. Each size takes groups chosen greedily for coverage: the
next group is the one whose patches the groups of its size chosen so far cover least, plus
its score (optionally, first the groups of PARTITIONS seeded random greedy partitions of
the garment into large blocky groups, up to PARTITION_SHARE of its slots; off by default).
FLATTEN_FACTOR times the slots are chosen; they are flattened in priority order until
each size has its share passing the limits, and groups that fail leave room to the next.
When there are more than GROUP_BUDGET connected groups of up to ``segment_max`` patches,
the largest size is lowered and the stats say so.

The search is bounded: at most ``segment_budget`` multi-patch groups are flattened
(default BUDGET_PER_SLOT x candidate_cap), for at most ``segment_time_limit`` seconds
(checked between batches), and progress counts against those bounds. When
the garment yields few multi-patch candidates, stats["shortfall"] says which patches'
groups failed, why (overlap, compression, distortion, not a disk) and what to try.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Tuple

import numpy as np

from ..errors import Cancelled, SettingsError
from ..geometry.flatten import GarmentEdges, NotADiskError, flatten_faces, garment_edges
from ..model import Flattening, Garment, PatchLayout, Segment, Settings
from ..settings import BUDGET_PER_SLOT
from .patch_graph import (
    Group, GroupTable, count_groups, group_faces, group_table, is_connected, patch_adjacency, patch_faces)
from ..progress import check
from .misfit import with_misfits

GROUP_BUDGET = 20000  # connected groups counted before the largest size is lowered
ITERATIONS = 30  # ARAP iterations from LSCM
FLATTEN_FACTOR = 1.4  # groups chosen for flattening per free candidate slot (reserve for rejects)
CURVATURE_WEIGHT = 0.5  # share of the |Gaussian curvature| rank in the proxy score (rest: compactness)
SCORE_WEIGHT = 2.0  # proxy score (0..1) against mean coverage count in the greedy choice
# Seeded random partitions of the garment whose groups are chosen first. Off: on the
# bundled pair and skirt + leggins they lowered the LP bound but made the matching program
# harder (worse solutions in 30 s, once none at all) than coverage balancing alone.
PARTITIONS = 0
PARTITION_SHARE = 0.5  # at most this share of a size's slots from the partitions
PARTITION_NOISE = 1.0  # random noise added to the score when growing a partition
PARTITION_SEED = 0
POOL_MIN_SECONDS = 6.0  # estimated serial work below which a process pool costs more than it saves
WORKERS = 2
WATCHDOG_S = 90.0  # a pool with no chunk done for this long is given up for serial work
CHUNK = 8
# Fewer multi-patch candidates than this share of the free slots is a shortfall, which
# the stats explain (which patches' groups fail, why, and what to try).
FEW_SHARE = 0.5
# Groups flattened per round, the same with or without a pool so results do not depend on
# it: big enough to keep two workers busy, small enough to stop soon after the cap is met.
BATCH = 64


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
    segment_time_limit), shortfall (None, or the explanation of few
    multi-patch candidates: see :func:`shortfall`).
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


def _flatten_group(group: Group) -> Tuple[Group, Optional[Flattening], str]:
    s = _STATE
    faces = group_faces(s["per_patch"], group)
    try:
        fl = flatten_faces(s["garment"], faces, s["face_patch"], iterations=s["iterations"], edges=s["edges"])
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
        from ..kernels.jit import sole_thread

        self.parallel = False  # one attempt only
        try:
            methods = multiprocessing.get_all_start_methods()
            if "fork" in methods and threading.current_thread() is threading.main_thread() and sole_thread():
                ctx = multiprocessing.get_context("fork")  # one thread: forking is safe and instant
            elif "forkserver" in methods:
                # Called from a worker thread (the GUI): never fork a threaded process.
                ctx = multiprocessing.get_context("forkserver")
                ctx.set_forkserver_preload(["engine.segments.candidates"])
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


def _quotas(total: int, available: Dict[int, int]) -> Dict[int, int]:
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


def _group_scores(table: GroupTable) -> np.ndarray:
    """Proxy cost of every group in [0, 1] (lower is better), within its size: the rank of
    its |Gaussian curvature| (developability) and of its compactness (blocky groups match
    the 4- and 5-gon panels best)."""
    return CURVATURE_WEIGHT * _percentile_within_size(table.curvature, table.size) + (
        1.0 - CURVATURE_WEIGHT
    ) * _percentile_within_size(table.compactness, table.size)


def _partitions(table: GroupTable, adjacency, eligible: np.ndarray, score: np.ndarray,
                sizes: Tuple[int, int], count: int, cancel) -> List[List[int]]:
    """``count`` partitions of the garment's patches into eligible groups, each grown by a
    seeded random greedy: take the uncovered patch with the fewest uncovered neighbours,
    give it the best (score + noise) eligible group of the partition's target size (or
    smaller) among the uncovered patches, repeat. Patches left alone stay single patches.
    Returns, per partition, the table rows of its groups."""
    members = table.members
    n = members.shape[1]
    lo, hi = sizes
    big = list(range(max(lo, hi - 2), hi + 1))
    out = []
    for k in range(count):
        check(cancel)
        rng = np.random.default_rng(PARTITION_SEED + k)
        covered = np.zeros(n)
        noise = rng.uniform(0.0, PARTITION_NOISE, len(score))
        tie = rng.permutation(n)
        rows = []
        free_rows = eligible.copy()
        while covered.sum() < n:
            uncovered = np.where(covered == 0)[0]
            nb = np.array([sum(1 for q in adjacency[p] if covered[q] == 0) for p in uncovered])
            seed = uncovered[np.lexsort((tie[uncovered], nb))[0]]
            free_rows &= (members @ covered) == 0
            cand = free_rows & (members[:, seed] > 0)
            target = int(rng.choice(big))
            picked = None
            for t in range(target, lo - 1, -1):
                rows_t = np.where(cand & (table.size == t))[0]
                if len(rows_t):
                    picked = int(rows_t[np.argmin(score[rows_t] + noise[rows_t])])
                    break
            if picked is None:
                covered[seed] = 1.0
                continue
            rows.append(picked)
            covered += members[picked]
        out.append(rows)
    return out


def _select(table: GroupTable, adjacency, eligible: np.ndarray, sizes: Tuple[int, int], total: int,
            cancel) -> Dict[int, List[int]]:
    """Table rows to flatten, per size, in priority order: groups of PARTITIONS exact
    partitions of the garment first (none by default), then a greedy
    that balances coverage: each next group of a size is the one whose patches are the
    least covered by the groups of that size chosen so far (mean count), plus
    SCORE_WEIGHT times its proxy score. (Forcing the least covered patch in first raised
    the minimum coverage a little but gave worse matchings on both test pairs.) ``total`` slots are split evenly over the sizes."""
    lo, hi = sizes
    members = table.members
    score = _group_scores(table)
    available = {s: int((eligible & (table.size == s)).sum()) for s in range(lo, hi + 1)}
    quota = _quotas(total, available)
    chosen: Dict[int, List[int]] = {s: [] for s in quota}
    taken = np.zeros(len(table.groups), dtype=bool)
    if hi >= lo:
        for rows in _partitions(table, adjacency, eligible, score, sizes, PARTITIONS, cancel):
            for r in rows:
                s = int(table.size[r])
                if not taken[r] and len(chosen[s]) < PARTITION_SHARE * quota[s]:
                    chosen[s].append(r)
                    taken[r] = True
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


def search_budget(settings: Settings) -> int:
    """Most multi-patch groups the search flattens: ``settings.segment_budget``, or
    BUDGET_PER_SLOT x candidate_cap when it is 0."""
    b = int(settings.segment_budget)
    if b < 0:
        raise SettingsError(f"segment_budget = {b}: give a number of patch groups, or 0 for "
                            f"{BUDGET_PER_SLOT} x the candidate cap")
    return b or BUDGET_PER_SLOT * int(settings.candidate_cap)


_BOUNDS = {"budget": "budget of {budget} flattened patch groups (segment_budget)",
           "time": "time limit of {s.segment_time_limit:g} s (segment_time_limit)"}


def _bound_reached(spent: int, budget: int, elapsed: float, settings: Settings) -> str:
    """"budget" when ``spent`` groups use the budget up, "time" when ``elapsed`` seconds of
    search pass settings.segment_time_limit (when set), else ""."""
    if spent >= budget:
        return "budget"
    if settings.segment_time_limit > 0 and elapsed >= settings.segment_time_limit:
        return "time"
    return ""


def failure(fl: Optional[Flattening], settings: Settings) -> str:
    """Why a flattened group is dropped ("not_disk", "overlap", "distortion",
    "compression"), checked in that order, or "" when it passes the limits."""
    if fl is None:
        return "not_disk"
    if fl.overlapping:
        return "overlap"
    if fl.distortion > settings.max_distortion:
        return "distortion"
    if fl.compression < settings.max_compression:
        return "compression"
    return ""


SHARP_FOLD_DEG = 60.0  # dihedral angle over which an edge is a sharp fold (a pressed crease)

_ADVICE = {
    "overlap": "faces of their flattenings flip over, as where the surface folds back on itself (pleats, "
               "folds, gathers): try a smaller largest group (segment_max 2 or 3)",
    "compression": "some faces must shrink more than the compression limit ({limit:.2f}): half of these groups "
                   "would meet it at max_compression {typical:.2f}",
    "distortion": "they stretch more than the distortion limit ({limit:.2f}): half of these groups would meet "
                  "it at max_distortion {typical:.2f}, or try more patches",
    "not_disk": "they are not disks (a group closes around an opening or holds a hole): try more patches",
}


def sharp_fold_edges(garment: Garment, edges: GarmentEdges, angle_deg: float = SHARP_FOLD_DEG) -> np.ndarray:
    """(s, 2) int64: the two faces of every interior edge whose dihedral angle exceeds
    ``angle_deg`` (their normals differ by more): the sharp folds of the mesh."""
    t = np.asarray(garment.vertices, dtype=float)[np.asarray(garment.faces)]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    ef = edges.edge_faces[(edges.edge_faces >= 0).all(axis=1)]
    return ef[(n[ef[:, 0]] * n[ef[:, 1]]).sum(axis=1) < np.cos(np.radians(angle_deg))]


def sharp_fold_faces(garment: Garment, edges: GarmentEdges, angle_deg: float = SHARP_FOLD_DEG) -> np.ndarray:
    """(m,) bool: faces on a sharp fold (an edge of :func:`sharp_fold_edges`)."""
    out = np.zeros(garment.n_faces, dtype=bool)
    out[sharp_fold_edges(garment, edges, angle_deg).reshape(-1)] = True
    return out


def _culprit_faces(fl: Flattening, settings: Settings) -> np.ndarray:
    """(j,) garment ids of the faces of a flattening that break a worst-face limit: flipped
    over in 2D, or shrunk past ``max_compression``."""
    uv = fl.uv[fl.local_faces]
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    flipped = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] <= 0
    return fl.faces[flipped | (fl.stretch.min(axis=1) < settings.max_compression)]


def _typical(values: List[float], step: float, down: bool) -> float:
    """The median of ``values`` rounded outwards to ``step`` (down for compression, up
    for distortion): a limit at which about half of those groups would pass."""
    m = float(np.median(values)) / step
    return (np.floor(m) if down else np.ceil(m)) * step


def shortfall(failed: Dict[Group, str], results: Dict[Group, Optional[Flattening]], sharp: np.ndarray,
              kept: int, room: int, n_patches: int, settings: Settings, flattened: int,
              stopped: str, budget: int) -> Optional[Dict[str, Any]]:
    """The explanation of a garment that yields few multi-patch candidates (fewer than
    FEW_SHARE of the room), or None.

    failed: multi-patch group -> reason (see :func:`failure`); results: their
    flattenings; sharp: (m,) bool faces on sharp folds (:func:`sharp_fold_faces`);
    flattened: multi-patch groups flattened; stopped: "budget" or "time" when the search
    stopped on that bound, else "". Returns counts of the dropped groups by
    reason, the patches whose groups failed most (worst first, with counts by reason),
    the faces that broke the worst-face limits and how many lie on sharp folds, and a
    message saying what to try.
    """
    if room <= 0 or kept >= FEW_SHARE * room:
        return None
    by_reason = {k: 0 for k in ("overlap", "compression", "distortion", "not_disk")}
    per_patch = np.zeros((n_patches, len(by_reason)), dtype=np.int64)
    col = {k: i for i, k in enumerate(by_reason)}
    culprits: set = set()
    for g, why in failed.items():
        by_reason[why] += 1
        per_patch[list(g), col[why]] += 1
        if why in ("overlap", "compression"):
            culprits.update(int(f) for f in _culprit_faces(results[g], settings))
    worst = [int(p) for p in np.argsort(-per_patch.sum(axis=1), kind="stable")[:8] if per_patch[p].sum() > 0]
    patches = [{"patch": p, **{k: int(per_patch[p, col[k]]) for k in by_reason}} for p in worst]
    on_folds = int(sharp[list(culprits)].sum()) if culprits else 0
    main = max(by_reason, key=lambda k: by_reason[k]) if failed else None
    total = sum(by_reason.values())
    parts = ", ".join(f"{by_reason[k]} {k.replace('_', ' ')}" for k in by_reason if by_reason[k])
    msg = (f"only {kept} multi-patch candidate{'' if kept == 1 else 's'} for {room} free slots, so the design will have about one "
           f"panel per patch: {total} of the {flattened} multi-patch groups flattened failed the limits "
           f"({parts or 'none'})")
    if main:
        advice = _ADVICE[main]
        if main in ("compression", "distortion"):
            values = [getattr(results[g], main) for g, w in failed.items() if w == main]
            advice = advice.format(limit=getattr(settings, f"max_{main}"),
                                   typical=_typical(values, 0.05 if main == "compression" else 0.01,
                                                    down=main == "compression"))
        msg += (f"; most failed on {main.replace('_', ' ')}: {advice}. The groups of patches "
                f"{', '.join(map(str, worst[:5]))} failed most")
    if culprits and on_folds > 0.5 * len(culprits):
        msg += (f". {100 * on_folds / len(culprits):.0f}% of the {len(culprits)} faces that flip or shrink too "
                f"much lie on sharp folds (dihedral over {SHARP_FOLD_DEG:g} deg; {100 * sharp.mean():.0f}% of "
                "the garment's faces): these limits judge the worst face, so a few faces on each fold fail a "
                "whole group: try the limit above, or round the folds of the mesh over a few faces")
    if stopped:
        msg += f". The search stopped at its {_BOUNDS[stopped].format(budget=budget, s=settings)}: a larger one may find more"
    return {"kept": kept, "room": room, "flattened": flattened, "failed": by_reason, "patches": patches,
            "cause": main, "limit_faces": len(culprits), "limit_faces_on_sharp_folds": on_folds,
            "budget_spent": stopped == "budget", "time_limit_hit": stopped == "time", "message": msg + "."}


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
    chosen = _select(table, adjacency, eligible, (min_size, max_size), flatten_slots, cancel)
    planned = _quotas(room, {s: len(rows) for s, rows in chosen.items()})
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

    flattener = _Flattener(garment, face_patch, ITERATIONS, False)
    results: Dict[Group, Optional[Flattening]] = {}
    reasons: Dict[Group, str] = {}

    def flatten(groups: List[Group]) -> None:
        for g, fl, why in flattener.run(groups, cancel, done):
            results[g] = fl
            if fl is None:
                reasons[g] = why

    def passes(fl: Optional[Flattening]) -> bool:
        return (
            fl is not None
            and not fl.overlapping
            and fl.distortion <= settings.max_distortion
            and fl.compression >= settings.max_compression
        )

    try:
        report(0.0, f"flattening {n} patches")
        t_single = time.perf_counter()
        flatten([(p,) for p in range(n)] + [g for g in hand if len(g) > 1])
        # A group of s patches costs about s patches to flatten.
        per_patch_s = (time.perf_counter() - t_single) / max(n, 1)
        estimate = per_patch_s * sum(size * k for size, k in planned.items())
        flattener.parallel = parallel and estimate >= POOL_MIN_SECONDS and (os.cpu_count() or 1) > 1
        # Each size's groups in priority order, a batch at a time, until every size has its
        # share of the room passing the limits (batches do not depend on the pool: same
        # results). When groups fail, the next ones of their size take their place: first
        # the reserve chosen above, then the groups not chosen, best proxy score first.
        score = _group_scores(table)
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
            room_quota = _quotas(room, {s: passed[s] + len(queue[s]) - head[s] for s in chosen})
            want = {s: min(room_quota[s] - passed[s], len(queue[s]) - head[s]) for s in chosen}
            if not any(w > 0 for w in want.values()):
                break
            stopped = _bound_reached(spent, budget, time.perf_counter() - t_search[0], settings)
            if stopped:
                notes.append(f"the candidate search stopped at its {_BOUNDS[stopped].format(budget=budget, s=settings)} "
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
    final_quota = _quotas(room, {s: sum(1 for g in passing if len(g) == s) for s in chosen})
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

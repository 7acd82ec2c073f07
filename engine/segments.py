"""Candidate segments (Section 4.1): connected groups of patches, flattened and scored.

Every single patch is a candidate and is always kept (so that some choice of candidates
partitions the garment). Connected groups of ``segment_min..segment_max`` patches are
grown level by level (size s + 1 from the groups of size s), flattened, and kept when they
are disks, do not overlap in 2D, and stay within ``max_distortion`` and
``max_compression``; the least distorted are kept up to ``candidate_cap`` in all.

Pruning: a group that is not a disk is not flattened, but is still grown (filling a hole
or cutting a tube open again can give a disk). A group whose distortion or compression is
beyond WEAK_FACTOR times the limits is not grown: adding patches to a surface seldom makes
it more developable, and such groups are far from any kept one.
"""

from __future__ import annotations

import multiprocessing
import os
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from .errors import Cancelled, SettingsError
from .flatten import GarmentEdges, NotADiskError, flatten_faces, garment_edges
from .model import Flattening, Garment, PatchLayout, Segment, Settings
from .patch_graph import Group, count_groups, group_faces, is_connected, patch_adjacency, patch_faces
from .progress import check

GROUP_BUDGET = 20000  # connected groups counted before the largest size is lowered
WEAK_FACTOR = 2.0  # groups beyond this multiple of the limits are not grown further
ITERATIONS = 30  # ARAP iterations per candidate
PARALLEL_MIN_GROUPS = 48  # below this much work a process pool costs more than it saves
WORKERS = 2
CHUNK = 8


@dataclass
class SegmentSet:
    """The candidates of one garment.

    segments: ids 0..n-1 in list order: single patches (by patch id), then hand-made
    groups (as given), then the other kept groups, least distorted first.
    stats: enumerated (groups generated), disk (of those, flattened as disks), kept,
    dropped_distortion, dropped_compression, dropped_overlap, dropped_cap, max_size (the
    largest group size used), counted (connected groups up to that size, before pruning),
    time_s, workers, and notes (strings for the user).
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


def _flatten_chunk(groups: Sequence[Group]) -> List[Tuple[Group, Optional[Flattening], str]]:
    return [_flatten_group(g) for g in groups]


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
        self.workers = 1
        if parallel and (os.cpu_count() or 1) > 1:
            try:
                # forkserver: safe when called from a GUI worker thread (no fork of threads).
                method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
                self.pool = ProcessPoolExecutor(
                    max_workers=WORKERS,
                    mp_context=multiprocessing.get_context(method),
                    initializer=_init_state,
                    initargs=self.args,
                )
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
        if self.pool is None or len(groups) < 2 * CHUNK:
            return self._local(groups, cancel, done)
        chunks = [groups[i : i + CHUNK] for i in range(0, len(groups), CHUNK)]
        try:
            pending = {self.pool.submit(_flatten_chunk, c): len(c) for c in chunks}
            out = []
            while pending:
                finished, _ = wait(list(pending), timeout=0.2, return_when=FIRST_COMPLETED)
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

    done_count = [0]

    def done(k: int) -> None:
        done_count[0] += k
        report(min(0.99, done_count[0] / max(counted, 1)), f"flattened {done_count[0]} patch groups")

    flattener = _Flattener(garment, face_patch, ITERATIONS, parallel and counted >= PARALLEL_MIN_GROUPS)
    results: Dict[Group, Optional[Flattening]] = {}
    reasons: Dict[Group, str] = {}
    try:
        level: List[Group] = [(p,) for p in range(n)]
        size = 1
        while level:
            check(cancel)
            report(min(0.99, done_count[0] / max(counted, 1)), f"flattening {len(level)} groups of {size} patches")
            for g, fl, why in flattener.run(level, cancel, done):
                results[g] = fl
                if fl is None:
                    reasons[g] = why
            if size >= max_size:
                break
            grown = set()
            for g in level:
                fl = results[g]
                if fl is not None and _is_weak(fl, settings):
                    continue
                members = set(g)
                for p in g:
                    for q in adjacency[p] - members:
                        grown.add(tuple(sorted(members | {q})))
            level = sorted(grown)
            size += 1
        extra = [g for g in hand if g not in results]
        for g, fl, why in flattener.run(extra, cancel, lambda k: None):
            results[g] = fl
            reasons[g] = why
    finally:
        flattener.close()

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

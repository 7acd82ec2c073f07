"""Flattening candidate patch groups of one or both garments, in this process or on a
pool of worker processes (engine/parallel.py). Each worker holds every garment once
(_init_states, keyed by the garment's label), so a job is a label and a chunk of tasks:
tuples of patch ids, or tuples of patch ids with the start map of their flattening (a
warm start, see candidates.warm_start).

Both garments' searches can share one pool (candidates.enumerate_pair): each keeps a
batch in flight, and while one waits for the last chunk of its batch, the other's chunks
keep the second worker busy. Batches never depend on the pool, so the results are those
of the serial search."""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from ..geometry.flatten import (ARAP_WORK, NEAR_COMPRESSION, NEAR_DISTORTION, NotADiskError, flatten_faces,
                                garment_edges, near_limits)
from ..model import Flattening, Garment, Settings
from ..progress import check
from .patch_graph import Group, group_faces, patch_faces
from .shortfall import hopeless

ITERATIONS = 30  # ARAP iterations from LSCM
POOL_MIN_SECONDS = 6.0  # estimated serial work below which a process pool costs more than it saves
# Serial seconds per face flattened (LSCM, 30 ARAP iterations, the measures): pants_02703,
# 15.5k faces, 419 groups of 30 patches in 14.8 s. Only decides whether a pool pays.
SECONDS_PER_FACE = 2e-5
WORKERS = 2
WATCHDOG_S = 90.0  # a pool with no chunk done for this long is given up for serial work
CHUNK = 8

_STATES: Dict[str, Dict[str, Any]] = {}  # in each process: garment label -> what its jobs need


def early_judge(settings: Settings) -> Tuple[Callable[[Flattening], bool], Optional[Tuple[float, float]]]:
    """(keep, screen) for flatten_faces: which flattenings that ARAP stopped early at
    convergence (settings.arap_tolerance) are kept as they are: those hopeless under the
    candidate limits (shortfall.hopeless: they are dropped, and only counted), and with
    settings.arap_converged_candidates also those far from the limits
    (flatten.near_limits). The others get all ITERATIONS, so that by default every
    candidate kept is exactly the one without the tolerance. screen: the limits relaxed
    as hopeless relaxes them; a flattening within both cannot be hopeless."""
    if settings.arap_converged_candidates:
        return (lambda fl: hopeless(fl, settings) or not near_limits(fl, settings.max_distortion,
                                                                    settings.max_compression)), None
    return (lambda fl: hopeless(fl, settings)), (settings.max_distortion + NEAR_DISTORTION,
                                                 settings.max_compression - NEAR_COMPRESSION)


@dataclass
class GarmentJob:
    """What a worker needs to flatten one garment's groups: the (cut) garment's arrays and
    its layout's face labels. vertices (n, 3) float, faces (m, 3) int64, face_patch (m,)
    int64."""

    vertices: np.ndarray
    faces: np.ndarray
    face_patch: np.ndarray

    @classmethod
    def of(cls, garment: Garment, face_patch: np.ndarray) -> "GarmentJob":
        return cls(np.asarray(garment.vertices, dtype=float), np.asarray(garment.faces, dtype=np.int64),
                   np.asarray(face_patch, dtype=np.int64))


def _init_states(garments: Dict[str, GarmentJob], iterations: int, tolerance: float = 0.0,
                 settings: Optional[Settings] = None) -> None:
    judge = (None, None) if settings is None else early_judge(settings)
    for key, job in garments.items():
        garment = Garment(name=f"worker {key}", vertices=job.vertices, faces=job.faces)
        _STATES[key] = dict(
            garment=garment,
            face_patch=job.face_patch,
            per_patch=patch_faces(job.face_patch),
            edges=garment_edges(garment),
            iterations=iterations,
            tolerance=tolerance,
            judge=judge,
        )


Task = Any  # a Group, or (Group, (q, 2) start map or None, in full: bool)
Result = Tuple[Group, Optional[Flattening], str]  # (group, its flattening or None, why not)


def _flatten_group(s: Dict[str, Any], task: Task) -> Result:
    """Flatten one group; ``in full`` (for the groups always kept: single patches, the
    designer's) all ITERATIONS, else ARAP may stop at convergence (early_judge)."""
    group, warm, full = (task, None, False) if isinstance(task[0], (int, np.integer)) else task
    faces = group_faces(s["per_patch"], group)
    try:
        fl = flatten_faces(s["garment"], faces, s["face_patch"], iterations=s["iterations"], edges=s["edges"],
                           warm_start=warm, tolerance=0.0 if full else s["tolerance"], keep_early=s["judge"][0],
                           screen=s["judge"][1])
    except NotADiskError as exc:
        return group, None, str(exc)
    return group, fl, ""


def _flatten_chunk(job: Tuple[str, List[Task]]) -> Tuple[List[Result], int]:
    """The flattenings of a chunk (label, tasks) and the ARAP iterations they took."""
    key, tasks = job
    before = ARAP_WORK["iterations"]
    return [_flatten_group(_STATES[key], t) for t in tasks], ARAP_WORK["iterations"] - before


class Flattener:
    """Flattens lists of groups of the garments it was given (by label), on a 2-process
    pool when there is enough work, else here. A pool that fails (no fork server,
    pickling, a killed worker) falls back to serial.

    Two ways to use it: with a pool, :meth:`submit` and :meth:`finished` let several
    searches keep work in flight (candidates.run_searches); :meth:`run` flattens a list
    here and returns when it is done."""

    def __init__(self, garments: Dict[str, GarmentJob], iterations: int, parallel: bool,
                 tolerance: float = 0.0, settings: Optional[Settings] = None):
        """tolerance: ARAP's convergence stop; settings: the candidate limits, which decide
        which flattenings that stopped early are kept (early_judge; None: all)."""
        self.args = (garments, iterations, float(tolerance), settings)
        self.arap_iterations = {key: 0 for key in garments}  # of every flattening done, here or on the pool
        self.local_ready = False
        self.pool: Optional[ProcessPoolExecutor] = None
        self.jobs = None  # the pool's JobStream
        self.parallel = parallel and (os.cpu_count() or 1) > 1
        self.workers = 1
        self.chunks: Dict[Any, int] = {}  # job tag (batch tag, label, start) -> tasks in the chunk

    def start_pool(self) -> bool:
        """Start the pool (once); whether there is one."""
        from ..parallel import JobStream, process_pool

        if self.pool is None and self.parallel:
            self.parallel = False  # one attempt only
            try:
                self.pool = process_pool(WORKERS, preload=[__name__], initializer=_init_states, initargs=self.args)
                self.jobs = JobStream(self.pool)
                self.workers = WORKERS
            except Exception:
                self.pool = None
        return self.pool is not None

    def _local(self, key: str, tasks: List[Task], cancel, done) -> List[Result]:
        if not self.local_ready:
            _init_states(*self.args)
            self.local_ready = True
        out = []
        before = ARAP_WORK["iterations"]
        for t in tasks:
            check(cancel)
            out.append(_flatten_group(_STATES[key], t))
            done(1)
        self.arap_iterations[key] += ARAP_WORK["iterations"] - before
        return out

    def run(self, key: str, tasks: List[Task], cancel, done) -> List[Result]:
        """The flattenings of ``tasks`` of garment ``key``, here (without a pool, or after
        it failed); done(k) as k more are done."""
        return self._local(key, tasks, cancel, done)

    def submit(self, key: str, tasks: List[Task], tag) -> int:
        """Put ``tasks`` of garment ``key`` on the pool in chunks; returns how many chunks.
        :meth:`finished` hands their results back with ``tag``."""
        n = 0
        for i in range(0, len(tasks), CHUNK):
            chunk = tasks[i : i + CHUNK]
            job_tag = (tag, key, i)
            self.chunks[job_tag] = len(chunk)
            self.jobs.submit(_flatten_chunk, (key, chunk), job_tag)
            n += 1
        return n

    def finished(self, cancel, tick=None) -> List[Tuple[Any, List[Result], int]]:
        """[(tag, results, how many)] of chunks finished on the pool (waits for one).
        Raises what the pool raises: the caller falls back to :meth:`_local`."""
        out = []
        for job_tag, (results, iterations) in self.jobs.finished(cancel, WATCHDOG_S, tick):
            tag, key, _ = job_tag
            k = self.chunks.pop(job_tag)
            self.arap_iterations[key] += iterations
            out.append((tag, results, k))
        return out

    def close(self) -> None:
        if self.jobs is not None:
            self.jobs.cancel()
            self.jobs = None
        self.chunks.clear()
        if self.pool is not None:
            self.pool.shutdown(wait=False, cancel_futures=True)
            self.pool = None

"""Flattening candidate patch groups, in this process or on a pool of worker processes
(engine/parallel.py). Each worker holds the garment once (_init_state), so a job is only
a tuple of patch ids, or a tuple of patch ids and the start map of its flattening (a warm
start, see candidates.warm_start)."""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from ..errors import Cancelled
from ..geometry.flatten import (ARAP_WORK, NEAR_COMPRESSION, NEAR_DISTORTION, NotADiskError, flatten_faces,
                                garment_edges, near_limits)
from ..model import Flattening, Garment, Settings
from ..progress import check
from .patch_graph import Group, group_faces, patch_faces
from .shortfall import hopeless

ITERATIONS = 30  # ARAP iterations from LSCM
POOL_MIN_SECONDS = 6.0  # estimated serial work below which a process pool costs more than it saves
WORKERS = 2
WATCHDOG_S = 90.0  # a pool with no chunk done for this long is given up for serial work
CHUNK = 8

_STATE: Dict[str, Any] = {}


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


def _init_state(vertices: np.ndarray, faces: np.ndarray, face_patch: np.ndarray, iterations: int,
                tolerance: float = 0.0, settings: Optional[Settings] = None) -> None:
    garment = Garment(name="worker", vertices=vertices, faces=faces)
    _STATE.update(
        garment=garment,
        face_patch=face_patch,
        per_patch=patch_faces(face_patch),
        edges=garment_edges(garment),
        iterations=iterations,
        tolerance=tolerance,
        judge=(None, None) if settings is None else early_judge(settings),
    )


Task = Any  # a Group, or (Group, (q, 2) start map or None, in full: bool)


def _flatten_group(task: Task) -> Tuple[Group, Optional[Flattening], str]:
    """Flatten one group; ``in full`` (for the groups always kept: single patches, the
    designer's) all ITERATIONS, else ARAP may stop at convergence (early_judge)."""
    s = _STATE
    group, warm, full = (task, None, False) if isinstance(task[0], (int, np.integer)) else task
    faces = group_faces(s["per_patch"], group)
    try:
        fl = flatten_faces(s["garment"], faces, s["face_patch"], iterations=s["iterations"], edges=s["edges"],
                           warm_start=warm, tolerance=0.0 if full else s["tolerance"], keep_early=s["judge"][0],
                           screen=s["judge"][1])
    except NotADiskError as exc:
        return group, None, str(exc)
    return group, fl, ""


def _flatten_chunk(tasks) -> Tuple[List[Tuple[Group, Optional[Flattening], str]], int]:
    """The chunk's flattenings and the ARAP iterations they took."""
    before = ARAP_WORK["iterations"]
    return [_flatten_group(t) for t in tasks], ARAP_WORK["iterations"] - before


class Flattener:
    """Flattens lists of groups, on a 2-process pool when there is enough work, else here.
    A pool that fails (no fork server, pickling, a killed worker) falls back to serial."""

    def __init__(self, garment: Garment, face_patch: np.ndarray, iterations: int, parallel: bool,
                 tolerance: float = 0.0, settings: Optional[Settings] = None):
        """tolerance: ARAP's convergence stop; settings: the candidate limits, which decide
        which flattenings that stopped early are kept (early_judge; None: all)."""
        self.args = (
            np.asarray(garment.vertices, dtype=float),
            np.asarray(garment.faces, dtype=np.int64),
            np.asarray(face_patch, dtype=np.int64),
            iterations,
            float(tolerance),
            settings,
        )
        self.arap_iterations = 0  # ARAP iterations of every flattening done, here or on the pool
        self.local_ready = False
        self.pool: Optional[ProcessPoolExecutor] = None
        self.parallel = parallel and (os.cpu_count() or 1) > 1
        self.workers = 1

    def _start_pool(self) -> None:
        from ..parallel import process_pool

        self.parallel = False  # one attempt only
        try:
            self.pool = process_pool(WORKERS, preload=[__name__], initializer=_init_state, initargs=self.args)
            self.workers = WORKERS
        except Exception:
            self.pool = None

    def _local(self, groups, cancel, done):
        if not self.local_ready:
            _init_state(*self.args)
            self.local_ready = True
        out = []
        before = ARAP_WORK["iterations"]
        for g in groups:
            check(cancel)
            out.append(_flatten_group(g))
            done(1)
        self.arap_iterations += ARAP_WORK["iterations"] - before
        return out

    def run(self, groups: List[Task], cancel, done) -> List[Tuple[Group, Optional[Flattening], str]]:
        if self.pool is None and self.parallel and len(groups) >= 2 * CHUNK:
            self._start_pool()
        if self.pool is None or len(groups) < 2 * CHUNK:
            return self._local(groups, cancel, done)
        from ..parallel import run_jobs

        chunks = [groups[i : i + CHUNK] for i in range(0, len(groups), CHUNK)]
        try:
            out = []

            def finished(i, result):
                flattened, iterations = result
                out.extend(flattened)
                self.arap_iterations += iterations
                done(len(chunks[i]))

            run_jobs(self.pool, _flatten_chunk, chunks, finished, cancel, watchdog_s=WATCHDOG_S)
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

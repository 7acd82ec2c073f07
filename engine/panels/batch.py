"""Fit the panels of every matched pair, in parallel when there are several.

Pairs are independent, so they go to worker processes (engine/parallel.py says which
start method and why). If a pool cannot be started or breaks, the remaining pairs are
fitted serially.
Restart seeds come from the pair (fit.pair_seed), so serial and parallel runs agree.
Labels are "1", "2", ... in order of decreasing panel area (ties: by panel id), so the
largest piece is always "1" on the cutting table.
"""

from __future__ import annotations

from concurrent.futures.process import BrokenProcessPool
from typing import Dict, List, Optional, Tuple

import numpy as np

from ..model import Panel, Segment, Settings
from ..progress import check
from .fit import fit_panel
from ..geometry.polygon import signed_area


def _fit_job(args) -> Panel:
    seg_a, seg_b, settings, panel_id, fixed, weights, start = args
    return fit_panel(seg_a, seg_b, settings, panel_id=panel_id, fixed_corners=fixed, gap_weights=weights,
                     start=start)


def _job(i: int, pair, settings: Settings, locked: Dict[int, Panel], weights, starts):
    fixed = locked[i].corners if i in locked else None
    return (pair[0], pair[1], settings, i, fixed, None if weights is None else weights[i],
            None if starts is None else starts[i])


def _keep_flags(panel: Panel, old: Optional[Panel]) -> Panel:
    if old is not None:  # a kept panel keeps the designer's flags
        panel.locked, panel.edited = old.locked, old.edited
    return panel


def assign_labels(panels: List[Panel]) -> None:
    """Label panels "1", "2", ... by decreasing area (in place)."""
    order = sorted(panels, key=lambda p: (-abs(signed_area(np.asarray(p.corners))), p.id))
    for n, p in enumerate(order, start=1):
        p.label = str(n)


def fit_pairs(pairs: List[Tuple[Segment, Segment]], settings: Settings,
              locked: Optional[Dict[int, Panel]] = None, processes: int = 2,
              progress=None, cancel=None, gap_weights=None, starts=None) -> List[Panel]:
    """One panel per (segment of A, segment of B) pair; panel id = index in ``pairs``.

    locked: panel id -> a panel the designer locked or drew; its corners are kept and
    only placed again on its two segments; its locked / edited flags are kept as given.
    gap_weights: per pair (w_A, w_B) (fit_panel), or None for settings.w_gap.
    starts: per pair warm-start corners in A's flattening frame (fit_panel), or None.
    """
    locked = dict(locked or {})
    jobs = [_job(i, pair, settings, locked, gap_weights, starts) for i, pair in enumerate(pairs)]
    results: Dict[int, Panel] = {}
    total = max(len(jobs), 1)

    def report(msg):
        if progress is not None:
            progress(len(results) / total, msg)

    report("fitting panels")
    check(cancel)
    if processes > 1 and len(jobs) > 1:
        try:
            _fit_parallel(jobs, processes, results, report, cancel)
        except (BrokenProcessPool, OSError, RuntimeError, ImportError):
            pass  # fall back to serial for whatever is left
    for job in jobs:
        i = job[3]
        if i in results:
            continue
        check(cancel)
        results[i] = _fit_job(job)
        report(f"panel {len(results)} of {len(jobs)} fitted")
    panels = [_keep_flags(results[i], locked.get(i)) for i in range(len(jobs))]
    assign_labels(panels)
    report("panels fitted")
    return panels


def _fit_parallel(jobs, processes, results, report, cancel) -> None:
    from ..parallel import process_pool, run_jobs

    pool = process_pool(min(processes, len(jobs)), preload=[__name__])

    def finished(i, panel):
        results[jobs[i][3]] = panel
        report(f"panel {len(results)} of {len(jobs)} fitted")

    said = [0]

    def tick(waited_s):
        # A panel takes seconds (a five-sided one, on a loaded machine, ten or more): say
        # each whole second that the fitting goes on rather than sit silent.
        if int(waited_s) > said[0]:
            said[0] = int(waited_s)
            left = len(jobs) - len(results)
            report(f"{len(results)} of {len(jobs)} panels fitted; fitting {'the last' if left == 1 else left}"
                   f"{'' if left == 1 else ' more'}: {said[0]} s")
        elif waited_s < 1.0:
            said[0] = 0

    try:
        run_jobs(pool, _fit_job, jobs, finished, cancel, tick=tick)
    finally:
        # waits for at most the pairs already running (a few seconds), so no orphan
        # worker outlives the call
        pool.shutdown(wait=True, cancel_futures=True)

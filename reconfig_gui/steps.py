"""The method's steps, which settings each one reads, and when a step can run.

The steps, their titles and their settings are the engine's schema (engine.settings);
staleness itself is the engine's too: ``edits.with_settings`` records in
``Design.stale`` which results predate a settings change.
"""

from __future__ import annotations

from typing import Dict, Optional

from engine import pipeline
from engine.model import Design
from engine.settings import DECOMPOSE, FIT, MATCH, SCHEMA, STEP_SETTINGS, STEP_TITLES, STEPS

ORDER = STEPS
TITLES = STEP_TITLES
# The engine function that runs each step: fn(design, progress=..., cancel=...) -> Design.
ENGINE_FUNCTION = {DECOMPOSE: pipeline.decompose, MATCH: pipeline.find_matches, FIT: pipeline.fit_panels}

FIELDS: Dict[str, tuple] = STEP_SETTINGS


def step_of_field(name: str) -> Optional[str]:
    return SCHEMA[name].step  # None: read by the exports only


def done(design: Optional[Design], step: str) -> bool:
    if design is None:
        return False
    if step == DECOMPOSE:
        return design.layout_a is not None and design.layout_b is not None
    if step == MATCH:
        return design.ip is not None or bool(design.matches)
    if step == FIT:
        return bool(design.panels)
    raise ValueError(step)


def can_run(design: Optional[Design], step: str) -> bool:
    """The step's inputs exist (it may still be re-run when already done)."""
    if design is None:
        return False
    i = ORDER.index(step)
    return i == 0 or done(design, ORDER[i - 1])


def stale(design: Optional[Design]) -> set:
    return set(getattr(design, "stale", []) or []) if design is not None else set()

"""report.json's metrics.reconfiguration: how easy the design is to change form.

- permanent_share: length of the permanent seams and permanent parts of seams over the
  length of all seams of both garments (a permanent seam is counted in both, as it is
  worn in both);
- permanent_seams / partial_seams: seams of A sewn once all along / over part of them;
- connectors: per type, how many, total length sewn on (m), pieces per side (snaps,
  hooks; 1 per zipper) and what to buy;
- connector_count / connector_length: over all types;
- steps_a_to_b / steps_b_to_a: connector actions (open these, close those);
- boundary: metres of panel outline of each kind (permanent, switching, finished, hem);
- neighbours_kept: panel pairs sewn together in both garments (along any stretches) over
  the pairs sewn in either: an upper bound on what aligning their shared edges could make
  permanent (on the Table-1 designs a placement nudge within a coverage budget got almost
  none of it: bench/RESULTS.md, "Easy reconfiguration").
"""

from __future__ import annotations

from typing import Any, Dict

from ...model import Design
from .classify import KINDS, PARTIAL, PERMANENT
from .plan import ReconfigurationPlan, reconfiguration_plan


def neighbours_kept(design: Design) -> float:
    """Share of the panel pairs sewn together in either garment that are sewn together in both."""
    pairs = {g: {frozenset((s.first.panel, s.second.panel)) for s in design.assembly[g].seams} for g in ("A", "B")}
    either = pairs["A"] | pairs["B"]
    return float(len(pairs["A"] & pairs["B"]) / len(either)) if either else 1.0


def plan_measures(plan: ReconfigurationPlan) -> Dict[str, Any]:
    seams = plan.classes.seams.values()
    total = sum(c.length for c in seams)
    permanent = sum(c.permanent_length for c in seams)
    return {
        "permanent_share": float(permanent / total) if total > 0 else 1.0,
        "permanent_seams": sum(1 for c in seams if c.kind == PERMANENT and c.garment == "A"),
        "partial_seams": sum(1 for c in seams if c.kind == PARTIAL and c.garment == "A"),
        "switching_seams": {g: sum(1 for c in seams if c.garment == g and c.kind != PERMANENT) for g in ("A", "B")},
        "connectors": plan.bill,
        "connector_count": len(plan.connectors),
        "connector_length": float(sum(c.length for c in plan.connectors)),
        "steps_a_to_b": len(plan.a_to_b),
        "steps_b_to_a": len(plan.b_to_a),
        "boundary": {k: float(sum(b.length for b in plan.classes.boundary if b.kind == k)) for k in KINDS},
    }


def reconfiguration_measures(design: Design) -> Dict[str, Any]:
    """The figures of the module doc for a design with both assembly plans."""
    out = plan_measures(reconfiguration_plan(design))
    out["neighbours_kept"] = neighbours_kept(design)
    return out

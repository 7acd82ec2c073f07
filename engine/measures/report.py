"""``report.json``: the paper's measures, timings and solver status, with fixed keys so that
other tools can read it."""

from __future__ import annotations

import math
from typing import Any, Dict

from ..model import Design

METRIC_KEYS = ("panels", "patches_a", "patches_b", "segments_a", "segments_b", "R_D", "R_A", "E_rec", "D_p", "seams",
               "reconfiguration", "full_mesh")
TIMING_KEYS = ("layout", "segments", "distance", "ip", "fit", "reconstruct", "total")
IP_KEYS = ("status", "objective", "bound", "gap")
DIAGNOSTIC_KEYS = ("segments_a", "segments_b")


def _clean(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _clean_tree(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _clean_tree(x) for k, x in v.items()}
    return _clean(float(v)) if isinstance(v, float) else v


def design_report(design: Design) -> Dict[str, Dict[str, Any]]:
    """The report's sections, each with exactly its documented keys (diagnostics: see :func:`diagnostics`).

    metrics: panels, patches_a/b (patch counts), segments_a/b (candidate counts), R_D, R_A,
    E_rec, D_p (see engine.measures.metrics), seams: {"A": ..., "B": ...} the seam figures of each
    garment (engine.assembly.sewing.measures), reconfiguration: permanent share, connectors
    and steps from A to B (engine.assembly.reconfiguration.measures), full_mesh: {"A": ..., "B": ...}
    which surface each garment was measured on (``surface``: "file" its own faces, "full" the full
    mesh of a garment worked on as a remeshed copy, "working" that copy when the file could not be
    read again), with both E_rec and R_A, both areas and the reason (engine.measures.full_mesh);
    None in designs measured before it was recorded; timings_s: seconds per step; ip: the matching
    program's status, objective, best bound and relative gap.
    """
    m = design.metrics
    metrics = {
        "panels": len(design.panels),
        "patches_a": design.layout_a.n_patches if design.layout_a else 0,
        "patches_b": design.layout_b.n_patches if design.layout_b else 0,
        "segments_a": len(design.segments_a),
        "segments_b": len(design.segments_b),
    }
    for k in ("R_D", "R_A", "E_rec", "D_p"):
        metrics[k] = _clean(float(m[k])) if m.get(k) is not None else None
    metrics["seams"] = m.get("seams")
    metrics["reconfiguration"] = m.get("reconfiguration")
    metrics["full_mesh"] = _clean_tree(m.get("full_mesh"))
    timings = {k: _clean(float(design.timings_s.get(k, 0.0))) for k in TIMING_KEYS}
    ip = design.ip
    ip_section = {
        "status": ip.status if ip else None,
        "objective": _clean(ip.objective) if ip else None,
        "bound": _clean(ip.bound) if ip else None,
        "gap": _clean(ip.gap) if ip else None,
    }
    return {"metrics": metrics, "timings_s": timings, "ip": ip_section, "diagnostics": diagnostics(design)}


def diagnostics(design: Design) -> Dict[str, Any]:
    """Explanations of what went short, per garment: segments_a / segments_b is None, or
    the candidate search's shortfall (engine.segments.candidates.shortfall: few multi-patch
    candidates, which patches' groups failed and why, and a ``message`` saying what to try)."""
    out = {}
    for key, layout in (("segments_a", design.layout_a), ("segments_b", design.layout_b)):
        stats = (layout.stats or {}).get("segments", {}) if layout is not None else {}
        out[key] = stats.get("shortfall")
    return out

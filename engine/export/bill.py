"""The connectors' bill of materials and placement list in the tailor's words, for the
assembly sheets and the reconfiguration guide (engine.assembly.reconfiguration)."""

from __future__ import annotations

from typing import Dict, List, Tuple

from ..model import Design
from ..assembly.reconfiguration.connectors import SNAP_TAPE, ZIPPER
from ..assembly.reconfiguration.plan import ReconfigurationPlan


def _cm(key: str) -> int:
    return int(key.split()[0])


def buy_rows(plan: ReconfigurationPlan) -> List[Tuple[str, str]]:
    """(what to buy, how many) rows: zippers by stock length, snap tape by length, snaps
    and hooks by pairs; empty when nothing switches."""
    rows: List[Tuple[str, str]] = []
    for kind, row in sorted(plan.bill.items()):
        buy: Dict[str, object] = row["buy"]
        if kind == ZIPPER:
            for key in sorted(buy, key=_cm):
                rows.append((f"separating zipper, {key}", f"{buy[key]}"))
        elif kind == SNAP_TAPE:
            rows.append((f"snap tape, {row['pieces']} snap pairs at the table's pitch",
                         f"{buy['tape m'] * 100:.0f} cm"))
        else:
            rows.append((f"{kind}", f"{buy['pairs']} pairs"))
    return rows


NOTHING_TO_BUY = "nothing: every seam is sewn for both garments"


def draw_heading(c, text: str, x_mm: float, y_mm: float) -> float:
    """A 10 pt bold heading on a reportlab canvas at (x, y) mm; returns the next line's y."""
    from reportlab.lib.units import mm as MM_PT

    c.setFont("Helvetica-Bold", 10)
    c.drawString(x_mm * MM_PT, y_mm * MM_PT, text)
    return y_mm - 6


def draw_buy_list(c, plan: ReconfigurationPlan, x_mm: float, right_mm: float, y_mm: float) -> float:
    """The "what to buy" rows, quantities flush right at ``right_mm``; returns the y below
    them (the assembly sheets' bill page and the guide's cover draw the same list)."""
    from reportlab.lib.units import mm as MM_PT

    c.setFont("Helvetica", 9)
    for what, qty in buy_rows(plan) or [(NOTHING_TO_BUY, "")]:
        c.drawString(x_mm * MM_PT, y_mm * MM_PT, what)
        c.drawRightString(right_mm * MM_PT, y_mm * MM_PT, qty)
        y_mm -= 5
    return y_mm - 4


def connector_rows(design: Design, plan: ReconfigurationPlan) -> List[str]:
    """One line per connector: seam, type, length, the two pieces and halves."""
    lab = {p.id: p.label for p in design.panels}
    out = []
    for c in plan.connectors:
        if c.type == ZIPPER:
            size = f"{c.stock * 100:.0f} cm zipper" + (
                f" shortened to {c.length * 100:.1f} cm" if c.stock - c.length > 0.002 else "")
        else:
            size = f"{c.count} {c.type} pairs over {c.length * 100:.1f} cm"
        sides = " and ".join(f"{lab[h.panel]} ({h.part})" for h in c.halves)
        note = f"; {c.note}" if c.note else ""
        out.append(f"{c.seam}: {size}, on pieces {sides}{note}")
    return out


def summary(plan: ReconfigurationPlan) -> str:
    m = plan.classes.seams.values()
    perm = sum(1 for c in m if c.kind == "permanent" and c.garment == "A")
    part = sum(1 for c in m if c.kind == "partial" and c.garment == "A")
    partly = f" and {part} in part" if part else ""
    return (f"{perm} seam(s){partly} sewn once for both garments; {len(plan.connectors)} connectors; "
            f"{len(plan.a_to_b)} steps from A to B, {len(plan.b_to_a)} back")


def bill_line(design: Design) -> str:
    """The bill of materials in one line, for a cover page; "" without both plans."""
    if not all(g in design.assembly for g in ("A", "B")):
        return ""
    from ..assembly.reconfiguration.plan import reconfiguration_plan

    rows = buy_rows(reconfiguration_plan(design))
    if not rows:
        return "Connectors: none, every seam is sewn for both garments."
    return "Connectors to buy: " + "; ".join(f"{what} x {qty}" for what, qty in rows) + \
        " (where they go: the assembly sheets)."

"""The steps that turn one garment into the other: open every connector of the garment
being taken apart, then close every connector of the garment being put together.
Permanent seams stay sewn throughout.

The seam set a garment has closed is its own seams and their pieces (a partly permanent
seam: its permanent part under the seam's label, the rest "<label>.1", "<label>.2") plus,
for each permanent part, the other garment's label for that same sewing (it is one seam,
sewn once): replaying the steps on the first garment's closed set must give the second's
exactly (:func:`replay`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Set

from .classify import PERMANENT, Classification
from .connectors import Connector

OPEN, CLOSE = "open", "close"


@dataclass
class Step:
    """One thing to do with one connector: ``action`` open or close, on the connector of
    seam ``seam`` of garment ``garment``, joining ``panels``."""

    action: str
    garment: str
    seam: str
    type: str
    panels: tuple
    length: float


def closed_set(classes: Classification, garment: str) -> Set[str]:
    """Every seam and piece label (of either garment) that is closed when ``garment`` is worn."""
    own = {label for (g, label) in classes.seams if g == garment}
    pieces = classes.pieces(garment)
    return own | {pc.label for pc in pieces} | {pc.partner for pc in pieces if pc.kind == PERMANENT}


def steps(connectors: List[Connector], source: str, target: str) -> List[Step]:
    """From garment ``source`` to ``target``: open the source's connectors (last sewn
    first), then close the target's, in seam order."""
    if {source, target} != {"A", "B"}:
        raise ValueError(f"steps go between garments A and B, not {source!r} to {target!r}")
    out = [Step(OPEN, c.garment, c.seam, c.type, c.panels, c.length)
           for c in reversed(connectors) if c.garment == source]
    out += [Step(CLOSE, c.garment, c.seam, c.type, c.panels, c.length) for c in connectors if c.garment == target]
    return out


def replay(start: Set[str], todo: List[Step], connectors: List[Connector]) -> Set[str]:
    """The closed seam set after doing ``todo`` on ``start``; a step on a seam without a
    connector, opening what is open or closing what is closed, is an error."""
    openable = {c.seam for c in connectors}
    state = set(start)
    for st in todo:
        if st.seam not in openable:
            raise ValueError(f"step {st.action} {st.seam}: that seam has no connector, it is sewn")
        if st.action == OPEN:
            if st.seam not in state:
                raise ValueError(f"step open {st.seam}: it is already open")
            state.remove(st.seam)
        else:
            if st.seam in state:
                raise ValueError(f"step close {st.seam}: it is already closed")
            state.add(st.seam)
    return state

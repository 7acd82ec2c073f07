"""Everything about changing form, for one design: the classification, the connectors,
their bill of materials and the steps both ways (what exports and measures read)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List

from ...model import Design
from .classify import Classification, classify
from .connectors import DEFAULT_TABLE, Connector, ConnectorTable, bill_of_materials, place_connectors
from .steps import Step, steps


@dataclass
class ReconfigurationPlan:
    classes: Classification
    connectors: List[Connector]
    bill: Dict[str, Dict[str, object]]
    a_to_b: List[Step]
    b_to_a: List[Step]

    def on_panel(self, panel: int) -> List[Connector]:
        return [c for c in self.connectors if panel in c.panels]


def reconfiguration_plan(design: Design, table: ConnectorTable = DEFAULT_TABLE) -> ReconfigurationPlan:
    classes = classify(design)
    conns = place_connectors(design, classes, table)
    return ReconfigurationPlan(classes, conns, bill_of_materials(conns), steps(conns, "A", "B"), steps(conns, "B", "A"))

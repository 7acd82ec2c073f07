"""What a matching solve returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Tuple

from ..model import IPResult, Match


@dataclass
class MatchingResult:
    """The best matching found, how good it is proven to be, and how the search went.

    matches: one Match per selected pair (status PROPOSED, or the designer's decision);
    ip: status ("optimal", "feasible", "infeasible", "cancelled", "timeout"), objective
    (sum of D over matches), lower bound, relative gap, seconds;
    history: (time_s, objective, bound) each time a better solution was found;
    message: why the program is infeasible (empty otherwise);
    stats: columns before/after reduction, LP bound, phase timings.
    """

    matches: List[Match]
    ip: IPResult
    history: List[Tuple[float, float, float]] = field(default_factory=list)
    message: str = ""
    stats: Dict[str, Any] = field(default_factory=dict)

"""The designer's decisions on pairs, and the check that they can all hold at once.

A decision is (a, b) -> status with status in ACCEPTED (must be in the solution),
REJECTED (never chosen) or LOCKED (kept, and its patches out of play for every other
pair). PROPOSED means no decision. In the program accepted and locked pairs act alike:
both are fixed before the solve; they differ later (a locked panel is not refitted).
"""

from __future__ import annotations

from typing import Dict, Iterable, List, Mapping, Sequence, Tuple, Union

from ..errors import DecisionError
from ..model import ACCEPTED, LOCKED, PROPOSED, STATUSES, Match, Segment

Pair = Tuple[int, int]
DecisionsLike = Union[Mapping[Pair, str], Iterable[Match], Iterable[Tuple[int, int, str]], None]


def normalise_decisions(decisions: DecisionsLike) -> Dict[Pair, str]:
    """{(a, b): status} without PROPOSED entries, from a dict, Matches or (a, b, status).

    A list may name one pair twice with different statuses (e.g. accepted and rejected):
    that is refused here, naming the pair.
    """
    if decisions is None:
        return {}
    if isinstance(decisions, Mapping):
        items = [(int(k[0]), int(k[1]), v) for k, v in decisions.items()]
    else:
        items = []
        for d in decisions:
            if isinstance(d, Match):
                items.append((int(d.a), int(d.b), d.status))
            else:
                a, b, s = d
                items.append((int(a), int(b), s))
    out: Dict[Pair, str] = {}
    for a, b, s in items:
        if s not in STATUSES:
            raise DecisionError(f"pair (A{a}, B{b}) has unknown status {s!r}; use one of {', '.join(STATUSES)}")
        if s == PROPOSED:
            continue
        if (a, b) in out and out[(a, b)] != s:
            raise DecisionError(f"pair (A{a}, B{b}) is both {out[(a, b)]} and {s}: choose one")
        out[(a, b)] = s
    return out


def fixed_pairs(decisions: Mapping[Pair, str]) -> List[Pair]:
    """Accepted and locked pairs, sorted: the pairs the program must contain."""
    return sorted(p for p, s in decisions.items() if s in (ACCEPTED, LOCKED))


def check_decisions(segments_a: Sequence[Segment], segments_b: Sequence[Segment], decisions: DecisionsLike) -> None:
    """Raise DecisionError naming every contradiction, before any solve.

    Contradictions: a pair naming no candidate; a pair both accepted and rejected; two
    accepted/locked pairs that share a segment or a patch in A or in B (both cannot be
    in one partition).
    """
    dec = normalise_decisions(decisions)
    problems: List[str] = []
    for (a, b) in sorted(dec):
        if not (0 <= a < len(segments_a)) or not (0 <= b < len(segments_b)):
            problems.append(f"pair (A{a}, B{b}) names no candidate segment "
                            f"(A has {len(segments_a)}, B has {len(segments_b)})")
    if problems:
        raise DecisionError("; ".join(problems))
    fixed = fixed_pairs(dec)
    for x in range(len(fixed)):
        for y in range(x + 1, len(fixed)):
            p, q = fixed[x], fixed[y]
            for side, i, j, segs in (("A", p[0], q[0], segments_a), ("B", p[1], q[1], segments_b)):
                shared = sorted(set(segs[i].patches) & set(segs[j].patches))
                if shared:
                    problems.append(
                        f"{dec[p]} pair (A{p[0]}, B{p[1]}) and {dec[q]} pair (A{q[0]}, B{q[1]}) both use "
                        f"patch{'es' if len(shared) > 1 else ''} {', '.join(f'{side}{k}' for k in shared)}")
    if problems:
        raise DecisionError("contradictory decisions: " + "; ".join(problems)
                            + ". Release one of each (set it back to proposed).")


def decision_map(decisions: Sequence[Match]) -> Dict[Pair, str]:
    """The designer's decisions as ``{(a, b): status}``."""
    return {(m.a, m.b): m.status for m in decisions if m.status != PROPOSED}

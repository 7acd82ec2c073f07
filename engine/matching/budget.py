"""Node, time and cancel budget of the enumeration's depth-first searches.

A search visits up to millions of nodes and runs in the window's worker threads: it looks
at the clock and the cancel flag every CHECK_EVERY nodes (not on every node: the look
costs more than a node) and gives up by raising OutOfBudget from deep in the recursion.
The compiled searches pause at the same multiples of CHECK_EVERY (compiled.py), so a
node limit stops both at the same node.
"""

from __future__ import annotations

import time
from typing import Callable, Optional

CHECK_EVERY = 1024  # nodes between looks at the clock and the cancel flag


class OutOfBudget(Exception):
    """Raised from deep in a search when nodes, time or the designer's patience run out."""


class Budget:
    """Counts search nodes; raises OutOfBudget past ``limit``, the deadline or on cancel."""

    def __init__(self, limit: int, deadline: float, cancel=None, beat: Optional[Callable[[], None]] = None):
        self.limit, self.deadline, self.cancel = limit, deadline, cancel
        self.beat = beat  # called at each look at the clock (the caller's progress heartbeat)
        self.used = 0

    def tick(self) -> None:
        self.used += 1
        if self.used % CHECK_EVERY == 0:
            self.check()

    def check(self) -> None:
        """The look at the clock, the cancel flag and the node limit: raises OutOfBudget."""
        if self.beat is not None:
            self.beat()
        if (self.used > self.limit or time.perf_counter() > self.deadline
                or (self.cancel is not None and self.cancel.is_set())):
            raise OutOfBudget

    def child(self, limit: int) -> "Budget":
        """A budget of at most ``limit`` nodes drawn from this one (settle with ``spend``)."""
        return Budget(min(limit, self.limit - self.used), self.deadline, self.cancel, self.beat)

    def spend(self, child: "Budget") -> None:
        self.used += child.used

    @property
    def stopped(self) -> bool:
        return time.perf_counter() > self.deadline or (self.cancel is not None and self.cancel.is_set())

"""Progress reporting and cancellation for long engine calls.

Every long call takes ``progress`` (a callable ``(fraction, message)``, fraction in [0, 1]
or ``None`` when unknown) and ``cancel`` (a :class:`CancelToken`, or anything with an
``is_set()`` method such as ``threading.Event``). Steps call :func:`check` between units of
work; it raises :class:`engine.errors.Cancelled`, which the caller catches.
"""

from __future__ import annotations

import threading
from typing import Callable, Optional, Protocol

from .errors import Cancelled

ProgressFn = Callable[[Optional[float], str], None]


class CancelFlag(Protocol):
    def is_set(self) -> bool: ...


class CancelToken:
    """A thread-safe cancel flag shared between the GUI thread and a worker."""

    def __init__(self) -> None:
        self._event = threading.Event()

    def set(self) -> None:
        self._event.set()

    cancel = set

    def is_set(self) -> bool:
        return self._event.is_set()


def no_progress(fraction: Optional[float], message: str) -> None:
    """The default progress callback: says nothing."""


def check(cancel: Optional[CancelFlag]) -> None:
    """Raise Cancelled if the user asked to stop."""
    if cancel is not None and cancel.is_set():
        raise Cancelled("cancelled by the user")


class SubProgress:
    """Maps a sub-step's [0, 1] onto [start, stop] of the parent's progress."""

    def __init__(self, parent: Optional[ProgressFn], start: float, stop: float, prefix: str = ""):
        self.parent = parent or no_progress
        self.start, self.stop, self.prefix = start, stop, prefix

    def __call__(self, fraction: Optional[float], message: str) -> None:
        f = None if fraction is None else self.start + (self.stop - self.start) * min(max(fraction, 0.0), 1.0)
        self.parent(f, f"{self.prefix}{message}")


class SharedProgress:
    """One bar for parts that run at the same time (both garments' searches): each part
    reports its own [0, 1], the bar shows their sum weighted by ``weights`` (a part's
    share of the work), with the message of the part that spoke last. Each part's
    fraction only grows (a part that goes back is held where it was), so the bar never
    goes back either."""

    def __init__(self, parent: Optional[ProgressFn], weights: dict):
        self.parent = parent or no_progress
        total = float(sum(weights.values())) or 1.0
        self.weights = {k: w / total for k, w in weights.items()}
        self.done = {k: 0.0 for k in weights}

    def part(self, key, prefix: str = "") -> ProgressFn:
        def report(fraction: Optional[float], message: str) -> None:
            if fraction is not None:
                self.done[key] = max(self.done[key], min(max(fraction, 0.0), 1.0))
            self.parent(sum(self.weights[k] * f for k, f in self.done.items()), f"{prefix}{message}")
        return report

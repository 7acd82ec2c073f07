"""Progress on a terminal: a bar per step (``--progress``) or plain lines."""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO


class TerminalProgress:
    """A progress callback for the command line.

    With ``bar=True`` it redraws one line per step (the step is the message's text up to
    its last ': '); otherwise it prints a plain line whenever the message changes, at most
    a few per second, so logs stay readable.
    """

    def __init__(self, bar: bool = False, stream: Optional[TextIO] = None, width: int = 30):
        self.bar = bar
        self.stream = stream or sys.stderr
        self.width = width
        self._step = None
        self._last_msg = None
        self._last_t = 0.0

    def __call__(self, fraction: Optional[float], message: str) -> None:
        step = message.rsplit(": ", 1)[0] if ": " in message else message
        if self.bar:
            if self._step is not None and step != self._step:
                self.stream.write("\n")
            self._step = step
            f = 0.0 if fraction is None else min(max(fraction, 0.0), 1.0)
            filled = int(round(f * self.width))
            self.stream.write(f"\r[{'#' * filled}{'.' * (self.width - filled)}] {f * 100:5.1f}% {message[:70]:<70}")
            self.stream.flush()
            return
        now = time.monotonic()
        if message != self._last_msg and (now - self._last_t > 0.25 or step != self._step):
            pct = "" if fraction is None else f"{fraction * 100:5.1f}% "
            self.stream.write(f"{pct}{message}\n")
            self.stream.flush()
            self._last_msg, self._last_t, self._step = message, now, step

    def close(self) -> None:
        if self.bar and self._step is not None:
            self.stream.write("\n")
            self.stream.flush()

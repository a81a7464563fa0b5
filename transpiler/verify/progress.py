"""A small progress bar on stderr for the renders of a verification (no dependency).

On a terminal it redraws one line; otherwise (CI logs) it prints a line at each quarter, so logs stay short.
"""
from __future__ import annotations

import sys
import threading
import time
from typing import TextIO


class Progress:
    """Counts finished renders out of `total`; thread-safe, since `verify --jobs` renders side by side."""

    def __init__(self, total: int, label: str = "renders", stream: TextIO | None = None, enabled: bool = True):
        self.total = max(total, 1)
        self.done = 0
        self.label = label
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = time.monotonic()
        self._lock = threading.Lock()
        self._last_quarter = -1
        self._draw()

    def step(self, n: int = 1) -> None:
        with self._lock:
            self.done = min(self.done + n, self.total)
            self._draw()

    def _draw(self) -> None:
        if not self.enabled:
            return
        frac = self.done / self.total
        elapsed = time.monotonic() - self.start
        if self.tty:
            width = 30
            filled = int(round(frac * width))
            bar = "#" * filled + "." * (width - filled)
            self.stream.write(f"\r[{bar}] {self.done}/{self.total} {self.label} {elapsed:6.1f} s")
            if self.done == self.total:
                self.stream.write("\n")
            self.stream.flush()
        else:
            quarter = int(frac * 4)
            if quarter != self._last_quarter:
                self._last_quarter = quarter
                self.stream.write(f"{self.done}/{self.total} {self.label} ({elapsed:.1f} s)\n")
                self.stream.flush()

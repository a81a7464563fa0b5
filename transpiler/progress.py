"""A progress line on stderr for conversions that take longer than about a second (no dependency).

The stages of a conversion (reading, import, export, mesh files, writing, assets) say where they are through
`stage` and `advance`; these cost one context-variable look-up when no bar is showing, which is the case for
the API, `-q`, and any stderr that is not a terminal (tests, pipes and logs see nothing). A bar that is showing
is redrawn by a daemon thread five times a second, so a long read with no steps to count still shows its
elapsed time; it appears only once the conversion has run for `delay` seconds and is erased when it ends.
"""
from __future__ import annotations

import sys
import threading
import time
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Iterator, TextIO

_CURRENT: ContextVar["Bar | None"] = ContextVar("transpiler_progress", default=None)


class Bar:
    """One conversion's progress line: the stage, its count when known, and the elapsed time."""

    def __init__(self, stream: TextIO | None = None, enabled: bool = True, force: bool = False,
                 delay: float = 1.0, interval: float = 0.2, width: int = 24):
        self.stream = stream if stream is not None else sys.stderr
        tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.active = enabled and (force or tty)
        self.delay, self.interval, self.width = delay, interval, width
        self.start = time.monotonic()
        self.stage, self.done, self.total = "starting", 0, 0
        self.shown = False
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None
        self._drawn = 0

    def __enter__(self) -> "Bar":
        if self.active:
            self._thread = threading.Thread(target=self._loop, name="transpiler-progress", daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def set(self, stage: str, done: int = 0, total: int = 0) -> None:
        """The conversion is at `done` of `total` steps of `stage` (total 0: not counted)."""
        self.stage, self.done, self.total = stage, done, total

    def line(self) -> str:
        """The text of the bar as it stands."""
        elapsed = time.monotonic() - self.start
        if self.total:
            filled = int(self.width * min(self.done, self.total) / self.total)
            bar = "[" + "#" * filled + "." * (self.width - filled) + "] "
            return f"{bar}{self.stage} {self.done}/{self.total} {elapsed:5.1f} s"
        return f"{self.stage}... {elapsed:5.1f} s"

    def draw(self) -> None:
        """Redraw the line (once `delay` has passed)."""
        if not self.active or time.monotonic() - self.start < self.delay:
            return
        with self._lock:
            if self._stop.is_set():
                return
            text = self.line()
            pad = " " * max(self._drawn - len(text), 0)
            self.stream.write("\r" + text + pad)
            self.stream.flush()
            self._drawn = len(text)
            self.shown = True

    def close(self) -> None:
        """Stop redrawing and erase the line, so what is printed next starts on a clean line."""
        with self._lock:
            self._stop.set()
            if self.shown:
                self.stream.write("\r" + " " * self._drawn + "\r")
                self.stream.flush()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=1.0)

    def _loop(self) -> None:
        while not self._stop.wait(self.interval):
            self.draw()


@contextmanager
def showing(bar: Bar) -> Iterator[Bar]:
    """Make `bar` the one `stage` and `advance` report to inside the block (this thread and its context)."""
    token = _CURRENT.set(bar)
    try:
        with bar:
            yield bar
    finally:
        _CURRENT.reset(token)


def stage(name: str, total: int = 0) -> None:
    """The conversion enters `name` (with `total` steps to count, or 0)."""
    bar = _CURRENT.get()
    if bar is not None:
        bar.set(name, 0, total)


def advance(name: str, done: int, total: int) -> None:
    """`done` of `total` steps of stage `name` are finished."""
    bar = _CURRENT.get()
    if bar is not None:
        bar.set(name, done, total)

"""The rule engine: one importer and one exporter for every format, driven by the rule tables."""
from __future__ import annotations

import gc
from contextlib import contextmanager
from typing import Iterator


@contextmanager
def gc_paused() -> Iterator[None]:
    """Python's cyclic garbage collector paused for a stage that allocates many small dicts and lists and no
    cycles (import, export), as the pbrt and Mitsuba readers pause it: its scans of every live container made a
    100,000-element scene's export about a third slower per element than a 1,000-element one's
    (benchmarks/scaling.py). Nested pauses leave it as the outermost found it."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()

"""The rule engine: one importer and one exporter for every format, driven by the rule tables."""
from __future__ import annotations

import gc
from contextlib import contextmanager
from typing import Iterator


@contextmanager
def gc_paused() -> Iterator[None]:
    """Python's cyclic garbage collector paused for work that allocates many small dicts and lists and no
    cycles: each stage (import, export, the readers and writers) and the whole of `load`, `save` and `convert`.
    Its scans of every live container made a 100,000-element scene's export about a third slower per element than
    a 1,000-element one's (benchmarks/scaling.py), and each stage's end let it scan again all the stage had made.
    What a conversion drops is freed by reference counting, since its stages leave no cycles behind (what would
    hold one is emptied when its work is done: writers/template.py `_render`, assets.collect, readers/pbrt.py;
    tests/api/test_gc_pause.py counts what is left). Nested pauses leave it as the outermost found it."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()

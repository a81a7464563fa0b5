"""pbrt scene reader: the entry point `read_pbrt` for pbrt-v3, pbrt-v4 and LuxRender 1.x scenes, to a NativeScene.

The reader is split along pbrt-v4's own lines (mmp/pbrt-v4 src/pbrt/parser.cpp and src/pbrt/scene.cpp):

- readers/pbrt_tokens.py: the tokenizer (parser.cpp Tokenizer);
- readers/pbrt_grammar.py: the one directive loop and the reading of arguments and parameter lists (parser.cpp
  `parse`, `parseParameters`), dialect-neutral;
- readers/pbrt_state.py: the graphics state, transform stack, attributes and named things, and a handler per
  directive that builds the nodes (scene.cpp BasicSceneBuilder; pbrt-v3 src/core/api.cpp);
- one module per dialect, holding only what differs (type tables, the directive table, defaults, where a
  directive may appear): readers/pbrt_v3.py, readers/pbrt_v4.py, readers/luxrender.py.

The rule headers (rules/pbrt-v3.yaml, pbrt-v4.yaml, luxrender.yaml `read:`) name `read_pbrt` with the dialect.
"""
from __future__ import annotations

import gc
from pathlib import Path

from ..native import NativeScene
from .luxrender import LuxRenderReader
from .pbrt_v3 import PbrtV3Reader
from .pbrt_v4 import PbrtV4Reader

__all__ = ["read_pbrt", "DIALECTS"]

#: Format id -> its reader.
DIALECTS: dict[str, type[PbrtV3Reader]] = {"pbrt-v3": PbrtV3Reader, "pbrt-v4": PbrtV4Reader,
                                           "luxrender": LuxRenderReader}


def read_pbrt(path: str | Path, dialect: str = "pbrt-v3") -> NativeScene:
    """Read a pbrt scene file (and its Includes) into a NativeScene.

    Raises ParseError, located at file:line:col, on any syntax error, a
    truncated file, a missing include or an unclosed block.
    """
    cls = DIALECTS.get(dialect)
    if cls is None:
        raise ValueError(f"unsupported pbrt dialect {dialect!r} (known: {', '.join(DIALECTS)})")
    enabled = gc.isenabled()
    gc.disable()  # many small containers; cyclic GC nearly doubles parse time
    reader = None
    try:
        reader = cls(Path(path), dialect)
        return reader.read()
    finally:
        if reader is not None:
            reader.handlers.clear()  # bound methods of the reader: a cycle that would hold it, and all it read
        if enabled:
            gc.enable()

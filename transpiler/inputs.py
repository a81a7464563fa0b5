"""What a scene may read, and how much of it: the rules every reader follows when it opens a file.

- The folder rule: a file the scene includes (pbrt/Lux `Include`, pbrt-v4 `Import`, Mitsuba `<include>`,
  LuxCore `scene.file`) must lie inside the main scene's folder, as assets must (engine/importer.py), unless
  the user allows outside assets. The check is made on the resolved path (a symlink counts where it points)
  and before the file is opened, so a refused file is never read.
- The size bound: no scene file, and no compressed stream once inflated, may hold more than
  `max_input_size` bytes (`--max-input-size`); compressed data is inflated in bounded chunks, so a
  decompression bomb is refused when it passes the bound, not after it filled the memory.
- Quotes: an error quotes at most a short token of a file's content (`excerpt`), so a file that is not a
  scene is never echoed.

The policy of the running conversion is thread- and context-local (`using`), like the accuracy knobs
(transpiler/accuracy.py), so readers and mesh readers deep in a conversion see it without a parameter.
"""
from __future__ import annotations

import os
import re
import zlib
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from .errors import ConversionError, Loc, ParseError

#: 8 GiB: more than any scene file or mesh stream seen in the corpus by far, less than what exhausts a
#: workstation's memory once the text is tokenized.
DEFAULT_MAX_INPUT_SIZE = 8 << 30
_CHUNK = 1 << 22  # inflate 4 MiB of output at a time


@dataclass(frozen=True)
class Policy:
    """What the running conversion may read: files outside the main scene's folder, and how many bytes."""

    allow_outside: bool = False
    max_input_size: int = DEFAULT_MAX_INPUT_SIZE


_CURRENT: ContextVar[Policy] = ContextVar("transpiler_inputs", default=Policy())


def current() -> Policy:
    """The policy of the running conversion (the defaults outside one: folder rule on, 8 GiB)."""
    return _CURRENT.get()


@contextmanager
def using(policy: Policy) -> Iterator[None]:
    """Make `policy` the running conversion's for the block (api.load and api.save set it)."""
    token = _CURRENT.set(policy)
    try:
        yield
    finally:
        _CURRENT.reset(token)


def check_inside(path: Path, top: Path, loc: Loc | None, what: str = "included file") -> None:
    """Refuse `path` unless it lies in the folder `top` (the main scene's) or outside files are allowed.

    Called before the file is opened: a refused file is never read."""
    if current().allow_outside:
        return
    top = top.resolve()
    if not path.resolve().is_relative_to(top):
        raise ConversionError(f"{what} '{path}' lies outside the scene's folder {top} "
                              "(use --allow-outside-assets to accept it)", loc)


def size_text(n: int) -> str:
    """A byte count as people write it: 8 GiB, 1.5 MiB, 512 bytes."""
    for unit, shift in (("GiB", 30), ("MiB", 20), ("KiB", 10)):
        if n >= 1 << shift:
            v = n / (1 << shift)
            return f"{v:.0f} {unit}" if v == int(v) else f"{v:.1f} {unit}"
    return f"{n} bytes"


def parse_size(text: str) -> int:
    """`--max-input-size`: a byte count with an optional K, M, G or T suffix (powers of 1024)."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([kmgt]?)(?:i?b)?\s*", text, re.IGNORECASE)
    if not m:
        raise ValueError(f"--max-input-size takes a size such as 8G, 512M or 100000, not {text!r}")
    n = int(float(m.group(1)) * (1 << (10 * " kmgt".index(m.group(2).lower() or " "))))
    if n <= 0:
        raise ValueError("--max-input-size must be positive")
    return n


def _too_big(path: Path | str, size: str, loc: Loc | None) -> ParseError:
    limit = current().max_input_size
    return ParseError(f"{path} {size}, more than --max-input-size {size_text(limit)} "
                      "(give a larger --max-input-size to read it)", loc or Loc.of(path))


def read_bytes(path: Path, loc: Loc | None = None) -> bytes:
    """The bytes of a scene file, refused beyond `max_input_size` before it is read (OSError as
    Path.read_bytes raises it)."""
    limit = current().max_input_size
    with open(path, "rb") as f:
        size = os.fstat(f.fileno()).st_size
        if size > limit:
            raise _too_big(path, f"holds {size_text(size)}", loc)
        data = f.read(limit + 1)  # a file that grows while it is read is bounded too
    if len(data) > limit:
        raise _too_big(path, f"holds more than {size_text(limit)}", loc)
    return data


def gunzip(data: bytes, path: Path | str, loc: Loc | None = None) -> bytes:
    """gzip data (every member, as gzip.decompress reads them) inflated in bounded chunks: refused with a
    located error as soon as the output passes `max_input_size`, and when the data is not gzip."""
    limit = current().max_input_size
    out = bytearray()
    rest = data
    try:
        while True:
            d = zlib.decompressobj(wbits=31)  # 31: a gzip header and trailer (zlib manual, inflateInit2)
            pending = rest
            while not d.eof:
                if not pending:
                    raise ParseError("the gzip data is truncated", loc or Loc.of(path))
                chunk = d.decompress(pending, _CHUNK)
                pending = d.unconsumed_tail
                out += chunk
                if len(out) > limit:
                    raise _too_big(path, f"inflates to more than {size_text(limit)}", loc)
            rest = d.unused_data.lstrip(b"\0")  # gzip pads members with zeros (gzip.py _GzipReader)
            if not rest:
                return bytes(out)
    except zlib.error as exc:
        raise ParseError(f"not valid gzip data ({exc})", loc or Loc.of(path)) from None
    except MemoryError:
        raise ParseError(f"not enough memory to inflate {path} ({size_text(len(out))} so far; "
                         "a smaller --max-input-size refuses it sooner)", loc or Loc.of(path)) from None


class BoundedInflater:
    """One zlib stream in a buffer, inflated on demand in bounded chunks (Mitsuba `.serialized` meshes).

    `read(n)` returns up to n more bytes; `skip_to_end(limit)` runs the stream to its end discarding the
    output, refusing when more than `limit` bytes come out; `end` is the offset just after the stream."""

    def __init__(self, buf, start: int) -> None:
        self.buf, self.start, self.pos = buf, start, start
        self.d = zlib.decompressobj()
        self.pending = b""
        self.produced = 0

    def _more(self, n: int) -> bytes:
        if self.d.eof:
            return b""
        if not self.pending:
            if self.pos >= len(self.buf):
                raise EOFError
            self.pending = self.buf[self.pos:self.pos + _CHUNK]
            self.pos += len(self.pending)
        out = self.d.decompress(self.pending, n)
        self.pending = self.d.unconsumed_tail
        self.produced += len(out)
        return out

    def read(self, n: int) -> bytearray:
        """Up to n more bytes of output (fewer only at the end of the stream); EOFError when the buffer
        ends before the stream does, zlib.error when the data is corrupt."""
        out = bytearray()
        while len(out) < n and not self.d.eof:
            out += self._more(min(n - len(out), _CHUNK))
        return out

    def skip_to_end(self, limit: int) -> int:
        """Run the stream to its end without keeping the output; the total output, or OverflowError as
        soon as it passes `limit`."""
        while not self.d.eof:
            self._more(_CHUNK)
            if self.produced > limit:
                raise OverflowError(self.produced)
        return self.produced

    @property
    def end(self) -> int:
        """The offset just after the stream (valid once it reached its end)."""
        return self.pos - len(self.pending) - len(self.d.unused_data)


_NAME_PREFIX = re.compile(r"[A-Za-z_][A-Za-z0-9_.+-]*")


def excerpt(text: str, limit: int = 32) -> str:
    """At most a short token of a file's content, for an error message (a file that is not a scene must
    never be echoed): a name-like text whole up to `limit` characters; otherwise its name-like start, or
    its first 8 characters when it has none, with '...' marking the cut."""
    m = _NAME_PREFIX.match(text)
    if m and m.end() == len(text) and len(text) <= limit:
        return text
    head = m.group(0)[:limit] if m else text[:8]
    return head + "..." if head != text else head

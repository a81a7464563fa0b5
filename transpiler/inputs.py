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
import stat
import zlib
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO, Iterator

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


def _too_big(path: Path | str, what: str, loc: Loc | None) -> ParseError:
    """The refusal of a file beyond the bound, located where it is named (else at the file itself);
    `what` says how big it is."""
    text = f"{path} {what}" if loc else f"the file {what}"
    return ParseError(f"{text} (a larger --max-input-size accepts it)", loc or Loc.of(path))


def open_regular(path: Path, loc: Loc | None = None) -> tuple[BinaryIO, int]:
    """A scene file opened for reading, and its size: refused unless it is a regular file, and refused
    beyond `max_input_size` before any of it is read (OSError as `open` raises it)."""
    # O_NONBLOCK: a FIFO put where a checked regular file was is refused instead of blocking the open.
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    f = open(fd, "rb")
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ParseError(f"{path} is not a regular file" if loc else "not a regular file", loc or Loc.of(path))
        check_size(st.st_size, path, loc)
    except BaseException:
        f.close()
        raise
    return f, st.st_size


def check_size(size: int, path: Path | str, loc: Loc | None = None) -> None:
    """Refuse a file once `size` bytes of it are known to pass `max_input_size`."""
    limit = current().max_input_size
    if size > limit:
        raise _too_big(path, f"holds {size_text(size)}, more than --max-input-size {size_text(limit)}", loc)


def read_bytes(path: Path, loc: Loc | None = None) -> bytes:
    """The bytes of a scene file, refused beyond `max_input_size` before it is read (OSError as
    Path.read_bytes raises it)."""
    f, size = open_regular(path, loc)
    with f:
        return read_open(f, size, path, loc)


def read_open(f: BinaryIO, size: int, path: Path, loc: Loc | None = None) -> bytes:
    """The rest of a file that `open_regular` opened, `size` bytes by its fstat; a file that grows while
    it is read is bounded too."""
    limit = current().max_input_size
    data = f.read(size + 1)  # not read(limit): CPython allocates the size asked for up front
    if len(data) > size:
        data += f.read(limit + 1 - len(data))
    if len(data) > limit:
        raise _too_big(path, f"holds more than --max-input-size {size_text(limit)}", loc)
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
                    raise _too_big(path, f"inflates to more than --max-input-size {size_text(limit)}", loc)
            rest = d.unused_data.lstrip(b"\0")  # gzip pads members with zeros (gzip.py _GzipReader)
            if not rest:
                return bytes(out)
    except zlib.error as exc:
        raise ParseError(f"not valid gzip data ({exc})", loc or Loc.of(path)) from None
    except MemoryError:
        raise ParseError(f"not enough memory to inflate {path} ({size_text(len(out))} so far; "
                         "a smaller --max-input-size refuses it sooner)", loc or Loc.of(path)) from None


class BoundedInflater:
    """One zlib stream in a buffer, inflated on demand in bounded chunks (Mitsuba `.serialized` meshes):
    a reader takes what a header declares and no more, so a stream that inflates to gigabytes costs only
    what was asked for.

    `read(n)` returns up to n more bytes, `read_until(sep, limit)` the bytes before `sep`;
    `skip_to_end(limit)` runs the stream to its end discarding the output, refusing when more than `limit`
    bytes came out in all; `end` is the offset just after the stream. EOFError: the buffer ends before the
    stream; zlib.error: the data is corrupt."""

    def __init__(self, buf, start: int) -> None:
        self.buf, self.pos = buf, start
        self.d = zlib.decompressobj()
        self.pending = b""  # input not yet given to zlib
        self.out = bytearray()  # output not yet read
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
        """Up to n more bytes of output (fewer only at the end of the stream)."""
        got = self.out[:n]
        del self.out[:n]
        while len(got) < n and not self.d.eof:
            got += self._more(min(n - len(got), _CHUNK))
        return got

    def read_until(self, sep: bytes, limit: int) -> bytearray | None:
        """The output up to `sep` (which is consumed too); None when it is not within `limit` bytes."""
        while True:
            i = self.out.find(sep)
            if 0 <= i <= limit:
                got = self.out[:i]
                del self.out[:i + len(sep)]
                return got
            if len(self.out) > limit or self.d.eof:
                return None
            self.out += self._more(256)

    def skip_to_end(self, limit: int) -> None:
        """Run the stream to its end without keeping the output; OverflowError as soon as the stream's
        whole output passes `limit` bytes."""
        self.out.clear()
        while not self.d.eof:
            self._more(max(1, min(_CHUNK, limit + 1 - self.produced)))
            if self.produced > limit:
                raise OverflowError(self.produced)

    @property
    def end(self) -> int:
        """The offset just after the stream (once it reached its end)."""
        # The last input given to zlib ends at pos; what it left after the stream's end is unused_data.
        return self.pos - len(self.d.unused_data)


_NAME_PREFIX = re.compile(r"[A-Za-z_][A-Za-z0-9_.+ -]*")


def excerpt(text: str, limit: int = 32) -> str:
    """At most a short token of a file's content, for an error message (a file that is not a scene must
    never be echoed): a name-like text (letters, digits, spaces, `_.+-`: a directive, a parameter's
    `"float radius"`) whole up to `limit` characters; otherwise its name-like start, or its first 8
    characters when it has none, with '...' marking the cut (`root:x:0:0:...` is quoted as 'root...')."""
    m = _NAME_PREFIX.match(text)
    if m and m.end() == len(text) and len(text) <= limit:
        return text
    head = m.group(0)[:limit] if m else text[:8]
    return head + "..." if head != text else head

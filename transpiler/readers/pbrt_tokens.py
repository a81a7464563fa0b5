"""Tokenizer for pbrt-like scene text (pbrt-v3, pbrt-v4, LuxRender 1.x).

It knows lexical syntax only: whitespace, `#` comments, double-quoted strings,
`[` `]` and bare tokens. Which directives and parameter types exist is the
business of each reader.

Tokens are scanned in batches by the compiled scanner `transpiler/_pbrtscan.c` when it
was built (TRANSPILER_PURE_PYTHON=1 turns it off): it gives the regex path's tokens, and
leaves to that path the ones it does not take (strings with escapes, errors, a token at a
window's edge, text outside ASCII).

Speed matters for meshes written inline: a bracket body that holds no `"` and
no `#` is handed out whole as one BODY token (found with `str.find`, so the
regex engine never walks the numbers), and `parse_numbers` turns it into a
numpy array in one call (compiled, or `np.fromstring`). Only bodies with strings or comments
go through the token-by-token path. Locations are kept as character offsets
and turned into 1-based line/column on demand by counting newlines from a cursor
that follows the reader through the file (no index of every line is built).

Memory matters too: an ASCII file larger than `WINDOW` is read through a window
that moves on as the tokens are read (`open_lexer`), so a mesh-heavy file's text
is not held whole, nor twice (bytes and str), while its arrays are built.
"""
from __future__ import annotations

import bisect
import os
import re
from pathlib import Path
from typing import BinaryIO, NamedTuple

import numpy as np

from .. import numtext
from ..errors import Loc, ParseError

try:
    from .. import _pbrtscan
except ImportError:  # built without a C compiler: the regex path alone
    _pbrtscan = None
if os.environ.get("TRANSPILER_PURE_PYTHON"):
    _pbrtscan = None

# Token kinds.
STRING = "string"      # a quoted string; value is the decoded text
WORD = "word"          # a bare token: directive name, number, true/false
LBRACKET = "["         # `[` whose body needs token-by-token reading
RBRACKET = "]"
BODY = "body"          # a whole `[ ... ]` with no `"`/`#`/`[` inside; value is the raw body


class Token(NamedTuple):
    """One token; `pos` is the character offset of its first character."""

    kind: str
    value: str
    pos: int


# Whitespace and comments are skipped possessively so that a failed match
# (only at end of input) cannot backtrack exponentially over blank runs.
_TOKEN_RE = re.compile(
    r'(?:[ \t\r\n]++|#[^\n]*+)*+'
    r'(?:"([^"\\\n]*+(?:\\.[^"\\\n]*+)*+)"'   # 1: complete string
    r'|([\[\]])'                              # 2: bracket
    r'|([^ \t\r\n"\[\]#]++)'                  # 3: bare token
    r'|("))'                                  # 4: unterminated string
)
_WORD_IN_BODY_RE = re.compile(r'[^ \t\r\n]+')
_NUMBER_RE = re.compile(
    r'[+-]?(?:\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?|inf|infinity|nan)',
    re.IGNORECASE,
)
_INT_RE = re.compile(r'[+-]?\d+')
_new_token = tuple.__new__  # Token(...) without NamedTuple's slower __new__
if _pbrtscan is not None:
    _pbrtscan.setup(Token, WORD, STRING, LBRACKET, RBRACKET, BODY)
#: How many tokens one call of the compiled scanner hands out at most.
_BATCH = 512
#: From how many characters on Lexer.loc counts newlines with the compiled scanner (below, str.count costs less
#: than the call).
_LONG_SPAN = 1024
_ESCAPES = {"b": "\b", "f": "\f", "n": "\n", "r": "\r", "t": "\t",
            "\\": "\\", "'": "'", '"': '"'}
_ESCAPE_RE = re.compile(r'\\(.)')
_OCTAL_ESCAPE_RE = re.compile(r'\\([0-7]{1,3}|.)')
# LuxRender 1.x and LuxCore's .lxs lexers (LuxRender/Lux core/luxlex.l, LuxCoreRender/LuxCore
# src/luxcore/luxparser/luxlex.l): `\ddd` is three *decimal* digits (atoi, & 0xff), any other escaped character
# stands for itself.
_LUXRENDER_ESCAPE_RE = re.compile(r'\\([0-9]{3}|.)')


def read_text(path: str | Path, loc: Loc | None = None) -> str:
    """The text of a scene file: UTF-8 (a BOM is dropped), latin-1 as a
    fallback, gzip-compressed when the name ends in `.gz`; bounded by
    --max-input-size (transpiler/inputs.py), refused at `loc` beyond it."""
    from ..inputs import read_bytes

    return _decode(read_bytes(Path(path), loc), path, loc)


def _decode(data: bytes, path: str | Path, loc: Loc | None) -> str:
    from ..inputs import gunzip

    if str(path).endswith(".gz"):
        data = gunzip(data, path, loc)
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        raise ParseError("UTF-16 input is not supported", Loc.of(path))
    try:
        try:
            return data.decode("utf-8-sig")
        except UnicodeDecodeError:
            return data.decode("latin-1")
    except MemoryError:
        raise ParseError(f"not enough memory to read {path} ({len(data)} bytes; a smaller --max-input-size "
                         "refuses it sooner)", loc or Loc.of(path)) from None


#: An ASCII file larger than this is read a window of about this many characters at a time: a mesh-heavy
#: file's text is then not held whole (nor twice, as bytes and as str) while its arrays are built.
WINDOW = 8 << 20
#: How much text before the token being read a new window keeps, so that the location of the directive
#: whose parameters ran past the old window is still counted in memory.
_LOOKBEHIND = 1 << 18
_HAS_PREAD = hasattr(os, "pread")  # not on Windows, where every file is read whole


def open_lexer(path: Path, loc: Loc | None = None, **options: bool) -> Lexer:
    """A Lexer over the scene file `path` (read_text's rules; `loc` is where the file is named).

    A large plain-ASCII file is read through a window (`WINDOW`); any other is read whole."""
    from ..inputs import open_regular, read_open

    f, size = open_regular(path, loc)
    try:
        if size > WINDOW and _HAS_PREAD and not str(path).endswith(".gz"):
            first = os.pread(f.fileno(), WINDOW, 0)
            if first.isascii():
                lexer = Lexer(first.decode("ascii"), path, source=_Source(f, path, loc, len(first) < WINDOW),
                              **options)
                f = None  # the lexer owns it now
                return lexer
        data = read_open(f, size, path, loc)
    finally:
        if f is not None:
            f.close()
    return Lexer(_decode(data, path, loc), path, **options)


class _Source:
    """The open file behind a windowed Lexer, and what is known about the lines before its window."""

    def __init__(self, f: BinaryIO, path: Path, loc: Loc | None, at_end: bool) -> None:
        self.f, self.fd, self.path, self.loc = f, f.fileno(), path, loc
        self.more = not at_end  # False once a read came back short: the window ends at the end of the file
        # Window starts seen so far, with the newlines before each and where its line starts.
        self.starts: list[int] = [0]
        self.lines: list[int] = [0]
        self.line_starts: list[int] = [0]

    def read(self, start: int, end: int) -> bytes:
        from ..inputs import check_size

        data = os.pread(self.fd, end - start, start)
        if len(data) < end - start:
            self.more = False
        check_size(start + len(data), self.path, self.loc)
        return data

    def find(self, byte: bytes, start: int) -> int:
        """The offset of the first `byte` at or after `start`, -1 if the file has none, -2 if a
        non-ASCII byte comes first (read in chunks, holding none of them)."""
        while True:
            chunk = os.pread(self.fd, WINDOW, start)
            i = chunk.find(byte)
            if not (chunk if i < 0 else chunk[:i]).isascii():
                return -2
            if i >= 0:
                return start + i
            if len(chunk) < WINDOW:
                return -1
            start += len(chunk)

    def close(self) -> None:
        self.f.close()


class Lexer:
    """Tokens of one file, read on demand with one token of look-ahead.

    `text` is the file's text, or for a large ASCII file (`open_lexer`) a window of it that starts at
    character `base`; token offsets are always offsets in the whole file."""

    _source: _Source | None = None

    def __init__(self, text: str, file: str | Path, octal_escapes: bool = False, luxrender_escapes: bool = False,
                 source: _Source | None = None) -> None:
        self.file = str(file)
        if source is not None:  # a window of the file (open_lexer): its scans check the window's edge
            self._source = source
        self._hold(text, 0, 0)
        self._peeked: Token | None = None
        # Tokens the compiled scanner handed out and the reader has not taken yet, last first (list.pop).
        self._batch: list[Token] = []
        self._compiled = _pbrtscan is not None
        # Lexer.loc's cursor: a file offset, the newlines before it and where its line starts.
        self._at = self._line = self._line_start = 0
        self._luxrender = luxrender_escapes
        self._escape_re = _LUXRENDER_ESCAPE_RE if luxrender_escapes else _OCTAL_ESCAPE_RE if octal_escapes else _ESCAPE_RE

    def close(self) -> None:
        """Close the file behind a windowed lexer (nothing to do for a text read whole)."""
        if self._source is not None:
            self._source.close()

    @property
    def end(self) -> int:
        """The file offset of the end of the text read so far (of the file, once the last token is read)."""
        return self.base + len(self.text)

    # -- locations -------------------------------------------------------
    def loc(self, where: int | Token) -> Loc:
        """1-based line and column of a file offset or token."""
        pos = where.pos if isinstance(where, Token) else where
        text, at, base = self.text, self._at, self.base
        if pos >= at:  # the reader asks in file order: count the newlines from the cursor on, and move it
            # past a mesh body, compiled (16 bytes at a time; None for a text that is not ASCII)
            got = _pbrtscan.newlines(text, at - base, pos - base) if pos - at > _LONG_SPAN and self._compiled \
                else None
            if got is None:
                n = text.count("\n", at - base, pos - base)
                last = text.rfind("\n", at - base, pos - base) if n else -1
            else:
                n, last = got
            if n:
                self._line += n
                self._line_start = base + last + 1
            self._at = pos
            return Loc(self.file, self._line + 1, pos - self._line_start + 1)
        if pos < base:
            return self._loc_before_window(pos)
        # an earlier token (a directive, once its parameters are read): back from the cursor
        n = text.count("\n", pos - base, at - base)
        if not n:
            return Loc(self.file, self._line + 1, pos - self._line_start + 1)
        r = text.rfind("\n", 0, pos - base)
        start = self._source.line_starts[-1] if r < 0 and base else base + r + 1  # type: ignore[union-attr]
        return Loc(self.file, self._line - n + 1, pos - start + 1)

    def _loc_before_window(self, pos: int) -> Loc:
        """The location of an offset before the window, counted in the file from the window start before it."""
        src = self._source
        assert src is not None
        i = bisect.bisect_right(src.starts, pos) - 1
        start = src.starts[i]
        data = os.pread(src.fd, pos - start, start)
        n = data.count(b"\n")
        line_start = start + data.rfind(b"\n") + 1 if n else src.line_starts[i]
        return Loc(self.file, src.lines[i] + n + 1, pos - line_start + 1)

    def eof_loc(self) -> Loc:
        while self._slide():
            pass
        return self.loc(self.end)

    def error(self, message: str, where: int | Token) -> ParseError:
        return ParseError(message, self.loc(where))

    # -- the window ------------------------------------------------------
    def _slide(self, until: int | None = None) -> bool:
        """Move the window on from the scan position, to the file offset `until` at least; False at the end
        of the file. The text before the scan position is dropped, but for `_LOOKBEHIND` characters."""
        src = self._source
        if src is None or not src.more:
            return False
        base, text = self.base, self.text
        scan = base + self.pos
        keep = max(base, scan - _LOOKBEHIND)
        if self._at < keep:  # move the cursor to the new window start through the text being dropped
            self.loc(keep)
        if keep > base:  # record the new start: the newlines before it, and where its line starts
            n = text.count("\n", keep - base, self._at - base)
            r = text.rfind("\n", 0, keep - base)
            src.starts.append(keep)
            src.lines.append(self._line - n)
            src.line_starts.append(base + r + 1 if r >= 0 else src.line_starts[-1])
        old_end = base + len(text)
        new_end = max(old_end + max(WINDOW, old_end - keep), (until or 0) + WINDOW)
        # The new window is read from the file whole, the kept part again, rather than joined to the old one:
        # a window grown for a body of hundreds of MB then costs its bytes and its text, not a third copy.
        self.text = text = ""
        data = src.read(keep, new_end)
        if not data.isascii():
            self._read_whole()
            return True
        self._hold(data.decode("ascii"), keep, scan - keep)
        return True

    def _read_whole(self) -> None:
        """The window met a byte outside ASCII: read the whole file as `read_text` does. Every offset handed
        out so far lies in the ASCII part before that byte, where a character is a byte, so it stays valid."""
        src = self._source
        assert src is not None
        scan = self.base + self.pos
        src.more = False
        self._hold(read_text(src.path, src.loc), 0, scan)

    def _hold(self, text: str, base: int, pos: int) -> None:
        """Make `text` the window, starting at file offset `base`, with the scan at `pos` in it."""
        self.text, self.base, self.pos = text, base, pos
        # A token that ends at the window's edge may go on past it, unless the window ends the file.
        more = self._source is not None and self._source.more
        self._edge = len(text) if more else len(text) + 1

    # -- tokens ----------------------------------------------------------
    def peek(self) -> Token | None:
        if self._peeked is None:
            self._peeked = self._batch.pop() if self._batch else self._scan()
        return self._peeked

    def next(self) -> Token | None:
        tok = self._peeked
        if tok is not None:
            self._peeked = None
            return tok
        if self._batch:
            return self._batch.pop()
        return self._scan()

    def _scan(self) -> Token | None:
        """The next token: a batch from the compiled scanner, or (for a token it leaves, and when it is not
        built) one from the regex path. The batch is taken only once the last one is used up, so `pos` is
        then where the reader is, as the window (`_slide`) needs."""
        if self._compiled:
            got = _pbrtscan.scan(self.text, self.pos, self._edge, self.base, _BATCH)
            if got is None:  # not ASCII
                self._compiled = False
            else:
                batch, self.pos = got
                if batch:
                    self._batch = batch
                    return batch.pop()
        # Chosen per call rather than bound to the instance once: a bound method held by its own object is a
        # cycle, and would keep the lexer and its window alive until the cyclic collector runs.
        return self._scan_window() if self._source is not None else self._scan_one()

    def _scan_one(self) -> Token | None:
        return self._token(_TOKEN_RE.match(self.text, self.pos))

    def _scan_window(self) -> Token | None:
        """`_scan` of a windowed lexer (one `open_lexer` made): a token that reaches the window's edge may go on
        past it, and an unmatched rest may be only the blank end of the window, so the window moves on first."""
        m = _TOKEN_RE.match(self.text, self.pos)
        if (m is None or m.end() >= self._edge or m.lastindex == 4) and self._slide():
            return self._scan()
        return self._token(m)

    def _token(self, m: re.Match | None) -> Token | None:
        if m is None:
            self.pos = len(self.text)
            return None
        self.pos = m.end()
        idx = m.lastindex
        base = self.base
        if idx == 3:
            return _new_token(Token, (WORD, m.group(3), base + m.start(3)))
        if idx == 1:
            s = m.group(1)
            if "\\" in s:
                s = self._unescape(s, base + m.start(1))
            return _new_token(Token, (STRING, s, base + m.start(1) - 1))
        if idx == 2:
            p = m.start(2)
            if m.group(2) == "]":
                return _new_token(Token, (RBRACKET, "]", base + p))
            return self._bracket(p)
        raise self.error("unterminated string", base + m.start(4))

    def _bracket(self, p: int) -> Token:
        """`[` at text offset p: the whole body as one BODY token when it is plain."""
        q = self.text.find("]", p + 1)
        if q < 0 and self._source is not None and self._source.more:
            self.pos = p  # the window keeps the bracket
            close = self._source.find(b"]", self.end)
            if close == -1:
                raise self.error("missing ']' (end of file reached)", self.base + p)
            if close == -2:
                self._read_whole()
            else:
                self._slide(close)
            p = self.pos
            q = self.text.find("]", p + 1)
        text, base = self.text, self.base
        if q < 0:
            raise self.error("missing ']' (end of file reached)", base + p)
        body = text[p + 1:q]
        if '"' in body or "#" in body or "[" in body:
            self.pos = p + 1
            return Token(LBRACKET, "[", base + p)
        self.pos = q + 1
        return Token(BODY, body, base + p)

    def _unescape(self, s: str, start: int) -> str:
        def repl(m: re.Match) -> str:
            c = m.group(1)
            if c in _ESCAPES:
                return _ESCAPES[c]
            if self._luxrender:
                return chr(int(c) & 0xFF) if len(c) == 3 else c
            if c[0] in "01234567":
                return chr(int(c, 8))
            raise self.error(f"invalid escape sequence '\\{c}' in string", start + m.start())
        return self._escape_re.sub(repl, s)

    def body_words(self, tok: Token) -> list[Token]:
        """The bare words of a BODY token, each with its own offset."""
        base = tok.pos + 1
        return [Token(WORD, m.group(), base + m.start())
                for m in _WORD_IN_BODY_RE.finditer(tok.value)]


# -- numbers --------------------------------------------------------------

def parse_numbers(body: str, integer: bool = False) -> np.ndarray:
    """All numbers of a whitespace-separated body in one call (transpiler/numtext.py: compiled, or numpy).

    Returns float64, or int64 when `integer` and every item is an integer
    literal; an integer request with non-integer items returns float64, so
    the reader decides between truncating and refusing. Raises ValueError
    when an item is not a number (see `find_bad_number`).
    """
    return parse_checked_numbers(body, integer)[0]


def parse_checked_numbers(body: str, integer: bool = False) -> tuple[np.ndarray, bool]:
    """`parse_numbers`, and whether the numbers are known to be finite and within int64
    (numtext.checked_numbers), so the reader can skip its own range check."""
    if not body or body.isspace():
        return np.empty(0, dtype=np.int64 if integer else np.float64), True
    return numtext.checked_numbers(body, integer)


def is_number(word: str) -> bool:
    return _NUMBER_RE.fullmatch(word) is not None


def is_integer(word: str) -> bool:
    return _INT_RE.fullmatch(word) is not None


def find_bad_number(words: list[Token], integer: bool = False) -> Token | None:
    """The first word that is not a number (not an integer, if asked)."""
    test = is_integer if integer else is_number
    for w in words:
        if not test(w.value):
            return w
    return None

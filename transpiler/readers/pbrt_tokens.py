"""Tokenizer for pbrt-like scene text (pbrt-v3, pbrt-v4, LuxRender 1.x).

It knows lexical syntax only: whitespace, `#` comments, double-quoted strings,
`[` `]` and bare tokens. Which directives and parameter types exist is the
business of each reader.

Speed matters for meshes written inline: a bracket body that holds no `"` and
no `#` is handed out whole as one BODY token (found with `str.find`, so the
regex engine never walks the numbers), and `parse_numbers` turns it into a
numpy array in one call (compiled, or `np.fromstring`). Only bodies with strings or comments
go through the token-by-token path. Locations are kept as character offsets
and turned into 1-based line/column on demand by counting newlines from a cursor
that follows the reader through the file (no index of every line is built).
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .. import numtext
from ..errors import Loc, ParseError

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
    from ..inputs import gunzip, read_bytes

    data = read_bytes(Path(path), loc)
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


class Lexer:
    """Tokens of one file, read on demand with one token of look-ahead."""

    def __init__(self, text: str, file: str | Path, octal_escapes: bool = False, luxrender_escapes: bool = False) -> None:
        self.text = text
        self.file = str(file)
        self.pos = 0
        self._peeked: Token | None = None
        # Lexer.loc's cursor: an offset, the newlines before it and where its line starts.
        self._at = self._line = self._line_start = 0
        self._luxrender = luxrender_escapes
        self._escape_re = _LUXRENDER_ESCAPE_RE if luxrender_escapes else _OCTAL_ESCAPE_RE if octal_escapes else _ESCAPE_RE

    # -- locations -------------------------------------------------------
    def loc(self, where: int | Token) -> Loc:
        """1-based line and column of an offset or token."""
        pos = where.pos if isinstance(where, Token) else where
        text, at = self.text, self._at
        if pos >= at:  # the reader asks in file order: count the newlines from the cursor on, and move it
            n = text.count("\n", at, pos)
            if n:
                self._line += n
                self._line_start = text.rfind("\n", at, pos) + 1
            self._at = pos
            return Loc(self.file, self._line + 1, pos - self._line_start + 1)
        # an earlier token (a directive, once its parameters are read): back from the cursor
        n = text.count("\n", pos, at)
        start = text.rfind("\n", 0, pos) + 1 if n else self._line_start
        return Loc(self.file, self._line - n + 1, pos - start + 1)

    def eof_loc(self) -> Loc:
        return self.loc(len(self.text))

    def error(self, message: str, where: int | Token) -> ParseError:
        return ParseError(message, self.loc(where))

    # -- tokens ----------------------------------------------------------
    def peek(self) -> Token | None:
        if self._peeked is None:
            self._peeked = self._scan()
        return self._peeked

    def next(self) -> Token | None:
        tok = self._peeked
        if tok is not None:
            self._peeked = None
            return tok
        return self._scan()

    def _scan(self) -> Token | None:
        m = _TOKEN_RE.match(self.text, self.pos)
        if m is None:
            self.pos = len(self.text)
            return None
        self.pos = m.end()
        idx = m.lastindex
        if idx == 3:
            return _new_token(Token, (WORD, m.group(3), m.start(3)))
        if idx == 1:
            s = m.group(1)
            if "\\" in s:
                s = self._unescape(s, m.start(1))
            return _new_token(Token, (STRING, s, m.start(1) - 1))
        if idx == 2:
            p = m.start(2)
            if m.group(2) == "]":
                return _new_token(Token, (RBRACKET, "]", p))
            return self._bracket(p)
        raise self.error("unterminated string", m.start(4))

    def _bracket(self, p: int) -> Token:
        """`[` at offset p: the whole body as one BODY token when it is plain."""
        text = self.text
        q = text.find("]", p + 1)
        if q < 0:
            raise self.error("missing ']' (end of file reached)", p)
        body = text[p + 1:q]
        if '"' in body or "#" in body or "[" in body:
            return Token(LBRACKET, "[", p)
        self.pos = q + 1
        return Token(BODY, body, p)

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

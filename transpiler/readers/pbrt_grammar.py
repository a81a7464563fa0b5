"""The pbrt grammar: the one directive loop and the reading of a directive's arguments and parameter list.

This is the part of a pbrt reader that pbrt-v4 keeps in its parser (mmp/pbrt-v4 src/pbrt/parser.cpp): `parse()`
takes one directive name at a time from the tokenizer and hands it, with its arguments and its `"type name"
value` list (`parseParameters`), to a target; `Include` opens another file in place. Here the target is a
table of handlers (`handlers`, filled by each dialect: readers/pbrt_v3.py, pbrt_v4.py, luxrender.py) whose
methods live in readers/pbrt_state.py; a handler pulls its own arguments with the helpers below, so that a
directive's arguments are read by the code that knows how many it takes. Every dialect shares this grammar:
LuxRender 1.x parses the same syntax (LuxRender/Lux core/luxparse.y, a yacc grammar descended from pbrt-v1's),
and pbrt-v3's parser (mmp/pbrt-v3 src/core/parser.cpp) is pbrt-v4's predecessor.

What differs per dialect is data, read from class attributes the dialect sets: `types` (declared type ->
normalised Param.type), `groups` (values per item), `truncate_integers`, `luxrender_escapes` (the string
escapes of LuxRender's lexer), `_bools` (how a bool is written), and `_convert` overrides where a dialect reads a
value type differently (pbrt-v4's one-value blackbody and named spectra). What `_convert` does itself is common to
all three: numbers into one numpy array, spectra as (wavelength, value) pairs or file names, strings.

The loop is the reader's hot path (a scene of 10k shapes calls it some 100k times): it does a dict lookup and a
call per directive and nothing else; the tokens themselves come from readers/pbrt_tokens.py.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..errors import Loc, ParseError
from ..inputs import check_inside, excerpt
from ..native import NativeScene, Param
from .pbrt_tokens import (
    BODY, LBRACKET, RBRACKET, STRING, WORD, Lexer, Token, open_lexer,
    find_bad_number, is_integer, is_number, parse_checked_numbers,
)

__all__ = ["PbrtGrammar", "describe"]

# Param types whose values are numbers (read into one numpy array).
_NUMERIC = {"integer", "float", "point2", "vector2", "point", "vector", "normal",
            "rgb", "xyz", "blackbody"}
# Directives of another dialect, named in the error for an unknown directive.
_FOREIGN = {
    "SurfaceIntegrator": "LuxRender", "VolumeIntegrator": "LuxRender",
    "Renderer": "LuxRender", "LightGroup": "LuxRender", "MakeNamedVolume": "LuxRender",
    "Interior": "LuxRender", "Exterior": "LuxRender", "PortalShape": "LuxRender",
    "PortalInstance": "LuxRender", "MotionBegin": "LuxRender", "MotionEnd": "LuxRender",
    "MotionInstance": "LuxRender", "Volume": "LuxRender",
    "ColorSpace": "pbrt-v4", "Option": "pbrt-v4", "Attribute": "pbrt-v4", "Import": "pbrt-v4",
}


_INT64_MAX = int(np.iinfo(np.int64).max)
#: Arrays up to this size are range-checked in Python (a Translate, an rgb), larger ones by numpy.
_SMALL = 16


def _beyond_int64(word: str) -> bool:
    """An integer literal outside int64, decided without int() of a 5000-digit word (Python refuses those)."""
    digits = word.lstrip("+-").lstrip("0")
    if len(digits) != 19:
        return len(digits) > 19
    return not -_INT64_MAX - 1 <= int(word) <= _INT64_MAX


def _short(text: str) -> str:
    """A token as an error message quotes it: at most 40 characters."""
    return text if len(text) <= 40 else text[:37] + "..."


def describe(tok: Token) -> str:
    """A token for an error message, quoting at most a short token of the file (inputs.excerpt)."""
    if tok.kind == STRING:
        return f'string "{excerpt(tok.value)}"'
    if tok.kind in (BODY, LBRACKET):
        return "'['"
    return f"'{excerpt(tok.value)}'"


class PbrtGrammar:
    """The directive loop over a stack of open files, and the readers of arguments and parameter lists.

    A subclass supplies `handlers` (directive name -> method taking the directive's token), the dialect's
    tables (`types`, `groups`, `truncate_integers`, `luxrender_escapes`) and `_end_of_input` (what is checked
    once the last file is read: readers/pbrt_state.py)."""

    types: dict[str, str]
    groups: dict[str, int]
    truncate_integers: bool
    luxrender_escapes: bool

    def __init__(self, path: Path, dialect: str):
        self.path = path
        self.main_dir = path.parent
        self.scene = NativeScene(format=dialect, source=path)
        self.nodes = self.scene.nodes
        self.warnings: list[str] = []
        self._warned: set[Any] = set()
        self.lexers: list[tuple[Lexer, Path]] = []
        self.lex: Lexer = None  # type: ignore[assignment]  # the file being read
        self.dtok: Token = None  # type: ignore[assignment]  # the directive being read
        self.after_world_end = False  # set by pbrt-v3's WorldEnd: the next directive starts a second scene
        self.handlers: dict[str, Callable[[Token], None]] = {}

    # ------------------------------------------------------------------ driver
    def read(self) -> NativeScene:
        try:
            return self._read()
        finally:
            for lex, _ in self.lexers:
                lex.close()

    def _read(self) -> NativeScene:
        self._open(self.path, None)
        handlers = self.handlers
        while self.lexers:
            lex = self.lex
            tok = lex.next()
            if tok is None:
                self.lexers.pop()
                lex.close()
                if self.lexers:
                    self.lex = self.lexers[-1][0]
                continue
            if tok.kind != WORD:
                raise lex.error(f"expected a directive, got {describe(tok)}", tok)
            handler = handlers.get(tok.value)
            if handler is None:
                hint = _FOREIGN.get(tok.value)
                msg = f"unknown directive '{excerpt(tok.value)}'"
                raise lex.error(msg + (f" (a {hint} directive)" if hint else ""), tok)
            self.dtok = tok
            if self.after_world_end:
                self.after_world_end = False
                self._warn("directives after WorldEnd (a second scene for pbrt-v3) "
                           "are read into the same scene", lex.loc(tok))
            handler(tok)
        self._end_of_input()
        return self.scene

    def _end_of_input(self) -> None:
        raise NotImplementedError

    def _open(self, path: Path, at: Loc | None) -> None:
        resolved = path.resolve()
        chain = [r for _, r in self.lexers]
        if resolved in chain:
            names = " -> ".join(str(lx.file) for lx, _ in self.lexers) + f" -> {path}"
            raise ParseError(f"include cycle: {names}", at)
        if at is not None:  # an included file follows the assets' folder rule, checked before it is read
            check_inside(path, self.main_dir, at)
        try:
            lex = open_lexer(path, at, luxrender_escapes=self.luxrender_escapes)
        except OSError:
            if at is None:
                raise ParseError(f"cannot open scene file '{path}'", Loc.of(path)) from None
            raise ParseError(f"cannot open included file '{path}'", at) from None
        if path not in self.scene.files:
            self.scene.files.append(path)
        self.lex = lex
        self.lexers.append((lex, resolved))

    def _warn(self, message: str, loc: Loc | None = None, key: Any = None) -> None:
        if key is not None:
            if key in self._warned:
                return
            self._warned.add(key)
        self.warnings.append(f"{loc}: {message}" if loc else message)

    def _loc(self, tok: Token) -> Loc:
        return self.lex.loc(tok)

    # ------------------------------------------------------------ arguments
    def _need(self, what: str) -> Token:
        tok = self.lex.next()
        if tok is None:
            raise ParseError(f"unexpected end of file in '{self.dtok.value}' ({what} expected)",
                             self._loc(self.dtok))
        return tok

    def _string_arg(self) -> Token:
        tok = self._need("a quoted string")
        if tok.kind != STRING:
            raise self.lex.error(
                f"'{self.dtok.value}' expects a quoted string, got {describe(tok)}", tok)
        return tok

    def _number_args(self, n: int) -> list[float]:
        """n numbers, written bare (`Translate 1 2 3`) or in brackets."""
        tok = self._need(f"{n} numbers")
        if tok.kind in (BODY, LBRACKET):
            arr = self._numeric(tok, self._bracket_items(tok), False)
            if arr.size != n:
                raise self.lex.error(
                    f"'{self.dtok.value}' needs {n} numbers, got {arr.size}", tok)
            return arr.tolist()
        out = []
        for i in range(n):
            if i:
                tok = self._need(f"{n} numbers")
            w = tok.value
            try:
                # float() takes what _NUMBER_RE takes, and besides underscores (1_0) and blanks around the
                # number (a form feed is part of a bare token), which pbrt does not
                if tok.kind != WORD or "_" in w or not w.isprintable():
                    raise ValueError(w)
                v = float(w)
            except ValueError:
                raise self.lex.error(f"'{self.dtok.value}' needs {n} numbers, got {describe(tok)}", tok) from None
            if not math.isfinite(v):
                raise self.lex.error(f"number '{_short(w)}' is not finite", tok)
            out.append(v)
        return out

    def _params(self) -> dict[str, Param]:
        """The `"type name" value` list that follows a directive's fixed arguments."""
        lex = self.lex
        params: dict[str, Param] = {}
        while True:
            tok = lex.peek()
            if tok is None or tok.kind != STRING:
                return params
            lex.next()
            parts = tok.value.split()
            if len(parts) < 2:
                what = "has no type" if not parts else "has no name"
                raise lex.error(f'parameter declaration "{tok.value}" {what}', tok)
            ptype = self.types.get(parts[0])
            if ptype is None:
                raise lex.error(f"unknown parameter type '{parts[0]}' in \"{tok.value}\"", tok)
            name = parts[1]
            vtok = lex.next()
            if vtok is None:
                raise lex.error(f'unexpected end of file: parameter "{tok.value}" has no value',
                                tok)
            if vtok.kind == RBRACKET:
                raise lex.error("unexpected ']'", vtok)
            items = self._bracket_items(vtok) if vtok.kind == LBRACKET else None
            loc = lex.loc(tok)
            extra: dict[str, Any] = {}
            value = self._convert(ptype, name, vtok, items, loc, extra)
            params.pop(name, None)  # the last duplicate wins, as in pbrt
            params[name] = Param(ptype, value, loc, extra)

    def _bracket_items(self, tok: Token) -> list[Token] | None:
        """Tokens inside a `[` that could not take the BODY fast path."""
        if tok.kind != LBRACKET:
            return None
        lex = self.lex
        items = []
        while True:
            t = lex.next()
            if t is None:
                raise lex.error("missing ']' (end of file reached)", tok)
            if t.kind == RBRACKET:
                return items
            if t.kind in (BODY, LBRACKET):
                raise lex.error("unexpected '[' inside brackets", t)
            items.append(t)

    def _words(self, vtok: Token, items: list[Token] | None) -> list[Token]:
        if vtok.kind == BODY:
            return self.lex.body_words(vtok)
        return items if items is not None else [vtok]

    def _numeric(self, vtok: Token, items: list[Token] | None, integer: bool) -> np.ndarray:
        """A numeric value list as one numpy array (int64 when `integer`)."""
        lex = self.lex
        if vtok.kind == BODY or items is not None:
            if vtok.kind == BODY:
                body = vtok.value
            else:
                for t in items:  # type: ignore[union-attr]
                    if t.kind != WORD:
                        raise lex.error(f"expected a number, got {describe(t)}", t)
                body = " ".join(t.value for t in items)  # type: ignore[union-attr]
            try:
                arr, checked = parse_checked_numbers(body, integer)
            except ValueError:
                bad = find_bad_number(self._words(vtok, items))
                raise lex.error(f"expected a number, got '{bad.value}'" if bad
                                else "malformed number list", bad or vtok) from None
            if integer and arr.dtype != np.int64:
                arr = self._truncate(arr, self._words(vtok, items))
            if not checked:
                self._check_range(arr, lambda: self._words(vtok, items))
            return arr
        if vtok.kind != WORD:
            raise lex.error(f"expected a number, got {describe(vtok)}", vtok)
        w = vtok.value
        if integer and is_integer(w):
            arr = np.array([-_INT64_MAX - 1 if w.startswith("-") else _INT64_MAX], dtype=np.int64) \
                if _beyond_int64(w) else np.array([int(w)], dtype=np.int64)
            self._check_range(arr, lambda: [vtok])
            return arr
        if not is_number(w):
            raise lex.error(f"expected a number, got '{w}'", vtok)
        arr = np.array([float(w)])
        self._check_range(arr, lambda: [vtok])
        return self._truncate(arr, [vtok]) if integer else arr

    def _check_range(self, arr: np.ndarray, words: Callable[[], list[Token]]) -> None:
        """Refuse a number that is not finite (nan, inf, or beyond the float range, 1e309) or an integer beyond
        64 bits (numpy saturates those): no renderer reads them, and no NaN may reach an output (README)."""
        small = arr.size <= _SMALL  # a few numbers: Python's own comparisons cost less than numpy's calls
        if arr.dtype == np.int64:
            if not arr.size:
                return
            if small:
                values = arr.tolist()
                hi, lo = max(values), min(values)
            else:
                hi, lo = arr.max(), arr.min()
            if hi == _INT64_MAX or lo == -_INT64_MAX - 1:
                bad = next((t for t in words() if is_integer(t.value) and _beyond_int64(t.value)), None)
                if bad is not None:
                    raise self.lex.error(f"integer '{_short(bad.value)}' is out of range", bad)
            return
        if not (all(map(math.isfinite, arr.tolist())) if small else np.isfinite(arr).all()):
            bad = next((t for t in words() if is_number(t.value) and not np.isfinite(float(t.value))), None)
            where = bad or (words() or [self.dtok])[0]
            raise self.lex.error(f"number '{_short(where.value)}' is not finite", where)

    def _truncate(self, arr: np.ndarray, words: list[Token]) -> np.ndarray:
        """A non-integer value for an `integer` parameter: pbrt-v3 truncates it."""
        if not self.truncate_integers or not np.all(np.isfinite(arr)):
            bad = find_bad_number(words, integer=True)
            raise self.lex.error(f"expected an integer, got '{_short(bad.value) if bad else '?'}'",
                                 bad or words[0])
        if np.any(np.abs(arr) >= 2.0**63):
            bad = next((t for t in words if is_number(t.value) and abs(float(t.value)) >= 2.0**63), words[0])
            raise self.lex.error(f"integer '{_short(bad.value)}' is out of range", bad)
        return np.trunc(arr).astype(np.int64)

    def _bools(self, name: str, vtok: Token, words: list[Token]) -> Any:
        """The value of a `bool` parameter: the dialect decides what a bool may be written as."""
        raise NotImplementedError

    def _convert(self, ptype: str, name: str, vtok: Token, items: list[Token] | None,
                 loc: Loc, extra: dict[str, Any]) -> Any:
        lex = self.lex
        if ptype in _NUMERIC:
            arr = self._numeric(vtok, items, ptype == "integer")
            g = self.groups.get(ptype)
            if g and arr.size % g:
                self._warn(f"excess values given with {ptype} parameter '{name}'; "
                           f"ignoring the last {arr.size % g}", loc)
                arr = arr[: arr.size - arr.size % g]
            if arr.size == 1 and ptype in ("integer", "float"):
                return arr.item()
            return arr
        if ptype == "spectrum":
            words = [vtok] if vtok.kind == STRING else (items or [])  # a BODY has no strings
            if words and all(t.kind == STRING for t in words):
                extra["file"] = True
                return words[0].value if len(words) == 1 else [t.value for t in words]
            arr = self._numeric(vtok, items, False)
            if arr.size % 2:
                self._warn(f"odd number of values for spectrum parameter '{name}'; "
                           "ignoring the last one", loc)
                arr = arr[:-1]
            return arr.reshape(-1, 2)
        words = self._words(vtok, items)
        if ptype == "bool":
            return self._bools(name, vtok, words)
        # string, texture
        for t in words:
            if t.kind != STRING:
                raise lex.error(f"expected a quoted string for {ptype} parameter '{name}', "
                                f"got {describe(t)}", t)
        if ptype == "texture" and len(words) != 1:
            raise lex.error(f"texture parameter '{name}' takes exactly one name", vtok)
        return words[0].value if len(words) == 1 else [t.value for t in words]


    def _include(self, tok: Token) -> None:
        ftok = self._string_arg()
        name = Path(ftok.value)
        here = Path(self.lex.file).parent
        candidates = [name] if name.is_absolute() else [here / name, self.main_dir / name]
        for c in candidates:
            if c.is_file():
                break
        else:
            raise ParseError(f"cannot open included file '{ftok.value}'", self._loc(tok))
        self._open(c, self._loc(tok))


"""The compiled pbrt token scanner gives the same tokens, locations, errors and scenes as the lexer's regex path,
on whole texts and through a window, and leaves to that path every token it does not take itself."""
from __future__ import annotations

import os
import random
import sys
from pathlib import Path

import pytest

from transpiler.errors import ParseError
from transpiler.readers import pbrt_tokens
from transpiler.readers.pbrt_tokens import BODY, LBRACKET, RBRACKET, STRING, WORD, Lexer, Token, open_lexer

sys.path.insert(0, str(Path(__file__).parent))
from test_pbrt_window import pbrt_scenes, random_text, read_or_error, small_window, tokens, true_loc  # noqa: E402

if os.environ.get("TRANSPILER_REQUIRE_EXT"):  # CI: the extension must have been built
    from transpiler import _pbrtscan as compiled
else:
    compiled = pytest.importorskip("transpiler._pbrtscan", reason="the C extension is not built (no C compiler at "
                                   "install); transpiler/readers/pbrt_tokens.py uses its regex alone")


def regex_only(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(pbrt_tokens, "_pbrtscan", None)


def scanned(lex: Lexer) -> list[tuple]:
    """Tokens and their locations, or the error that ended them."""
    out: list[tuple] = []
    try:
        while (tok := lex.next()) is not None:
            loc = lex.loc(tok)
            out.append((tok.kind, tok.value, tok.pos, loc.line, loc.col))
    except ParseError as exc:
        out.append(("error", str(exc)))
    return out


TRICKY = [
    '', ' ', '\n', '#', '# only a comment', '#\n#\n', 'Shape', ' Shape ', 'Shape"sphere"', '"a""b"', '""',
    '"a\\"b"', '"tab\\tinside" x', '"cut\nhere"', '"open', 'x "open', '[', '[ 1 2', ']', '] ]', '[]', '[ ]',
    '[ 1 2 3 ]', '[1 2 3]x', '[ "s" 1 ]', '[ 1 # c ] 2 ]', '[ [ 1 ] ]', '[ 1 [ 2 ] ]', 'a\fb c\vd',
    'word#comment\nnext', 'a]b[c', 'x\r\ny\r\n', '\t\t"t"\t', '[ 1\n2\n3 ]\n"after"', 'Shape "sphere" "float radius" [ .5 ]',
    '"' + "s" * 3000 + '"', "[ " + "1 " * 2000 + "]" + " [ 2 ]" * 3, "w " * 1500, '"\\\\" "\\q"',
]


@pytest.mark.parametrize("text", TRICKY, ids=range(len(TRICKY)))
def test_tricky_texts_give_the_regex_paths_tokens_and_errors(monkeypatch, text):
    got = scanned(Lexer(text, "t.pbrt"))
    regex_only(monkeypatch)
    assert got == scanned(Lexer(text, "t.pbrt"))


def test_random_texts_give_the_regex_paths_tokens():
    rng = random.Random(11)
    alphabet = ['"', "[", "]", "#", "\\", "\n", "\r", "\t", " ", " ", "a", "1", ".", "-", "\f"]
    texts = [random_text(rng, 300) for _ in range(5)]
    texts += ["".join(rng.choice(alphabet) for _ in range(rng.randint(1, 80))) for _ in range(3000)]
    for text in texts:
        with_c = scanned(Lexer(text, "t.pbrt"))
        saved, pbrt_tokens._pbrtscan = pbrt_tokens._pbrtscan, None
        try:
            alone = scanned(Lexer(text, "t.pbrt"))
        finally:
            pbrt_tokens._pbrtscan = saved
        assert with_c == alone, repr(text)


@pytest.mark.parametrize("window,lookbehind", [(1, 0), (5, 2), (64, 8), (700, 50)])
def test_through_a_window_the_tokens_and_locations_are_the_whole_texts(tmp_path, monkeypatch, window, lookbehind):
    rng = random.Random(window)
    text = random_text(rng, 500)
    path = tmp_path / "s.pbrt"
    path.write_text(text, newline="")
    small_window(monkeypatch, window, lookbehind)
    lex = open_lexer(path)
    assert lex._source is not None
    got = []
    while (tok := lex.next()) is not None:
        got.append((tok.kind, tok.value, tok.pos))
        loc = lex.loc(tok.pos)
        assert (loc.line, loc.col) == true_loc(text, tok.pos)
    lex.close()
    regex_only(monkeypatch)
    assert got == tokens(Lexer(text, path))


def test_its_tokens_are_the_lexers_own_values():
    toks = tokens(Lexer('Shape "sphere" [ 1 ] [ "a" ] ]', "t.pbrt"))
    assert toks == [(WORD, "Shape", 0), (STRING, "sphere", 6), (BODY, " 1 ", 15), (LBRACKET, "[", 21),
                    (STRING, "a", 23), (RBRACKET, "]", 27), (RBRACKET, "]", 29)]
    lex = Lexer("Shape", "t.pbrt")
    tok = lex.next()
    assert type(tok) is Token and tok.kind is WORD and tok.value == "Shape"


def test_it_stops_at_what_it_leaves_to_the_regex_path():
    compiled.setup(Token, WORD, STRING, LBRACKET, RBRACKET, BODY)
    batch, pos = compiled.scan('a "b\\n" c', 0, 10, 0, 512)
    assert batch == [Token(WORD, "a", 0)] and pos == 1  # the escape is the dialect's
    batch, pos = compiled.scan("a [ 1 2", 0, 8, 0, 512)
    assert batch == [Token(WORD, "a", 0)] and pos == 1  # no `]` in the text
    batch, pos = compiled.scan("ab cd", 0, 5, 100, 512)
    assert batch == [Token(WORD, "ab", 100)] and pos == 2  # "cd" ends at the window's edge: it may go on
    batch, pos = compiled.scan("a b c d", 0, 99, 0, 2)
    assert batch == [Token(WORD, "b", 2), Token(WORD, "a", 0)] and pos == 3  # a batch of at most `limit`
    assert compiled.scan("caf\u00e9", 0, 99, 0, 512) is None  # not ASCII


def test_a_text_outside_ascii_is_read_by_the_regex_path():
    lex = Lexer('Shape "caf\u00e9" x', "t.pbrt")
    assert tokens(lex) == [(WORD, "Shape", 0), (STRING, "caf\u00e9", 6), (WORD, "x", 13)]
    assert not lex._compiled


@pytest.mark.parametrize("path,dialect", pbrt_scenes(), ids=lambda v: v.name if isinstance(v, Path) else v)
def test_scenes_read_the_same_without_it(path, dialect, monkeypatch):
    expected = read_or_error(path, dialect)
    regex_only(monkeypatch)
    assert read_or_error(path, dialect) == expected


def test_locations_past_long_bodies_are_counted_right():
    """Past a span longer than _LONG_SPAN the newlines are counted by the compiled scanner: every token's line and
    column are still those counted from the start of the text, with CRLF, blank lines and a last line without a
    newline."""
    rng = random.Random(4)
    parts = []
    for i in range(60):
        rows = ["  ".join(f"{rng.uniform(-1, 1):.6f}" for _ in range(rng.randint(1, 12))) for _ in range(rng.randint(0, 90))]
        newline = rng.choice(["\n", "\r\n", "\n\n"])
        parts.append(f'Shape "trianglemesh" "point P" [ {newline.join(rows)} ]')
    text = "\n".join(parts) + ' "last"'
    assert max(len(p) for p in parts) > 3 * pbrt_tokens._LONG_SPAN
    lex = Lexer(text, "t.pbrt")
    while (tok := lex.next()) is not None:
        loc = lex.loc(tok)
        assert (loc.line, loc.col) == true_loc(text, tok.pos)
    assert (lex.eof_loc().line, lex.eof_loc().col) == true_loc(text, len(text))


def test_newlines_counts_as_str_count_does():
    rng = random.Random(9)
    for _ in range(300):
        text = "".join(rng.choice("ab\n\r ") for _ in range(rng.randint(0, 200)))
        a = rng.randint(0, len(text))
        b = rng.randint(a, len(text))
        n = text.count("\n", a, b)
        assert compiled.newlines(text, a, b) == (n, text.rfind("\n", a, b) if n else -1)
    assert compiled.newlines("caf\u00e9\n", 0, 5) is None

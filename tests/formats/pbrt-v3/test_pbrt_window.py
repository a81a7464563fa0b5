"""The pbrt lexer's window over large ASCII files gives the same tokens, locations, errors and scenes as
reading the file whole. The window is shrunk to a few characters so that every token and bracket body
meets its edge somewhere."""
from __future__ import annotations

import os
import random
from pathlib import Path

import numpy as np
import pytest

from transpiler import inputs
from transpiler.errors import ParseError
from transpiler.readers import pbrt_tokens
from transpiler.readers.pbrt import read_pbrt
from transpiler.readers.pbrt_tokens import Lexer, open_lexer, read_text

CORPUS = Path(__file__).resolve().parents[4] / "shared" / "corpus"
SAMPLES = Path(__file__).resolve().parents[3] / "scenes"


def small_window(monkeypatch: pytest.MonkeyPatch, window: int, lookbehind: int) -> None:
    monkeypatch.setattr(pbrt_tokens, "WINDOW", window)
    monkeypatch.setattr(pbrt_tokens, "_LOOKBEHIND", lookbehind)


def true_loc(text: str, pos: int) -> tuple[int, int]:
    """Line and column of an offset, counted from the start of the text."""
    return text.count("\n", 0, pos) + 1, pos - (text.rfind("\n", 0, pos) + 1) + 1


def tokens(lex: Lexer) -> list[tuple]:
    out = []
    while (tok := lex.next()) is not None:
        out.append((tok.kind, tok.value, tok.pos))
    return out


def random_text(rng: random.Random, n: int) -> str:
    """pbrt-like text: directives, strings with escapes, plain and mixed bracket bodies, comments,
    CRLF line ends and long runs of blanks and digits."""
    parts = []
    for _ in range(n):
        r = rng.random()
        if r < 0.2:
            parts.append(rng.choice(["Shape", "Translate", "AttributeBegin", "WorldBegin", "x" * rng.randint(1, 90)]))
        elif r < 0.35:
            parts.append('"' + rng.choice(["float radius", "point P", "a\\\"b", "", "tex\\\\ture " * rng.randint(1, 9)]) + '"')
        elif r < 0.55:
            parts.append("[ " + " ".join(f"{rng.uniform(-9, 9):.{rng.randint(0, 9)}f}" for _ in range(rng.randint(0, 60))) + " ]")
        elif r < 0.65:
            parts.append('[ "a" 1 2 # comment ]\n 3 ]')
        elif r < 0.75:
            parts.append("# a comment " + "c" * rng.randint(0, 80) + "\n")
        elif r < 0.85:
            parts.append(str(rng.randint(-10 ** 12, 10 ** 12)))
        else:
            parts.append(rng.choice([" " * rng.randint(1, 70), "\r\n", "\n\n\n", "\t"]))
    return " ".join(parts)


@pytest.mark.parametrize("window,lookbehind", [(1, 0), (2, 1), (7, 3), (16, 0), (64, 8), (333, 50)])
def test_windowed_tokens_and_locations_match_the_whole_text(tmp_path, monkeypatch, window, lookbehind):
    rng = random.Random(window * 1000 + lookbehind)
    text = random_text(rng, 400)
    path = tmp_path / "s.pbrt"
    path.write_text(text, newline="")
    expected = tokens(Lexer(text, path))
    small_window(monkeypatch, window, lookbehind)
    lex = open_lexer(path)
    assert lex._source is not None  # the file is larger than the window: it is read through one
    got, seen = [], []
    while (tok := lex.next()) is not None:
        got.append((tok.kind, tok.value, tok.pos))
        seen.append(tok.pos)
        # forward, the token itself; then backward, one a few tokens back and an offset anywhere before it
        # (before the window's start, these are counted from the file)
        for pos in (tok.pos, seen[max(0, len(seen) - rng.randint(1, 5))], rng.randint(0, tok.pos)):
            loc = lex.loc(pos)
            assert (loc.line, loc.col) == true_loc(text, pos), pos
    lex.close()
    assert got == expected
    assert (lex.eof_loc().line, lex.eof_loc().col) == true_loc(text, len(text))


@pytest.mark.parametrize("middle", ["# caf\u00e9 au lait\n", "\"\u00e9t\u00e9\" ", "\ufeff"])
@pytest.mark.parametrize("encoding", ["utf-8", "latin-1"])
def test_a_byte_outside_ascii_after_the_first_window_reads_the_file_whole(tmp_path, monkeypatch, middle,
                                                                          encoding):
    text = random_text(random.Random(5), 300)
    text = text[:len(text) * 3 // 4] + " " + middle + text[len(text) * 3 // 4:]
    path = tmp_path / "s.pbrt"
    path.write_bytes(text.encode(encoding, errors="replace"))
    expected = tokens(Lexer(read_text(path), path))
    small_window(monkeypatch, 50, 10)
    lex = open_lexer(path)
    assert lex._source is not None
    assert tokens(lex) == expected
    lex.close()


def test_a_file_that_starts_outside_ascii_is_read_whole(tmp_path, monkeypatch):
    path = tmp_path / "s.pbrt"
    path.write_bytes("\ufeffShape \"sphere\" # \u00e9\n".encode("utf-8") * 50)
    small_window(monkeypatch, 16, 4)
    lex = open_lexer(path)
    assert lex._source is None
    assert tokens(lex)[:2] == [("word", "Shape", 0), ("string", "sphere", 6)]


@pytest.mark.parametrize("text,message", [
    ('Shape "sphere" "float radius" [ 1 2 3 4 5 6 7 8 9 10 11 12', "missing ']' (end of file reached)"),
    ('Shape "sphere" "float radius" [ 1 ] ' + " " * 40 + '"unterminated\n 1 2', "unterminated string"),
    ('Shape "sphere" "float radius" [ 1 ] ' + " " * 40 + '"unterminated', "unterminated string"),
])
@pytest.mark.parametrize("window", [3, 8, 21])
def test_windowed_errors_match_the_whole_text(tmp_path, monkeypatch, text, message, window):
    path = tmp_path / "s.pbrt"
    path.write_text(text)
    with pytest.raises(ParseError) as whole:
        tokens(Lexer(text, path))
    small_window(monkeypatch, window, 2)
    with pytest.raises(ParseError) as windowed:
        tokens(open_lexer(path))
    assert message in str(windowed.value)
    assert str(windowed.value) == str(whole.value)


def test_a_windowed_file_is_bounded_by_max_input_size(tmp_path, monkeypatch):
    path = tmp_path / "s.pbrt"
    path.write_text("Shape \"sphere\"\n" * 100)
    small_window(monkeypatch, 64, 8)
    with inputs.using(inputs.Policy(max_input_size=1000)):
        with pytest.raises(ParseError, match="more than --max-input-size"):
            open_lexer(path)


def dump(value, seen: dict[int, int] | None = None) -> object:
    """A NativeScene (or part of one) as plain data that compares exactly, arrays by dtype and bytes; a
    node met again (nodes share and nest one another) by the order it was first met in."""
    seen = {} if seen is None else seen
    if isinstance(value, np.ndarray):
        return ("array", value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, dict):
        return {k: dump(v, seen) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [dump(v, seen) for v in value]
    if hasattr(value, "__dataclass_fields__"):
        if id(value) in seen:
            return ("seen", seen[id(value)])
        seen[id(value)] = len(seen)
        return (type(value).__name__, {k: dump(getattr(value, k), seen) for k in value.__dataclass_fields__})
    return value


def pbrt_scenes() -> list[tuple[Path, str]]:
    """The pbrt and LuxRender sample scenes, and the corpus's whose files are present."""
    found = [(SAMPLES / "cornell-box.pbrt", "pbrt-v3"), (SAMPLES / "probe" / "probe-v3.pbrt", "pbrt-v3"),
             (SAMPLES / "probe" / "probe-v4.pbrt", "pbrt-v4")]
    index = CORPUS / "INDEX.tsv"
    if index.exists():
        dialects = {"pbrt-v3": "pbrt-v3", "pbrt-v4": "pbrt-v4", "lux-1": "luxrender"}
        rows = [line.split("\t") for line in index.read_text(encoding="utf-8").splitlines()[1:]]
        for fmt, dialect in dialects.items():  # the first six of each format (format, path, size, ...)
            found += [(CORPUS / r[1], dialect) for r in rows if len(r) > 2 and r[0] == fmt
                      and (CORPUS / r[1]).is_file() and int(r[2]) < 2_000_000][:6]
    return found


def read_or_error(path: Path, dialect: str) -> object:
    """The scene read as plain data (`dump`), or the error it gives."""
    try:
        return dump(read_pbrt(path, dialect))
    except ParseError as exc:
        return ("error", str(exc))


@pytest.mark.parametrize("path,dialect", pbrt_scenes(), ids=lambda v: v.name if isinstance(v, Path) else v)
def test_windowed_reading_gives_the_same_scene(path, dialect, monkeypatch):
    expected = read_or_error(path, dialect)
    small_window(monkeypatch, 97, 13)
    assert read_or_error(path, dialect) == expected


def test_the_window_files_are_closed_after_a_failed_read(tmp_path, monkeypatch):
    if not Path("/proc/self/fd").is_dir():
        pytest.skip("needs /proc/self/fd to count open files")
    inc = tmp_path / "inc.pbrt"
    inc.write_text('Shape "sphere"\n' * 20 + "Bogus\n")
    main = tmp_path / "main.pbrt"
    main.write_text('WorldBegin\n' + '# padding\n' * 20 + 'Include "inc.pbrt"\nWorldEnd\n')
    small_window(monkeypatch, 32, 4)
    before = len(os.listdir("/proc/self/fd"))
    with pytest.raises(ParseError, match="unknown directive 'Bogus'"):
        read_pbrt(main)
    assert len(os.listdir("/proc/self/fd")) == before


@pytest.mark.parametrize("dialect,directive", [("pbrt-v3", "Include"), ("pbrt-v4", "Include"),
                                               ("pbrt-v4", "Import")])
def test_included_and_imported_files_read_through_a_window_give_the_same_scene(tmp_path, monkeypatch, dialect,
                                                                               directive):
    rng = np.random.default_rng(2)
    shapes = "".join(
        f'AttributeBegin\nTranslate {x:.6f} {y:.6f} {z:.6f}\n# shape {i}\n'
        f'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point3 P" [ {" ".join(f"{v:.7g}" for v in rng.random(9))} ]\n'
        "AttributeEnd\n" for i, (x, y, z) in enumerate(rng.random((60, 3))))
    (tmp_path / "geometry.pbrt").write_text(shapes)
    main = tmp_path / "main.pbrt"
    main.write_text(f'Camera "perspective"\nWorldBegin\n{directive} "geometry.pbrt"\n'
                    'Shape "sphere" "float radius" [ 2 ]\n' + ("WorldEnd\n" if dialect == "pbrt-v3" else ""))
    expected = dump(read_pbrt(main, dialect))
    small_window(monkeypatch, 64, 16)
    assert dump(read_pbrt(main, dialect)) == expected


def test_without_pread_a_large_file_is_read_whole(tmp_path, monkeypatch):
    path = tmp_path / "s.pbrt"
    path.write_text('Shape "sphere"\n' * 20)
    small_window(monkeypatch, 32, 4)
    monkeypatch.setattr(pbrt_tokens, "_HAS_PREAD", False)
    lex = open_lexer(path)
    assert lex._source is None and len(tokens(lex)) == 40

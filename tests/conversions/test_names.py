"""Names and file names with a newline, quote, bracket, backslash, `$`, `<`, `--` or a control character (issue 14
item 5): every writer escapes what its syntax can escape and replaces what it cannot, the same way wherever the
name appears, so the output re-reads with our reader, keeps the names its format can hold, and is accepted by the
target's own renderer (transpiler/verify/accept.py; skipped where that renderer is absent)."""
from __future__ import annotations

import contextlib
import io
import shutil
from pathlib import Path

import pytest

from conftest import SCENES

import transpiler
from transpiler import cli
from transpiler.verify import accept as acc

# A pbrt-v4 source can hold every one of these names: its parser decodes \n \t \" \\ (src/pbrt/parser.cpp).
NAMES = {"newline": "a\\nb", "quote": 'q\\"r', "bracket": "[br]", "backslash": "s\\\\t", "apostrophe": "it's",
         "hash": "h#1", "dot space equals": "d.e f=g", "xml": "<x&y>", "tab": "c\\tt", "dashes": "x--y",
         "dollar": "d$x", "entity": "a&b;", "bell": "b\\bell"}
EXT = {"pbrt-v3": ".pbrt", "pbrt-v4": ".pbrt", "mitsuba-0.6": ".xml", "mitsuba-3": ".xml", "luxrender": ".lxs",
       "luxcore": ".cfg"}


def _scene(media: bool) -> str:
    lines = ['Film "rgb" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ] "string filename" "o\\"ut\\n.exr"',
             "LookAt 0 0 5  0 0 0  0 1 0", 'Camera "perspective"', "WorldBegin", 'LightSource "infinite" "rgb L" [ 1 1 1 ]']
    for n in NAMES.values():
        lines += [f'Texture "t{n}" "spectrum" "checkerboard" "rgb tex1" [ 1 0 0 ] "rgb tex2" [ 0 0 1 ]',
                  f'MakeNamedMaterial "m{n}" "string type" "diffuse" "texture reflectance" "t{n}"',
                  f'ObjectBegin "o{n}"', f'  NamedMaterial "m{n}"', '  Shape "sphere" "float radius" [ 0.1 ]',
                  "ObjectEnd", f'ObjectInstance "o{n}"']
    if media:
        # LuxCore's ParseLXS (the LuxRender judge) refuses a second volume whatever its name, so one medium here.
        lines += ['MakeNamedMedium "f\\"o\\ng" "string type" "homogeneous" "rgb sigma_a" [ 0.1 0.1 0.1 ] '
                  '"rgb sigma_s" [ 0.1 0.1 0.1 ]',
                  "AttributeBegin", '  MediumInterface "f\\"o\\ng" ""', '  Shape "sphere" "float radius" [ 0.2 ]',
                  "AttributeEnd"]
    lines += ['NamedMaterial "ma\\nb"', 'Shape "plymesh" "string filename" "m\\"q[1]$.ply"']
    return "\n".join(lines) + "\n"


def _convert(src: Path, to: str, out: Path, *extra: str) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rc = cli.main(["convert", str(src), "--to", to, "-o", str(out), "-q", *extra])
    return rc, err.getvalue()


@pytest.mark.parametrize("to", sorted(EXT))
def test_odd_names_survive_every_writer(to, tmp_path):
    src = tmp_path / "na mes (1) -- x.pbrt"
    src.write_text(_scene(media=True))
    shutil.copy(SCENES / "probe" / "meshes" / "sphere.ply", tmp_path / 'm"q[1]$.ply')
    out = tmp_path / "out"
    rc, err = _convert(src, to, out)
    assert rc == 0, err
    main = next(p for p in sorted(out.iterdir()) if p.suffix == EXT[to])
    # Our reader reads it back, with every shape (LuxCore flattens the instances).
    back = transpiler.load(main, to)
    assert len(back.tree["shapes"]) == len(NAMES) + 2
    if to == "pbrt-v4":  # the format that holds every name: each one comes back as it was
        names = {n.encode().decode("unicode_escape") for n in NAMES.values()}
        assert {o[1:] for o in back.tree["objects"]} == names
        assert {m[1:] for m in back.tree["materials"] if m.startswith("m")} == names
    rc, err = _convert(main, "pbrt-v4", tmp_path / "back", "--from", to)
    assert rc == 0, err
    why = acc.unavailable(to)
    if why:
        pytest.skip(why)
    if to == "luxrender":
        # ParseLXS refuses a volume inside an attribute block with a named material twice over; without media.
        src.write_text(_scene(media=False))
        shutil.rmtree(out)
        assert _convert(src, to, out)[0] == 0
        main = next(p for p in sorted(out.iterdir()) if p.suffix == EXT[to])
    verdict = acc.accept(to, main, tmp_path / "judge")
    assert verdict.accepted, verdict.message


def _string_of(fmt):
    """The string syntax of `fmt`'s writer (its rule header's syntax table)."""
    from transpiler import formats
    from transpiler.writers.template import Syntax

    return Syntax(formats.get(fmt).declaration["syntax"], fmt=fmt).string


def test_a_pbrt_string_escapes_what_pbrt_decodes_and_replaces_the_rest():
    for fmt in ("pbrt-v3", "pbrt-v4"):
        _string = _string_of(fmt)
        assert _string('a"b\\c\nd\te\x01f') == '"a\\"b\\\\c\\nd\\te_f"'
        assert _string("plain [name] #1") == '"plain [name] #1"'


def test_a_lux_string_writes_other_controls_as_three_decimal_digits():
    from transpiler import formats
    from transpiler.readers.pbrt_tokens import Lexer

    _string, file_stem = _string_of("luxrender"), formats.get("luxrender").file_stem
    text = _string('a"\x01\x1fb\n')
    assert text == '"a\\"\\001\\031b\\n"'
    assert Lexer(text, "x.lxs", luxrender_escapes=True).next().value == 'a"\x01\x1fb\n'
    assert file_stem('my "scene" (1)') == "my _scene_ _1_"


def test_a_mitsuba_attribute_keeps_newlines_and_writes_dollars_as_each_version_reads_them():
    assert _string_of("mitsuba-0.6")("a\nb<c>\x02") == '"a&#10;b&lt;c&gt;_"'
    assert _string_of("mitsuba-3")("$x") == '"\\$x"'
    assert _string_of("mitsuba-0.6")("$x") == '"_x"'


def test_an_xml_comment_never_holds_two_dashes(tmp_path):
    src = tmp_path / "a--b\n.xml"
    src.write_text('<scene version="0.6.0"><shape type="sphere"/></scene>')
    rc, err = _convert(src, "mitsuba-3", tmp_path / "o")
    assert rc == 0, err
    from lxml import etree

    etree.parse(str(next((tmp_path / "o").glob("*.xml"))))  # well-formed

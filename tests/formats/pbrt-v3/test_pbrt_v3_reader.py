"""Tests of the pbrt tokenizer and the pbrt-v3 reader (syntax + graphics state)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from transpiler import transforms
from transpiler.errors import ParseError
from transpiler.readers.pbrt import read_pbrt
from transpiler.readers.pbrt_tokens import BODY, LBRACKET, STRING, WORD, Lexer, parse_numbers

SHARED = Path(__file__).resolve().parents[4] / "shared"


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(text)
    return p


def parse(tmp_path: Path, text: str, name: str = "scene.pbrt"):
    return read_pbrt(write(tmp_path, name, text))


def world(body: str) -> str:
    return f"WorldBegin\n{body}\nWorldEnd\n"


def nodes(scene, kind):
    return [n for n in scene.nodes if n.kind == kind]


def error_of(tmp_path: Path, text: str, name: str = "scene.pbrt") -> tuple[str, Path]:
    path = write(tmp_path, name, text)
    with pytest.raises(ParseError) as ei:
        read_pbrt(path)
    return str(ei.value), path


# --------------------------------------------------------------- tokenizer

def test_tokens_locations_and_fast_bracket_body():
    lx = Lexer('Shape "a b" # c [ "\n  "point P" [ 1 2\n3 ]', "f.pbrt")
    toks = []
    while (t := lx.next()) is not None:
        toks.append((t.kind, t.value, str(lx.loc(t))))
    assert toks == [
        (WORD, "Shape", "f.pbrt:1:1"),
        (STRING, "a b", "f.pbrt:1:7"),
        (STRING, "point P", "f.pbrt:2:3"),
        (BODY, " 1 2\n3 ", "f.pbrt:2:13"),
    ]


def test_tokens_brackets_with_strings_take_the_careful_path():
    lx = Lexer('[ "x]y" "#z" ] [ 1 # 2 ]\n 3 ]', "f")
    kinds = [(t.kind, t.value) for t in iter(lx.next, None)]
    assert kinds == [(LBRACKET, "["), (STRING, "x]y"), (STRING, "#z"), ("]", "]"),
                     (LBRACKET, "["), (WORD, "1"), (WORD, "3"), ("]", "]")]


def test_tokens_escapes_decoded():
    lx = Lexer(r'"a\"b\\c\n\t\'" ', "f")
    assert lx.next().value == 'a"b\\c\n\t\''


def test_tokens_invalid_escape_is_located():
    lx = Lexer('Shape "ab\\qc"', "f")
    lx.next()
    with pytest.raises(ParseError) as ei:
        lx.next()
    assert str(ei.value) == "f:1:10: invalid escape sequence '\\q' in string"


def test_tokens_blank_tail_is_end_of_input():
    lx = Lexer("  \n\t # only a comment\n   " * 5000, "f")
    assert lx.next() is None


def test_parse_numbers_fast_path():
    assert parse_numbers(" 1 2\n-3 ", integer=True).tolist() == [1, 2, -3]
    assert parse_numbers(" 1 2\n-3 ", integer=True).dtype == np.int64
    assert parse_numbers("1 2.5", integer=True).tolist() == [1.0, 2.5]  # caller decides
    assert parse_numbers("   ").size == 0  # np.fromstring alone would give [-1.]
    with pytest.raises(ValueError):
        parse_numbers("1 x 3")


# ------------------------------------------------------------- parameters

def test_comments_and_strings_with_hash_and_brackets(tmp_path):
    s = parse(tmp_path, world(
        '# leading comment [ "\n'
        'Shape "sphere" # a comment after the type\n'
        '  "string name" "a # not a comment [ ]"  # real comment\n'
        '  "string list" [ "x]" "[y" ]\n'
        '  "float radius" [ 2 # inline comment ] 9\n 3 ]\n'
        '  "float zmin" -1\n'))
    (sh,) = nodes(s, "shape")
    assert sh.params["name"].value == "a # not a comment [ ]"
    assert sh.params["list"].value == ["x]", "[y"]
    assert sh.params["radius"].type == "float"
    assert sh.params["radius"].value.tolist() == [2.0, 3.0]
    assert sh.params["zmin"].value == -1.0 and isinstance(sh.params["zmin"].value, float)


def test_scalar_and_array_values(tmp_path):
    s = parse(tmp_path, world(
        'Shape "trianglemesh" "integer indices" [0 1 2] "integer one" [7] "integer bare" 8\n'
        '  "float f" [0.5] "string s" ["x"] "string ss" ["a" "b"] "point2 uv" [0 1 2 3]\n'
        '  "point3 P" [0 0 0 1 0 0 0 1 0] "point Q" [1 2 3] "vector3 v" [1 0 0]\n'
        '  "vector w" [0 1 0] "normal N" [0 0 1] "normal3 N3" [0 0 -1]\n'
        '  "vector2 d" [1 2] "xyz X" [0.1 0.2 0.3]'))
    p = nodes(s, "shape")[0].params
    assert p["indices"].type == "integer" and p["indices"].value.dtype == np.int64
    assert p["indices"].value.tolist() == [0, 1, 2]
    assert p["one"].value == 7 and type(p["one"].value) is int
    assert p["bare"].value == 8 and type(p["bare"].value) is int
    assert p["f"].value == 0.5 and type(p["f"].value) is float
    assert p["s"].value == "x" and p["ss"].value == ["a", "b"]
    assert (p["uv"].type, p["uv"].value.tolist()) == ("point2", [0.0, 1.0, 2.0, 3.0])
    assert p["P"].type == "point" and p["P"].value.shape == (9,)
    assert p["Q"].type == "point" and p["Q"].value.dtype == np.float64
    assert [p[k].type for k in ("v", "w", "N", "N3", "d", "X")] == \
        ["vector", "vector", "normal", "normal", "vector2", "xyz"]
    assert p["N3"].value.tolist() == [0.0, 0.0, -1.0]


def test_param_loc_is_the_declaration(tmp_path):
    s = parse(tmp_path, 'WorldBegin\nShape "sphere"\n    "float radius" 2\nWorldEnd\n')
    sh = nodes(s, "shape")[0]
    assert str(sh.loc) == f"{tmp_path / 'scene.pbrt'}:2:1"
    assert str(sh.params["radius"].loc) == f"{tmp_path / 'scene.pbrt'}:3:5"


def test_bool_strings_and_bare(tmp_path):
    s = parse(tmp_path, world(
        'Shape "sphere" "bool a" "true" "bool b" ["false"] "bool c" true "bool d" [ false ]\n'
        '  "bool e" "yes"'))
    p = nodes(s, "shape")[0].params
    assert [p[k].value for k in "abcde"] == [True, False, True, False, False]
    assert all(type(p[k].value) is bool for k in "abcde")
    assert any("value 'yes' unknown for bool parameter 'e'" in w for w in s.extra["warnings"])


def test_color_alias_is_rgb(tmp_path):
    s = parse(tmp_path, world('Material "matte" "color Kd" [.5 .25 1]'))
    kd = nodes(s, "material")[0].params["Kd"]
    assert kd.type == "rgb"
    assert kd.value.tolist() == [0.5, 0.25, 1.0]


def test_spectrum_pairs_and_file(tmp_path):
    s = parse(tmp_path, world(
        'Material "metal" "spectrum eta" [300 1.5 400 1.25 800 1.0]\n'
        '  "spectrum k" "spds/Cu.k.spd"'))
    p = nodes(s, "material")[0].params
    assert p["eta"].type == "spectrum"
    assert p["eta"].value.shape == (3, 2)
    assert p["eta"].value.tolist() == [[300.0, 1.5], [400.0, 1.25], [800.0, 1.0]]
    assert p["eta"].extra == {}
    assert p["k"].type == "spectrum"
    assert p["k"].value == "spds/Cu.k.spd"
    assert p["k"].extra == {"file": True}


def test_blackbody(tmp_path):
    s = parse(tmp_path, world('LightSource "point" "blackbody I" [6500 2.5]'))
    i = nodes(s, "light")[0].params["I"]
    assert i.type == "blackbody"
    assert i.value.tolist() == [6500.0, 2.5]


def test_excess_values_dropped_with_warning(tmp_path):
    s = parse(tmp_path, world('Material "matte" "rgb Kd" [1 2 3 4]'))
    assert nodes(s, "material")[0].params["Kd"].value.tolist() == [1.0, 2.0, 3.0]
    assert any("excess values" in w for w in s.extra["warnings"])


def test_v3_truncates_non_integer_integers(tmp_path):
    s = parse(tmp_path, world('Shape "trianglemesh" "integer indices" [0 1.7 -2.5] '
                              '"integer n" 3.9'))
    p = nodes(s, "shape")[0].params
    assert p["indices"].value.dtype == np.int64
    assert p["indices"].value.tolist() == [0, 1, -2]
    assert p["n"].value == 3


def test_last_duplicate_parameter_wins(tmp_path):
    s = parse(tmp_path, world('Shape "sphere" "float radius" 1 "float radius" 2'))
    assert nodes(s, "shape")[0].params["radius"].value == 2.0


def test_large_inline_mesh(tmp_path):
    rng = np.random.default_rng(7)
    n = 200_000
    pts = np.round(rng.uniform(-100, 100, size=n * 3), 4)
    idx = rng.integers(0, n, size=3 * (n - 2))
    body_p = " ".join(f"{v:.4f}" for v in pts)
    body_i = " ".join(map(str, idx.tolist()))
    s = parse(tmp_path, world(
        f'Shape "trianglemesh" "point P" [ {body_p} ]\n "integer indices" [ {body_i} ]'))
    p = nodes(s, "shape")[0].params
    assert p["P"].value.shape == (n * 3,)
    assert p["P"].value.dtype == np.float64
    np.testing.assert_array_equal(p["P"].value, pts)
    assert p["indices"].value.dtype == np.int64
    np.testing.assert_array_equal(p["indices"].value, idx)


# ---------------------------------------------------------------- includes

def test_include_relative_to_including_file_then_main_dir(tmp_path):
    main = write(tmp_path, "main.pbrt", world('Include "sub/a.pbrt"'))
    write(tmp_path, "sub/a.pbrt", 'Include "b.pbrt"\nInclude "c.pbrt"\n')
    write(tmp_path, "sub/b.pbrt", 'Shape "sphere" "float radius" 1\n')
    write(tmp_path, "c.pbrt", 'Shape "sphere" "float radius" 2\n')
    write(tmp_path, "b.pbrt", 'Shape "sphere" "float radius" 99\n')  # must not be used
    s = read_pbrt(main)
    assert [n.params["radius"].value for n in nodes(s, "shape")] == [1.0, 2.0]
    assert s.files == [main, tmp_path / "sub/a.pbrt", tmp_path / "sub/b.pbrt",
                       tmp_path / "c.pbrt"]
    assert str(nodes(s, "shape")[0].loc) == f"{tmp_path / 'sub/b.pbrt'}:1:1"


def test_include_missing_is_located(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\n  Include "nope.pbrt"\nWorldEnd\n')
    assert msg == f"{path}:2:3: cannot open included file 'nope.pbrt'"


def test_include_cycle(tmp_path):
    write(tmp_path, "b.pbrt", 'Include "scene.pbrt"\n')
    msg, path = error_of(tmp_path, 'WorldBegin\nInclude "b.pbrt"\nWorldEnd\n')
    assert msg.startswith(f"{tmp_path / 'b.pbrt'}:1:1: include cycle: ")


# ---------------------------------------------------------- graphics state

def test_named_material_and_texture_scoping_with_renaming(tmp_path):
    s = parse(tmp_path, world(
        'Texture "t" "color" "constant" "rgb value" [1 1 1]\n'
        'MakeNamedMaterial "m" "string type" "matte" "texture Kd" "t"\n'
        'AttributeBegin\n'
        '  Texture "t" "spectrum" "constant" "rgb value" [0 0 1]\n'
        '  MakeNamedMaterial "m" "string type" "matte" "texture Kd" "t"\n'
        '  NamedMaterial "m"\n'
        '  Shape "sphere"\n'
        '  MakeNamedMaterial "mx" "string type" "mix" "string namedmaterial1" "m"\n'
        '     "string namedmaterial2" "m"\n'
        'AttributeEnd\n'
        'NamedMaterial "m"\n'
        'Shape "sphere"\n'
        'AttributeBegin\n'
        '  MakeNamedMaterial "m" "string type" "matte" "texture Kd" "t"\n'   # same as the first
        '  NamedMaterial "mx"\n'                                                # out of scope
        '  Shape "disk"\n'
        'AttributeEnd\n'))
    tex = nodes(s, "texture")
    assert [(t.id, t.type, t.extra["datatype"]) for t in tex] == \
        [("t", "constant", "spectrum"), ("t#2", "constant", "spectrum")]
    mats = nodes(s, "material")
    assert [m.id for m in mats] == ["m", "m#2", "mx", "_default_material"]
    assert mats[0].params["Kd"].type == "texture" and mats[0].params["Kd"].value == "t"
    assert mats[1].params["Kd"].value == "t#2"
    assert "type" not in mats[0].params
    assert mats[2].type == "mix"
    assert mats[2].params["namedmaterial1"].value == "m#2"
    assert mats[2].params["namedmaterial2"].value == "m#2"
    shapes = nodes(s, "shape")
    assert [sh.children["bsdf"] for sh in shapes] == ["m#2", "m", "_default_material"]
    assert shapes[0].extra["named_material"] is True
    assert any("named material 'mx' is not defined" in w for w in s.extra["warnings"])


def test_named_material_is_looked_up_at_shape_time(tmp_path):
    s = parse(tmp_path, world(
        'Material "plastic"\n'
        'NamedMaterial "late"\n'
        'MakeNamedMaterial "late" "string type" "mirror"\n'
        'Shape "sphere"\n'
        'NamedMaterial "missing"\n'
        'Shape "sphere"\n'))
    assert [sh.children["bsdf"] for sh in nodes(s, "shape")] == ["late", "_mat1"]


def test_default_and_anonymous_materials(tmp_path):
    s = parse(tmp_path, world(
        'Shape "sphere"\nShape "disk"\n'
        'Material "" \nShape "sphere"\n'
        'Material "none"\nShape "sphere"\n'
        'Material "plastic" "rgb Kd" [1 0 0]\nShape "sphere" "rgb Kd" [0 1 0]\n'))
    mats = nodes(s, "material")
    assert [(m.id, m.type, m.extra) for m in mats] == [
        ("_default_material", "matte", {"anonymous": True, "default": True}),
        ("_mat1", "none", {"anonymous": True}),
        ("_mat2", "none", {"anonymous": True}),
        ("_mat3", "plastic", {"anonymous": True}),
    ]
    assert mats[0].params == {}
    shapes = nodes(s, "shape")
    assert [sh.children["bsdf"] for sh in shapes] == \
        ["_default_material", "_default_material", "_mat1", "_mat2", "_mat3"]
    # material parameters on a Shape stay on the shape
    assert shapes[-1].params["Kd"].value.tolist() == [0.0, 1.0, 0.0]


def test_transform_is_column_major(tmp_path):
    s = parse(tmp_path, world(
        'Transform [1 0 0 0  0 1 0 0  0 0 1 0  5 6 7 1]\nShape "sphere"\n'
        'ConcatTransform [2 0 0 0  0 2 0 0  0 0 2 0  1 0 0 1]\nShape "sphere"\n'))
    a, b = nodes(s, "shape")
    assert a.transform.tolist() == [[1, 0, 0, 5], [0, 1, 0, 6], [0, 0, 1, 7], [0, 0, 0, 1]]
    assert b.transform.tolist() == [[2, 0, 0, 6], [0, 2, 0, 6], [0, 0, 2, 7], [0, 0, 0, 1]]


def test_transforms_post_multiply(tmp_path):
    s = parse(tmp_path, world('Translate 1 2 3\nRotate 90 0 0 1\nScale 2 2 2\nShape "sphere"'))
    expected = transforms.translate(1, 2, 3) @ transforms.rotate(90, (0, 0, 1)) \
        @ transforms.scale(2, 2, 2)
    np.testing.assert_allclose(nodes(s, "shape")[0].transform, expected)


def test_lookat_camera_and_camera_coordinate_system(tmp_path):
    s = parse(tmp_path,
              'LookAt 1 2 3  0 0 0  0 0 1\nCamera "perspective" "float fov" 45\n'
              + world('CoordSysTransform "camera"\nShape "sphere"\n'
                      'CoordSysTransform "world"\nShape "disk"'))
    to_world = transforms.look_at_to_world([1, 2, 3], [0, 0, 0], [0, 0, 1])
    (cam,) = nodes(s, "camera")
    assert cam.type == "perspective" and cam.params["fov"].value == 45.0
    np.testing.assert_allclose(cam.transform, np.linalg.inv(to_world), atol=1e-12)
    a, b = nodes(s, "shape")
    np.testing.assert_allclose(a.transform, to_world, atol=1e-12)
    np.testing.assert_array_equal(b.transform, np.eye(4))


def test_transform_begin_saves_only_the_ctm(tmp_path):
    s = parse(tmp_path, world(
        'TransformBegin\n  Translate 1 0 0\n  Material "plastic"\n  ReverseOrientation\n'
        'TransformEnd\nShape "sphere"'))
    sh = nodes(s, "shape")[0]
    np.testing.assert_array_equal(sh.transform, np.eye(4))
    assert sh.children["bsdf"] == "_mat1"
    assert sh.extra["reverse_orientation"] is True


def test_reverse_orientation_scoped_by_attributes(tmp_path):
    s = parse(tmp_path, world(
        'AttributeBegin\n  ReverseOrientation\n  Shape "sphere"\n'
        '  AttributeBegin\n    ReverseOrientation\n    Shape "disk"\n  AttributeEnd\n'
        '  Shape "cylinder"\nAttributeEnd\nShape "cone"'))
    assert [(n.type, n.extra["reverse_orientation"]) for n in nodes(s, "shape")] == [
        ("sphere", True), ("disk", False), ("cylinder", True), ("cone", False)]


def test_area_light_only_for_following_shapes_in_scope(tmp_path):
    s = parse(tmp_path, world(
        'Shape "sphere" "float radius" 1\n'
        'AttributeBegin\n'
        '  AreaLightSource "diffuse" "rgb L" [10 10 10] "bool twosided" "true"\n'
        '  Shape "sphere" "float radius" 2\n'
        '  Shape "disk"\n'
        'AttributeEnd\n'
        'Shape "sphere" "float radius" 3\n'
        'AttributeBegin\n  AreaLightSource "area" "rgb L" [1 2 3]\n'
        '  Shape "sphere"\nAttributeEnd\n'))
    shapes = nodes(s, "shape")
    assert ["emitter" in sh.children for sh in shapes] == [False, True, True, False, True]
    em = shapes[1].children["emitter"]
    assert (em.kind, em.type) == ("light", "diffuse")
    assert em.params["L"].value.tolist() == [10.0, 10.0, 10.0]
    assert em.params["twosided"].value is True
    assert str(em.loc) == f"{tmp_path / 'scene.pbrt'}:4:3"
    assert shapes[4].children["emitter"].type == "area"
    assert nodes(s, "light") == []  # an area light is not a node of its own


def test_object_begin_and_instance(tmp_path):
    s = parse(tmp_path, world(
        'ObjectBegin "tree"\n  Translate 0 0 1\n  Shape "sphere"\n  Shape "disk"\nObjectEnd\n'
        'Shape "cone"\n'
        'Translate 5 0 0\nObjectInstance "tree"\n'
        'ObjectBegin "tree"\n  Shape "cylinder"\nObjectEnd\n'
        'ObjectInstance "tree"\n'))
    shapes = nodes(s, "shape")
    assert [(sh.type, sh.extra.get("object")) for sh in shapes] == [
        ("sphere", "tree"), ("disk", "tree"), ("cone", None), ("cylinder", "tree#2")]
    np.testing.assert_array_equal(shapes[0].transform, transforms.translate(0, 0, 1))
    np.testing.assert_array_equal(shapes[2].transform, np.eye(4))  # ObjectEnd restored the CTM
    inst = nodes(s, "instance")
    assert [(i.params["name"].type, i.params["name"].value) for i in inst] == \
        [("string", "tree"), ("string", "tree#2")]
    np.testing.assert_array_equal(inst[0].transform, transforms.translate(5, 0, 0))


def test_unknown_object_instance_is_an_error(tmp_path):
    msg, path = error_of(tmp_path, world('ObjectInstance "ghost"'))
    assert msg == f"{path}:2:16: unknown object 'ghost' in ObjectInstance"


def test_medium_interface(tmp_path):
    s = parse(tmp_path,
              'MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [1 1 1]\n'
              'MediumInterface "" "fog"\n'
              'Camera "perspective"\n'
              + world(
                  'MakeNamedMedium "ink" "string type" "homogeneous"\n'
                  'LightSource "point"\n'
                  'AttributeBegin\n  MediumInterface "ink" "fog"\n  Material ""\n'
                  '  Shape "sphere"\nAttributeEnd\n'
                  'AttributeBegin\n  MediumInterface "ink"\n  Shape "disk"\nAttributeEnd\n'
                  'MediumInterface "" ""\nShape "cone"'))
    med = nodes(s, "medium")
    assert [(m.id, m.type) for m in med] == [("fog", "homogeneous"), ("ink", "homogeneous")]
    assert "type" not in med[0].params
    np.testing.assert_array_equal(med[0].transform, np.eye(4))
    assert nodes(s, "camera")[0].children == {"exterior": "fog"}
    assert nodes(s, "light")[0].children == {"exterior": "fog"}
    a, b, c = nodes(s, "shape")
    assert (a.children["interior"], a.children["exterior"]) == ("ink", "fog")
    assert (b.children["interior"], b.children["exterior"]) == ("ink", "ink")
    assert "interior" not in c.children and "exterior" not in c.children


def test_texture_and_options_nodes(tmp_path):
    s = parse(tmp_path,
              'Film "image" "integer xresolution" 640\nSampler "halton"\n'
              'PixelFilter "gaussian"\nIntegrator "path"\nAccelerator "bvh"\n'
              + world('Scale 2 2 2\nTexture "c" "float" "checkerboard" "float uscale" 4\n'
                      'Texture "m" "spectrum" "mix" "texture amount" "c"'))
    assert [(n.kind, n.type) for n in s.nodes[:5]] == [
        ("film", "image"), ("sampler", "halton"), ("filter", "gaussian"),
        ("integrator", "path"), ("accelerator", "bvh")]
    c, m = nodes(s, "texture")
    assert (c.id, c.type, c.extra) == ("c", "checkerboard", {"datatype": "float"})
    np.testing.assert_array_equal(c.transform, transforms.scale(2, 2, 2))
    assert m.params["amount"].value == "c"
    assert s.extra == {"world_begin": True, "world_end": True, "warnings": []}


def test_active_transform_keeps_start_with_warning(tmp_path):
    s = parse(tmp_path, world(
        'ActiveTransform EndTime\nTranslate 1 0 0\nActiveTransform All\nShape "sphere"\n'
        'Identity\nShape "disk"'))
    a, b = nodes(s, "shape")
    np.testing.assert_array_equal(a.transform, np.eye(4))
    np.testing.assert_array_equal(a.extra["transform_end"], transforms.translate(1, 0, 0))
    assert a.extra["warnings"] == ["animated transform: only the start transform is kept"]
    assert "warnings" not in b.extra
    assert len(s.extra["warnings"]) == 1 and "animated transform" in s.extra["warnings"][0]


def test_misplaced_directive_ignored_like_pbrt_v3(tmp_path):
    s = parse(tmp_path, 'Shape "sphere"\n' + world('Camera "perspective"'))
    assert nodes(s, "shape") == [] and nodes(s, "camera") == []
    assert len(s.extra["warnings"]) == 2


# ------------------------------------------------------------------ errors

def test_unknown_directive(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\n   Foo "x"\nWorldEnd\n')
    assert msg == f"{path}:2:4: unknown directive 'Foo'"


def test_lux_directive_is_not_pbrt_v3(tmp_path):
    msg, path = error_of(tmp_path, 'SurfaceIntegrator "path"\n')
    assert msg == f"{path}:1:1: unknown directive 'SurfaceIntegrator' (a LuxRender directive)"


def test_truncated_directive(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\nTranslate 1 2')
    assert msg == f"{path}:2:1: unexpected end of file in 'Translate' (3 numbers expected)"


def test_truncated_parameter_value(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\nShape "sphere" "float radius"')
    assert msg == f'{path}:2:16: unexpected end of file: parameter "float radius" has no value'


def test_missing_close_bracket(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\nShape "trianglemesh"\n  "point P" [ 1 2 3\n')
    assert msg == f"{path}:3:13: missing ']' (end of file reached)"


def test_unterminated_string(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\nShape "sphere\n"float radius" 1\n')
    assert msg == f"{path}:2:7: unterminated string"


def test_unclosed_attribute_begin(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\nAttributeBegin\nShape "sphere"\n')
    assert msg == f"{path}:2:1: AttributeBegin is not closed (end of file reached)"


def test_unclosed_object_begin(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\n ObjectBegin "a"\nShape "sphere"\n')
    assert msg == f"{path}:2:2: ObjectBegin is not closed (end of file reached)"


def test_unknown_parameter_type(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\nShape "sphere" "colour Kd" [1 1 1]\n')
    assert msg == f"{path}:2:16: unknown parameter type 'colour' in \"colour Kd\""


def test_bad_number_is_located(tmp_path):
    msg, path = error_of(tmp_path, 'WorldBegin\nShape "sphere" "float radius" [ 1\n  2x ]\n')
    assert msg == f"{path}:3:3: expected a number, got '2x'"


def test_mismatched_end(tmp_path):
    msg, path = error_of(tmp_path, world('AttributeBegin\nTransformEnd'))
    assert msg == f"{path}:3:1: TransformEnd does not match AttributeBegin at {path}:2:1"


# ------------------------------------------------------------------ corpus

def test_corpus_killeroo_simple():
    path = SHARED / "corpus/mmp__pbrt-v3/scenes/killeroo-simple.pbrt"
    if not path.is_file():
        pytest.skip("shared corpus not present")
    s = read_pbrt(path)
    assert s.files == [path, path.parent / "geometry/killeroo.pbrt"]
    shapes = nodes(s, "shape")
    assert [sh.type for sh in shapes] == ["sphere", "trianglemesh", "trianglemesh",
                                          "loopsubdiv", "loopsubdiv"]
    assert shapes[0].children["emitter"].type == "area"
    assert [sh.children["bsdf"] for sh in shapes] == ["_mat1", "_mat2", "_mat2", "_mat3", "_mat4"]
    k1, k2 = shapes[3], shapes[4]
    assert k1.params["P"].value.size % 3 == 0 and k1.params["indices"].value.size % 3 == 0
    np.testing.assert_allclose(k2.transform, k1.transform @ transforms.translate(-200, 0, 0))
    assert s.extra["world_begin"] and s.extra["world_end"] and s.extra["warnings"] == []


def _lahagemann_files() -> list[Path]:
    folder = SHARED / "corpus/lahagemann__pbr_scene_converter/test_files/pbrt"
    return sorted(folder.glob("*.pbrt"))


@pytest.mark.parametrize("path", _lahagemann_files() or [None],
                         ids=lambda p: p.name if p else "absent")
def test_corpus_lahagemann(path):
    if path is None:
        pytest.skip("shared corpus not present")
    text = path.read_text()
    if 'Include "models/.pbrt"' in text:
        # modern-living-room.pbrt includes a file that the corpus lacks.
        with pytest.raises(ParseError) as ei:
            read_pbrt(path)
        assert "cannot open included file 'models/.pbrt'" in str(ei.value)
        return
    s = read_pbrt(path)
    assert s.extra["world_begin"] and s.extra["world_end"]
    assert s.files == [path]
    shapes = nodes(s, "shape")
    assert len(shapes) == text.count("Shape ")
    ids = {n.id for n in s.nodes if n.id}
    assert len(ids) == len([n for n in s.nodes if n.id])  # ids are unique
    for sh in shapes:
        assert sh.children["bsdf"] in ids
        for role in ("interior", "exterior"):
            if role in sh.children:
                assert sh.children[role] in ids
    assert len(nodes(s, "camera")) == 1


def test_lookat_with_up_along_view_is_identity_like_pbrt_v3(tmp_path):
    s = parse(tmp_path, world('Translate 1 0 0\nLookAt 0 0 0  0 0 5  0 0 1\nShape "sphere"'))
    np.testing.assert_array_equal(nodes(s, "shape")[0].transform, transforms.translate(1, 0, 0))
    assert s.extra["warnings"] == [
        f"{tmp_path / 'scene.pbrt'}:3:1: LookAt: up vector and viewing direction are parallel; "
        "pbrt-v3 uses the identity transformation"]


def test_lookat_eye_equals_target_is_an_error(tmp_path):
    msg, path = error_of(tmp_path, world('LookAt 1 1 1  1 1 1  0 0 1'))
    assert msg == f"{path}:2:1: LookAt: look-at eye and target coincide"


def test_camera_medium_changed_before_world_end_warns(tmp_path):
    s = parse(tmp_path, 'MakeNamedMedium "fog" "string type" "homogeneous"\n'
                        'MediumInterface "" "fog"\nCamera "perspective"\n'
                        'WorldBegin\nMediumInterface "" ""\nWorldEnd\n')
    assert nodes(s, "camera")[0].children == {"exterior": "fog"}
    assert len(s.extra["warnings"]) == 1
    assert "outside medium current at WorldEnd ('')" in s.extra["warnings"][0]


def test_camera_medium_defined_later_is_resolved(tmp_path):
    s = parse(tmp_path, 'MediumInterface "" "fog"\nCamera "perspective"\n'
                        'WorldBegin\nMakeNamedMedium "fog" "string type" "homogeneous"\n'
                        'MakeNamedMedium "fog" "string type" "heterogeneous"\nWorldEnd\n')
    # the camera takes the definition current at the end (pbrt-v3 makes it at WorldEnd)
    assert nodes(s, "camera")[0].children == {"exterior": "fog#2"}


def test_unbalanced_end_is_an_error(tmp_path):
    msg, path = error_of(tmp_path, world('AttributeEnd'))
    assert msg == f"{path}:2:1: AttributeEnd without a matching AttributeBegin"


def test_empty_and_directive_only_files(tmp_path):
    s = parse(tmp_path, "# nothing but a comment\n")
    assert s.nodes == [] and s.extra["world_begin"] is False and s.extra["world_end"] is False
    assert s.format == "pbrt-v3" and s.source == tmp_path / "scene.pbrt"


def test_unknown_dialect():
    with pytest.raises(ValueError):
        read_pbrt("x.pbrt", dialect="pbrt-v9")


def test_transforms_are_read_only_and_shared_safely(tmp_path):
    s = parse(tmp_path, world('Translate 1 2 3\nShape "sphere"\nShape "disk"'))
    a, b = nodes(s, "shape")
    with pytest.raises(ValueError):
        a.transform[0, 3] = 9.0
    assert b.transform[0, 3] == 1.0


def test_ids_unique_across_kinds(tmp_path):
    s = parse(tmp_path, world(
        'Texture "Wood" "spectrum" "imagemap" "string filename" "wood.png"\n'
        'MakeNamedMaterial "Wood" "string type" "matte" "texture Kd" "Wood"\n'
        'MakeNamedMedium "Wood" "string type" "homogeneous"\n'
        'NamedMaterial "Wood"\nMediumInterface "Wood" ""\nShape "sphere"'))
    assert [(n.kind, n.id) for n in s.nodes if n.id] == [
        ("texture", "Wood"), ("material", "Wood#2"), ("medium", "Wood#3")]
    sh = nodes(s, "shape")[0]
    assert sh.children == {"bsdf": "Wood#2", "interior": "Wood#3"}
    assert nodes(s, "material")[0].params["Kd"].value == "Wood"


def test_lexer_locations_in_any_order_match_a_count_from_the_start():
    """Lexer.loc counts newlines from a cursor that follows the reader; asked in any order (an earlier directive
    once its parameters are read, an error far back) it gives the line and column a count from the start gives."""
    import random

    rng = random.Random(4)
    text = "".join(rng.choice(["a", "b", " ", "\n", "\n\n", "xyz"]) for _ in range(3000))
    lex = Lexer(text, "t.pbrt")
    positions = [rng.randrange(len(text) + 1) for _ in range(400)]
    positions += sorted(rng.randrange(len(text) + 1) for _ in range(400))
    for pos in positions:
        line = text.count("\n", 0, pos) + 1
        col = pos - (text.rfind("\n", 0, pos) + 1) + 1
        loc = lex.loc(pos)
        assert (loc.line, loc.col) == (line, col), pos


@pytest.mark.parametrize("word,shown", [("1_0", "'1_0'"), ("1\f", "'1\\x0c'"), ("0x10", "'0x10'"), ("1e", "'1e'"),
                                        ('"1"', "string '1'")])
def test_transform_arguments_are_numbers_as_pbrt_writes_them(tmp_path, word, shown):
    """Python's float() takes underscores and blanks around a number; pbrt's parser does not, nor does the reader."""
    msg, path = error_of(tmp_path, f"Translate 0 {word} 2\n")
    assert "'Translate' needs 3 numbers" in msg and msg.startswith(f"{path}:1:")


def test_transform_arguments_past_the_float_range_are_refused(tmp_path):
    msg, _ = error_of(tmp_path, "Rotate 1e999 0 0 1\n")
    assert "number '1e999' is not finite" in msg
    scene = read_pbrt(write(tmp_path, "s.pbrt", "WorldBegin\nTranslate 1.5 -2 +.25\nShape \"sphere\"\n"))
    assert nodes(scene, "shape")[0].transform[:3, 3].tolist() == [1.5, -2.0, 0.25]

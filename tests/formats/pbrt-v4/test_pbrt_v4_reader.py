"""The pbrt-v4 reader dialect (readers/pbrt_v4.py PbrtV4Reader) and v3/v4 detection (formats.detect):
v4 syntax read to exact values, every bad input a located one-line ParseError, and the v4
block structure (Attribute, Import, Option, ColorSpace, no WorldEnd, global names)."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from conftest import CORPUS, need_corpus

from transpiler import formats
from transpiler.errors import ParseError
from transpiler.readers.pbrt import read_pbrt

HEAD = 'Camera "perspective" "float fov" 45\nWorldBegin\n'


def read(tmp_path: Path, text: str, name: str = "scene.pbrt"):
    p = tmp_path / name
    p.write_text(text)
    return read_pbrt(p, "pbrt-v4")


def nodes(scene, kind):
    return [n for n in scene.nodes if n.kind == kind]


def error(tmp_path: Path, text: str) -> str:
    with pytest.raises(ParseError) as exc:
        read(tmp_path, text)
    msg = str(exc.value)
    assert "\n" not in msg
    return msg


def test_v4_parameter_types_are_read_to_exact_values(tmp_path):
    s = read(tmp_path, HEAD + 'Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "normal N" [0 0 1 0 0 1 0 0 1]'
                              ' "point2 uv" [0 0 1 0 0 1] "vector3 S" [1 0 0 1 0 0 1 0 0] "integer indices" [0 1 2]'
                              ' "bool flag" true "bool flags" [ false true ]\n'
                              'LightSource "point" "blackbody I" 2700 "float scale" 2\n'
                              'LightSource "distant" "spectrum L" [ 400 1 500 2.5 600 3 ]\n'
                              'MakeNamedMaterial "cu" "string type" [ "conductor" ] "spectrum eta" "metal-Cu-eta"'
                              ' "spectrum k" [ "metal-Cu-k" ] "rgb reflectance" [ 0.1 0.2 0.3 ]\n'
                              'MakeNamedMaterial "f" "string type" "dielectric" "spectrum eta" "my/eta.spd"\n')
    mesh = nodes(s, "shape")[0].params
    assert (mesh["P"].type, mesh["N"].type, mesh["uv"].type, mesh["S"].type) == ("point", "normal", "point2", "vector")
    assert mesh["P"].value.tolist() == [0, 0, 0, 1, 0, 0, 0, 1, 0]
    assert mesh["uv"].value.tolist() == [0, 0, 1, 0, 0, 1]
    assert mesh["indices"].value.dtype == np.int64 and mesh["indices"].value.tolist() == [0, 1, 2]
    assert mesh["flag"].value is True and mesh["flags"].value.tolist() == [False, True]
    point, distant = nodes(s, "light")
    assert point.params["I"].type == "blackbody" and point.params["I"].value.tolist() == [2700.0]
    assert point.params["scale"].value == 2.0
    assert distant.params["L"].value.tolist() == [[400, 1], [500, 2.5], [600, 3]]
    default, cu, f = nodes(s, "material")
    assert (default.id, default.type, default.params) == ("_default_material", "diffuse", {})
    assert (cu.type, cu.params["eta"].type, cu.params["eta"].value) == ("conductor", "named", "metal-Cu-eta")
    assert (cu.params["k"].type, cu.params["k"].value) == ("named", "metal-Cu-k")
    assert cu.params["reflectance"].value.tolist() == [0.1, 0.2, 0.3]
    assert (f.params["eta"].type, f.params["eta"].value, f.params["eta"].extra) == ("spectrum", "my/eta.spd", {"file": True})
    assert s.extra["warnings"] == []


@pytest.mark.parametrize("text,where,what", [
    ('Shape "sphere" "bool x" "true"\n', ":3:25:", "bare true or false"),
    ('Shape "sphere" "integer n" [ 2.5 ]\n', ":3:30:", "expected an integer, got '2.5'"),
    ('LightSource "point" "blackbody I" [ 2700 1 ]\n', ":3:35:", "one temperature"),
    ('Shape "sphere" "point P" [ 0 0 0 ]\n', ":3:16:", "unknown parameter type 'point'"),
    ('Shape "sphere" "color Kd" [ 1 1 1 ]\n', ":3:16:", "unknown parameter type 'color'"),
    ('Shape "sphere" "xyz c" [ 1 1 1 ]\n', ":3:16:", "unknown parameter type 'xyz'"),
    ('LightSource "point" "spectrum I" [ 500 1 400 2 ]\n', ":3:34:", "wavelengths must increase"),
    ('Camera "perspective"\n', ":3:1:", "'Camera' is not allowed inside the world block"),
    ('Option "sede" 3\n', ":3:8:", "unknown option 'sede'"),
    ('Option "seed" true\n', ":3:15:", "expects an integer"),
    ('Option "disablepixeljitter" "true"\n', ":3:29:", "expects true or false"),
    ('ColorSpace "adobe"\n', ":3:12:", "color space 'adobe' unknown"),
    ('Attribute "camera" "float fov" 30\n', ":3:11:", "Attribute target 'camera' unknown"),
    ('NamedMaterial "nowhere"\nShape "sphere"\n', ":4:1:", "named material 'nowhere' is not defined"),
    ('AttributeBegin\nShape "sphere"\n', ":3:1:", "AttributeBegin is not closed"),
    ('Texture "t" "color" "constant"\n', ":3:13:", "texture type 'color' unknown (float or spectrum expected)"),
])
def test_bad_input_is_a_located_parse_error(tmp_path, text, where, what):
    msg = error(tmp_path, HEAD + text)
    assert where in msg and what in msg, msg


def test_world_only_directive_in_the_options_block_is_an_error(tmp_path):
    msg = error(tmp_path, 'Shape "sphere"\nWorldBegin\n')
    assert msg.endswith("scene.pbrt:1:1: 'Shape' is only allowed inside the world block"), msg


def test_normal3_is_read_as_normal_with_a_warning(tmp_path):
    s = read(tmp_path, HEAD + 'Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "normal3 N" [0 0 1 0 0 1 0 0 1]\n')
    n = nodes(s, "shape")[0].params["N"]
    assert n.type == "normal" and n.value.tolist() == [0, 0, 1, 0, 0, 1, 0, 0, 1]
    assert len(s.extra["warnings"]) == 1 and "pbrt-v4 accepts only 'normal'" in s.extra["warnings"][0]


def test_no_world_end_needed_and_world_end_is_reported(tmp_path):
    s = read(tmp_path, HEAD + 'Shape "sphere"\n')
    assert s.extra["warnings"] == [] and len(nodes(s, "shape")) == 1
    s = read(tmp_path, HEAD + 'Shape "sphere"\nWorldEnd\n')
    assert len(s.extra["warnings"]) == 1 and "WorldEnd is not a pbrt-v4 directive" in s.extra["warnings"][0]


def test_attribute_defaults_apply_inside_their_block_and_yield_to_own_parameters(tmp_path):
    s = read(tmp_path, HEAD + 'AttributeBegin\n'
                              'Attribute "shape" "float radius" 2 "float zmin" -1\n'
                              'Attribute "light" "float scale" 3\n'
                              'Shape "sphere"\nShape "sphere" "float radius" 5\n'
                              'LightSource "point"\n'
                              'AttributeEnd\nShape "sphere"\n')
    a, b, c = nodes(s, "shape")
    assert a.params["radius"].value == 2.0 and a.params["radius"].extra == {"attribute": True}
    assert a.params["zmin"].value == -1.0
    assert b.params["radius"].value == 5.0 and "attribute" not in b.params["radius"].extra
    assert b.params["zmin"].extra == {"attribute": True}
    assert c.params == {}
    assert nodes(s, "light")[0].params["scale"].value == 3.0


def test_options_and_color_spaces_are_recorded(tmp_path):
    s = read(tmp_path, 'Option "disablepixeljitter" true\nOption "seed" 7\nOption "rendercoordsys" "world"\n'
                       'ColorSpace "rec2020"\n' + HEAD + 'ColorSpace "srgb"\n')
    assert s.extra["options"] == {"disablepixeljitter": True, "seed": 7, "rendercoordsys": "world"}
    assert [c for c, _ in s.extra["color_spaces"]] == ["rec2020", "srgb"]
    assert len(s.extra["warnings"]) == 1
    assert "ColorSpace 'rec2020': RGB values that follow are read as sRGB" in s.extra["warnings"][0]


def test_import_reads_the_file_like_include(tmp_path):
    (tmp_path / "geo.pbrt").write_text('Shape "disk" "float radius" 3\n')
    s = read(tmp_path, HEAD + 'Import "geo.pbrt"\n')
    (disk,) = nodes(s, "shape")
    assert disk.params["radius"].value == 3.0 and disk.loc.file.endswith("geo.pbrt") and disk.loc.line == 1
    assert error(tmp_path, HEAD + 'Import "missing.pbrt"\n').endswith(":3:1: cannot open included file 'missing.pbrt'")


def test_import_starts_from_a_copy_of_the_state_and_keeps_its_names(tmp_path):
    (tmp_path / "part.pbrt").write_text('Translate 0 0 5\nMakeNamedMaterial "red" "string type" "diffuse"\n'
                                        'NamedMaterial "red"\nShape "disk"\n')
    s = read(tmp_path, HEAD + 'Translate 1 0 0\nImport "part.pbrt"\nShape "sphere"\nNamedMaterial "red"\nShape "disk"\n')
    part, sphere, disk = nodes(s, "shape")
    assert part.transform[:3, 3].tolist() == [1, 0, 5] and part.children["bsdf"] == "red"
    assert sphere.transform[:3, 3].tolist() == [1, 0, 0]  # the Translate inside the import did not come back
    assert sphere.children["bsdf"] == "_default_material"  # nor did its NamedMaterial
    assert disk.children["bsdf"] == "red"  # but the material it defined is global
    (tmp_path / "open.pbrt").write_text('AttributeBegin\nShape "disk"\n')
    msg = error(tmp_path, HEAD + 'Import "open.pbrt"\n')
    assert msg.endswith("open.pbrt:1:1: AttributeBegin is not closed at the end of the imported file"), msg


def test_named_materials_are_global_and_may_be_used_before_they_are_defined(tmp_path):
    s = read(tmp_path, HEAD + 'NamedMaterial "late"\nShape "sphere"\n'
                              'AttributeBegin\nMakeNamedMaterial "late" "string type" "diffuse"\nAttributeEnd\n'
                              'AttributeBegin\nMakeNamedMaterial "inner" "string type" "diffuse"\nAttributeEnd\n'
                              'NamedMaterial "inner"\nShape "disk"\n')
    sphere, disk = nodes(s, "shape")
    assert sphere.children["bsdf"] == "late" and disk.children["bsdf"] == "inner"


def test_transform_begin_restores_the_whole_graphics_state(tmp_path):
    s = read(tmp_path, HEAD + 'MakeNamedMaterial "a" "string type" "diffuse"\n'
                              'MakeNamedMaterial "b" "string type" "diffuse"\nNamedMaterial "a"\n'
                              'TransformBegin\nNamedMaterial "b"\nTranslate 1 0 0\nTransformEnd\nShape "sphere"\n')
    (sphere,) = nodes(s, "shape")
    assert sphere.children["bsdf"] == "a" and np.array_equal(sphere.transform, np.eye(4))


def test_media_coordinate_systems_objects_lights_and_textures(tmp_path):
    s = read(tmp_path, 'MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_s" [1 2 3]\n'
                       'MediumInterface "" "fog"\n' + HEAD +
                       'Translate 1 2 3\nCoordinateSystem "here"\nIdentity\n'
                       'Texture "t" "float" "imagemap" "string filename" "a.png"\n'
                       'Texture "c" "spectrum" "checkerboard" "float uscale" 4\n'
                       'ObjectBegin "thing"\nCoordSysTransform "here"\nShape "sphere"\nObjectEnd\n'
                       'ObjectInstance "thing"\n'
                       'AttributeBegin\nAreaLightSource "diffuse" "rgb L" [ 1 2 3 ] "bool twosided" true\n'
                       'Shape "disk"\nAttributeEnd\nLightSource "infinite" "string filename" "sky.exr"\n')
    (medium,) = nodes(s, "medium")
    assert (medium.id, medium.type, medium.params["sigma_s"].value.tolist()) == ("fog", "homogeneous", [1, 2, 3])
    assert nodes(s, "camera")[0].children == {"exterior": "fog"}
    assert [(t.id, t.type, t.extra["datatype"]) for t in nodes(s, "texture")] == [
        ("t", "imagemap", "float"), ("c", "checkerboard", "spectrum")]
    sphere, disk = nodes(s, "shape")
    assert sphere.extra["object"] == "thing" and sphere.transform[:3, 3].tolist() == [1, 2, 3]
    em = disk.children["emitter"]
    assert (em.type, em.params["L"].value.tolist(), em.params["twosided"].value) == ("diffuse", [1, 2, 3], True)
    (inst,) = nodes(s, "instance")
    assert inst.params["name"].value == "thing"
    (light,) = nodes(s, "light")
    assert light.type == "infinite" and light.params["filename"].value == "sky.exr"


def test_v3_dialect_keeps_its_syntax(tmp_path):
    """The same text the v4 dialect refuses is what the v3 dialect reads: quoted bools, `point`, `color`."""
    p = tmp_path / "v3.pbrt"
    p.write_text('WorldBegin\nShape "trianglemesh" "point P" [0 0 0 1 0 0 0 1 0] "bool b" "true" "color c" [1 2 3]\n'
                 'Texture "t" "color" "constant"\nWorldEnd\n')
    s = read_pbrt(p, "pbrt-v3")
    mesh = nodes(s, "shape")[0].params
    assert (mesh["P"].type, mesh["b"].value, mesh["c"].type) == ("point", True, "rgb")
    assert nodes(s, "texture")[0].extra["datatype"] == "spectrum" and s.extra["warnings"] == []
    with pytest.raises(ParseError):
        read_pbrt(p, "pbrt-v4")


def test_v3_redefinition_is_renamed_and_reported(tmp_path):
    p = tmp_path / "v3.pbrt"
    p.write_text('WorldBegin\nMakeNamedMaterial "m" "string type" "matte"\n'
                 'MakeNamedMaterial "m" "string type" "plastic"\nWorldEnd\n')
    s = read_pbrt(p, "pbrt-v3")
    mats = nodes(s, "material")
    assert [m.id for m in mats] == ["m", "m#2"]
    assert mats[1].extra["warnings"] == ["material 'm' is defined again with different parameters; this definition "
                                         "is renamed 'm#2' (pbrt-v4 refuses redefinitions)"]


# -- detection --------------------------------------------------------------------

@pytest.mark.parametrize("text,fmt", [
    ('WorldBegin\nShape "sphere"\nWorldEnd\n', "pbrt-v3"),
    ('WorldBegin\nShape "sphere"\n', "pbrt-v4"),  # a whole file without WorldEnd
    ('Shape "sphere"\n', "pbrt-v3"),  # no evidence either way: the default
    ('Film "rgb"\nWorldBegin\nShape "sphere"\n', "pbrt-v4"),
    ('WorldBegin\nAttributeBegin\nShape "sphere" "bool x" [ true ]\nAttributeEnd\n', "pbrt-v4"),
    ('WorldBegin\nShape "sphere" "bool x" "true"\nWorldEnd\n', "pbrt-v3"),
    ('ColorSpace "srgb"\nWorldBegin\n', "pbrt-v4"),
    ('WorldBegin\nMakeNamedMaterial "a" "string type" [ "coateddiffuse" ]\n', "pbrt-v4"),
    ('WorldBegin\nMakeNamedMaterial "a" "string type" [ "matte" ]\nWorldEnd\n', "pbrt-v3"),
    ('# Film "rgb" in a comment only\nWorldBegin\nWorldEnd\n', "pbrt-v3"),
    ('PixelFilter "gaussian" "float xradius" 2\nWorldBegin\nShape "trianglemesh" "point3 P" [0 0 0]\n', "pbrt-v4"),
])
def test_detect_tells_v3_from_v4(tmp_path, text, fmt):
    p = tmp_path / "s.pbrt"
    p.write_text(text)
    assert formats.detect(p) == fmt


def test_each_detection_sign_is_searched_wherever_it_can_match():
    """A sign is searched only in a text holding one of its words (formats._signs): every match of each pattern, in
    every example below and every corpus pbrt file's head, holds one of them, so no text is skipped that the
    pattern would have matched."""
    import re

    examples = [
        'ColorSpace "srgb"\nOption "bool disablepixeljitter" true\nImport "a.pbrt"\nAttribute "shape" "float r" 1\n',
        'Shape "sphere" "bool x" [ true ] "bool y" "false"\nFilm "rgb"\nFilm "gbuffer"\nFilm "image"\n',
        'Sampler "zsobol"\nSampler "02sequence"\nMaterial "coateddiffuse"\nMaterial "matte"\n',
        'MakeNamedMaterial "m" "string type" [ "conductor" ] "string type" "uber"\n',
        'PixelFilter "gaussian" "float xradius" 2 "float ywidth" 2\nShape "x" "point3 P" [0 0 0] "vector3 N" [1]\n',
        'LightSource "infinite" "rgb L" [1 1 1] "string filename" "sky.exr"\nAreaLightSource "diffuse" "float scale" 2\n',
        'Shape "x" "point P" [0] "vector v" [1] "color c" [1 1 1] "xyz w" [1 1 1]\nWorldBegin\nWorldEnd\n',
    ]
    heads = examples
    if CORPUS.is_dir():
        heads += [p.read_bytes()[:65536].decode("utf-8", "replace") for p in sorted(CORPUS.rglob("*.pbrt"))]
    matched = set()
    for text in heads:
        for pattern, words in formats._PBRT_V4_SIGNS + formats._PBRT_V3_SIGNS:
            for m in re.finditer(pattern, text, re.M):
                matched.add(pattern)
                assert any(w in m.group(0) for w in words), (pattern, m.group(0))
    assert matched == {p for p, _ in formats._PBRT_V4_SIGNS + formats._PBRT_V3_SIGNS}  # every sign was tried


def test_detect_agrees_with_the_corpus_index():
    need_corpus()
    with open(CORPUS / "INDEX.tsv", newline="", encoding="utf-8") as f:
        rows = [r for r in csv.DictReader(f, delimiter="\t") if r["format"] in ("pbrt-v3", "pbrt-v4")]
    present = [r for r in rows if (CORPUS / r["path"]).is_file()]
    assert len(present) >= 40
    wrong = [(r["path"], r["format"], formats.detect(CORPUS / r["path"])) for r in present
             if formats.detect(CORPUS / r["path"]) != r["format"]]
    assert wrong == []


def test_every_corpus_v4_scene_with_its_files_reads():
    need_corpus()
    with open(CORPUS / "INDEX.tsv", newline="", encoding="utf-8") as f:
        rows = [r for r in csv.DictReader(f, delimiter="\t") if r["format"] == "pbrt-v4" and r["role"] == "main"
                and r["refs_present"] in ("yes", "none-needed")]
    assert len(rows) >= 5
    for r in rows:
        s = read_pbrt(CORPUS / r["path"], "pbrt-v4")
        assert nodes(s, "camera") and nodes(s, "shape"), r["path"]


def test_detect_reads_gzipped_pbrt(tmp_path):
    import gzip

    p = tmp_path / "s.pbrt.gz"
    p.write_bytes(gzip.compress(b'Film "rgb"\nWorldBegin\nShape "sphere"\n'))
    assert formats.detect(p) == "pbrt-v4"
    assert len(nodes(read_pbrt(p, "pbrt-v4"), "shape")) == 1

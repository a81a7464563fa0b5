"""Tests of the Mitsuba XML reader (transpiler/readers/mitsuba.py).

Inputs are written into tmp_path; the real corpus files are read when
../shared/corpus is present.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from transpiler import transforms
from transpiler.errors import Loc, ParseError
from transpiler.native import NativeScene, Node, Param
from transpiler.readers.mitsuba import read_mitsuba

SHARED = Path(__file__).resolve().parents[4] / "shared"


def write(tmp_path: Path, body: str, name: str = "scene.xml", version: str = "0.6.0") -> Path:
    p = tmp_path / name
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(f'<?xml version="1.0"?>\n<scene version="{version}">\n{body}\n</scene>\n')
    return p


def read(tmp_path: Path, body: str, **kw) -> NativeScene:
    defines = kw.pop("defines", None)
    return read_mitsuba(write(tmp_path, body, **kw), defines)


def params_of(tmp_path: Path, props: str) -> dict[str, Param]:
    s = read(tmp_path, f'<bsdf type="diffuse">\n{props}\n</bsdf>')
    return s.nodes[0].params


def error(tmp_path: Path, body: str, **kw) -> ParseError:
    with pytest.raises(ParseError) as ei:
        read(tmp_path, body, **kw)
    return ei.value


# ------------------------------------------------------------------ scene
def test_format_version_and_locations(tmp_path):
    s = read(tmp_path, '<integrator type="path"/>')
    assert s.format == "mitsuba-0.6"
    assert s.extra["version"] == "0.6.0"
    assert s.source == tmp_path / "scene.xml"
    assert s.files == [tmp_path / "scene.xml"]
    n = s.nodes[0]
    assert (n.kind, n.type, n.id) == ("integrator", "path", None)
    assert n.loc == Loc(str(tmp_path / "scene.xml"), 3, 0)
    s3 = read(tmp_path, '<integrator type="path"/>', name="v3.xml", version="3.0.0")
    assert s3.format == "mitsuba-3" and s3.extra["version"] == "3.0.0"
    s5 = read(tmp_path, "", name="v5.xml", version="0.5.0")
    assert s5.format == "mitsuba-0.6" and s5.nodes == []


def test_all_object_tags_and_kinds(tmp_path):
    tags = {
        "sensor": "camera", "integrator": "integrator", "bsdf": "material",
        "texture": "texture", "medium": "medium", "emitter": "light",
        "shape": "shape", "phase": "phase", "volume": "volume",
        "subsurface": "subsurface", "film": "film", "sampler": "sampler",
        "rfilter": "filter",
    }
    body = "\n".join(f'<{t} type="t_{t}" id="id_{t}"/>' for t in tags)
    s = read(tmp_path, body)
    assert [(n.kind, n.type, n.id) for n in s.nodes] == [
        (k, f"t_{t}", f"id_{t}") for t, k in tags.items()]
    assert s.extra["ids"]["id_bsdf"] is s.nodes[2]


def test_root_must_be_scene_with_version(tmp_path):
    p = tmp_path / "a.xml"
    p.write_text('<?xml version="1.0"?>\n\n<bsdf type="diffuse"/>\n')
    with pytest.raises(ParseError) as ei:
        read_mitsuba(p)
    assert str(ei.value) == f"{p}:3:1: root element must be <scene>, found <bsdf>"
    p.write_text('<scene version="0.6">\n</scene>\n')
    with pytest.raises(ParseError) as ei:
        read_mitsuba(p)
    assert str(ei.value) == f"{p}:1:1: invalid version number '0.6' (need X.Y.Z)"
    p.write_text("<scene>\n</scene>\n")
    with pytest.raises(ParseError, match="needs a version"):
        read_mitsuba(p)


def test_missing_file(tmp_path):
    with pytest.raises(ParseError, match="does not exist"):
        read_mitsuba(tmp_path / "nope.xml")


def test_malformed_xml_message(tmp_path):
    p = tmp_path / "bad.xml"
    p.write_text('<scene version="0.6.0">\n  <bsdf type="diffuse">\n  </shape>\n</scene>\n')
    with pytest.raises(ParseError) as ei:
        read_mitsuba(p)
    e = ei.value
    assert e.loc == Loc(str(p), 3, 11)
    assert str(e) == f"{p}:3:11: malformed XML: Opening and ending tag mismatch: bsdf line 2 and shape"
    assert "\n" not in str(e)


def test_truncated_and_empty_file(tmp_path):
    p = tmp_path / "t.xml"
    p.write_text('<scene version="0.6.0">\n<bsdf type="diffuse">\n')
    with pytest.raises(ParseError, match=r"t\.xml:3:1: malformed XML: "):
        read_mitsuba(p)
    p.write_text("")
    with pytest.raises(ParseError, match="malformed XML: Document is empty"):
        read_mitsuba(p)


def test_external_entity_is_not_expanded(tmp_path):
    p = tmp_path / "ent.xml"
    p.write_text(
        '<?xml version="1.0"?>\n'
        '<!DOCTYPE scene [\n<!ENTITY x SYSTEM "file:///etc/passwd">\n]>\n'
        '<scene version="0.6.0">\n'
        '<bsdf type="diffuse">&x;<string name="s" value="plain"/></bsdf>\n'
        "</scene>\n")
    s = read_mitsuba(p)
    n = s.nodes[0]
    assert list(n.params) == ["s"] and n.params["s"].value == "plain"
    assert "root:" not in repr(s)
    # in an attribute, an external entity is refused, not fetched
    p.write_text(
        '<?xml version="1.0"?>\n'
        '<!DOCTYPE scene [\n<!ENTITY x SYSTEM "file:///etc/passwd">\n]>\n'
        '<scene version="0.6.0">\n'
        '<bsdf type="diffuse"><string name="s" value="&x;"/></bsdf>\n'
        "</scene>\n")
    with pytest.raises(ParseError) as ei:
        read_mitsuba(p)
    assert ei.value.loc.line == 6 and "external entity" in ei.value.message


def test_unknown_element_is_an_error(tmp_path):
    e = error(tmp_path, '<bsdf type="diffuse">\n  <colour name="a" value="1"/>\n</bsdf>')
    assert str(e) == f"{tmp_path / 'scene.xml'}:4:1: unknown element <colour>"
    e = error(tmp_path, "<camera/>")
    assert e.message == "unknown element <camera>" and e.loc.line == 3


def test_object_needs_type_and_property_needs_name(tmp_path):
    assert error(tmp_path, "<bsdf/>").message == "<bsdf> needs a 'type' attribute"
    e = error(tmp_path, '<bsdf type="diffuse">\n<float value="1"/>\n</bsdf>')
    assert e.message == "<float> needs a 'name' attribute" and e.loc.line == 4


# -------------------------------------------------------------- properties
def test_scalar_properties(tmp_path):
    p = params_of(tmp_path, """
        <integer name="i" value="-42"/>
        <float name="f" value="4.37114e-008"/>
        <boolean name="t" value="true"/>
        <boolean name="u" value="FALSE"/>
        <string name="s" value=" keep  spaces "/>""")
    assert (p["i"].type, p["i"].value) == ("integer", -42)
    assert type(p["i"].value) is int
    assert (p["f"].type, p["f"].value) == ("float", 4.37114e-08)
    assert (p["t"].type, p["t"].value) == ("bool", True)
    assert (p["u"].type, p["u"].value) == ("bool", False)
    assert (p["s"].type, p["s"].value) == ("string", " keep  spaces ")
    assert p["i"].loc.line == 5


@pytest.mark.parametrize("prop, msg", [
    ('<integer name="a" value="1.5"/>', "<integer>: '1.5' is not an integer"),
    ('<integer name="a" value="3x"/>', "<integer>: '3x' is not an integer"),
    ('<float name="a" value="abc"/>', "<float>: 'abc' is not a number"),
    ('<float name="a" value="1_0"/>', "<float>: '1_0' is not a number"),
    ('<boolean name="a" value="1"/>', "<boolean>: '1' is not true or false"),
    ('<rgb name="a" value="0.1, x, 0.3"/>', "<rgb>: 'x' is not a number"),
    ('<rgb name="a" value="0.1 0.2"/>', "<rgb>: need 1 or 3 numbers, got 2"),
    ('<rgb name="a" value="#12345"/>', "<rgb>: invalid hex colour '#12345' (need #rrggbb)"),
    ('<spectrum name="a" value="400:0.1, 500"/>', "<spectrum>: '500' is not a wavelength:value pair"),
    ('<spectrum name="a" value="400:x"/>', "<spectrum> value: 'x' is not a number"),
    ('<point name="a" x="1" y="q"/>', "<point>: 'q' is not a number"),
    ('<blackbody name="a" temperature="hotK"/>', "<blackbody> temperature: 'hot' is not a number"),
])
def test_bad_values_are_located_errors(tmp_path, prop, msg):
    e = error(tmp_path, f'<bsdf type="diffuse">\n{prop}\n</bsdf>')
    assert e.message == msg
    assert e.loc == Loc(str(tmp_path / "scene.xml"), 4, 0)


def test_rgb_forms(tmp_path):
    p = params_of(tmp_path, """
        <rgb name="comma" value="0.63, 0.065, 0.05"/>
        <rgb name="space" value=".5 0 0"/>
        <rgb name="one" value="0.25"/>
        <rgb name="hex" value="#ff8000"/>
        <rgb name="lum" value="17, 12, 4" intent="illuminant"/>""")
    for k in p:
        assert p[k].type == "rgb" and p[k].value.dtype == np.float64 and p[k].value.shape == (3,)
    np.testing.assert_array_equal(p["comma"].value, [0.63, 0.065, 0.05])
    np.testing.assert_array_equal(p["space"].value, [0.5, 0.0, 0.0])
    np.testing.assert_array_equal(p["one"].value, [0.25, 0.25, 0.25])
    np.testing.assert_array_equal(p["hex"].value, [1.0, 128 / 255, 0.0])
    assert p["lum"].extra == {"intent": "illuminant"}
    assert p["comma"].extra == {}


def test_srgb_is_kept_encoded(tmp_path):
    p = params_of(tmp_path, """
        <srgb name="a" value="0.5, 0.2, 1"/>
        <srgb name="b" value="#808080"/>
        <srgb name="c" value="0.5"/>""")
    assert p["a"].type == "srgb"
    np.testing.assert_array_equal(p["a"].value, [0.5, 0.2, 1.0])
    np.testing.assert_array_equal(p["b"].value, [128 / 255] * 3)
    np.testing.assert_array_equal(p["c"].value, [0.5] * 3)


def test_spectrum_forms(tmp_path):
    p = params_of(tmp_path, """
        <spectrum name="pairs" value="400:0.1, 500:0.2,600:0.3"/>
        <spectrum name="spaced" value="400 : 0.5 700: 1e-1"/>
        <spectrum name="one" value="0.5"/>
        <spectrum name="raw" value="0.1 0.2 0.3"/>
        <spectrum name="file" filename="data/ior/Au.eta.spd"/>
        <spectrum name="lum" value="1" intent="illuminant"/>""")
    assert p["pairs"].type == "spectrum"
    np.testing.assert_array_equal(p["pairs"].value, [[400, 0.1], [500, 0.2], [600, 0.3]])
    assert p["pairs"].value.shape == (3, 2) and p["pairs"].value.dtype == np.float64
    np.testing.assert_array_equal(p["spaced"].value, [[400, 0.5], [700, 0.1]])
    assert p["one"].value == 0.5 and isinstance(p["one"].value, float)
    assert p["one"].extra == {}
    np.testing.assert_array_equal(p["raw"].value, [0.1, 0.2, 0.3])
    assert p["raw"].extra == {"raw": True}
    assert (p["file"].value, p["file"].extra) == ("data/ior/Au.eta.spd", {"file": True})
    assert p["lum"].value == 1.0 and p["lum"].extra == {"intent": "illuminant"}


def test_spectrum_needs_one_of_value_or_filename(tmp_path):
    e = error(tmp_path, '<bsdf type="diffuse">\n<spectrum name="a"/>\n</bsdf>')
    assert e.message == "<spectrum> needs exactly one of 'value' or 'filename'"


def test_blackbody(tmp_path):
    p = params_of(tmp_path, """
        <blackbody name="a" temperature="6500K"/>
        <blackbody name="b" temperature="5000" scale="2.5"/>
        <blackbody name="c" temperature="3000k"/>""")
    assert p["a"].type == "blackbody"
    np.testing.assert_array_equal(p["a"].value, [6500.0, 1.0])
    np.testing.assert_array_equal(p["b"].value, [5000.0, 2.5])
    np.testing.assert_array_equal(p["c"].value, [3000.0, 1.0])


def test_point_and_vector(tmp_path):
    p = params_of(tmp_path, """
        <point name="a" x="1" z="3"/>
        <point name="b" value="1, 2, 3"/>
        <vector name="c" x="-1" y="0.5" z="2"/>
        <vector name="d" value="7"/>""")
    assert p["a"].type == "point" and p["c"].type == "vector"
    np.testing.assert_array_equal(p["a"].value, [1, 0, 3])
    np.testing.assert_array_equal(p["b"].value, [1, 2, 3])
    np.testing.assert_array_equal(p["c"].value, [-1, 0.5, 2])
    np.testing.assert_array_equal(p["d"].value, [7, 7, 7])
    e = error(tmp_path, '<bsdf type="diffuse">\n<point name="a" x="1" value="1 2 3"/>\n</bsdf>')
    assert e.message == "<point>: give either 'value' or x/y/z, not both"


def test_duplicate_property_is_an_error(tmp_path):
    e = error(tmp_path, '<bsdf type="diffuse">\n<float name="a" value="1"/>\n'
                        '<rgb name="a" value="1"/>\n</bsdf>')
    f = tmp_path / "scene.xml"
    assert str(e) == f"{f}:5:1: duplicate property 'a' (first at {f}:4:1)"
    # a nested object with the same name as a property also clashes
    e = error(tmp_path, '<bsdf type="diffuse">\n<rgb name="reflectance" value="1"/>\n'
                        '<texture type="bitmap" name="reflectance"/>\n</bsdf>')
    assert e.message.startswith("duplicate property 'reflectance'") and e.loc.line == 5


# -------------------------------------------------------------- transforms
def tf(tmp_path: Path, ops: str, name: str = "toWorld") -> np.ndarray:
    s = read(tmp_path, f'<shape type="sphere">\n<transform name="{name}">\n{ops}\n</transform>\n</shape>')
    p = s.nodes[0].params[name]
    assert p.type == "matrix" and p.value.shape == (4, 4) and p.value.dtype == np.float64
    return p.value


def apply(m: np.ndarray, pt) -> np.ndarray:
    return (m @ np.append(np.asarray(pt, dtype=np.float64), 1.0))[:3]


def test_transform_composition_order(tmp_path):
    tr = tf(tmp_path, '<translate x="1"/>\n<rotate z="1" angle="90"/>')
    rt = tf(tmp_path, '<rotate z="1" angle="90"/>\n<translate x="1"/>')
    # the first listed operation is applied first to the object
    np.testing.assert_allclose(apply(tr, [1, 0, 0]), [0, 2, 0], atol=1e-12)
    np.testing.assert_allclose(apply(rt, [1, 0, 0]), [1, 1, 0], atol=1e-12)
    np.testing.assert_allclose(
        tr, transforms.rotate(90, [0, 0, 1]) @ transforms.translate(1, 0, 0), atol=0)
    assert not np.allclose(tr, rt)


def test_translate_rotate_scale_forms(tmp_path):
    np.testing.assert_array_equal(tf(tmp_path, '<translate y="2" z="-1"/>'), transforms.translate(0, 2, -1))
    np.testing.assert_array_equal(tf(tmp_path, '<translate value="1 2 3"/>'), transforms.translate(1, 2, 3))
    np.testing.assert_array_equal(tf(tmp_path, '<scale value="2"/>'), transforms.scale(2, 2, 2))
    np.testing.assert_array_equal(tf(tmp_path, '<scale value="1, 2 3"/>'), transforms.scale(1, 2, 3))
    np.testing.assert_array_equal(tf(tmp_path, '<scale x="-1"/>'), transforms.scale(-1, 1, 1))
    # the axis is normalised
    np.testing.assert_allclose(tf(tmp_path, '<rotate y="5" angle="30"/>'), transforms.rotate(30, [0, 1, 0]))
    np.testing.assert_array_equal(tf(tmp_path, ""), np.eye(4))
    np.testing.assert_array_equal(tf(tmp_path, '<translate x="1"/>', name="to_world"),
                                  transforms.translate(1, 0, 0))


def test_rotate_zero_axis_is_a_located_error(tmp_path):
    e = error(tmp_path, '<shape type="sphere">\n<transform name="toWorld">\n'
                        '<rotate angle="30"/>\n</transform>\n</shape>')
    assert e.message == "<rotate>: rotation axis has zero length" and e.loc.line == 5


def test_matrix_is_row_major(tmp_path):
    m = tf(tmp_path, '<matrix value="1 2 3 4 5 6 7 8 9 10 11 12 0 0 0 1"/>')
    np.testing.assert_array_equal(m, [[1, 2, 3, 4], [5, 6, 7, 8], [9, 10, 11, 12], [0, 0, 0, 1]])
    m3 = tf(tmp_path, '<matrix value="1 2 3 4 5 6 7 8 9"/>')
    np.testing.assert_array_equal(m3, [[1, 2, 3, 0], [4, 5, 6, 0], [7, 8, 9, 0], [0, 0, 0, 1]])
    e = error(tmp_path, '<shape type="sphere">\n<transform name="toWorld">\n'
                        '<matrix value="1 2 3"/>\n</transform>\n</shape>')
    assert e.message == "<matrix>: need 16 (or 9) numbers, got 3" and e.loc.line == 5


def test_lookat_equals_transforms_look_at(tmp_path):
    m = tf(tmp_path, '<lookat origin="0, 0, 5" target="0 0 0" up="0, 1, 0"/>')
    np.testing.assert_array_equal(m, transforms.look_at_to_world([0, 0, 5], [0, 0, 0], [0, 1, 0]))
    m2 = tf(tmp_path, '<lookAt origin="1, 2, 3" target="4, 5, 7"/>')
    np.testing.assert_array_equal(m2, transforms.look_at_to_world([1, 2, 3], [4, 5, 7], [0, 0, 0]))
    # scale then lookat: the mirror acts first
    m3 = tf(tmp_path, '<scale x="-1"/>\n<lookat origin="0, 0, 5" target="0 0 0" up="0, 1, 0"/>')
    np.testing.assert_array_equal(
        m3, transforms.look_at_to_world([0, 0, 5], [0, 0, 0], [0, 1, 0]) @ transforms.scale(-1, 1, 1))
    e = error(tmp_path, '<sensor type="perspective">\n<transform name="toWorld">\n'
                        '<lookat origin="1 1 1" target="1 1 1"/>\n</transform>\n</sensor>')
    assert e.message == "<lookat>: look-at eye and target coincide" and e.loc.line == 5


def test_unknown_transform_child(tmp_path):
    e = error(tmp_path, '<shape type="sphere">\n<transform name="toWorld">\n'
                        '<shear x="1"/>\n</transform>\n</shape>')
    assert e.message == "unknown transform element <shear>" and e.loc.line == 5


def test_animation_keeps_first_keyframe_with_warning(tmp_path):
    s = read(tmp_path, """<shape type="sphere">
<animation name="toWorld">
  <transform time="0"><translate x="1"/></transform>
  <transform time="1"><translate x="2"/></transform>
</animation>
</shape>""")
    n = s.nodes[0]
    p = n.params["toWorld"]
    assert p.type == "matrix"
    np.testing.assert_array_equal(p.value, transforms.translate(1, 0, 0))
    assert p.extra == {"keyframes": 2, "time": 0.0}
    f = tmp_path / "scene.xml"
    assert n.extra["warnings"] == [
        f"{f}:4:1: animated transform 'toWorld': only the first keyframe is kept"]


# ----------------------------------------------------- substitution, include
def test_substitution_with_defaults_and_defines(tmp_path):
    body = """<default name="spp" value="16"/>
<default name="res" value="256"/>
<default name="resx" value="512"/>
<sampler type="$stype">
  <integer name="sampleCount" value="$spp"/>
  <string name="s" value="w$res-$resx/$res"/>
</sampler>"""
    s = read(tmp_path, body, defines={"stype": "independent"})
    n = s.nodes[0]
    assert n.type == "independent"
    assert n.params["sampleCount"].value == 16
    assert n.params["s"].value == "w256-512/256"
    s = read(tmp_path, '<default name="res" value="256"/>\n'
                       '<film type="hdrfilm"><string name="f" value="out_$res_2.exr"/></film>')
    assert s.nodes[0].params["f"].value == "out_256_2.exr"
    s = read(tmp_path, body, defines={"stype": "sobol", "spp": "64"})
    assert s.nodes[0].type == "sobol" and s.nodes[0].params["sampleCount"].value == 64


def test_first_default_wins(tmp_path):
    s = read(tmp_path, '<default name="a" value="1"/>\n<default name="a" value="2"/>\n'
                       '<integrator type="path"><integer name="d" value="$a"/></integrator>')
    assert s.nodes[0].params["d"].value == 1


def test_undefined_parameter_is_a_located_error(tmp_path):
    e = error(tmp_path, '<integrator type="path">\n<integer name="maxDepth" value="$depth"/>\n</integrator>')
    assert e.message == "undefined parameter $depth (no <default> and not defined by the caller)"
    assert e.loc.line == 4


def test_dollar_escape_in_v3_only(tmp_path):
    s = read(tmp_path, r'<integrator type="path"><string name="s" value="\$x"/></integrator>',
             version="3.0.0")
    assert s.nodes[0].params["s"].value == "$x"
    s = read(tmp_path, r'<integrator type="path"><string name="s" value="\$x"/></integrator>',
             defines={"x": "1"})
    assert s.nodes[0].params["s"].value == "\\1"


def test_include_relative_to_including_file_in_mitsuba3(tmp_path):
    """Mitsuba 3.7+ (src/core/parser.cpp TagType::Include) looks in the including file's folder first."""
    (tmp_path / "parts" / "deep").mkdir(parents=True)
    (tmp_path / "parts" / "mats.xml").write_text(
        '<scene version="3.0.0">\n'
        '  <bsdf type="diffuse" id="white"/>\n'
        '  <include filename="deep/more.xml"/>\n'
        "</scene>\n")
    (tmp_path / "parts" / "deep" / "more.xml").write_text(
        '<scene version="3.0.0">\n<bsdf type="conductor" id="metal"/>\n</scene>\n')
    main = write(tmp_path, '<integrator type="path"/>\n<include filename="parts/mats.xml"/>\n'
                           '<shape type="sphere"><ref id="metal"/></shape>', version="3.0.0")
    s = read_mitsuba(main)
    assert [(n.kind, n.id) for n in s.nodes] == [
        ("integrator", None), ("material", "white"), ("material", "metal"), ("shape", None)]
    assert s.files == [main, tmp_path / "parts" / "mats.xml", tmp_path / "parts" / "deep" / "more.xml"]
    assert s.nodes[1].loc == Loc(str(tmp_path / "parts" / "mats.xml"), 2, 0)
    assert s.nodes[2].loc == Loc(str(tmp_path / "parts" / "deep" / "more.xml"), 2, 0)
    assert s.nodes[3].children == {"bsdf": "metal"}


def test_nested_include_resolved_from_the_main_scene_folder(tmp_path):
    """Both renderers resolve a nested include with their global file resolver, which holds the main scene's
    folder (Mitsuba 0.6 src/librender/scenehandler.cpp EInclude; Mitsuba 3 src/core/xml.cpp TagType::Include,
    and parser.cpp after the including file's folder): mitsuba-data's participating_media tests include
    "include/preamble.xml" from include/test-scene-base.xml."""
    (tmp_path / "include").mkdir()
    for version in ("0.6.0", "3.0.0"):
        (tmp_path / "include" / "base.xml").write_text(
            f'<scene version="{version}">\n  <include filename="include/preamble.xml"/>\n'
            '  <integrator type="$integrator"/>\n</scene>\n')
        (tmp_path / "include" / "preamble.xml").write_text(
            f'<scene version="{version}">\n  <default name="integrator" value="volpath"/>\n</scene>\n')
        main = write(tmp_path, '<include filename="include/base.xml"/>', version=version)
        s = read_mitsuba(main)
        assert [(n.kind, n.type) for n in s.nodes] == [("integrator", "volpath")]
        assert s.files == [main, tmp_path / "include" / "base.xml", tmp_path / "include" / "preamble.xml"]
    # Mitsuba 0.6 never looks in the including file's folder
    (tmp_path / "include" / "base.xml").write_text(
        '<scene version="0.6.0">\n  <include filename="preamble.xml"/>\n</scene>\n')
    e = error(tmp_path, '<include filename="include/base.xml"/>')
    assert str(e) == (f"{tmp_path / 'include' / 'base.xml'}:2:1: included file not found: "
                      f"{tmp_path / 'preamble.xml'}")
    # <path> folders come first, the latest first
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "preamble.xml").write_text(
        '<scene version="0.6.0">\n  <default name="integrator" value="bdpt"/>\n</scene>\n')
    s = read(tmp_path, '<path value="lib"/>\n<include filename="include/base.xml"/>\n'
                       '<integrator type="$integrator"/>')
    assert [(n.kind, n.type) for n in s.nodes] == [("integrator", "bdpt")]


def test_include_outside_the_scene_folder_needs_allow_outside_assets(tmp_path):
    """An include, like an asset, must lie inside the scene's folder unless outside assets are allowed."""
    import transpiler
    from transpiler.errors import ConversionError

    (tmp_path / "common").mkdir()
    (tmp_path / "common" / "lights.xml").write_text(
        '<scene version="3.0.0">\n  <emitter type="constant"/>\n</scene>\n')
    main = write(tmp_path / "scene", '<path value="../common"/>\n<include filename="lights.xml"/>',
                 version="3.0.0")
    with pytest.raises(ConversionError) as ei:
        transpiler.load(main)
    assert str(ei.value) == (f"{main}:4:1: included file '{tmp_path / 'scene' / '../common/lights.xml'}' lies "
                             f"outside the scene's folder {tmp_path / 'scene'} (use --allow-outside-assets to "
                             "accept it)")
    scene = transpiler.load(main, allow_outside_assets=True)
    assert [light["type"] for light in scene.tree["lights"]] == ["constant"]


def test_include_errors(tmp_path):
    f = tmp_path / "scene.xml"
    e = error(tmp_path, '<include filename="missing.xml"/>')
    assert str(e) == f"{f}:3:1: included file not found: {tmp_path / 'missing.xml'}"
    # a cycle
    (tmp_path / "a.xml").write_text('<scene version="0.6.0">\n<include filename="scene.xml"/>\n</scene>\n')
    e = error(tmp_path, '<include filename="a.xml"/>')
    assert e.message == "include cycle: scene.xml is already being read"
    assert e.loc == Loc(str(tmp_path / "a.xml"), 2, 0)
    # not a scene
    (tmp_path / "obj.xml").write_text('<bsdf type="diffuse"/>\n')
    e = error(tmp_path, '<include filename="obj.xml"/>')
    assert e.message == "root element must be <scene>, found <bsdf>"
    # malformed included file: located in that file
    (tmp_path / "bad.xml").write_text('<scene version="0.6.0">\n<bsdf type="x">\n</scene>\n')
    e = error(tmp_path, '<include filename="bad.xml"/>')
    assert e.loc.file == str(tmp_path / "bad.xml") and e.loc.line == 3


def test_include_depth_limit(tmp_path):
    def chain(n: int) -> Path:
        d = tmp_path / f"chain{n}"
        d.mkdir()
        for i in range(n):
            (d / f"f{i}.xml").write_text(
                f'<scene version="0.6.0">\n<include filename="f{i + 1}.xml"/>\n</scene>\n')
        (d / f"f{n}.xml").write_text('<scene version="0.6.0">\n<integrator type="path"/>\n</scene>\n')
        return d / "f0.xml"

    s = read_mitsuba(chain(15))  # 15 nested includes are allowed
    assert [n.kind for n in s.nodes] == ["integrator"] and len(s.files) == 16
    with pytest.raises(ParseError) as ei:
        read_mitsuba(chain(16))
    assert ei.value.message == "include depth exceeds 15 (including f16.xml)"
    assert ei.value.loc == Loc(str(tmp_path / "chain16" / "f15.xml"), 2, 0)


# ------------------------------------------------------------ ids and refs
def test_refs_named_and_unnamed(tmp_path):
    s = read(tmp_path, """<texture type="checkerboard" id="checks"/>
<bsdf type="diffuse" id="base"/>
<bsdf type="diffuse" id="d">
  <ref name="reflectance" id="checks"/>
</bsdf>
<bsdf type="twosided" id="ts">
  <ref id="base"/>
</bsdf>""")
    d = s.nodes[2]
    r = d.params["reflectance"]
    assert (r.type, r.value, r.loc.line) == ("ref", "checks", 6)
    ts = s.nodes[3]
    assert list(ts.params) == ["@bsdf0"]
    assert (ts.params["@bsdf0"].type, ts.params["@bsdf0"].value) == ("ref", "base")


def test_forward_ref_resolved_and_unknown_ref_is_an_error(tmp_path):
    s = read(tmp_path, """<bsdf type="twosided" id="ts">
  <ref id="later"/>
  <bsdf type="diffuse"/>
</bsdf>
<shape type="sphere"><ref id="ts"/><ref id="later2"/></shape>
<bsdf type="conductor" id="later"/>
<texture type="bitmap" id="later2"/>""")
    ts = s.nodes[0]
    assert list(ts.params) == ["@bsdf0", "@bsdf1"]
    assert ts.params["@bsdf0"].value == "later" and ts.params["@bsdf1"].type == "node"
    sh = s.nodes[1]
    assert sh.children == {"bsdf": "ts"}
    assert (sh.params["@texture0"].type, sh.params["@texture0"].value) == ("ref", "later2")
    e = error(tmp_path, '<bsdf type="twosided">\n  <ref id="nowhere"/>\n</bsdf>')
    assert str(e) == f"{tmp_path / 'scene.xml'}:4:1: reference to unknown id 'nowhere'"


def test_self_reference_is_an_error(tmp_path):
    e = error(tmp_path, '<bsdf type="twosided" id="a">\n<ref id="a"/>\n</bsdf>')
    assert e.message == "reference cycle: 'a' refers to itself" and e.loc.line == 4


def test_duplicate_id_is_an_error(tmp_path):
    e = error(tmp_path, '<bsdf type="diffuse" id="m"/>\n<shape type="sphere">\n'
                        '<bsdf type="diffuse" id="m"/>\n</shape>')
    f = tmp_path / "scene.xml"
    assert str(e) == f"{f}:5:1: duplicate id 'm' (first defined at {f}:3:1)"


def test_alias_and_null(tmp_path):
    s = read(tmp_path, """<bsdf type="diffuse" id="a"/>
<alias id="a" as="b"/>
<null id="nothing"/>
<shape type="sphere"><ref id="b"/><ref id="nothing"/></shape>""")
    assert [n.kind for n in s.nodes] == ["material", "shape"]
    assert s.nodes[1].children == {"bsdf": "a"} and s.nodes[1].params == {}
    assert "nothing" not in s.extra["ids"]
    assert s.extra["aliases"] == {"b": "a"}
    e = error(tmp_path, '<alias id="zz" as="b"/>')
    assert e.message == "<alias>: unknown id 'zz'"
    e = error(tmp_path, '<bsdf type="diffuse" id="a"/>\n<bsdf type="diffuse" id="b"/>\n<alias id="a" as="b"/>')
    assert e.message == "<alias>: id 'b' is already defined"


# ------------------------------------------------------------- structure
def test_sensor_film_sampler_rfilter_flattening(tmp_path):
    s = read(tmp_path, """<medium type="homogeneous" id="fog"/>
<sensor type="perspective" id="cam">
  <float name="fov" value="45"/>
  <sampler type="sobol"><integer name="sampleCount" value="64"/></sampler>
  <film type="ldrfilm">
    <integer name="width" value="640"/>
    <rfilter type="tent"/>
  </film>
  <ref id="fog"/>
</sensor>
<integrator type="path"/>""")
    assert [(n.kind, n.type) for n in s.nodes] == [
        ("medium", "homogeneous"), ("camera", "perspective"), ("sampler", "sobol"),
        ("film", "ldrfilm"), ("filter", "tent"), ("integrator", "path")]
    cam, smp, film, filt = s.nodes[1:5]
    assert list(cam.params) == ["fov"]
    assert cam.children == {"exterior": "fog"}
    assert smp.extra == {"parent": "camera"} and smp.params["sampleCount"].value == 64
    assert film.extra == {"parent": "camera"} and list(film.params) == ["width"]
    assert filt.extra == {"parent": "film"} and filt.loc.line == 9


def test_sensor_nested_medium_is_exterior(tmp_path):
    s = read(tmp_path, '<sensor type="perspective">\n<medium type="homogeneous"/>\n'
                       '<film type="hdrfilm"/>\n</sensor>')
    cam = s.nodes[0]
    assert isinstance(cam.children["exterior"], Node)
    assert cam.children["exterior"].kind == "medium"
    assert [n.kind for n in s.nodes] == ["camera", "film"]


def test_sensor_with_two_films_is_an_error(tmp_path):
    e = error(tmp_path, '<sensor type="perspective">\n<film type="hdrfilm"/>\n<film type="hdrfilm"/>\n</sensor>')
    assert e.message.startswith("<sensor> has more than one <film>") and e.loc.line == 5


def test_shape_children(tmp_path):
    s = read(tmp_path, """<bsdf type="diffuse" id="white"/>
<medium type="homogeneous" id="smoke"/>
<shape type="obj" id="a">
  <string name="filename" value="a.obj"/>
  <ref id="white"/>
  <ref name="exterior" id="smoke"/>
  <medium type="homogeneous" name="interior">
    <phase type="hg"><float name="g" value="0.7"/></phase>
  </medium>
</shape>
<shape type="rectangle">
  <bsdf type="twosided"><bsdf type="diffuse"/></bsdf>
  <emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter>
  <subsurface type="dipole"/>
</shape>
<shape type="ply"><ref name="bsdf" id="white"/></shape>""")
    a, b, c = s.nodes[2:]
    assert list(a.params) == ["filename"]
    assert a.children["bsdf"] == "white"
    assert a.children["exterior"] == "smoke"
    inner = a.children["interior"]
    assert (inner.kind, inner.type) == ("medium", "homogeneous")
    ph = inner.params["@phase0"]
    assert ph.type == "node" and ph.value.kind == "phase" and ph.value.params["g"].value == 0.7
    assert set(b.children) == {"bsdf", "emitter", "subsurface"}
    assert b.children["bsdf"].type == "twosided"
    assert b.children["bsdf"].params["@bsdf0"].value.type == "diffuse"
    em = b.children["emitter"]
    assert em.kind == "light" and em.type == "area"
    np.testing.assert_array_equal(em.params["radiance"].value, [17, 12, 4])
    assert b.children["subsurface"].kind == "subsurface"
    assert b.params == {}
    assert c.children == {"bsdf": "white"}
    # nested objects do not appear at the top level
    assert [n.kind for n in s.nodes] == ["material", "medium", "shape", "shape", "shape"]


def test_shape_with_two_bsdfs_is_an_error(tmp_path):
    e = error(tmp_path, '<bsdf type="diffuse" id="w"/>\n<shape type="sphere">\n<ref id="w"/>\n'
                        '<bsdf type="diffuse"/>\n</shape>')
    assert e.message.startswith("<shape> has more than one bsdf") and e.loc.line == 6


def test_shape_nested_sensor_is_hoisted(tmp_path):
    s = read(tmp_path, """<shape type="disk">
  <sensor type="irradiancemeter"><film type="mfilm"/></sensor>
</shape>""")
    assert [(n.kind, n.extra.get("parent")) for n in s.nodes] == [
        ("shape", None), ("camera", "shape"), ("film", "camera")]
    assert s.nodes[0].children["sensor"] is s.nodes[1]


def test_nested_bsdf_keys(tmp_path):
    s = read(tmp_path, """<bsdf type="blendbsdf" id="blend">
  <float name="weight" value="0.3"/>
  <bsdf type="diffuse"/>
  <texture type="checkerboard"/>
  <bsdf type="roughconductor"/>
  <texture type="bitmap" name="alpha"/>
</bsdf>
<bsdf type="twosided" id="two">
  <bsdf type="diffuse" id="front"/>
  <bsdf type="conductor"/>
</bsdf>
<bsdf type="mixturebsdf">
  <string name="weights" value=".5 .3"/>
  <ref id="front"/>
  <bsdf type="difftrans"/>
</bsdf>""")
    blend, two, mix = s.nodes
    assert list(blend.params) == ["weight", "@bsdf0", "@texture0", "@bsdf1", "alpha"]
    assert blend.params["@bsdf0"].value.type == "diffuse"
    assert blend.params["@bsdf1"].value.type == "roughconductor"
    assert blend.params["@texture0"].value.kind == "texture"
    assert blend.params["alpha"].value.type == "bitmap"
    assert [p.value.type for p in two.params.values()] == ["diffuse", "conductor"]
    assert list(two.params) == ["@bsdf0", "@bsdf1"]
    assert two.params["@bsdf0"].value.id == "front"
    assert s.extra["ids"]["front"] is two.params["@bsdf0"].value
    assert [(k, p.type) for k, p in mix.params.items()] == [
        ("weights", "string"), ("@bsdf0", "ref"), ("@bsdf1", "node")]


def test_shapegroup_and_instance(tmp_path):
    s = read(tmp_path, """<bsdf type="diffuse" id="m"/>
<shape type="shapegroup" id="tree">
  <shape type="obj"><string name="filename" value="trunk.obj"/><ref id="m"/></shape>
  <shape type="obj" id="leaves"><string name="filename" value="leaves.obj"/></shape>
</shape>
<shape type="instance" id="tree1">
  <ref id="tree"/>
  <transform name="toWorld"><translate x="5"/></transform>
</shape>""")
    assert [(n.kind, n.type, n.id) for n in s.nodes] == [
        ("material", "diffuse", "m"), ("shape", "obj", None), ("shape", "obj", "leaves"),
        ("instance", "instance", "tree1")]
    assert s.nodes[1].extra["object"] == "tree" and s.nodes[2].extra["object"] == "tree"
    assert s.nodes[1].children == {"bsdf": "m"}
    inst = s.nodes[3]
    assert inst.children == {"object": "tree"}
    np.testing.assert_array_equal(inst.params["toWorld"].value, transforms.translate(5, 0, 0))
    assert s.extra["objects"] == ["tree"]
    assert "object" not in s.nodes[0].extra


def test_instance_errors(tmp_path):
    e = error(tmp_path, '<shape type="instance">\n</shape>')
    assert e.message == "an instance shape needs a reference to a shapegroup" and e.loc.line == 3
    e = error(tmp_path, '<shape type="shapegroup" id="g"><shape type="sphere"/></shape>\n'
                        '<shape type="sphere">\n<ref id="g"/>\n</shape>')
    assert e.message == "shapegroup 'g' can only be referenced by an instance shape"
    e = error(tmp_path, '<shape type="shapegroup" id="g">\n<bsdf type="diffuse"/>\n</shape>')
    assert e.message == "a shapegroup may contain only shapes" and e.loc.line == 4


# ---------------------------------------------------------- performance
def test_large_file_is_linear(tmp_path):
    parts = ['<scene version="0.6.0">']
    parts += [f'<bsdf type="diffuse" id="m{i}"><rgb name="reflectance" value="0.5"/></bsdf>'
              for i in range(100)]
    parts += [f'<shape type="obj" id="s{i}"><string name="filename" value="meshes/m{i}.obj"/>'
              f'<transform name="toWorld"><matrix value="1 0 0 {i} 0 1 0 0 0 0 1 0 0 0 0 1"/>'
              f'</transform><ref id="m{i % 100}"/></shape>' for i in range(30000)]
    parts.append("</scene>")
    p = tmp_path / "big.xml"
    p.write_text("\n".join(parts))
    t = time.perf_counter()
    s = read_mitsuba(p)
    elapsed = time.perf_counter() - t
    assert len(s.nodes) == 30100
    assert s.nodes[-1].children == {"bsdf": "m99"}
    assert s.nodes[-1].params["toWorld"].value[0, 3] == 29999.0
    assert elapsed < 20.0, elapsed


# ---------------------------------------------------------------- corpus
def corpus_files() -> list[Path]:
    dirs = [SHARED / "corpus" / "lahagemann__pbr_scene_converter" / "test_files" / "mitsuba",
            SHARED / "corpus" / "mitsuba-renderer__mitsuba" / "data" / "tests"]
    return sorted(p for d in dirs if d.is_dir() for p in d.glob("*.xml"))


@pytest.mark.parametrize("path", corpus_files() or [None], ids=lambda p: p.name if p else "absent")
def test_corpus_files_read(path):
    if path is None:
        pytest.skip("../shared/corpus is absent")
    s = read_mitsuba(path)
    assert s.format == "mitsuba-0.6" and s.extra["version"] == "0.5.0"
    assert s.files == [path]
    assert s.nodes
    for n in s.nodes:
        assert n.loc is not None and n.loc.file == str(path) and n.loc.line > 0
        assert n.kind in ("camera", "film", "sampler", "filter", "integrator", "material",
                          "texture", "medium", "light", "shape", "instance", "phase")


def test_corpus_cornell_box():
    path = SHARED / "corpus" / "lahagemann__pbr_scene_converter" / "test_files" / "mitsuba" / "cornell-box.xml"
    if not path.is_file():
        pytest.skip("corpus not present")
    s = read_mitsuba(path)
    assert [n.kind for n in s.nodes] == (
        ["integrator", "camera", "sampler", "film", "filter"] + ["material"] * 8 + ["shape"] * 8)
    integ, cam, smp, film, filt = s.nodes[:5]
    assert integ.params["maxDepth"].value == 65 and integ.params["strictNormals"].value is True
    assert cam.type == "perspective" and cam.params["fov"].value == 19.5
    np.testing.assert_array_equal(cam.params["toWorld"].value,
                                  [[-1, 0, 0, 0], [0, 1, 0, 1], [0, 0, -1, 6.8], [0, 0, 0, 1]])
    assert (smp.type, smp.params["sampleCount"].value) == ("sobol", 64)
    assert (film.type, film.params["width"].value, film.params["gamma"].value) == ("ldrfilm", 1024, 2.2)
    assert filt.type == "tent" and filt.params == {}
    left = s.nodes[5]
    assert (left.type, left.id) == ("twosided", "LeftWall")
    np.testing.assert_array_equal(left.params["@bsdf0"].value.params["reflectance"].value, [0.63, 0.065, 0.05])
    light = s.nodes[-1]
    assert light.type == "rectangle" and light.children["bsdf"] == "Light"
    np.testing.assert_array_equal(light.children["emitter"].params["radiance"].value, [17, 12, 4])
    assert [n.children["bsdf"] for n in s.nodes[13:]] == [
        "Floor", "Ceiling", "BackWall", "RightWall", "LeftWall", "ShortBox", "TallBox", "Light"]


def test_corpus_test_bidir_2_media():
    path = SHARED / "corpus" / "mitsuba-renderer__mitsuba" / "data" / "tests" / "test_bidir_2.xml"
    if not path.is_file():
        pytest.skip("corpus not present")
    s = read_mitsuba(path)
    assert [(n.kind, n.type) for n in s.nodes] == [
        ("medium", "homogeneous"), ("shape", "disk"), ("camera", "irradiancemeter"),
        ("shape", "disk"), ("shape", "disk")]
    assert s.nodes[3].children == {"exterior": "medium"}
    assert s.nodes[4].children["exterior"] == "medium"
    assert s.nodes[0].params["sigmaA"].value == 1.0

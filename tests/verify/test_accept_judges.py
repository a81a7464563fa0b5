"""The judges of tests/verify/test_acceptance.py (transpiler/verify/accept.py) are right: each accepts a file its
renderer reads and refuses one it does not, with the renderer's own message; and the limits of pyluxcore's
ParseLXS that the LuxRender judge works around are shown on minimal LuxRender 1.x files."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from lxml import etree

from transpiler.verify import accept as acc
from transpiler.verify.mitsuba06_schema import validate_file, validate_tree

# Runs the real renderers on each judge's files: left out of the quick run (CONTRIBUTING.md).
pytestmark = pytest.mark.slow

HAVE_PBRT = shutil.which("pbrt") is not None
HAVE_PBRT3 = shutil.which("pbrt3") is not None
NO_PBRT = "pbrt-v4 (`pbrt`) is not on PATH: bash ../shared/renderers/install.sh"
NO_PBRT3 = "pbrt-v3 (`pbrt3`) is not on PATH: bash ../shared/renderers/install.sh"

PBRT_SCENE = """\
LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
Sampler "halton" "integer pixelsamples" [ 1024 ]
Film "{film}" "integer xresolution" [ 64 ] "integer yresolution" [ 48 ] {extra}
WorldBegin
LightSource "point" "rgb I" [ 5 5 5 ] "point{p3}from" [ 0 0 3 ]
Material "{material}"
Shape "sphere" "float radius" [ 1 ]
{tail}"""


def _pbrt(tmp_path: Path, v4: bool, **kw) -> Path:
    text = PBRT_SCENE.format(film="rgb" if v4 else "image", extra=kw.get("extra", ""), p3=" " if not v4 else "3 ",
                             material=kw.get("material", "diffuse" if v4 else "matte"),
                             tail=kw.get("tail", "" if v4 else "WorldEnd\n"))
    path = tmp_path / "s.pbrt"
    path.write_text(text)
    return path


@pytest.mark.skipif(not HAVE_PBRT, reason=NO_PBRT)
def test_pbrt_v4_judge_accepts_a_good_file_and_quotes_pbrt_on_a_bad_one(tmp_path):
    good = acc.accept("pbrt-v4", _pbrt(tmp_path, True), tmp_path / "j")
    assert good.accepted is True and good.message == ""
    bad = acc.accept("pbrt-v4", _pbrt(tmp_path, True, material="plastic"), tmp_path / "j")
    assert bad.accepted is False and "plastic" in bad.message  # pbrt-v4 has no plastic
    unused = acc.accept("pbrt-v4", _pbrt(tmp_path, True, extra='"float shutteropen" [ 0 ]'), tmp_path / "j")
    assert unused.accepted is False and unused.message == 'Error: s.pbrt:4:72: "shutteropen": unused parameter.'


def test_a_pbrt_error_line_counts_even_when_pbrt_goes_on(tmp_path):
    """pbrt prints some errors as `Error:` lines and still renders (pbrt-v3 src/core/error.cpp Error, pbrt-v4
    src/pbrt/util/error.cpp Error): a stand-in pbrt that does so, writing its image and exiting 0, is refused."""
    fake = tmp_path / "fakepbrt"
    fake.write_text('#!/bin/sh\nwhile [ "$1" != "--outfile" ]; do shift; done\ntouch "$2"\n'
                    'echo "s.pbrt:3:1: Error: something the renderer recovers from" >&2\nexit 0\n')
    fake.chmod(0o755)
    scene = tmp_path / "s.pbrt"
    scene.write_text("WorldBegin\n")
    got = acc.accept("pbrt-v4", scene, tmp_path / "j", pbrt=str(fake))
    assert got.accepted is False and got.message == "s.pbrt:3:1: Error: something the renderer recovers from"
    fake.write_text('#!/bin/sh\nkill -SEGV $$\n')
    got = acc.accept("pbrt-v3", scene, tmp_path / "j", pbrt3=str(fake))
    assert got.accepted is False and got.message == "killed by signal 11"


@pytest.mark.skipif(not HAVE_PBRT3, reason=NO_PBRT3)
def test_pbrt_v3_judge_counts_an_error_line_though_pbrt3_exits_0(tmp_path):
    good = acc.accept("pbrt-v3", _pbrt(tmp_path, False), tmp_path / "j")
    assert good.accepted is True, good.message
    scene = _pbrt(tmp_path, False, material='matte" "texture Kd" "nosuchtex')
    proc = subprocess.run(["pbrt3", "--quiet", "--outfile", str(tmp_path / "x.exr"), str(scene)],
                          capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0 and "Error" in proc.stderr  # pbrt-v3 itself calls this a success
    bad = acc.accept("pbrt-v3", scene, tmp_path / "j")
    assert bad.accepted is False and bad.message == (
        's.pbrt:8:6: Error: Couldn\'t find spectrum texture named "nosuchtex" for parameter "Kd"')


def test_pbrt_v3_patch_keeps_the_file_but_its_crop_and_sample_counts():
    text = ('Sampler "stratified" "integer xsamples" [ 4 ] "integer ysamples" 4\n'
            'Film "image" "integer xresolution" [ 400 ] "float cropwindow" [ 0.2 0.8 0 1 ]\nWorldBegin\n')
    patched, res = acc.patch_pbrt_v3_for_acceptance(text)
    assert res == (400, 720)  # pbrt-v3's default yresolution, src/core/film.cpp
    assert patched == ('Sampler "stratified" "integer xsamples" [ 1 ] "integer ysamples" [ 1 ]\n'
                       'Film "image" "integer xresolution" [ 400 ] \nWorldBegin\n')


def test_staging_never_writes_through_a_link_into_the_original(tmp_path):
    src = tmp_path / "scene"
    (src / "sub").mkdir(parents=True)
    (src / "sub" / "geo.lxo").write_text("original")
    (src / "sub" / "mesh.ply").write_text("ply")
    (src / "main.lxs").write_text("main")
    stage = tmp_path / "stage"
    stage.mkdir()
    acc.stage_files(src, stage, {"main.lxs": "new main", "sub/geo.lxo": "new geo"})
    assert (src / "sub" / "geo.lxo").read_text() == "original" and (src / "main.lxs").read_text() == "main"
    assert (stage / "sub" / "geo.lxo").read_text() == "new geo" and not (stage / "sub").is_symlink()
    assert (stage / "sub" / "mesh.ply").is_symlink() and (stage / "sub" / "mesh.ply").read_text() == "ply"
    with pytest.raises(ValueError):
        acc.stage_files(src, stage, {"../evil": "x"})


# -- Mitsuba 0.6: the structure of its XML schema ---------------------------------------------------------

def _m06(body: str) -> list[str]:
    root = etree.fromstring(f'<scene version="0.6.0">{body}</scene>'.encode())
    return validate_tree(root, "t.xml")


def test_mitsuba06_schema_accepts_what_mitsuba_06_reads():
    assert _m06("""
      <integrator type="path"><integer name="maxDepth" value="-1"/></integrator>
      <sensor type="perspective"><float name="fov" value="39.3"/>
        <transform name="toWorld"><lookat origin="0, 1, 3.8" target="0, 1, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sampleCount" value="$spp"/></sampler>
        <film type="hdrfilm"><rfilter type="gaussian"/></film></sensor>
      <bsdf type="diffuse" id="w"><srgb name="reflectance" value="#bcbcbc"/></bsdf>
      <shape type="sphere"><point name="center" x="0" y="1e-3" z="-.5"/><ref id="w"/>
        <emitter type="area"><blackbody name="radiance" temperature="6500K" scale="2"/></emitter></shape>
      <shape type="obj"><string name="filename" value="a.obj"/><boolean name="faceNormals" value="true"/>
        <transform name="toWorld"><scale value="2"/><rotate y="1" angle="90"/><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></transform>
        <bsdf type="dielectric"><float name="intIOR" value="INF"/></bsdf></shape>""") == []


@pytest.mark.parametrize("body, problem", [
    ('<shape type="sphere"><point name="center" value="0, 1, 0"/></shape>', "<point> has no attribute 'value'"),
    ('<shape type="sphere"><point name="center" value="0, 1, 0"/></shape>', "<point> lacks its required attribute 'x'"),
    ('<bsdf type="diffuse"><float name="a" value="1.5f"/></bsdf>', "value='1.5f' is not an xsd:double"),
    ('<integrator type="path"><integer name="d" value="2.0"/></integrator>', "is not an xsd:integer"),
    ('<bsdf type="diffuse"><boolean name="b" value="True"/></bsdf>', "is not an xsd:boolean"),
    ('<bsdf><rgb name="r" value="1 1 1"/></bsdf>', "<bsdf> lacks its required attribute 'type'"),
    ('<sensor type="perspective"><emitter type="point"/></sensor>', "<emitter> is not allowed inside <sensor>"),
    ('<bsdf type="diffuse"><ref id="t" foo="1"/></bsdf>', "<ref> has no attribute 'foo'"),
    ('<texture type="bitmap">text</texture>', "<texture> holds text"),
    ('<film type="hdrfilm"/>', "<film> is not allowed inside <scene>"),
])
def test_mitsuba06_schema_refuses_what_mitsuba_06_refuses(body, problem):
    problems = _m06(body)
    assert any(problem in p for p in problems), problems
    assert all(p.startswith("t.xml:1: ") for p in problems)


def test_mitsuba06_schema_follows_includes_from_the_main_folder(tmp_path):
    (tmp_path / "inc").mkdir()
    (tmp_path / "main.xml").write_text('<scene version="0.6.0"><include filename="inc/a.xml"/></scene>')
    (tmp_path / "inc" / "a.xml").write_text('<scene version="0.6.0"><include filename="inc/b.xml"/></scene>')
    (tmp_path / "inc" / "b.xml").write_text('<scene version="0.6.0"><shape type="sphere" bad="1"/></scene>')
    problems = validate_file(tmp_path / "main.xml")
    assert len(problems) == 1 and problems[0].endswith("b.xml:1: <shape> has no attribute 'bad'")


# -- LuxRender 1.x through pyluxcore's ParseLXS ----------------------------------------------------------

HEAD = """LookAt 0 1 3.8 0 1 0 0 1 0
Camera "perspective" "float fov" [39]
Film "fleximage" "integer xresolution" [32] "integer yresolution" [24]
WorldBegin
MakeNamedMaterial "white" "string type" ["matte"] "color Kd" [0.7 0.7 0.7]
LightSource "point" "color L" [1 1 1] "point from" [0 1.5 0]
"""
TRI = 'Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 0 1 1 0 1 1 0 -1]\n'
#: Valid LuxRender 1.x (each shape in its own attribute block with its named material, as LuxBlend writes),
#: which ParseLXS refuses at the second block (acc.PARSELXS_GRAPHICS_STATE_BUG).
PARSELXS_NAMED_MATERIAL_BUG = HEAD + ('AttributeBegin\nNamedMaterial "white"\n' + TRI + 'AttributeEnd\n') * 2 + "WorldEnd\n"
PARSELXS_SPHERE = HEAD + 'AttributeBegin\nNamedMaterial "white"\nShape "sphere" "float radius" [0.5]\nAttributeEnd\nWorldEnd\n'
PARSELXS_SKY = HEAD + 'LightSource "sky" "float turbidity" [2.2]\n' + TRI + "WorldEnd\n"
PARSELXS_DOTS = HEAD.replace("WorldBegin\n", 'WorldBegin\nTexture "d" "color" "dots" "string mapping" ["uv"]\n') \
    + 'AttributeBegin\nMaterial "matte" "texture Kd" ["d"]\n' + TRI + "AttributeEnd\nWorldEnd\n"
#: Valid LuxRender 1.x, a medium inside one shape and none in another, which ParseLXS refuses.
PARSELXS_VOLUME_BUG = HEAD + ('MakeNamedVolume "fog" "homogeneous" "color sigma_a" [0.1 0.1 0.1] '
                              '"color sigma_s" [0.1 0.1 0.1]\n'
                              'AttributeBegin\nInterior "fog"\nMaterial "matte"\n' + TRI + 'AttributeEnd\n'
                              'AttributeBegin\nMaterial "matte"\n' + TRI + 'AttributeEnd\nWorldEnd\n')

PARSE_ONLY = textwrap.dedent("""
    import os, sys, pyluxcore
    pyluxcore.Init(lambda m: None)
    c, s = pyluxcore.Properties(), pyluxcore.Properties()
    try:
        pyluxcore.ParseLXS(sys.argv[1], c, s)
        sys.stderr.write("parsed; camera properties: %d\\n" % len(s.GetAllNames("scene.camera.")))
    except Exception as e:
        sys.stderr.write("refused: %s\\n" % e)
    sys.stderr.flush()
    os._exit(0)
""")


def _parselxs(path: Path) -> str:
    proc = subprocess.run([sys.executable, "-c", PARSE_ONLY, str(path)], capture_output=True, text=True,
                          timeout=120, cwd=path.parent)
    return proc.stderr.strip().splitlines()[-1]


needs_luxcore = pytest.mark.skipif(acc.unavailable("luxrender") is not None, reason="pyluxcore is not installed")


@needs_luxcore
def test_parselxs_refuses_named_materials_in_attribute_blocks_which_the_judge_inlines(tmp_path):
    path = tmp_path / "a.lxs"
    path.write_text(PARSELXS_NAMED_MATERIAL_BUG)
    assert _parselxs(path) == (f"refused: Exception during parsing (file '{path}', line: 11): "
                               f"{acc.PARSELXS_GRAPHICS_STATE_BUG}")  # the second block's shape
    got = acc.accept("luxrender", path, tmp_path / "j")
    assert got.accepted is True and "2 NamedMaterial inlined" in got.message


@needs_luxcore
def test_parselxs_gives_no_camera_for_a_plain_lookat_and_camera(tmp_path):
    path = tmp_path / "c.lxs"
    path.write_text(HEAD + TRI + "WorldEnd\n")
    assert _parselxs(path) == "parsed; camera properties: 0"
    got = acc.accept("luxrender", path, tmp_path / "j")
    assert got.accepted is True and "default camera stood in" in got.message


@needs_luxcore
@pytest.mark.parametrize("text, refusal, note", [
    (PARSELXS_SPHERE, "Missing shape in object definition", "1 sphere shape removed"),
    (PARSELXS_SKY, "Unknown light type: sky", "1 sky->sky2 replaced"),
    (PARSELXS_DOTS, "Unknown 2D texture coordinate mapping type: uvmapping3d", "1 dots->constant replaced")])
def test_parselxs_limits_on_shapes_and_lights_the_judge_works_around(text, refusal, note, tmp_path):
    path = tmp_path / "s.lxs"
    path.write_text(text)
    (tmp_path / "w").mkdir()
    as_is = acc._accept_in_worker("luxrender", path, tmp_path / "w", 120)  # ParseLXS on the file as it is
    assert as_is[0] is False and refusal in as_is[1]
    got = acc.accept("luxrender", path, tmp_path / "j")
    assert got.accepted is True and note in got.message


@needs_luxcore
def test_parselxs_loses_volumes_across_attribute_blocks(tmp_path):
    path = tmp_path / "v.lxs"
    path.write_text(PARSELXS_VOLUME_BUG)
    assert _parselxs(path).startswith("refused: Exception during parsing") and \
        _parselxs(path).endswith(acc.PARSELXS_VOLUME_BUG)
    got = acc.accept("luxrender", path, tmp_path / "j")
    assert got.accepted is False and acc.PARSELXS_VOLUME_BUG in got.message


@needs_luxcore
def test_luxrender_judge_refuses_what_parselxs_refuses_for_real(tmp_path):
    path = tmp_path / "bad.lxs"
    path.write_text(HEAD + 'NamedMaterial "nosuch"\n' + TRI + "WorldEnd\n")
    got = acc.accept("luxrender", path, tmp_path / "j")
    assert got.accepted is False and "Named material 'nosuch' unknown" in got.message


@pytest.mark.skipif(acc.unavailable("mitsuba-3") is not None, reason="mitsuba is not installed")
def test_mitsuba3_judge_quotes_mitsuba(tmp_path):
    good = tmp_path / "g.xml"
    good.write_text('<scene version="3.0.0"><integrator type="path"/><shape type="sphere"/>'
                    '<emitter type="constant"/><sensor type="perspective"/></scene>')
    assert acc.accept("mitsuba-3", good, tmp_path / "j").accepted is True
    bad = tmp_path / "b.xml"
    bad.write_text('<scene version="3.0.0"><bsdf type="nosuchbsdf"/></scene>')
    got = acc.accept("mitsuba-3", bad, tmp_path / "j")
    assert got.accepted is False and "nosuchbsdf" in got.message
    no_integrator = tmp_path / "n.xml"  # mitsuba loads it, but cannot render it
    no_integrator.write_text('<scene version="3.0.0"><shape type="sphere"/><sensor type="perspective"/></scene>')
    got = acc.accept("mitsuba-3", no_integrator, tmp_path / "j")
    assert got.accepted is False and "No integrator specified" in got.message


def test_a_judge_not_here_is_not_faked(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    got = acc.accept("pbrt-v3", tmp_path / "x.pbrt", tmp_path / "j")
    assert got.accepted is None and "pbrt3" in got.message
    assert acc.accept("pbrt-v4", tmp_path / "x.pbrt", tmp_path / "j", pbrt=os.devnull + "x").accepted is None

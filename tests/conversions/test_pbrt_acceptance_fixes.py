"""pbrt-v3 and pbrt-v4 accept what we write: each refusal the acceptance matrix found, reproduced on a small scene
written here (or a corpus scene, skipped when ../shared is absent), with the value written, the report entry, and
the renderer's own verdict (`transpiler.verify.accept`, skipped when `pbrt` / `pbrt3` is not on PATH)."""
from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import pytest

from conftest import CORPUS, need_corpus

import transpiler
from transpiler.verify.accept import accept, unavailable


def convert(tmp_path: Path, name: str, text: str, to: str, *, from_format: str | None = None,
            **files: str) -> tuple[str, list[dict]]:
    """Write `text` (and `files`) under tmp_path/src, convert it to `to`; the output text and the report entries."""
    src = tmp_path / "src"
    src.mkdir(exist_ok=True)
    for fname, body in files.items():
        (src / fname.replace("__", ".")).write_text(body)
    path = src / name
    path.write_text(text)
    out, report = transpiler.convert(path, tmp_path / f"out-{to}", to, from_format=from_format)
    return Path(out).read_text(), [asdict(e) for e in report.entries]


def convert_corpus(tmp_path: Path, rel: str, to: str) -> tuple[Path, str, list[dict]]:
    """Convert a corpus scene (skipped when the corpus is absent); the output path, text and report entries."""
    need_corpus()
    src = CORPUS / rel
    if not src.exists():
        pytest.skip(f"{rel} is not in the corpus")
    out, report = transpiler.convert(src, tmp_path / f"out-{to}", to, allow_outside_assets=True)
    return Path(out), Path(out).read_text(), [asdict(e) for e in report.entries]


def accepted(fmt: str, path: Path, tmp_path: Path) -> None:
    """Assert that the target renderer accepts `path` (skip when it is not installed)."""
    why = unavailable(fmt)
    if why:
        pytest.skip(why)
    verdict = accept(fmt, path, tmp_path / f"judge-{fmt}")
    assert verdict.accepted, verdict.message


def entries(report: list[dict], **match: str) -> list[dict]:
    """Report entries whose fields contain the given substrings."""
    return [e for e in report if all(v in str(e.get(k, "")) for k, v in match.items())]


# -- 1. pbrt-v4 refuses a shutter that does not open ----------------------------------------------------------------

MITSUBA3_INSTANT = """<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <emitter type="point"><point name="position" x="0" y="0" z="4"/></emitter>
  <shape type="sphere"><bsdf type="diffuse"/></shape>
</scene>
"""


def test_mitsuba3_instant_shutter_is_pbrt4_default_interval(tmp_path):
    """Mitsuba 3's shutter 0..0 (an instant) is no pbrt-v4 shutter: both times are left out (pbrt-v4's 0..1),
    iso 100 keeps the exposure, exact (the scene has no motion), and pbrt-v4 accepts it."""
    text, report = convert(tmp_path, "scene.xml", MITSUBA3_INSTANT, "pbrt-v4")
    assert "shutteropen" not in text and "shutterclose" not in text
    assert '"float iso" [ 100 ]' in text
    assert entries(report, param="shutter_open", status="converted", converter="pbrt_v4.core.shutter_open_to_pbrt4")
    assert not entries(report, param="exposure_scale", status="approximated")
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


def test_instant_shutter_at_a_later_time_is_reported(tmp_path):
    """A shutter open and closed at t = 0.5 (LuxCore cornell-anim) becomes pbrt-v4's 0..1, reported."""
    scene = MITSUBA3_INSTANT.replace('<float name="fov" value="45"/>',
                                     '<float name="fov" value="45"/><float name="shutter_open" value="0.5"/>'
                                     '<float name="shutter_close" value="0.5"/>')
    text, report = convert(tmp_path, "scene.xml", scene, "pbrt-v4")
    assert "shutteropen" not in text and "shutterclose" not in text
    hits = entries(report, param="shutter_open", status="approximated")
    assert hits and "t = 0.5" in hits[0]["reason"] and "scene.cpp" in hits[0]["reason"]
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


def test_reversed_shutter_is_written_ordered(tmp_path):
    """pbrt-v4 refuses close < open before its camera would swap them (scene.cpp): the times are written ordered."""
    scene = MITSUBA3_INSTANT.replace('<float name="fov" value="45"/>',
                                     '<float name="fov" value="45"/><float name="shutter_open" value="0.75"/>'
                                     '<float name="shutter_close" value="0.25"/>')
    text, _ = convert(tmp_path, "scene.xml", scene, "pbrt-v4")
    assert '"float shutteropen" [ 0.25 ] "float shutterclose" [ 0.75 ]' in text
    assert '"float iso" [ 200 ]' in text  # exposure 1 over an interval of 0.5
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


def test_corpus_cornell_anim_is_accepted_by_pbrt4(tmp_path):
    out, text, _ = convert_corpus(tmp_path, "LuxCoreRender__LuxCore/scenes/cornell/cornell-anim.cfg", "pbrt-v4")
    assert "shutterclose" not in text
    accepted("pbrt-v4", out, tmp_path)


# -- 2-4. float and spectrum textures: every texture defined with the type its use needs -----------------------------

LUX_TEXTURES = """LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [45]
Film "fleximage" "integer xresolution" [16] "integer yresolution" [16]
WorldBegin
LightSource "point" "color L" [10 10 10] "point from" [0 0 4]
Texture "index-glass" "float" "constant" "float value" [1.5]
Texture "bump-map" "float" "checkerboard" "integer dimension" [2] "float tex1" [1] "float tex2" [0]
Texture "bump-scale" "float" "constant" "float value" [0.05]
Texture "bump" "float" "scale" "texture tex1" ["bump-map"] "texture tex2" ["bump-scale"]
Texture "cube gen" "float" "checkerboard" "integer dimension" [3] "float tex1" [0.85] "float tex2" [0.18]
Material "matte" "color Kd" [0.5 0.5 0.5] "texture bumpmap" ["bump"]
Shape "sphere" "float radius" [1]
WorldEnd
"""


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_lux_float_textures_stay_float(tmp_path, target):
    """A Lux float constant nothing references (a glass index folded into the material) keeps its type: pbrt-v4
    refuses `"rgb value" [1.5 1.5 1.5]` in a spectrum texture ("RGB parameter "value" has > 1 component"); a float
    scale's operands are float textures and numbers (pbrt-v3 "Couldn't find float texture", pbrt-v4 `"tex": unused
    parameter` for an "rgb tex")."""
    text, _ = convert(tmp_path, "scene.lxs", LUX_TEXTURES, target, from_format="luxrender")
    assert 'Texture "index-glass" "float" "constant" "float value" [ 1.5 ]' in text
    assert 'Texture "bump-map" "float" "checkerboard"' in text
    assert "rgb tex" not in text and '"spectrum" "constant" "rgb value" [ 1.5' not in text
    if target == "pbrt-v4":
        assert '"float tex1" [ 0.85 ] "float tex2" [ 0.18 ]' in text
        assert 'Texture "bump" "float" "scale" "texture tex" "bump-map" "float scale" [ 0.05 ]' in text
    else:
        assert 'Texture "bump" "float" "scale" "texture tex1" "bump-map" "float tex2" [ 0.05 ]' in text
    assert text.index('Texture "bump-map"') < text.index('Texture "bump"') < text.index('"texture bumpmap" "bump"'
                                                                                       if target == "pbrt-v3" else
                                                                                       '"texture displacement" "bump"')
    accepted(target, tmp_path / f"out-{target}" / "scene.pbrt", tmp_path)


LUXCORE_BUMP_CFG = 'scene.file = "scene.scn"\nfilm.width = 16\nfilm.height = 16\n'
LUXCORE_BUMP_SCN = """scene.camera.lookat.orig = 0 -5 0
scene.camera.lookat.target = 0 0 0
scene.camera.up = 0 0 1
scene.textures.bumpmap.type = checkerboard2d
scene.textures.bumpmap.texture1 = 1
scene.textures.bumpmap.texture2 = 0
scene.textures.scaled_bumpmap.type = scale
scene.textures.scaled_bumpmap.texture1 = 0.25 0.5 0.75
scene.textures.scaled_bumpmap.texture2 = bumpmap
scene.materials.red.type = matte
scene.materials.red.kd = 0.8 0 0
scene.materials.red.bumptex = scaled_bumpmap
scene.objects.ball.material = red
scene.objects.ball.ply = ball.ply
scene.lights.l.type = point
scene.lights.l.position = 0 -4 0
"""


def _ply_triangle() -> str:
    return ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 0 1\n3 0 1 2\n")


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_luxcore_bump_scale_is_a_float_texture(tmp_path, target):
    """LuxCore's untyped scale under a bump map is a float texture whose operands are float: the checkerboard it
    scales is defined as float before it, and a coloured factor becomes its mean, reported."""
    text, report = convert(tmp_path, "scene.cfg", LUXCORE_BUMP_CFG, target, scene__scn=LUXCORE_BUMP_SCN,
                           ball__ply=_ply_triangle())
    factor = "tex" if target == "pbrt-v4" else "tex1"
    assert f'Texture "scaled_bumpmap" "float" "scale" "float {factor}" [ 0.5 ]' in text
    assert text.index('Texture "bumpmap" "float" "checkerboard"') < text.index('Texture "scaled_bumpmap"')
    hits = entries(report, stage="export", element="scaled_bumpmap", status="approximated")
    assert hits and "mean 0.5" in hits[0]["reason"]
    accepted(target, tmp_path / f"out-{target}" / "scene.pbrt", tmp_path)


@pytest.mark.parametrize("rel", ["LuxRender__TestSuite/mandatory/fullcornell-path.lxs",
                                 "LuxRender__TestSuite/dispersion/dispersion-erpt.lxs",
                                 "LuxCoreRender__LuxCore/scenes/bump/bump-add.cfg",
                                 "LuxCoreRender__LuxCore/scenes/twosided/twosided.cfg",
                                 "LuxRender__TestSuite/allmaterials_08/allmaterials_08.lxs"])
@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_corpus_textures_are_accepted(tmp_path, rel, target):
    out, _, _ = convert_corpus(tmp_path, rel, target)
    accepted(target, out, tmp_path)


# -- 5. pbrt-v4's fbm, wrinkled and windy are float textures only ---------------------------------------------------

LUXCORE_FBM_SCN = """scene.camera.lookat.orig = 0 -5 0
scene.camera.lookat.target = 0 0 0
scene.camera.up = 0 0 1
scene.textures.noise.type = fbm
scene.textures.noise.octaves = 4
scene.textures.noise.omega = 0.5
scene.textures.bright.type = scale
scene.textures.bright.texture1 = 20
scene.textures.bright.texture2 = noise
scene.materials.red.type = matte
scene.materials.red.kd = noise
scene.materials.white.type = matte
scene.materials.white.kd = bright
scene.objects.ball.material = red
scene.objects.ball.ply = ball.ply
scene.objects.ball2.material = white
scene.objects.ball2.ply = ball.ply
scene.lights.l.type = point
scene.lights.l.position = 0 -4 0
"""


def test_fbm_used_as_a_colour_is_a_spectrum_scale_of_the_float_fbm(tmp_path):
    """pbrt-v4 refuses `Texture "x" "spectrum" "fbm"` ("fbm: spectrum texture type unknown"): the fbm is written as
    float and a spectrum scale of white by it stands for the colour; the scale's factor 20 (> 1, which pbrt-v4
    refuses in a spectrum texture) is a helper scale of white by 20; both exact."""
    text, report = convert(tmp_path, "scene.cfg", LUXCORE_BUMP_CFG, "pbrt-v4", scene__scn=LUXCORE_FBM_SCN,
                           ball__ply=_ply_triangle())
    assert 'Texture "noise" "float" "fbm" "integer octaves" [ 4 ] "float roughness" [ 0.5 ]' in text
    assert 'Texture "noise-spectrum" "spectrum" "scale" "rgb tex" [ 1.0 1.0 1.0 ] "texture scale" "noise"' in text
    assert 'Texture "bright-tex" "spectrum" "scale" "rgb tex" [ 1.0 1.0 1.0 ] "float scale" [ 20 ]' in text
    assert 'Texture "bright" "spectrum" "scale" "texture tex" "bright-tex" "texture scale" "noise"' in text
    assert '"texture reflectance" "noise-spectrum"' in text
    assert '"spectrum" "fbm"' not in text
    assert entries(report, element="noise", status="converted", converter="fallbacks.textures.float_texture_as_spectrum")
    assert entries(report, param="value", status="converted", converter="pbrt_v4.materials.texture_operand_to_pbrt4")
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("rel", ["LuxCoreRender__LuxCore/scenes/displacement/displacement.cfg",
                                 "LuxCoreRender__LuxCore/scenes/media/vol-hetero.cfg"])
def test_corpus_fbm_is_accepted_by_pbrt4(tmp_path, rel):
    out, text, _ = convert_corpus(tmp_path, rel, "pbrt-v4")
    assert '"spectrum" "fbm"' not in text
    accepted("pbrt-v4", out, tmp_path)


# -- 6. pbrt-v4's mix cannot hold an interface ----------------------------------------------------------------------

MITSUBA3_NULL_BLEND = MITSUBA3_INSTANT.replace('<shape type="sphere"><bsdf type="diffuse"/></shape>', """
  <bsdf type="null" id="hole"/>
  <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.8, 0, 0"/></bsdf>
  <bsdf type="blendbsdf" id="half"><float name="weight" value="0.25"/><ref id="hole"/><ref id="red"/></bsdf>
  <bsdf type="blendbsdf" id="ghost"><float name="weight" value="0.5"/><ref id="hole"/><ref id="hole"/></bsdf>
  <shape type="sphere"><ref id="half"/></shape>
  <shape type="sphere"><point name="center" x="2" y="0" z="0"/><ref id="ghost"/></shape>""")


def test_blend_with_a_null_is_a_mix_with_a_passthrough_dielectric(tmp_path):
    """pbrt-v4: `an "interface" material cannot be used as an element of the "mix" material`. One null operand
    becomes a smooth dielectric of eta 1; a blend of two nulls is an interface; each reported approximated."""
    text, report = convert(tmp_path, "scene.xml", MITSUBA3_NULL_BLEND, "pbrt-v4")
    assert 'MakeNamedMaterial "_half.passthrough" "string type" "dielectric" "float eta" [ 1 ]' in text
    assert '"string materials" [ "_half.passthrough" "red" ] "float amount" [ 0.25 ]' in text
    assert 'MakeNamedMaterial "ghost" "string type" "interface"' in text
    hits = entries(report, element="half", status="approximated", converter="fallbacks.materials.blend_null_operand")
    assert hits and "eta 1" in hits[0]["reason"]
    assert entries(report, element="ghost", status="approximated", converter="fallbacks.materials.blend_null_operand")
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


@pytest.mark.parametrize("rel", ["LuxCoreRender__LuxCore/scenes/media/vol-test-mix.cfg",
                                 "LuxCoreRender__LuxCore/scenes/simple-mat/simple-mat.cfg",
                                 "LuxCoreRender__LuxCore/scenes/bigmonkey/bigmonkey-vol.cfg"])
def test_corpus_null_mixes_are_accepted_by_pbrt4(tmp_path, rel):
    out, _, _ = convert_corpus(tmp_path, rel, "pbrt-v4")
    accepted("pbrt-v4", out, tmp_path)


# -- 7. a sample count is one number ---------------------------------------------------------------------------------

@pytest.mark.parametrize("haltspp,want,why", [("0 0", 1, "outside the domain of sample_count"), ("16 0", 16, None),
                                              ("16 64", 16, "light-path limit of 64")])
def test_luxcore_two_value_haltspp_is_one_sample_count(tmp_path, haltspp, want, why):
    """LuxCore's `batch.haltspp = a b` (eye- and light-path limits, filmparse.cpp) is one canonical sample count, the
    eye-path one (pbrt-v4: `Expected 1 values for parameter "pixelsamples"` when a list got through); a lost
    light-path limit is reported, and so is 0 (no limit) clamped to one sample (canonical.domains.yaml)."""
    cfg = LUXCORE_BUMP_CFG + f"batch.haltspp = {haltspp}\nsampler.type = SOBOL\n"
    text, report = convert(tmp_path, "scene.cfg", cfg, "pbrt-v4", scene__scn=LUXCORE_FBM_SCN, ball__ply=_ply_triangle())
    assert f'Sampler "sobol" "integer pixelsamples" [ {want} ]' in text
    hits = entries(report, param="batch.haltspp", status="approximated", converter="luxcore.values.haltspp")
    assert (hits[0]["reason"] if hits else None) is None if why is None else why in hits[0]["reason"]
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


def test_a_list_where_one_number_belongs_is_a_located_error(tmp_path):
    """Every scalar slot gets its count checked on import: three numbers for a pbrt integer are refused, located."""
    scene = 'Sampler "halton" "integer pixelsamples" [ 4 4 4 ]\nCamera "perspective"\nWorldBegin\nWorldEnd\n'
    with pytest.raises(transpiler.TranspileError, match=r"scene.pbrt:1:.*pixelsamples.*expected 1 integer value, got 3"):
        convert(tmp_path, "scene.pbrt", scene, "pbrt-v4", from_format="pbrt-v3")


@pytest.mark.parametrize("rel", ["LuxCoreRender__LuxCore/scenes/randomizedmapping/cube.cfg",
                                 "LuxCoreRender__LuxCore/scenes/resizepolicy/render.cfg"])
def test_corpus_haltspp_pairs_are_accepted_by_pbrt4(tmp_path, rel):
    out, text, _ = convert_corpus(tmp_path, rel, "pbrt-v4")
    assert '"integer pixelsamples" [ 1 ]' in text
    accepted("pbrt-v4", out, tmp_path)


# -- 8. a 2D mapping pbrt lacks is plain uv ---------------------------------------------------------------------------

LUXCORE_RANDMAP_SCN = LUXCORE_FBM_SCN.replace("""scene.textures.noise.type = fbm
scene.textures.noise.octaves = 4
scene.textures.noise.omega = 0.5
""", """scene.textures.noise.type = checkerboard2d
scene.textures.noise.texture1 = 0.2
scene.textures.noise.texture2 = 0.8
scene.textures.noise.mapping.type = uvrandommapping2d
scene.textures.noise.mapping.uvscale = 2 2
scene.textures.noise.mapping.uvdelta = 0 0.2
""")


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_luxcore_random_mapping_is_plain_uv(tmp_path, target):
    """pbrt-v3 `2D texture mapping "uvrandommapping2d" unknown`, pbrt-v4 then `"vdelta": unused parameter`: the
    mapping is written as uv, reported, and uv reads every parameter written."""
    text, report = convert(tmp_path, "scene.cfg", LUXCORE_BUMP_CFG, target, scene__scn=LUXCORE_RANDMAP_SCN,
                           ball__ply=_ply_triangle())
    assert '"string mapping" "uv" "float uscale" [ 2 ] "float vscale" [ 2 ] "float udelta" [ 0 ] "float vdelta" [ 0.4 ]' \
        in text  # LuxCore's checks and pbrt's are both one uv unit wide (luxcore.values.checker_scale, common.values.half)
    assert "uvrandommapping2d" not in text
    hits = entries(report, stage="export", param="mapping", status="approximated", converter="common.texture.mapping2d_to_pbrt")
    assert hits and "uvrandommapping2d" in hits[0]["reason"]
    accepted(target, tmp_path / f"out-{target}" / "scene.pbrt", tmp_path)


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_corpus_randmap_is_accepted(tmp_path, target):
    out, _, _ = convert_corpus(tmp_path, "LuxCoreRender__LuxCore/scenes/randomizedtiling/randmap.cfg", target)
    accepted(target, out, tmp_path)


# -- 9. pbrt-v3 crashes on a mix with a none material ----------------------------------------------------------------

PBRT3_NONE_MIX = """LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 45 ]
Film "image" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]
WorldBegin
LightSource "point" "rgb I" [ 10 10 10 ] "point from" [ 0 0 4 ]
MakeNamedMaterial "hole" "string type" "none"
MakeNamedMaterial "red" "string type" "matte" "rgb Kd" [ 0.8 0 0 ]
MakeNamedMaterial "cutout" "string type" "mix" "string namedmaterial1" "red" "string namedmaterial2" "hole" "rgb amount" [ 0.75 0.75 0.75 ]
NamedMaterial "cutout"
Shape "sphere" "float radius" 1
WorldEnd
"""


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_pbrt3_mix_with_none_is_written_with_a_passthrough_glass(tmp_path, target):
    """pbrt-v3 is killed by signal 11 on `mix` of a `none` material (mixmat.cpp calls the null material api.cpp made
    of it; bisected from LuxCore simple-mat.cfg), pbrt-v4 refuses it: the none becomes a smooth eta-1 glass."""
    text, report = convert(tmp_path, "scene.pbrt", PBRT3_NONE_MIX, target, from_format="pbrt-v3")
    glass = "glass" if target == "pbrt-v3" else "dielectric"
    assert f'MakeNamedMaterial "_cutout.passthrough" "string type" "{glass}" "float eta" [ 1 ]' in text
    if target == "pbrt-v3":
        assert '"string namedmaterial1" "red" "string namedmaterial2" "_cutout.passthrough"' in text
    else:
        assert '"string materials" [ "_cutout.passthrough" "red" ] "float amount" [ 0.75 ]' in text
    hits = entries(report, element="cutout", status="approximated", converter="fallbacks.materials.blend_null_operand")
    assert hits and "eta 1" in hits[0]["reason"]
    accepted(target, tmp_path / f"out-{target}" / "scene.pbrt", tmp_path)


def test_corpus_simple_mat_is_accepted_by_pbrt3(tmp_path):
    out, _, _ = convert_corpus(tmp_path, "LuxCoreRender__LuxCore/scenes/simple-mat/simple-mat.cfg", "pbrt-v3")
    accepted("pbrt-v3", out, tmp_path)


# -- 10a. the camera's medium is defined before WorldBegin -----------------------------------------------------------

PBRT4_CAMERA_IN_FOG = """LookAt 0 0 5  0 0 0  0 1 0
MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [ 0.01 0.01 0.01 ] "rgb sigma_s" [ 0.05 0.05 0.05 ]
MediumInterface "" "fog"
Camera "perspective" "float fov" [ 45 ]
Film "rgb" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]
WorldBegin
LightSource "point" "rgb I" [ 10 10 10 ] "point3 from" [ 0 0 4 ]
AttributeBegin
Translate 1 2 3
MakeNamedMedium "smoke" "string type" "homogeneous" "rgb sigma_a" [ 0.5 0.5 0.5 ] "rgb sigma_s" [ 0.1 0.1 0.1 ]
AttributeEnd
Material "diffuse"
MediumInterface "smoke" "fog"
Shape "sphere" "float radius" 1
"""


def test_pbrt4_camera_medium_is_written_before_world_begin(tmp_path):
    """pbrt-v4 looks the camera's medium up at WorldBegin (scene.cpp SetOptions: `fog: medium is not defined` when
    it is defined in the world block): it is written after the Camera, from an identity CTM; other media stay in
    the world block; the round trip reads back the same media."""
    text, _ = convert(tmp_path, "scene.pbrt", PBRT4_CAMERA_IN_FOG, "pbrt-v4", from_format="pbrt-v4")
    head, world = text.split("WorldBegin")
    assert 'MediumInterface "fog" "fog"\nCamera "perspective"' in head
    assert head.index("Camera") < head.index('Identity\nMakeNamedMedium "fog" "string type" "homogeneous"')
    assert 'MakeNamedMedium "fog"' not in world and 'MakeNamedMedium "smoke"' in world
    out = tmp_path / "out-pbrt-v4" / "scene.pbrt"
    accepted("pbrt-v4", out, tmp_path)
    again = transpiler.load(out)
    first = transpiler.load(tmp_path / "src" / "scene.pbrt")
    assert again.tree["camera"]["exterior"] == "fog"
    for mid in ("fog", "smoke"):
        assert again.tree["media"][mid]["params"] == first.tree["media"][mid]["params"]


# -- 10b. no instance of an object that is not written ---------------------------------------------------------------

MITSUBA3_SDF_GROUP = MITSUBA3_INSTANT.replace('<shape type="sphere"><bsdf type="diffuse"/></shape>', """
  <shape type="shapegroup" id="sdfgrid_group">
    <shape type="sdfgrid"><string name="filename" value="grid.vol"/></shape>
  </shape>
  <shape type="shapegroup" id="balls"><shape type="sphere"><float name="radius" value="0.5"/></shape></shape>
  <shape type="instance"><ref id="sdfgrid_group"/></shape>
  <shape type="instance"><ref id="balls"/><transform name="to_world"><translate x="1"/></transform></shape>
  <shape type="sphere"/>""")


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_instance_of_a_group_of_dropped_shapes_is_left_out(tmp_path, target):
    """A Mitsuba 3 shapegroup whose only shape (an sdfgrid) is dropped is no object in the output, so its instance
    is left out (pbrt-v3 `Unable to find instance named "sdfgrid_group"`, pbrt-v4 `object instance not defined`),
    reported; the other group and its instance stay."""
    text, report = convert(tmp_path, "scene.xml", MITSUBA3_SDF_GROUP, target)
    assert "sdfgrid_group" not in text
    assert 'ObjectBegin "balls"' in text and 'ObjectInstance "balls"' in text
    hits = entries(report, stage="export", element="instance", status="dropped")
    assert len(hits) == 1 and "'sdfgrid_group' has no shape" in hits[0]["reason"]
    accepted(target, tmp_path / f"out-{target}" / "scene.pbrt", tmp_path)


# -- 10c. a pbrt-v4 file without an Integrator renders with volpath, maxdepth 5 --------------------------------------

PBRT4_NO_INTEGRATOR = """LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 45 ]
Film "rgb" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]
WorldBegin
LightSource "point" "rgb I" [ 10 10 10 ] "point3 from" [ 0 0 4 ]
Material "diffuse"
Shape "sphere" "float radius" 1
"""


def test_pbrt4_default_integrator_is_stated_on_import(tmp_path):
    """pbrt-v4's default integrator (scene.cpp: volpath; integrators.cpp: maxdepth 5) is imported, reported, so that
    a target gets one: Mitsuba 3 refuses a scene without (`No integrator specified!`), and gets volpath with
    max_depth 6 (its depth counts path vertices)."""
    src = tmp_path / "scene.pbrt"
    src.write_text(PBRT4_NO_INTEGRATOR)
    scene = transpiler.load(src, "pbrt-v4")
    assert scene.tree["integrator"]["type"] == "volpath"
    assert scene.tree["integrator"]["params"]["max_bounces"] == 5
    hits = [e for e in scene.report.entries if e.element.startswith("integrator") and e.reason]
    assert hits and "VolPathIntegrator::Create" in hits[0].reason
    text, _ = convert(tmp_path, "scene.pbrt", PBRT4_NO_INTEGRATOR, "mitsuba-3", from_format="pbrt-v4")
    assert '<integrator type="volpath">\n\t\t<integer name="max_depth" value="6"/>' in text
    text4, _ = convert(tmp_path, "scene.pbrt", PBRT4_NO_INTEGRATOR, "pbrt-v4", from_format="pbrt-v4")
    assert 'Integrator "volpath" "integer maxdepth" [ 5 ]' in text4
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)
    accepted("mitsuba-3", tmp_path / "out-mitsuba-3" / "scene.xml", tmp_path)

"""Conversions that failed or came out wrong, each fixed at its root: the input is written inline (or is a
corpus file, skipped when ../shared is absent) and the test states the exact values and report entries."""
from __future__ import annotations

from pathlib import Path

import pytest

import transpiler
from transpiler.errors import ConversionError
from transpiler.report import Entry

from conftest import CORPUS, need_corpus


def entries(report, param: str | None = None, element: str | None = None, stage: str | None = None) -> list[Entry]:
    """The report entries for one parameter (and element, stage) of a conversion."""
    return [e for e in report.entries if (param is None or e.param == param)
            and (element is None or e.element == element) and (stage is None or e.stage == stage)]


# -- 1. a value with the wrong count ---------------------------------------------------------------
LUXCORE_SCN = """scene.camera.lookat.orig = 0 -5 1
scene.camera.lookat.target = 0 0 0
scene.materials.white.type = matte
scene.materials.white.kd = 0.5 0.5 0.5
scene.objects.box.ply = box.ply
scene.objects.box.material = white
"""


def _luxcore_cfg(tmp_path: Path, haltspp: str) -> Path:
    (tmp_path / "scene.scn").write_text(LUXCORE_SCN)
    cfg = tmp_path / "render.cfg"
    cfg.write_text(f'scene.file = "scene.scn"\nsampler.type = "SOBOL"\nbatch.haltspp = {haltspp}\n')
    return cfg


def test_luxcore_haltspp_written_as_one_count(tmp_path):
    """The whole conversion to Mitsuba 0.6 writes one integer sampleCount."""
    (tmp_path / "box.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                      "property float y\nproperty float z\nelement face 1\n"
                                      "property list uchar int vertex_indices\nend_header\n"
                                      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    cfg = _luxcore_cfg(tmp_path, "0 0")
    path, _ = transpiler.convert(cfg, tmp_path / "out", "mitsuba-0.6")
    assert '<integer name="sampleCount" value="1"/>' in path.read_text()


def test_scalar_slot_with_several_values_is_a_located_error(tmp_path):
    """The importer's count check (engine/importer.py _one_value, merged from the pbrt fixes) refuses several values
    in a one-value slot with the parameter's line, as pbrt-v4 (paramdict.cpp lookupSingle) and LuxCore
    (Property::Get: "Wrong number of values") do."""
    (tmp_path / "scene.scn").write_text(LUXCORE_SCN)
    cfg = tmp_path / "render.cfg"
    cfg.write_text('scene.file = "scene.scn"\nfilm.width = 64 64\n')
    with pytest.raises(ConversionError) as ei:
        transpiler.load(cfg)
    # read first as an argument of the camera's field of view: the native film names it
    assert str(ei.value) == f"{cfg}:2:14: film (film) parameter 'film.width': expected 1 integer value, got 2"


def test_corpus_luxcore_bokeh_and_haltspp(tmp_path):
    """randomizedmapping/cube.cfg: `batch.haltspp = 0 0` and bokeh.scale.x/y, to Mitsuba 0.6."""
    need_corpus()
    cfg = CORPUS / "LuxCoreRender__LuxCore/scenes/randomizedmapping/cube.cfg"
    if not cfg.exists():
        pytest.skip("corpus scene absent")
    path, report = transpiler.convert(cfg, tmp_path / "out", "mitsuba-0.6", allow_outside_assets=True)
    assert '<integer name="sampleCount" value="1"/>' in path.read_text()
    scn = CORPUS / "LuxCoreRender__LuxCore/scenes/randomizedmapping/cube.scn"
    for param, line in (("bokeh.scale.x", 19), ("bokeh.scale.y", 20), ("bokeh.distribution.type", 18)):
        [e] = entries(report, param)
        assert (e.status, e.reason) == ("dropped", "bokeh shapes are not converted")
        assert e.source.startswith(f"{scn}:{line}:")


# -- 3. a Mitsuba bitmap to LuxRender ----------------------------------------------------------------
def _png(path: Path) -> None:
    """A 2x2 8-bit RGB PNG."""
    import numpy as np

    from conftest import write_png8

    write_png8(path, np.array([[[200, 100, 50]] * 2] * 2, dtype=np.uint8))


@pytest.mark.parametrize("version", ["3.0.0", "0.6.0"])
def test_mitsuba_bitmap_to_luxrender_writes_gamma_2_2(tmp_path, version):
    """The canonical gamma "srgb" (Mitsuba's 8-bit decoding) reached Lux's `gamma` and its gain converter
    ("could not convert string to float: 'srgb'"); Lux 1.x decodes by a power law, so it is gamma 2.2, reported."""
    _png(tmp_path / "tex.png")
    f = tmp_path / "scene.xml"
    f.write_text(f'<scene version="{version}">\n'
                 '  <shape type="rectangle">\n'
                 '    <bsdf type="diffuse">\n'
                 '      <texture type="bitmap" name="reflectance">\n'
                 '        <string name="filename" value="tex.png"/>\n'
                 '      </texture>\n'
                 '    </bsdf>\n'
                 '  </shape>\n'
                 '</scene>\n')
    path, report = transpiler.convert(f, tmp_path / "out", "luxrender")
    lxm = (path.parent / "scene-Materials.lxm").read_text()
    assert ('Texture "_texture2" "color" "imagemap"\n    "string filename" ["tex.png"]\n'
            '    "float gamma" [2.2]\n    "float gain" [1]\n') in lxm
    [e] = entries(report, "gamma", stage="export")
    assert (e.element, e.status, e.converter, e.source) == ("texture (bitmap)", "approximated", "luxrender.values.gamma_out",
                                                            f"{f}:4:1")
    assert e.reason == "Lux 1.x decodes image maps by a pure power law; the srgb curve is written as gamma 2.2"
    assert (tmp_path / "out" / "tex.png").is_file()


def test_srgb_bitmap_with_a_scale_to_luxrender(tmp_path):
    """A scaled sRGB image (pbrt-v3 imagemap "scale" 2) gets Lux's gain 2^(1/2.2): Lux computes (gain t)^gamma."""
    _png(tmp_path / "tex.png")
    f = tmp_path / "scene.pbrt"
    f.write_text('WorldBegin\nTexture "t" "spectrum" "imagemap" "string filename" "tex.png" "float scale" 2\n'
                 'Material "matte" "texture Kd" "t"\nShape "sphere"\nWorldEnd\n')
    assert transpiler.load(f).tree["textures"]["t"]["params"]["gamma"] == "srgb"
    path, report = transpiler.convert(f, tmp_path / "out", "luxrender")
    assert '"float gamma" [2.2]\n    "float gain" [1.3703509847201236]\n' in (
        path.parent / "scene-Materials.lxm").read_text()
    [e] = entries(report, "gamma", stage="export")
    assert (e.status, e.converter, e.source) == ("approximated", "luxrender.values.gamma_out", f"{f}:2:1")


def test_lux_imagemap_gamma_round_trip(tmp_path):
    """A Lux imagemap's gamma is a number both ways (luxrender.values.gamma / luxrender.values.gamma_out, exact)."""
    _png(tmp_path / "tex.png")
    f = tmp_path / "scene.lxs"
    f.write_text('WorldBegin\nTexture "t" "color" "imagemap" "string filename" ["tex.png"] "float gamma" [1.8]'
                 ' "float gain" [2]\nMakeNamedMaterial "m" "string type" ["matte"] "texture Kd" ["t"]\n'
                 'NamedMaterial "m"\nShape "sphere"\nWorldEnd\n')
    scene = transpiler.load(f)
    params = scene.tree["textures"]["t"]["params"]
    assert params["gamma"] == 1.8 and params["scale"] == pytest.approx(2 ** 1.8, rel=1e-15)
    [e] = entries(scene.report, "gamma")
    assert (e.status, e.converter, e.source) == ("converted", "luxrender.values.gamma", f"{f}:2:62")
    path, report = transpiler.convert(f, tmp_path / "out", "luxrender")
    assert '"float gamma" [1.8]\n    "float gain" [2' in (path.parent / "scene-Materials.lxm").read_text()


# -- 4. LuxRender harlequin, and references to textures that could not be imported ---------------
HARLEQUIN_LXS = """LookAt 0 -5 1 0 0 0 0 0 1
Camera "perspective" "float fov" [40]
Film "fleximage" "integer xresolution" [32] "integer yresolution" [32]
WorldBegin
Texture "harlequintexture" "color" "harlequin"
Texture "clouds" "color" "blender_clouds"
MakeNamedMaterial "m" "string type" ["matte"] "texture Kd" ["harlequintexture"]
MakeNamedMaterial "n" "string type" ["matte"] "texture Kd" ["clouds"]
MakeNamedMaterial "o" "string type" ["matte"] "texture Kd" ["nowhere"]
AttributeBegin
NamedMaterial "m"
Shape "sphere"
AttributeEnd
AttributeBegin
NamedMaterial "n"
Shape "sphere" "float radius" [0.5]
AttributeEnd
NamedMaterial "o"
Shape "sphere" "float radius" [0.25]
WorldEnd
"""
PALETTE_MEAN = [0.49243951612903225, 0.48559670781893, 0.479483870967742]


def test_lux_harlequin_is_its_palette_mean(tmp_path):
    """Lux's harlequin (a colour per primitive from a 31-colour palette, textures/harlequin.h) imports as the
    constant of the palette's mean, approximated at its line; to Mitsuba 3 that value is written in place."""
    f = tmp_path / "scene.lxs"
    f.write_text(HARLEQUIN_LXS)
    scene = transpiler.load(f)
    tex = scene.tree["textures"]["harlequintexture"]
    assert (tex["type"], tex["params"]) == ("constant", {"value": {"rgb": PALETTE_MEAN}})
    [e] = entries(scene.report, element="texture 'harlequintexture' (harlequin)")
    assert (e.status, e.source) == ("approximated", f"{f}:5:1")
    assert e.reason == ("Lux's harlequin gives each primitive a colour of a 31-colour palette (textures/harlequin.h); "
                        "the palette's mean colour instead")
    path, report = transpiler.convert(f, tmp_path / "out", "mitsuba-3")
    assert '<rgb name="reflectance" value="0.49243951612903225, 0.48559670781893, 0.479483870967742"/>' in \
        path.read_text()


def test_reference_to_an_unimportable_texture_takes_the_default(tmp_path):
    """A texture dropped on import (an unknown Lux type) or never defined was a fatal 'reference to unknown
    texture' on export; the parameter now takes the rule's default, approximated at the parameter's line."""
    f = tmp_path / "scene.lxs"
    f.write_text(HARLEQUIN_LXS)
    scene = transpiler.load(f)
    mats = scene.tree["materials"]
    assert mats["_n.1"]["params"]["reflectance"] == 0.9 and mats["_o.1"]["params"]["reflectance"] == 0.9
    [n] = entries(scene.report, "Kd", element="material 'n' (diffuse)")
    assert (n.status, n.source) == ("approximated", f"{f}:8:47")
    assert n.reason == "texture 'clouds' (blender_clouds) could not be imported; the default 0.9 instead"
    [o] = entries(scene.report, "Kd", element="material 'o' (diffuse)")
    assert (o.status, o.source) == ("approximated", f"{f}:9:47")
    assert o.reason == "texture 'nowhere' is not defined; the default 0.9 instead"
    for target in ("mitsuba-3", "pbrt-v4", "luxcore"):
        transpiler.convert(f, tmp_path / target, target)


def test_pbrt_reference_to_an_undefined_texture_takes_the_default(tmp_path):
    """pbrt-v3 uses the parameter's default for a texture name it cannot find (src/core/paramset.cpp
    TextureParams::GetSpectrumTexture, "Couldn't find spectrum texture"); so does the import, reported."""
    f = tmp_path / "scene.pbrt"
    f.write_text('WorldBegin\nMaterial "matte" "texture Kd" "nope"\nShape "sphere"\nWorldEnd\n')
    scene = transpiler.load(f)
    assert scene.tree["materials"]["_mat1.1"]["params"]["reflectance"] == 0.5
    [e] = entries(scene.report, "Kd")
    assert (e.status, e.reason, e.source) == ("approximated", "texture 'nope' is not defined; the default 0.5 instead",
                                              f"{f}:2:18")


def test_pbrt_constant_texture_is_written_in_place_for_mitsuba3(tmp_path):
    """A source constant texture referenced by a material was lost without a report entry for Mitsuba 3 (which
    has no constant texture); its value is written where it is used, like a fallback's constant."""
    f = tmp_path / "scene.pbrt"
    f.write_text('WorldBegin\nTexture "c" "spectrum" "constant" "rgb value" [0.2 0.3 0.4]\n'
                 'Material "matte" "texture Kd" "c"\nShape "sphere"\nWorldEnd\n')
    path, report = transpiler.convert(f, tmp_path / "out", "mitsuba-3")
    assert '<rgb name="reflectance" value="0.2, 0.3, 0.4"/>' in path.read_text()
    [e] = [e for e in report.entries if e.converter == "inline.constant"]
    assert (e.status, e.element, e.source) == ("converted", "texture 'c' (constant)", f"{f}:2:1")


# -- 5. a textured conductor eta/k where only a colour fits ------------------------------------------
def test_fresnel_texture_of_a_textured_eta_is_its_mean(tmp_path):
    """LuxCore's fresnelconst (and Lux's fresnel textures) take colours, not textures (parsetextures.cpp
    GetColor): a textured eta was "a textured eta or k has no fresnelconst"; given the scene's textures it is the
    texture's mean colour, reported."""
    from transpiler.converters import Approx, get

    _png(tmp_path / "tex.png")  # 8-bit (200, 100, 50): sRGB-decoded mean
    textures = {"t": {"class": "texture", "type": "bitmap", "params": {"filename": {"file": str(tmp_path / "tex.png")},
                                                                      "gamma": "srgb", "scale": 2}},
                "c": {"class": "texture", "type": "constant", "params": {"value": {"rgb": [2.0, 3.0, 4.0]}}}}
    r = get("luxcore.fresnel.nk_to_luxcore").func({"texture": "t"}, {"texture": "c"}, textures)
    assert isinstance(r, Approx) and r.value.type == "fresnelconst"
    n = r.value.params["n"].value["rgb"]
    assert n == pytest.approx([2 * 0.577580461662, 2 * 0.127437684832, 2 * 0.031896034053], rel=1e-9)
    assert r.value.params["k"].value == {"rgb": [2.0, 3.0, 4.0]}
    assert r.reason == ("eta is the texture 't', which a fresnel texture cannot take: the mean of its decoded texels "
                        "(1.155, 0.2549, 0.06379); k is the texture 'c', which a fresnel texture cannot take: its "
                        "constant value (2, 3, 4)")
    lux = get("luxrender.fresnel.nk_to_lux").func({"texture": "c"}, 0.0, textures)
    assert isinstance(lux, Approx) and lux.value.type == "fresnelcolor"
    with pytest.raises(ValueError):  # no scene to evaluate the texture in
        get("luxcore.fresnel.nk_to_luxcore").func({"texture": "t"}, 1.0)


def test_textured_conductor_to_luxcore_and_luxrender(tmp_path):
    """LuxCore's metal2 takes textured n and k (parsematerials.cpp GetTexture): written as they are, exact. Lux
    1.x has no textured n, k: the preset nearest the textures' mean reflectance (gold here, aluminium before)."""
    f = tmp_path / "scene.pbrt"
    f.write_text('LookAt 0 0 5 0 0 0 0 1 0\nCamera "perspective"\n'
                 'Film "rgb" "integer xresolution" [32] "integer yresolution" [32]\nWorldBegin\n'
                 'Texture "g" "spectrum" "constant" "rgb value" [0.08005043 0.40465528 1.56135442]\n'
                 'Material "conductor" "texture eta" "g" "rgb k" [3.39046205 2.50377238 1.77089329]\n'
                 'Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]\n')
    path, report = transpiler.convert(f, tmp_path / "luxcore", "luxcore")
    scn = path.with_suffix(".scn").read_text()
    assert "scene.materials._mat1_1.type = metal2\nscene.materials._mat1_1.n = \"g\"\n" in scn
    path, report = transpiler.convert(f, tmp_path / "lux", "luxrender")
    lxm = (path.parent / "scene-Materials.lxm").read_text()
    assert '"string type" ["metal"]\n    "string name" ["gold"]' in lxm
    [e] = [e for e in report.entries if e.converter == "fallbacks.materials.conductor_to_preset"]
    assert (e.status, e.source) == ("approximated", f"{f}:6:1")
    assert "eta is the texture 'g', taken as its constant value; nearest preset gold" in e.reason


# -- 6. pbrt-v4 coateddiffuse u/v roughness ------------------------------------------------------------
def _coated(tmp_path: Path, params: str) -> Path:
    f = tmp_path / "scene.pbrt"
    f.write_text('LookAt 0 0 5 0 0 0 0 1 0\nCamera "perspective"\n'
                 'Film "rgb" "integer xresolution" [32] "integer yresolution" [32]\nWorldBegin\n'
                 f'Material "coateddiffuse" "rgb reflectance" [0.2 0.2 0.2] {params}\n'
                 'Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]\n')
    return f


def test_coateddiffuse_equal_uv_roughness_is_the_plastic_alpha(tmp_path):
    """Bitterli's coffee: coateddiffuse uroughness = vroughness = 0.1 without remapping was alpha_u/alpha_v beside a
    plastic alpha 0 (its `roughness` default), so Mitsuba 3 wrote a smooth plastic ("dropped: alpha_u") and LuxCore a
    glossy2 of roughness 0. u and v (each falling back to `roughness`, materials.cpp CoatedDiffuseMaterial::Create)
    are now the plastic's one alpha."""
    f = _coated(tmp_path, '"float uroughness" 0.1 "float vroughness" 0.1 "bool remaproughness" false')
    scene = transpiler.load(f)
    params = scene.tree["materials"]["_mat1.1"]["params"]
    assert params["alpha"] == 0.1 and "alpha_u" not in params and "alpha_v" not in params
    [u] = entries(scene.report, "uroughness")
    assert (u.status, u.converter, u.reason, u.source) == ("converted", "pbrt_v4.roughness.pbrt4_u_to_alphas", None,
                                                           f"{f}:5:58")
    path, report = transpiler.convert(f, tmp_path / "m3", "mitsuba-3")
    text = path.read_text()
    assert '<bsdf type="roughplastic"' in text and '<float name="alpha" value="0.1"/>' in text
    assert not [e for e in report.entries if e.stage == "export" and e.status in ("dropped", "approximated")
                and e.param and "alpha" in e.param]
    path, report = transpiler.convert(f, tmp_path / "lc", "luxcore")
    scn = path.with_suffix(".scn").read_text()
    assert "scene.materials._mat1_1.uroughness = 0.1\nscene.materials._mat1_1.vroughness = 0.1\n" in scn
    # remapped (pbrt-v4's default): alpha = sqrt(roughness) (scattering.h RoughnessToAlpha)
    f = _coated(tmp_path, '"float uroughness" 0.04 "float vroughness" 0.04')
    assert transpiler.load(f).tree["materials"]["_mat1.1"]["params"]["alpha"] == 0.2


def test_coateddiffuse_unequal_uv_roughness(tmp_path):
    """Unequal u/v: alpha_u/alpha_v are kept (pbrt-v4 writes them back) and alpha is their geometric mean, which a
    single-alpha target (Mitsuba's roughplastic) writes, reported as approximated; only vroughness given takes u from
    `roughness`."""
    f = _coated(tmp_path, '"float uroughness" 0.01 "float vroughness" 0.09 "bool remaproughness" false')
    scene = transpiler.load(f)
    params = scene.tree["materials"]["_mat1.1"]["params"]
    assert (params["alpha"], params["alpha_u"], params["alpha_v"]) == (pytest.approx(0.03, rel=1e-15), 0.01, 0.09)
    [u] = entries(scene.report, "uroughness")
    assert u.status == "converted" and u.reason == (
        "u and v alphas 0.01 and 0.09 differ: both kept as alpha_u/alpha_v, and alpha is their geometric mean 0.03 "
        "for a target with a single alpha")
    path, report = transpiler.convert(f, tmp_path / "m3", "mitsuba-3")
    assert '<float name="alpha" value="0.03"/>' in path.read_text()
    [e] = entries(report, "alpha_u,alpha_v", stage="export")
    assert (e.status, e.converter, e.source) == ("approximated", "common.roughness.isotropic_out", f"{f}:5:1")
    assert e.reason == ("the target's plastic is isotropic: u and v alphas 0.01 and 0.09 are written as the single "
                        "alpha (their geometric mean)")
    path, report = transpiler.convert(f, tmp_path / "v4", "pbrt-v4")
    # written remapped (alpha^2), as every constant pbrt-v4 roughness (converters/pbrt_v4/roughness.py)
    assert '"bool remaproughness" true "float uroughness" [ 0.0001 ] "float vroughness" [ 0.0081 ]' in path.read_text()
    path, report = transpiler.convert(f, tmp_path / "lc", "luxcore")
    scn = path.with_suffix(".scn").read_text()
    assert "scene.materials._mat1_1.uroughness = 0.01\nscene.materials._mat1_1.vroughness = 0.09\n" in scn

    f = _coated(tmp_path, '"float roughness" 0.04 "float vroughness" 0.16')
    params = transpiler.load(f).tree["materials"]["_mat1.1"]["params"]
    assert (params["alpha_u"], params["alpha_v"]) == (0.2, 0.4)
    assert params["alpha"] == pytest.approx(0.08 ** 0.5, rel=1e-15)


# -- 7. non-finite normals ---------------------------------------------------------------------------
ROOF_PLY = """ply
format ascii 1.0
element vertex 6
property float x
property float y
property float z
property float nx
property float ny
property float nz
element face 4
property list uchar int vertex_indices
end_header
0 0 1 nan nan nan
1 0 1 0 0 1
0 -1 0 0 -0.7071068 0.7071068
1 -1 0 0 -0.7071068 0.7071068
0 1 0 0 0.7071068 0.7071068
1 1 0 0 0.7071068 0.7071068
3 0 2 3
3 0 3 1
3 0 1 5
3 0 5 4
"""


def _normals_of(path: Path):
    from transpiler.meshio import ply

    return ply.read_ply(path).normals


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6", "pbrt-v4", "pbrt-v3", "luxcore", "luxrender"])
def test_nan_normals_of_a_ply_are_recomputed(tmp_path, target):
    """A vertex normal of NaN (LuxCore's glossycoating mesh-00000.ply has two) was copied to every target; it is
    recomputed from the faces around the vertex (angle-weighted, Mitsuba 3 mesh.cpp compute_normals): on the
    ridge of this roof, straight up. The mesh keeps its normals, hence its smooth shading everywhere."""
    import numpy as np

    (tmp_path / "roof.ply").write_text(ROOF_PLY)
    f = tmp_path / "scene.scn"
    f.write_text("scene.camera.lookat.orig = 0 -5 1\nscene.camera.lookat.target = 0 0 0\n"
                 "scene.materials.m.type = matte\nscene.objects.roof.ply = roof.ply\nscene.objects.roof.material = m\n")
    cfg = tmp_path / "render.cfg"
    cfg.write_text('scene.file = "scene.scn"\nfilm.width = 16\nfilm.height = 16\n')
    scene = transpiler.load(cfg)
    [e] = [e for e in scene.report.entries if e.stage == "pass"]
    assert (e.status, e.converter, e.param, e.source) == ("approximated", "pass.finite_normals", "normals", f"{f}:4:1")
    assert e.reason == ("1 vertex normals with NaN or infinite components recomputed from the faces around them "
                        "(angle-weighted, as Mitsuba 3 computes normals); roof.ply: rewritten")
    path, report = transpiler.convert(cfg, tmp_path / "out", target)
    plys = sorted((tmp_path / "out").rglob("*.ply"))
    assert len(plys) == 1
    n = _normals_of(plys[0])
    assert np.isfinite(n).all()
    np.testing.assert_allclose(n[0], [0.0, 0.0, 1.0], atol=1e-7)
    np.testing.assert_array_equal(n[1:], _normals_of(tmp_path / "roof.ply")[1:])


def test_nan_inline_normals_are_refused_at_their_token(tmp_path):
    """Inline pbrt normals holding `nan` are refused where the number is (neither pbrt parses it), one located
    line instead of "parameter 'normals' is not finite after import"."""
    f = tmp_path / "scene.pbrt"
    f.write_text('WorldBegin\nShape "trianglemesh" "point P" [0 0 1 1 0 1 0 -1 0 1 -1 0 0 1 0 1 1 0]\n'
                 '  "integer indices" [0 2 3 0 3 1 0 1 5 0 5 4]\n'
                 '  "normal N" [nan nan nan 0 0 1 0 -0.6 0.8 0 -0.6 0.8 0 0.6 0.8 0 0.6 0.8]\nWorldEnd\n')
    with pytest.raises(transpiler.errors.ParseError) as exc:
        transpiler.load(f)
    assert str(exc.value) == f"{f}:4:15: number 'nan' is not finite"


def test_nan_normals_of_an_obj_converted_to_ply(tmp_path):
    """An OBJ with a non-finite normal gets the same recomputation, rewritten as a PLY for every target (pbrt-v4
    reads no OBJ; Mitsuba 3 would read the NaN)."""
    import numpy as np

    (tmp_path / "roof.obj").write_text(
        "v 0 0 1\nv 1 0 1\nv 0 -1 0\nv 1 -1 0\nv 0 1 0\nv 1 1 0\n"
        "vn nan nan nan\nvn 0 0 1\nvn 0 -0.6 0.8\nvn 0 -0.6 0.8\nvn 0 0.6 0.8\nvn 0 0.6 0.8\n"
        "f 1//1 3//3 4//4\nf 1//1 4//4 2//2\nf 1//1 2//2 6//6\nf 1//1 6//6 5//5\n")
    f = tmp_path / "scene.xml"
    f.write_text('<scene version="3.0.0">\n<sensor type="perspective"><film type="hdrfilm">'
                 '<integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>\n'
                 '<shape type="obj"><string name="filename" value="roof.obj"/></shape>\n</scene>\n')
    path, report = transpiler.convert(f, tmp_path / "out", "pbrt-v4")
    [ply_file] = sorted((tmp_path / "out").rglob("*.ply"))
    n = _normals_of(ply_file)
    assert np.isfinite(n).all()
    np.testing.assert_allclose(n[:, 2].min(), 0.8, atol=1e-6)
    [e] = [e for e in report.entries if e.stage == "pass"]
    assert e.status == "approximated" and e.reason.startswith("1 vertex normals with NaN")
    assert e.reason.endswith("; roof.obj: rewritten as a PLY")
    path, report = transpiler.convert(f, tmp_path / "out3", "mitsuba-3")
    [ply_file] = sorted((tmp_path / "out3").rglob("*.ply"))
    assert np.isfinite(_normals_of(ply_file)).all()


def test_corpus_glossycoating_nan_normals(tmp_path):
    need_corpus()
    cfg = CORPUS / "LuxCoreRender__LuxCore/scenes/glossycoating/render.cfg"
    if not cfg.exists():
        pytest.skip("corpus scene absent")
    import numpy as np

    path, report = transpiler.convert(cfg, tmp_path / "out", "mitsuba-3", allow_outside_assets=True)
    [e] = [e for e in report.entries if e.stage == "pass"]
    assert e.reason.startswith("2 vertex normals with NaN") and e.source.endswith("scene.scn:111:1")
    for f in (tmp_path / "out").rglob("*.ply"):
        n = _normals_of(f)
        assert n is None or np.isfinite(n).all()


def test_corpus_coffee_plastics(tmp_path):
    """Bitterli's coffee (pbrt-v4): Plastic_Black (coateddiffuse u = v = 0.1, not remapped) is a rough plastic of
    alpha 0.1 for Mitsuba 3 and a glossy2 of roughness 0.1 for LuxCore."""
    need_corpus()
    f = CORPUS / "gonsolo__bitterli/coffee/pbrt/scene-v4.pbrt"
    if not f.exists():
        pytest.skip("corpus scene absent")
    path, report = transpiler.convert(f, tmp_path / "m3", "mitsuba-3")
    text = path.read_text()
    black = text[text.index('id="_Plastic_Black.1"'):]
    assert black.startswith('id="_Plastic_Black.1">') and '<float name="alpha" value="0.1"/>' in black[:400]
    assert '<bsdf type="roughplastic" id="_Plastic_Black.1">' in text
    path, report = transpiler.convert(f, tmp_path / "lc", "luxcore")
    scn = path.with_suffix(".scn").read_text()
    assert "scene.materials.Plastic_Black.uroughness = 0.1\nscene.materials.Plastic_Black.vroughness = 0.1\n" in scn


# -- 8. Mitsuba 3 accepts our Mitsuba 3 output of these corpus scenes ---------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("rel", [
    "lahagemann__pbr_scene_converter/test_files/lux/TestGlass2-LuxRenderScene/LuxRender-Materials.lxm",
    *[f"mitsuba-renderer__mitsuba/data/tests/test_{n}.xml" for n in
      ("bidir_0", "bidir_1", "bidir_2", "bsdf", "emitter", "phase")]])
def test_corpus_scenes_mitsuba3_accepts(tmp_path, rel):
    need_corpus()
    src = CORPUS / rel
    if not src.exists():
        pytest.skip("corpus scene absent")
    from transpiler.verify.accept import accept

    path, _ = transpiler.convert(src, tmp_path / "out", "mitsuba-3", from_format="luxrender" if rel.endswith(".lxm")
                                 else None, allow_outside_assets=True)
    verdict = accept("mitsuba-3", path, tmp_path / "judge")
    assert verdict.accepted, verdict.message


def _luxcore_volumes(tmp_path, volumes: str) -> Path:
    (tmp_path / "s.scn").write_text("scene.camera.lookat.orig = 0 -5 1\nscene.camera.lookat.target = 0 0 0\n" + volumes)
    cfg = tmp_path / "render.cfg"
    cfg.write_text('scene.file = "s.scn"\nfilm.width = 8\nfilm.height = 8\n')
    return cfg


def test_luxcore_volumes_are_written_with_multiple_scattering(tmp_path):
    """LuxCore scatters a path once in a volume unless multiscattering is on (its default is off:
    src/slg/scene/parsevolumes.cpp, src/slg/volumes/homogenous.cpp HomogeneousVolume::Scatter); pbrt and Mitsuba
    media scatter at every order, so the LuxCore output of a fog-filled box came out 85% darker than pbrt-v3."""
    src = tmp_path / "fog.pbrt"
    src.write_text('Camera "perspective"\nWorldBegin\nMakeNamedMedium "gas" "string type" "homogeneous" '
                   '"rgb sigma_s" [1 1 1] "rgb sigma_a" [0 0 0]\nMediumInterface "gas" ""\n'
                   'Shape "sphere" "float radius" 1\nWorldEnd\n')
    path, report = transpiler.convert(src, tmp_path / "out", "luxcore")
    scn = (tmp_path / "out" / "fog.scn").read_text()
    assert "scene.volumes.gas.multiscattering = 1\n" in scn


def test_a_luxcore_single_scattering_volume_is_reported(tmp_path):
    cfg = _luxcore_volumes(tmp_path, "scene.volumes.once.type = homogeneous\nscene.volumes.once.scattering = 1 1 1\n"
                                     "scene.volumes.all.type = homogeneous\nscene.volumes.all.scattering = 1 1 1\n"
                                     "scene.volumes.all.multiscattering = 1\n")
    report = transpiler.load(cfg).report
    approximated = [e for e in report.entries if e.status == "approximated" and e.element.startswith("medium")]
    [once] = approximated
    assert once.element == "medium 'once' (homogeneous)"
    assert once.reason.startswith("LuxCore lets a path scatter only once in a volume whose multiscattering is off")
    assert once.source == f"{tmp_path / 's.scn'}:3:1"

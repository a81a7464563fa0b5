"""Lux 1.x and LuxCore fresnel textures, band and procedural textures, and Lux's layered material (issue 5), at
exact values: fresnelcolor by the renderers' n, k approximation (LuxCore src/slg/textures/fresnel/
fresneltexture.cpp, Lux core/reflection/fresnel.cpp), presets as named spectra, nk files as sampled spectra,
band offsets/values kept LuxCore -> LuxCore and reduced to their mean for Mitsuba 3, layered as nested blends."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest
from lxml import etree

import transpiler
from snippets import inner
from luxcore_render import needs_luxcore, render_luxcore

_HEAD = ("scene.camera.lookat.orig = 0 -5 0\nscene.camera.lookat.target = 0 0 0\n"
         "scene.shapes.s.type = inlinedmesh\nscene.shapes.s.vertices = -1 0 -1 1 0 -1 1 0 1 -1 0 1\n"
         "scene.shapes.s.faces = 0 1 2 0 2 3\n")


def luxcore(tmp_path, body: str, objects: dict[str, str]) -> transpiler.Scene:
    """A LuxCore .cfg (32 x 24) and .scn with a quad per object name -> material name, plus `body`."""
    objs = "".join(f"scene.objects.{o}.shape = s\nscene.objects.{o}.material = {m}\n" for o, m in objects.items())
    (tmp_path / "in.scn").write_text(_HEAD + body + objs)
    p = tmp_path / "in.cfg"
    p.write_text('scene.file = "in.scn"\nfilm.width = 32\nfilm.height = 24\n')
    return transpiler.load(p)


def lux(tmp_path, world: str) -> transpiler.Scene:
    p = tmp_path / "in.lxs"
    p.write_text('LookAt 0 -5 0 0 0 0 0 0 1\nCamera "perspective" "float fov" [40]\n'
                 'Film "fleximage" "integer xresolution" [32] "integer yresolution" [24]\nWorldBegin\n' + world +
                 "\nWorldEnd\n")
    return transpiler.load(p)


def rgb(v) -> list[float]:
    return v["rgb"]


# -- fresnel ---------------------------------------------------------------------------------------
def test_luxcore_fresnelcolor_gives_the_approximated_n_k_with_its_formula(tmp_path):
    s = luxcore(tmp_path, "scene.textures.fc.type = fresnelcolor\nscene.textures.fc.kr = 0.9 0.25 0\n"
                          "scene.materials.m.type = metal2\nscene.materials.m.fresnel = fc\n", {"o": "m"})
    p = inner(s.tree, "m")["params"]
    # n = (1 + sqrt R) / (1 - sqrt R), k = 2 sqrt(R / (1 - R)): R = 0.9 -> 37.9737, 6; R = 0.25 -> 3, 1.1547
    assert rgb(p["eta"]) == pytest.approx([(1 + math.sqrt(0.9)) / (1 - math.sqrt(0.9)), 3.0, 1.0], rel=1e-12)
    assert rgb(p["k"]) == pytest.approx([6.0, 2 * math.sqrt(0.25 / 0.75), 0.0], rel=1e-12)
    assert p["eta"]["rgb"][0] == pytest.approx(37.97366596, rel=1e-9)
    entry = next(e for e in s.report.entries if e.param == "fresnel")
    assert entry.status == "converted" and entry.converter == "luxcore.fresnel.luxcore_nk"
    assert "(1 + sqrt R) / (1 - sqrt R)" in entry.reason and "2 sqrt(R / (1 - R))" in entry.reason
    assert "fc" not in s.tree["textures"]  # the fresnel texture is the material's data, not a texture
    assert not any(e.status == "dropped" for e in s.report.entries)


def test_luxcore_fresnelconst_and_preset_round_trip(tmp_path):
    s = luxcore(tmp_path, "scene.textures.fk.type = fresnelconst\nscene.textures.fk.n = 0.2 0.9 1.1\n"
                          "scene.textures.fk.k = 3.9 2.4 2.1\nscene.textures.fp.type = fresnelpreset\n"
                          "scene.textures.fp.name = gold\nscene.textures.spare.type = fresnelconst\n"
                          "scene.materials.a.type = metal2\nscene.materials.a.fresnel = fk\n"
                          "scene.materials.a.uroughness = 0.2\nscene.materials.a.vroughness = 0.2\n"
                          "scene.materials.b.type = metal2\nscene.materials.b.fresnel = fp\n", {"oa": "a", "ob": "b"})
    assert inner(s.tree, "a")["params"]["eta"] == {"rgb": [0.2, 0.9, 1.1]}
    assert inner(s.tree, "a")["params"]["k"] == {"rgb": [3.9, 2.4, 2.1]}
    # LuxCore's gold preset as the RGB n, k it renders with (fresnelpreset.cpp, as pyluxcore 2.11.2 prints it)
    assert inner(s.tree, "b")["params"]["eta"] == {"rgb": [0.0981, 0.3737, 1.5706]}
    assert inner(s.tree, "b")["params"]["k"] == {"rgb": [3.3536, 2.5260, 1.7678]}
    spare = [e for e in s.report.entries if e.element.startswith("texture 'spare'")]
    assert spare and spare[0].status == "dropped" and "no material names this one" in spare[0].reason
    out = transpiler.save(s, tmp_path / "o", "luxcore")
    lines = out.with_suffix(".scn").read_text().splitlines()
    for line in ("scene.textures.a-fresnel.type = fresnelconst", "scene.textures.a-fresnel.n = 0.2 0.9 1.1",
                 "scene.textures.a-fresnel.k = 3.9 2.4 2.1", 'scene.materials.a.fresnel = "a-fresnel"',
                 "scene.textures.b-fresnel.type = fresnelconst", "scene.textures.b-fresnel.n = 0.0981 0.3737 1.5706",
                 'scene.materials.b.fresnel = "b-fresnel"', "scene.materials.a.uroughness = 0.2"):
        assert line in lines
    back = transpiler.load(out)
    assert inner(back.tree, "a")["params"]["eta"] == {"rgb": [0.2, 0.9, 1.1]}
    assert inner(back.tree, "b")["params"]["k"] == {"rgb": [3.3536, 2.5260, 1.7678]}


def test_lux_metal2_fresnel_textures(tmp_path):
    s = lux(tmp_path, 'Texture "fc" "fresnel" "fresnelcolor" "color Kr" [0.9 0.6 0.3]\n'
                      'Texture "fp" "fresnel" "preset" "string name" ["copper"]\n'
                      'Texture "fn" "fresnel" "fresnelname" "string filename" ["silver"]\n'
                      'Texture "f2" "fresnel" "constant" "float value" [2.5]\n'
                      'MakeNamedMaterial "a" "string type" ["metal2"] "texture fresnel" ["fc"]\n'
                      'MakeNamedMaterial "b" "string type" ["metal2"] "texture fresnel" ["fp"]\n'
                      'MakeNamedMaterial "c" "string type" ["metal2"] "texture fresnel" ["fn"]\n'
                      'MakeNamedMaterial "d" "string type" ["metal2"] "texture fresnel" ["f2"]\n'
                      'MakeNamedMaterial "e" "string type" ["metal2"]\n'
                      + "".join(f'AttributeBegin\nNamedMaterial "{m}"\nShape "sphere"\nAttributeEnd\n' for m in "abcde"))
    m = {k: inner(s.tree, k)["params"] for k in "abcde"}
    assert rgb(m["a"]["k"]) == pytest.approx([6.0, 2 * math.sqrt(1.5), 2 * math.sqrt(0.3 / 0.7)], rel=1e-12)
    assert m["b"]["eta"] == {"named": "metal-Cu-eta"} and m["c"]["k"] == {"named": "metal-Ag-k"}
    # a constant fresnel is a dielectric IOR: eta = value, k = 0 (Lux textures/constant.h); metal2's default is 5
    assert m["d"]["eta"] == {"rgb": [2.5] * 3} and m["d"]["k"] == {"rgb": [0.0] * 3}
    assert m["e"]["eta"] == {"rgb": [5.0] * 3} and m["e"]["k"] == {"rgb": [0.0] * 3}
    assert not any(e.status == "dropped" for e in s.report.entries)
    out = transpiler.save(s, tmp_path / "o", "luxrender")
    text = (out.parent / (out.stem + "-Materials.lxm")).read_text()
    assert 'Texture "d-fresnel" "fresnel" "constant"\n    "float value" [2.5]' in text
    assert '"string type" ["metal"]\n    "string name" ["copper"]' in text
    back = transpiler.load(out).tree
    # fresnelcolor written back with the Kr that Lux's approximation turns into the same n, k
    kr = re.search(r'Texture "a-fresnel" "fresnel" "fresnelcolor"\n    "color Kr" \[([^\]]*)\]', text).group(1)
    assert [float(x) for x in kr.split()] == pytest.approx([0.9, 0.6, 0.3], rel=1e-9)
    assert rgb(inner(back, "a")["params"]["eta"]) == pytest.approx(rgb(m["a"]["eta"]), rel=1e-9)


def test_nk_files_become_sampled_spectra(tmp_path):
    # SOPRA: unit code 4 (nm), first 400, last 700, 3 intervals -> 4 lines listed from the last wavelength down
    (tmp_path / "x.nk").write_text("4 400 700 3\n0.4 4.0\n0.3 3.0\n0.2 2.0\n0.1 1.0\n")
    (tmp_path / "y.dat").write_text("; LuxPop: angstrom n k\n4000 1.5 0.5\n6000 1.7 0.7\n")
    s = luxcore(tmp_path, "scene.textures.fs.type = fresnelsopra\nscene.textures.fs.file = x.nk\n"
                          "scene.textures.fl.type = fresnelluxpop\nscene.textures.fl.file = y.dat\n"
                          "scene.textures.fm.type = fresnelsopra\nscene.textures.fm.file = missing.nk\n"
                          "scene.materials.a.type = metal2\nscene.materials.a.fresnel = fs\n"
                          "scene.materials.b.type = metal2\nscene.materials.b.fresnel = fl\n"
                          "scene.materials.c.type = metal2\nscene.materials.c.fresnel = fm\n",
                {"oa": "a", "ob": "b", "oc": "c"})
    a, b, c = (inner(s.tree, k)["params"] for k in "abc")
    assert a["eta"] == {"spectrum": [[400.0, 0.1], [500.0, 0.2], [600.0, 0.3], [700.0, 0.4]]}
    assert a["k"] == {"spectrum": [[400.0, 1.0], [500.0, 2.0], [600.0, 3.0], [700.0, 4.0]]}
    assert b["eta"] == {"spectrum": [[400.0, 1.5], [600.0, 1.7]]} and b["k"] == {"spectrum": [[400.0, 0.5], [600.0, 0.7]]}
    assert c["eta"] == {"named": "metal-Al-eta"}
    miss = next(e for e in s.report.entries if e.element.startswith("material 'c'") and e.param == "fresnel")
    assert miss.status == "approximated" and "'missing.nk' was not found" in miss.reason


def test_mitsuba_gold_and_rgb_metal_become_luxcore_fresnelconst(tmp_path):
    (tmp_path / "in.xml").write_text(
        '<scene version="3.0.0"><bsdf type="conductor" id="au"><string name="material" value="Au"/></bsdf>'
        '<bsdf type="conductor" id="x"><rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.1"/></bsdf>'
        '<shape type="sphere"><ref id="au"/></shape><shape type="sphere"><ref id="x"/></shape></scene>')
    out, report = transpiler.convert(tmp_path / "in.xml", tmp_path / "o", "luxcore")
    lines = out.with_suffix(".scn").read_text().splitlines()
    # the named Au spectrum reduced to RGB (spectrum.py), not LuxCore's own gold table
    assert "scene.textures.au-fresnel.n = 0.08005042839 0.4046552778 1.561354419" in lines
    assert "scene.textures.x-fresnel.type = fresnelconst" in lines and "scene.textures.x-fresnel.n = 0.2 0.9 1.1" in lines
    e = next(e for e in report.entries if e.converter == "luxcore.fresnel.nk_to_luxcore" and e.status == "approximated")
    assert "named metal-Au-eta reduced to RGB" in e.reason


@needs_luxcore
def test_luxcore_renders_our_metal2_with_fresnelconst(tmp_path):
    (tmp_path / "in.xml").write_text(
        '<scene version="3.0.0"><sensor type="perspective"><float name="fov" value="40"/>'
        '<transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>'
        '<film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/></film></sensor>'
        '<emitter type="constant"><rgb name="radiance" value="1, 1, 1"/></emitter>'
        '<bsdf type="roughconductor" id="x"><float name="alpha" value="0.2"/><rgb name="eta" value="0.2, 0.9, 1.1"/>'
        '<rgb name="k" value="3.9, 2.4, 2.1"/></bsdf><shape type="sphere"><ref id="x"/></shape></scene>')
    out, _ = transpiler.convert(tmp_path / "in.xml", tmp_path / "o", "luxcore")
    assert "scene.textures.x-fresnel.type = fresnelconst" in out.with_suffix(".scn").read_text()
    img = render_luxcore(out, tmp_path / "img.npy", 32, 24, 1)
    assert img.shape == (24, 32, 3) and np.isfinite(img).all()
    centre = img[8:16, 12:20].mean(axis=(0, 1))
    # Under a white sky the sphere's centre shows the conductor's colour: its normal reflectance F0 = (0.952, 0.616,
    # 0.501) times one factor for all channels (roughness, grazing rim); measured (0.871, 0.565, 0.459), 0.915 x F0.
    from transpiler.converters.luxrender.fresnel import normal_reflectance
    ratio = centre / normal_reflectance(np.array([0.2, 0.9, 1.1]), np.array([3.9, 2.4, 2.1]))
    assert 0.8 < ratio.mean() < 1.0 and np.ptp(ratio) < 0.03 * ratio.mean()


# -- layered -------------------------------------------------------------------------------------
LAYERED = ('MakeNamedMaterial "coat" "string type" ["glass"]\n'
           'MakeNamedMaterial "red" "string type" ["matte"] "color Kd" [0.8 0.1 0.1]\n'
           'MakeNamedMaterial "blue" "string type" ["matte"] "color Kd" [0.1 0.1 0.8]\n'
           'MakeNamedMaterial "stack" "string type" ["layered"] "string namedmaterial1" ["coat"] "float opacity1" [0.25]'
           ' "string namedmaterial2" ["red"] "float opacity2" [0.5] "string namedmaterial3" ["blue"]'
           ' "float opacity3" [0.8]\nAttributeBegin\nNamedMaterial "stack"\nShape "sphere"\nAttributeEnd\n')


def test_lux_layered_is_kept_for_lux_and_nested_blends_elsewhere(tmp_path):
    s = lux(tmp_path, LAYERED)
    m = s.tree["materials"]["stack"]
    assert m["type"] == "layered"
    assert {k: m["params"][k] for k in ("bsdf_0", "bsdf_1", "bsdf_2")} == \
        {"bsdf_0": {"ref": "coat"}, "bsdf_1": {"ref": "red"}, "bsdf_2": {"ref": "blue"}}
    assert (m["params"]["opacity_0"], m["params"]["opacity_1"], m["params"]["opacity_2"]) == (0.25, 0.5, 0.8)
    text = (transpiler.save(s, tmp_path / "lux", "luxrender").parent / "in-Materials.lxm").read_text()
    assert '"string type" ["layered"]\n    "string namedmaterial1" ["coat"]' in text and '"float opacity3" [0.8]' in text
    root = etree.parse(str(transpiler.save(s, tmp_path / "mi", "mitsuba-3"))).getroot()
    bsdfs = {b.get("id"): b for b in root.iter("bsdf")}
    # stack = blend(weight 0.25: coat over layer2), layer2 = blend(0.5: red over layer3), layer3 = mask(0.8, blue)
    top = bsdfs["stack"]
    assert top.get("type") == "blendbsdf" and top.find("float").get("value") == "0.25"
    assert [r.get("id") for r in top.iter("ref")] == ["_stack.layer2", "coat"]
    mid = bsdfs["_stack.layer2"]
    assert mid.find("float").get("value") == "0.5" and [r.get("id") for r in mid.iter("ref")] == ["_stack.layer3", "red"]
    assert bsdfs["_stack.layer3"].get("type") == "mask" and [r.get("id") for r in bsdfs["_stack.layer3"].iter("ref")] == ["blue"]
    e = next(e for e in s.report.entries if e.converter == "fallbacks.materials.layered_to_blend")
    assert e.status == "approximated" and "layer weights 0.25, 0.375, 0.3, 0.075 passes through" in e.reason


# -- band and procedurals ------------------------------------------------------------------------
BAND = ("scene.textures.ramp.type = band\nscene.textures.ramp.amount = 0.5\nscene.textures.ramp.interpolation = cubic\n"
        "scene.textures.ramp.offset0 = 0.2\nscene.textures.ramp.value0 = 1 0 0\n"
        "scene.textures.ramp.offset1 = 0.6\nscene.textures.ramp.value1 = 0 1 0\n"
        "scene.textures.ramp.offset2 = 0.9\nscene.textures.ramp.value2 = 0 0 1\n"
        "scene.materials.m.type = matte\nscene.materials.m.kd = ramp\n")


def test_band_round_trips_luxcore_and_is_its_mean_in_mitsuba3(tmp_path):
    s = luxcore(tmp_path, BAND, {"o": "m"})
    t = s.tree["textures"]["ramp"]
    assert t["type"] == "band" and t["params"]["interpolation"] == "cubic" and t["params"]["amount"] == 0.5
    assert t["params"]["offsets"] == [0.2, 0.6, 0.9]
    assert t["params"]["values"] == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    lines = transpiler.save(s, tmp_path / "o", "luxcore").with_suffix(".scn").read_text().splitlines()
    for line in ('scene.textures.ramp.interpolation = "cubic"', "scene.textures.ramp.offset1 = 0.6",
                 "scene.textures.ramp.value2 = 0.0 0.0 1.0", 'scene.materials.m.kd = "ramp"'):
        assert line in lines
    assert not any(ln.startswith("scene.textures.ramp.offset3") for ln in lines)
    root = etree.parse(str(transpiler.save(s, tmp_path / "mi", "mitsuba-3"))).getroot()
    # mean over amount in [0, 1]: 0.2 x first + trapezoids + 0.1 x last = (0.4, 0.35, 0.25)
    refl = [b for b in root.iter("bsdf") if b.get("type") == "diffuse"][0].find("rgb")
    assert [float(x) for x in refl.get("value").split(",")] == pytest.approx([0.4, 0.35, 0.25], abs=1e-12)
    e = next(e for e in s.report.entries if e.converter == "fallbacks.textures.texture_to_constant")
    assert e.status == "approximated" and "the band's mean value over amount in [0, 1]" in e.reason


def test_lux_band_becomes_a_luxcore_band(tmp_path):
    s = lux(tmp_path, 'Texture "r" "color" "band" "float offsets" [0 1] "color tex1" [1 0 0] "color tex2" [0 0 1]'
                      ' "float amount" [0.3]\nMakeNamedMaterial "m" "string type" ["matte"] "texture Kd" ["r"]\n'
                      'AttributeBegin\nNamedMaterial "m"\nShape "sphere"\nAttributeEnd\n')
    t = s.tree["textures"]["r"]["params"]
    assert t["offsets"] == [0.0, 1.0] and t["values"] == [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    assert t["interpolation"] == "linear" and t["amount"] == 0.3
    lines = transpiler.save(s, tmp_path / "o", "luxcore").with_suffix(".scn").read_text().splitlines()
    for line in ("scene.textures.r.type = band", "scene.textures.r.offset1 = 1", "scene.textures.r.value0 = 1.0 0.0 0.0",
                 "scene.textures.r.amount = 0.3"):
        assert line in lines
    text = (transpiler.save(s, tmp_path / "lux", "luxrender").parent / "in-Materials.lxm").read_text()
    assert '"float offsets" [0.0 1.0]\n    "color tex1" [1.0 0.0 0.0]\n    "color tex2" [0.0 0.0 1.0]' in text


def test_luxcore_fbm_stays_fbm_in_pbrt_v4_and_a_constant_in_mitsuba3(tmp_path):
    s = luxcore(tmp_path, "scene.textures.n.type = fbm\nscene.textures.n.octaves = 4\n"
                          "scene.textures.n.mapping.type = globalmapping3d\n"
                          "scene.textures.n.mapping.transformation = 2 0 0 0 0 2 0 0 0 0 2 0 1 0 0 1\n"
                          "scene.materials.m.type = matte\nscene.materials.m.kd = n\n", {"o": "m"})
    t = s.tree["textures"]["n"]["params"]
    # mapping.transformation is world to texture (mapping.cpp worldToLocal): to_world is its inverse
    assert np.allclose(t["to_world"], [[0.5, 0, 0, -0.5], [0, 0.5, 0, 0], [0, 0, 0.5, 0], [0, 0, 0, 1]])
    assert (t["octaves"], t["roughness"], t["mapping"]) == (4, 0.5, "global")
    lines = transpiler.save(s, tmp_path / "lc", "luxcore").with_suffix(".scn").read_text().splitlines()
    assert "scene.textures.n.mapping.transformation = 2.0 0.0 0.0 0.0 0.0 2.0 0.0 0.0 0.0 0.0 2.0 0.0 1.0 0.0 0.0 1.0" in lines
    root = etree.parse(str(transpiler.save(s, tmp_path / "mi", "mitsuba-3"))).getroot()
    refl = [b for b in root.iter("bsdf") if b.get("type") == "diffuse"][0].find("rgb")
    assert refl.get("value") == "0.0, 0.0, 0.0"  # fbm's representative: 0, the mean of signed Perlin noise
    v4 = transpiler.save(s, tmp_path / "v4", "pbrt-v4").read_text()  # pbrt-v4 has fbm: kept with its space
    assert '"fbm" "integer octaves" [ 4 ] "float roughness" [ 0.5 ]' in v4
    assert "Transform [ 0.5 0.0 0.0 0.0 0.0 0.5 0.0 0.0 0.0 0.0 0.5 0.0 -0.5 0.0 0.0 1.0 ]" in v4


def test_lux_fresnelname_reads_a_luxpop_file_and_a_missing_sopra_is_aluminium(tmp_path):
    (tmp_path / "y.nk").write_text("; LuxPop: angstrom n k\n4000 1.5 0.5\n6000 1.7 0.7\n")
    s = lux(tmp_path, 'Texture "fn" "fresnel" "fresnelname" "string filename" ["y.nk"]\n'
                      'Texture "fs" "fresnel" "sopra" "string filename" ["gone.nk"]\n'
                      'MakeNamedMaterial "a" "string type" ["metal2"] "texture fresnel" ["fn"]\n'
                      'MakeNamedMaterial "b" "string type" ["metal2"] "texture fresnel" ["fs"]\n'
                      + "".join(f'AttributeBegin\nNamedMaterial "{m}"\nShape "sphere"\nAttributeEnd\n' for m in "ab"))
    a, b = inner(s.tree, "a")["params"], inner(s.tree, "b")["params"]
    # fresnelname tries SOPRA (the header does not parse), then LuxPop (Lux textures/tabulatedfresnel.cpp)
    assert a["eta"] == {"spectrum": [[400.0, 1.5], [600.0, 1.7]]} and a["k"] == {"spectrum": [[400.0, 0.5], [600.0, 0.7]]}
    assert b["eta"] == {"named": "metal-Al-eta"}
    e = next(e for e in s.report.entries if e.element.startswith("material 'b'") and e.param == "fresnel")
    assert e.status == "approximated" and "'gone.nk' was not found" in e.reason
    # to Mitsuba 3 the sampled spectra stay spectral or are reduced there; nothing is dropped on the way
    out, report = transpiler.convert(tmp_path / "in.lxs", tmp_path / "mi", "mitsuba-3")
    assert not any(x.status == "dropped" and "fresnel" in (x.reason or "") for x in report.entries)

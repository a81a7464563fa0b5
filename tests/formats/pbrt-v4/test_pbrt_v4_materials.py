"""pbrt-v4 materials (rules/pbrt-v4.materials.yaml): import from small pbrt-v4 snippets and export to pbrt-v4
from canonical trees built from pbrt-v3 and Mitsuba 0.6 snippets, with exact values. Facts: mmp/pbrt-v4
src/pbrt/materials.{h,cpp}, util/scattering.h, util/spectrum.cpp; docs/canonical.md section 6.2."""
from __future__ import annotations

import math

import pytest

import transpiler
from transpiler import converters
from transpiler.engine.exporter import Exporter
from transpiler.engine.tables import load_table
from transpiler.converters.common.values import equal
from transpiler.report import Report

from snippets import mitsuba, v3, v4

converters.load_all()


def conv(name):
    return converters.get(name).func


def export(scene: transpiler.Scene):
    """The pbrt-v4 native tree of a canonical scene, and the export report."""
    report = Report()
    native = Exporter(load_table("pbrt-v4"), scene.tree, report).run()
    return {n.id: n for n in native.nodes if n.kind == "material"}, report


def inner(tree, mid):
    m = tree["materials"][mid]
    while m["type"] in ("twosided", "bumpmap", "normalmap", "mask"):
        m = tree["materials"][m["params"]["bsdf"]["ref"]]
    return m


def pv(node, name):
    return node.params[name].value


# -- roughness converters: alpha = sqrt(r) (util/scattering.h; docs/canonical.md 6.2) --------------------------------

@pytest.mark.parametrize("r,alpha", [(0.0, 0.0), (1.0, 1.0), (0.09, 0.3), (0.01, 0.1), (0.25, 0.5)])
def test_pbrt4_roughness_is_the_square_of_alpha(r, alpha):
    assert conv("pbrt_v4.roughness.pbrt4_to_alpha")(r, True) == pytest.approx(alpha, abs=1e-15)
    assert conv("pbrt_v4.roughness.alpha_to_pbrt4")(alpha, True) == pytest.approx(r, abs=1e-15)


def test_pbrt4_roughness_exact_at_the_ends_and_identity_without_remap():
    assert conv("pbrt_v4.roughness.pbrt4_to_alpha")(0.0, True) == 0.0
    assert conv("pbrt_v4.roughness.pbrt4_to_alpha")(1.0, True) == 1.0
    assert conv("pbrt_v4.roughness.alpha_to_pbrt4")(0.0, True) == 0.0
    assert conv("pbrt_v4.roughness.alpha_to_pbrt4")(1.0, True) == 1.0
    assert conv("pbrt_v4.roughness.pbrt4_to_alpha")(0.3, False) == 0.3
    assert conv("pbrt_v4.roughness.alpha_to_pbrt4")(0.3, False) == 0.3
    # sqrt then square gives the written value back, not 0.010000000000000002
    assert conv("pbrt_v4.roughness.alpha_to_pbrt4")(conv("pbrt_v4.roughness.pbrt4_to_alpha")(0.01, True), True) == 0.01


def test_pbrt4_roughness_never_gives_nan():
    out = conv("pbrt_v4.roughness.pbrt4_to_alpha")(-0.5, True)
    assert isinstance(out, converters.Approx) and out.value == 0.0
    with pytest.raises(ValueError):
        conv("pbrt_v4.roughness.pbrt4_to_alpha")(float("nan"), True)
    t = {"texture": "r"}
    assert conv("pbrt_v4.roughness.pbrt4_to_alpha")(t, False) == t
    assert isinstance(conv("pbrt_v4.roughness.alpha_to_pbrt4")(t, True), converters.Approx)
    assert conv("pbrt_v4.roughness.pbrt4_remap_ok")(0.1, 0.2) is True
    assert conv("pbrt_v4.roughness.pbrt4_remap_ok")(0.1, t) is False
    assert conv("pbrt_v4.roughness.pbrt4_remap_ok")(0.1, None) is True


# -- import from pbrt-v4 ----------------------------------------------------------------------------------------

def test_conductor_roughness_imports_as_sqrt_and_defaults_to_copper(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "c" "string type" "conductor" "float roughness" [ 0.09 ]')
    assert s.tree["materials"]["c"]["type"] == "twosided"  # pbrt-v4 BxDFs are two-sided (bxdfs.h)
    m = inner(s.tree, "c")
    assert m["params"]["alpha_u"] == m["params"]["alpha_v"] == pytest.approx(0.3, abs=1e-15)
    assert m["params"]["eta"] == {"named": "metal-Cu-eta"} and m["params"]["k"] == {"named": "metal-Cu-k"}
    assert m["params"]["distribution"] == "ggx"


def test_conductor_default_roughness_is_zero_and_remap_false_is_alpha(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "a" "string type" "conductor"\n'
                     'MakeNamedMaterial "b" "string type" "conductor" "bool remaproughness" false "float roughness" [ 0.3 ]\n'
                     'MakeNamedMaterial "c" "string type" "conductor" "float uroughness" [ 0.04 ] "float vroughness" [ 1 ]')
    assert inner(s.tree, "a")["params"]["alpha_u"] == 0.0
    assert inner(s.tree, "b")["params"]["alpha_u"] == 0.3
    c = inner(s.tree, "c")["params"]
    assert (c["alpha_u"], c["alpha_v"]) == (pytest.approx(0.2, abs=1e-15), 1.0)


def test_named_spectra_are_kept(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "au" "string type" "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k"\n'
                     'MakeNamedMaterial "g" "string type" "dielectric" "spectrum eta" "glass-BK7"')
    au = inner(s.tree, "au")["params"]
    assert au["eta"] == {"named": "metal-Au-eta"} and au["k"] == {"named": "metal-Au-k"}
    g = s.tree["materials"]["g"]
    assert g["type"] == "dielectric"  # not wrapped
    assert g["params"]["int_ior_spectrum"] == {"named": "glass-BK7"} and g["params"]["int_ior"] == 1.5168
    nodes, _ = export(s)
    assert pv(nodes["g"], "eta") == {"native": "named", "value": "glass-BK7"}
    assert pv(nodes["au"], "eta") == {"native": "named", "value": "metal-Au-eta"}


def test_conductor_reflectance_form_gives_the_same_normal_reflectance(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "r" "string type" "conductor" "rgb reflectance" [ 0.8 0.8 0.8 ]')
    p = inner(s.tree, "r")["params"]
    assert p["eta"] == 1.0 and p["k"] == pytest.approx(4.0)  # k = 2 sqrt(r)/sqrt(1-r) (materials.h)
    f0 = ((p["eta"] - 1) ** 2 + p["k"] ** 2) / ((p["eta"] + 1) ** 2 + p["k"] ** 2)
    assert f0 == pytest.approx(0.8)


def test_dielectric_ior_one_and_float_eta(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "g" "string type" "dielectric" "float eta" [ 1 ]\n'
                     'MakeNamedMaterial "t" "string type" "thindielectric"')
    assert s.tree["materials"]["g"]["params"]["int_ior"] == 1.0
    assert s.tree["materials"]["t"]["params"]["int_ior"] == 1.5
    nodes, _ = export(s)
    assert pv(nodes["g"], "eta") == 1.0 and nodes["t"].type == "thindielectric"


def test_mix_amount_is_the_weight_of_the_second_material(tmp_path):
    # materials.h MixMaterial::ChooseMaterial: `amt < u ? materials[0] : materials[1]`: B with probability amount.
    s = v4(tmp_path, 'MakeNamedMaterial "a" "string type" "diffuse"\nMakeNamedMaterial "b" "string type" "conductor"\n'
                     'MakeNamedMaterial "m" "string type" "mix" "string materials" [ "a" "b" ] "float amount" [ 0.25 ]')
    blend = s.tree["materials"]["m"]
    assert blend["type"] == "blend" and blend["params"]["weight"] == 0.25
    assert blend["params"]["bsdf_a"] == {"ref": "a"} and blend["params"]["bsdf_b"] == {"ref": "b"}
    nodes, _ = export(s)
    assert pv(nodes["m"], "materials") == ["a", "b"] and pv(nodes["m"], "amount") == 0.25


def test_coateddiffuse_is_the_layered_plastic(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "p" "string type" "coateddiffuse" "rgb reflectance" [ 0.2 0.3 0.4 ] "float roughness" [ 0.04 ]')
    p = inner(s.tree, "p")
    assert p["type"] == "plastic" and p["params"]["alpha"] == pytest.approx(0.2)
    assert p["params"]["int_ior"] == 1.5 and p["params"]["diffuse_reflectance"] == {"rgb": [0.2, 0.3, 0.4]}
    nodes, _ = export(s)
    assert nodes["p"].type == "coateddiffuse" and pv(nodes["p"], "roughness") == 0.04
    assert pv(nodes["p"], "remaproughness") is True
    assert p["params"]["layer_model"] == "random_walk"
    assert not [e for e in _.entries if e.param == "layer_model"]  # pbrt-v4 to pbrt-v4 keeps the model


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6", "tungsten"])
def test_coateddiffuse_to_a_closed_form_plastic_is_reported(tmp_path, target):
    """pbrt-v4's random-walk coat and Mitsuba's or Tungsten's closed-form plastic differ (Bitterli's coffee: +33% red
    in Mitsuba 3), so the report says so; the other targets' plastic fallbacks report their own approximation."""
    s = v4(tmp_path, 'MakeNamedMaterial "p" "string type" "coateddiffuse" "rgb reflectance" [ 0.7 0.2 0.1 ]')
    transpiler.save(s, tmp_path / target, target)
    hits = [e for e in s.report.entries if e.param == "layer_model"]
    assert [(e.status, e.element) for e in hits] == [("approximated", "material (plastic)")]
    assert "random walk" in hits[0].reason


def test_displacement_and_normalmap_become_wrappers_and_come_back(tmp_path):
    (tmp_path / "n.png").write_bytes(b"")
    s = v4(tmp_path, 'Texture "b" "float" "constant" "float value" [ 0.1 ]\n'
                     'MakeNamedMaterial "d" "string type" "diffuse" "texture displacement" "b" "string normalmap" "n.png"')
    tree = s.tree
    assert tree["materials"]["d"]["type"] == "normalmap"
    assert tree["materials"][tree["materials"]["d"]["params"]["bsdf"]["ref"]]["type"] == "bumpmap"
    nodes, _ = export(s)
    assert nodes["d"].type == "diffuse" and pv(nodes["d"], "displacement") == {"texture": "b"}
    assert pv(nodes["d"], "normalmap")["file"].endswith("n.png")


def test_other_v4_materials_import(tmp_path):
    (tmp_path / "x.bsdf").write_bytes(b"")
    s = v4(tmp_path, 'MakeNamedMaterial "ms" "string type" "measured" "string filename" "x.bsdf"\n'
                     'MakeNamedMaterial "ss" "string type" "subsurface" "string name" "Skin1"\n'
                     'MakeNamedMaterial "h" "string type" "hair" "float eumelanin" [ 0.3 ]\n'
                     'MakeNamedMaterial "dt" "string type" "diffusetransmission" "float scale" [ 2 ] "rgb transmittance" [ 0.3 0.3 0.3 ]\n'
                     'MakeNamedMaterial "i" "string type" "interface"\n'
                     'MakeNamedMaterial "cc" "string type" "coatedconductor" "float interface.roughness" [ 0.01 ]')
    t = s.tree["materials"]
    assert inner(s.tree, "ms")["type"] == "measured"
    assert t["ss"]["params"]["preset"] == "Skin1" and t["ss"]["params"]["eta"] == 1.33
    assert t["h"]["params"]["eumelanin"] == 0.3 and t["h"]["params"]["eta"] == 1.55
    assert t["dt"]["params"]["transmittance"] == pytest.approx(0.6) and t["dt"]["params"]["reflectance"] == pytest.approx(0.5)
    assert t["i"]["type"] == "null"
    cc = inner(s.tree, "cc")["params"]
    assert cc["interface_alpha_u"] == pytest.approx(0.1) and cc["conductor_eta"] == {"named": "metal-Cu-eta"}
    nodes, report = export(s)
    assert {nodes[k].type for k in ("ms", "ss", "h", "dt", "i", "cc")} == {
        "measured", "subsurface", "hair", "diffusetransmission", "interface", "coatedconductor"}
    assert pv(nodes["dt"], "scale") == 1 and pv(nodes["dt"], "transmittance") == pytest.approx(0.6)


def test_measured_becomes_a_reported_gray_diffuse_in_pbrt_v3(tmp_path):
    """pbrt-v3 cannot read pbrt-v4's RGL .bsdf files: the fallback keeps the geometry visible."""
    (tmp_path / "x.bsdf").write_bytes(b"")
    s = v4(tmp_path, 'MakeNamedMaterial "ms" "string type" "measured" "string filename" "x.bsdf"')
    report = Report()
    Exporter(load_table("pbrt-v3"), s.tree, report).run()
    hits = [e for e in report.entries if e.converter == "fallbacks.materials.measured_to_diffuse"]
    assert hits and hits[0].status == "approximated" and "measured" in hits[0].element


# -- export from pbrt-v3 canonical trees: v3 defaults made explicit -------------------------------------------

def test_v3_plastic_defaults_become_explicit_v4_values(tmp_path):
    s = v3(tmp_path, 'MakeNamedMaterial "p" "string type" "plastic"')
    alpha = inner(s.tree, "p")["params"]["alpha"]
    assert alpha == pytest.approx(0.4621, abs=1e-3)  # v3 roughness 0.1 through the polynomial (pbrt-v3 microfacet.h)
    nodes, report = export(s)
    n = nodes["p"]
    assert n.type == "coateddiffuse"
    assert equal(pv(n, "reflectance"), 0.25)  # v3 Kd 0.25, not v4's 0.5
    assert pv(n, "remaproughness") is True and pv(n, "roughness") == pytest.approx(alpha ** 2, rel=1e-14)
    assert any(e.converter == "fallbacks.materials.plastic_additive_to_coateddiffuse" and e.status == "approximated"
               for e in report.entries)


def test_v3_metal_default_roughness_and_mirror(tmp_path):
    s = v3(tmp_path, 'MakeNamedMaterial "m" "string type" "metal"\nMakeNamedMaterial "r" "string type" "mirror"')
    alpha = inner(s.tree, "m")["params"]["alpha_u"]
    assert alpha == pytest.approx(0.1389, abs=1e-3)  # v3 roughness 0.01 (pbrt-v3 microfacet.h)
    nodes, _ = export(s)
    assert pv(nodes["m"], "roughness") == pytest.approx(alpha ** 2, rel=1e-14)
    assert pv(nodes["m"], "eta") == {"native": "named", "value": "metal-Cu-eta"}
    r = nodes["r"]
    assert r.type == "conductor" and equal(pv(r, "reflectance"), 0.9) and pv(r, "roughness") == 0.0
    assert "eta" not in r.params and "k" not in r.params  # reflectance with eta/k is fatal in pbrt-v4


def test_v3_mix_keeps_its_weights(tmp_path):
    s = v3(tmp_path, 'MakeNamedMaterial "a" "string type" "matte"\nMakeNamedMaterial "b" "string type" "glass"\n'
                     'MakeNamedMaterial "m" "string type" "mix" "rgb amount" [ 0.3 0.3 0.3 ] '
                     '"string namedmaterial1" "a" "string namedmaterial2" "b"')
    nodes, _ = export(s)
    # v3: 0.3 a + 0.7 b. v4 picks materials[1] with probability amount: [b, a] with 0.3.
    assert pv(nodes["m"], "materials") == ["b", "a"] and pv(nodes["m"], "amount") == pytest.approx(0.3)


def test_v3_matte_sigma_is_reported_and_glass_index_one(tmp_path):
    s = v3(tmp_path, 'MakeNamedMaterial "d" "string type" "matte" "float sigma" [ 20 ]\n'
                     'MakeNamedMaterial "g" "string type" "glass" "float index" [ 1 ]')
    nodes, report = export(s)
    assert nodes["d"].type == "diffuse" and "sigma" not in nodes["d"].params
    assert any(e.param == "sigma" and e.status == "approximated" for e in report.entries)
    assert pv(nodes["g"], "eta") == 1.0 and pv(nodes["g"], "roughness") == 0.0


def test_v3_substrate_uber_translucent(tmp_path):
    s = v3(tmp_path, 'MakeNamedMaterial "s" "string type" "substrate" "rgb Ks" [ 0.04 0.04 0.04 ]\n'
                     'MakeNamedMaterial "u" "string type" "uber" "rgb Ks" [ 0 0 0 ]\n'
                     'MakeNamedMaterial "t" "string type" "translucent"')
    nodes, _ = export(s)
    assert nodes["s"].type == "coateddiffuse" and pv(nodes["s"], "eta") == pytest.approx(1.5)  # F0 0.04 <-> IOR 1.5
    assert nodes["u"].type == "diffuse"  # Ks 0, as --upgrade does
    t = nodes["t"]
    assert t.type == "diffusetransmission"
    assert pv(t, "reflectance") == pytest.approx(0.125) and pv(t, "transmittance") == pytest.approx(0.125)


def test_bumpmap_becomes_displacement(tmp_path):
    s = v3(tmp_path, 'Texture "b" "float" "constant" "float value" [ 0.5 ]\n'
                     'MakeNamedMaterial "d" "string type" "matte" "texture bumpmap" "b"')
    nodes, _ = export(s)
    assert pv(nodes["d"], "displacement") == {"texture": "b"}


# -- export from Mitsuba 0.6 canonical trees ----------------------------------------------------------------

def test_mitsuba_alpha_and_layered_plastic(tmp_path):
    s = mitsuba(tmp_path, '<bsdf type="roughconductor" id="c"><float name="alpha" value="0.1"/>'
                          '<string name="distribution" value="ggx"/></bsdf>'
                          '<bsdf type="roughplastic" id="p"><float name="alpha" value="0.1"/></bsdf>'
                          '<bsdf type="conductor" id="m"><string name="material" value="none"/></bsdf>')
    nodes, report = export(s)
    assert pv(nodes["c"], "roughness") == 0.01 and pv(nodes["c"], "remaproughness") is True
    assert nodes["p"].type == "coateddiffuse" and pv(nodes["p"], "roughness") == 0.01
    assert [(e.status, e.reason.split(" (")[0]) for e in report.entries if e.param == "layer_model"] == [
        ("approximated", "pbrt-v4's coateddiffuse follows light through the coat by a random walk")]
    assert pv(nodes["p"], "eta") == pytest.approx(1.49 / 1.000277)
    # A perfect mirror (eta 0, k 1, no reflectance factor) stays eta 0 / k 1.
    assert pv(nodes["m"], "eta") == 0.0 and pv(nodes["m"], "k") == 1.0


def test_mitsuba_metal_pbrt_v4_lacks_is_reduced_to_rgb(tmp_path):
    s = mitsuba(tmp_path, '<bsdf type="conductor" id="c"><string name="material" value="Cr"/></bsdf>')
    nodes, report = export(s)
    assert "rgb" in pv(nodes["c"], "eta")
    assert any(e.converter == "pbrt_v4.materials.conductor_eta_to_pbrt4" and e.status == "approximated" for e in report.entries)


def test_mitsuba_coating_blend_mixture_mask_difftrans(tmp_path):
    s = mitsuba(tmp_path, '<bsdf type="coating" id="cc"><bsdf type="conductor"><string name="material" value="Au"/></bsdf></bsdf>'
                          '<bsdf type="coating" id="cd"><bsdf type="diffuse"/></bsdf>'
                          '<bsdf type="mask" id="mk"><float name="opacity" value="0.5"/><bsdf type="diffuse"/></bsdf>'
                          '<bsdf type="difftrans" id="dt"/>'
                          '<bsdf type="blendbsdf" id="bl"><float name="weight" value="0.7"/><ref id="cd"/><ref id="dt"/></bsdf>'
                          '<bsdf type="mixturebsdf" id="mx"><string name="weights" value="0.2, 0.3, 0.5"/>'
                          '<bsdf type="diffuse"/><bsdf type="conductor"/><bsdf type="dielectric"/></bsdf>')
    nodes, report = export(s)
    assert nodes["cc"].type == "coatedconductor"
    assert pv(nodes["cc"], "conductor.eta") == {"native": "named", "value": "metal-Au-eta"}
    assert pv(nodes["cc"], "interface.eta") == pytest.approx(1.5046 / 1.000277)
    assert nodes["cd"].type == "coateddiffuse"
    assert nodes["mk"].type == "diffuse"
    assert any(e.converter == "fallbacks.materials.mask_to_base" and "opacity 0.5" in (e.reason or "") for e in report.entries)
    assert nodes["dt"].type == "diffusetransmission" and pv(nodes["dt"], "reflectance") == 0
    assert pv(nodes["bl"], "materials") == ["cd", "dt"] and pv(nodes["bl"], "amount") == 0.7
    outer = nodes["mx"]
    assert outer.type == "mix" and pv(outer, "amount") == pytest.approx(0.5)
    first = nodes[pv(outer, "materials")[0]]
    assert first.type == "mix" and pv(first, "amount") == pytest.approx(0.6)  # 0.2 a + 0.3 b + 0.5 c


def test_written_file_passes_the_pbrt_v4_parameter_check(tmp_path):
    from transpiler.pbrt4_check import check_file

    s = v3(tmp_path, 'MakeNamedMaterial "p" "string type" "plastic"\nMakeNamedMaterial "m" "string type" "metal"\n'
                     'MakeNamedMaterial "r" "string type" "mirror"\nMakeNamedMaterial "t" "string type" "translucent"\n'
                     'MakeNamedMaterial "x" "string type" "mix" "string namedmaterial1" "p" "string namedmaterial2" "m"\n'
                     'NamedMaterial "x"\nShape "sphere"')
    s.tree["film"] = {"class": "film", "type": "image", "params": {"width": 16, "height": 16}}
    out = transpiler.save(s, tmp_path / "out", "pbrt-v4")
    assert check_file(out) == []
    assert math.isfinite(float(out.read_text().split('"float roughness" [ ')[1].split()[0]))


def test_sampled_spectrum_eta_becomes_its_value_at_587nm(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "g" "string type" "dielectric" "spectrum eta" [ 400 1.6 800 1.4 ]')
    g = s.tree["materials"]["g"]["params"]
    assert g["int_ior"] == pytest.approx(1.6 - 0.2 * (187.6 / 400))
    assert any(e.param == "eta" and e.status == "approximated" for e in s.report.entries)


def test_diffusetransmission_scale_on_a_texture_is_kept(tmp_path):
    s = v4(tmp_path, 'Texture "t" "spectrum" "constant" "rgb value" [ 0.5 0.5 0.5 ]\n'
                     'MakeNamedMaterial "dt" "string type" "diffusetransmission" "texture reflectance" "t" '
                     '"texture transmittance" "t" "float scale" [ 0.5 ]')
    p = s.tree["materials"]["dt"]["params"]
    assert p == {"scale": 0.5, "reflectance": {"texture": "t"}, "transmittance": {"texture": "t"}}
    # (the file's absent Sampler is pbrt-v4's zsobol, read as Sobol' and reported: not this material's)
    assert not [e for e in s.report.entries if e.status in ("approximated", "dropped") and "sampler" not in e.element]
    nodes, _ = export(s)
    assert pv(nodes["dt"], "scale") == 0.5 and pv(nodes["dt"], "reflectance") == {"texture": "t"}


def test_textured_alpha_is_written_without_remapping(tmp_path):
    s = mitsuba(tmp_path, '<texture type="checkerboard" id="t"/>'
                          '<bsdf type="roughconductor" id="c"><ref name="alpha" id="t"/>'
                          '<string name="distribution" value="ggx"/></bsdf>')
    nodes, report = export(s)
    assert pv(nodes["c"], "remaproughness") is False and pv(nodes["c"], "roughness") == {"texture": "t"}
    assert not [e for e in report.entries if e.status == "approximated" and e.param == "alpha_u,alpha_v"]


ROUND_TRIP = """Texture "ck" "spectrum" "checkerboard" "float uscale" [ 4 ] "rgb tex1" [ 1 0 0 ]
Texture "bump" "float" "fbm" "integer octaves" [ 4 ]
MakeNamedMaterial "d" "string type" "diffuse" "texture reflectance" "ck" "texture displacement" "bump"
MakeNamedMaterial "cu" "string type" "conductor" "float roughness" [ 0.09 ]
MakeNamedMaterial "au" "string type" "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k" "float uroughness" [ 0.01 ] "float vroughness" [ 0.04 ]
MakeNamedMaterial "refl" "string type" "conductor" "rgb reflectance" [ 0.8 0.8 0.8 ]
MakeNamedMaterial "g" "string type" "dielectric" "spectrum eta" "glass-BK7" "float roughness" [ 0.25 ]
MakeNamedMaterial "g2" "string type" "dielectric" "float eta" [ 1.33 ] "bool remaproughness" false "float roughness" [ 0.3 ]
MakeNamedMaterial "cd" "string type" "coateddiffuse" "rgb reflectance" [ 0.2 0.3 0.4 ] "float roughness" [ 0.04 ] "float thickness" [ 0.1 ]
MakeNamedMaterial "cc" "string type" "coatedconductor" "float interface.roughness" [ 0.01 ] "spectrum conductor.eta" "metal-Ag-eta" "spectrum conductor.k" "metal-Ag-k"
MakeNamedMaterial "dt" "string type" "diffusetransmission" "float scale" [ 2 ] "rgb transmittance" [ 0.3 0.3 0.3 ]
MakeNamedMaterial "mx" "string type" "mix" "string materials" [ "d" "cu" ] "float amount" [ 0.25 ]
MakeNamedMaterial "ss" "string type" "subsurface" "string name" "Skin1"
MakeNamedMaterial "hr" "string type" "hair" "float eumelanin" [ 0.3 ]
MakeNamedMaterial "if" "string type" "interface"
NamedMaterial "mx"
Shape "sphere"
"""


def test_pbrt_v4_round_trip_keeps_every_material(tmp_path):
    from transpiler.pbrt4_check import check_file

    a = v4(tmp_path, ROUND_TRIP)
    out = transpiler.save(a, tmp_path / "out", "pbrt-v4")
    assert check_file(out) == []
    b = transpiler.load(out, "pbrt-v4")
    for mid in ("d", "cu", "au", "refl", "g", "g2", "cd", "cc", "dt", "mx", "ss", "hr", "if"):
        ma, mb = inner(a.tree, mid), inner(b.tree, mid)
        assert ma["type"] == mb["type"], mid
        assert ma["params"].keys() == mb["params"].keys(), mid
        for k, v in ma["params"].items():
            if isinstance(v, dict) and "ref" in v:
                continue  # inner ids are generated
            assert equal(v, mb["params"][k], 1e-12), (mid, k, v, mb["params"][k])
    assert not [e for e in b.report.entries if e.status in ("approximated", "dropped") and "material" in e.element]


# -- the pbrt-v4 material fallbacks on hand-built canonical elements ----------------------------------------

def fb(name):
    return converters.get(f"fallbacks.materials.{name}").func


def mat(type_, id_=None, **params):
    return {"class": "material", "type": type_, "id": id_, "params": params}


def test_fallback_plastic_additive_keeps_kd_and_alpha():
    out, detail = fb("plastic_additive_to_coateddiffuse")(mat("plastic_additive", "p", diffuse_reflectance=0.25,
                                                             specular_reflectance=0.25, alpha=0.4621), {})
    assert out["type"] == "plastic" and out["params"]["diffuse_reflectance"] == 0.25
    assert out["params"]["alpha"] == pytest.approx(0.4621) and out["params"]["int_ior"] == 1.5
    assert out["params"]["nonlinear"] is True and "Ks 0.25 dropped" in detail


def test_fallback_substrate_ior_from_ks_and_anisotropy_kept():
    out, detail = fb("substrate_to_coateddiffuse")(mat("substrate", "s", diffuse_reflectance=0.5,
                                                       specular_reflectance=0.04, alpha_u=0.1, alpha_v=0.4), {})
    assert out["params"]["int_ior"] == pytest.approx(1.5)
    assert (out["params"]["alpha_u"], out["params"]["alpha_v"]) == (0.1, 0.4)
    assert out["params"]["alpha"] == pytest.approx(0.2)


def test_fallback_coating_over_twosided_conductor_and_over_other():
    scene = {"materials": {"ts": mat("twosided", "ts", bsdf={"ref": "c"}),
                           "c": mat("conductor", "c", eta={"named": "metal-Au-eta"}, k={"named": "metal-Au-k"},
                                    alpha_u=0.2, alpha_v=0.2),
                           "g": mat("dielectric", "g", int_ior=1.5)}}
    out, _ = fb("coating_to_coated")(mat("coating", "x", bsdf={"ref": "ts"}, int_ior=1.5, ext_ior=1.0, alpha=0.1), scene)
    assert out["type"] == "coatedconductor" and out["params"]["conductor_eta"] == {"named": "metal-Au-eta"}
    assert out["params"]["conductor_alpha_u"] == 0.2 and out["params"]["interface_alpha_u"] == 0.1
    out, detail = fb("coating_to_coated")(mat("coating", "y", bsdf={"ref": "g"}), scene)
    assert out["type"] == "dielectric" and out["id"] == "y" and "dropped" in detail


def test_fallback_uber_reports_what_it_drops():
    out, detail = fb("uber_to_coateddiffuse")(mat("uber", "u", diffuse_reflectance=0.3, specular_reflectance=0.25,
                                                 mirror_reflectance=0.1, transmittance=0.0, opacity=0.5,
                                                 alpha_u=0.2, alpha_v=0.2, eta=1.4), {})
    assert out["type"] == "plastic" and out["params"]["int_ior"] == 1.4
    assert "Kr 0.1" in detail and "opacity 0.5" in detail and "Kt" not in detail


def test_fallbacks_for_other_targets():
    out, _ = fb("coatedconductor_to_conductor")(mat("coatedconductor", "c", interface_eta=1.5,
                                                    conductor_eta={"named": "metal-Ag-eta"}, conductor_k={"named": "metal-Ag-k"},
                                                    conductor_alpha_u=0.1, conductor_alpha_v=0.1), {})
    assert out["type"] == "conductor" and out["params"]["eta"] == {"named": "metal-Ag-eta"}
    out, _ = fb("measured_to_diffuse")(mat("measured", "m", filename={"file": "/x.bsdf"}), {})
    assert out["type"] == "diffuse" and out["params"]["reflectance"] == 0.5


def test_brass_becomes_rgb_so_every_target_can_take_it(tmp_path):
    s = v4(tmp_path, 'MakeNamedMaterial "b" "string type" "conductor" "spectrum eta" "metal-CuZn-eta" "spectrum k" "metal-CuZn-k"')
    p = inner(s.tree, "b")["params"]
    assert p["eta"]["rgb"] == pytest.approx([0.4184, 0.5199, 1.1231], abs=1e-4)  # D65 reduction (spectrum.py)
    assert any(e.param == "eta" and e.status == "approximated" for e in s.report.entries)
    transpiler.save(s, tmp_path / "v3", "pbrt-v3")  # no unknown-conductor error


def test_fallback_coatedconductor_to_coating_for_mitsuba_tables():
    scene = {"materials": {}}
    out, _ = fb("coatedconductor_to_coating")(mat("coatedconductor", "cc", interface_eta=1.5, interface_alpha_u=0.1,
                                                  interface_alpha_v=0.1, conductor_eta={"named": "metal-Au-eta"},
                                                  conductor_k={"named": "metal-Au-k"}, conductor_alpha_u=0.0,
                                                  conductor_alpha_v=0.0, thickness=0.01), scene)
    assert out["type"] == "coating" and out["params"]["alpha"] == 0.1 and out["params"]["int_ior"] == 1.5
    base = scene["materials"][out["params"]["bsdf"]["ref"]]
    assert base["type"] == "conductor" and base["params"]["eta"] == {"named": "metal-Au-eta"}


def test_albedo_above_one_is_clamped_for_pbrt_v4(tmp_path):
    # pbrt-v4 refuses an rgb albedo > 1 (paramdict.cpp) and clamps scale x value to [0, 1] (materials.h).
    s = v3(tmp_path, 'MakeNamedMaterial "d" "string type" "matte" "rgb Kd" [ 1.2 0.5 0.1 ]')
    nodes, report = export(s)
    assert pv(nodes["d"], "reflectance") == {"rgb": [1.0, 0.5, 0.1]}
    assert any(e.converter == "pbrt_v4.materials.albedo_to_pbrt4" and e.status == "approximated" for e in report.entries)
    t = v4(tmp_path, 'MakeNamedMaterial "dt" "string type" "diffusetransmission" "float scale" [ 2 ] '
                     '"rgb transmittance" [ 0.6 0.6 0.6 ]')
    assert t.tree["materials"]["dt"]["params"]["transmittance"] == pytest.approx(1.2)
    nodes, _ = export(t)
    assert equal(pv(nodes["dt"], "transmittance"), 1.0) and pv(nodes["dt"], "scale") == 1


def test_translucent_with_a_textured_factor_keeps_kd_and_says_so():
    """A textured `reflect` cannot be multiplied into Kd here: Kd is kept, and the detail says the
    factor was not applied (a Lux mattetranslucent scene has one; it used to crash)."""
    e = {"class": "material", "type": "translucent", "id": "t",
         "params": {"diffuse": {"rgb": [0.5, 0.4, 0.3]}, "reflect": {"texture": "r"}, "transmit": 0.5}}
    out, detail = conv("fallbacks.materials.translucent_to_pbrt4_difftrans")(e, {"materials": {}, "textures": {}})
    assert out["type"] == "difftrans"
    assert out["params"]["reflectance"] == {"rgb": [0.5, 0.4, 0.3]}
    assert out["params"]["transmittance"] == {"rgb": [0.25, 0.2, 0.15]}
    assert "not applied" in detail

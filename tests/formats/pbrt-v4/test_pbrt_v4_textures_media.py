"""pbrt-v4 textures and media (rules/pbrt-v4.textures.yaml, rules/pbrt-v4.media.yaml): import from small
pbrt-v4 snippets, export to pbrt-v4 from pbrt-v3 and Mitsuba 0.6 canonical trees, exact values.
Facts: mmp/pbrt-v4 src/pbrt/textures.cpp, media.cpp."""
from __future__ import annotations

import numpy as np
import pytest

import transpiler
from transpiler import converters
from transpiler.engine.exporter import Exporter
from transpiler.engine.tables import load_table
from transpiler.converters.common.values import equal
from transpiler.report import Report

from snippets import mitsuba, v3, v4

converters.load_all()


def export(tree: dict, fmt: str = "pbrt-v4"):
    report = Report()
    native = Exporter(load_table(fmt), tree, report).run()
    return {(n.kind, n.id): n for n in native.nodes}, report


def pv(node, name):
    return node.params[name].value


def tex(tmp_path, name: str):
    (tmp_path / name).write_bytes(b"")
    return name


# -- textures ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("file,encoding,gamma", [
    ("a.png", None, "srgb"), ("a.exr", None, 1.0), ("a.png", "linear", 1.0), ("a.png", "gamma 2.2", 2.2),
    ("a.png", "sRGB", "srgb"),
])
def test_imagemap_encoding(tmp_path, file, encoding, gamma):
    tex(tmp_path, file)
    enc = f' "string encoding" "{encoding}"' if encoding else ""
    s = v4(tmp_path, f'Texture "t" "spectrum" "imagemap" "string filename" "{file}"{enc}')
    assert s.tree["textures"]["t"]["params"]["gamma"] == gamma
    nodes, _ = export(s.tree)
    want = {"srgb": "sRGB", 1.0: "linear", 2.2: "gamma 2.2"}[gamma]
    assert pv(nodes[("texture", "t")], "encoding") == want


def test_imagemap_jpeg_is_always_srgb_in_pbrt_v4(tmp_path):
    tex(tmp_path, "a.jpg")
    s = v4(tmp_path, 'Texture "t" "spectrum" "imagemap" "string filename" "a.jpg" "string encoding" "linear"')
    assert s.tree["textures"]["t"]["params"]["gamma"] == "srgb"
    assert any(e.status == "approximated" and e.param == "encoding" for e in s.report.entries)


def test_imagemap_parameters_both_ways(tmp_path):
    tex(tmp_path, "a.png")
    s = v4(tmp_path, 'Texture "t" "float" "imagemap" "string filename" "a.png" "string filter" "point" '
                     '"string wrap" "octahedralsphere" "float scale" [ 2 ] "bool invert" true "float maxanisotropy" [ 4 ] '
                     '"float uscale" [ 3 ] "float vscale" [ 5 ] "float udelta" [ 0.25 ] "float vdelta" [ 0.5 ]')
    p = s.tree["textures"]["t"]["params"]
    assert (p["filter"], p["wrap"], p["scale"], p["invert"], p["max_anisotropy"]) == ("nearest", "octahedralsphere", 2, True, 4)
    assert (p["uscale"], p["vscale"], p["uoffset"], p["voffset"]) == (3, 5, 0.25, 0.5)
    nodes, _ = export(s.tree)
    n = nodes[("texture", "t")]
    assert (pv(n, "filter"), pv(n, "wrap"), pv(n, "invert")) == ("point", "octahedralsphere", True)
    assert (pv(n, "uscale"), pv(n, "vscale"), pv(n, "udelta"), pv(n, "vdelta")) == (3, 5, 0.25, 0.5)


def test_v3_imagemap_gamma_and_filter_reach_v4(tmp_path):
    tex(tmp_path, "a.png")
    tex(tmp_path, "b.png")
    s = v3(tmp_path, 'Texture "t" "color" "imagemap" "string filename" "a.png"\n'
                     'Texture "u" "color" "imagemap" "string filename" "b.png" "bool gamma" "false" "bool trilinear" "true"')
    nodes, _ = export(s.tree)
    assert (pv(nodes[("texture", "t")], "encoding"), pv(nodes[("texture", "t")], "filter")) == ("sRGB", "ewa")
    assert (pv(nodes[("texture", "u")], "encoding"), pv(nodes[("texture", "u")], "filter")) == ("linear", "trilinear")


def test_mitsuba_bitmap_mirror_wrap_is_approximated(tmp_path):
    tex(tmp_path, "a.png")
    s = mitsuba(tmp_path, '<texture type="bitmap" id="t"><string name="filename" value="a.png"/>'
                          '<string name="wrapMode" value="mirror"/></texture>')
    nodes, report = export(s.tree)
    assert pv(nodes[("texture", "t")], "wrap") == "repeat"
    assert any(e.converter == "pbrt_v4.materials.wrap_to_pbrt4" and e.status == "approximated" for e in report.entries)


def test_checkerboard_scale_halved_and_back(tmp_path):
    s = v4(tmp_path, 'Texture "c" "spectrum" "checkerboard" "float uscale" [ 4 ] "float udelta" [ 1 ] "rgb tex1" [ 1 0 0 ]')
    p = s.tree["textures"]["c"]["params"]
    assert p["uscale"] == 2.0 and p["uoffset"] == 0.5 and p["color0"] == {"rgb": [1.0, 0.0, 0.0]}
    nodes, _ = export(s.tree)
    n = nodes[("texture", "c")]
    assert pv(n, "uscale") == 4.0 and pv(n, "udelta") == 1.0 and pv(n, "vscale") == 1.0


def test_3d_textures_keep_their_texture_space(tmp_path):
    s = v4(tmp_path, 'AttributeBegin\nTranslate 1 2 3\nTexture "f" "float" "fbm" "integer octaves" [ 4 ]\n'
                     'Texture "c3" "spectrum" "checkerboard" "integer dimension" [ 3 ]\nAttributeEnd\n'
                     'Texture "w" "float" "wrinkled"\nTexture "wi" "float" "windy"\n'
                     'Texture "m" "spectrum" "marble" "float variation" [ 0.5 ]')
    t = s.tree["textures"]
    assert t["f"]["params"]["octaves"] == 4 and t["f"]["params"]["roughness"] == 0.5
    assert np.allclose(np.asarray(t["f"]["params"]["to_world"])[:3, 3], [1, 2, 3])
    assert t["c3"]["params"]["dimension"] == 3 and "uscale" not in t["c3"]["params"]
    assert t["m"]["params"]["variation"] == 0.5 and t["m"]["params"]["scale"] == 1
    assert {t[k]["type"] for k in ("w", "wi")} == {"wrinkled", "windy"}
    nodes, _ = export(s.tree)
    f = nodes[("texture", "f")]
    assert np.allclose(f.transform[:3, 3], [1, 2, 3]) and pv(f, "octaves") == 4
    assert nodes[("texture", "c3")].type == "checkerboard" and np.allclose(nodes[("texture", "c3")].transform[:3, 3], [1, 2, 3])


def test_scale_mix_constant_dots_bilerp_ptex(tmp_path):
    tex(tmp_path, "a.ptx")
    s = v4(tmp_path, 'Texture "k" "spectrum" "constant" "rgb value" [ 0.1 0.2 0.3 ]\n'
                     'Texture "s" "spectrum" "scale" "texture tex" "k" "float scale" [ 2 ]\n'
                     'Texture "x" "spectrum" "mix" "texture tex1" "k" "float amount" [ 0.3 ]\n'
                     'Texture "d" "spectrum" "dots" "rgb inside" [ 1 0 0 ] "string mapping" "spherical"\n'
                     'Texture "b" "float" "bilerp" "float v11" [ 4 ]\n'
                     'Texture "p" "spectrum" "ptex" "string filename" "a.ptx"')
    t = s.tree["textures"]
    assert t["s"]["params"] == {"value": {"texture": "k"}, "scale": 2}
    assert t["x"]["params"]["color0"] == {"texture": "k"} and t["x"]["params"]["color1"] == 1
    assert t["x"]["params"]["amount"] == 0.3
    assert t["d"]["params"]["mapping"] == "spherical" and t["d"]["params"]["inside"] == {"rgb": [1.0, 0.0, 0.0]}
    assert t["b"]["params"]["v11"] == 4 and t["b"]["params"]["v00"] == 0
    assert t["p"]["params"]["gamma"] == 2.2  # ptex default encoding "gamma 2.2"
    nodes, _ = export(s.tree)
    assert pv(nodes[("texture", "s")], "tex") == {"texture": "k"} and pv(nodes[("texture", "s")], "scale") == 2
    assert pv(nodes[("texture", "p")], "encoding") == "gamma 2.2"
    assert nodes[("texture", "d")].type == "dots" and pv(nodes[("texture", "d")], "mapping") == "spherical"


def test_directionmix_direction_is_in_world_space(tmp_path):
    s = v4(tmp_path, 'AttributeBegin\nRotate 90 0 0 1\n'
                     'Texture "dm" "spectrum" "directionmix" "vector3 dir" [ 1 0 0 ] "rgb tex1" [ 1 0 0 ]\nAttributeEnd')
    p = s.tree["textures"]["dm"]["params"]
    assert np.allclose(p["direction"], [0, 1, 0], atol=1e-12)  # dir transformed by the CTM (textures.cpp)
    assert p["color1"] == {"rgb": [1.0, 0.0, 0.0]} and p["color0"] == 1
    nodes, _ = export(s.tree)
    assert np.allclose(pv(nodes[("texture", "dm")], "dir"), [0, 1, 0], atol=1e-12)


def test_v3_scale_texture_with_a_colour_becomes_its_mean(tmp_path):
    s = v3(tmp_path, 'Texture "s" "color" "scale" "rgb tex1" [ 1 1 1 ] "rgb tex2" [ 0.2 0.4 0.6 ]')
    nodes, report = export(s.tree)
    assert pv(nodes[("texture", "s")], "scale") == pytest.approx(0.4)
    assert any(e.converter == "pbrt_v4.materials.gray_to_pbrt4" and e.status == "approximated" for e in report.entries)


# -- media --------------------------------------------------------------------------------------------------

def test_homogeneous_defaults_are_v4s_and_emission_is_scaled(tmp_path):
    s = v4(tmp_path, 'MakeNamedMedium "a" "string type" "homogeneous"\n'
                     'MakeNamedMedium "e" "string type" "homogeneous" "rgb sigma_a" [ 0.1 0.2 0.3 ] "float g" [ 0.5 ] '
                     '"rgb Le" [ 1 0.5 0 ] "float Lescale" [ 2 ] "float scale" [ 3 ]')
    a, e = s.tree["media"]["a"]["params"], s.tree["media"]["e"]["params"]
    assert (a["sigma_a"], a["sigma_s"], a["scale"], a["g"]) == (1, 1, 1, 0)  # media.cpp: 1 and 1 (not v3's)
    assert "emission" not in a
    assert e["emission"] == {"rgb": [2.0, 1.0, 0.0]} and e["g"] == 0.5 and e["scale"] == 3
    nodes, _ = export(s.tree)
    n = nodes[("medium", "e")]
    assert pv(n, "Lescale") == 1.0 and pv(n, "Le") == {"rgb": [2.0, 1.0, 0.0]}
    assert pv(n, "sigma_a") == {"rgb": [0.1, 0.2, 0.3]} and pv(n, "g") == 0.5


def test_homogeneous_preset_is_kept(tmp_path):
    s = v4(tmp_path, 'MakeNamedMedium "m" "string type" "homogeneous" "string preset" "Wholemilk" "float scale" [ 0.1 ]')
    p = s.tree["media"]["m"]["params"]
    assert p["preset"] == "Wholemilk" and "sigma_a" not in p and p["scale"] == 0.1
    nodes, _ = export(s.tree)
    n = nodes[("medium", "m")]
    assert pv(n, "preset") == "Wholemilk" and "sigma_a" not in n.params


def test_v3_homogeneous_defaults_are_written_explicitly(tmp_path):
    s = v3(tmp_path, 'MakeNamedMedium "fog" "string type" "homogeneous"')
    nodes, _ = export(s.tree)
    n = nodes[("medium", "fog")]
    assert equal(pv(n, "sigma_a"), {"rgb": [0.0011, 0.0024, 0.014]})
    assert equal(pv(n, "sigma_s"), {"rgb": [2.55, 3.21, 3.77]})


def test_mitsuba_homogeneous_reaches_v4(tmp_path):
    s = mitsuba(tmp_path, '<medium type="homogeneous" id="m"><rgb name="sigmaA" value="0.1 0.1 0.1"/>'
                          '<rgb name="sigmaS" value="0.5 0.5 0.5"/><float name="scale" value="2"/>'
                          '<phase type="hg"><float name="g" value="0.3"/></phase></medium>')
    nodes, _ = export(s.tree)
    n = nodes[("medium", "m")]
    assert n.type == "homogeneous" and pv(n, "g") == 0.3 and pv(n, "scale") == 2
    assert equal(pv(n, "sigma_s"), 0.5)


def test_uniformgrid_both_ways(tmp_path):
    s = v4(tmp_path, 'AttributeBegin\nTranslate 0 1 0\nMakeNamedMedium "g" "string type" "uniformgrid" '
                     '"float density" [ 0 1 2 3 4 5 6 7 ] "integer nx" [ 2 ] "integer ny" [ 2 ] "integer nz" [ 2 ] '
                     '"point3 p1" [ 2 2 2 ] "rgb sigma_s" [ 0.5 0.5 0.5 ]\nAttributeEnd')
    p = s.tree["media"]["g"]["params"]
    assert s.tree["media"]["g"]["type"] == "heterogeneous"
    assert list(np.asarray(p["density"])) == [0, 1, 2, 3, 4, 5, 6, 7] and (p["nx"], p["ny"], p["nz"]) == (2, 2, 2)
    assert p["p0"] == [0, 0, 0] and list(p["p1"]) == [2, 2, 2] and p["sigma_a"] == 1
    nodes, _ = export(s.tree)
    n = nodes[("medium", "g")]
    assert n.type == "uniformgrid" and list(np.asarray(pv(n, "density"))) == [0, 1, 2, 3, 4, 5, 6, 7]
    assert np.allclose(n.transform[:3, 3], [0, 1, 0])


def test_v3_heterogeneous_canonical_becomes_uniformgrid():
    # The element as a pbrt-v3 `heterogeneous` medium gives it (v3 defaults explicit), built by hand because
    # rules/pbrt-v3.textures.yaml still drops heterogeneous media on import.
    density = np.linspace(0, 1, 27)
    tree = {"version": 1, "materials": {}, "textures": {}, "lights": [], "shapes": [], "instances": [],
            "media": {"smoke": {"class": "medium", "type": "heterogeneous", "id": "smoke", "params": {
                "density": density, "nx": 3, "ny": 3, "nz": 3, "p0": [0, 0, 0], "p1": [1, 1, 1],
                "sigma_a": {"rgb": [0.0011, 0.0024, 0.014]}, "sigma_s": {"rgb": [2.55, 3.21, 3.77]}, "scale": 1, "g": 0,
                "to_world": np.eye(4)}}}}
    nodes, report = export(tree)
    n = nodes[("medium", "smoke")]
    assert n.type == "uniformgrid" and pv(n, "nx") == 3 and np.array_equal(pv(n, "density"), density)
    assert equal(pv(n, "sigma_s"), {"rgb": [2.55, 3.21, 3.77]})
    assert not [e for e in report.entries if e.status == "dropped"]


def test_rgbgrid_cloud_nanovdb(tmp_path):
    tex(tmp_path, "smoke.nvdb")
    s = v4(tmp_path, 'MakeNamedMedium "r" "string type" "rgbgrid" "integer nx" [ 2 ] '
                     '"rgb sigma_a" [ 0.1 0.2 0.3 0.4 0.5 0.6 ] "rgb sigma_s" [ 1 1 1 2 2 2 ]\n'
                     'MakeNamedMedium "c" "string type" "cloud" "float wispiness" [ 2 ]\n'
                     'MakeNamedMedium "v" "string type" "nanovdb" "string filename" "smoke.nvdb"')
    m = s.tree["media"]
    assert list(np.asarray(m["r"]["params"]["sigma_a"])) == pytest.approx([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert m["c"]["params"]["wispiness"] == 2 and m["c"]["params"]["frequency"] == 5
    assert m["v"]["params"]["grid_name"] == "density"
    nodes, _ = export(s.tree)
    assert list(np.asarray(pv(nodes[("medium", "r")], "sigma_s"))) == [1, 1, 1, 2, 2, 2]
    assert nodes[("medium", "v")].type == "nanovdb"
    # pbrt-v3 has none of them: reported as not convertible.
    _, report = export(s.tree, "pbrt-v3")
    for t in ("rgbgrid", "cloud", "nanovdb"):
        assert any(e.status == "dropped" and t in e.element and e.param is None for e in report.entries), t


def test_mitsuba_wrap_v_that_differs_is_reported(tmp_path):
    tex(tmp_path, "a.png")
    s = mitsuba(tmp_path, '<texture type="bitmap" id="t"><string name="filename" value="a.png"/>'
                          '<string name="wrapModeU" value="repeat"/><string name="wrapModeV" value="clamp"/></texture>')
    nodes, report = export(s.tree)
    n = nodes[("texture", "t")]
    assert pv(n, "wrap") == "repeat" and "wrap_v" not in n.params
    assert any(e.status == "approximated" and "one wrap mode" in (e.reason or "") for e in report.entries)


TEXTURES = """Texture "k" "spectrum" "constant" "rgb value" [ 0.1 0.2 0.3 ]
Texture "img" "spectrum" "imagemap" "string filename" "a.png" "string encoding" "gamma 2.2" "string filter" "trilinear" "string wrap" "clamp"
Texture "s" "spectrum" "scale" "texture tex" "k" "float scale" [ 2 ]
Texture "x" "spectrum" "mix" "texture tex1" "k" "float amount" [ 0.3 ]
Texture "c" "spectrum" "checkerboard" "float uscale" [ 4 ] "float vdelta" [ 0.5 ]
Texture "d" "float" "dots" "float inside" [ 0.7 ] "string mapping" "planar" "vector3 v1" [ 0 1 0 ] "vector3 v2" [ 0 0 1 ]
Texture "b" "spectrum" "bilerp" "rgb v11" [ 0.5 0.5 0 ]
Texture "f" "float" "fbm" "float roughness" [ 0.25 ]
Texture "m" "spectrum" "marble" "integer octaves" [ 3 ]
Texture "dm" "spectrum" "directionmix" "vector3 dir" [ 0 0 1 ]
MakeNamedMedium "h" "string type" "homogeneous" "rgb sigma_s" [ 0.2 0.3 0.4 ] "rgb Le" [ 0.5 0.5 0.5 ]
MakeNamedMedium "p" "string type" "homogeneous" "string preset" "Ketchup"
MakeNamedMedium "g" "string type" "uniformgrid" "float density" [ 0 1 ] "integer nx" [ 2 ] "float Lescale" [ 3 ] "rgb Le" [ 1 1 1 ]
MakeNamedMedium "cl" "string type" "cloud" "float frequency" [ 3 ]
"""


def test_pbrt_v4_round_trip_keeps_textures_and_media(tmp_path):
    from transpiler.pbrt4_check import check_file

    tex(tmp_path, "a.png")
    a = v4(tmp_path, TEXTURES)
    out = transpiler.save(a, tmp_path / "out", "pbrt-v4")
    assert check_file(out) == []
    b = transpiler.load(out, "pbrt-v4")
    for kind in ("textures", "media"):
        assert a.tree[kind].keys() == b.tree[kind].keys()
        for i, ea in a.tree[kind].items():
            eb = b.tree[kind][i]
            assert ea["type"] == eb["type"] and ea["params"].keys() == eb["params"].keys(), i
            for k, v in ea["params"].items():
                if k == "filename":
                    continue  # copied next to the output
                assert equal(v, eb["params"][k], 1e-12), (i, k, v, eb["params"][k])
    assert not [e for e in b.report.entries if e.status in ("approximated", "dropped") and e.element.startswith(("texture", "medium"))]

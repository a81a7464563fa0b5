"""LuxRender 1.x reader and import rules (issue 5): exact values from a small scene split over .lxs + .lxm +
.lxo, the texture helper, located errors, Lux's LookAt handedness against pbrt's, and the area light's
power normalisation at exact values."""
from __future__ import annotations

import math

import numpy as np
import pytest

from snippets import inner as _inner

import transpiler
from transpiler import transforms
from transpiler.converters import Approx
from transpiler.converters.luxrender import values as lux
from transpiler.errors import ParseError
from transpiler.formats import detect
from transpiler.readers.pbrt import read_pbrt

MAIN = """# test scene
LookAt 1 2 5  0 0 0  0 1 0
Camera "perspective" "float fov" [40] "float hither" [0.01] "float lensradius" [0.1] "float focaldistance" [4]
Film "fleximage" "integer xresolution" [200] "integer yresolution" [100] "integer haltspp" [64]
   "bool write_exr" ["true"] "float gamma" [2.2]
Sampler "lowdiscrepancy" "integer pixelsamples" [4]
SurfaceIntegrator "path" "integer maxdepth" [7]
VolumeIntegrator "multi"
PixelFilter "mitchell" "float B" [0.5] "float C" [0.25]
WorldBegin
Include "sub/scene-mat.lxm"
LightGroup "sun"
Include "sub/scene-geo.lxo"
WorldEnd
"""
MATS = """Texture "kdtex" "color" "constant" "color value" [0.1 0.2 0.3]
Texture "rough" "float" "imagemap" "string filename" ["r.png"] "float gamma" [2.0] "float gain" [3]
   "float uscale" [2] "string wrap" ["clamp"]
Texture "ior" "fresnel" "constant" "float value" [1.7]
MakeNamedMaterial "red" "string type" ["matte"] "color Kd" "kdtex" "float sigma" [10]
MakeNamedMaterial "shiny" "string type" ["glossy"] "color Kd" [0.5 0.5 0.5] "color Ks" [1 1 1]
   "float index" [1.5] "float uroughness" "rough" "float vroughness" [0.2]
MakeNamedMaterial "both" "string type" ["mix"] "string namedmaterial1" ["red"] "string namedmaterial2" ["shiny"]
   "float amount" [0.25]
MakeNamedMaterial "gold" "string type" ["metal"] "string name" ["gold"] "float uroughness" [0.05] "float vroughness" [0.05]
MakeNamedMaterial "clear" "string type" ["glass"] "float index" [1.45]
MakeNamedMaterial "pane" "string type" ["glass"] "bool architectural" ["true"]
MakeNamedMaterial "frosted" "string type" ["roughglass"] "float uroughness" [0.3] "float vroughness" [0.3]
MakeNamedVolume "fog" "homogeneous" "color sigma_a" [0.1 0.1 0.1] "color sigma_s" [0.5 0.5 0.5] "color g" [0.2 0.2 0.2]
"""
GEO = """AttributeBegin
  NamedMaterial "red"
  Interior "fog"
  Exterior "nowhere"
  Shape "trianglemesh" "point P" [0 0 0 1 0 0 1 1 0 0 1 0] "integer quadindices" [0 1 2 3]
     "float uv" [0 0 1 0 1 1 0 1]
AttributeEnd
AttributeBegin
  NamedMaterial "both"
  Translate 0 0 -1
  Scale 2 2 2
  AreaLightSource "area" "color L" [0.5 0.25 1] "float gain" [2]
  Shape "trianglemesh" "point P" [-1 -1 0 1 -1 0 1 1 0 -1 1 0] "integer triindices" [0 1 2 0 2 3]
AttributeEnd
AttributeBegin
  NamedMaterial "gold"
  AreaLightSource "area" "color L" [1 1 1] "float power" [0] "float gain" [3]
  Shape "sphere" "float radius" [0.5]
AttributeEnd
LightSource "point" "point from" [0 3 0] "color L" [2 2 2] "float gain" [1.5]
LightSource "infinite" "color L" [0.5 0.5 0.5]
PortalShape "trianglemesh" "point P" [0 0 0 1 0 0 1 1 0] "integer indices" [0 1 2]
"""


@pytest.fixture()
def scene_file(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "scene.lxs").write_text(MAIN)
    (tmp_path / "sub" / "scene-mat.lxm").write_text(MATS)
    (tmp_path / "sub" / "scene-geo.lxo").write_text(GEO)
    return tmp_path / "scene.lxs"


def test_detect_lux_suffixes(tmp_path):
    for name in ("a.lxs", "b.lxm", "c.lxo"):
        (tmp_path / name).write_text("")
        assert detect(tmp_path / name) == "luxrender"


def test_native_tree_texture_helper_and_includes(scene_file):
    native = read_pbrt(scene_file, "luxrender")
    assert [f.name for f in native.files] == ["scene.lxs", "scene-mat.lxm", "scene-geo.lxo"]
    mats = {n.id: n for n in native.nodes if n.kind == "material"}
    # The texture helper: one unbracketed string for a float parameter is a texture reference.
    assert mats["shiny"].params["uroughness"].type == "texture"
    assert mats["shiny"].params["uroughness"].value == "rough"
    # A constant texture is inlined as its value.
    assert mats["red"].params["Kd"].type == "rgb"
    assert mats["red"].params["Kd"].value.tolist() == [0.1, 0.2, 0.3]
    # A fresnel texture is kept with its data type.
    tex = {n.id: n for n in native.nodes if n.kind == "texture"}
    fres = {n.id: n for n in native.nodes if n.kind == "fresnel"}
    assert fres["ior"].extra["datatype"] == "fresnel" and "ior" not in tex
    # Bools are quoted strings; the volume integrator joins the integrator node.
    film = next(n for n in native.nodes if n.kind == "film")
    assert film.params["write_exr"].value is True
    integ = next(n for n in native.nodes if n.kind == "integrator")
    assert integ.params["volumeintegrator"].value == "multi"
    assert any(n.kind == "portal" for n in native.nodes)
    lights = [n for n in native.nodes if n.kind == "light"]
    assert lights[0].extra["lightgroup"] == "sun"
    # An undefined volume name is no volume (Lux warns), not an error.
    assert any("volume 'nowhere' is not defined" in w for w in native.extra["warnings"])


def test_imported_values(scene_file):
    scene = transpiler.load(scene_file)
    assert scene.format == "luxrender"
    t = scene.tree
    cam = t["camera"]["params"]
    # fov spans the shorter side (100 px): tan(fx/2) = tan(20 deg) * 200/100.
    assert cam["fov"] == pytest.approx(math.degrees(2 * math.atan(math.tan(math.radians(20)) * 2)), abs=1e-9)
    assert cam["near_clip"] == 0.01 and cam["lens_radius"] == 0.1 and cam["focus_distance"] == 4
    film = t["film"]["params"]
    assert (film["width"], film["height"], film["file_format"]) == (200, 100, "exr")
    assert t["sampler"]["params"]["sample_count"] == 64  # the film's haltspp
    assert t["integrator"]["type"] == "volpath" and t["integrator"]["params"]["max_bounces"] == 7
    assert t["filter"]["params"]["B"] == 0.5 and t["filter"]["params"]["C"] == 0.25
    red = _inner(t, "red")
    assert red["type"] == "diffuse" and red["params"]["reflectance"] == {"rgb": [0.1, 0.2, 0.3]}
    assert red["params"]["sigma"] == 10
    assert t["materials"]["red"]["type"] == "twosided"
    shiny = _inner(t, "shiny")
    assert shiny["type"] == "substrate"
    assert shiny["params"]["specular_reflectance"]["rgb"] == pytest.approx([0.04] * 3)  # ((1.5-1)/(1.5+1))^2
    assert shiny["params"]["alpha_u"] == {"texture": "rough"} and shiny["params"]["alpha_v"] == 0.2
    rough = t["textures"]["rough"]["params"]
    assert rough["scale"] == pytest.approx(9.0) and rough["gamma"] == 2.0  # (gain t)^gamma
    assert rough["wrap"] == "clamp" and rough["uscale"] == 2
    mix = t["materials"]["both"]
    assert mix["type"] == "blend" and mix["params"]["weight"] == 0.25
    assert mix["params"]["bsdf_a"] == {"ref": "red"} and mix["params"]["bsdf_b"] == {"ref": "shiny"}
    gold = _inner(t, "gold")
    assert gold["params"]["eta"] == {"named": "metal-Au-eta"} and gold["params"]["k"] == {"named": "metal-Au-k"}
    assert gold["params"]["alpha_u"] == 0.05 and gold["params"]["distribution"] == "ggx"
    assert t["materials"]["clear"]["type"] == "dielectric" and t["materials"]["clear"]["params"]["int_ior"] == 1.45
    assert t["materials"]["pane"]["type"] == "thindielectric"
    assert t["materials"]["frosted"]["params"]["alpha_u"] == 0.3
    fog = t["media"]["fog"]["params"]
    assert fog["sigma_a"] == {"rgb": [0.1] * 3} and fog["g"] == pytest.approx(0.2)
    quad = t["shapes"][0]["params"]
    assert quad["indices"].tolist() == [[0, 1, 2], [0, 2, 3]]  # a quad split in two
    assert quad["uvs"].tolist() == [[0, 1], [1, 1], [1, 0], [0, 0]]  # Lux v = 0 is the top row
    assert t["shapes"][0]["interior"] == "fog" and "exterior" not in t["shapes"][0]
    point = next(l for l in t["lights"] if l["type"] == "point")["params"]
    assert point["intensity"] == {"rgb": [3.0, 3.0, 3.0]} and point["position"] == [0, 3, 0]
    assert next(l for l in t["lights"] if l["type"] == "constant")["params"]["radiance"] == {"rgb": [0.5] * 3}
    assert any(e.status == "dropped" and "portal" in (e.reason or "") for e in scene.report.entries)


def test_area_light_power_normalisation_in_scene(scene_file):
    t = transpiler.load(scene_file).tree
    # 2x2 quad scaled by 2: area 16; L (0.5, 0.25, 1), gain 2, defaults P = 100 W, efficacy 17 lm/W.
    y = 0.2126 * 0.5 + 0.7152 * 0.25 + 0.0722 * 1.0
    f = 2 * 100 * 17 / (math.pi * 16 * y)
    assert t["shapes"][1]["emitter"]["params"]["radiance"]["rgb"] == pytest.approx([0.5 * f, 0.25 * f, f], rel=1e-12)
    # power 0: no normalisation, Le = L * gain.
    assert t["shapes"][2]["emitter"]["params"]["radiance"] == {"rgb": [3.0, 3.0, 3.0]}


def test_area_light_converter_exact_values():
    from transpiler.native import Node, Param

    quad = Node("shape", "trianglemesh", {"P": Param("point", np.array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.0])),
                                          "indices": Param("integer", np.array([0, 1, 2, 0, 2, 3]))})
    # 100 W x 17 lm/W over a unit square, white L: 1700 / pi.
    assert lux.area_radiance(1.0, 1.0, 100.0, 17.0, quad) == pytest.approx(1700 / math.pi, rel=1e-15)
    # power 0 (or efficacy 0): L * gain, whatever the area.
    assert lux.area_radiance(1.0, 2.0, 0.0, 17.0, quad) == 2.0
    assert lux.area_radiance({"rgb": [1, 2, 3]}, 1.0, 100.0, 0.0, quad) == {"rgb": [1.0, 2.0, 3.0]}
    # A sphere of radius 0.5 scaled by 2: area 4 pi.
    sphere = Node("shape", "sphere", {"radius": Param("float", 0.5)}, transform=transforms.scale(2, 2, 2))
    assert lux.area_radiance(1.0, 1.0, 100.0, 17.0, sphere) == pytest.approx(1700 / (math.pi * 4 * math.pi), rel=1e-12)
    # The inverse writes L for power 0 and gain 1.
    assert lux.radiance_to_area_L({"rgb": [4, 5, 6]}, 1.0, 0.0, 17.0) == {"rgb": [4.0, 5.0, 6.0]}
    assert lux.radiance_to_area_L(3.0, 1.0, 0.0) == 3.0
    with pytest.raises(ValueError):
        lux.radiance_to_area_L(3.0, 1.0, 100.0, 17.0)
    # No shape: the normalisation cannot be applied and says so.
    out = lux.area_radiance(1.0, 1.0, 100.0, 17.0, None)
    assert isinstance(out, Approx) and out.value == 1.0
    # Point light with power: I = L gain P eff / (4 pi Y).
    assert lux.point_intensity(1.0, 1.0, 10.0, 2.0) == pytest.approx(20 / (4 * math.pi))
    assert lux.point_intensity(2.0, 3.0) == 6.0


def test_camera_mirror_lux_against_pbrt(tmp_path):
    """The same LookAt in Lux and in pbrt gives left-right mirrored images (Lux core/context.cpp Context::LookAt): Lux's camera x is
    cross(dir, up), pbrt's cross(up, dir). Canonical local +x is image left, so the Lux camera is Mitsuba's
    look-at (det +1) and pbrt's is that times Scale(-1, 1, 1) (det -1)."""
    look = "LookAt 1 2 5  0 0 0  0 1 0\n"
    (tmp_path / "a.lxs").write_text(look + 'Camera "perspective"\nWorldBegin\nWorldEnd\n')
    (tmp_path / "a.pbrt").write_text(look + 'Camera "perspective"\nWorldBegin\nWorldEnd\n')
    lux_w = np.asarray(transpiler.load(tmp_path / "a.lxs").tree["camera"]["params"]["to_world"])
    pbrt_w = np.asarray(transpiler.load(tmp_path / "a.pbrt", "pbrt-v3").tree["camera"]["params"]["to_world"])
    expected = transforms.look_at_to_world(np.array([1.0, 2, 5]), np.zeros(3), np.array([0.0, 1, 0]))
    assert np.allclose(lux_w, expected, atol=1e-12)
    assert np.allclose(lux_w, pbrt_w @ np.diag([-1.0, 1, 1, 1]), atol=1e-12)
    assert np.linalg.det(lux_w) == pytest.approx(1) and np.linalg.det(pbrt_w) == pytest.approx(-1)
    # Image right is cross(dir, up) for Lux: canonical local -x.
    d = np.array([-1.0, -2, -5]) / math.sqrt(30)
    right = np.cross(d, [0, 1, 0])
    assert np.allclose(-lux_w[:3, 0], right / np.linalg.norm(right), atol=1e-12)


def test_screenwindow_sets_the_fov_axis():
    # A window of +-1 on x spans fov on the width, whatever the aspect.
    assert lux.fov_to_x(40.0, [-1, 1, -0.5, 0.5], 200, 100) == pytest.approx(40.0)
    # The default window (shorter side).
    assert lux.fov_to_x(40.0, None, 100, 200) == pytest.approx(40.0)
    out = lux.fov_to_x(40.0, [-1, 1.5, -0.5, 0.5], 200, 100)
    assert isinstance(out, Approx)


BAD = [
    ('Film "fleximage" "rgb Kd" [1 0 0]\n', 1, 18, "unknown parameter type 'rgb'"),
    ('WorldBegin\nTexture "t" "spectrum" "constant"\nWorldEnd\n', 2, 13, "texture type 'spectrum' unknown"),
    ('WorldBegin\nMotionEnd\n', 2, 1, "MotionEnd without a matching MotionBegin"),
    ('WorldBegin\nInclude "missing.lxm"\n', 2, 1, "cannot open included file"),
    ('WorldBegin\nShape "sphere" "float radius" [1\n', 2, 31, "missing ']'"),
    ('MakeNamedMedium "m" "string type" ["homogeneous"]\n', 1, 1, "unknown directive 'MakeNamedMedium'"),
]


@pytest.mark.parametrize("text,line,col,msg", BAD)
def test_located_errors(tmp_path, text, line, col, msg):
    f = tmp_path / "bad.lxs"
    f.write_text(text)
    with pytest.raises(ParseError) as info:
        read_pbrt(f, "luxrender")
    assert msg in str(info.value)
    assert f"bad.lxs:{line}:{col}" in str(info.value)
    assert "\n" not in str(info.value)


def test_motion_block_keeps_the_first_transform(tmp_path):
    f = tmp_path / "m.lxs"
    f.write_text('WorldBegin\nAttributeBegin\nMotionBegin [0 1]\nTranslate 1 0 0\nTranslate 5 0 0\nMotionEnd\n'
                 'Shape "sphere"\nAttributeEnd\nWorldEnd\n')
    native = read_pbrt(f, "luxrender")
    shape = next(n for n in native.nodes if n.kind == "shape")
    assert shape.transform[0, 3] == 1.0
    assert any("MotionBegin" in w for w in native.extra["warnings"])


def test_pbrt_dialects_still_refuse_lux_directives(tmp_path):
    f = tmp_path / "x.pbrt"
    f.write_text('SurfaceIntegrator "path"\n')
    for dialect in ("pbrt-v3", "pbrt-v4"):
        with pytest.raises(ParseError, match="a LuxRender directive"):
            read_pbrt(f, dialect)


def test_fragment_read_alone(tmp_path):
    f = tmp_path / "only.lxm"
    f.write_text('MakeNamedMaterial "m" "string type" ["matte"] "color Kd" [0.2 0.3 0.4]\n')
    t = transpiler.load(f).tree
    assert _inner(t, "m")["params"]["reflectance"] == {"rgb": [0.2, 0.3, 0.4]}


def test_light_converters_exact_values():
    # Spot with power: gain *= P eff / (2 pi Y (1 - (cos(cone - delta) + cos cone) / 2)) (Lux lights/spot.cpp).
    c, d = math.radians(30), math.radians(5)
    want = 2.0 * 50 * 3 / (2 * math.pi * 1.0 * (1 - 0.5 * (math.cos(c - d) + math.cos(c))))
    assert lux.spot_intensity(1.0, 2.0, 50.0, 3.0, 30.0, 5.0) == pytest.approx(want, rel=1e-14)
    assert lux.spot_intensity({"rgb": [1, 1, 1]}, 2.0) == {"rgb": [2.0, 2.0, 2.0]}
    # sundir is transformed by the CTM's linear part and normalised.
    assert lux.sun_direction([0, 0, 2], transforms.rotate(90, (1, 0, 0))) == pytest.approx([0, -1, 0], abs=1e-12)
    assert lux.direction_to_sundir([0, -1, 0], transforms.rotate(90, (1, 0, 0))) == pytest.approx([0, 0, 1], abs=1e-12)
    # The sky frame: Lux zenith +Z -> canonical (Mitsuba 0.6) zenith +Y, and back.
    m = lux.sky_to_world(np.eye(4))
    assert np.allclose(m[:3, :3] @ [0, 1, 0], [0, 0, 1], atol=1e-12)
    assert np.allclose(lux.world_to_sky(m), np.eye(4), atol=1e-12)
    # Image maps: (gain t)^gamma = gain^gamma t^gamma, and back.
    assert lux.gain_to_scale(3.0, 2.2) == pytest.approx(3.0 ** 2.2)
    assert lux.scale_to_gain(3.0 ** 2.2, 2.2) == pytest.approx(3.0)
    # Glossy Ks with an index, coating IOR from index or from Ks.
    assert lux.glossy_ks(1.0, 1.5) == pytest.approx(0.04)
    assert lux.coating_ior(1.6, 1.0) == 1.6
    r = lux.coating_ior(0.0, 0.04)
    assert isinstance(r, Approx) and r.value == pytest.approx(1.5)
    # Metal presets.
    assert lux.metal_eta("silver") == {"named": "metal-Ag-eta"} and lux.metal_k(None, "copper") == {"named": "metal-Cu-k"}
    assert lux.eta_to_metal({"named": "metal-Al-eta"}) == "aluminium"
    assert isinstance(lux.metal_eta("my.nk"), Approx)


def test_camera_volume_is_the_exterior_at_camera(tmp_path):
    f = tmp_path / "v.lxs"
    f.write_text('MakeNamedVolume "air" "homogeneous" "color sigma_s" [0.1 0.1 0.1]\n'
                 'Exterior "air"\nCamera "perspective"\nWorldBegin\nWorldEnd\n')
    t = transpiler.load(f).tree
    assert t["camera"]["exterior"] == "air"
    g = tmp_path / "u.lxs"
    g.write_text('Exterior "nothing"\nCamera "perspective"\nWorldBegin\nWorldEnd\n')
    assert "exterior" not in transpiler.load(g).tree["camera"]

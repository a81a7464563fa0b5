"""pbrt-v4 output: the core converters (light normalisation, exposure, placement) at exact values,
the v4 syntax of the writer, its output read back by the v4 reader, and the strict parameter check
(pbrt4_check) on every file written here."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, SCENES

import transpiler
from transpiler.converters import Approx, get
from transpiler.pbrt4_check import check_file
from transpiler.readers.pbrt import read_pbrt


def conv(name):
    return get(name).func


# -- converters ------------------------------------------------------------------------------

# Luminance of pbrt-v3 `blackbody [T 1]`, Yv3(T) (src/core/spectrum.cpp BlackbodyNormalized), from pbrt's 1 nm CIE table.
YV3 = {1800: 0.021, 2700: 0.276, 3000: 0.416, 4000: 0.826, 5000: 0.983, 5500: 0.980, 6500: 0.886, 10000: 0.444}


@pytest.mark.parametrize("T", sorted(YV3))
def test_v3_blackbody_becomes_the_v4_scale_of_equal_luminance(T):
    """v3 [T s] has luminance s * Yv3(T); the v4 light writes `blackbody T` with scale s * Yv3(T)."""
    canonical = conv("pbrt_v3.pbrt3_blackbody_to_planck")([T, 2.0])
    scale = conv("pbrt_v4.core.pbrt4_light_scale")(canonical)
    assert scale == pytest.approx(2.0 * YV3[T], abs=1.5e-3)  # the table has 3 digits; our CIE fit agrees to 0.7%
    assert conv("pbrt_v4.core.pbrt4_unnormalized")(canonical) == {"native": "blackbody", "value": [float(T)]}


@pytest.mark.parametrize("T,scale", [(1800, 1.0), (2700, 3.5), (6500, 0.25), (20000, 10.0)])
def test_v4_blackbody_light_round_trips_exactly(T, scale):
    peak = conv("pbrt_v4.core.pbrt4_blackbody")([T])
    assert peak["blackbody"] == T
    assert conv("pbrt_v3.planck_to_pbrt3_blackbody")(peak) == pytest.approx([T, 1.0], rel=1e-12)  # peak-normalised
    assert conv("pbrt_v4.core.blackbody_to_pbrt4")(peak) == [T]
    canonical = conv("pbrt_v4.core.pbrt4_normalized")(peak, scale)
    assert conv("pbrt_v4.core.pbrt4_light_scale")(canonical) == pytest.approx(scale, rel=1e-12)
    # Luminance `scale` means scale times the luminance of a flat spectrum of 1.
    flat = conv("pbrt_v4.core.pbrt4_normalized")({"spectrum": [[360, 1], [830, 1]]}, scale)
    assert flat == {"spectrum": [[360.0, scale], [830.0, scale]]}


def test_rgb_lights_are_not_renormalised_and_spectra_are():
    f = conv("pbrt_v4.core.pbrt4_normalized")
    assert f({"rgb": [17, 12, 4]}, 2.0) == {"rgb": [34.0, 24.0, 8.0]}
    assert f(3.0, 0.5) == 1.5
    assert f({"spectrum": [[300, 4], [900, 4]]}, 1.0) == {"spectrum": [[300.0, 1.0], [900.0, 1.0]]}
    assert f({"named": "stdillum-D65"}, 2.0) == {"rgb": [2.0, 2.0, 2.0]}  # the sRGB white at luminance 2
    assert isinstance(f({"named": "stdillum-A"}, 1.0), Approx)
    dark = f({"spectrum": [[900, 1], [1000, 1]]}, 1.0)  # no luminance: pbrt-v4 would divide by 0; black, reported
    assert isinstance(dark, Approx) and dark.value == {"spectrum": [[900.0, 0.0], [1000.0, 0.0]]}
    with pytest.raises(ValueError):
        f({"rgb": [1, 1, 1]}, {"rgb": [1, 2, 3]})  # a v4 scale is a float


def test_film_iso_and_shutter_interval_give_the_exposure_scale():
    to, back = conv("pbrt_v4.core.pbrt4_iso_to_scale"), conv("pbrt_v4.core.scale_to_pbrt4_iso")
    assert to(100, 0, 1) == 1.0
    assert to(200, 0, 0.5) == 1.0
    assert to(400, 0.25, 0.75) == 2.0
    assert to(100, 1, 0) == 1.0  # pbrt-v4 swaps reversed shutter times
    assert back(2.0, 0, 0.5) == 400.0
    assert back(1.0, None, None) == 100.0
    # A shutter that does not open is written as pbrt-v4's default 0..1 (pbrt_v4.core.shutter_open_to_pbrt4): iso 100 s.
    assert back(1.0, 0.5, 0.5) == 100.0
    assert back(2.0, 0.75, 0.25) == 400.0  # reversed times are written ordered
    neg = to(-1, 0, 1)  # a negative iso is clamped to 0 (black), reported
    assert isinstance(neg, Approx) and neg.value == 0.0
    neg = back(-1.0, 0, 1)
    assert isinstance(neg, Approx) and neg.value == 0.0


def test_point_light_from_is_in_light_space_in_v4():
    ctm = np.array([[0, -1, 0, 5], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float)  # Rz(90) then +5 x
    assert conv("pbrt_v4.core.pbrt4_point_position")([1, 0, 0], ctm).tolist() == [5.0, 1.0, 0.0]
    assert conv("common.light.pbrt3_point_position")([1, 0, 0], ctm).tolist() == [6.0, 0.0, 0.0]
    assert np.allclose(conv("pbrt_v4.core.position_to_pbrt4")([5, 1, 0], ctm), [1, 0, 0])


def test_light_sampler_names_and_bilinear_patches():
    assert conv("pbrt_v4.core.pbrt4_light_sampler")("bvh") == "spatial"
    assert conv("pbrt_v4.core.light_sampler_to_pbrt4")("spatial") == "bvh"
    assert conv("pbrt_v4.core.light_sampler_to_pbrt4")("power") == "power"
    assert isinstance(conv("pbrt_v4.core.light_sampler_to_pbrt4")("nonsense"), Approx)
    tris = conv("pbrt_v4.core.pbrt4_bilinear_indices")([0, 1, 2, 3, 4, 5, 6, 7])
    assert tris.tolist() == [[0, 1, 3], [0, 3, 2], [4, 5, 7], [4, 7, 6]]
    with pytest.raises(ValueError):
        conv("pbrt_v4.core.pbrt4_bilinear_indices")([0, 1, 2])


# -- writer --------------------------------------------------------------------------------

V3_SCENE = """LookAt 1 2 3  0 0 0  0 1 0
Camera "perspective" "float fov" 40 "float shutteropen" 0 "float shutterclose" 0.5
Film "image" "integer xresolution" 64 "integer yresolution" 32 "float scale" 2 "string filename" "out.exr"
Sampler "halton" "integer pixelsamples" 8
PixelFilter "gaussian" "float xwidth" 2 "float ywidth" 2 "float alpha" 2
Integrator "volpath" "integer maxdepth" 7 "string lightsamplestrategy" "spatial"
WorldBegin
LightSource "point" "rgb I" [ 1 2 3 ] "point from" [ 0 4 0 ]
LightSource "distant" "blackbody L" [ 5500 2 ] "point from" [ 0 0 0 ] "point to" [ 0 -1 0 ]
LightSource "spot" "rgb I" [ 5 5 5 ] "float coneangle" 20 "float conedeltaangle" 5
LightSource "infinite" "rgb L" [ 0.1 0.1 0.1 ]
MakeNamedMaterial "m" "string type" "matte" "rgb Kd" [ 0.5 0.5 0.5 ]
AttributeBegin
MakeNamedMaterial "m" "string type" "matte" "rgb Kd" [ 0.2 0.3 0.4 ]
NamedMaterial "m"
Shape "sphere" "float radius" 2
AttributeEnd
NamedMaterial "m"
AttributeBegin
AreaLightSource "diffuse" "blackbody L" [ 2700 1 ] "bool twosided" "true"
Shape "disk" "float radius" 0.5
AttributeEnd
ObjectBegin "thing"
Shape "cylinder" "float radius" 0.25
ObjectEnd
AttributeBegin
Translate 3 0 0
ObjectInstance "thing"
AttributeEnd
Shape "cone" "float radius" 1 "float height" 2
Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ 0 0 0 1 0 0 0 1 0 ] "float uv" [ 0 0 1 0 0 1 ]
WorldEnd
"""


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    d = tmp_path_factory.mktemp("v4")
    src = d / "scene.pbrt"
    src.write_text(V3_SCENE)
    scene = transpiler.load(src)
    out = transpiler.save(scene, d / "out", "pbrt-v4")
    return scene, out, out.read_text()


def test_v4_syntax_is_written(written):
    _, out, text = written
    assert "WorldEnd" not in text and "WorldBegin" in text
    assert '"bool twosided" true' in text
    assert '"point3 P" [ 0 0 0 1 0 0 0 1 0 ]' in text.replace(".0", "")
    assert '"point2 uv" [ 0.0 0.0 1.0 0.0 0.0 1.0 ]' in text
    assert '"blackbody L" [ 2700.0 ]' in text
    assert '"float iso" [ 400 ]' in text  # scale 2 over a shutter interval of 0.5
    assert 'Film "rgb"' in text and '"float sigma" [ 0.5 ]' in text and '"float xradius" [ 2 ]' in text
    assert '"string lightsampler" "bvh"' in text
    assert "ObjectBegin" in text and 'ObjectInstance "thing"' in text
    for v3_only in ('"point ', '"vector ', '"color ', '"bool twosided" "true"', "xwidth", "lightsamplestrategy"):
        assert v3_only not in text, v3_only


def test_v4_output_passes_the_strict_check(written):
    _, out, _ = written
    assert check_file(out) == []


def test_v4_output_reads_back_with_the_same_values(written):
    scene, out, _ = written
    back = transpiler.load(out).tree
    assert transpiler.load(out).format == "pbrt-v4"
    src = scene.tree
    for key in ("to_world", "fov"):
        assert np.allclose(back["camera"]["params"][key], src["camera"]["params"][key], atol=1e-9)
    assert back["film"]["params"]["exposure_scale"] == pytest.approx(2.0)
    assert back["filter"]["params"]["stddev"] == pytest.approx(0.5)
    lights = {l["type"]: l["params"] for l in back["lights"]}
    want = {l["type"]: l["params"] for l in src["lights"]}
    assert lights["point"]["intensity"] == {"rgb": [1.0, 2.0, 3.0]}
    assert np.allclose(lights["point"]["position"], want["point"]["position"])
    assert lights["directional"]["irradiance"]["blackbody"] == 5500
    assert lights["directional"]["irradiance"]["scale"] == pytest.approx(want["directional"]["irradiance"]["scale"], rel=1e-9)
    assert np.allclose(lights["directional"]["direction"], [0, -1, 0])
    assert lights["constant"]["radiance"] == {"rgb": pytest.approx([0.1, 0.1, 0.1])}
    (area_src,) = [s for s in src["shapes"] if "emitter" in s]
    (area,) = [s for s in back["shapes"] if "emitter" in s]
    assert area["emitter"]["params"]["twosided"] is True
    r, r0 = area["emitter"]["params"]["radiance"], area_src["emitter"]["params"]["radiance"]
    assert r["blackbody"] == 2700 and r["scale"] == pytest.approx(r0["scale"], rel=1e-9)
    assert len(back["instances"]) == 1 and back["objects"] == ["thing"]


def test_cone_is_tessellated_and_the_redefined_material_renamed(written):
    scene, out, text = written
    entries = scene.report.entries
    assert any(e.converter == "fallbacks.shapes.tessellate_shape" and "cone" in (e.element or "") for e in entries)
    if (ROOT / "rules" / "pbrt-v4.materials.yaml").exists():
        assert 'MakeNamedMaterial "m#2"' in text and 'MakeNamedMaterial "m"' in text
    assert any("renamed 'm#2'" in (e.reason or "") for e in entries)


def test_camera_is_written_exactly_as_the_v3_writer_writes_it(tmp_path):
    scene = transpiler.load(SCENES / "cornell-box.pbrt")
    v3 = transpiler.save(scene, tmp_path / "v3", "pbrt-v3").read_text().splitlines()
    v4 = transpiler.save(transpiler.load(SCENES / "cornell-box.pbrt"), tmp_path / "v4", "pbrt-v4").read_text().splitlines()
    assert v3[1] == v4[1] and v3[1].startswith("LookAt")
    mitsuba = transpiler.load(SCENES / "cornell-box.xml")
    a = transpiler.save(mitsuba, tmp_path / "m3", "pbrt-v3").read_text().splitlines()
    b = transpiler.save(transpiler.load(SCENES / "cornell-box.xml"), tmp_path / "m4", "pbrt-v4").read_text().splitlines()
    assert a[1:3] == b[1:3] and a[1] == "Scale -1 1 1"  # docs/canonical.md section 4
    assert check_file(tmp_path / "m4" / "cornell-box.pbrt") == []


def test_big_meshes_go_to_ply_and_small_ones_stay_inline(tmp_path):
    n = 200  # 200 triangles = 600 indices >= 500
    idx = " ".join(str(i) for i in range(3 * n))
    pts = " ".join("0 0 0 1 0 0 0 1 0".split() * n)
    src = tmp_path / "m.pbrt"
    src.write_text(f'WorldBegin\nShape "trianglemesh" "integer indices" [ {idx} ] "point P" [ {pts} ]\n'
                   'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ 0 0 0 1 0 0 0 1 0 ]\nWorldEnd\n')
    out = transpiler.save(transpiler.load(src), tmp_path / "o", "pbrt-v4")
    text = out.read_text()
    assert text.count('Shape "plymesh"') == 1 and text.count('Shape "trianglemesh"') == 1
    assert check_file(out) == []


def test_envmap_is_resampled_to_equal_area_with_the_v3_light_transform(tmp_path):
    pytest.importorskip("transpiler.converters.common.envmap_mapping")
    from conftest import write_png8

    write_png8(tmp_path / "sky.png", (np.random.default_rng(0).random((8, 16, 3)) * 255).astype("uint8"))
    src = tmp_path / "env.pbrt"
    src.write_text('WorldBegin\nAttributeBegin\nRotate -90 1 0 0\n'
                   'LightSource "infinite" "string mapname" "sky.png" "rgb L" [ 2 2 2 ]\nAttributeEnd\nWorldEnd\n')
    scene = transpiler.load(src)
    out = transpiler.save(scene, tmp_path / "o", "pbrt-v4")
    text = out.read_text()
    assert '"string filename" "envmaps/' in text and '"float scale" [ 2 ]' in text
    assert check_file(out) == []
    back = transpiler.load(out).tree
    (env,) = back["lights"]
    assert env["params"]["mapping"] == "equal_area"
    assert np.allclose(env["params"]["to_world"], scene.tree["lights"][0]["params"]["to_world"], atol=1e-12)
    from transpiler.images import read_image

    pixels = np.asarray(read_image(env["params"]["filename"]["file"]).pixels)
    assert pixels.shape[0] == pixels.shape[1]  # pbrt-v4 refuses a non-square equal-area map


def test_v4_envmap_keeps_its_image_and_light_transform(tmp_path):
    from conftest import write_png8

    write_png8(tmp_path / "sky.png", np.zeros((8, 8, 3), dtype="uint8"))
    src = tmp_path / "env4.pbrt"
    src.write_text('WorldBegin\nAttributeBegin\nConcatTransform [ 0 0 -1 0  1 0 0 0  0 1 0 0  0 0 0 1 ]\n'
                   'LightSource "infinite" "string filename" "sky.png" "float scale" 1.5\nAttributeEnd\n')
    scene = transpiler.load(src)
    assert scene.format == "pbrt-v4"
    (env,) = scene.tree["lights"]
    assert env["type"] == "envmap" and env["params"]["mapping"] == "equal_area" and env["params"]["scale"] == 1.5
    out = transpiler.save(scene, tmp_path / "o", "pbrt-v4")
    text = out.read_text()
    assert '"string filename" "sky.png"' in text
    assert "Transform [ 0.0 0.0 -1.0 0.0 1.0 0.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 0.0 0.0 1.0 ]" in text
    assert check_file(out) == []


# -- the strict check itself ---------------------------------------------------------------

def test_check_names_unused_and_mistyped_parameters(tmp_path):
    p = tmp_path / "bad.pbrt"
    p.write_text('Sampler "halton" "integer pixelsamples" 4 "integer dimensions" 5\n'
                 'Camera "perspective" "integer fov" 3\nWorldBegin\n'
                 'LightSource "point" "rgb I" [ 1 1 1 ] "integer nsamples" 4\n'
                 'AttributeBegin\nAttribute "shape" "float whatever" 1\nShape "sphere" "float radius" 2\nAttributeEnd\n'
                 'AreaLightSource "diffuse" "rgb L" [1 1 1] "float power" 3 "rgb Kd" [ 1 1 1 ]\nShape "disk"\n'
                 'Shape "hyperboloid"\n')
    problems = check_file(p)
    assert len(problems) == 5, problems
    assert problems[0].endswith("bad.pbrt:1:43: Sampler 'halton': parameter 'dimensions' is not used by pbrt-v4 "
                                "(\"dimensions\": unused parameter)")
    assert problems[1].endswith("bad.pbrt:2:22: Camera 'perspective': parameter 'fov' has type 'integer', "
                                "pbrt-v4 expects float")
    assert ":4:39: LightSource 'point': parameter 'nsamples'" in problems[2]
    assert ":9:59: AreaLightSource 'diffuse': parameter 'Kd'" in problems[3]
    assert ":11:1: Shape type 'hyperboloid' is not one the pbrt-v4 rules know" in problems[4]


def test_check_reports_a_syntax_error_as_one_problem(tmp_path):
    p = tmp_path / "v3.pbrt"
    p.write_text('WorldBegin\nShape "sphere" "bool x" "true"\nWorldEnd\n')
    (problem,) = check_file(p)
    assert problem.endswith("v3.pbrt:2:25: bool parameter 'x' takes bare true or false in pbrt-v4, got string \"true\"")


def test_power_and_illuminance_targets_fold_into_the_emission():
    """pbrt-v4 lights.cpp: point x P/4pi, spot x P/k_e, distant x E, uniform infinite x E/pi (after normalisation)."""
    assert conv("pbrt_v4.core.pbrt4_point_power")({"rgb": [1, 2, 3]}, 1.0, 4 * math.pi) == {"rgb": pytest.approx([1, 2, 3])}
    assert conv("pbrt_v4.core.pbrt4_point_power")({"rgb": [1, 2, 3]}, 2.0, None) == {"rgb": [2.0, 4.0, 6.0]}
    k_e = 2 * math.pi * ((1 - math.cos(math.radians(25))) + (math.cos(math.radians(25)) - math.cos(math.radians(30))) / 2)
    assert conv("pbrt_v4.core.pbrt4_spot_power")(1.0, 1.0, 10.0, 30.0, 5.0) == pytest.approx(10.0 / k_e, rel=1e-12)
    assert conv("pbrt_v4.core.pbrt4_distant_illuminance")({"rgb": [1, 1, 1]}, 0.5, 3.0) == {"rgb": [1.5, 1.5, 1.5]}
    assert conv("pbrt_v4.core.pbrt4_uniform_illuminance")(2.0, 1.0, math.pi) == pytest.approx(2.0)
    bb = conv("pbrt_v4.core.pbrt4_point_power")(conv("pbrt_v4.core.pbrt4_blackbody")([3000]), 1.0, 8 * math.pi)
    assert conv("pbrt_v4.core.pbrt4_light_scale")(bb) == pytest.approx(2.0, rel=1e-12)  # luminance 1 x 8pi/4pi


def test_a_v4_point_light_with_a_power_reads_to_its_intensity(tmp_path):
    src = tmp_path / "p.pbrt"
    src.write_text('WorldBegin\nTranslate 0 1 0\nLightSource "point" "rgb I" [ 1 1 1 ] "float power" 12.566370614359172 '
                   '"point3 from" [ 1 0 0 ]\n')
    (light,) = transpiler.load(src).tree["lights"]
    assert light["params"]["intensity"] == {"rgb": pytest.approx([1.0, 1.0, 1.0])}
    assert light["params"]["position"] == [1.0, 1.0, 0.0]
    out = transpiler.save(transpiler.load(src), tmp_path / "o", "pbrt-v4")
    assert "power" not in out.read_text() and check_file(out) == []


def test_v3_directlighting_becomes_a_depth_one_path_tracer(tmp_path):
    src = tmp_path / "d.pbrt"
    src.write_text('Integrator "directlighting" "integer maxdepth" 3\nWorldBegin\nShape "sphere"\nWorldEnd\n')
    scene = transpiler.load(src)
    out = transpiler.save(scene, tmp_path / "o", "pbrt-v4")
    assert 'Integrator "path" "integer maxdepth" [ 1 ]' in out.read_text()
    assert any(e.converter == "fallbacks.settings.direct_to_path_depth1" and e.status == "approximated" for e in scene.report.entries)
    assert check_file(out) == []


def test_film_formats_pbrt_v4_cannot_write_become_exr():
    f = conv("pbrt_v4.core.format_to_pbrt4_filename")
    assert [f(x) for x in ("exr", "png", "pfm")] == ["render.exr", "render.png", "render.pfm"]
    for x in ("tga", "jpeg", "hdr"):
        r = f(x)
        assert isinstance(r, Approx) and r.value == "render.exr"
    assert conv("pbrt_v4.core.pbrt4_filename_to_format")("a/b.PNG") == "png"

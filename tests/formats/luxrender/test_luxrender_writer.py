"""LuxRender 1.x writer (issue 5): the .lxs + -Materials.lxm + -Geometry.lxo layout, Lux syntax (color, quoted
bools, no rgb/spectrum types), values that read back the same, the camera handedness both ways, and scenes from
the other formats reaching Lux through the fallbacks."""
from __future__ import annotations

import math
import zlib
import struct

import numpy as np
import pytest

from conftest import SCENES
from test_luxrender_reader import GEO, MAIN, MATS

from snippets import inner as _inner

import transpiler
from transpiler.converters.common.values import equal


def _png(path, w=4, h=4):
    raw = b"".join(b"\x00" + bytes([128, 64, 32]) * w for _ in range(h))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)

    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                     + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


@pytest.fixture()
def lux_scene(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "scene.lxs").write_text(MAIN)
    (tmp_path / "sub" / "scene-mat.lxm").write_text(MATS)
    (tmp_path / "sub" / "scene-geo.lxo").write_text(GEO)
    _png(tmp_path / "r.png")
    return tmp_path / "scene.lxs"


def test_three_files_and_lux_syntax(lux_scene, tmp_path):
    out, _ = transpiler.convert(lux_scene, tmp_path / "out", "luxrender")
    assert out.name == "scene.lxs"
    main = out.read_text()
    mats = (out.parent / "scene-Materials.lxm").read_text()
    geo = (out.parent / "scene-Geometry.lxo").read_text()
    assert 'Include "scene-Materials.lxm"' in main and 'Include "scene-Geometry.lxo"' in main
    assert main.index("WorldBegin") < main.index("Include") < main.index("WorldEnd")
    assert "MakeNamedMaterial" in mats and "Shape" not in mats
    assert "Shape" in geo and "MakeNamedMaterial" not in geo
    text = main + mats + geo
    for foreign in ('"rgb ', '"spectrum ', '"blackbody ', '"point3 ', '"normal3 ', "MakeNamedMedium", "MediumInterface"):
        assert foreign not in text
    assert '"bool write_exr" ["true"]' in main and '"color Kd" [0.1 0.2 0.3]' in mats
    assert 'VolumeIntegrator "multi"' in main and 'SurfaceIntegrator "path"' in main
    assert 'MakeNamedVolume "fog" "homogeneous"' in mats and 'Interior "fog"' in geo


def test_round_trip_keeps_values(lux_scene, tmp_path):
    a = transpiler.load(lux_scene).tree
    out, _ = transpiler.convert(lux_scene, tmp_path / "out", "luxrender")
    b = transpiler.load(out).tree
    assert np.allclose(a["camera"]["params"]["to_world"], b["camera"]["params"]["to_world"], atol=1e-12)
    for k in ("fov", "near_clip", "lens_radius", "focus_distance"):
        assert b["camera"]["params"][k] == pytest.approx(a["camera"]["params"][k], rel=1e-12)
    for k in ("width", "height", "file_format"):
        assert b["film"]["params"][k] == a["film"]["params"][k]
    assert b["sampler"]["params"]["sample_count"] == 64
    assert b["integrator"]["type"] == "volpath" and b["integrator"]["params"]["max_bounces"] == 7
    for mid in ("red", "shiny", "gold", "clear", "pane", "frosted"):
        ma, mb = _inner(a, mid), _inner(b, mid)
        assert ma["type"] == mb["type"]
        for k, v in ma["params"].items():
            w = mb["params"][k]
            assert equal(v, w, 1e-12), (mid, k, v, w)
    assert b["materials"]["both"]["params"]["weight"] == 0.25
    # The area light's normalised radiance is written with power 0 and reads back exactly.
    for sa, sb in zip(a["shapes"], b["shapes"]):
        if "emitter" in sa:
            assert sb["emitter"]["params"]["radiance"]["rgb"] == pytest.approx(sa["emitter"]["params"]["radiance"]["rgb"], rel=1e-12)
    qa, qb = a["shapes"][0]["params"], b["shapes"][0]["params"]
    assert np.array_equal(qa["indices"], qb["indices"]) and np.allclose(qa["uvs"], qb["uvs"])
    assert b["shapes"][0]["interior"] == "fog"
    assert b["media"]["fog"]["params"]["sigma_s"] == a["media"]["fog"]["params"]["sigma_s"]
    assert b["textures"]["rough"]["params"]["scale"] == pytest.approx(9.0)


def test_camera_handedness_on_export(tmp_path):
    """A pbrt LookAt (a mirrored canonical frame) is written for Lux as Scale -1 1 1 + the same LookAt; a Lux
    LookAt is written as it was. Both read back to the same to_world."""
    look = "LookAt 1 2 5  0 0 0  0 1 0\n"
    (tmp_path / "p.pbrt").write_text(look + 'Camera "perspective"\nWorldBegin\nWorldEnd\n')
    (tmp_path / "l.lxs").write_text(look + 'Camera "perspective"\nWorldBegin\nWorldEnd\n')
    for name, src, mirrored in (("p", tmp_path / "p.pbrt", True), ("l", tmp_path / "l.lxs", False)):
        fmt = "pbrt-v3" if name == "p" else "luxrender"
        before = transpiler.load(src, fmt).tree["camera"]["params"]["to_world"]
        out, _ = transpiler.convert(src, tmp_path / f"out-{name}", "luxrender", from_format=fmt)
        text = out.read_text()
        assert ("Scale -1 1 1\nLookAt 1.0 2.0 5.0 " in text) == mirrored
        assert "\nLookAt 1.0 2.0 5.0 " in text
        after = transpiler.load(out).tree["camera"]["params"]["to_world"]
        assert np.allclose(before, after, atol=1e-12)


SAMPLES = ["cornell-box.pbrt", "cornell-box.xml"]


@pytest.mark.parametrize("sample", SAMPLES)
@pytest.mark.parametrize("source", ["pbrt-v3", "pbrt-v4", "mitsuba-3"])
def test_other_formats_reach_lux_and_back(sample, source, tmp_path):
    original = transpiler.load(SCENES / sample).tree
    src, _ = transpiler.convert(SCENES / sample, tmp_path / "src", source)
    out, _ = transpiler.convert(src, tmp_path / "lux", "luxrender", from_format=source)
    back = transpiler.load(out).tree
    assert np.allclose(np.asarray(back["camera"]["params"]["to_world"])[:3, 3],
                       np.asarray(original["camera"]["params"]["to_world"])[:3, 3], atol=1e-6)
    assert back["camera"]["params"]["fov"] == pytest.approx(original["camera"]["params"]["fov"], abs=1e-6)
    assert (back["film"]["params"]["width"], back["film"]["params"]["height"]) == \
        (original["film"]["params"]["width"], original["film"]["params"]["height"])
    assert len(back["shapes"]) == len(original["shapes"])
    rad = lambda t: sorted(str(s["emitter"]["params"].get("radiance")) for s in t["shapes"] if s.get("emitter"))
    assert rad(back) == rad(original)
    # and on to the other formats again
    for target in ("pbrt-v4", "mitsuba-3"):
        again, _ = transpiler.convert(out, tmp_path / f"again-{target}", target)
        if target == "pbrt-v4":
            from transpiler import pbrt4_check

            assert pbrt4_check.check_file(again) == []
        else:
            mi = pytest.importorskip("mitsuba")
            mi.set_variant("scalar_rgb")
            mi.load_file(str(again))


def _export(tree_materials, tmp_path, shapes_material):
    """A one-shape canonical scene with the given materials, written as Lux; the re-read tree."""
    from transpiler import canonical
    from transpiler.api import Scene, save
    from transpiler.report import Report

    tree = canonical.new_scene({"file": str(tmp_path / "x.xml"), "format": "mitsuba-3"})
    for mid, (mtype, params) in tree_materials.items():
        tree["materials"][mid] = canonical.element("material", mtype, params, None, id=mid)
    tree["shapes"].append(canonical.element("shape", "sphere", {"radius": 1.0, "to_world": np.eye(4),
                                                                "flip_normals": False}, None))
    tree["shapes"][0]["material"] = shapes_material
    report = Report(str(tmp_path / "x.xml"), "mitsuba-3")
    scene = Scene(tree, report, "mitsuba-3", tmp_path / "x.xml")
    out = save(scene, tmp_path / "out", "luxrender")
    return out, transpiler.load(out).tree, scene.report  # the save's own report


def test_fallbacks_for_types_lux_lacks(tmp_path):
    mats = {
        "plas": ("plastic", {"diffuse_reflectance": {"rgb": [0.5, 0.1, 0.1]}, "int_ior": 1.5, "ext_ior": 1.0, "alpha": 0.1}),
        "cond": ("conductor", {"eta": {"rgb": [0.143, 0.374, 1.442]}, "k": {"rgb": [3.983, 2.385, 1.603]}, "alpha_u": 0.2, "alpha_v": 0.2}),
        "cu": ("conductor", {"eta": {"named": "metal-Cu-eta"}, "k": {"named": "metal-Cu-k"}, "alpha_u": 0.1, "alpha_v": 0.1}),
        "thin": ("thindielectric", {"int_ior": 1.5, "ext_ior": 1.0}),
        "rough": ("dielectric", {"int_ior": 1.33, "ext_ior": 1.0, "alpha_u": 0.2, "alpha_v": 0.2}),
        "coat": ("coating", {"bsdf": {"ref": "plas"}, "int_ior": 1.6, "alpha": 0.05}),
        "blend": ("blend", {"bsdf_a": {"ref": "cond"}, "bsdf_b": {"ref": "thin"}, "weight": 0.3}),
    }
    out, back, report = _export(mats, tmp_path, "blend")
    text = (out.parent / (out.stem + "-Materials.lxm")).read_text()
    assert '"string type" ["glossy"]' in text  # plastic
    assert '"string name" ["copper"]' in text  # cu, exact preset
    assert '"string type" ["mix"]' in text and '"float amount" [0.3]' in text
    assert '"bool architectural" ["true"]' in text and '"string type" ["roughglass"]' in text
    assert '"string type" ["glossycoating"]' in text and '"float index" [1.6]' in text
    m = back["materials"]
    assert m["thin"]["type"] == "thindielectric" and m["rough"]["params"]["alpha_u"] == 0.2
    assert m["rough"]["params"]["int_ior"] == pytest.approx(1.33)
    assert _inner(back, "cu")["params"]["eta"] == {"named": "metal-Cu-eta"}
    # The rgb conductor (gold-like) becomes metal2 with a fresnelcolor whose Kr keeps its normal reflectance
    # through Lux's n, k approximation (converters/common/fresnel.py), reported approximated.
    assert '"texture fresnel" ["cond-fresnel"]' in text and 'Texture "cond-fresnel" "fresnel" "fresnelcolor"' in text
    from transpiler.converters.luxrender.fresnel import normal_reflectance
    got = _inner(back, "cond")["params"]
    f0 = normal_reflectance(np.array(got["eta"]["rgb"]), np.array(got["k"]["rgb"]))
    want = normal_reflectance(np.array([0.143, 0.374, 1.442]), np.array([3.983, 2.385, 1.603]))
    assert np.allclose(f0, want, atol=1e-9)
    assert any(e.status == "approximated" and e.converter == "luxrender.fresnel.nk_to_lux" for e in report.entries)
    assert m["blend"]["params"]["weight"] == 0.3


def test_envmap_transform_round_trip(tmp_path):
    _png(tmp_path / "sky.png", 8, 4)
    (tmp_path / "e.pbrt").write_text('LookAt 0 0 0 0 0 1 0 1 0\nCamera "perspective"\nWorldBegin\nAttributeBegin\n'
                                     'Rotate 30 0 0 1\nLightSource "infinite" "string mapname" "sky.png" "rgb L" [2 2 2]\n'
                                     'AttributeEnd\nWorldEnd\n')
    a = transpiler.load(tmp_path / "e.pbrt", "pbrt-v3").tree["lights"][0]
    out, _ = transpiler.convert(tmp_path / "e.pbrt", tmp_path / "out", "luxrender", from_format="pbrt-v3")
    text = out.read_text()
    assert 'LightSource "infinite"' in text and '"string mapname" ["sky.png"]' in text
    b = transpiler.load(out).tree["lights"][0]
    assert b["type"] == "envmap" and np.allclose(a["params"]["to_world"], b["params"]["to_world"], atol=1e-12)
    assert equal(b["params"]["scale"], a["params"]["scale"])


def test_big_mesh_goes_to_ply(tmp_path):
    n = 400
    pos = " ".join(f"{i} 0 {i % 7}" for i in range(n))
    idx = " ".join(f"0 {i} {i + 1}" for i in range(1, n - 1))
    (tmp_path / "m.lxs").write_text(f'WorldBegin\nShape "trianglemesh" "point P" [{pos}] "integer indices" [{idx}]\nWorldEnd\n')
    out, _ = transpiler.convert(tmp_path / "m.lxs", tmp_path / "out", "luxrender")
    geo = (out.parent / "m-Geometry.lxo").read_text()
    assert 'Shape "plymesh"' in geo and "trianglemesh" not in geo
    back = transpiler.load(out).tree["shapes"][0]
    assert back["type"] == "plymesh" and back["params"]["uv_origin"] == "top"

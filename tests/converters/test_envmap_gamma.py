"""An environment map's gamma (docs/canonical.md 9): LuxCore's infinite light reads its map as
gain x texel^gamma with gamma 2.2 by default on every format (LuxCore src/slg/core/colorspace.cpp, include/slg/imagemap/imagemap.h), LuxRender 1.x's as
texel^gamma with gamma 1 by default (lights/infinite.cpp). The canonical envmap keeps that power as
`gamma` (absent for a float image at gamma 1); LuxCore and Lux write it, and Mitsuba and pbrt, which
cannot state one, get a float EXR copy with the gamma applied. Checked at exact pixel values."""
from __future__ import annotations

import importlib.util
import re

import numpy as np
import pytest

import transpiler
from transpiler import images

# 2x2 float map (stored values) and an 8-bit one.
FLOAT_PX = np.array([[[0.5, 0.25, 2.0], [1.0, 0.0, 0.1]],
                     [[0.2, 0.3, 0.4], [4.0, 1.0, 0.5]]], dtype=np.float32)
BYTE_PX = np.array([[[255, 128, 0], [64, 32, 16]],
                    [[200, 100, 50], [10, 20, 30]]], dtype=np.uint8)


def _maps(tmp_path):
    images.write_image(images.Image(FLOAT_PX, "linear", 32, "exr"), tmp_path / "env.exr")
    images.write_image(images.Image(BYTE_PX.astype(np.float32) / 255, "srgb", 8, "png"), tmp_path / "env.png")


def _luxcore(tmp_path, file: str, gamma: str | None) -> transpiler.Scene:
    (tmp_path / "s.scn").write_text(f"""scene.camera.lookat.orig = 0 0 0
scene.camera.lookat.target = 1 0 0
scene.lights.sky.type = infinite
scene.lights.sky.file = {file}
scene.lights.sky.gain = 3 3 3
""" + (f"scene.lights.sky.gamma = {gamma}\n" if gamma is not None else ""))
    (tmp_path / "s.cfg").write_text("scene.file = s.scn\nfilm.width = 32\nfilm.height = 16\n")
    return transpiler.load(tmp_path / "s.cfg")


def _lux(tmp_path, file: str, gamma: str | None) -> transpiler.Scene:
    g = f' "float gamma" [{gamma}]' if gamma is not None else ""
    (tmp_path / "s.lxs").write_text(f"""LookAt 0 0 0  1 0 0  0 0 1
Camera "perspective" "float fov" [45]
Film "fleximage" "integer xresolution" [32] "integer yresolution" [24]
WorldBegin
LightSource "infinite" "string mapname" ["{file}"] "float gain" [2]{g}
WorldEnd
""")
    return transpiler.load(tmp_path / "s.lxs")


def _env(scene) -> dict:
    return next(e for e in scene.tree["lights"] if e["type"] == "envmap")["params"]


def _written_map(out) -> tuple[np.ndarray, str]:
    name = re.findall(r'name="filename" value="([^"]+)"', out.read_text())[0]
    return images.read_image(out.parent / name).pixels, name


@pytest.mark.parametrize("fmt, file, gamma, expected", [
    ("luxcore", "env.exr", None, 2.2),   # LuxCore's default, also on an EXR
    ("luxcore", "env.exr", "1", None),   # a float map at gamma 1: the canonical default
    ("luxcore", "env.png", None, 2.2),
    ("luxcore", "env.exr", "1.8", 1.8),
    ("luxrender", "env.exr", None, None),  # Lux's default is 1
    ("luxrender", "env.png", None, 1.0),   # 8-bit at gamma 1: the stored values, not the sRGB curve
    ("luxrender", "env.png", "2.2", 2.2),
])
def test_import_keeps_the_gamma(tmp_path, fmt, file, gamma, expected):
    _maps(tmp_path)
    params = _env((_luxcore if fmt == "luxcore" else _lux)(tmp_path, file, gamma))
    assert params.get("gamma") == expected


def test_mitsuba3_gets_the_map_raised_to_the_gamma(tmp_path):
    _maps(tmp_path)
    scene = _luxcore(tmp_path, "env.exr", None)  # LuxCore applies 2.2 to this EXR
    out = transpiler.save(scene, tmp_path / "o", "mitsuba-3")
    px, name = _written_map(out)
    assert name.endswith(".exr") and name != "env.exr"
    assert np.allclose(px, FLOAT_PX.astype(np.float64) ** 2.2, rtol=1e-6)
    assert np.allclose(px[0, 0], [0.21763764, 0.04736614, 4.59479342], rtol=1e-6)
    assert 'name="scale" value="3' in out.read_text()
    e = next(e for e in scene.report.entries if e.stage == "pass" and e.converter == "fallbacks.lights.envmap_to_latlong")
    assert e.status == "converted" and "gamma 2.2 applied" in e.reason


def test_an_8bit_lux_map_is_linear_at_gamma_1(tmp_path):
    _maps(tmp_path)
    scene = _lux(tmp_path, "env.png", None)
    px, _ = _written_map(transpiler.save(scene, tmp_path / "o", "mitsuba-3"))
    assert np.allclose(px, BYTE_PX / 255.0, atol=1e-7)  # not the sRGB curve Mitsuba would apply to the PNG
    scene = _lux(tmp_path, "env.png", "2.2")
    px, _ = _written_map(transpiler.save(scene, tmp_path / "o2", "mitsuba-3"))
    assert np.allclose(px[0, 0], [1.0, (128 / 255) ** 2.2, 0.0], atol=1e-7)
    assert np.allclose(px, (BYTE_PX / 255.0) ** 2.2, atol=1e-7)


def test_a_float_map_at_gamma_1_is_kept_as_it_is(tmp_path):
    _maps(tmp_path)
    out = transpiler.save(_luxcore(tmp_path, "env.exr", "1"), tmp_path / "o", "mitsuba-3")
    px, name = _written_map(out)
    assert name == "env.exr" and np.array_equal(px, FLOAT_PX)


def test_pbrt_v4_linearises_and_resamples_in_one_pass(tmp_path):
    _maps(tmp_path)
    scene = _luxcore(tmp_path, "env.exr", "2")
    out = transpiler.save(scene, tmp_path / "o", "pbrt-v4")
    name = re.findall(r'"string filename" \[? ?"([^"]+)"', out.read_text())[0]
    px = images.read_image(out.parent / name).pixels
    assert px.shape[0] == px.shape[1]  # the equal-area square
    # the total radiance of the linearised map is kept by the resampling (equal_area.py)
    lin = FLOAT_PX.astype(np.float64) ** 2
    assert np.allclose(px.mean(axis=(0, 1)), lin.mean(axis=(0, 1)), rtol=2e-2)
    assert "gamma" not in out.read_text()


@pytest.mark.parametrize("fmt", ["luxcore", "luxrender"])
def test_lux_targets_write_the_gamma(tmp_path, fmt):
    _maps(tmp_path)
    scene = _luxcore(tmp_path, "env.exr", "1.8")
    out = transpiler.save(scene, tmp_path / "o", fmt)
    text = (out.with_suffix(".scn") if fmt == "luxcore" else out).read_text()
    assert ("scene.lights.light.gamma = 1.8" in text) if fmt == "luxcore" else ('"float gamma" [1.8]' in text)
    assert "envmaps/" not in text  # no linearised copy: the target applies the gamma itself
    back = transpiler.load(out)
    assert _env(back)["gamma"] == pytest.approx(1.8)


def test_a_map_without_gamma_is_written_to_luxcore_as_linear(tmp_path):
    _maps(tmp_path)
    (tmp_path / "m.xml").write_text("""<scene version="3.0.0">
  <emitter type="envmap"><string name="filename" value="env.exr"/></emitter>
</scene>""")
    out, _ = transpiler.convert(tmp_path / "m.xml", tmp_path / "o", "luxcore")
    assert "scene.lights.light.gamma = 1" in out.with_suffix(".scn").read_text().splitlines()
    assert "gamma" not in _env(transpiler.load(out))


@pytest.mark.skipif(importlib.util.find_spec("pyluxcore") is None, reason="pyluxcore is not installed")
def test_luxcore_default_gamma_renders_alike_in_mitsuba3(tmp_path):
    """LuxCore renders an EXR environment (texel (0.5, 0.25, 2), gain 3, gamma left at LuxCore's 2.2), Mitsuba 3
    our conversion (a float EXR of texel^2.2): the mean of each channel agrees within 2%, and is
    3 x (0.2176, 0.0474, 4.5948), not 3 x the stored texel as before the gamma was kept."""
    from luxcore_render import render_luxcore

    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    images.write_image(images.Image(np.tile(np.float32([0.5, 0.25, 2.0]), (8, 16, 1)), "linear", 32, "exr"),
                       tmp_path / "env.exr")
    scene = _luxcore(tmp_path, "env.exr", None)
    (tmp_path / "s.cfg").write_text("scene.file = s.scn\nfilm.width = 32\nfilm.height = 16\n"
                                    "film.filter.type = BOX\nfilm.filter.width = 0.5\n")
    scene = transpiler.load(tmp_path / "s.cfg")
    mts = transpiler.save(scene, tmp_path / "mts", "mitsuba-3")
    ref = np.asarray(mi.render(mi.load_file(str(mts)), spp=16), dtype=np.float64)[..., :3]
    img = render_luxcore(tmp_path / "s.cfg", tmp_path / "env.npy", 32, 16, 16).astype(np.float64)
    expected = 3 * np.array([0.5, 0.25, 2.0]) ** 2.2
    print(f"\nenvironment gamma 2.2: mean RGB LuxCore {np.round(img.mean(axis=(0, 1)), 4).tolist()}, "
          f"Mitsuba 3 {np.round(ref.mean(axis=(0, 1)), 4).tolist()}, expected {np.round(expected, 4).tolist()}")
    assert np.allclose(img.mean(axis=(0, 1)), expected, rtol=0.02)
    assert np.allclose(ref.mean(axis=(0, 1)), expected, rtol=0.02)

"""The envmap export fallbacks (transpiler/converters/common/envmap_mapping.py): resampling an
environment map between lat-long and pbrt-v4's equal-area parameterisation."""
from __future__ import annotations

import os

import numpy as np
import pytest

import transpiler
from transpiler import converters, equal_area as ea, generated, images
from transpiler.cli import main
from transpiler.converters.common import envmap_mapping
from transpiler.errors import ConversionError, MissingAsset

converters.load_all()

H, W = 16, 32


def fb(name):
    """The fallback, its requested image written as the exporter writes it (generated.fulfil_element)."""
    func = converters.get(f"fallbacks.lights.{name}").func

    def run(e, scene):
        new, *rest = func(e, scene)
        return (generated.fulfil_element(new), *rest)

    return run


def sky(h=H, w=W):
    """A lat-long map with a gradient and one bright texel near +x."""
    px = np.full((h, w, 3), 0.2, np.float32)
    px[:, :, 2] += np.linspace(0, 1, h, dtype=np.float32)[:, None]
    px[h // 2 - 1, 0] = 50.0
    return px


def write(path, px):
    images.write_image(images.Image(px, "linear", 32, "exr"), path)
    return path


def envmap(path, **params):
    return {"class": "light", "type": "envmap", "id": "env", "loc": "scene.pbrt:3:1",
            "params": {"filename": {"file": str(path)}, "scale": 2.0, **params}}


@pytest.fixture(autouse=True)
def fresh_cache():
    envmap_mapping._DONE.clear()
    yield


def test_latlong_becomes_an_equal_area_exr_with_the_figures(tmp_path):
    src = write(tmp_path / "sky.exr", sky())
    e, detail, _ = fb("envmap_to_equal_area")(envmap(src), {"options": {}})
    out = images.read_image(e["params"]["filename"]["file"])
    r = ea.default_equal_area_resolution(H, W)
    assert e["params"]["mapping"] == "equal_area" and e["params"]["scale"] == 2.0 and e["id"] == "env"
    assert out.format == "exr" and out.pixels.shape == (r, r, 3)
    assert f"{W}x{H} lat-long -> {r}x{r} equal-area" in detail and "4x4 samples" in detail and "%" in detail
    print(f"\n{detail}")
    before = ea.total_radiance_latlong(sky()).sum()
    assert ea.total_radiance_equal_area(out.pixels).sum() == pytest.approx(before, rel=1e-6)


def test_options_set_resolution_and_supersampling(tmp_path):
    src = write(tmp_path / "sky.exr", sky())
    e, detail, _ = fb("envmap_to_equal_area")(envmap(src), {"options": {"envmap_resolution": W, "envmap_supersample": 2}})
    assert images.read_image(e["params"]["filename"]["file"]).pixels.shape == (W, W, 3)
    assert "2x2 samples" in detail and e["params"]["filename"]["file"].endswith(f"sky-equal_area-{W}.exr")
    with pytest.raises(ConversionError, match="envmap_supersample"):
        fb("envmap_to_equal_area")(envmap(src), {"options": {"envmap_supersample": 0}})


def test_equal_area_becomes_a_2_to_1_latlong(tmp_path):
    square = ea.latlong_to_equal_area(sky())
    src = write(tmp_path / "v4sky.exr", square)
    e, detail, _ = fb("envmap_to_latlong")(envmap(src, mapping="equal_area"), {"options": {}})
    out = images.read_image(e["params"]["filename"]["file"]).pixels
    assert e["params"]["mapping"] == "latlong" and out.shape == (H, W, 3)
    assert "equal-area ->" in detail
    assert ea.brightest_texel_latlong(out)[0] == (H // 2 - 1, 0)


def test_output_is_deterministic(tmp_path):
    src = write(tmp_path / "sky.exr", sky())
    e1, d1, _ = fb("envmap_to_equal_area")(envmap(src), {"options": {}})
    first = open(e1["params"]["filename"]["file"], "rb").read()
    envmap_mapping._DONE.clear()
    os.remove(e1["params"]["filename"]["file"])
    e2, d2, _ = fb("envmap_to_equal_area")(envmap(src), {"options": {}})
    assert e2["params"]["filename"] == e1["params"]["filename"] and d1 == d2
    assert open(e2["params"]["filename"]["file"], "rb").read() == first


def test_two_sources_with_the_same_name_get_two_files(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = write(tmp_path / "a" / "sky.exr", sky())
    b = write(tmp_path / "b" / "sky.exr", 2 * sky())
    fa = fb("envmap_to_equal_area")(envmap(a), {"options": {}})[0]["params"]["filename"]["file"]
    fb_ = fb("envmap_to_equal_area")(envmap(b), {"options": {}})[0]["params"]["filename"]["file"]
    assert fa != fb_
    assert fb("envmap_to_equal_area")(envmap(a), {"options": {}})[0]["params"]["filename"]["file"] == fa


def _sky_scene(folder, scale):
    folder.mkdir()
    write(folder / "sky.exr", scale * sky())
    (folder / "s.pbrt").write_text('Film "image" "integer xresolution" 8 "integer yresolution" 8\n'
                                  'Camera "perspective"\nWorldBegin\n'
                                  'LightSource "infinite" "string mapname" "sky.exr"\nWorldEnd\n')
    return folder / "s.pbrt"


def test_the_names_a_conversion_writes_do_not_depend_on_earlier_conversions(tmp_path):
    """Each map of a scene is named by that scene alone: an earlier conversion in the same process that resampled
    another `sky.exr` once gave this one a hashed name (sky-98e5b566-equal_area-363.exr), so outputs depended on
    the order of a batch. Two maps of one scene sharing a name get a suffix from the asset plan."""
    a, b = _sky_scene(tmp_path / "a", 1), _sky_scene(tmp_path / "b", 2)
    for src in (a, b):
        transpiler.convert(src, src.parent / "out", "pbrt-v4")
        names = sorted(p.name for p in (src.parent / "out").rglob("*.exr"))
        assert names == [f"sky-equal_area-{ea.default_equal_area_resolution(H, W)}.exr"], names


def test_missing_and_unreadable_images_are_located_errors(tmp_path):
    with pytest.raises(MissingAsset) as exc:
        fb("envmap_to_equal_area")(envmap(tmp_path / "nope.exr"), {"options": {}})
    assert str(exc.value).startswith("scene.pbrt:3:1: ") and "nope.exr" in str(exc.value)
    (tmp_path / "bad.exr").write_bytes(b"not an image at all")
    with pytest.raises(ConversionError) as exc:
        fb("envmap_to_equal_area")(envmap(tmp_path / "bad.exr"), {"options": {}})
    assert str(exc.value).startswith("scene.pbrt:3:1: ") and "bad.exr" in str(exc.value)
    with pytest.raises(ConversionError, match="mapping 'cube'"):
        fb("envmap_to_equal_area")(envmap(tmp_path / "bad.exr", mapping="cube"), {"options": {}})


def _v3_scene(tmp_path):
    (tmp_path / "in").mkdir()
    write(tmp_path / "in" / "sky.exr", sky())
    p = tmp_path / "in" / "in.pbrt"
    p.write_text('WorldBegin\nAttributeBegin\nRotate -90 1 0 0\nLightSource "infinite" "string mapname" "sky.exr"\n'
                 'AttributeEnd\nWorldEnd\n')
    return p


def _as_equal_area(scene, tmp_path):
    """Make the scene's envmap an equal-area one, as the pbrt-v4 reader produces."""
    light = scene.tree["lights"][0]
    src = write(tmp_path / "in" / "v4sky.exr", ea.latlong_to_equal_area(sky()))
    light["params"]["filename"] = {"file": str(src)}
    light["params"]["mapping"] = "equal_area"
    return light


@pytest.mark.parametrize("target", ["pbrt-v3", "mitsuba-0.6", "mitsuba-3"])
def test_an_equal_area_envmap_is_resampled_on_export(tmp_path, target):
    scene = transpiler.load(_v3_scene(tmp_path))
    light = _as_equal_area(scene, tmp_path)
    to_world = light["params"]["to_world"].copy()
    out = transpiler.save(scene, tmp_path / "out", target, envmap_supersample=2)
    text = out.read_text()
    exrs = sorted((tmp_path / "out" / "envmaps").glob("*.exr"))
    assert [p.name for p in exrs] == [f"v4sky-latlong-{W}x{H}.exr"] and f"envmaps/{exrs[0].name}" in text
    assert images.read_image(exrs[0]).pixels.shape == (H, W, 3)
    entry = [en for en in scene.report.entries if en.converter == "fallbacks.lights.envmap_to_latlong"][0]
    assert entry.status == "approximated" and "2x2 samples" in entry.reason and "%" in entry.reason
    assert entry.source.endswith("in.pbrt:4:1")
    assert not [en for en in scene.report.entries if en.param == "mapping"]  # consumed, not "dropped"
    assert np.array_equal(light["params"]["to_world"], to_world)  # the caller's tree is untouched


def test_a_latlong_envmap_is_written_as_before(tmp_path):
    scene = transpiler.load(_v3_scene(tmp_path))
    scene.tree["lights"][0]["params"]["mapping"] = "latlong"
    out = transpiler.save(scene, tmp_path / "out", "pbrt-v3")
    assert '"string mapname" "sky.exr"' in out.read_text()
    assert not [en for en in scene.report.entries if en.converter and "envmap_to" in en.converter]
    assert not [en for en in scene.report.entries if en.param == "mapping"]


def test_a_missing_equal_area_image_fails_located_or_is_reported_with_warn(tmp_path):
    scene = transpiler.load(_v3_scene(tmp_path))
    light = _as_equal_area(scene, tmp_path)
    light["params"]["filename"] = {"file": str(tmp_path / "in" / "gone.exr")}
    with pytest.raises(ConversionError) as exc:
        transpiler.save(scene, tmp_path / "out", "pbrt-v3")
    assert "in.pbrt:4:1" in str(exc.value) and "gone.exr" in str(exc.value)
    transpiler.save(scene, tmp_path / "out2", "pbrt-v3", missing_assets="warn")
    dropped = [en for en in scene.report.entries if en.status == "dropped" and "gone.exr" in (en.reason or "")]
    assert dropped and dropped[0].source.endswith("in.pbrt:4:1")


def test_cli_takes_the_envmap_options(tmp_path, capsys):
    src = _v3_scene(tmp_path)
    assert main(["convert", str(src), "--to", "mitsuba-0.6", "-o", str(tmp_path / "o"), "--envmap-resolution", "64",
                 "--envmap-supersample", "3", "-q"]) == 0
    with pytest.raises(SystemExit) as exc:
        main(["convert", str(src), "--to", "mitsuba-0.6", "-o", str(tmp_path / "o2"), "--envmap-supersample", "x"])
    assert exc.value.code == 2


def test_grey_and_rgba_maps_become_rgb_as_pbrt_v4_requires(tmp_path):
    """pbrt-v4 lights.cpp: an ImageInfiniteLight image without R, G, B channels is fatal."""
    grey = write(tmp_path / "grey.exr", sky()[:, :, :1])
    e, detail, _ = fb("envmap_to_equal_area")(envmap(grey), {"options": {}})
    assert images.read_image(e["params"]["filename"]["file"]).pixels.shape[2] == 3 and "grey copied" in detail
    rgba = write(tmp_path / "rgba.exr", np.concatenate([sky(), np.ones((H, W, 1), np.float32)], axis=2))
    e, detail, _ = fb("envmap_to_equal_area")(envmap(rgba), {"options": {}})
    assert images.read_image(e["params"]["filename"]["file"]).pixels.shape[2] == 3 and "alpha dropped" in detail

"""Conversions to Mitsuba 3 checked by rendering (issue 4): Bitterli's Cornell box as Mitsuba 0.6 (and as pbrt-v3)
(lahagemann copy) converted by us, against the Mitsuba team's own Mitsuba 3 version of the same
scene (gonsolo__bitterli), both rendered by Mitsuba 3 at the same small size, sample count and
seed. The difference must be within the renders' own noise, estimated from two seeds of the
reference."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from conftest import CORPUS, need_corpus

import transpiler

# Renders every scene with the real renderers: left out of the quick run (CONTRIBUTING.md).
pytestmark = pytest.mark.slow

mi = pytest.importorskip("mitsuba")

SIZE, SPP = 64, 256  # 256 = 4^4: Mitsuba 3's ldsampler (our sobol replacement) keeps it unrounded

PAIRS = [("cornell-box", "lahagemann__pbr_scene_converter/test_files/mitsuba/cornell-box.xml",
          "gonsolo__bitterli/cornell-box/mitsuba/scene_v3.xml", {}),
         # Bitterli's pbrt-v3 version of the same box: the camera handedness flip, pbrt's fov axis,
         # the area light's L and the twosided matte materials are all checked by this render
         ("cornell-box-from-pbrt-v3", "lahagemann__pbr_scene_converter/test_files/pbrt/cornell-box.pbrt",
          "gonsolo__bitterli/cornell-box/mitsuba/scene_v3.xml", {}),
         # and its pbrt-v4 version (v4 syntax and light units), which differs from the Mitsuba 3 one in
         # two named ways: its author cut maxdepth from 65 to 4 (a "gonsolo 65" comment in the file), so
         # the reference renders with max_depth 5 (= 4 + 1); and it filters pixels with a gaussian where
         # the Mitsuba 3 version has a tent (visible at the edges of the directly seen light), so our
         # output gets the reference's tent before rendering.
         ("cornell-box-from-pbrt-v4", "gonsolo__bitterli/cornell-box/pbrt/scene-v4.pbrt",
          "gonsolo__bitterli/cornell-box/mitsuba/scene_v3.xml", {"max_depth": 5, "rfilter": "tent"})]


def _small(xml, rfilter: str | None = None) -> str:
    """Our converted file with its film set to SIZE x SIZE (the scene itself untouched), and
    the reference's pixel filter where the pair's scenes differ in it."""
    tree = etree.parse(str(xml))
    if rfilter is not None:
        for el in tree.xpath("//film/rfilter"):
            el.attrib["type"] = rfilter
            for child in list(el):
                el.remove(child)
    for name in ("width", "height", "crop_width", "crop_height"):
        for el in tree.xpath(f"//film/integer[@name='{name}']"):
            el.set("value", str(SIZE))
    dest = Path(xml).with_name("small-" + Path(xml).name)  # beside it: the meshes are relative to it
    tree.write(str(dest))
    return str(dest)


@pytest.mark.parametrize("name,ours_src,theirs,ref_args", PAIRS, ids=[p[0] for p in PAIRS])
def test_converted_scene_renders_like_the_official_mitsuba3_version(name, ours_src, theirs, ref_args, tmp_path):
    need_corpus()
    mi.set_variant("scalar_rgb")
    out, _ = transpiler.convert(CORPUS / ours_src, tmp_path / "out", "mitsuba-3")
    ref_args = dict(ref_args)
    ours = mi.load_file(_small(out, ref_args.pop("rfilter", None)))
    ref = mi.load_file(str(CORPUS / theirs), resx=SIZE, resy=SIZE, spp=SPP, **ref_args)
    a = np.asarray(mi.render(ours, spp=SPP, seed=0))
    r0 = np.asarray(mi.render(ref, spp=SPP, seed=0))
    r1 = np.asarray(mi.render(ref, spp=SPP, seed=1))
    noise = float(np.abs(r0 - r1).mean())  # two independent renders of the same scene
    diff = float(np.abs(a - r1).mean())
    print(f"\n{name}: mean ours {a.mean():.5f}, reference {r0.mean():.5f} / {r1.mean():.5f}; "
          f"mean |ours - ref| {diff:.5f}, noise (mean |ref seed 0 - ref seed 1|) {noise:.5f}")
    assert a.shape == r0.shape == (SIZE, SIZE, 3)
    assert diff <= noise, "the converted scene differs from the official one by more than the noise"
    assert abs(a.mean() - r1.mean()) <= 0.02 * r1.mean()


VIEWS = [("1,0,0", "0,1,0"), ("0,0,-1", "0,1,0"), ("0,1,0", "0,0,1")]


@pytest.mark.parametrize("target,up", VIEWS, ids=["+x", "-z", "+y"])
def test_an_envmap_through_pbrt_v4_equal_area_renders_the_same_in_mitsuba3(target, up, tmp_path):
    """A lat-long envmap (with one bright patch) as a Mitsuba 3 envmap, converted to pbrt-v4 (square
    equal-area map, pbrt light transform) and back to Mitsuba 3 (lat-long again): Mitsuba 3 renders
    the same view of it, mean within 1% and per pixel within the resampling's blur. (docs/canonical.md
    section 9 states the same frame checked against pbrt-v4 itself.)"""
    from transpiler import images

    mi.set_variant("scalar_rgb")
    h, w = 64, 128
    v, u = np.meshgrid((np.arange(h) + 0.5) / h, (np.arange(w) + 0.5) / w, indexing="ij")
    sky = np.stack([0.5 + 0.4 * np.sin(2 * np.pi * u), 0.5 + 0.4 * np.cos(np.pi * v),
                    0.3 + 0.2 * np.sin(4 * np.pi * u) * np.sin(np.pi * v)], -1).astype(np.float32)
    sky[10:14, 30:36] = 20.0
    images.write_image(images.Image(sky, "linear", 32, "exr"), tmp_path / "sky.exr")
    (tmp_path / "ref.xml").write_text(
        '<scene version="3.0.0"><integrator type="path"/><emitter type="envmap"><string name="filename" '
        f'value="sky.exr"/></emitter><sensor type="perspective"><float name="fov" value="90"/><transform '
        f'name="to_world"><lookat origin="0,0,0" target="{target}" up="{up}"/></transform><film type="hdrfilm">'
        '<integer name="width" value="16"/><integer name="height" value="16"/></film></sensor></scene>')
    v4, _ = transpiler.convert(tmp_path / "ref.xml", tmp_path / "v4", "pbrt-v4")
    assert "equal_area" in v4.read_text()
    back, _ = transpiler.convert(v4, tmp_path / "back", "mitsuba-3")
    a = np.asarray(mi.render(mi.load_file(str(tmp_path / "ref.xml")), spp=16))
    b = np.asarray(mi.render(mi.load_file(str(back)), spp=16))
    print(f"\nview {target}: mean {a.mean():.4f} -> {b.mean():.4f}, mean |diff| {np.abs(a - b).mean() / a.mean():.2%}")
    assert b.mean() == pytest.approx(a.mean(), rel=0.01)
    # Two resamplings (to a 91x91 square and back) blur the 4x6-texel patch: up to 5% per pixel
    # where it is in view; a wrong orientation would put the patch elsewhere (tens of percent).
    assert np.abs(a - b).mean() <= 0.10 * a.mean()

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

"""A pbrt file may leave out Film, Sampler, PixelFilter and (pbrt-v3) Integrator: the renderer then uses its own
(pbrt-v3 src/core/api.cpp RenderOptions; pbrt-v4 src/pbrt/scene.cpp BasicSceneBuilder), and so must every target.
Without a film the field of view could not even be converted (it needs the aspect ratio)."""
from __future__ import annotations

import json

import pytest

import transpiler

TINY = 'LookAt 0 0 5 0 0 0 0 1 0\nCamera "perspective" "float fov" [ 30 ]\nWorldBegin\nShape "sphere"\nWorldEnd\n'


@pytest.mark.parametrize("source, film, sampler, filt", [
    ("pbrt-v3", ("image", 1280, 720), ("halton", 16), ("box", 0.5)),
    ("pbrt-v4", ("rgb", 1280, 720), ("zsobol", 16), ("gaussian", None)),
])
def test_a_scene_without_film_sampler_or_filter_gets_the_renderers_defaults(tmp_path, source, film, sampler, filt):
    (tmp_path / "s.pbrt").write_text(TINY)
    scene = transpiler.load(tmp_path / "s.pbrt", source)
    tree = scene.tree
    assert (tree["film"]["type"], tree["film"]["params"]["width"], tree["film"]["params"]["height"]) == \
        ("image", film[1], film[2])
    assert tree["sampler"]["params"]["sample_count"] == sampler[1]
    entries = [e for e in scene.imported if e.reason and "the file has no" in e.reason]
    said = " ".join(e.reason for e in entries)
    for name in (film[0], sampler[0], filt[0]):
        assert f"uses {name}" in said
    out, report = transpiler.convert(tmp_path / "s.pbrt", tmp_path / "m3", "mitsuba-3", from_format=source)
    text = out.read_text()
    assert '<integer name="width" value="1280"/>' in text and '<integer name="height" value="720"/>' in text
    assert '<integer name="sample_count" value="16"/>' in text


def test_pbrt_v3_without_an_integrator_is_path_with_depth_5(tmp_path):
    (tmp_path / "s.pbrt").write_text(TINY)
    tree = transpiler.load(tmp_path / "s.pbrt", "pbrt-v3").tree
    assert tree["integrator"]["type"] == "path" and tree["integrator"]["params"]["max_bounces"] == 5

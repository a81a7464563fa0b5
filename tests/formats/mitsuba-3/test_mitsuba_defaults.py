"""A Mitsuba sensor may leave out its film, sampler and rfilter: Mitsuba then uses hdrfilm 768 x 576, independent
with 4 samples and a gaussian of stddev 0.5 (mitsuba3 src/render/sensor.cpp and film.cpp; Mitsuba 0.6
src/librender/sensor.cpp and film.cpp), and so must every target (pbrt-v4 would use zsobol and its own gaussian)."""
from __future__ import annotations

import pytest

import transpiler

SCENE = ('<scene version="{v}"><sensor type="perspective"><float name="fov" value="40"/></sensor>'
         '<shape type="sphere"/></scene>')


@pytest.mark.parametrize("version, fmt", [("3.0.0", "mitsuba-3"), ("0.6.0", "mitsuba-0.6")])
def test_a_sensor_without_film_sampler_or_rfilter_gets_mitsubas_defaults(tmp_path, version, fmt):
    (tmp_path / "s.xml").write_text(SCENE.format(v=version))
    scene = transpiler.load(tmp_path / "s.xml", fmt)
    tree = scene.tree
    assert (tree["film"]["params"]["width"], tree["film"]["params"]["height"]) == (768, 576)
    assert tree["sampler"]["type"] == "independent" and tree["sampler"]["params"]["sample_count"] == 4
    said = " ".join(e.reason for e in scene.imported if e.reason and "Mitsuba uses" in e.reason)
    assert "hdrfilm" in said and "independent" in said and "gaussian" in said
    out, _ = transpiler.convert(tmp_path / "s.xml", tmp_path / "v4", "pbrt-v4", from_format=fmt)
    text = out.read_text()
    assert 'Sampler "independent" "integer pixelsamples" [ 4 ]' in text
    assert 'PixelFilter "gaussian"' in text and '"float sigma" [ 0.5 ]' in text
    assert '"integer xresolution" [ 768 ] "integer yresolution" [ 576 ]' in text

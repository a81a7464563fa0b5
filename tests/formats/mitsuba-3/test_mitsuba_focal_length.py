"""A Mitsuba sensor without `fov` takes its focal length (default 50mm) along the diagonal of 35 mm film (Mitsuba
0.6 src/sensors/perspective.cpp PerspectiveCamera::configure, Mitsuba 3 src/render/sensor.cpp parse_fov). Read
as 90 degrees, the Mitsuba tutorials' teapot rendered at a third of its size in every other renderer."""
from __future__ import annotations

import pytest

import transpiler

SCENE = """<scene version="{version}">
    <sensor type="perspective">
        {lens}
        <film type="hdrfilm"><integer name="width" value="{w}"/><integer name="height" value="{h}"/></film>
    </sensor>
    <shape type="sphere"/>
</scene>
"""

#: x fov as Mitsuba 3 itself reports it (mi.traverse(sensor)["x_fov"], mitsuba 3.x, scalar_rgb).
MEASURED = {(256, 256, ""): 34.022056579589844, (512, 256, ""): 42.31171417236328,
            (256, 512, ""): 21.902137756347656, (256, 256, "35mm"): 47.21631622314453,
            (512, 256, "35mm"): 57.871192932128906}


@pytest.mark.parametrize("version, name", [("3.0.0", "focal_length"), ("0.6.0", "focalLength")])
@pytest.mark.parametrize("w, h, focal", list(MEASURED))
def test_focal_length_gives_the_fov(tmp_path, version, name, w, h, focal):
    lens = f'<string name="{name}" value="{focal}"/>' if focal else ""
    src = tmp_path / "s.xml"
    src.write_text(SCENE.format(version=version, lens=lens, w=w, h=h))
    fov = transpiler.load(src).tree["camera"]["params"]["fov"]
    assert fov == pytest.approx(MEASURED[(w, h, focal)], rel=1e-6)


def test_a_given_fov_wins(tmp_path):
    src = tmp_path / "s.xml"
    src.write_text(SCENE.format(version="3.0.0", lens='<float name="fov" value="60"/>', w=256, h=256))
    assert transpiler.load(src).tree["camera"]["params"]["fov"] == pytest.approx(60.0, rel=1e-12)


def test_a_bad_focal_length_is_one_located_line(tmp_path):
    src = tmp_path / "s.xml"
    src.write_text(SCENE.format(version="3.0.0", lens='<string name="focal_length" value="wide"/>', w=8, h=8))
    with pytest.raises(transpiler.TranspileError) as err:
        transpiler.load(src)
    assert "s.xml:3:" in str(err.value) and "millimetres" in str(err.value) and "\n" not in str(err.value)


def test_matches_mitsuba_itself(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    src = tmp_path / "s.xml"
    src.write_text(SCENE.format(version="3.0.0", lens='<string name="focal_length" value="24mm"/>', w=300, h=200))
    ours = transpiler.load(src).tree["camera"]["params"]["fov"]
    sensor = mi.load_file(str(src)).sensors()[0]
    assert ours == pytest.approx(float(mi.traverse(sensor)["x_fov"]), rel=1e-5)

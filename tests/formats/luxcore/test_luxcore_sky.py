"""LuxCore's sky2 and sun are Z-up in light space, the canonical sky Y-up (converters/luxcore/sky.py): the
frame is changed both ways, so a sun above LuxCore's horizon stays above the horizon in every target."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import CORPUS
from snippets import mitsuba

import transpiler
from transpiler.converters import Approx
from transpiler.converters.luxcore import sky as luxcore_sky


def test_the_frame_change_round_trips_and_keeps_the_sun_above_the_horizon():
    t = np.eye(4)
    t[:3, 3] = (1, 2, 3)
    to_world = luxcore_sky.sky_frame_to_world(t)
    assert np.allclose(to_world @ [0, 1, 0, 0], [0, 0, 1, 0])  # canonical up is LuxCore's +Z
    assert np.allclose(luxcore_sky.world_to_sky_frame(to_world), t)
    world = luxcore_sky.sky_dir_in([0.3, -0.4, 0.5], t)
    assert np.allclose(luxcore_sky.sky_dir_out(world, None, to_world), np.array([0.3, -0.4, 0.5]) / np.sqrt(0.5))
    # a zero-length dir is LuxCore's default (0, 0, 1) in light space (parselights.cpp), reported
    zero = luxcore_sky.sky_dir_in([0, 0, 0], t)
    assert isinstance(zero, Approx) and zero.value == [0.0, 0.0, 1.0] and "default" in zero.reason


def test_a_mitsuba_sky_becomes_a_luxcore_sky2_with_its_zenith_up(tmp_path):
    scene = mitsuba(tmp_path, '<emitter type="sky"><vector name="sunDirection" x="0" y="1" z="1"/></emitter>')
    out = transpiler.save(scene, tmp_path / "o", "luxcore")
    scn = (out.parent / "in.scn").read_text()
    assert "scene.lights.light.dir = 0.0 -0.7071067811865475 0.7071067811865475" in scn
    # column-major: LuxCore's local +Z (its zenith) goes to the world's +Y
    assert "scene.lights.light.transformation = 1.0 0.0 0.0 0.0 0.0 0.0 -1.0 0.0 0.0 1.0 0.0 0.0" in scn
    back = transpiler.load(out)
    sky = next(light for light in back.tree["lights"] if light["type"] == "sky")
    assert np.allclose(sky["params"]["sun_direction"], [0, 2 ** -0.5, 2 ** -0.5])
    assert np.allclose(sky["params"]["to_world"], np.eye(4))


def test_luxcore_sky2_reaches_mitsuba3_with_the_sun_above_its_horizon(tmp_path):
    cfg = CORPUS / "LuxCoreRender__LuxCore/scenes/sky/sky2.cfg"
    if not cfg.exists():
        pytest.skip("../shared/corpus is absent")
    from lxml import etree

    out, _ = transpiler.convert(cfg, tmp_path / "o", "mitsuba-3", allow_outside_assets=True)
    emitter = etree.parse(str(out)).find(".//emitter[@type='sunsky']")
    d = np.array([float(emitter.find("vector[@name='sun_direction']").get(k)) for k in "xyz"])
    m = np.array([float(x) for x in emitter.find("transform/matrix").get("value").split()]).reshape(4, 4)
    local = np.linalg.solve(m[:3, :3], d)  # Mitsuba 3's sunsky is Z-up in its local frame
    assert local[2] == pytest.approx(0.783085, abs=1e-5)  # LuxCore's dir z: the sun's elevation is kept


SKY_ONLY = """scene.camera.type = "perspective"
scene.camera.lookat.orig = 0 0 0
scene.camera.lookat.target = {target}
scene.camera.up = 0 0 1
scene.camera.fieldofview = 20
scene.lights.sky.type = sky2
scene.lights.sky.dir = 0 0.7071 0.7071
scene.lights.sky.turbidity = 2.2
scene.lights.sky.gain = 2 2 2
"""


def test_sky2_gain_round_trips_through_the_calibration(tmp_path):
    (tmp_path / "s.scn").write_text(SKY_ONLY.format(target="0 0.001 1"))
    (tmp_path / "s.cfg").write_text('scene.file = "s.scn"\nfilm.width = 8\nfilm.height = 8\n')
    scene = transpiler.load(tmp_path / "s.cfg")
    sky = next(light for light in scene.tree["lights"] if light["type"] == "sky")
    assert sky["params"]["scale"] == pytest.approx(2 * luxcore_sky.SKY2_PER_SUNSKY)
    out = transpiler.save(scene, tmp_path / "o", "luxcore")
    assert "scene.lights.light.gain = 2.0 2.0 2.0" in (out.parent / "s.scn").read_text()


@pytest.mark.skipif(any(__import__("importlib").util.find_spec(m) is None for m in ("mitsuba", "pyluxcore")),
                    reason="needs mitsuba and pyluxcore")
@pytest.mark.parametrize("target", ["0 0.001 1", "0 -1 0.3", "1 0 0.3"], ids=["zenith", "away", "side"])
def test_a_sky2_renders_as_bright_in_mitsuba3_as_in_luxcore(target, tmp_path):
    """The calibration: LuxCore renders its sky2, Mitsuba 3 our conversion (a sunsky), means within 15%."""
    from transpiler.verify.adapters import LuxCore, Mitsuba3
    from transpiler.verify.settings import RenderSettings

    (tmp_path / "s.scn").write_text(SKY_ONLY.format(target=target))
    (tmp_path / "s.cfg").write_text('scene.file = "s.scn"\nfilm.width = 8\nfilm.height = 8\n')
    m3, _ = transpiler.convert(tmp_path / "s.cfg", tmp_path / "m3", "mitsuba-3")
    s = RenderSettings(8, 8, 16, 2, "path", 1)
    lux = float(LuxCore().render(tmp_path / "s.cfg", s, [0, 1], tmp_path / "w").mean())
    mts = float(Mitsuba3().render(m3, s, [0, 1], tmp_path / "w").mean())
    print(f"{target}: LuxCore {lux:.1f}, Mitsuba 3 {mts:.1f}, ratio {mts / lux:.3f}")
    assert mts / lux == pytest.approx(1.0, abs=0.15)

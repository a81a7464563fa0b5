"""Environment maps and Tungsten's infinite_sphere (rules/tungsten.yaml): a lat-long map keeps its texels in the
same world directions, through the fixed frame change Q between Mitsuba's lat-long parameterisation (the canonical
one) and Tungsten's (tunabrain/tungsten src/core/primitives/InfiniteSphere.cpp uvToDirection/directionToUV)."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from transpiler import api

# Q takes a Mitsuba lat-long direction to the Tungsten one of the same texel: x -> -z, z -> x (about +y)
Q = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]], dtype=float)
ROT = "<rotate y=\"1\" angle=\"30\"/><rotate x=\"1\" angle=\"10\"/>"


def write_env(folder):
    h, w = 32, 64
    v, u = np.mgrid[0:h, 0:w]
    img = np.stack([(u + 0.5) / w * 2, (v + 0.5) / h * 2, 0.3 + (u < w // 4) * 1.5], axis=-1).astype("<f4")
    (folder / "env.pfm").write_bytes(b"PF\n%d %d\n-1.0\n" % (w, h) + img[::-1].tobytes())
    scene = folder / "env.xml"
    scene.write_text(f"""<scene version="3.0.0">
 <integrator type="path"><integer name="max_depth" value="3"/></integrator>
 <sensor type="perspective"><float name="fov" value="100"/>
  <transform name="to_world"><lookat origin="0,0,0" target="1,0.3,0.5" up="0,1,0"/></transform>
  <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/></film></sensor>
 <emitter type="envmap"><string name="filename" value="env.pfm"/><transform name="to_world">{ROT}</transform></emitter>
 <shape type="sphere"><point name="center" x="3" y="0" z="1"/><float name="radius" value="0.6"/><bsdf type="diffuse"/></shape>
</scene>""")
    return scene


def test_an_envmap_becomes_an_infinite_sphere_in_tungstens_frame(tmp_path):
    src = write_env(tmp_path)
    to_world = api.load(src).tree["lights"][0]["params"]["to_world"]
    out, report = api.convert(src, tmp_path / "out", "tungsten")
    doc = json.loads(out.read_text())
    sky = next(p for p in doc["primitives"] if p["type"] == "infinite_sphere")
    assert sky["emission"] == "env.pfm" and (out.parent / "env.pfm").is_file()
    assert np.allclose(np.reshape(sky["transform"], (4, 4)), to_world @ Q.T, atol=1e-12)
    # rendering the output replaces no file beside it: the map is env.pfm, the render env-render.pfm
    assert doc["renderer"]["hdr_output_file"] == "env-render.pfm" and doc["renderer"]["overwrite_output_files"] is False
    back = api.load(out).tree["lights"][0]
    assert back["type"] == "envmap" and np.allclose(back["params"]["to_world"], to_world, atol=1e-12)
    assert not [e for e in report.entries if e.status in ("approximated", "dropped") and "light" in e.element]


def test_a_scaled_envmap_is_reported(tmp_path):
    src = write_env(tmp_path)
    src.write_text(src.read_text().replace('value="env.pfm"/>', 'value="env.pfm"/><float name="scale" value="2"/>'))
    _, report = api.convert(src, tmp_path / "out", "tungsten")
    assert [(e.status, e.reason.split(":")[0]) for e in report.entries
            if e.stage == "export" and "light" in e.element and e.param == "scale"] == [
        ("approximated", "a lat-long map written as Tungsten's emission file name has no scale")]


def test_an_image_emission_given_as_a_texture_object_is_dropped_and_said(tmp_path):
    """A bitmap object (with its own scale or gamma) is not read as an envmap yet: dropped with the reason, not
    turned into a constant light of a texture."""
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps({"primitives": [{"type": "infinite_sphere",
                                                 "emission": {"type": "bitmap", "file": "env.pfm", "scale": 2}}]}))
    (tmp_path / "env.pfm").write_bytes(b"PF\n1 1\n-1.0\n" + bytes(12))
    s = api.load(scene)
    assert s.tree["lights"] == []
    assert [(e.status, e.reason) for e in s.report.entries if "infinite_sphere" in e.element] == [
        ("dropped", "this Tungsten emitter has no counterpart")]


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("tungsten") is None or __import__("importlib").util.find_spec("mitsuba") is None,
                    reason="needs tungsten on PATH and mitsuba")
def test_the_envmap_renders_alike_in_mitsuba3_and_tungsten(tmp_path):
    src = write_env(tmp_path)
    res = subprocess.run([sys.executable, "-m", "transpiler", "verify", str(src), "--to", "tungsten", "--spp", "16",
                          "--seeds", "4", "-o", str(tmp_path / "v"), "-q"], capture_output=True, text=True)
    assert res.returncode == 0 and res.stdout.lstrip().startswith("pass"), res.stdout + res.stderr

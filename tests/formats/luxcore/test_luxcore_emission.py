"""LuxCore material emission with a power (issue 5): with emission.power x emission.efficiency > 0 LuxCore
normalises the radiance by the emitting object's world area,
Le = emission x gain x P x efficiency / (Y(emission) x pi x A)
(src/slg/materials/material.cpp UpdateEmittedFactor; src/slg/lights/trianglelight.cpp Preprocess: A is
mesh->GetMeshArea(localToWorld), the whole mesh of one scene object; Y = 0.212671 R + 0.715160 G +
0.072169 B, include/luxrays/core/color/color.h). Import applies it, export writes the radiance with
power 0 and efficiency 0. Checked at exact values and by rendering: LuxCore on the source scene
against Mitsuba 3 on our conversion of it."""
from __future__ import annotations

import math

import numpy as np
import pytest

from luxcore_render import needs_luxcore, render_luxcore

import transpiler
from transpiler import meshes

C = (0.5, 0.25, 1.0)
Y = 0.212671 * 0.5 + 0.715160 * 0.25 + 0.072169 * 1.0  # 0.3572945
# A 2 x 3 rectangle in z = 0 (area 6), front face +z.
QUAD = "-1 -1.5 0  1 -1.5 0  1 1.5 0  -1 1.5 0"


def _scene(tmp_path, material: str, objects: str = "") -> dict:
    (tmp_path / "s.scn").write_text(f"""scene.camera.lookat.orig = 0 0 5
scene.camera.lookat.target = 0 0 0
scene.materials.lamp.type = matte
scene.materials.lamp.kd = 0 0 0
scene.materials.lamp.emission = {' '.join(map(str, C))}
{material}
scene.objects.quad.material = lamp
scene.objects.quad.vertices = {QUAD}
scene.objects.quad.faces = 0 1 2  0 2 3
{objects}""")
    return transpiler.load(tmp_path / "s.scn")


def _radiance(scene, k: int = 0) -> np.ndarray:
    return np.asarray(scene.tree["shapes"][k]["emitter"]["params"]["radiance"]["rgb"])


def _entry(scene, param: str = "emission"):
    return next(e for e in scene.report.entries if e.stage == "import" and e.param == param)


def test_power_is_normalised_by_the_object_area(tmp_path):
    # P = 10 W, efficiency 3 (legacy spelling), gain 2: Le = c x 2 x 30 / (0.3572945 x pi x 6) = c x 8.908894
    s = _scene(tmp_path, "scene.materials.lamp.emission.gain = 2 2 2\nscene.materials.lamp.emission.power = 10\n"
                         "scene.materials.lamp.emission.efficency = 3")
    expected = np.array(C) * 2 * 30 / (Y * math.pi * 6)
    assert np.allclose(_radiance(s), [4.454447, 2.227224, 8.908894], atol=1e-6)
    assert np.allclose(_radiance(s), expected, rtol=1e-12)
    e = _entry(s)
    assert e.status == "converted" and e.converter == "luxcore.values.emission_radiance"


def test_the_area_is_in_world_space_and_per_object(tmp_path):
    # One material on two objects: the quad stretched x2 along x (area 12) and the plain quad (area 6).
    s = _scene(tmp_path, "scene.materials.lamp.emission.power = 10\nscene.materials.lamp.emission.efficiency = 3",
               f"scene.objects.quad.transformation = 2 0 0 0  0 1 0 0  0 0 1 0  0 0 4 1\n"
               f"scene.objects.other.material = lamp\nscene.objects.other.vertices = {QUAD}\n"
               "scene.objects.other.faces = 0 1 2  0 2 3")
    by_area = {12: np.array(C) * 30 / (Y * math.pi * 12), 6: np.array(C) * 30 / (Y * math.pi * 6)}
    assert np.allclose(_radiance(s, 0), by_area[12], rtol=1e-12)
    assert np.allclose(_radiance(s, 1), by_area[6], rtol=1e-12)


def test_a_ply_mesh_area_is_read_from_the_file(tmp_path):
    from transpiler.meshio import Mesh
    from transpiler.meshio.ply import write_ply

    pos = np.array([float(x) for x in QUAD.split()]).reshape(4, 3)
    write_ply(Mesh(pos, np.array([[0, 1, 2], [0, 2, 3]])), tmp_path / "quad.ply")
    (tmp_path / "s.scn").write_text(f"""scene.materials.lamp.type = matte
scene.materials.lamp.emission = {' '.join(map(str, C))}
scene.materials.lamp.emission.power = 10
scene.materials.lamp.emission.efficiency = 3
scene.shapes.q.type = mesh
scene.shapes.q.ply = quad.ply
scene.objects.quad.shape = q
scene.objects.quad.material = lamp
scene.objects.quad.transformation = 1 0 0 0  0 3 0 0  0 0 1 0  0 0 0 1
""")
    s = transpiler.load(tmp_path / "s.scn")
    assert np.allclose(_radiance(s), np.array(C) * 30 / (Y * math.pi * 18), rtol=1e-9)
    assert meshes.mesh_file_area(tmp_path / "quad.ply") == pytest.approx(6.0)


def test_normalizebycolor_false_and_the_emission_cone(tmp_path):
    s = _scene(tmp_path, "scene.materials.lamp.emission.power = 10\nscene.materials.lamp.emission.efficiency = 3\n"
                         "scene.materials.lamp.emission.normalizebycolor = 0")
    assert np.allclose(_radiance(s), np.array(C) * 30 / (math.pi * 6), rtol=1e-12)
    # theta 30: the normalisation is over the cone, 2 pi (1 - cos 30); the hemisphere emission is approximated
    s = _scene(tmp_path, "scene.materials.lamp.emission.power = 10\nscene.materials.lamp.emission.efficiency = 3\n"
                         "scene.materials.lamp.emission.theta = 30")
    k = 2 * math.pi * (1 - math.cos(math.radians(30)))
    assert np.allclose(_radiance(s), np.array(C) * 30 / (Y * k * 6), rtol=1e-12)
    assert _entry(s).status == "approximated" and "30 degrees" in _entry(s).reason


def test_no_power_is_emission_times_gain(tmp_path):
    s = _scene(tmp_path, "scene.materials.lamp.emission.gain = 2 3 4\nscene.materials.lamp.emission.power = 10")
    assert np.allclose(_radiance(s), [1.0, 0.75, 4.0])  # efficiency 0: no normalisation
    s = _scene(tmp_path, "scene.materials.lamp.emission.gain = 2 2 2\nscene.materials.lamp.emission.gain.normalizebycolor = 1")
    assert np.allclose(_radiance(s), np.array(C) * 2 / Y, rtol=1e-12)


def test_efficiency_wins_over_the_legacy_spelling(tmp_path):
    s = _scene(tmp_path, "scene.materials.lamp.emission.power = 10\nscene.materials.lamp.emission.efficency = 3\n"
                         "scene.materials.lamp.emission.efficiency = 6")
    assert np.allclose(_radiance(s), np.array(C) * 60 / (Y * math.pi * 6), rtol=1e-12)
    assert _entry(s, "emission.efficency").status == "dropped"


def test_export_writes_radiance_with_power_0_and_reads_back(tmp_path):
    s = _scene(tmp_path, "scene.materials.lamp.emission.power = 10\nscene.materials.lamp.emission.efficiency = 3")
    out = transpiler.save(s, tmp_path / "o", "luxcore")
    scn = out.with_suffix(".scn").read_text().splitlines()
    emit = [ln for ln in scn if ".emission" in ln]
    assert any(ln.endswith(".emission.power = 0") for ln in emit) and any(ln.endswith(".emission.efficiency = 0") for ln in emit)
    assert any(ln.endswith(".emission.gain = 1.0 1.0 1.0") for ln in emit)
    back = transpiler.load(out)
    assert np.allclose(_radiance(back), _radiance(s), rtol=1e-12)


# A 2 x 3 lamp facing down (power 20 W at efficiency 1) over a grey floor, seen from the side and below.
LAMP_SCN = """scene.camera.lookat.orig = 0 -7 1
scene.camera.lookat.target = 0 0 1.2
scene.camera.up = 0 0 1
scene.camera.fieldofview = 50
scene.materials.floor.type = matte
scene.materials.floor.kd = 0.5 0.5 0.5
scene.materials.lamp.type = matte
scene.materials.lamp.kd = 0 0 0
scene.materials.lamp.emission = 1 0.8 0.6
scene.materials.lamp.emission.power = 20
scene.materials.lamp.emission.efficiency = 1
scene.objects.floor.material = floor
scene.objects.floor.vertices = -5 -5 0  5 -5 0  5 5 0  -5 5 0
scene.objects.floor.faces = 0 1 2  0 2 3
scene.objects.lamp.material = lamp
scene.objects.lamp.vertices = -1 -1.5 2  -1 1.5 2  1 1.5 2  1 -1.5 2
scene.objects.lamp.faces = 0 1 2  0 2 3
"""
LAMP_CFG = """scene.file = lamp.scn
renderengine.type = PATHCPU
sampler.type = SOBOL
path.pathdepth.total = 3
path.pathdepth.diffuse = 3
path.pathdepth.glossy = 3
path.pathdepth.specular = 3
film.width = 48
film.height = 32
film.filter.type = BOX
film.filter.width = 0.5
"""


@needs_luxcore
def test_normalised_lamp_renders_alike_in_luxcore_and_mitsuba3(tmp_path):
    """LuxCore renders the source scene (power-normalised lamp), Mitsuba 3 our conversion of it (explicit
    radiance c x 20 / (pi x 6 x Y(c)) = c x 1.28129): the mean of each channel agrees within 3% (measured
    -1.2%); without the normalisation it would be off by the factor 1.28."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    (tmp_path / "lamp.scn").write_text(LAMP_SCN)
    (tmp_path / "lamp.cfg").write_text(LAMP_CFG)
    scene = transpiler.load(tmp_path / "lamp.cfg")
    le = np.asarray(scene.tree["shapes"][1]["emitter"]["params"]["radiance"]["rgb"])
    y = 0.212671 * 1 + 0.715160 * 0.8 + 0.072169 * 0.6
    assert np.allclose(le, np.array([1, 0.8, 0.6]) * 20 / (math.pi * 6 * y), rtol=1e-12)
    mts = transpiler.save(scene, tmp_path / "mts", "mitsuba-3")
    ref = np.asarray(mi.render(mi.load_file(str(mts)), spp=256), dtype=np.float64)[..., :3]
    img = render_luxcore(tmp_path / "lamp.cfg", tmp_path / "lamp.npy", 48, 32, 256).astype(np.float64)
    ratio = img.mean(axis=(0, 1)) / ref.mean(axis=(0, 1))
    print(f"\nnormalised lamp: mean RGB LuxCore (source) / Mitsuba 3 (converted) = {np.round(ratio, 4).tolist()}")
    assert np.all(np.abs(ratio - 1) < 0.03)


SPHERE_LAMP_PBRT = """LookAt 0 -6 3  0 0 0  0 0 1
Camera "perspective" "float fov" [ 40 ]
Film "image" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]
Integrator "path" "integer maxdepth" [ 1 ]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 20 20 20 ]
  Material "matte" "rgb Kd" [ 0 0 0 ]
  Translate 0 0 1.5
  Shape "sphere" "float radius" [ 0.3 ]
AttributeEnd
Material "matte" "rgb Kd" [ 0.5 0.5 0.5 ]
Shape "trianglemesh" "point P" [ -4 -4 0  4 -4 0  4 4 0  -4 4 0 ] "integer indices" [ 0 1 2  0 2 3 ]
WorldEnd
"""


@needs_luxcore
def test_a_tessellated_sphere_light_is_sampled_directly(tmp_path):
    """A sphere light becomes a mesh of thousands of triangles in LuxCore, whose default
    `emission.directlightsampling.type = AUTO` turns direct light sampling off above 256 triangles
    (src/slg/lights/trianglelight.cpp TriangleLight::IsDirectLightSamplingEnabled): rendered with one bounce, the
    floor was black. The writer enables it, and the floor under the lamp is lit, as pbrt lights it."""
    src = tmp_path / "lamp.pbrt"
    src.write_text(SPHERE_LAMP_PBRT)
    out = transpiler.save(transpiler.load(src), tmp_path / "lux", "luxcore")
    scn = (tmp_path / "lux" / "lamp.scn").read_text()
    assert 'emission.directlightsampling.type = "ENABLED"' in scn
    img = render_luxcore(out, tmp_path / "img.npy", 16, 16, 16)
    floor = img[11:16, 4:12]  # the floor below and in front of the lamp
    assert floor.mean() > 0.05 and (floor > 0).mean() > 0.9

"""LuxCoreRender SDL reader (issue 5): the property grammar, the .cfg/.scn split, the native tree
(one node per camera, texture, volume, material, light and object), the canonical values the
rules make of it, and located one-line errors on bad input."""
from __future__ import annotations

import math

import numpy as np
import pytest

import transpiler
from transpiler import formats
from transpiler.errors import ParseError
from transpiler.readers.luxcore import read_luxcore

SCN = """# a comment
scene.camera.lookat.orig = 1 -5 2
scene.camera.lookat.target = 0 0 0
scene.camera.up = 0 0 1
scene.camera.fieldofview = 40
scene.textures.checks.type = checkerboard2d
scene.textures.checks.texture1 = 0.9 0.9 0.9
scene.textures.checks.texture2 = 0.1 0.1 0.1
scene.textures.checks.mapping.uvscale = 8 4
scene.textures.img.type = imagemap
scene.textures.img.file = "tex.png"
scene.textures.Implicit-C.type = constfloat3
scene.textures.Implicit-C.value = 0.25 0.5 0.75
scene.volumes.inside.type = clear
scene.volumes.inside.absorption = 0.1 0.2 0.3
scene.volumes.inside.ior = 1.33
scene.materials.floor.type = matte
scene.materials.floor.kd = checks
scene.materials.rough.type = roughmatte
scene.materials.rough.kd = Implicit-C
scene.materials.rough.sigma = 0.5
scene.materials.gold.type = metal2
scene.materials.gold.preset = gold
scene.materials.gold.uroughness = 0.05
scene.materials.gold.vroughness = 0.05
scene.materials.water.type = glass
scene.materials.water.volume.interior = inside
scene.materials.blend.type = mix
scene.materials.blend.material1 = floor
scene.materials.blend.material2 = gold
scene.materials.blend.amount = 0.25
scene.materials.lamp.type = matte
scene.materials.lamp.kd = 0 0 0
scene.materials.lamp.emission = 2 4 6
scene.materials.lamp.emission.gain = 0.5 0.5 0.5
scene.materials.lamp.kd = 0.1 0.1 0.1
scene.lights.bulb.type = point
scene.lights.bulb.position = 1 2 3
scene.lights.bulb.color = 1 1 1
scene.lights.bulb.gain = 2 2 2
scene.lights.spot.type = spot
scene.lights.spot.position = 0 0 5
scene.lights.spot.target = 0 0 0
scene.lights.spot.color = 3 3 3
scene.lights.spot.coneangle = 40
scene.lights.spot.conedeltaangle = 10
scene.lights.env.type = constantinfinite
scene.lights.env.color = 0.5 0.5 0.5
scene.shapes.box.type = mesh
scene.shapes.box.ply = 'box.ply'
scene.objects.floor.shape = box
scene.objects.floor.material = floor
scene.objects.floor.transformation = 1 0 0 0  0 1 0 0  0 0 1 0  3 4 5 1
scene.objects.lamp.ply = box.ply
scene.objects.lamp.material = lamp
scene.objects.pool.ply = box.ply
scene.objects.pool.material = water
"""

CFG = """scene.file = scene.scn
film.width = 40
film.height = 80
renderengine.type = PATHCPU
sampler.type = SOBOL
batch.haltspp = 32
path.pathdepth.total = 7
path.pathdepth.diffuse = 7
path.pathdepth.glossy = 7
path.pathdepth.specular = 7
"""


@pytest.fixture()
def scene_dir(tmp_path):
    from transpiler.meshio import Mesh
    from transpiler.meshio.ply import write_ply

    (tmp_path / "scene.scn").write_text(SCN)
    (tmp_path / "render.cfg").write_text(CFG)
    write_ply(Mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float), np.array([[0, 1, 2]]), None, None),
              tmp_path / "box.ply")
    from conftest import write_png8
    write_png8(tmp_path / "tex.png", np.full((2, 2, 3), 200, np.uint8))
    return tmp_path


def test_detect_recognises_cfg_and_scn(tmp_path):
    assert formats.detect(tmp_path / "a.cfg") == "luxcore"
    assert formats.detect(tmp_path / "a.scn") == "luxcore"


def test_native_tree(scene_dir):
    native = read_luxcore(scene_dir / "render.cfg")
    kinds = [(n.kind, n.type, n.id) for n in native.nodes]
    assert ("texture", "checkerboard2d", "checks") in kinds
    assert not any(i == "Implicit-C" for _, _, i in kinds)  # an exporter's inline constant is inlined
    assert ("camera", "perspective", None) in kinds and ("film", "film", None) in kinds
    assert ("sampler", "SOBOL", None) in kinds and ("integrator", "PATHCPU", None) in kinds
    by = {n.extra["name"]: n for n in native.nodes if n.kind == "shape"}
    assert by["floor"].id == "floor.object"  # the material 'floor' keeps the name: ids are shared by kinds
    floor = by["floor"]
    assert floor.transform[:3, 3].tolist() == [3.0, 4.0, 5.0]  # column-major: translation at 12..14
    assert floor.params["ply"].value == "box.ply" and floor.children["bsdf"] == "floor"
    lamp = by["lamp"]
    emitter = lamp.children["emitter"]
    assert emitter.kind == "light" and emitter.params["emission"].value.tolist() == [2, 4, 6]
    mat = {n.id: n for n in native.nodes if n.kind == "material"}
    assert mat["lamp"].params["kd"].value.tolist() == [0.1, 0.1, 0.1]  # the later definition wins
    assert "emission" not in mat["lamp"].params
    assert mat["rough"].params["kd"].value.tolist() == [0.25, 0.5, 0.75]
    assert mat["water"].params["interiorior"].value == 1.33  # the interior volume's IOR (LuxCore material.cpp ExtractInteriorIors)
    assert by["pool"].children["interior"] == "inside"
    assert mat["blend"].params["material1"].type == "ref"
    assert mat["floor"].params["kd"].type == "texture"


def test_canonical_values(scene_dir):
    tree = transpiler.load(scene_dir / "render.cfg").tree
    cam = tree["camera"]["params"]
    eye = np.asarray(cam["to_world"])[:3, 3]
    assert eye.tolist() == [1.0, -5.0, 2.0]
    # portrait 40x80: fieldofview 40 spans the height; canonical fov spans the width
    expect = math.degrees(2 * math.atan(math.tan(math.radians(20)) * 40 / 80))
    assert cam["fov"] == pytest.approx(expect, abs=1e-9)
    assert tree["film"]["params"]["width"] == 40 and tree["film"]["params"]["height"] == 80
    assert tree["sampler"]["type"] == "sobol" and tree["sampler"]["params"]["sample_count"] == 32
    # a depth limit of 7 lets 6 bounces through (pathtracer.cpp skips direct light at the last vertex)
    assert tree["integrator"]["type"] == "path" and tree["integrator"]["params"]["max_bounces"] == 6
    m = tree["materials"]
    assert m["floor"]["type"] == "twosided"
    assert m[m["floor"]["params"]["bsdf"]["ref"]]["params"]["reflectance"] == {"texture": "checks"}
    rough = m[m["rough"]["params"]["bsdf"]["ref"]]
    assert rough["params"]["sigma"] == pytest.approx(math.degrees(0.5))  # radians in LuxCore
    gold = m[m["gold"]["params"]["bsdf"]["ref"]]["params"]
    assert gold["eta"] == {"rgb": [0.0981, 0.3737, 1.5706]} and gold["alpha_u"] == 0.05
    assert gold["distribution"] == "ggx"
    assert m["water"]["params"]["int_ior"] == 1.33
    blend = m["blend"]["params"]
    assert blend["bsdf_a"] == {"ref": "floor"} and blend["bsdf_b"] == {"ref": "gold"} and blend["weight"] == 0.25
    t = tree["textures"]
    assert t["checks"]["params"]["uscale"] == 4.0 and t["checks"]["params"]["vscale"] == 2.0  # 1-wide checks
    assert t["img"]["params"]["gamma"] == 2.2  # LuxCore's default, on every image
    lights = {l["type"]: l for l in tree["lights"]}
    assert lights["point"]["params"]["intensity"]["rgb"] == pytest.approx([2 / (4 * math.pi)] * 3)
    assert lights["point"]["params"]["position"] == [1.0, 2.0, 3.0]
    assert lights["spot"]["params"]["intensity"] == {"rgb": [3.0, 3.0, 3.0]}
    assert lights["spot"]["params"]["cutoff_angle"] == 40 and lights["spot"]["params"]["beam_width"] == 30
    assert np.allclose(np.asarray(lights["spot"]["params"]["to_world"])[:3, 2], [0, 0, -1])
    assert lights["constant"]["params"]["radiance"] == {"rgb": [0.5, 0.5, 0.5]}
    shapes = dict(zip(("floor", "lamp", "pool"), tree["shapes"]))  # document order
    assert shapes["lamp"]["emitter"]["params"]["radiance"] == {"rgb": [1.0, 2.0, 3.0]}
    assert shapes["floor"]["params"]["uv_origin"] == "top"
    assert tree["media"]["inside"]["params"]["sigma_a"] == {"rgb": [0.1, 0.2, 0.3]}


def test_scn_alone(scene_dir):
    tree = transpiler.load(scene_dir / "scene.scn").tree
    assert tree["camera"]["type"] == "perspective" and "film" not in tree or tree.get("film") is None


@pytest.mark.parametrize("text, line, col, message", [
    ("scene.camera.fieldofview 40\n", 1, 1, "expected 'name = value'"),
    ("# ok\nscene.materials.m.type = matte\nscene.materials.m.kd = \"0.5\n", 3, 24, "unterminated quoted string"),
    ("scene.objects.o.ply = a.ply\nscene.objects.o.material = nope\n", 2, 28, "undefined material 'nope'"),
    ("scene.materials.m.type = matte\nscene.objects.o.ply = a.ply\nscene.objects.o.material = m\n"
     "scene.objects.o.transformation = 1 0 0\n", 4, 34, "16 finite numbers"),
    ("  = 3\n", 1, 3, "without a name"),
])
def test_located_errors(tmp_path, text, line, col, message):
    f = tmp_path / "bad.scn"
    f.write_text(text)
    with pytest.raises(ParseError) as exc:
        read_luxcore(f)
    assert exc.value.loc.line == line and exc.value.loc.col == col, str(exc.value)
    assert message in exc.value.message
    assert str(exc.value).startswith(f"{f}:{line}:{col}: ") and "\n" not in str(exc.value)


def test_missing_scene_file_is_located(tmp_path):
    f = tmp_path / "r.cfg"
    f.write_text("film.width = 10\nscene.file = nowhere.scn\n")
    with pytest.raises(ParseError) as exc:
        read_luxcore(f)
    assert str(exc.value).startswith(f"{f}:2:14: ")


def test_legacy_spellings(tmp_path):
    """Deprecated forms LuxCore still parses: a 6-number camera lookat (up forced to +z), top-level
    scene.infinitelight/sunlight/skylight, path.maxdepth setting all four depths, `efficency`."""
    (tmp_path / "s.scn").write_text(
        "scene.camera.lookat = 0 -5 1 0 0 1\nscene.camera.up = 1 0 0\n"
        "scene.infinitelight.file = env.exr\nscene.infinitelight.gamma = 1\n"
        "scene.lights.l.type = point\nscene.lights.l.power = 10\nscene.lights.l.efficency = 2\n"
        "scene.lights.l.color = 1 1 1\n")
    (tmp_path / "env.exr").write_bytes(b"")
    (tmp_path / "r.cfg").write_text("scene.file = s.scn\npath.maxdepth = 3\n")
    tree = transpiler.load(tmp_path / "r.cfg").tree
    m = np.asarray(tree["camera"]["params"]["to_world"])
    # up +z, not the file's; turned by one pixel of LuxCore's default 640 x 480, 45 deg film (its raster offset)
    assert m[:3, 3].tolist() == [0.0, -5.0, 1.0] and np.allclose(m[:3, 1], [0, 0, 1], atol=2e-3)
    types = sorted(l["type"] for l in tree["lights"])
    assert types == ["envmap", "point"]
    point = next(l for l in tree["lights"] if l["type"] == "point")
    assert point["params"]["intensity"]["rgb"] == pytest.approx([20 / (4 * math.pi)] * 3)  # P x efficacy / (4 pi Y)
    # the legacy path.maxdepth 3 sets every depth limit to 3 (PathTracer::ToProperties): 2 bounces
    assert tree["integrator"]["params"]["max_bounces"] == 2


def test_luxcore_one_pixel_raster_offset_is_folded_into_the_camera(tmp_path):
    """LuxCore renders its default window one pixel low (src/slg/cameras/perspective.cpp InitRay): a native
    camera is imported turned up by one pixel's angle, reported; the window this tool writes renders centred
    and reads back exact."""
    (tmp_path / "s.scn").write_text(
        "scene.camera.lookat.orig = 0 0 5\nscene.camera.lookat.target = 0 0 0\nscene.camera.up = 0 1 0\n"
        "scene.camera.fieldofview = 50\n")
    (tmp_path / "r.cfg").write_text("scene.file = s.scn\nfilm.width = 64\nfilm.height = 40\n")
    scene = transpiler.load(tmp_path / "r.cfg")
    m = np.asarray(scene.tree["camera"]["params"]["to_world"])
    # the rendered window's centre is one pixel (2 x 0.625 / 40 screen units) above the axis
    phi = math.atan(0.625 * 2 / 40 * math.tan(math.radians(25)))
    forward = m[:3, 2]
    assert math.isclose(math.asin(forward[1]), phi, rel_tol=1e-9)  # turned up (towards +y)
    entry = next(e for e in scene.report.entries if e.param == "lookat.orig")
    assert entry.status == "approximated" and "+1 px off centre vertically" in entry.reason
    out, _ = transpiler.convert(tmp_path / "r.cfg", tmp_path / "o", "luxcore")
    again = transpiler.load(out)
    assert np.allclose(np.asarray(again.tree["camera"]["params"]["to_world"]), m, atol=1e-12)
    assert not any(e.param == "lookat.orig" and e.status == "approximated" for e in again.report.entries)

"""Expensive steps (issue 7, item 4; transpiler/engine/steps.py): fitting, resampling, tessellation and baking
run only for elements that need them, once per distinct element, and the report lists each with its time."""
from __future__ import annotations

import json

import numpy as np

from conftest import SCENES
from transpiler.images import Image, write_image

import transpiler

ZERO = {"computed": 0, "reused": 0}


def _spent(report) -> dict[str, dict]:
    return {k: {"computed": v["computed"], "reused": v["reused"]} for k, v in report.step_totals().items()}


def _plastics(tmp_path, n_shapes: int, materials: list[str], ids_per_shape: bool):
    """A Mitsuba 0.6 scene of `n_shapes` spheres; with ids_per_shape every sphere has its own roughplastic
    (with the diffuse reflectance of materials[i % 3]), else the spheres share one plastic per colour."""
    defs, shapes = [], []
    for i, rgb in enumerate(materials):
        if not ids_per_shape:
            defs.append(f'<bsdf type="roughplastic" id="p{i}"><rgb name="diffuseReflectance" value="{rgb}"/></bsdf>')
    for k in range(n_shapes):
        rgb = materials[k % len(materials)]
        if ids_per_shape:
            defs.append(f'<bsdf type="roughplastic" id="m{k}"><rgb name="diffuseReflectance" value="{rgb}"/></bsdf>')
        ref = f"m{k}" if ids_per_shape else f"p{k % len(materials)}"
        shapes.append(f'<shape type="sphere"><point name="center" x="{k}" y="0" z="0"/><ref id="{ref}"/></shape>')
    path = tmp_path / "plastics.xml"
    path.write_text('<scene version="0.6.0">\n' + "\n".join(defs + shapes) + "\n</scene>\n")
    return path


COLOURS = ["0.8, 0.1, 0.1", "0.1, 0.8, 0.1", "0.1, 0.1, 0.8"]


def test_a_hundred_shapes_sharing_three_plastics_cost_three_fits(tmp_path):
    _, report = transpiler.convert(_plastics(tmp_path, 100, COLOURS, False), tmp_path / "o", "pbrt-v3")
    assert _spent(report)["fitting"] == {"computed": 3, "reused": 0}
    assert [r["converter"] for r in report.steps] == ["fallbacks.materials.plastic_to_substrate"] * 3


def test_a_hundred_equal_materials_under_other_names_are_fitted_once_per_distinct_one(tmp_path):
    out, report = transpiler.convert(_plastics(tmp_path, 100, COLOURS, True), tmp_path / "o", "pbrt-v3")
    assert _spent(report)["fitting"] == {"computed": 3, "reused": 97}
    # a reused fit gives the same parameters as its own would: m0 and m3 share a colour
    text = out.read_text()
    lines = {name: line for line in text.splitlines() for name in ("m0", "m3", "m1")
             if line.startswith(f'MakeNamedMaterial "{name}"')}
    body = {k: text[text.index(v):].split("MakeNamedMaterial", 2)[1].split('"', 2)[2] for k, v in lines.items()}
    assert body["m0"] == body["m3"] != body["m1"]
    entry = json.loads(report.to_json())
    assert entry["step_totals"]["fitting"]["computed"] == 3 and len(entry["steps"]) == 100
    assert all(s["seconds"] >= 0 and s["source"] for s in entry["steps"])


def test_the_cornell_box_to_mitsuba3_spends_nothing_in_any_expensive_step(tmp_path):
    _, report = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o", "mitsuba-3")
    assert _spent(report) == {k: ZERO for k in ("resampling", "tessellation", "fitting", "baking")}
    assert report.steps == [] and "expensive steps" not in report.summary()


def test_a_scene_with_an_environment_map_spends_time_in_resampling_only(tmp_path):
    px = np.linspace(0, 1, 16 * 32 * 3, dtype=np.float32).reshape(16, 32, 3)
    write_image(Image(px), tmp_path / "sky.exr")
    (tmp_path / "env.xml").write_text('<scene version="0.6.0"><emitter type="envmap">'
                                      '<string name="filename" value="sky.exr"/></emitter>'
                                      '<shape type="sphere"><bsdf type="diffuse"/></shape></scene>')
    _, report = transpiler.convert(tmp_path / "env.xml", tmp_path / "o", "pbrt-v4")
    spent = report.step_totals()
    assert spent["resampling"]["computed"] == 1 and spent["resampling"]["seconds"] > 0
    assert all(spent[k]["computed"] == spent[k]["reused"] == 0 for k in ("tessellation", "fitting", "baking"))
    assert "expensive steps: resampling 1" in report.summary()


def test_shapes_the_target_lacks_are_tessellated_and_timed(tmp_path):
    (tmp_path / "cone.pbrt").write_text('WorldBegin\nShape "cone" "float radius" 1 "float height" 2\n'
                                        'Translate 3 0 0\nShape "cone" "float radius" 1 "float height" 2\nWorldEnd\n')
    _, report = transpiler.convert(tmp_path / "cone.pbrt", tmp_path / "o", "mitsuba-3")
    # the two cones differ in their transform, which the tessellation bakes in: two runs
    assert _spent(report)["tessellation"] == {"computed": 2, "reused": 0}


def test_step_keys_tell_types_apart_and_clones_share_only_read_only_arrays():
    """The step cache's key distinguishes 1, 1.0, True and '1' (as the JSON it replaced did); a cloned element
    shares a read-only array (a tessellated unit mesh) and copies a writeable one."""
    from transpiler.engine import steps

    keys = {steps.key_of("c", {"class": "shape", "type": "t", "params": {"x": v}}, {}) for v in (1, 1.0, True, "1", None)}
    assert len(keys) == 5
    frozen = np.arange(6.0)
    frozen.flags.writeable = False
    live = np.arange(6.0)
    e = {"params": {"positions": frozen, "normals": live, "nested": [{"a": 1.0}], "t": (1, "x")}}
    c = steps.clone(e)
    assert c["params"]["positions"] is frozen
    assert c["params"]["normals"] is not live and np.array_equal(c["params"]["normals"], live)
    assert c == {"params": {"positions": frozen, "normals": c["params"]["normals"], "nested": [{"a": 1.0}], "t": (1, "x")}}
    assert c["params"]["nested"] is not e["params"]["nested"]


def test_a_tessellation_is_computed_once_and_read_only():
    from transpiler.tessellate import tessellate

    a, dev_a = tessellate("sphere", {"radius": 1.0}, resolution=24)
    b, dev_b = tessellate("sphere", {"radius": 1.0, "to_world": np.eye(4)}, resolution=24)
    assert a is b and dev_a == dev_b
    assert not a.positions.flags.writeable and not a.indices.flags.writeable
    c, _ = tessellate("sphere", {"radius": 1.0}, resolution=32)
    assert c is not a and c.n_triangles > a.n_triangles


def test_a_mesh_file_is_read_once_per_export(tmp_path):
    """Inside meshes.shared_reads (one export) a file is parsed once however many shapes name it; changed on
    disk, it is read again; outside the block, every time."""
    import os

    from transpiler import meshes

    f = tmp_path / "m.obj"
    f.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    calls = []

    def load():
        calls.append(1)
        return len(calls)

    with meshes.shared_reads():
        assert [meshes.read_once(f, 0, load) for _ in range(5)] == [1] * 5
        assert meshes.read_once(f, 1, load) == 2  # another shape index of the file
        f.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n")
        os.utime(f, ns=(1, 1))
        assert meshes.read_once(f, 0, load) == 3
    assert meshes.read_once(f, 0, load) == 4 and meshes.read_once(f, 0, load) == 5


def test_a_mitsuba_scene_of_many_shapes_on_one_obj_reads_it_once(tmp_path, monkeypatch):
    from transpiler.meshio import obj

    (tmp_path / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    shapes = "".join(f'<shape type="obj"><string name="filename" value="m.obj"/>'
                     f'<transform name="toWorld"><translate x="{i}"/></transform></shape>' for i in range(20))
    sensor = ('<sensor type="perspective"><float name="fov" value="40"/><film type="hdrfilm">'
              '<integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>')
    (tmp_path / "s.xml").write_text(f'<scene version="0.6.0">{sensor}{shapes}</scene>')
    reads = []
    real = obj.read_obj
    monkeypatch.setattr(obj, "read_obj", lambda *a, **k: reads.append(a[0]) or real(*a, **k))
    scene = transpiler.load(tmp_path / "s.xml")
    before = len(reads)
    transpiler.save(scene, tmp_path / "out", "pbrt-v3")
    assert len(reads) - before == 1
    assert len(list((tmp_path / "out" / "meshes").iterdir())) == 1

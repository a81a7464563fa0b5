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

"""pbrt-v4's coateddiffuse and the canonical plastic are two models of a dielectric coat over a diffuse base:
every conversion says so (Bitterli's coffee rendered 33% apart in one tile with a clean report before)."""
from __future__ import annotations

import transpiler

SCENE = """LookAt 0 -5 2  0 0 0  0 0 1
Camera "perspective"
WorldBegin
Material "coateddiffuse" "rgb reflectance" [ 0.8 0.3 0.1 ] "float roughness" [ 0.1 ]
Shape "sphere"
"""


def test_coateddiffuse_is_reported_approximated(tmp_path):
    src = tmp_path / "s.pbrt"
    src.write_text(SCENE)
    scene = transpiler.load(src, "pbrt-v4")
    transpiler.save(scene, tmp_path / "m3", "mitsuba-3")
    hits = [e for e in scene.report.entries if e.status == "approximated" and "LayeredBxDF" in (e.reason or "")]
    assert hits and hits[0].element.startswith("material") and hits[0].source.endswith("s.pbrt:4:1")

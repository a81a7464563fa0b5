"""Shapes Tungsten has no primitive for (rules/tungsten.yaml `fallbacks:`): a cone, a cylinder, a partial sphere
and a disk with a hole are tessellated by the tessellation pass and written as OBJ meshes by the mesh-file pass,
reported; Tungsten renders them (tunabrain/tungsten src/core/primitives: Sphere, Disk, Quad, Cube, TriangleMesh are
its analytic and mesh primitives)."""
from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from transpiler import api
from transpiler.verify.adapters import Tungsten
from transpiler.verify.settings import RenderSettings

SCENE = """LookAt 0 -6 2  0 0 0.5  0 0 1
Camera "perspective" "float fov" [ 40 ]
Film "image" "integer xresolution" [ 32 ] "integer yresolution" [ 24 ]
WorldBegin
LightSource "infinite" "rgb L" [ 1 1 1 ]
Material "matte" "rgb Kd" [ 0.7 0.3 0.2 ]
Shape "cone" "float radius" [ 1 ] "float height" [ 2 ]
Shape "cylinder" "float radius" [ 0.5 ] "float zmin" [ 0 ] "float zmax" [ 1 ]
Shape "sphere" "float radius" [ 0.7 ] "float zmax" [ 0.3 ]
Shape "disk" "float radius" [ 1 ] "float innerradius" [ 0.5 ]
Shape "sphere" "float radius" [ 0.2 ]
WorldEnd
"""


def convert(tmp_path):
    src = tmp_path / "shapes.pbrt"
    src.write_text(SCENE)
    return api.convert(src, tmp_path / "out", "tungsten")


def test_shapes_tungsten_lacks_become_obj_meshes_and_the_report_says_so(tmp_path):
    out, report = convert(tmp_path)
    prims = json.loads(out.read_text())["primitives"]
    kinds = [p["type"] for p in prims if p["type"] != "infinite_sphere"]
    assert kinds == ["mesh", "mesh", "mesh", "mesh", "sphere"]  # the whole sphere stays a Tungsten sphere
    for p in prims:
        if p["type"] == "mesh":
            assert p["file"].endswith(".obj") and (out.parent / p["file"]).is_file()
    tessellated = [(e.stage, e.element, e.status) for e in report.entries if e.converter == "fallbacks.shapes.tessellate_shape"]
    assert tessellated == [("pass", f"shape ({t})", "approximated") for t in ("cone", "cylinder", "sphere", "disk")]
    assert [e.stage for e in report.entries if e.converter == "fallbacks.shapes.mesh_to_obj"] == ["pass"] * 4


@pytest.mark.skipif(shutil.which("tungsten") is None, reason="no tungsten executable on PATH")
def test_the_tessellated_shapes_render_in_tungsten(tmp_path):
    out, _ = convert(tmp_path)
    images = Tungsten().render(out, RenderSettings(32, 24, 1, 1, "path", 4), [0], tmp_path / "work")
    assert images.shape == (1, 24, 32, 3) and np.isfinite(images).all()
    # the shapes cover part of the frame: the red-brown matte is darker than the white sky behind it
    assert images[0, ..., 2].min() < 0.5 * images[0, ..., 2].max()

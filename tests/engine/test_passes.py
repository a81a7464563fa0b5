"""Passes: the named pipeline (order, what each pass needs and produces, when it applies), instance flattening
and tessellation with the figures they report, and that no converter writes a file (transpiler/generated.py)."""
from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import transpiler
from transpiler import converters, generated, meshes, passes
from transpiler.passes import flatten_instances
from transpiler.report import Report

CONVERTERS = Path(transpiler.__file__).parent / "converters"


def test_the_pipeline_is_named_ordered_and_says_what_each_pass_needs_and_produces():
    assert [p.name for p in passes.PIPELINE] == ["finite_normals", "flatten_instances", "tessellation", "mesh_files",
                                                 "envmap_resampling", "texture_baking"]
    for p in passes.PIPELINE:
        assert p.needs and p.produces and passes.by_name(p.name) is p
    # finite values complete the import (canonical.validate runs right after it); the rest depend on the target
    assert passes.planned(None) == ["finite_normals"]


FALLBACK_PASSES = ["tessellation", "mesh_files", "envmap_resampling"]


@pytest.mark.parametrize("target,expected", [("pbrt-v4", [*FALLBACK_PASSES, "texture_baking"]),
                                             ("mitsuba-3", [*FALLBACK_PASSES, "texture_baking"]),
                                             ("luxcore", ["flatten_instances", *FALLBACK_PASSES]),
                                             ("tungsten", ["flatten_instances", *FALLBACK_PASSES])])
def test_a_target_pass_applies_when_the_targets_rules_call_for_it(target, expected):
    """flatten_instances applies to a target whose rule table has no `instance` rule (has_no_instancing); a
    fallback pass to a target whose `fallbacks:` name one of its converters."""
    assert passes.planned(target) == expected


def test_tessellation_and_mesh_files_run_before_export_and_leave_the_tree_alone(tmp_path):
    """A cone for Mitsuba 3 is tessellated by the tessellation pass, then written as a PLY by the mesh-file pass:
    the exporter is given a plymesh, the report says both under stage `pass`, the loaded tree keeps its cone."""
    p = tmp_path / "c.pbrt"
    p.write_text('WorldBegin\nShape "cone" "float radius" [ 1 ] "float height" [ 2 ]\nShape "sphere"\nWorldEnd\n')
    s = transpiler.load(p)
    report = Report()
    tree = passes.run(s.tree, "mitsuba-3", report, {})
    assert [sh["type"] for sh in tree["shapes"]] == ["plymesh", "sphere"]
    assert [sh["type"] for sh in s.tree["shapes"]] == ["cone", "sphere"]
    assert Path(tree["shapes"][0]["params"]["filename"]["file"]).is_file()
    done = [(e.stage, e.converter, e.reason.split(" (now ")[1].split(";")[0].rstrip(")")) for e in report.entries]
    assert done == [("pass", "fallbacks.shapes.tessellate_shape", "trianglemesh"),
                    ("pass", "fallbacks.shapes.mesh_to_ply_top", "plymesh")]
    assert [r["step"] for r in report.steps] == ["tessellation"]
    # the whole sphere has a Mitsuba 3 rule: untouched, and nothing reported for it
    assert tree["shapes"][1] is s.tree["shapes"][1]


def test_a_procedural_texture_is_baked_before_export(tmp_path):
    """Mitsuba 3 has no fbm: the texture_baking pass makes it a constant under the same id, reported under stage
    `pass`; pbrt-v4 has fbm and gets the texture as it is."""
    p = tmp_path / "t.pbrt"
    p.write_text('WorldBegin\nTexture "n" "float" "fbm"\nMaterial "coateddiffuse" "texture roughness" "n"\n'
                 'Shape "sphere"\nWorldEnd\n')
    s = transpiler.load(p, "pbrt-v4")
    report = Report()
    tree = passes.run(s.tree, "mitsuba-3", report, {})
    assert tree["textures"]["n"]["type"] == "constant" and s.tree["textures"]["n"]["type"] == "fbm"
    assert [(e.stage, e.element, e.converter) for e in report.entries] == [
        ("pass", "texture 'n' (fbm)", "fallbacks.textures.texture_to_constant")]
    assert [r["step"] for r in report.steps] == ["baking"]
    assert passes.run(s.tree, "pbrt-v4", Report(), {}) is s.tree


def test_a_tree_without_fallbacks_to_run_is_returned_as_it_is(tmp_path):
    p = tmp_path / "s.pbrt"
    p.write_text('WorldBegin\nShape "sphere"\nWorldEnd\n')
    s = transpiler.load(p)
    report = Report()
    assert passes.run(s.tree, "mitsuba-3", report, {}) is s.tree and not report.entries


def test_run_flattens_for_a_target_without_instancing_and_leaves_the_tree_alone(tmp_path):
    s = scene_with_instances(tmp_path)
    report = Report()
    assert passes.run(s.tree, "pbrt-v4", report) is s.tree and not report.entries
    flat = passes.run(s.tree, "luxcore", report)
    assert flat["instances"] == [] and len(flat["shapes"]) == 2 and len(s.tree["instances"]) == 2
    # each copy, an inline mesh, then becomes a PLY with LuxCore's uv names (the mesh_files pass)
    assert [e.converter for e in report.entries] == ["pass.flatten_instances"] * 2 + \
        ["fallbacks.shapes.mesh_to_luxcore_ply"] * 2


def test_the_exporter_runs_no_pass(tmp_path):
    """Called with instances for a target without instancing, the exporter itself flattens nothing: passes.run
    (called by the API before it) does."""
    from transpiler.engine.exporter import Exporter
    from transpiler.engine.tables import load_table

    s = scene_with_instances(tmp_path)
    report = Report()
    Exporter(load_table("luxcore"), s.tree, report).run()
    assert not [e for e in report.entries if e.converter == "pass.flatten_instances"]


#: Calls that write a file or make a folder: none may appear in a converter (they ask generated.py for files).
_WRITERS = {"write_generated", "write_image", "write_bytes", "write_text", "write_ply", "write_obj", "write_wo3",
            "tofile", "mkdir", "makedirs", "unlink", "rmtree", "touch", "symlink_to", "hardlink_to"}
#: Names that write a file only as functions of these modules (`shutil.copy`; a dict's copy writes nothing).
_MODULE_WRITERS = {"shutil": {"copy", "copy2", "copyfile", "copytree", "move"}, "os": {"rename", "replace", "remove"}}


def _file_writes(path: Path) -> list[str]:
    """`file:line call` for each call in `path` that writes a file (an open() for writing included)."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
        owner = func.value.id if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) else None
        if name == "open":
            modes = [a.value for a in node.args[1:2] if isinstance(a, ast.Constant)]
            modes += [k.value.value for k in node.keywords if k.arg == "mode" and isinstance(k.value, ast.Constant)]
            if any(isinstance(m, str) and set(m) & set("wax+") for m in modes):
                found.append(f"{path.name}:{node.lineno} open")
        elif name in _WRITERS or name in _MODULE_WRITERS.get(owner or "", ()):
            found.append(f"{path.name}:{node.lineno} {name}")
    return found


def test_no_converter_writes_a_file():
    """Converters are functions of values; a file they need is a generated.FileRequest the exporter writes."""
    found = [w for f in sorted(CONVERTERS.glob("*.py")) for w in _file_writes(f)]
    assert found == []


def test_the_lint_sees_a_file_write(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("def f(p, m):\n    p.write_bytes(b'')\n    open(p, 'wb')\n    meshes.write_generated(m, 's')\n"
                   "    shutil.copy(p, p)\n    open(p).read()\n    dict(m).copy()\n")
    assert _file_writes(bad) == ["bad.py:2 write_bytes", "bad.py:3 open", "bad.py:4 write_generated",
                                 "bad.py:5 copy"]


def _mesh_element() -> dict:
    return {"class": "shape", "type": "trianglemesh", "id": "tri", "loc": "s.pbrt:2:1",
            "params": {"positions": np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]),
                       "indices": np.array([[0, 1, 2]])}}


@pytest.mark.parametrize("name,suffix", [("fallbacks.shapes.mesh_to_ply_top", ".ply"), ("fallbacks.shapes.mesh_to_ply_bottom", ".ply"),
                                         ("fallbacks.shapes.mesh_to_obj", ".obj"), ("fallbacks.shapes.mesh_to_luxcore_ply", "-st.ply")])
def test_a_mesh_fallback_asks_for_its_file_and_fulfil_writes_it(name, suffix):
    converters.load_all()
    before = set((meshes.generated_dir()).rglob("*"))
    new, detail, *_ = converters.get(name).func(_mesh_element(), {"options": {}})
    request = new["params"]["filename"]["file"]
    assert isinstance(request, generated.MeshFile) and detail.startswith("1 triangles")
    assert set(meshes.generated_dir().rglob("*")) == before  # nothing written by the converter
    generated.fulfil_element(new)
    path = Path(new["params"]["filename"]["file"])
    assert path.is_file() and path.name.endswith(suffix) and path == request.path()


def scene_with_instances(tmp_path):
    p = tmp_path / "i.pbrt"
    p.write_text('WorldBegin\nObjectBegin "tri"\nShape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] '
                 '"point P" [ 0 0 0 1 0 0 1 1 0 0 1 0 ]\nObjectEnd\n'
                 'AttributeBegin\nTranslate 5 0 0\nObjectInstance "tri"\nAttributeEnd\n'
                 'AttributeBegin\nTranslate 0 7 0\nObjectInstance "tri"\nAttributeEnd\nWorldEnd\n')
    return transpiler.load(p)


def test_flattening_copies_the_object_with_composed_transforms(tmp_path):
    s = scene_with_instances(tmp_path)
    report = Report()
    flat = flatten_instances(s.tree, report)
    assert flat["instances"] == [] and len(flat["shapes"]) == 2
    assert [list(sh["params"]["to_world"][:3, 3]) for sh in flat["shapes"]] == [[5, 0, 0], [0, 7, 0]]
    assert all("object" not in sh for sh in flat["shapes"])
    assert [e.reason for e in report.entries] == ["the target has no instancing: 1 shapes copied, 2 triangles created"] * 2
    assert len(s.tree["instances"]) == 2  # the input tree is not modified


def test_targets_with_instancing_keep_it(tmp_path):
    s = scene_with_instances(tmp_path)
    text = transpiler.save(s, tmp_path / "m", "mitsuba-0.6").read_text()
    assert text.count('type="instance"') == 2 and text.count('type="shapegroup"') == 1


@pytest.mark.parametrize("resolution,triangles", [(None, 64 * 2), (16, 16 * 2)])
def test_disk_with_a_hole_is_tessellated_for_mitsuba_with_its_deviation(tmp_path, resolution, triangles):
    p = tmp_path / "d.pbrt"
    p.write_text('WorldBegin\nShape "disk" "float innerradius" [ 0.5 ]\nWorldEnd\n')
    s = transpiler.load(p)
    transpiler.save(s, tmp_path / "m", "mitsuba-0.6", tessellation=resolution)
    entry = [e for e in s.report.entries if e.converter == "fallbacks.shapes.tessellate_shape"][0]
    assert f"{triangles} triangles" in entry.reason and "max deviation" in entry.reason
    dev = float(entry.reason.split("max deviation ")[1].split()[0])
    n = resolution or 64
    assert dev == pytest.approx(1 - np.cos(np.pi / n), rel=0.01)  # the sagitta of the outer circle
    from transpiler.meshio.ply import read_ply

    ply = next((tmp_path / "m" / "meshes").glob("*.ply"))
    mesh = read_ply(ply)
    rho = np.hypot(mesh.positions[:, 0], mesh.positions[:, 1])
    assert mesh.n_triangles == triangles and rho.min() == pytest.approx(0.5) and rho.max() == pytest.approx(1.0)


def test_whole_sphere_stays_analytic(tmp_path):
    p = tmp_path / "s.pbrt"
    p.write_text('WorldBegin\nShape "sphere" "float radius" [ 2 ]\nWorldEnd\n')
    text = transpiler.save(transpiler.load(p), tmp_path / "m", "mitsuba-0.6").read_text()
    assert 'type="sphere"' in text and "ply" not in text


def test_big_inline_meshes_go_to_ply_for_pbrt(tmp_path):
    from transpiler.meshio.ply import read_ply

    n = 20
    g = np.stack(np.meshgrid(np.arange(n), np.arange(n)), -1).reshape(-1, 2)
    pos = np.concatenate([g, np.zeros((len(g), 1))], 1).astype(float)
    q = np.arange(n * n).reshape(n, n)
    a, b, c, d = q[:-1, :-1].ravel(), q[:-1, 1:].ravel(), q[1:, 1:].ravel(), q[1:, :-1].ravel()
    idx = np.stack([a, b, c, a, c, d], 1).ravel()  # 2166 indices
    small = '"integer indices" [ 0 1 2 ] "point P" [ 0 0 0 1 0 0 0 1 0 ]'
    big = f'"integer indices" [ {" ".join(map(str, idx))} ] "point P" [ {" ".join(map(str, pos.ravel()))} ]'
    p = tmp_path / "m.pbrt"
    p.write_text(f'WorldBegin\nShape "trianglemesh" {small}\nShape "trianglemesh" {big}\nWorldEnd\n')
    out = transpiler.save(transpiler.load(p), tmp_path / "o", "pbrt-v3")
    text = out.read_text()
    assert text.count('Shape "trianglemesh"') == 1 and text.count('Shape "plymesh"') == 1
    mesh = read_ply(next((tmp_path / "o" / "meshes").glob("*.ply")))
    assert mesh.n_triangles == len(idx) // 3 and np.array_equal(mesh.indices.ravel(), idx)


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6", "luxcore"])
def test_a_conversion_writes_its_generated_meshes_outside_the_converters(tmp_path, monkeypatch, target):
    """Watching every generated-file write of a conversion (a tessellated disk, then a mesh file): each is made
    by generated.py for the exporter, none from inside a converter module."""
    import inspect

    writers = []
    real = meshes.ensure_generated

    def watched(*args, **kwargs):
        writers.append([Path(f.filename).parent.name for f in inspect.stack()[1:4]])
        return real(*args, **kwargs)

    monkeypatch.setattr(meshes, "ensure_generated", watched)
    p = tmp_path / "d.pbrt"
    p.write_text('WorldBegin\nShape "disk" "float innerradius" [ 0.5 ]\nWorldEnd\n')
    out, _ = transpiler.convert(p, tmp_path / "o", target)
    assert writers and all("converters" not in stack for stack in writers)
    assert list((tmp_path / "o").rglob("*.ply")) or list((tmp_path / "o").rglob("*.obj"))

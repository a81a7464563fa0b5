"""Passes: instance flattening and tessellation, with the figures they report."""
from __future__ import annotations

import numpy as np
import pytest

import transpiler
from transpiler.passes import flatten_instances
from transpiler.report import Report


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
    entry = [e for e in s.report.entries if e.converter == "fallback.tessellate"][0]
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

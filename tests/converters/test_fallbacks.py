"""Fallbacks that turn a canonical type a target lacks into one it has."""
from __future__ import annotations

import math

import pytest

from transpiler import converters

converters.load_all()


def fb(name):
    """The fallback `name` of the module of its class (fallbacks.materials, fallbacks.shapes)."""
    module = "shapes" if name.endswith("_to_mesh") else "materials"
    return converters.get(f"fallbacks.{module}.{name}").func


def mat(type_, id_=None, **params):
    return {"class": "material", "type": type_, "id": id_, "params": params}


def test_mixture_becomes_nested_blends_with_the_same_weights():
    scene = {"materials": {}}
    e = mat("mixture", "m", weights=[0.2, 0.3, 0.5], bsdf_0={"ref": "a"}, bsdf_1={"ref": "b"}, bsdf_2={"ref": "c"})
    out = fb("mixture_to_blend")(e, scene)
    inner = scene["materials"]["_m.blend1"]
    # blend1 = (0.4 a + 0.6 b), out = 0.5 blend1 + 0.5 c  ->  0.2 a + 0.3 b + 0.5 c
    assert inner["params"]["weight"] == pytest.approx(0.6)
    assert out["params"]["weight"] == pytest.approx(0.5) and out["params"]["bsdf_a"] == {"ref": "_m.blend1"}
    assert out["id"] == "m" and "_absorbed" not in out["params"]


def test_mixture_that_absorbs_light_says_so():
    scene = {"materials": {}}
    out = fb("mixture_to_blend")(mat("mixture", "m", weights=[0.3, 0.3], bsdf_0={"ref": "a"}, bsdf_1={"ref": "b"}), scene)
    assert out["params"]["_absorbed"] == pytest.approx(0.4)


def test_plastic_becomes_substrate_with_fresnel_f0():
    out, _ = fb("plastic_to_substrate")(mat("plastic", diffuse_reflectance=0.5, specular_reflectance=1.0,
                                            int_ior=1.5, ext_ior=1.0, alpha=0.2), {})
    assert out["type"] == "substrate" and out["params"]["specular_reflectance"] == pytest.approx(0.04)
    assert out["params"]["alpha_u"] == out["params"]["alpha_v"] == 0.2


def test_phong_exponent_becomes_alpha():
    out = fb("phong_to_plastic")(mat("phong", exponent=30.0), {})
    assert out["params"]["alpha"] == pytest.approx(math.sqrt(2 / 32))


def test_textured_alpha_survives_a_fallback():
    out = fb("ward_to_plastic")(mat("ward", alpha_u={"texture": "t"}, alpha_v={"texture": "t"}), {})
    assert out["params"]["alpha"] == {"texture": "t"}


def test_mask_over_twosided_diffuse_becomes_a_twosided_uber_with_opacity():
    scene = {"materials": {"ts": mat("twosided", "ts", bsdf={"ref": "d"}), "d": mat("diffuse", "d", reflectance=0.7)}}
    out = fb("mask_to_uber")(mat("mask", "Rug", opacity={"texture": "o"}, bsdf={"ref": "ts"}), scene)
    assert out["type"] == "twosided" and out["id"] == "Rug"
    uber = scene["materials"][out["params"]["bsdf"]["ref"]]
    assert uber["type"] == "uber" and uber["params"]["opacity"] == {"texture": "o"}
    assert uber["params"]["diffuse_reflectance"] == 0.7 and uber["params"]["specular_reflectance"] == 0.0


def test_rectangle_and_cube_meshes_are_exact():
    r = fb("rectangle_to_mesh")({"class": "shape", "type": "rectangle", "params": {}}, {})
    assert r["params"]["positions"].shape == (4, 3) and r["params"]["indices"].tolist() == [[0, 1, 2], [0, 2, 3]]
    c = fb("cube_to_mesh")({"class": "shape", "type": "cube", "params": {}}, {})
    assert c["params"]["positions"].shape == (24, 3) and c["params"]["indices"].shape == (12, 3)
    assert abs(c["params"]["positions"]).max() == 1.0


def test_spheres_and_disks_of_any_radius_share_the_unit_mesh():
    """A full sphere of radius r is the unit sphere's mesh under to_world x diag(r, r, r, 1), a disk's under
    diag(r, r, 1, 1) (its height kept): the same positions for every radius, so the content-hashed mesh files of a
    scene of many small spheres are one file; the deviation is stated for the real radius."""
    import numpy as np

    from transpiler.tessellate import tessellate

    tess = converters.get("fallbacks.shapes.tessellate_shape").func
    move = np.array([[1.0, 0, 0, 2], [0, 1, 0, 3], [0, 0, 1, 4], [0, 0, 0, 1]])
    outs = [tess({"class": "shape", "type": "sphere", "params": {"radius": r, "to_world": move}}, {}) for r in (0.3, 2.5)]
    unit, dev1 = tessellate("sphere", {"radius": 1.0})
    for (e, detail), r in zip(outs, (0.3, 2.5)):
        assert e["type"] == "trianglemesh" and np.array_equal(e["params"]["positions"], unit.positions)
        assert np.allclose(e["params"]["to_world"], move @ np.diag([r, r, r, 1.0]), rtol=0, atol=0)
        assert f"max deviation {dev1 * r:.3g}" in detail
    disk, _ = tess({"class": "shape", "type": "disk", "params": {"radius": 0.4, "height": 0.25}}, {})
    assert np.array_equal(disk["params"]["positions"], tessellate("disk", {"radius": 1.0, "height": 0.25})[0].positions)
    assert np.array_equal(disk["params"]["to_world"], np.diag([0.4, 0.4, 1.0, 1.0]))
    # clipped spheres and holed disks keep their own meshes
    clipped, _ = tess({"class": "shape", "type": "sphere", "params": {"radius": 0.5, "z_min": 0.0}}, {})
    assert "to_world" not in clipped["params"] and np.abs(clipped["params"]["positions"]).max() <= 0.5 + 1e-12
    holed, _ = tess({"class": "shape", "type": "disk", "params": {"radius": 0.5, "inner_radius": 0.1}}, {})
    assert "to_world" not in holed["params"]


def test_a_luxcore_scene_of_spheres_writes_one_mesh_file(tmp_path):
    import transpiler

    spheres = "".join(f'AttributeBegin\nTranslate {i} 0 0\nShape "sphere" "float radius" [ {0.1 + 0.05 * i} ]\nAttributeEnd\n'
                      for i in range(6))
    (tmp_path / "s.pbrt").write_text('LookAt 0 0 5 0 0 0 0 1 0\nCamera "perspective"\nWorldBegin\n'
                                     f'Material "matte"\n{spheres}WorldEnd\n')
    transpiler.convert(tmp_path / "s.pbrt", tmp_path / "lc", "luxcore")
    assert len(list((tmp_path / "lc" / "meshes").iterdir())) == 1

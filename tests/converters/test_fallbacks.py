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

"""The format converters (converters/common, pbrt_v3.py, mitsuba_0_6.py, mitsuba_3.py): each with its inverse, at the
edges."""
from __future__ import annotations

import numpy as np
import pytest

from transpiler import converters
from transpiler.converters import Approx

converters.load_all()


def fwd(name, *a):
    return converters.get(name).func(*a)


def inv(name, *a):
    return converters.get(converters.get(name).inverse).func(*a)


ROUND_TRIPS = [
    ("common.values.half", 3.0, ()),
    ("mitsuba_0_6.mitsuba_blackbody", np.array([6500.0, 2.0]), ()),
    ("common.film.filename_to_format", "render.png", ()),
    ("mitsuba_0_6.mitsuba_format", "png", ()),
    ("mitsuba_0_6.stops_to_scale", 1.5, ()),
    ("mitsuba_0_6.mitsuba_wrap", "zero", ()),
    ("pbrt_v3.pbrt3_filter", True, ()),
    ("common.camera.smaller_fov_to_x", 30.0, (400, 200)),
    ("common.camera.mitsuba_fov_to_x", 45.0, ("y", 640, 480)),
    ("pbrt_v3.pbrt3_dielectric_to_alpha", 0.0, (True,)),
    ("pbrt_v3.pbrt3_dielectric_to_alpha", 0.2, (True,)),
]


@pytest.mark.parametrize("name,value,args", ROUND_TRIPS, ids=[r[0] for r in ROUND_TRIPS])
def test_inverse_undoes_forward(name, value, args):
    there, _ = converters.unwrap(fwd(name, value, *args))
    back, _ = converters.unwrap(inv(name, there, *args))
    if isinstance(value, str):
        assert back == value or (name == "common.film.filename_to_format" and back.endswith(".png"))
    elif isinstance(value, np.ndarray):
        assert back == {"blackbody": 6500.0, "scale": 2.0}
    else:
        assert back == pytest.approx(value, rel=1e-9)


def test_stratified_grid_and_non_square_counts():
    assert fwd("common.sampler.stratified_count", 4, 4) == 16
    assert inv("common.sampler.stratified_count", 16) == 4
    odd = inv("common.sampler.stratified_count", 10)
    assert isinstance(odd, Approx) and odd.value == 4


def test_crop_window_in_pixels():
    window = fwd("common.film.mitsuba_crop_window", 100, 50, 200, 100, 400, 200)
    assert window == [0.25, 0.75, 0.25, 0.75]
    assert [fwd(n, window, 400, 200) for n in ("common.film.crop_offset_x", "common.film.crop_offset_y", "common.film.crop_width",
                                              "common.film.crop_height")] == [100, 50, 200, 100]


def test_mitsuba_disk_frame_round_trip():
    m, r, h = fwd("common.shape.mitsuba_disk", np.eye(4))
    assert (r, h) == (1.0, 0.0)
    w = inv("common.shape.mitsuba_disk", np.eye(4), 2.0, 0.5)
    assert np.allclose(w @ [1, 0, 0, 1], [2, 0, 0.5, 1])


def test_mitsuba_cylinder_frame():
    world, zmin, zmax = fwd("common.shape.mitsuba_cylinder", [0, 0, 0], [0, 2, 0], None)
    assert (zmin, zmax) == (0.0, 2.0)
    assert np.allclose(world[:3, 2], [0, 1, 0])  # local +z runs from p0 to p1


def test_gamma_defaults_follow_the_file_type():
    assert fwd("pbrt_v3.pbrt3_gamma", None, {"file": "/x/a.png"}) == "srgb"
    assert fwd("pbrt_v3.pbrt3_gamma", None, {"file": "/x/a.exr"}) == 1.0
    assert fwd("mitsuba_0_6.mitsuba_gamma", None, {"file": "a.jpg"}) == "srgb"
    assert fwd("mitsuba_0_6.mitsuba_gamma", -1.0, None) == "srgb"
    approx = inv("pbrt_v3.pbrt3_gamma", 2.2)
    assert isinstance(approx, Approx) and approx.value is True


def test_light_scale_product_and_its_inverse():
    assert fwd("common.light.scaled", {"rgb": [1.0, 2.0, 3.0]}, [2.0, 2.0, 2.0]) == {"rgb": [2.0, 4.0, 6.0]}
    assert fwd("common.light.scaled", 5.0, [1.0, 1.0, 1.0]) == 5.0
    assert fwd("common.light.scaled", {"blackbody": 3000.0, "scale": 1.0}, [2, 2, 2]) == {"blackbody": 3000.0, "scale": 2.0}
    assert inv("common.light.scaled", {"rgb": [2.0, 4.0, 6.0]}, [2.0, 2.0, 2.0]) == {"rgb": [1.0, 2.0, 3.0]}
    assert isinstance(fwd("common.light.scaled", {"texture": "t"}, [2, 2, 2]), Approx)


def test_conductor_presets():
    assert fwd("common.spectrum.mitsuba_conductor", "Au") == ({"named": "metal-Au-eta"}, {"named": "metal-Au-k"})
    assert fwd("common.spectrum.mitsuba_conductor", "none") == (0.0, 1.0)
    assert inv("common.spectrum.mitsuba_conductor", {"named": "metal-Au-eta"}, {"named": "metal-Au-k"}) == "Au"
    rgb = fwd("common.spectrum.conductor_spectrum_rgb", {"named": "metal-Cu-eta"})
    assert isinstance(rgb, Approx) and rgb.value["rgb"][0] == pytest.approx(0.1045, abs=1e-3)


def test_phase_function_g():
    node = inv("common.medium.g_of", 0.4)
    assert node.type == "hg" and fwd("common.medium.g_of", node) == 0.4
    assert inv("common.medium.g_of", 0.0).type == "isotropic"

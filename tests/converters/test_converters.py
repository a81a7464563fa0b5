"""Tests of the named value converters (transpiler/converters/*): known values
from the reference sheets, round trips and finiteness over each documented
domain, and the edges (clamps with Approx, ValueError)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from transpiler import transforms
from transpiler.converters import REGISTRY, Approx, get, load_all, pbrt_v3, unwrap
from transpiler.converters.common import camera, color, depth, envmap, ior, light, roughness, spectrum, spot
from transpiler.converters.common import filter as filt

load_all()

EXPECTED = {
    "common.roughness.pbrt3_to_alpha": "common.roughness.alpha_to_pbrt3",
    "common.roughness.alpha_to_pbrt3": "common.roughness.pbrt3_to_alpha",
    "common.roughness.pbrt3_remap_ok": None,
    "common.roughness.oren_nayar_sigma_to_mitsuba_alpha": "common.roughness.mitsuba_alpha_to_oren_nayar_sigma",
    "common.roughness.mitsuba_alpha_to_oren_nayar_sigma": "common.roughness.oren_nayar_sigma_to_mitsuba_alpha",
    "common.roughness.phong_exponent_to_alpha": "common.roughness.alpha_to_phong_exponent",
    "common.roughness.alpha_to_phong_exponent": "common.roughness.phong_exponent_to_alpha",
    "common.depth.mitsuba_to_bounces": "common.depth.bounces_to_mitsuba",
    "common.depth.bounces_to_mitsuba": "common.depth.mitsuba_to_bounces",
    "common.depth.pbrt_to_bounces": "common.depth.bounces_to_pbrt",
    "common.depth.bounces_to_pbrt": "common.depth.pbrt_to_bounces",
    "common.camera.fov_to_x": "common.camera.fov_from_x",
    "common.camera.fov_from_x": "common.camera.fov_to_x",
    "common.camera.pbrt_to_world": "common.camera.world_to_pbrt",
    "common.camera.world_to_pbrt": "common.camera.pbrt_to_world",
    "common.camera.pbrt_fov_to_x": "common.camera.x_to_pbrt_fov",
    "common.camera.x_to_pbrt_fov": "common.camera.pbrt_fov_to_x",
    "common.spot.pbrt_delta_to_beam": "common.spot.beam_to_pbrt_delta",
    "common.spot.beam_to_pbrt_delta": "common.spot.pbrt_delta_to_beam",
    "common.spot.mitsuba_default_beam": None,
    "common.light.pbrt3_point_position": "common.light.position_to_pbrt3",
    "common.light.position_to_pbrt3": "common.light.pbrt3_point_position",
    "common.light.pbrt_spot_to_world": "common.light.spot_to_world_to_pbrt",
    "common.light.spot_to_world_to_pbrt": "common.light.pbrt_spot_to_world",
    "common.light.pbrt_distant_direction": "common.light.direction_to_pbrt_distant",
    "common.light.direction_to_pbrt_distant": "common.light.pbrt_distant_direction",
    "common.envmap.pbrt_to_canonical": "common.envmap.canonical_to_pbrt",
    "common.envmap.canonical_to_pbrt": "common.envmap.pbrt_to_canonical",
    "common.color.srgb_to_linear": "common.color.linear_to_srgb",
    "common.color.linear_to_srgb": "common.color.srgb_to_linear",
    "common.color.spectrum_to_rgb": None,
    "common.color.rgb_luminance": None,
    "pbrt_v3.pbrt3_blackbody_to_planck": "pbrt_v3.planck_to_pbrt3_blackbody",
    "pbrt_v3.planck_to_pbrt3_blackbody": "pbrt_v3.pbrt3_blackbody_to_planck",
    "common.spectrum.conductor_rgb": None,
    "common.ior.named": None,
    "common.ior.fresnel_f0": "common.ior.f0_to_eta",
    "common.ior.f0_to_eta": "common.ior.fresnel_f0",
    "common.filter.pbrt3_gaussian_alpha_to_stddev": "common.filter.stddev_to_pbrt3_gaussian_alpha",
    "common.filter.stddev_to_pbrt3_gaussian_alpha": "common.filter.pbrt3_gaussian_alpha_to_stddev",
}


def val(x):
    return unwrap(x)[0]


def is_approx(x) -> bool:
    return isinstance(x, Approx)


def finite(x) -> bool:
    return bool(np.all(np.isfinite(np.asarray(val(x), dtype=np.float64))))


# ---------------------------------------------------------------- registry

def test_registry_has_every_name_with_its_inverse():
    for name, inv in EXPECTED.items():
        c = get(name)
        assert c.inverse == inv, name
        if inv is not None:
            assert get(inv).inverse == name, f"{inv} does not point back to {name}"
        assert c.doc and "\n" not in c.doc, f"{name} needs a one-line docstring"


def test_every_registered_inverse_exists():
    for name, c in REGISTRY.items():
        if c.inverse is not None:
            assert c.inverse in REGISTRY, f"{name}: inverse {c.inverse} not registered"


SCALAR_CONVERTERS = [
    "common.roughness.pbrt3_to_alpha", "common.roughness.alpha_to_pbrt3", "common.roughness.oren_nayar_sigma_to_mitsuba_alpha",
    "common.roughness.mitsuba_alpha_to_oren_nayar_sigma", "common.roughness.phong_exponent_to_alpha",
    "common.roughness.alpha_to_phong_exponent", "common.color.srgb_to_linear", "common.color.linear_to_srgb",
    "common.ior.fresnel_f0", "common.ior.f0_to_eta", "common.filter.pbrt3_gaussian_alpha_to_stddev",
    "common.filter.stddev_to_pbrt3_gaussian_alpha", "common.spot.mitsuba_default_beam",
]


@settings(max_examples=300)
@given(st.sampled_from(SCALAR_CONVERTERS),
       st.floats(allow_nan=True, allow_infinity=True, width=64))
def test_scalar_converters_never_return_non_finite(name, x):
    """Any float in: a finite result (possibly Approx) or a ValueError, never NaN/inf."""
    func = get(name).func
    try:
        res = func(x)
    except ValueError:
        return
    assert finite(res), f"{name}({x!r}) -> {res!r}"
    arr = np.array([x, 0.5, 2.0])
    try:
        res = func(arr)
    except ValueError:
        return
    assert finite(res) and np.shape(val(res)) == (3,)


# ---------------------------------------------------------------- roughness

PBRT_V3_TABLE = [(0.001, 0.047), (0.01, 0.139), (0.05, 0.313), (0.1, 0.462), (0.2, 0.684),
                 (0.3, 0.857), (0.5, 1.131), (1.0, 1.621)]  # pbrt-v3 src/core/microfacet.h RoughnessToAlpha


@pytest.mark.parametrize("r,alpha", PBRT_V3_TABLE)
def test_pbrt3_to_alpha_table(r, alpha):
    assert roughness.pbrt3_to_alpha(r) == pytest.approx(alpha, abs=1e-3)


def test_pbrt3_to_alpha_01():
    assert roughness.pbrt3_to_alpha(0.1) == pytest.approx(0.4621, abs=1e-3)


def test_remap_polynomial_is_monotone_increasing():
    x = np.linspace(np.log(1e-3), np.log(1e12), 200001)
    p = roughness._poly(x)
    assert np.all(np.diff(p) > 0)
    assert np.all(roughness._dpoly(x) > 0)
    # poly'' = 2 c2 + 6 c3 x + 12 c4 x^2 has no real root (negative discriminant), so poly'
    # is increasing everywhere, and poly'(ln 1e-3) > 0 makes poly increasing on the domain
    _, c1, c2, c3, c4 = roughness._C
    a, b, c = 12 * c4, 6 * c3, 2 * c2
    assert b * b - 4 * a * c < 0
    assert roughness._dpoly(np.log(1e-3)) > 0


@pytest.mark.parametrize("r", [0.0, 1e-8, -1.0, 1e-3])
def test_pbrt3_small_roughness_gives_minimum_alpha(r):
    a = roughness.pbrt3_to_alpha(r)
    assert not is_approx(a)
    assert a == roughness.ALPHA_MIN_REMAP
    assert 0.047 < a < 0.0474


def test_pbrt3_large_roughness():
    assert roughness.pbrt3_to_alpha(1.0) == pytest.approx(1.62142, abs=1e-12)
    a = roughness.pbrt3_to_alpha(10.0)
    assert a > 1 and finite(a)
    assert roughness.alpha_to_pbrt3(a) == pytest.approx(10.0, rel=1e-12)


@settings(max_examples=300)
@given(st.floats(min_value=1e-3, max_value=1e4))
def test_pbrt3_roughness_round_trip(r):
    a = roughness.pbrt3_to_alpha(r)
    back = roughness.alpha_to_pbrt3(a)
    assert not is_approx(back)
    assert back == pytest.approx(r, rel=1e-9)
    assert roughness.pbrt3_to_alpha(back) == pytest.approx(a, rel=1e-9)


@settings(max_examples=300)
@given(st.floats(min_value=roughness.ALPHA_MIN_REMAP, max_value=1e6))
def test_alpha_to_pbrt3_reproduces_alpha(alpha):
    r = roughness.alpha_to_pbrt3(alpha)
    assert not is_approx(r) and finite(r) and r >= 1e-3
    assert roughness.pbrt3_to_alpha(r) == pytest.approx(alpha, rel=1e-9)


def test_alpha_to_pbrt3_vectorised():
    alphas = np.array([[0.05, 0.1], [1.0, 3.0]])
    r = roughness.alpha_to_pbrt3(alphas)
    assert isinstance(r, np.ndarray) and r.shape == (2, 2)
    np.testing.assert_allclose(roughness.pbrt3_to_alpha(r), alphas, rtol=1e-9)


@pytest.mark.parametrize("alpha", [0.0, 1e-8, 0.01, 0.047])
def test_alpha_below_remap_minimum_is_approx(alpha):
    r = roughness.alpha_to_pbrt3(alpha)
    assert is_approx(r) and r.value == 1e-3 and r.reason
    vec = roughness.alpha_to_pbrt3(np.array([0.01, 0.5]))
    assert is_approx(vec) and vec.value[0] == 1e-3
    assert roughness.pbrt3_to_alpha(vec.value[1]) == pytest.approx(0.5, rel=1e-9)


def test_alpha_huge_is_clamped_finite():
    r = roughness.alpha_to_pbrt3(1e300)
    assert is_approx(r) and finite(r)


def test_remap_none_means_pbrt_default():
    # an argument the engine could not find arrives as None: pbrt's default remaproughness true
    assert roughness.pbrt3_to_alpha(0.1, None) == roughness.pbrt3_to_alpha(0.1)
    assert roughness.alpha_to_pbrt3(0.5, None) == roughness.alpha_to_pbrt3(0.5)
    with pytest.raises(ValueError):
        roughness.pbrt3_to_alpha(0.1, "maybe")


@pytest.mark.parametrize("remap", [False, "false"])
def test_no_remap_is_identity(remap):
    assert roughness.pbrt3_to_alpha(0.3, remap) == 0.3
    assert roughness.alpha_to_pbrt3(0.3, remap) == 0.3
    assert roughness.pbrt3_to_alpha(0.0, remap) == 0.0
    neg = roughness.pbrt3_to_alpha(-0.1, remap)
    assert is_approx(neg) and neg.value == 0.0


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), "rough"])
def test_roughness_rejects_non_finite(bad):
    with pytest.raises(ValueError):
        roughness.pbrt3_to_alpha(bad)
    with pytest.raises(ValueError):
        roughness.alpha_to_pbrt3(bad)


def test_textured_roughness_passes_through():
    tex = {"texture": "rough"}
    assert roughness.pbrt3_to_alpha(tex, False) == tex
    assert roughness.alpha_to_pbrt3(tex, "false") == tex
    for res in (roughness.pbrt3_to_alpha(tex), roughness.alpha_to_pbrt3(tex, True),
                roughness.oren_nayar_sigma_to_mitsuba_alpha(tex), roughness.mitsuba_alpha_to_oren_nayar_sigma(tex)):
        assert is_approx(res) and res.value == tex
    assert not roughness.pbrt3_remap_ok(tex)  # export then writes remaproughness false: exact


def test_pbrt3_remap_ok():
    m = roughness.ALPHA_MIN_REMAP
    assert roughness.pbrt3_remap_ok(0.3)
    assert roughness.pbrt3_remap_ok(m)
    assert roughness.pbrt3_remap_ok(0.3, 0.5)
    assert not roughness.pbrt3_remap_ok(0.3, 0.01)
    assert not roughness.pbrt3_remap_ok(0.01)
    assert not roughness.pbrt3_remap_ok(float("nan"))
    assert not roughness.pbrt3_remap_ok(float("inf"))
    assert roughness.pbrt3_remap_ok(np.array([0.1, 0.2]))
    assert not roughness.pbrt3_remap_ok(np.array([0.1, 0.02]))


def test_oren_nayar():
    assert roughness.oren_nayar_sigma_to_mitsuba_alpha(20.0) == pytest.approx(math.sqrt(2) * math.radians(20))
    assert roughness.mitsuba_alpha_to_oren_nayar_sigma(0.2) == pytest.approx(math.degrees(0.2 / math.sqrt(2)))
    assert roughness.oren_nayar_sigma_to_mitsuba_alpha(0.0) == 0.0
    neg = roughness.oren_nayar_sigma_to_mitsuba_alpha(-20.0)
    assert is_approx(neg) and neg.value == pytest.approx(roughness.oren_nayar_sigma_to_mitsuba_alpha(20.0))


@given(st.floats(min_value=0.0, max_value=1e4))
def test_oren_nayar_round_trip(sigma):
    a = roughness.oren_nayar_sigma_to_mitsuba_alpha(sigma)
    assert roughness.mitsuba_alpha_to_oren_nayar_sigma(a) == pytest.approx(sigma, rel=1e-12, abs=1e-12)


def test_phong_known():
    assert roughness.phong_exponent_to_alpha(30.0) == pytest.approx(0.25)
    assert roughness.alpha_to_phong_exponent(0.25) == pytest.approx(30.0)
    assert roughness.phong_exponent_to_alpha(0.0) == pytest.approx(1.0)
    assert roughness.alpha_to_phong_exponent(1.0) == pytest.approx(0.0)


@given(st.floats(min_value=0.0, max_value=1e8))
def test_phong_round_trip(n):
    a = roughness.phong_exponent_to_alpha(n)
    assert 0 < a <= 1
    assert roughness.alpha_to_phong_exponent(a) == pytest.approx(n, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("alpha", [0.0, 1e-8, 1.5, 10.0])
def test_phong_out_of_domain_alpha(alpha):
    n = roughness.alpha_to_phong_exponent(alpha)
    assert is_approx(n) and finite(n) and n.value >= 0
    assert is_approx(roughness.phong_exponent_to_alpha(-5.0))


# ---------------------------------------------------------------- depth

def test_depth_known():
    assert depth.mitsuba_to_bounces(6) == 5
    assert depth.bounces_to_mitsuba(5) == 6
    assert depth.mitsuba_to_bounces(1) == 0
    assert depth.mitsuba_to_bounces(-1) == -1
    assert depth.bounces_to_mitsuba(-1) == -1
    assert depth.pbrt_to_bounces(5) == 5
    assert depth.bounces_to_pbrt(5) == 5
    assert depth.mitsuba_to_bounces(6.0) == 5


def test_depth_edges():
    black = depth.mitsuba_to_bounces(0)
    assert is_approx(black) and black.value == 0 and "black" in black.reason
    unl = depth.bounces_to_pbrt(-1)
    assert is_approx(unl) and unl.value == 100 and unl.reason == "pbrt has no unlimited depth"
    assert depth.pbrt_to_bounces(-3) == 0
    for below in (depth.mitsuba_to_bounces(-2), depth.bounces_to_mitsuba(-2)):
        assert is_approx(below) and below.value == -1 and "unlimited" in below.reason
    below = depth.bounces_to_pbrt(-2)
    assert is_approx(below) and below.value == 100
    for bad in (2.5, "x", float("nan")):
        with pytest.raises(ValueError):
            depth.mitsuba_to_bounces(bad)
        with pytest.raises(ValueError):
            depth.bounces_to_mitsuba(bad)


@given(st.integers(min_value=-1, max_value=10**6))
def test_depth_round_trips(b):
    assert depth.mitsuba_to_bounces(depth.bounces_to_mitsuba(b)) == b
    if b >= 0:
        assert depth.pbrt_to_bounces(depth.bounces_to_pbrt(b)) == b


# ---------------------------------------------------------------- camera fov

def test_fov_known_values():
    # fov 90 on x of a 2:1 image spans 2*atan(0.5) = 53.13 degrees on y
    assert camera.fov_from_x(90.0, "y", 2, 1) == pytest.approx(math.degrees(2 * math.atan(0.5)), abs=1e-9)
    assert camera.fov_from_x(90.0, "y", 2, 1) == pytest.approx(53.13, abs=1e-2)
    assert camera.fov_to_x(53.13010235415598, "y", 2, 1) == pytest.approx(90.0, abs=1e-9)
    # checked by rendering (docs/canonical.md section 4): Mitsuba fov 45 on x at 160x80 equals pbrt fov 23.4018
    assert camera.fov_from_x(45.0, "smaller", 160, 80) == pytest.approx(23.4018, abs=1e-4)
    # Mitsuba 0.6 src/librender/sensor.cpp: 50 mm = 46.79 deg diagonal = x_fov 38.18 at 768x576
    assert camera.fov_to_x(46.79, "diagonal", 768, 576) == pytest.approx(38.18, abs=1e-2)
    assert camera.fov_to_x(60.0, "x", 640, 480) == pytest.approx(60.0, abs=1e-12)


def test_fov_smaller_larger():
    # landscape: smaller = y, larger = x; portrait: the other way round
    assert camera.fov_to_x(40.0, "smaller", 200, 100) == pytest.approx(camera.fov_to_x(40.0, "y", 200, 100))
    assert camera.fov_to_x(40.0, "larger", 200, 100) == pytest.approx(40.0)
    assert camera.fov_to_x(40.0, "smaller", 100, 200) == pytest.approx(40.0)
    assert camera.fov_to_x(40.0, "larger", 100, 200) == pytest.approx(camera.fov_to_x(40.0, "y", 100, 200))
    for axis in ("smaller", "larger", "y", "x", "Y"):
        assert camera.fov_to_x(40.0, axis, 300, 300) == pytest.approx(40.0)


aspects = st.sampled_from([(1, 1), (2, 1), (1, 2), (1000, 1), (1, 1000), (1920, 1080), (3, 7)])


@settings(max_examples=400)
@given(st.floats(min_value=1e-4, max_value=179.9), st.sampled_from(camera.AXES), aspects)
def test_fov_round_trip_and_finite(fov, axis, size):
    w, h = size
    fx = camera.fov_to_x(fov, axis, w, h)
    assert finite(fx) and 0 < val(fx) < 180
    if is_approx(fx):
        assert val(fx) == camera.FOV_MAX_DEG
        return
    back = camera.fov_from_x(fx, axis, w, h)
    assert finite(back) and 0 < val(back) < 180
    if not is_approx(back):
        assert val(back) == pytest.approx(fov, rel=1e-7, abs=1e-9)


def test_fov_clamped_near_180():
    r = camera.fov_to_x(179.9, "y", 1000, 1)
    assert is_approx(r) and r.value == camera.FOV_MAX_DEG and "179.999" in r.reason
    r = camera.fov_from_x(179.9, "y", 1, 1000)
    assert is_approx(r) and r.value < 180


def test_fov_axis_defaults_and_pbrt_helpers():
    # no axis given: Mitsuba's default x, and then no image size is needed
    assert camera.fov_to_x(45.0, None) == pytest.approx(45.0)
    assert camera.fov_from_x(45.0, "x") == pytest.approx(45.0)
    assert camera.x_to_pbrt_fov(45.0, 160, 80) == pytest.approx(23.4018, abs=1e-4)
    assert camera.pbrt_fov_to_x(23.4018, 160, 80) == pytest.approx(45.0, abs=1e-3)
    assert camera.pbrt_fov_to_x(30.0, 80, 160) == pytest.approx(30.0)


def test_fov_vectorised():
    f = np.array([10.0, 45.0, 90.0])
    res = camera.fov_from_x(f, "y", 2, 1)
    assert isinstance(res, np.ndarray) and res.shape == (3,)
    np.testing.assert_allclose(camera.fov_to_x(res, "y", 2, 1), f, rtol=1e-12)


def test_fov_on_an_image_with_a_side_of_zero_takes_it_as_one_pixel():
    r = camera.fov_to_x(40.0, "y", 0, 100)  # 1 x 100: the x fov is 1/100 of the y one's tangent
    assert is_approx(r) and "1 pixel" in r.reason
    assert r.value == pytest.approx(np.degrees(2 * np.arctan(np.tan(np.radians(20.0)) / 100)), rel=1e-12)
    assert is_approx(camera.fov_from_x(40.0, "y", 1, -1))


@pytest.mark.parametrize("fov, expected", [(0.0, camera.FOV_MIN_DEG), (-5.0, camera.FOV_MIN_DEG),
                                           (180.0, camera.FOV_MAX_DEG), (1e6, camera.FOV_MAX_DEG)])
def test_fov_outside_domain_is_clamped(fov, expected):
    """No perspective projection at 0 or 180 degrees: clamped into [1e-9, 179.999], reported."""
    for conv in (camera.fov_to_x, camera.fov_from_x):
        r = conv(fov, "x", 1, 1)
        assert is_approx(r) and r.value == expected and "clamped" in r.reason


@pytest.mark.parametrize("args", [(float("nan"), "x", 1, 1), (45.0, "z", 1, 1), (45.0, 3, 1, 1),
                                  (45.0, "y", None, 1)])
def test_fov_invalid(args):
    with pytest.raises(ValueError):
        camera.fov_to_x(*args)
    with pytest.raises(ValueError):
        camera.fov_from_x(*args)


# ---------------------------------------------------------------- camera frame

S = transforms.scale(-1, 1, 1)


def random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    m = np.eye(4)
    m[:3, :3] = q
    return m


def test_pbrt_camera_with_flip_before_lookat_is_plain_lookat():
    # pbrt file: Scale -1 1 1, LookAt ... => CTM = S @ inverse(L); Mitsuba lookat unchanged (docs/canonical.md section 4)
    L = transforms.look_at_to_world((5, 3.5, 6), (0, 0.6, 0), (0, 1, 0))
    ctm = S @ np.linalg.inv(L)
    np.testing.assert_allclose(camera.pbrt_to_world(ctm), L, atol=1e-12)
    np.testing.assert_allclose(camera.world_to_pbrt(L), ctm, atol=1e-12)


def test_pbrt_camera_plain_lookat_gets_mirror():
    L = transforms.look_at_to_world((1, 2, 3), (0, 0, 0), (0, 0, 1))
    np.testing.assert_allclose(camera.pbrt_to_world(np.linalg.inv(L)), L @ S, atol=1e-12)
    assert np.linalg.det(camera.pbrt_to_world(np.linalg.inv(L))) == pytest.approx(-1)


@settings(max_examples=200)
@given(st.integers(min_value=0, max_value=2**32 - 1), st.sampled_from([1.0, -1.0]),
       st.sampled_from([1.0, 1e-4, 1e3]), st.floats(min_value=-1e6, max_value=1e6))
def test_camera_round_trip(seed, sign, s, t):
    rng = np.random.default_rng(seed)
    m = random_rotation(rng) @ transforms.scale(sign * s, s, s)
    m[:3, 3] = rng.normal(size=3) * t
    # det is +-1 for the rigid cases and +-1e-12 for the 1e-4 scale
    assert abs(np.linalg.det(m[:3, :3])) == pytest.approx(s ** 3, rel=1e-9)
    w = camera.pbrt_to_world(m)
    assert finite(w)
    np.testing.assert_allclose(camera.world_to_pbrt(w), m, rtol=1e-9, atol=1e-9 * max(1.0, abs(t)))
    np.testing.assert_allclose(camera.pbrt_to_world(camera.world_to_pbrt(m)), m, rtol=1e-9,
                               atol=1e-9 * max(1.0, abs(t)))


@pytest.mark.parametrize("m", [
    np.zeros((4, 4)),
    np.diag([1.0, 1.0, 0.0, 1.0]),
    np.diag([1.0, 1.0, 1e-14, 1.0]),
    np.array([[1, 2, 3, 0], [2, 4, 6, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float),
])
def test_camera_singular_is_clamped(m):
    """A singular CTM is clamped to condition 1e12 (its smallest singular values raised), reported; the
    frame is finite, and a nonsingular part (the x and y axes of the diagonal ones) is kept exactly."""
    for conv in (camera.pbrt_to_world, camera.world_to_pbrt):
        r = conv(m)
        assert is_approx(r) and "singular" in r.reason and finite(r.value)
        assert np.linalg.cond(r.value[:3, :3]) <= 1.01e12
    r = camera.pbrt_to_world(np.diag([1.0, 2.0, 0.0, 1.0]))
    np.testing.assert_array_equal(np.diag(r.value), [-1.0, 0.5, 0.5e12, 1.0])  # 0 raised to 2e-12


@pytest.mark.parametrize("m", [np.full((4, 4), np.nan), np.diag([1.0, np.inf, 1.0, 1.0])])
def test_camera_non_finite(m):
    with pytest.raises(ValueError):
        camera.pbrt_to_world(m)
    with pytest.raises(ValueError):
        camera.world_to_pbrt(m)


def test_camera_accepts_flat_16():
    L = transforms.look_at_to_world((0, 0, 5), (0, 0, 0), (0, 1, 0))
    np.testing.assert_allclose(camera.pbrt_to_world(np.linalg.inv(L).reshape(16).tolist()), L @ S, atol=1e-12)
    with pytest.raises(ValueError):
        camera.pbrt_to_world([1, 2, 3])


@settings(max_examples=200)
@given(st.lists(st.floats(min_value=-100, max_value=100), min_size=9, max_size=9))
def test_lookat_of_rebuilds_matrix(v):
    eye, target, up = np.array(v[:3]), np.array(v[3:6]), np.array(v[6:])
    d = target - eye
    assume(np.linalg.norm(d) > 1e-3 and np.linalg.norm(up) > 1e-3)
    assume(np.linalg.norm(np.cross(up / np.linalg.norm(up), d / np.linalg.norm(d))) > 1e-3)
    m = transforms.look_at_to_world(eye, target, up)
    e2, t2, u2 = camera.lookat_of(m)
    np.testing.assert_allclose(transforms.look_at_to_world(e2, t2, u2), m, atol=1e-9)
    assert np.linalg.norm(t2 - e2) == pytest.approx(1.0)


def test_lookat_of_refuses_mirror_and_scale():
    m = transforms.look_at_to_world((0, 0, 5), (0, 0, 0), (0, 1, 0))
    with pytest.raises(ValueError):
        camera.lookat_of(m @ S)
    with pytest.raises(ValueError):
        camera.lookat_of(m @ transforms.scale(2, 2, 2))


# ---------------------------------------------------------------- spot

def test_spot_known():
    # checked by rendering (docs/canonical.md section 9): pbrt coneangle 20, conedeltaangle 5 == Mitsuba cutoff 20, beam 15
    assert spot.pbrt_delta_to_beam(5.0, 20.0) == 15.0
    assert spot.beam_to_pbrt_delta(15.0, 20.0) == 5.0
    assert spot.mitsuba_default_beam(20.0) == 15.0
    assert spot.pbrt_delta_to_beam(5.0, 30.0) == 25.0  # pbrt defaults


def test_spot_clamps():
    r = spot.pbrt_delta_to_beam(25.0, 20.0)
    assert is_approx(r) and r.value == 0.0
    r = spot.pbrt_delta_to_beam(-5.0, 20.0)
    assert is_approx(r) and r.value == 20.0
    r = spot.beam_to_pbrt_delta(25.0, 20.0)
    assert is_approx(r) and r.value == 0.0
    r = spot.beam_to_pbrt_delta(-1.0, 20.0)
    assert is_approx(r) and r.value == 20.0
    # on export the engine passes the native args (None: not written yet) before export_args
    assert spot.beam_to_pbrt_delta(15.0, None, 20.0) == 5.0
    assert spot.pbrt_delta_to_beam(5.0, None, 20.0) == 15.0
    with pytest.raises(ValueError):
        spot.beam_to_pbrt_delta(15.0, None)
    r = spot.pbrt_delta_to_beam(5.0, -1.0)  # a cone outside [0, 180] is clamped (to 0 here), reported
    assert is_approx(r) and r.value == 0.0 and "coneangle" in r.reason
    r = spot.mitsuba_default_beam(200.0)
    assert is_approx(r) and r.value == 135.0
    with pytest.raises(ValueError):
        spot.beam_to_pbrt_delta(5.0, float("nan"))


@given(st.floats(min_value=0, max_value=180), st.floats(min_value=0, max_value=1))
def test_spot_round_trip(cone, frac):
    delta = cone * frac
    beam = spot.pbrt_delta_to_beam(delta, cone)
    assert not is_approx(beam) and 0 <= beam <= cone
    assert spot.beam_to_pbrt_delta(beam, cone) == pytest.approx(delta, abs=1e-12)


# ---------------------------------------------------------------- lights

def test_point_light_from_is_world_offset():
    ctm = transforms.translate(1, 2, 3) @ transforms.rotate(90, (0, 0, 1))
    np.testing.assert_allclose(light.pbrt3_point_position((1, 0, 0), ctm), (2, 2, 3), atol=1e-12)
    np.testing.assert_allclose(light.pbrt3_point_position((1, 0, 0), transforms.rotate(90, (0, 0, 1))),
                               (1, 0, 0), atol=1e-12)
    np.testing.assert_allclose(light.pbrt3_point_position((4, 5, 6)), (4, 5, 6))
    np.testing.assert_allclose(light.position_to_pbrt3((4, 5, 6)), (4, 5, 6))
    np.testing.assert_allclose(light.position_to_pbrt3((2, 2, 3), ctm), (1, 0, 0), atol=1e-12)
    np.testing.assert_allclose(light.pbrt3_point_position(light.position_to_pbrt3((7, 8, 9), ctm), ctm), (7, 8, 9))
    with pytest.raises(ValueError):
        light.pbrt3_point_position((1, 2))


def test_spot_frame_matches_pbrt_coordinate_system():
    m = light.pbrt_spot_to_world((0, 0, 0), (0, 0, 1))
    # CoordinateSystem((0,0,1)): du = (0,1,0), dv = cross(dir, du) = (-1,0,0)
    np.testing.assert_allclose(m[:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)


@settings(max_examples=200)
@given(st.integers(min_value=0, max_value=2**32 - 1))
def test_spot_to_world(seed):
    rng = np.random.default_rng(seed)
    f, t = rng.normal(size=3) * 5, rng.normal(size=3) * 5
    assume(np.linalg.norm(t - f) > 1e-6)
    ctm = transforms.translate(*rng.normal(size=3)) @ random_rotation(rng)
    m = light.pbrt_spot_to_world(f, t, ctm)
    assert finite(m)
    assert np.linalg.det(m[:3, :3]) == pytest.approx(1.0)
    assert transforms.is_rigid(m)
    d = (t - f) / np.linalg.norm(t - f)
    np.testing.assert_allclose(m[:3, 2], ctm[:3, :3] @ d, atol=1e-9)
    np.testing.assert_allclose(m[:3, 3], (ctm @ np.append(f, 1))[:3], atol=1e-9)
    f2, t2 = light.spot_to_world_to_pbrt(light.pbrt_spot_to_world(f, t))
    np.testing.assert_allclose(f2, f, atol=1e-9)
    np.testing.assert_allclose(t2, f + d, atol=1e-9)
    f3, t3 = light.spot_to_world_to_pbrt(m, None, ctm)  # the engine passes the forward args again
    np.testing.assert_allclose(f3, f, atol=1e-9)
    np.testing.assert_allclose(t3, f + d, atol=1e-9)
    # rebuilding from the recovered from/to gives the same frame (the roll is pbrt's own)
    np.testing.assert_allclose(light.pbrt_spot_to_world(f3, t3, ctm), m, atol=1e-9)


def test_spot_and_distant_without_direction_get_the_default():
    """from == to has no direction: pbrt's default from/to direction (0, 0, 1), reported."""
    r = light.pbrt_spot_to_world((1, 1, 1), (1, 1, 1), transforms.translate(0, 2, 0))
    assert is_approx(r) and "zero length" in r.reason
    np.testing.assert_array_equal(r.value[:3, 2], (0, 0, 1))
    np.testing.assert_array_equal(r.value[:3, 3], (1, 3, 1))
    r = light.pbrt_distant_direction((1, 1, 1), (1, 1, 1))
    assert is_approx(r) and list(r.value) == [0, 0, 1]
    r = light.direction_to_pbrt_distant((0, 0, 0))
    assert is_approx(r) and list(r.value[1]) == [0, 0, 1]


def test_distant_direction():
    # defaults from (0,0,0) to (0,0,1): pbrt's light arrives from the `from` side and travels +z
    np.testing.assert_allclose(light.pbrt_distant_direction((0, 0, 0), (0, 0, 1)), (0, 0, 1))
    np.testing.assert_allclose(light.pbrt_distant_direction((0, 0, 0), (0, 0, 5), transforms.rotate(90, (1, 0, 0))),
                               (0, -1, 0), atol=1e-12)
    # translation in the CTM does not move a direction
    np.testing.assert_allclose(light.pbrt_distant_direction((1, 1, 1), (1, 1, 3), transforms.translate(7, 8, 9)),
                               (0, 0, 1))
    f, t = light.direction_to_pbrt_distant((0, 3, 4))
    np.testing.assert_allclose(light.pbrt_distant_direction(f, t), (0, 0.6, 0.8))
    rot = transforms.rotate(30, (1, 2, 3))
    f, t = light.direction_to_pbrt_distant((0, 3, 4), None, rot)
    np.testing.assert_allclose(light.pbrt_distant_direction(f, t, rot), (0, 0.6, 0.8), atol=1e-12)
    assert is_approx(light.pbrt_distant_direction((1, 2, 3), (1, 2, 3)))  # no direction: (0, 0, 1), reported


# ---------------------------------------------------------------- envmap

def pbrt_uv(w):
    """pbrt-v3 lat-long (src/lights/infinite.cpp): u = atan2(y, x)/2pi in [0,1), v = acos(z)/pi."""
    w = w / np.linalg.norm(w)
    return (math.atan2(w[1], w[0]) / (2 * math.pi)) % 1.0, math.acos(np.clip(w[2], -1, 1)) / math.pi


def mitsuba_uv(d):
    """Mitsuba envmap direction_to_uv (Mitsuba 3 src/emitters/envmap.cpp): u = atan2(x, -z)/2pi in [0,1), v = acos(y)/pi."""
    d = d / np.linalg.norm(d)
    return (math.atan2(d[0], -d[2]) / (2 * math.pi)) % 1.0, math.acos(np.clip(d[1], -1, 1)) / math.pi


def test_envmap_matrix_matches_verified_file():
    # checked by rendering (docs/canonical.md section 9): Mitsuba envmap with no transform == pbrt ConcatTransform [0 0 -1 0 1 0 0 0 0 1 0 0 0 0 0 1]
    written = transforms.from_column_major([0, 0, -1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1])
    np.testing.assert_allclose(envmap.canonical_to_pbrt(np.eye(4)), written)
    np.testing.assert_allclose(envmap.pbrt_to_canonical(written), np.eye(4))
    assert np.linalg.det(envmap.R_PBRT_FROM_MITSUBA) == pytest.approx(-1)


@settings(max_examples=300)
@given(st.integers(min_value=0, max_value=2**32 - 1))
def test_envmap_uv_agree(seed):
    rng = np.random.default_rng(seed)
    L = transforms.translate(*rng.normal(size=3)) @ random_rotation(rng)
    to_world = envmap.pbrt_to_canonical(L)
    d = rng.normal(size=3)
    d /= np.linalg.norm(d)
    w_pbrt = np.linalg.inv(L)[:3, :3] @ d
    d_mi = np.linalg.inv(to_world)[:3, :3] @ d
    assume(abs(w_pbrt[2]) < 1 - 1e-9)  # u undefined at the poles
    up, vp = pbrt_uv(w_pbrt)
    um, vm = mitsuba_uv(d_mi)
    du = abs(up - um)
    assert min(du, 1 - du) < 1e-9
    assert vp == pytest.approx(vm, abs=1e-9)
    np.testing.assert_allclose(envmap.canonical_to_pbrt(to_world), L, atol=1e-12)


# ---------------------------------------------------------------- colour

def test_srgb_known():
    assert color.srgb_to_linear(0.0) == 0.0
    assert color.srgb_to_linear(1.0) == pytest.approx(1.0)
    assert color.srgb_to_linear(0.5) == pytest.approx(0.21404114, abs=1e-8)
    assert color.srgb_to_linear(0.04045) == pytest.approx(0.04045 / 12.92)
    assert color.linear_to_srgb(0.0031308) == pytest.approx(0.0031308 * 12.92)
    assert color.linear_to_srgb(color.srgb_to_linear(0.04045)) == pytest.approx(0.04045, rel=1e-14)
    assert color.linear_to_srgb(1.0) == pytest.approx(1.0)
    # the two pieces meet (continuity at the thresholds)
    assert 1.055 * 0.0031308 ** (1 / 2.4) - 0.055 == pytest.approx(0.0031308 * 12.92, abs=1e-6)


@given(st.floats(min_value=0, max_value=100))
def test_srgb_round_trip(c):
    lin = color.srgb_to_linear(c)
    assert not is_approx(lin) and finite(lin)
    assert color.linear_to_srgb(lin) == pytest.approx(c, rel=1e-12, abs=1e-15)


def test_srgb_vectorised_and_negative():
    a = np.linspace(0, 1, 11)
    res = color.srgb_to_linear(a)
    assert isinstance(res, np.ndarray) and res.shape == a.shape
    np.testing.assert_allclose(color.linear_to_srgb(res), a, atol=1e-14)
    neg = color.srgb_to_linear(np.array([-0.5, 0.5]))
    assert is_approx(neg) and neg.value[0] == 0.0
    assert is_approx(color.linear_to_srgb(-1.0))
    with pytest.raises(ValueError):
        color.srgb_to_linear(float("nan"))


def test_rgb_luminance():
    assert color.rgb_luminance((1, 1, 1)) == pytest.approx(1.0)
    assert color.rgb_luminance((1, 0, 0)) == pytest.approx(0.2126)
    y = color.rgb_luminance(np.array([[0, 1, 0], [0, 0, 1]]))
    np.testing.assert_allclose(y, [0.7152, 0.0722])
    assert color.rgb_luminance(0.5) == 0.5
    with pytest.raises(ValueError):
        color.rgb_luminance((1, 2))


def test_cmf_fit_shape():
    y = color.CMF[:, 1]
    peak = color.LAMBDAS[np.argmax(y)]
    assert 550 <= peak <= 562 and y.max() == pytest.approx(1.0, abs=0.03)
    assert color.LAMBDAS[0] == 360 and color.LAMBDAS[-1] == 830 and len(color.LAMBDAS) == 471


def test_spectrum_flat():
    flat = [[300.0, 1.0], [900.0, 1.0]]
    assert color.spectrum_to_xyz(flat)[1] == pytest.approx(1.0, abs=1e-12)
    emit = color.spectrum_to_rgb(flat, True)
    assert is_approx(emit) and emit.reason == "spectrum reduced to RGB (CIE 1931 table, 1 nm)"
    # Mitsuba 3 src/core/properties.cpp: a flat spectrum of 1 in Mitsuba RGB builds is (1.2048, 0.9483, 0.9089)
    np.testing.assert_allclose(emit.value, (1.2048, 0.9483, 0.9089), rtol=0.01)
    refl = color.spectrum_to_rgb(flat)
    np.testing.assert_allclose(refl.value, (1, 1, 1), rtol=1e-6)
    half = color.spectrum_to_rgb([300, 0.5, 900, 0.5])  # flat pbrt-style list
    np.testing.assert_allclose(half.value, (0.5, 0.5, 0.5), rtol=1e-6)


def test_spectrum_interpolation_and_range():
    # zero outside the samples: a spectrum covering only 400-500 nm is blue-ish and dim
    blue = color.spectrum_to_rgb([[400, 1], [500, 1]]).value
    assert blue[2] > blue[0]
    # extrapolation holds end values (pbrt-v3): 400-500 of 1 then becomes flat 1
    np.testing.assert_allclose(color.spectrum_to_rgb([[400, 1], [500, 1]], False, True).value, (1, 1, 1), rtol=1e-6)
    # unsorted samples are sorted; duplicates and odd lists are refused
    a = color.spectrum_to_rgb([[600, 0.2], [400, 0.8], [500, 0.5]]).value
    b = color.spectrum_to_rgb([[400, 0.8], [500, 0.5], [600, 0.2]]).value
    np.testing.assert_allclose(a, b)
    for bad in ([[400, 1], [400, 2]], [400, 1, 500], [], [[400, float("nan")]], [[-5, 1], [400, 1]]):
        with pytest.raises(ValueError):
            color.spectrum_to_rgb(bad)


def test_spectrum_out_of_gamut_is_clamped():
    red = color.spectrum_to_rgb([[699, 0], [700, 1], [701, 0]], True)
    assert is_approx(red) and np.all(red.value >= 0) and red.value[0] > 0
    assert "clamped" in red.reason


# ---------------------------------------------------------------- spectrum

def test_planck_known():
    # direct formula at moderate exponent
    lam, T = 500e-9, 6500.0
    direct = 2 * spectrum.H * spectrum.C ** 2 / lam ** 5 / (math.exp(spectrum.H * spectrum.C / (lam * spectrum.K * T)) - 1) * 1e-9
    assert spectrum.planck(500.0, T) == pytest.approx(direct, rel=1e-12)
    # the peak is at Wien's wavelength
    lmax = spectrum.WIEN_B / T * 1e9
    assert spectrum.planck(lmax, T) > spectrum.planck(lmax * 1.01, T)
    assert spectrum.planck(lmax, T) > spectrum.planck(lmax * 0.99, T)


def test_planck_luminance_matches_mitsuba():
    # Mitsuba 3 src/spectra/blackbody.cpp: blackbody 6500 K has Y = int(B ybar)/int(ybar) ~ 4.21e4
    lam = color.LAMBDAS
    samples = np.stack([lam, spectrum.planck(lam, 6500.0)], axis=1)
    assert color.spectrum_to_xyz(samples)[1] == pytest.approx(4.21e4, rel=0.01)


@pytest.mark.parametrize("T,Y", [(1800, 0.021), (2700, 0.276), (3000, 0.416), (4000, 0.826),
                                 (5000, 0.983), (6500, 0.886), (10000, 0.444)])
def test_pbrt3_blackbody_luminance_table(T, Y):
    # pbrt-v3 src/core/spectrum.cpp BlackbodyNormalized: luminance of pbrt-v3 "blackbody [T 1]" (peak-normalised)
    c = pbrt_v3.pbrt3_blackbody_to_planck([T, 1.0])
    lam = color.LAMBDAS
    samples = np.stack([lam, c["scale"] * spectrum.planck(lam, c["blackbody"])], axis=1)
    assert color.spectrum_to_xyz(samples)[1] == pytest.approx(Y, rel=0.02, abs=1e-3)


@settings(max_examples=300)
@given(st.floats(min_value=100, max_value=1e5), st.floats(min_value=1e-3, max_value=1e3),
       st.floats(min_value=1, max_value=1e5))
def test_blackbody_domain(T, s, lam):
    b = spectrum.planck(lam, T)
    assert finite(b) and b >= 0
    c = pbrt_v3.pbrt3_blackbody_to_planck([T, s])
    assert math.isfinite(c["scale"]) and c["scale"] > 0 and c["blackbody"] == T
    peak = spectrum.planck(spectrum.WIEN_B / T * 1e9, T)
    assert c["scale"] * peak == pytest.approx(s, rel=1e-12)
    back = pbrt_v3.planck_to_pbrt3_blackbody(c)
    assert back[0] == T and back[1] == pytest.approx(s, rel=1e-12)


def test_planck_vectorised_no_overflow():
    lam = np.array([1.0, 360.0, 830.0, 1e6])
    for T in (100.0, 1e5):
        b = spectrum.planck(lam, T)
        assert b.shape == (4,) and np.all(np.isfinite(b)) and np.all(b >= 0)
    assert spectrum.planck(360.0, 100.0) < 1e-100


def test_blackbody_pairs_and_errors():
    res = pbrt_v3.pbrt3_blackbody_to_planck([3000, 1, 6500, 2])
    assert is_approx(res) and res.value["blackbody"] == 3000.0
    assert pbrt_v3.planck_to_pbrt3_blackbody(res.value)[1] == pytest.approx(1.0)
    assert pbrt_v3.pbrt3_blackbody_to_planck(np.array([[2700.0, 3.0]]))["blackbody"] == 2700.0
    assert pbrt_v3.planck_to_pbrt3_blackbody((5000, 1.0))[0] == 5000.0
    with pytest.raises(ValueError):
        pbrt_v3.planck_to_pbrt3_blackbody({"rgb": [1, 1, 1]})
    for bad in ([3000], [float("nan"), 1]):  # structural: not a (T, s) pair, not a number
        with pytest.raises(ValueError):
            pbrt_v3.pbrt3_blackbody_to_planck(bad)
    for cold in ([0, 1], [-10, 1]):  # T <= 0 emits nothing: black, reported
        res = pbrt_v3.pbrt3_blackbody_to_planck(cold)
        assert is_approx(res) and res.value == {"blackbody": spectrum.T_MIN, "scale": 0.0}
    with pytest.raises(ValueError):
        spectrum.planck(500.0, 0.0)


def test_conductors():
    for name in ("Cu", "Au", "Ag", "Al", "Cr"):
        r = spectrum.conductor_rgb(name)
        assert is_approx(r)
        eta, k = r.value
        assert eta.shape == (3,) and k.shape == (3,)
        assert np.all(eta > 0) and np.all(k > 0) and finite(eta) and finite(k)
    eta, k = spectrum.conductor_rgb("Cu").value
    # Mitsuba data/ior/Cu.{eta,k}.spd reduced through the CIE 1931 table at 1 nm, D65-weighted (spectrum.py);
    # without the white weighting it is tunabrain/tungsten's ComplexIorData.hpp (0.2004376970, 0.9240334304, 1.1022119527)
    np.testing.assert_allclose(eta, (0.1044943986, 0.9781712472, 1.2046721070), rtol=1e-8)
    np.testing.assert_allclose(k, (3.2733339990, 2.5923517470, 2.3692463250), rtol=1e-8)
    np.testing.assert_allclose(spectrum.conductor_rgb("Cu", white="E").value[0], (0.2004376970, 0.9240334304, 1.1022119527),
                               rtol=2e-4)
    for alias in ("metal-Cu-eta", "metal-Cu-k", "metal-cu-eta", "cu"):
        np.testing.assert_allclose(spectrum.conductor_rgb(alias).value[0], eta)
    # gold and copper reflect red more than blue: eta rises from red to blue
    au_eta, _ = spectrum.conductor_rgb("Au").value
    assert au_eta[0] < au_eta[2]
    for name in spectrum.CONDUCTOR_NAMES:
        e, kk = spectrum.conductor_rgb(name).value
        assert np.all(e >= 0) and np.all(kk >= 0)  # AlSb's data ends at 590 nm: red eta is 0, as in Mitsuba 3
        assert spectrum.MITSUBA_MATERIAL[name]
    for bad in ("unobtainium", "metal-Xx-eta", 3, ""):
        with pytest.raises(ValueError):
            spectrum.conductor_rgb(bad)


# ---------------------------------------------------------------- ior and filter

def test_ior_named():
    assert ior.named("bk7") == 1.5046
    assert ior.named("Diamond") == 2.419
    assert ior.named("AIR") == 1.000277
    assert ior.named("  carbon   Dioxide ") == 1.00045
    assert ior.named("vacuum") == 1.0
    assert ior.named(1.33) == 1.33
    assert ior.named("1.5") == 1.5
    for bad in ("glass", "", float("nan"), [1.0, 2.0]):
        with pytest.raises(ValueError):
            ior.named(bad)
    for not_positive in (-1.0, 0, "-2"):  # no interface: 1, reported
        r = ior.named(not_positive)
        assert is_approx(r) and r.value == 1.0


def test_fresnel_f0():
    assert ior.fresnel_f0(1.0) == 0.0
    assert ior.fresnel_f0(1.5) == pytest.approx(0.04)
    assert ior.f0_to_eta(0.04) == pytest.approx(1.5)
    assert ior.f0_to_eta(0.0) == 1.0
    r = ior.f0_to_eta(1.0)
    assert is_approx(r) and finite(r)
    for not_positive in (0.0, -1.5):
        r = ior.fresnel_f0(not_positive)
        assert is_approx(r) and r.value == 0.0


@given(st.floats(min_value=1.0, max_value=100.0))
def test_fresnel_round_trip(eta):
    f0 = ior.fresnel_f0(eta)
    assert 0 <= f0 < 1
    assert ior.f0_to_eta(f0) == pytest.approx(eta, rel=1e-7)


def test_gaussian_filter():
    # Mitsuba src/rfilters/gaussian.cpp: Mitsuba's default gaussian stddev 0.5 equals pbrt-v3's alpha 2
    assert filt.pbrt3_gaussian_alpha_to_stddev(2.0) == pytest.approx(0.5)
    assert filt.stddev_to_pbrt3_gaussian_alpha(0.5) == pytest.approx(2.0)
    for bad in (0.0, -1.0):  # no Gaussian: the shared default, reported
        assert filt.pbrt3_gaussian_alpha_to_stddev(bad) == filt.Approx(0.5, filt.pbrt3_gaussian_alpha_to_stddev(bad).reason)
        assert filt.stddev_to_pbrt3_gaussian_alpha(bad).value == 2.0
    with pytest.raises(ValueError):
        filt.pbrt3_gaussian_alpha_to_stddev(float("inf"))
    with pytest.raises(ValueError):
        filt.stddev_to_pbrt3_gaussian_alpha(float("inf"))


@given(st.floats(min_value=1e-6, max_value=1e6))
def test_gaussian_round_trip(alpha):
    s = filt.pbrt3_gaussian_alpha_to_stddev(alpha)
    assert finite(s)
    assert filt.stddev_to_pbrt3_gaussian_alpha(s) == pytest.approx(alpha, rel=1e-12)


def test_get_imports_only_the_module_a_name_names():
    """A conversion imports the converter modules its rules name, not all 31 (part of the CLI's fixed cost)."""
    import subprocess
    import sys

    code = ("import sys; from transpiler import converters as c; "
            "f = c.get('common.roughness.pbrt3_to_alpha'); "
            "mods = sorted(m for m in sys.modules if m.startswith('transpiler.converters.')); "
            "print(f.name, c._LOADED, 'transpiler.converters.luxcore' in mods, "
            "'transpiler.converters.common.roughness' in mods)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["common.roughness.pbrt3_to_alpha", "False", "False", "True"]
    with pytest.raises(KeyError, match="unknown converter 'common.roughness.no_such'"):
        get("common.roughness.no_such")


@pytest.mark.parametrize("with_normals", [True, False])
def test_ply_has_normals_says_what_the_header_says_for_files_read_and_files_just_generated(tmp_path, with_normals):
    """A PLY the conversion just wrote is answered from its mesh in memory, any other from its header: the same."""
    from transpiler import meshes
    from transpiler.converters.common.shape import ply_has_normals
    from transpiler.meshio import Mesh
    from transpiler.meshio.ply import write_ply

    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float64)
    mesh = Mesh(p, np.array([[0, 1, 2]]), np.tile([0.0, 0.0, 1.0], (3, 1)) if with_normals else None)
    generated = meshes.write_generated(mesh, "tri")
    assert meshes.generated_mesh(generated) is mesh
    elsewhere = tmp_path / "tri.ply"
    write_ply(mesh, elsewhere)
    assert ply_has_normals({"file": str(generated)}) is with_normals
    assert ply_has_normals(str(elsewhere)) is with_normals
    assert ply_has_normals(str(tmp_path / "missing.ply")) is False

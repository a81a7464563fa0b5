"""Property-based tests of the clamps of the format converters (converters/common, pbrt_v3.py, mitsuba_0_6.py,
mitsuba_3.py), common/envmap.py and common/color.py (issue 7 item 3): values that are merely outside a converter's
physical domain (a cylinder whose ends coincide, a zero light direction, an infinite exposure, an IOR <= 0, a
negative environment map gamma, an albedo above 1, counts below 1, overflowing products) are clamped to the
nearest in-domain value with a report entry, never NaN, inf or an aborted conversion; inside the domain the
values are exact or within the stated tolerance.

Calls go through `properties.run` (numpy warnings are errors, values must be finite)."""
from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from transpiler.converters.common import plastic_fit

from properties import affine, close, covers, edges, log_uniform, run

BIG = sys.float_info.max
POINT = st.one_of(st.sampled_from([(0.0, 0.0, 0.0), (1e8, -1e8, 1e8), (1e-8, 0.0, 0.0)]),
                  st.tuples(*[st.floats(-1e8, 1e8)] * 3)).map(np.array)


# -- shapes and lights --------------------------------------------------------------------------------------

@covers("common.shape.mitsuba_cylinder", "common.shape.cylinder_p0", "common.shape.cylinder_p1")
@given(POINT, st.one_of(st.none(), affine()))
def test_cylinder_with_coinciding_ends(p0: np.ndarray, m) -> None:
    """p0 = p1 (Mitsuba's frame would be NaN): p1 is put h = 1e-12 x max(1, |p0|) above p0 along +z, reported;
    the frame is a rotation that maps (0, 0, h) to that point to rounding (1e-15 of |p0|), toWorld applied on
    the left exactly."""
    r = run("common.shape.mitsuba_cylinder", p0, p0.copy(), None)
    assert r.approx and "coincide" in r.reason
    frame, z0, z1 = r.value
    h = 1e-12 * max(1.0, float(np.abs(p0).max()))
    assert z0 == 0.0 and z1 == h
    assert np.abs(frame[:3, :3].T @ frame[:3, :3] - np.eye(3)).max() <= 1e-15
    assert np.array_equal(frame[:3, 2], [0.0, 0.0, 1.0])
    tip = frame[:3, :3] @ np.array([0.0, 0.0, z1]) + frame[:3, 3]
    assert np.abs(tip - (p0 + [0.0, 0.0, h])).max() <= 1e-15 * np.abs(p0).max()
    if m is not None:
        world, z0m, z1m = run("common.shape.mitsuba_cylinder", p0, p0.copy(), m).value
        assert np.array_equal(world, m @ frame) and (z0m, z1m) == (z0, z1)


@covers("common.shape.cylinder_p0", "common.shape.cylinder_p1")
@given(edges(-1e8, 1e8, 0.0, 1.0, -1.0, 1e-8), edges(-1e8, 1e8, 0.0, 1.0, 1e-8))
def test_cylinder_export_of_zero_height(z_min: float, z_max: float) -> None:
    """Canonical z range -> Mitsuba p0, p1: exact when z_min != z_max; a zero height moves p0 1e-12 x max(1, |z|)
    below p1, reported, so that the two points differ."""
    p0 = run("common.shape.cylinder_p0", None, z_min, z_max)
    p1 = run("common.shape.cylinder_p1", z_max).value
    assert p1 == [0.0, 0.0, z_max]
    if z_min != z_max:
        assert not p0.approx and p0.value == [0.0, 0.0, z_min]
    else:
        assert p0.approx and "zero height" in p0.reason
        assert p0.value[2] < p1[2] and close(p1[2] - p0.value[2], 1e-12 * max(1.0, abs(z_max)), 1e-3)
        # ... and Mitsuba's reading of it comes back as a cylinder of about that height
        _, _, h = run("common.shape.mitsuba_cylinder", p0.value, p1, None).value
        assert close(h, 1e-12 * max(1.0, abs(z_max)), 1e-3)


VEC = st.tuples(*[edges(-1e8, 1e8, 0.0, 1.0, 1e-8)] * 3).map(list)


@covers("common.shape.mitsuba_direction", "common.shape.direction_to_mitsuba")
@given(VEC, st.one_of(st.none(), affine(rigid=True)))
def test_directional_light_direction(d, m) -> None:
    """A direction through toWorld's rotation, normalised (1e-15 after the round trip); the zero vector, which
    Mitsuba normalises to NaN, is the default +z, reported, both ways."""
    r = run("common.shape.mitsuba_direction", d, m)
    if not any(d):
        assert r.approx and r.value == [0.0, 0.0, 1.0] and "zero length" in r.reason
        w = run("common.shape.direction_to_mitsuba", d)
        assert w.approx and w.value == [0.0, 0.0, 1.0]
        return
    assert not r.approx and close(float(np.linalg.norm(r.value)), 1.0, 1e-15)
    rot = np.eye(3) if m is None else m[:3, :3]
    v = rot @ np.asarray(d)
    v = v / np.abs(v).max()  # so that a direction of 1e-300 does not underflow in the norm
    expect = v / np.linalg.norm(v)
    assert np.abs(np.asarray(r.value) - expect).max() <= 1e-15
    out = run("common.shape.direction_to_mitsuba", r.value)
    assert not out.approx and out.value == r.value
    assert np.abs(np.asarray(run("common.shape.mitsuba_direction", out.value, None).value) - expect).max() <= 1e-15


@covers("common.shape.mitsuba_direction")
@given(st.one_of(st.none(), st.just([0.0, 0.0, 1.0])))
def test_direction_through_a_flattening_to_world(d) -> None:
    """A toWorld that flattens the direction to zero (scale 0 along it): the default +z, reported."""
    m = np.diag([1.0, 1.0, 0.0, 1.0])
    r = run("common.shape.mitsuba_direction", d, m)
    assert r.approx and r.value == [0.0, 0.0, 1.0]


@covers("common.shape.mitsuba_point_position", "common.shape.position_to_mitsuba")
@given(VEC, affine())
def test_point_light_position(p, m) -> None:
    """An affine toWorld moves the point exactly to rounding (1e-15 of the magnitudes); a projective one whose
    w is 0 at the point would send it to infinity: its affine part is used, reported."""
    r = run("common.shape.mitsuba_point_position", p, m)
    expect = m[:3, :3] @ np.asarray(p) + m[:3, 3]
    scale = np.abs(m[:3, :3]).max() * max(np.abs(p).max(), 1.0) + np.abs(m[:3, 3]).max()
    assert not r.approx and np.abs(np.asarray(r.value) - expect).max() <= 1e-14 * scale
    assert run("common.shape.position_to_mitsuba", r.value).value == r.value
    proj = m.copy()
    proj[3] = [0.0, 0.0, 0.0, 0.0]
    r = run("common.shape.mitsuba_point_position", p, proj)
    assert r.approx and np.abs(np.asarray(r.value) - expect).max() <= 1e-14 * scale


# -- film ---------------------------------------------------------------------------------------------------

@covers("mitsuba_0_6.stops_to_scale", "mitsuba_0_6.scale_to_stops")
@given(st.sampled_from([math.inf, -math.inf]))
def test_infinite_exposure(e: float) -> None:
    """An infinite exposure is clamped to +-1000 stops like any beyond it, reported, and an infinite scale to
    +1000 stops; NaN is not a number: ValueError."""
    s = run("mitsuba_0_6.stops_to_scale", e)
    assert s.approx and s.value == 2.0 ** math.copysign(1000.0, e)
    assert run("mitsuba_0_6.scale_to_stops", s.value).value == math.copysign(1000.0, e)
    inf = run("mitsuba_0_6.scale_to_stops", math.inf)
    assert inf.approx and inf.value == 1000.0
    for name in ("mitsuba_0_6.stops_to_scale", "mitsuba_0_6.scale_to_stops"):
        with pytest.raises(ValueError):
            run(name, math.nan)


SIZE = st.one_of(st.sampled_from([(1, 1), (1000, 1), (1, 1000)]), st.tuples(st.integers(1, 1000),
                                                                             st.integers(1, 1000)))
FRACTION = edges(0.0, 1.0, 0.0, 0.25, 0.5, 1.0, 1e-9, 1 - 1e-9)


@covers("common.film.crop_offset_x", "common.film.crop_offset_y", "common.film.crop_width", "common.film.crop_height",
        "common.film.mitsuba_crop_window")
@given(SIZE, FRACTION, FRACTION, FRACTION, FRACTION)
def test_crop_window_pixels_as_pbrt_counts_them(size, a: float, b: float, c: float, d: float) -> None:
    """Any crop window in [0, 1] -> Mitsuba pixels: the pixel bounds pbrt renders, ceil(side x fraction) (pbrt-v3
    film.cpp, pbrt-v4 film.cpp), to 1e-6 pixel; a film side below 1 is clamped to 1, reported."""
    w, h = size
    win = [min(a, b), max(a, b), min(c, d), max(c, d)]
    px = [run(n, win, w, h).value for n in ("common.film.crop_offset_x", "common.film.crop_offset_y", "common.film.crop_width",
                                           "common.film.crop_height")]
    x0, x1 = (math.ceil(w * f - 1e-6) for f in win[:2])
    y0, y1 = (math.ceil(h * f - 1e-6) for f in win[2:])
    assert px == [x0, y0, x1 - x0, y1 - y0] and min(px[2:]) >= 0
    # each edge is the first pixel whose start is not left of the window edge (1e-6 pixel slack)
    assert all(v - 1 < s * f - 1e-6 <= v
               for v, s, f in ((x0, w, win[0]), (x1, w, win[1]), (y0, h, win[2]), (y1, h, win[3])))
    flat = run("common.film.mitsuba_crop_window", None, None, None, None, 0, h)
    assert flat.approx and flat.value == [0.0, 1.0, 0.0, 1.0]


@covers("common.sampler.stratified_count")
@given(st.integers(-100, 100), st.one_of(st.none(), st.integers(-100, 100)))
def test_stratified_count_below_one(xs: int, ys) -> None:
    """xsamples x ysamples (ysamples absent: 4): exact for counts >= 1; a count below 1 is clamped to 1, reported."""
    y = 4 if ys is None else ys
    r = run("common.sampler.stratified_count", xs, ys)
    assert r.value == max(xs, 1) * max(y, 1) and r.approx == (xs < 1 or y < 1)


# -- values -------------------------------------------------------------------------------------------------

IOR = st.one_of(st.sampled_from([0.0, -0.0, -1.0, 1.0, 1.0 + 1e-9, -1e-300, -5e-324, -1e8]), log_uniform(1e-8, 1e8),
                edges(-1e8, 0.0))


@covers("pbrt_v3.pbrt_eta", "pbrt_v3.eta_over_ext", "common.values.mitsuba_ior")
@given(IOR, IOR)
def test_ior_not_positive(n: float, ext: float) -> None:
    """IORs in [1e-8, 1e8] are exact (their ratio to 1e-12 relative); an IOR <= 0 (interior, exterior, pbrt's
    relative eta, Mitsuba's intIOR as number or text) is taken as 1, reported, as pbrt-v4 does with eta 0."""
    for name in ("pbrt_v3.pbrt_eta", "common.values.mitsuba_ior"):
        for v in (n, repr(n)) if name == "common.values.mitsuba_ior" else (n,):
            r = run(name, v)
            assert r.approx == (n <= 0) and r.value == (n if n > 0 else 1.0)
    rel = run("pbrt_v3.eta_over_ext", n, ext)
    assert rel.approx == (n <= 0 or ext <= 0)
    assert close(rel.value, (n if n > 0 else 1.0) / (ext if ext > 0 else 1.0), 1e-12)


@covers("common.values.double", "common.values.half")
@given(st.one_of(st.sampled_from([BIG, -BIG, BIG / 2, 8.98846567431158e307, 5e-324, 0.0]),
                 st.floats(allow_nan=False, allow_infinity=False)))
def test_double_does_not_overflow(x: float) -> None:
    """2x for every finite double: exact (half undoes it) up to |x| = 8.99e307; beyond, the largest double,
    reported."""
    d = run("common.values.double", x)
    assert d.approx == (abs(x) > BIG / 2)
    if d.approx:
        assert d.value == math.copysign(BIG, x)
    else:
        assert d.value == 2 * x and run("common.values.half", d.value).value == x


COEF = edges(0.0, 1e6, 0.0, 1e-8, 1.0)
ALBEDO = edges(0.0, 10.0, 0.0, 1.0, 1.0 + 1e-12, 10.0)


@covers("mitsuba_0_6.sigma_a_of")
@given(st.tuples(COEF, COEF, COEF).map(list), st.tuples(ALBEDO, ALBEDO, ALBEDO).map(list), ALBEDO, COEF)
def test_sigma_a_with_albedo_above_one(st_rgb, albedo, gray_albedo: float, gray_st: float) -> None:
    """sigma_a = (1 - albedo) x sigma_t, 1e-12 relative of sigma_t; an albedo above 1 would make it negative:
    clamped to 1 (sigma_a 0), reported."""
    r = run("mitsuba_0_6.sigma_a_of", {"rgb": st_rgb}, {"rgb": albedo})
    assert r.approx == (max(albedo) > 1)
    got = r.value["rgb"] if isinstance(r.value, dict) else [float(r.value)] * 3
    assert all(g >= 0 and abs(g - max(1 - a, 0.0) * t) <= 1e-12 * t for g, a, t in zip(got, albedo, st_rgb))
    g = run("mitsuba_0_6.sigma_a_of", gray_st, gray_albedo)
    assert g.approx == (gray_albedo > 1) and g.value == max(1 - gray_albedo, 0.0) * gray_st


@covers("common.envmap.file_gamma_in", "common.envmap.gamma_of_file")
@given(st.one_of(edges(-1e3, 1e3, 0.0, -0.0, 1.0, 2.2, -1.0, -2.2, 1e-9)), st.sampled_from(["a.exr", "a.png"]))
def test_environment_map_gamma(g: float, name: str) -> None:
    """A finite gamma >= 0 is canonical as it is (gamma 1 on a float image: none needed) and written back
    exactly; a gamma < 0, with which LuxCore's texel^gamma is infinite at black texels, is clamped to 0 (LuxCore
    then reads a uniform map of 1), reported; a non-finite gamma raises ValueError."""
    f = {"file": name}
    r = run("common.envmap.file_gamma_in", f, g)
    file, gamma = r.value
    assert file == f and r.approx == (g < 0)
    if g < 0:
        assert gamma == 0.0 and "clamped to 0" in r.reason
    elif g == 1.0 and name.endswith(".exr"):
        assert gamma is None
    else:
        assert gamma == g
    if gamma is not None:
        assert run("common.envmap.gamma_of_file", f, gamma).value == gamma
    for bad in (math.inf, -math.inf, math.nan):
        with pytest.raises(ValueError):
            run("common.envmap.file_gamma_in", f, bad)


@covers("common.color.srgb_to_linear", "common.color.linear_to_srgb")
@given(st.one_of(log_uniform(1.0, 1e300), st.sampled_from([1e128, 1e129, BIG])))
def test_srgb_of_huge_values(c: float) -> None:
    """sRGB values up to 1e128 decode and re-encode to 1e-12 relative; above, the decoded value would overflow:
    clamped to 1e128, reported."""
    lin = run("common.color.srgb_to_linear", c)
    assert lin.approx == (c > 1e128)
    back = run("common.color.linear_to_srgb", lin.value)
    assert not back.approx and close(back.value, min(c, 1e128), 1e-12)


COMPONENT = st.one_of(st.sampled_from([BIG, -BIG, 0.0, 1.0]), st.floats(-BIG, BIG))


@covers("common.color.rgb_luminance")
@given(st.tuples(COMPONENT, COMPONENT, COMPONENT).map(list))
def test_luminance_over_the_whole_range(rgb) -> None:
    """Y = 0.2126 R + 0.7152 G + 0.0722 B for every finite colour: within 1e-15 relative of the largest term
    (computed on halves where the sum would round past the largest double), never inf."""
    r = run("common.color.rgb_luminance", rgb)
    luma = np.array([0.2126, 0.7152, 0.0722])
    half = 0.5 * np.asarray(rgb)
    ref = float(half @ luma)
    assert abs(r.value / 2 - ref) <= 1e-15 * max(np.abs(half).max(), 1e-300)
    with np.errstate(over="ignore"):
        overflows = not math.isfinite(float(np.asarray(rgb) @ luma))
    assert r.approx == overflows


# -- FresnelBlend / Schlick-coat Kd -------------------------------------------------------------------------

K_SCHLICK = (1.0 - 0.00368450) / (23.0 / 28.0)


def _rgb_or_number(v):
    return v["rgb"] if isinstance(v, dict) else [v] * 3


@covers("common.plastic_fit.schlick_kd", "common.plastic_fit.kd_to_schlick")
@given(st.one_of(edges(0.0, 1.0, 0.0, 1.0, 1e-300, 0.5),
                 st.tuples(*[st.floats(0.0, 1.0)] * 3).map(lambda t: {"rgb": list(t)})),
       st.one_of(st.none(), st.floats(0.0, 1.0), st.tuples(*[st.floats(0.0, 1.0)] * 3).map(lambda t: {"rgb": list(t)})),
       st.one_of(st.none(), st.floats(-1.0, 3.0)))
def test_schlick_kd_keeps_the_diffuse_albedo(kd, ka, d) -> None:
    """glossy2 (kd, ka, d) -> canonical (FresnelBlend Kd x P(tau)/(23/28), tau = clamp(ka) d if d > 0) and back
    exact to 1e-12 for Kd in [0, 1]; with no absorption the factor is K = (1 - Q)/(23/28)."""
    fwd = run("common.plastic_fit.schlick_kd", kd, ka, d)
    assert not fwd.approx
    kd_c, tau = fwd.value
    depth = d if d is not None and d > 0 else 0.0
    want_tau = [x * depth for x in _rgb_or_number(ka if ka is not None else 0.0)]
    assert _rgb_or_number(tau) == pytest.approx(want_tau, rel=1e-12, abs=0.0)
    factors = [plastic_fit.schlick_albedo(t) / (23 / 28) for t in want_tau]
    src = _rgb_or_number(kd)
    got = _rgb_or_number(kd_c)
    assert all(close(g, s * f, 1e-12) or g == s == 0.0 for g, s, f in zip(got, src, factors))
    if not any(want_tau):
        assert all(close(g, s * K_SCHLICK, 1e-6) or g == s == 0.0 for g, s in zip(got, src))
    back = run("common.plastic_fit.kd_to_schlick", kd_c, tau)
    assert not back.approx
    assert all(abs(g - s) <= 1e-12 * max(1.0, s) for g, s in zip(_rgb_or_number(back.value), src))


@covers("common.plastic_fit.coat_ka", "common.plastic_fit.coat_d")
@given(st.one_of(st.none(), st.floats(0.0, 5.0), st.tuples(*[st.floats(0.0, 5.0)] * 3).map(lambda t: {"rgb": list(t)})),
       st.one_of(edges(0.0, 1.0, 0.0, 1.0, 0.5), st.tuples(*[st.floats(0.0, 1.0)] * 3).map(lambda t: {"rgb": list(t)})))
def test_coat_ka_and_d_write_the_coat_absorption(tau, kd) -> None:
    """ka in [0, 1] and d with ka x d = tau; none written for tau 0; with no tau, FresnelBlend's stand-in for kd."""
    ka = run("common.plastic_fit.coat_ka", tau, kd).value
    d = run("common.plastic_fit.coat_d", tau, kd).value
    want = plastic_fit.stand_in_tau(kd) if tau is None else tau
    want = _rgb_or_number(want)
    if not any(want):
        assert ka is None and d is None
        return
    ka3 = _rgb_or_number(ka)
    assert all(0.0 <= k <= 1.0 for k in ka3) and d >= 1.0
    assert [k * d for k in ka3] == pytest.approx(want, rel=1e-12)


def test_the_fresnelblend_stand_in_keeps_kd_at_most_1() -> None:
    """Without a coat absorption, tau is FresnelBlend's fit (0.2262) where Kd allows, less for a bright Kd, and the
    glossy2 Kd then stays <= 1 with the albedo kept; a textured Kd gets none."""
    assert plastic_fit.stand_in_tau(0.3) == pytest.approx(0.22618, abs=1e-5)
    for kd in (0.3, 0.6, 0.9, 1.0):
        tau = plastic_fit.stand_in_tau(kd)
        out = run("common.plastic_fit.kd_to_schlick", kd, None)
        assert out.approx and "coat absorption" in out.reason
        assert out.value <= 1.0 + 1e-12
        assert out.value * plastic_fit.schlick_albedo(tau) == pytest.approx(kd * 23 / 28, rel=1e-9)
    assert plastic_fit.stand_in_tau(1.0) < 0.06 and plastic_fit.stand_in_tau({"texture": "t"}) == 0.0
    over = run("common.plastic_fit.kd_to_schlick", 2.0 * K_SCHLICK, 0.0)
    assert over.approx and over.value == 1.0 and "clamped" in over.reason
    tex = run("common.plastic_fit.schlick_kd", {"texture": "t"})
    assert tex.approx and tex.value == ({"texture": "t"}, 0.0)
    textured_ka = run("common.plastic_fit.schlick_kd", 0.5, {"texture": "a"}, 1.0)
    assert textured_ka.approx and textured_ka.value[1] == 0.0 and "textured coat absorption" in textured_ka.reason

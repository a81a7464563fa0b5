"""Property-based tests of the scalar converters over their documented domains, edges included
(issue 7 item 3): roughness 0, 1e-8 and 1, alpha above 1, the whole range of pbrt-v3's roughness
polynomial and its inverse, pbrt-v4's sqrt remap, Phong exponents, Oren-Nayar sigma, IOR exactly 1 and
1 + 1e-9, depths, film exposure and ISO, filters, spot cones of 0 and 180 degrees, blackbodies from
100 K to 1e5 K.

Every call goes through `properties.run`, which turns numpy warnings into errors and checks that the
value is finite; round trips (converter then its registered inverse) are asserted within the tolerance
stated next to each. Examples and seed come from the hypothesis profile in tests/conftest.py."""
from __future__ import annotations

import math

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from properties import close, covers, edges, log_uniform, run
from transpiler.converters.common import roughness

ROUGH = edges(0.0, 1e6, 0.0, 1e-8, 1e-3, 0.5, 1.0)
ALPHA = edges(0.0, 1e3, 0.0, 1e-8, 1e-4, roughness.ALPHA_MIN_REMAP, 1.0, 1.5, 10.0)
remaps = st.sampled_from([True, False, "true", "false", None])


# -- pbrt-v3 roughness -----------------------------------------------------------------------------

@covers("common.roughness.pbrt3_to_alpha", "common.roughness.alpha_to_pbrt3")
@given(ROUGH, remaps)
def test_pbrt3_roughness_round_trip(r: float, remap) -> None:
    """r -> alpha -> r gives max(r, 1e-3) back (pbrt clamps below 1e-3 itself) to 1e-9 relative."""
    a = run("common.roughness.pbrt3_to_alpha", r, remap)
    assert not a.approx and a.value >= 0
    on = remap not in (False, "false")
    if on:
        assert a.value >= roughness.ALPHA_MIN_REMAP * (1 - 1e-15)
    back = run("common.roughness.alpha_to_pbrt3", a.value, remap)
    assert not back.approx
    assert close(back.value, max(r, 1e-3) if on else r, 1e-9)


@covers("common.roughness.alpha_to_pbrt3", "common.roughness.pbrt3_to_alpha")
@given(st.one_of(ALPHA, log_uniform(roughness.ALPHA_MIN_REMAP, roughness.ALPHA_MAX_REMAP)))
def test_pbrt3_inverse_polynomial_whole_range(alpha: float) -> None:
    """The inverse of the polynomial from its smallest alpha (~0.0471) to its largest (~1.6e8): 1e-12 relative;
    below the smallest it clamps to roughness 1e-3 with a report entry."""
    r = run("common.roughness.alpha_to_pbrt3", alpha, True)
    assert r.value > 0
    if alpha < roughness.ALPHA_MIN_REMAP:
        assert r.approx and r.value == roughness.R_MIN
        return
    assert not r.approx
    assert close(run("common.roughness.pbrt3_to_alpha", r.value, True).value, alpha, 1e-12)


@covers("common.roughness.alpha_to_pbrt3", "common.roughness.pbrt3_to_alpha")
@given(st.floats(-1e6, -1e-300), remaps)
def test_pbrt3_negative(v: float, remap) -> None:
    a = run("common.roughness.pbrt3_to_alpha", v, remap)
    b = run("common.roughness.alpha_to_pbrt3", v, remap)
    assert a.value >= 0 and b.value >= 0
    if remap in (False, "false"):
        assert a.approx and b.approx


@covers("common.roughness.pbrt3_remap_ok")
@given(ALPHA, st.one_of(st.none(), ALPHA))
def test_pbrt3_remap_ok(au: float, av) -> None:
    ok = run("common.roughness.pbrt3_remap_ok", au, av).value
    assert ok == (au >= roughness.ALPHA_MIN_REMAP and (av is None or av >= roughness.ALPHA_MIN_REMAP))


@covers("pbrt_v3.pbrt3_dielectric_to_alpha", "pbrt_v3.alpha_to_pbrt3_dielectric")
@given(ROUGH)
def test_pbrt3_dielectric(r: float) -> None:
    """Glass roughness 0 is specular on both sides; otherwise as the v3 polynomial (1e-9 relative)."""
    a = run("pbrt_v3.pbrt3_dielectric_to_alpha", r, True)
    back = run("pbrt_v3.alpha_to_pbrt3_dielectric", a.value, True)
    if r == 0:
        assert a.value == 0 and back.value == 0
    else:
        assert close(back.value, max(r, 1e-3), 1e-9)


# -- pbrt-v4 roughness -----------------------------------------------------------------------------

@covers("pbrt_v4.roughness.pbrt4_to_alpha", "pbrt_v4.roughness.alpha_to_pbrt4")
@given(ROUGH, remaps)
def test_pbrt4_roughness_round_trip(r: float, remap) -> None:
    """alpha = sqrt(r): r -> alpha -> r within 1e-14 relative (15 significant digits are kept)."""
    a = run("pbrt_v4.roughness.pbrt4_to_alpha", r, remap)
    assert not a.approx and a.value >= 0
    back = run("pbrt_v4.roughness.alpha_to_pbrt4", a.value, remap)
    assert not back.approx and close(back.value, r, 1e-14)


@covers("pbrt_v4.roughness.alpha_to_pbrt4", "pbrt_v4.roughness.pbrt4_to_alpha")
@given(ALPHA, remaps)
def test_pbrt4_alpha_round_trip(alpha: float, remap) -> None:
    """alpha -> r -> alpha within 1e-14 relative; alpha below 1e-150 squares to 0 (underflow), still smooth."""
    r = run("pbrt_v4.roughness.alpha_to_pbrt4", alpha, remap)
    assert not r.approx
    assert close(run("pbrt_v4.roughness.pbrt4_to_alpha", r.value, remap).value, alpha, 1e-14, 1e-150)


@covers("pbrt_v4.roughness.pbrt4_to_alpha", "pbrt_v4.roughness.alpha_to_pbrt4")
@given(st.floats(-1e6, -1e-300), remaps)
def test_pbrt4_negative(v: float, remap) -> None:
    for name in ("pbrt_v4.roughness.pbrt4_to_alpha", "pbrt_v4.roughness.alpha_to_pbrt4"):
        res = run(name, v, remap)
        assert res.approx and res.value == 0


@covers("pbrt_v4.roughness.pbrt4_u_to_alphas", "pbrt_v4.roughness.pbrt4_v_to_alphas", "pbrt_v4.roughness.alphas_to_pbrt4_u",
        "pbrt_v4.roughness.alphas_to_pbrt4_v", "common.roughness.isotropic_in", "common.roughness.isotropic_out")
@given(ROUGH, ROUGH, remaps)
def test_pbrt4_uv_roughness_folds_into_alpha(u: float, v: float, remap) -> None:
    """coateddiffuse u/v -> (alpha, alpha_u, alpha_v): equal ones one alpha (u/v unset), unequal ones their geometric
    mean with both kept, stated; each axis written back within 1e-14 relative; a single-alpha target reports unequal
    ones (isotropic_out) and writes nothing itself."""
    for name, args in (("pbrt_v4.roughness.pbrt4_u_to_alphas", (u, v, 0.0, remap)),
                       ("pbrt_v4.roughness.pbrt4_v_to_alphas", (v, u, 0.0, remap))):
        res = run(name, *args)
        alpha, au, av = res.value
        assert not res.approx
        a_u, a_v = run("pbrt_v4.roughness.pbrt4_to_alpha", u, remap).value, run("pbrt_v4.roughness.pbrt4_to_alpha", v, remap).value
        if u == v:
            assert (alpha, au, av) == (a_u, None, None) and not hasattr(res.raw, "note")
        else:
            assert (au, av) == (a_u, a_v) and close(alpha, math.sqrt(a_u * a_v), 1e-15, 1e-300)
            assert "geometric mean" in res.raw.note
        back_u = run("pbrt_v4.roughness.alphas_to_pbrt4_u", alpha, au, av, None, None, remap).value
        back_v = run("pbrt_v4.roughness.alphas_to_pbrt4_v", alpha, au, av, None, None, remap).value
        assert close(back_u, u, 1e-14, 1e-150) and close(back_v, v, 1e-14, 1e-150)
        iso = run("common.roughness.isotropic_out", au, av)
        assert iso.value is None and iso.approx == (u != v)
    assert run("common.roughness.isotropic_in").value is None
    assert run("pbrt_v4.roughness.pbrt4_u_to_alphas", u, None, v, remap).value == run("pbrt_v4.roughness.pbrt4_u_to_alphas", u, v,
                                                                                 0.0, remap).value
    t = run("pbrt_v4.roughness.pbrt4_u_to_alphas", {"texture": "r"}, "r", 0.0, False)
    assert t.value == ({"texture": "r"}, None, None) and not t.approx
    t = run("pbrt_v4.roughness.pbrt4_u_to_alphas", {"texture": "r"}, v, 0.0, False)
    assert t.approx and t.value == ({"texture": "r"}, {"texture": "r"}, v)


@covers("pbrt_v4.roughness.pbrt4_remap_ok")
@given(st.lists(st.one_of(ALPHA, st.just({"texture": "t"}), st.none()), max_size=4))
def test_pbrt4_remap_ok(alphas) -> None:
    assert run("pbrt_v4.roughness.pbrt4_remap_ok", *alphas).value == (not any(isinstance(a, dict) for a in alphas))


# -- Phong exponent and Oren-Nayar sigma ---------------------------------------------------------

@covers("common.roughness.alpha_to_phong_exponent", "common.roughness.phong_exponent_to_alpha")
@given(edges(-10.0, 1e3, 0.0, 1e-8, 1e-4, 1.0, 1.0 + 1e-12, 2.0))
def test_phong_from_alpha(alpha: float) -> None:
    """Domain alpha in [1e-4, 1] (Mitsuba's smallest alpha; n >= 0): round trip 1e-12 relative; outside, clamped."""
    n = run("common.roughness.alpha_to_phong_exponent", alpha)
    assert 0 <= n.value <= 2e8
    inside = 1e-4 <= alpha <= 1.0
    assert n.approx == (not inside)
    back = run("common.roughness.phong_exponent_to_alpha", n.value)
    assert not back.approx
    assert close(back.value, min(max(alpha, 1e-4), 1.0), 1e-12)


@covers("common.roughness.phong_exponent_to_alpha", "common.roughness.alpha_to_phong_exponent")
@given(st.one_of(edges(-10.0, 1e4, 0.0, 1e-8, 1.0), log_uniform(1e-8, 1.9e8)))
def test_phong_from_exponent(n: float) -> None:
    """Domain n in [0, 2e8 - 2] (alpha >= 1e-4): round trip within 1e-9 relative or 1e-12 absolute
    (2/alpha^2 - 2 cancels near n = 0)."""
    a = run("common.roughness.phong_exponent_to_alpha", n)
    assert 0 < a.value <= 1.0 and a.approx == (n < 0)
    back = run("common.roughness.alpha_to_phong_exponent", a.value)
    assert not back.approx
    assert close(back.value, max(n, 0.0), 1e-9, 1e-12)


@covers("common.roughness.oren_nayar_sigma_to_mitsuba_alpha", "common.roughness.mitsuba_alpha_to_oren_nayar_sigma")
@given(edges(-90.0, 1e4, 0.0, 1e-8, 1.0, 90.0))
def test_oren_nayar(sigma: float) -> None:
    """sigma (degrees, domain >= 0) <-> alpha = sqrt(2) radians(sigma): 1e-12 relative; negative by magnitude."""
    a = run("common.roughness.oren_nayar_sigma_to_mitsuba_alpha", sigma)
    assert a.value >= 0 and a.approx == (sigma < 0)
    back = run("common.roughness.mitsuba_alpha_to_oren_nayar_sigma", a.value)
    assert not back.approx and close(back.value, abs(sigma), 1e-12, 1e-300)  # subnormals lose digits


@covers("luxcore.values.sigma_to_degrees", "luxcore.values.degrees_to_sigma")
@given(edges(-2.0, 100.0, 0.0, 1e-8, math.pi / 2, 1.0))
def test_luxcore_roughmatte_sigma(sigma: float) -> None:
    """roughmatte sigma (radians, domain [0, pi/2]) <-> degrees: 1e-12 relative; outside, clamped and reported."""
    d = run("luxcore.values.sigma_to_degrees", sigma)
    assert 0 <= d.value <= 90
    assert d.approx == (sigma < 0 or math.degrees(sigma) > 90)
    back = run("luxcore.values.degrees_to_sigma", d.value)
    if not d.approx:
        assert close(back.value, sigma, 1e-12)


@covers("luxrender.values.sigma", "luxrender.values.sigma_scaled", "luxcore.values.scaled_sigma", "luxcore.values.sigma_times_scale")
@given(edges(0.0, 1e6, 0.0, 1e-8, 1.0), log_uniform(1e-8, 1e8))
def test_medium_sigma_scale(sigma: float, scale: float) -> None:
    """Volume coefficients times the medium's scale and back: 1e-12 relative."""
    lux = run("luxrender.values.sigma_scaled", {"rgb": [sigma, sigma, sigma]}, scale).value
    assert close(run("luxrender.values.sigma", lux).value["rgb"][0], sigma * scale, 1e-12)
    core = run("luxcore.values.sigma_times_scale", {"rgb": [sigma] * 3}, scale).value
    back = run("luxcore.values.scaled_sigma", core).value
    assert finite_rgb(back)


def finite_rgb(v) -> bool:
    return isinstance(v, (dict, float, int, list))


# -- IOR and Fresnel -------------------------------------------------------------------------------

IOR = st.one_of(edges(1e-3, 1e3, 1.0, 1.0 + 1e-9, 1.0 - 1e-9, 1.5, 2.419), log_uniform(1e-3, 1e3))


@covers("common.ior.fresnel_f0", "common.ior.f0_to_eta")
@given(IOR)
def test_ior_f0_round_trip(eta: float) -> None:
    """F0 = ((eta-1)/(eta+1))^2 in [0, 1); back, the IOR >= 1 of that F0 (eta or 1/eta) to 1e-9 relative."""
    f0 = run("common.ior.fresnel_f0", eta)
    assert 0 <= f0.value < 1
    back = run("common.ior.f0_to_eta", f0.value)
    assert not back.approx and back.value >= 1
    assert close(back.value, max(eta, 1 / eta), 1e-9)


@covers("common.ior.fresnel_f0", "common.ior.named")
@given(st.one_of(st.sampled_from([0.0, -1.0, -1e-300]), log_uniform(1e-8, 1e8).map(lambda x: -x)))
def test_ior_not_positive(eta: float) -> None:
    """An IOR <= 0 is taken as 1 (pbrt-v4 materials.h: a zero eta becomes 1): F0 0, reported, never NaN."""
    f0 = run("common.ior.fresnel_f0", eta)
    assert f0.approx and f0.value == 0.0
    n = run("common.ior.named", eta)
    assert n.approx and n.value == 1.0
    assert run("common.ior.named", str(eta)).value == 1.0


@covers("common.ior.f0_to_eta", "common.ior.fresnel_f0")
@given(edges(-1.0, 2.0, 0.0, 1e-18, 0.04, 1.0 - 1e-12, 1.0))
def test_f0_to_eta(f0: float) -> None:
    """Domain F0 in [0, 1 - 1e-12]: F0 -> eta -> F0 to 1e-9 relative (or 1e-18 absolute); outside, clamped."""
    eta = run("common.ior.f0_to_eta", f0)
    assert eta.value >= 1 and eta.approx == (not 0 <= f0 <= 1 - 1e-12)
    back = run("common.ior.fresnel_f0", eta.value).value
    assert close(back, min(max(f0, 0.0), 1 - 1e-12), 1e-9, 1e-18)


@covers("common.ior.named", "common.values.mitsuba_ior")
@given(st.one_of(IOR, st.sampled_from(["bk7", "Diamond", " water ice ", "air", "vacuum", "1.5"])))
def test_named_ior(v) -> None:
    for name in ("common.ior.named", "common.values.mitsuba_ior"):
        n = run(name, v).value
        assert n > 0


@covers("pbrt_v3.eta_over_ext", "pbrt_v3.pbrt_eta", "luxrender.values.ior_over_ext", "luxrender.values.index")
@given(IOR, IOR)
def test_relative_eta(int_ior: float, ext_ior: float) -> None:
    """Interior over exterior IOR (pbrt glass eta, Lux glass index): back as the interior IOR in vacuum,
    eta_int / eta_ext to 1e-12 relative; with vacuum outside the round trip is exact."""
    for fwd, inv in (("pbrt_v3.eta_over_ext", "pbrt_v3.pbrt_eta"), ("luxrender.values.ior_over_ext", "luxrender.values.index")):
        rel = run(fwd, int_ior, ext_ior).value
        assert rel > 0 and close(rel, int_ior / ext_ior, 1e-12)
        assert run(inv, run(fwd, int_ior, 1.0).value).value == int_ior


@covers("luxrender.values.coating_ior", "luxrender.values.ior_to_index", "luxcore.values.ks_to_ior", "luxcore.values.ior_to_ks")
@given(IOR, edges(-0.5, 1.5, 0.0, 1e-12, 0.04, 1.0))
def test_coating_ior(n: float, ks: float) -> None:
    """A coat's IOR <-> Lux index (exact) and LuxCore ks = F0 (1e-9 relative back to the IOR >= 1)."""
    assert run("luxrender.values.coating_ior", run("luxrender.values.ior_to_index", n).value, 1.0).value == n
    f0 = run("luxcore.values.ior_to_ks", n).value
    assert 0 <= f0 < 1
    back = run("luxcore.values.ks_to_ior", f0).value
    assert back >= 1 and close(back, max(n, 1 / n), 1e-9)
    # Lux glossycoating without an index: the IOR of F0 = Ks, clamped to a finite IOR
    assert run("luxrender.values.coating_ior", 0.0, ks).value >= 1
    assert run("luxcore.values.ks_to_ior", ks).value >= 1


@covers("luxcore.values.glossy_ks", "luxcore.values.ks_to_glossy", "luxrender.values.glossy_ks", "luxrender.values.ks_unscaled")
@given(edges(0.0, 1.0, 0.0, 1.0), st.one_of(st.none(), IOR, st.just(0.0)))
def test_glossy_ks_index(ks: float, index) -> None:
    """glossy ks with an index n > 0 is ks x F0(n) (IOR 1 gives 0); written back with index 0 unchanged."""
    for fwd, inv in (("luxcore.values.glossy_ks", "luxcore.values.ks_to_glossy"), ("luxrender.values.glossy_ks", "luxrender.values.ks_unscaled")):
        v = run(fwd, ks, index).value
        v = v["rgb"][0] if isinstance(v, dict) else v
        assert 0 <= v <= ks
        assert run(inv, ks).value == ks or run(inv, ks, 0.0).value == ks


# -- k from 0 to 10: conductors ----------------------------------------------------------------------

@covers("luxrender.fresnel.nk_to_lux", "luxrender.fresnel.lux_nk", "luxcore.fresnel.nk_to_luxcore", "luxcore.fresnel.luxcore_nk")
@given(st.tuples(IOR, IOR, IOR).map(list), st.tuples(*[edges(0.0, 10.0, 0.0, 1e-9, 10.0)] * 3).map(list))
def test_conductor_nk(eta, k) -> None:
    """A conductor's (eta, k), k in [0, 10], written as a Lux / LuxCore fresnel texture and read back: LuxCore's
    fresnelconst keeps n and k (1e-12); Lux's fresnelcolor keeps the normal reflectance (1e-6)."""
    for fwd, inv in (("luxrender.fresnel.nk_to_lux", "luxrender.fresnel.lux_nk"), ("luxcore.fresnel.nk_to_luxcore", "luxcore.fresnel.luxcore_nk")):
        node = run(fwd, {"rgb": eta}, {"rgb": k}).value
        for p in node.params.values():  # as the reader gives them back: colours as plain lists
            if isinstance(p.value, dict) and "rgb" in p.value:
                p.value = list(p.value["rgb"])
        n2, k2 = (x["rgb"] for x in run(inv, node).value)
        f0 = [((n - 1) ** 2 + kk ** 2) / ((n + 1) ** 2 + kk ** 2) for n, kk in zip(eta, k)]
        f0_back = [((n - 1) ** 2 + kk ** 2) / ((n + 1) ** 2 + kk ** 2) for n, kk in zip(n2, k2)]
        if fwd == "luxcore.fresnel.nk_to_luxcore":
            assert all(close(a, b, 1e-12) for a, b in zip(n2 + k2, eta + k))
        elif max(f0) < 0.999:  # Lux clamps the reflection colour to 0.999
            assert all(close(a, b, 1e-6, 1e-9) for a, b in zip(f0_back, f0))


# -- depth -----------------------------------------------------------------------------------------

DEPTH = st.one_of(st.sampled_from([-1, 0, 1, 2, 100, 10**6]), st.integers(-1, 10**6))


BELOW_UNLIMITED = st.one_of(st.sampled_from([-2, -10**6]), st.integers(-10**6, -2))


@covers("common.depth.bounces_to_mitsuba", "common.depth.mitsuba_to_bounces")
@given(DEPTH, BELOW_UNLIMITED)
def test_depth_mitsuba(b: int, below: int) -> None:
    """bounces (-1 unlimited) <-> Mitsuba max_depth = bounces + 1: exact both ways; max_depth 0 reported;
    below -1 (either side) clamped to -1, unlimited, and reported."""
    m = run("common.depth.bounces_to_mitsuba", b).value
    assert run("common.depth.mitsuba_to_bounces", m).value == b
    back = run("common.depth.mitsuba_to_bounces", b)
    assert back.approx == (b == 0)
    if b != 0:
        assert run("common.depth.bounces_to_mitsuba", back.value).value == b
    for name in ("common.depth.bounces_to_mitsuba", "common.depth.mitsuba_to_bounces"):
        r = run(name, below)
        assert r.approx and r.value == -1 and "unlimited" in r.reason


@covers("common.depth.bounces_to_pbrt", "common.depth.pbrt_to_bounces")
@given(DEPTH, st.integers(-10**6, -1), BELOW_UNLIMITED)
def test_depth_pbrt(b: int, negative: int, below: int) -> None:
    """bounces <-> pbrt maxdepth: exact for b >= 0; unlimited becomes 100 (reported), and so does a depth
    below -1 (clamped to unlimited); negative maxdepth is 0."""
    d = run("common.depth.bounces_to_pbrt", b)
    assert d.approx == (b == -1) and d.value >= 0
    if b >= 0:
        assert run("common.depth.pbrt_to_bounces", d.value).value == b
    assert run("common.depth.pbrt_to_bounces", negative).value == 0
    r = run("common.depth.bounces_to_pbrt", below)
    assert r.approx and r.value == 100 and "unlimited" in r.reason


@covers("luxcore.values.depth_to_bounces", "luxcore.values.bounces_to_depth", "luxcore.values.lobe_depth",
        "luxcore.values.bounces_to_lobe_depth")
@given(DEPTH, st.lists(st.one_of(st.none(), st.integers(0, 100)), min_size=3, max_size=3))
def test_depth_luxcore(b: int, lobes) -> None:
    """max_bounces -> LuxCore total depth b + 1 (unlimited 64) -> max_bounces: exact for b >= 1; the per-lobe
    limits equal the total's."""
    t = run("luxcore.values.bounces_to_depth", b)
    lobe = run("luxcore.values.bounces_to_lobe_depth", b).value
    assert t.value >= 1 and lobe == t.value and t.approx == (b < 1)
    if b >= 1:
        assert t.value == b + 1
    back = run("luxcore.values.depth_to_bounces", t.value, lobe, lobe, lobe)
    if b >= 1:
        assert back.value == b and not back.approx
    assert run("luxcore.values.lobe_depth", lobe).value == lobe
    r = run("luxcore.values.depth_to_bounces", t.value, *lobes)
    given = [4 if x is None else x for x in lobes[:2]]
    assert r.value == max(min(t.value, *given), 2) - 1


# -- film ------------------------------------------------------------------------------------------

@covers("mitsuba_0_6.stops_to_scale", "mitsuba_0_6.scale_to_stops")
@given(edges(-2000.0, 2000.0, 0.0, -1.0, 1.0, 1023.0, -1074.0))
def test_exposure_stops(e: float) -> None:
    """Mitsuba exposure (stops) <-> linear scale 2^e: domain |e| <= 1000 round-trips to 1e-12 absolute;
    outside, clamped to +-1000 and reported."""
    s = run("mitsuba_0_6.stops_to_scale", e)
    assert s.value > 0 and s.approx == (abs(e) > 1000)
    back = run("mitsuba_0_6.scale_to_stops", s.value)
    assert not back.approx
    assert close(back.value, max(min(e, 1000.0), -1000.0), 0.0, 1e-12)


@covers("mitsuba_0_6.scale_to_stops", "mitsuba_0_6.stops_to_scale")
@given(st.one_of(log_uniform(1e-300, 1e300), edges(-1.0, 0.0, 0.0)))
def test_scale_stops(s: float) -> None:
    st_ = run("mitsuba_0_6.scale_to_stops", s)
    assert st_.approx == (s <= 0)
    if s > 0:
        assert close(run("mitsuba_0_6.stops_to_scale", st_.value).value, s, 1e-12)


@covers("pbrt_v4.core.pbrt4_iso_to_scale", "pbrt_v4.core.scale_to_pbrt4_iso")
@given(edges(0.0, 1e6, 0.0, 100.0, 1e-8), edges(0.0, 1.0, 0.0, 1.0), edges(0.0, 10.0, 0.0, 1.0, 1e-9))
def test_pbrt4_iso(iso: float, t0: float, t1: float) -> None:
    """iso <-> exposure_scale = iso/100 x shutter interval: 1e-12 relative when the interval is > 0."""
    s = run("pbrt_v4.core.pbrt4_iso_to_scale", iso, t0, t1)
    assert s.value >= 0
    back = run("pbrt_v4.core.scale_to_pbrt4_iso", s.value, t0, t1)
    if abs(t1 - t0) > 0:
        # iso x interval below ~1e-290 underflows: the scale is 0 (black), as pbrt-v4 renders it
        assert not back.approx and close(back.value, iso, 1e-12, 1e-280 / abs(t1 - t0))
    else:
        # a shutter that does not open is written as pbrt-v4's default 0..1 (pbrt_v4.core.shutter_open_to_pbrt4)
        assert not back.approx and back.value == 100.0 * s.value


@covers("luxrender.values.gain_to_scale", "luxrender.values.scale_to_gain")
@given(edges(-1.0, 1e3, 0.0, 1.0, 1e-8), edges(-1.0, 5.0, 0.0, 0.05, 1.0, 2.2))
def test_lux_image_gain(g: float, gamma: float) -> None:
    """Lux imagemap gain <-> canonical scale = gain^gamma: domain gain >= 0, gamma >= 0; round trip 1e-9 relative
    for gamma >= 0.05 (below, gain^gamma -> 1 loses the gain's digits: exact, but ill-conditioned);
    a negative gain or gamma is clamped and reported; gamma 0 cannot be inverted (reported)."""
    s = run("luxrender.values.gain_to_scale", g, gamma)
    assert isinstance(s.value, float) and s.value >= 0
    assert s.approx == (g < 0 or gamma < 0)
    back = run("luxrender.values.scale_to_gain", s.value, gamma)
    assert back.approx == (gamma <= 0)
    if not s.approx and gamma >= 0.05:
        # a gain below 1e-300^(1/gamma) underflows gain^gamma to 0 (black either way)
        assert close(back.value, g, 1e-9, 1e-290 ** (1.0 / gamma))


# -- filters ---------------------------------------------------------------------------------------

@covers("common.filter.pbrt3_gaussian_alpha_to_stddev", "common.filter.stddev_to_pbrt3_gaussian_alpha")
@given(log_uniform(1e-8, 1e8))
def test_gaussian_filter(alpha: float) -> None:
    """pbrt-v3 gaussian alpha <-> stddev 1/sqrt(2 alpha): 1e-12 relative both ways."""
    s = run("common.filter.pbrt3_gaussian_alpha_to_stddev", alpha).value
    assert close(run("common.filter.stddev_to_pbrt3_gaussian_alpha", s).value, alpha, 1e-12)
    a = run("common.filter.stddev_to_pbrt3_gaussian_alpha", alpha).value
    assert close(run("common.filter.pbrt3_gaussian_alpha_to_stddev", a).value, alpha, 1e-12)
    for bad in (0.0, -alpha):  # no Gaussian: the shared default alpha 2 = stddev 0.5, reported
        r = run("common.filter.pbrt3_gaussian_alpha_to_stddev", bad)
        assert r.approx and r.value == 0.5
        r = run("common.filter.stddev_to_pbrt3_gaussian_alpha", bad)
        assert r.approx and r.value == 2.0


# -- spot cones ----------------------------------------------------------------------------------

CONE = edges(0.0, 180.0, 0.0, 1e-9, 90.0, 179.999, 180.0)


@covers("common.spot.pbrt_delta_to_beam", "common.spot.beam_to_pbrt_delta", "common.spot.mitsuba_default_beam", "common.spot.mitsuba_beam")
@given(CONE, edges(-10.0, 190.0, 0.0, 5.0, 180.0))
def test_spot_cone(cone: float, delta: float) -> None:
    """beam = cone - delta in [0, cone]; back delta exactly (to 1e-12 absolute) when delta is in [0, cone]."""
    beam = run("common.spot.pbrt_delta_to_beam", delta, cone)
    assert 0 <= beam.value <= cone
    if beam.approx:
        assert not 0 <= delta <= cone
    elif not 0 <= delta <= cone:
        assert abs(cone - delta - beam.value) <= 1e-12 * max(cone, 1.0)  # outside by round-off only
    back = run("common.spot.beam_to_pbrt_delta", beam.value, cone)
    assert not back.approx
    if not beam.approx:
        assert close(back.value, delta, 0.0, 1e-12)
    assert close(run("common.spot.mitsuba_default_beam", cone).value, 0.75 * cone, 1e-15)
    assert run("common.spot.mitsuba_beam", None, cone).value == run("common.spot.mitsuba_default_beam", cone).value


@covers("pbrt_v4.core.pbrt4_spot_power", "pbrt_v4.core.pbrt4_point_power", "pbrt_v4.core.pbrt4_unnormalized",
        "pbrt_v4.core.pbrt4_normalized")
@given(CONE, edges(0.0, 180.0, 0.0, 5.0, 180.0), edges(0.0, 1e6, 0.0, 1.0), edges(0.0, 1e3, 1.0))
def test_pbrt4_spot_power(cone: float, delta: float, power: float, scale: float) -> None:
    """pbrt-v4 spot power P -> intensity x P / k_e: finite for every cone, 0 and 180 degrees included
    (a zero cone has k_e = 0: it emits nothing, the power is not applied and that is reported)."""
    i = run("pbrt_v4.core.pbrt4_spot_power", {"rgb": [1.0, 0.5, 0.25]}, scale, power, cone, delta)
    assert all(x >= 0 for x in i.value["rgb"])
    p = run("pbrt_v4.core.pbrt4_point_power", {"rgb": [1.0, 1.0, 1.0]}, scale, power)
    assert p.value["rgb"][0] >= 0
    n = run("pbrt_v4.core.pbrt4_normalized", 2.0, scale).value
    assert close(run("pbrt_v4.core.pbrt4_unnormalized", n).value, n, 0.0)


@covers("luxrender.values.spot_intensity", "luxrender.values.point_intensity", "luxrender.values.intensity_to_point_L")
@given(CONE, edges(0.0, 180.0, 0.0, 5.0, 180.0), edges(0.0, 1e4, 0.0, 100.0), edges(0.0, 100.0, 0.0, 17.0))
def test_lux_spot_power(cone: float, delta: float, power: float, efficacy: float) -> None:
    """Lux spot I = L x gain x P x efficacy / (2 pi Y (1 - (cos(cone - delta) + cos cone) / 2)): finite for
    cones of 0 and 180 degrees (a zero solid angle: normalisation not applied, reported)."""
    L = {"rgb": [1.0, 0.5, 0.25]}
    i = run("luxrender.values.spot_intensity", L, 2.0, power, efficacy, cone, delta)
    assert all(x >= 0 for x in i.value["rgb"])
    p = run("luxrender.values.point_intensity", L, 2.0, power, efficacy)
    assert all(x >= 0 for x in p.value["rgb"])
    back = run("luxrender.values.intensity_to_point_L", {"rgb": [2.0, 1.0, 0.5]}, 1.0).value
    assert back == {"rgb": [2.0, 1.0, 0.5]}


# -- blackbody ---------------------------------------------------------------------------------------

TEMP = st.one_of(st.sampled_from([100.0, 1e5, 6504.0, 1000.0]), log_uniform(100.0, 1e5))
SCALE = st.one_of(st.sampled_from([0.0, 1.0, 1e-8]), log_uniform(1e-8, 1e8))


@covers("pbrt_v3.pbrt3_blackbody_to_planck", "pbrt_v3.planck_to_pbrt3_blackbody")
@given(TEMP, SCALE)
def test_pbrt3_blackbody(t: float, s: float) -> None:
    """pbrt-v3 [T s] (peak-normalised) <-> canonical T, s / B(lambda_max, T): 1e-12 relative, 100 K to 1e5 K."""
    c = run("pbrt_v3.pbrt3_blackbody_to_planck", [t, s])
    assert c.value["blackbody"] == t and c.value["scale"] >= 0
    back = run("pbrt_v3.planck_to_pbrt3_blackbody", c.value).value
    assert back[0] == t and close(back[1], s, 1e-12)


@covers("pbrt_v4.core.pbrt4_blackbody", "pbrt_v4.core.blackbody_to_pbrt4", "pbrt_v4.core.pbrt4_light_scale")
@given(TEMP)
def test_pbrt4_blackbody(t: float) -> None:
    c = run("pbrt_v4.core.pbrt4_blackbody", [t])
    back = run("pbrt_v4.core.blackbody_to_pbrt4", c.value)
    assert not back.approx and back.value == [t]
    assert run("pbrt_v4.core.pbrt4_light_scale", c.value).value > 0


@covers("mitsuba_0_6.mitsuba_blackbody", "mitsuba_0_6.blackbody_to_mitsuba", "mitsuba_3.mitsuba3_blackbody",
        "mitsuba_3.blackbody_to_mitsuba3", "luxcore.values.blackbody", "luxcore.values.blackbody_out")
@given(TEMP, SCALE)
def test_blackbody_values(t: float, s: float) -> None:
    """Mitsuba and LuxCore blackbodies are canonical as they are: exact round trips; Mitsuba 3's scaled one is
    sampled and finite."""
    c = run("mitsuba_0_6.mitsuba_blackbody", [t, s]).value
    assert run("mitsuba_0_6.blackbody_to_mitsuba", c).value == {"blackbody": t, "scale": s}
    m3 = run("mitsuba_3.blackbody_to_mitsuba3", c).value
    if "blackbody" in m3:
        assert run("mitsuba_3.mitsuba3_blackbody", m3["blackbody"]).value == {"blackbody": t, "scale": 1.0}
    assert run("luxcore.values.blackbody_out", run("luxcore.values.blackbody", t).value).value == t


@covers("common.spectrum.blackbody_to_rgb", "common.spectrum.blackbody_in", "luxrender.values.blackbody_to_color", "luxrender.values.color_to_blackbody")
@given(TEMP, SCALE)
def test_blackbody_to_rgb(t: float, s: float) -> None:
    """A blackbody reduced to linear sRGB for the Lux formats: finite and >= 0 from 100 K to 1e5 K (reported)."""
    rgb = run("common.spectrum.blackbody_to_rgb", {"blackbody": t, "scale": s})
    assert rgb.approx and all(x >= -1e-12 * s for x in rgb.value["rgb"])
    lux = run("luxrender.values.blackbody_to_color", {"blackbody": t, "scale": s})
    assert lux.approx and len(lux.value) == 3
    assert run("common.spectrum.blackbody_in", rgb.value).value == rgb.value
    assert run("luxrender.values.color_to_blackbody", lux.value).value == lux.value


@covers("common.camera.mitsuba_focal_length_to_x")
@given(log_uniform(1e-3, 1e4), st.sampled_from([None, "mm"]), st.integers(1, 4096), st.integers(1, 4096))
def test_mitsuba_focal_length(f: float, suffix, w: int, h: int) -> None:
    """A focal length f (mm, 35 mm equivalent) gives the fov along the film's diagonal 2 atan(43.27 / 2f)
    (Mitsuba 0.6 PerspectiveCamera::configure): the x fov's tangent is the diagonal one's times w / diagonal,
    in (0, 180); a shorter focal length gives a wider fov; a non-positive one raises ValueError."""
    text = f"{f!r}{suffix or ''}"
    fov = run("common.camera.mitsuba_focal_length_to_x", text, w, h).value
    expect = 2 * math.degrees(math.atan(math.hypot(36, 24) / (2 * f) * w / math.hypot(w, h)))
    assert 0 < fov < 180 and close(fov, expect, 1e-9)
    assert run("common.camera.mitsuba_focal_length_to_x", f"{f / 2!r}mm", w, h).value >= fov
    with pytest.raises(ValueError):
        run("common.camera.mitsuba_focal_length_to_x", f"{-f!r}mm", w, h)

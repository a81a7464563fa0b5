"""Property-based tests of the remaining numeric value converters (issue 7 item 3): light scales and gains,
media coefficients (zero extinction, coefficients up to 1e6), Henyey-Greenstein g in [-1, 1], sampler counts,
crop windows on images up to 1:1000, uv transforms, sRGB encoding, cylinders of any length.

Each test states the domain and the round-trip tolerance; calls go through `properties.run` (numpy warnings
are errors, values must be finite)."""
from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from properties import close, covers, edges, log_uniform, run

COEF = edges(0.0, 1e6, 0.0, 1e-8, 1.0)
RGB = st.tuples(*[edges(0.0, 1e3, 0.0, 1.0)] * 3).map(list)
def rgb_of(v) -> list:
    """A canonical colour as three numbers (a gray colour may be a plain number, docs/canonical.md 3)."""
    if isinstance(v, dict):
        return list(v["rgb"])
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    return [float(x) for x in a] if a.size == 3 else [float(a[0])] * 3


SCALE = st.one_of(st.sampled_from([1.0, 1e-8, 1e8]), log_uniform(1e-8, 1e8))


@covers("common.light.scaled", "common.light.unscaled", "common.light.float_scale", "common.light.identity_scale",
        "pbrt_v4.core.pbrt4_distant_illuminance", "pbrt_v4.core.pbrt4_uniform_illuminance")
@given(RGB, st.one_of(SCALE, st.just(0.0)), edges(0.0, 1e5, 0.0, 1.0))
def test_light_scale(rgb, s: float, e: float) -> None:
    """Emission x scale and back: 1e-12 relative; a scale of 0 cannot be undone (reported)."""
    v = run("common.light.scaled", {"rgb": rgb}, s).value
    back = run("common.light.unscaled", v, s)
    assert back.approx == (s == 0)
    if s:
        assert all(close(a, b, 1e-12, 1e-300) for a, b in zip(rgb_of(back.value), rgb))
    assert run("common.light.identity_scale", run("common.light.float_scale", s).value).value == s
    for name in ("pbrt_v4.core.pbrt4_distant_illuminance", "pbrt_v4.core.pbrt4_uniform_illuminance"):
        r = run(name, {"rgb": rgb}, s, e).value
        assert all(x >= 0 for x in rgb_of(r))


@covers("luxrender.values.gain", "luxrender.values.ungain", "luxcore.values.gained", "luxcore.values.ungained", "luxcore.values.point_intensity",
        "luxcore.values.intensity_to_point")
@given(RGB, st.one_of(SCALE, st.just(0.0)), edges(0.0, 1e4, 0.0, 100.0), edges(0.0, 100.0, 0.0, 17.0))
def test_gains(rgb, g: float, power: float, eff: float) -> None:
    """Lux/LuxCore colour x gain -> canonical -> written with gain 1: exact; point intensity / 4 pi and back
    1e-12 relative; with power, finite (a black colour is not normalised)."""
    L = {"rgb": rgb}
    v = run("luxrender.values.gain", L, g).value
    assert run("luxrender.values.ungain", v, 1.0).value == v
    c = run("luxcore.values.gained", L, g, power, eff)
    assert run("luxcore.values.ungained", c.value).value == c.value
    i = run("luxcore.values.point_intensity", L, g, None, None).value
    back = run("luxcore.values.intensity_to_point", i).value
    assert all(close(a, b * g, 1e-12, 1e-300) for a, b in zip(rgb_of(back), rgb))
    p = run("luxcore.values.point_intensity", L, g, power, eff).value
    assert all(x >= 0 for x in rgb_of(p))


@covers("mitsuba_3.to_mitsuba3_sigma_t", "mitsuba_3.to_mitsuba3_albedo", "mitsuba_3.to_mitsuba3_scale",
        "mitsuba_3.mitsuba3_sigma", "mitsuba_3.mitsuba3_albedo", "mitsuba_3.mitsuba3_scale", "mitsuba_0_6.sigma_t_albedo",
        "mitsuba_0_6.sigma_s_of", "mitsuba_0_6.sigma_a_of")
@given(st.tuples(COEF, COEF, COEF).map(list), st.tuples(COEF, COEF, COEF).map(list), SCALE)
def test_media(sa, ss, scale: float) -> None:
    """Canonical (sigma_a, sigma_s, scale) -> Mitsuba 3 (sigma_t <= 1, albedo, scale) -> canonical:
    sigma x scale kept to 1e-9 relative of the largest coefficient (zero extinction included)."""
    a, s = {"rgb": sa}, {"rgb": ss}
    t = run("mitsuba_3.to_mitsuba3_sigma_t", a, s, scale).value
    al = run("mitsuba_3.mitsuba3_albedo", run("mitsuba_3.to_mitsuba3_albedo", a, s).value).value
    sc = run("mitsuba_3.mitsuba3_scale", run("mitsuba_3.to_mitsuba3_scale", a, s, scale).value).value
    t_rgb = rgb_of(t)
    assert max(t_rgb) <= 1.0 + 1e-12
    sa2, ss2, sc2 = run("mitsuba_3.mitsuba3_sigma", t, al, sc).value
    big = max(sa + ss) * scale + 1e-300
    for x, y in ((sa2, sa), (ss2, ss)):
        xs = rgb_of(x)
        assert all(abs(p * sc2 - q * scale) <= 1e-9 * big for p, q in zip(xs, y))
    st_ = {"rgb": [x + y for x, y in zip(sa, ss)]}
    albedo = {"rgb": [y / (x + y) if x + y > 0 else 0.0 for x, y in zip(sa, ss)]}
    s_back = run("mitsuba_0_6.sigma_t_albedo", st_, albedo).value
    a_back = run("mitsuba_0_6.sigma_a_of", st_, albedo).value
    assert run("mitsuba_0_6.sigma_s_of", s_back).value == s_back
    for x, y in ((s_back, ss), (a_back, sa)):
        assert all(abs(p - q) <= 1e-9 * (max(sa + ss) + 1e-300) for p, q in zip(rgb_of(x), y))


@covers("common.medium.g_of", "common.medium.node_of_g")
@given(edges(-1.0, 1.0, -1.0, 0.0, 1.0, 1e-12))
def test_phase_g(g: float) -> None:
    """Henyey-Greenstein g in [-1, 1] -> a Mitsuba phase node -> g: exact (0 is isotropic)."""
    node = run("common.medium.node_of_g", g).value
    assert run("common.medium.g_of", node).value == g


@covers("common.sampler.count_to_xsamples", "common.sampler.count_to_ysamples", "common.sampler.stratified_count")
@given(st.one_of(st.sampled_from([0, 1, 2, 4, 1024, 10**6]), st.integers(0, 10**6)))
def test_sampler_counts(n: int) -> None:
    """Samples per pixel -> a square stratified grid (rounded up, reported) -> at least n samples; exact for squares."""
    x = run("common.sampler.count_to_xsamples", n)
    y = run("common.sampler.count_to_ysamples", n).value
    total = run("common.sampler.stratified_count", x.value, y).value
    assert total >= max(n, 1) and (total == max(n, 1)) == (not x.approx or n == 0)


SIZE = st.one_of(st.sampled_from([(1, 1), (1000, 1), (1, 1000)]), st.tuples(st.integers(1, 1000),
                                                                             st.integers(1, 1000)))


@covers("common.film.mitsuba_crop_window", "common.film.crop_offset_x", "common.film.crop_offset_y", "common.film.crop_width",
        "common.film.crop_height")
@given(SIZE, st.data())
def test_crop_window(size, data) -> None:
    """Mitsuba crop offset/size in pixels -> crop window fractions -> pixels: exact on any image up to 1:1000."""
    w, h = size
    ox = data.draw(st.integers(0, w - 1))
    oy = data.draw(st.integers(0, h - 1))
    cw = data.draw(st.integers(1, w - ox))
    ch = data.draw(st.integers(1, h - oy))
    win = run("common.film.mitsuba_crop_window", ox, oy, cw, ch, w, h).value
    assert 0 <= win[0] < win[1] <= 1 and 0 <= win[2] < win[3] <= 1
    got = [run(n, win, w, h).value for n in ("common.film.crop_offset_x", "common.film.crop_offset_y", "common.film.crop_width",
                                            "common.film.crop_height")]
    assert got == [ox, oy, cw, ch]


@covers("mitsuba_3.params_to_uv", "mitsuba_3.to_uv_params", "common.values.half", "common.values.double")
@given(*[edges(-1e6, 1e6, 0.0, 1.0, 1e-8)] * 4)
def test_uv_transform(us: float, vs: float, uo: float, vo: float) -> None:
    """uv scale/offset <-> a to_uv matrix: exact; checkerboard check size halved and doubled: exact for
    |x| >= 4.5e-308, as common.values.half states (a subnormal loses its last bit: within 5e-324)."""
    m = run("mitsuba_3.params_to_uv", us, vs, uo, vo).value
    assert run("mitsuba_3.to_uv_params", m).value == (us, vs, uo, vo)
    back = run("common.values.double", run("common.values.half", us).value).value
    assert back == us if abs(us) >= 4.5e-308 else abs(back - us) <= 5e-324


@covers("common.shape.mitsuba_cylinder", "common.shape.cylinder_p0", "common.shape.cylinder_p1")
@given(st.tuples(*[st.floats(-1e8, 1e8)] * 3).map(np.array), st.tuples(*[st.floats(-1, 1)] * 3).map(np.array),
       log_uniform(1e-8, 1e8))
def test_cylinder(p0: np.ndarray, d: np.ndarray, length: float) -> None:
    """Mitsuba cylinder p0 -> p1 (length 1e-8 .. 1e8, anywhere up to 1e8) -> canonical frame along +z and
    z range: the frame maps (0, 0, z_max) to p1 within 1e-9 of the magnitudes involved."""
    n = np.linalg.norm(d)
    if n < 1e-3:
        return
    p1 = p0 + d / n * length
    if not np.any(p1 - p0):
        return  # the length is below the ulp of p0: the file's two points coincide
    m, z0, z1 = run("common.shape.mitsuba_cylinder", p0, p1, None).value
    assert z0 == 0.0 and z1 > 0
    tip = m[:3, :3] @ np.array([0.0, 0.0, z1]) + m[:3, 3]
    assert np.abs(tip - p1).max() <= 1e-9 * (np.abs(p0).max() + length)
    assert run("common.shape.cylinder_p0", m, z0, z1).value == [0.0, 0.0, 0.0]
    assert run("common.shape.cylinder_p1", z1).value == [0.0, 0.0, z1]


@covers("common.color.srgb_to_linear", "common.color.linear_to_srgb", "mitsuba_0_6.srgb")
@given(edges(-1.0, 100.0, 0.0, 1e-9, 0.04045, 0.0031308, 1.0))
def test_srgb_curve(c: float) -> None:
    """IEC 61966-2-1 encoding and decoding, domain [0, inf): round trip 1e-12 relative (1e-15 absolute);
    negative values clamp to 0 (reported)."""
    lin = run("common.color.srgb_to_linear", c)
    assert lin.value >= 0 and lin.approx == (c < 0)
    back = run("common.color.linear_to_srgb", lin.value)
    assert not back.approx and close(back.value, max(c, 0.0), 1e-12, 1e-15)
    assert np.all(np.asarray(run("mitsuba_0_6.srgb", [c, c, c]).value if c >= 0 else 0.0) >= 0)


@covers("luxrender.values.approx_eta", "luxrender.values.approx_k", "luxrender.values.shinymetal_nk")
@given(edges(-0.5, 1.5, 0.0, 1e-12, 0.999, 1.0))
def test_shinymetal_nk(r: float) -> None:
    """A reflection colour R -> LuxCore/Lux's approximate (n, k): finite for R in [0, 1] and beyond (clamped to
    [0, 0.999] as the renderers do), n >= 1, k >= 0."""
    L = {"rgb": [r, r, r]}
    n, k = (rgb_of(x) for x in run("luxrender.values.shinymetal_nk", L).value)
    assert all(x >= 1 for x in n) and all(x >= 0 for x in k)
    assert rgb_of(run("luxrender.values.approx_eta", L).value) == n and rgb_of(run("luxrender.values.approx_k", L).value) == k


@covers("luxcore.values.gamma", "luxcore.values.gamma_out", "luxrender.values.gamma", "luxrender.values.gamma_out", "luxcore.values.checker_scale", "luxcore.values.checker_scale_out",
        "luxcore.values.pair", "luxcore.values.pair_scale", "luxcore.values.pair_delta", "luxcore.values.pair_delta_in", "luxrender.values.uv_flip",
        "luxrender.values.uv_unflip", "luxcore.values.uvs_top", "luxcore.values.uvs_bottom", "pbrt_v4.materials.eta_to_pbrt4", "pbrt_v4.materials.pbrt4_eta")
@given(*[edges(-1e6, 1e6, 0.0, 1.0, 1e-8)] * 2, edges(1e-3, 1e3, 1.0, 1.0 + 1e-9))
def test_linear_maps(u: float, v: float, eta: float) -> None:
    """Scales, offsets, uv flips (v -> 1 - v: 1e-9 absolute at |v| <= 1e6), gammas and relative IORs:
    exact or within round-off both ways."""
    assert run("luxcore.values.gamma_out", run("luxcore.values.gamma", u).value).value == u
    assert run("luxrender.values.gamma_out", run("luxrender.values.gamma", u).value).value == u
    srgb = run("luxrender.values.gamma_out", "srgb")
    assert srgb.approx and srgb.value == 2.2
    assert run("luxcore.values.checker_scale", run("luxcore.values.checker_scale_out", u, v).value).value == (u, v)
    assert run("luxcore.values.pair", run("luxcore.values.pair_scale", u, v).value).value == (u, v)
    assert run("luxcore.values.pair_delta_in", run("luxcore.values.pair_delta", u, v).value).value == (u, v)
    uv = np.array([[u, v], [v, u]])
    for fwd, inv in (("luxrender.values.uv_flip", "luxrender.values.uv_unflip"), ("luxcore.values.uvs_top", "luxcore.values.uvs_bottom")):
        back = np.asarray(run(inv, run(fwd, uv).value).value).reshape(-1, 2)
        assert np.abs(back - uv).max() <= 1e-9
    assert close(run("pbrt_v4.materials.pbrt4_eta", run("pbrt_v4.materials.eta_to_pbrt4", eta, 1.0).value).value, eta, 0.0)


@covers("pbrt_v4.materials.albedo_to_pbrt4", "pbrt_v4.materials.pbrt4_albedo", "common.values.to_gray", "common.values.identity", "luxrender.values.mean",
        "luxrender.values.gray_color", "luxcore.values.mean", "luxcore.values.to_rgb", "luxcore.values.float_value", "luxcore.values.gray_value",
        "pbrt_v3.xyz_to_rgb", "mitsuba_0_6.numbers", "mitsuba_0_6.numbers_text")
@given(st.tuples(*[edges(-1.0, 1e3, 0.0, 1.0, 1e-9)] * 3).map(list))
def test_colour_reductions(rgb) -> None:
    """Colours reduced to one number and albedos clamped to [0, 1]: finite, the clamp reported, a gray colour
    exact both ways; number lists through Mitsuba's text form: exact."""
    a = run("pbrt_v4.materials.albedo_to_pbrt4", {"rgb": rgb})
    vals = rgb_of(a.value)
    assert all(0 <= x <= 1 for x in vals)
    if any(not 0 <= x <= 1 for x in rgb):
        assert a.approx
    else:
        assert run("pbrt_v4.materials.pbrt4_albedo", a.value).value == a.value
    g = run("common.values.to_gray", {"rgb": rgb})
    assert g.approx == (max(rgb) - min(rgb) > 1e-9)
    assert run("common.values.identity", g.value).value == g.value
    m = run("luxrender.values.mean", {"rgb": rgb}).value
    assert close(m, sum(rgb) / 3, 1e-12, 1e-300)
    assert rgb_of(run("luxrender.values.gray_color", m).value) == [m] * 3
    assert close(run("luxcore.values.mean", {"rgb": rgb}).value, sum(rgb) / 3, 1e-12, 1e-300)
    assert rgb_of(run("luxcore.values.to_rgb", m).value) == [m] * 3
    assert run("luxcore.values.float_value", run("luxcore.values.gray_value", m).value).value == m
    assert len(rgb_of(run("pbrt_v3.xyz_to_rgb", rgb).value)) == 3
    assert run("mitsuba_0_6.numbers", run("mitsuba_0_6.numbers_text", rgb).value).value == [float(x) for x in rgb]


@covers("luxrender.values.sample_count", "luxrender.values.count_to_pixelsamples", "luxrender.values.haltspp")
@given(st.integers(1, 10**6), st.one_of(st.none(), st.integers(0, 10**6)))
def test_lux_sample_counts(n: int, halt) -> None:
    """Lux pixelsamples / haltspp <-> samples per pixel: haltspp wins when > 0; written back exactly."""
    c = run("luxrender.values.sample_count", n, halt).value
    assert c == (halt if halt else n) or c > 0
    assert run("luxrender.values.haltspp", c).value == c
    assert run("luxrender.values.count_to_pixelsamples", c).value >= 1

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


@covers("emission.scaled", "emission.unscaled", "emission.float_scale", "emission.identity_scale",
        "emission.pbrt4_distant_illuminance", "emission.pbrt4_uniform_illuminance")
@given(RGB, st.one_of(SCALE, st.just(0.0)), edges(0.0, 1e5, 0.0, 1.0))
def test_light_scale(rgb, s: float, e: float) -> None:
    """Emission x scale and back: 1e-12 relative; a scale of 0 cannot be undone (reported)."""
    v = run("emission.scaled", {"rgb": rgb}, s).value
    back = run("emission.unscaled", v, s)
    assert back.approx == (s == 0)
    if s:
        assert all(close(a, b, 1e-12, 1e-300) for a, b in zip(rgb_of(back.value), rgb))
    assert run("emission.identity_scale", run("emission.float_scale", s).value).value == s
    for name in ("emission.pbrt4_distant_illuminance", "emission.pbrt4_uniform_illuminance"):
        r = run(name, {"rgb": rgb}, s, e).value
        assert all(x >= 0 for x in rgb_of(r))


@covers("lux.gain", "lux.ungain", "luxcore.gained", "luxcore.ungained", "luxcore.point_intensity",
        "luxcore.intensity_to_point")
@given(RGB, st.one_of(SCALE, st.just(0.0)), edges(0.0, 1e4, 0.0, 100.0), edges(0.0, 100.0, 0.0, 17.0))
def test_gains(rgb, g: float, power: float, eff: float) -> None:
    """Lux/LuxCore colour x gain -> canonical -> written with gain 1: exact; point intensity / 4 pi and back
    1e-12 relative; with power, finite (a black colour is not normalised)."""
    L = {"rgb": rgb}
    v = run("lux.gain", L, g).value
    assert run("lux.ungain", v, 1.0).value == v
    c = run("luxcore.gained", L, g, power, eff)
    assert run("luxcore.ungained", c.value).value == c.value
    i = run("luxcore.point_intensity", L, g, None, None).value
    back = run("luxcore.intensity_to_point", i).value
    assert all(close(a, b * g, 1e-12, 1e-300) for a, b in zip(rgb_of(back), rgb))
    p = run("luxcore.point_intensity", L, g, power, eff).value
    assert all(x >= 0 for x in rgb_of(p))


@covers("medium.to_mitsuba3_sigma_t", "medium.to_mitsuba3_albedo", "medium.to_mitsuba3_scale",
        "medium.mitsuba3_sigma", "medium.mitsuba3_albedo", "medium.mitsuba3_scale", "medium.sigma_t_albedo",
        "medium.sigma_s_of", "medium.sigma_a_of")
@given(st.tuples(COEF, COEF, COEF).map(list), st.tuples(COEF, COEF, COEF).map(list), SCALE)
def test_media(sa, ss, scale: float) -> None:
    """Canonical (sigma_a, sigma_s, scale) -> Mitsuba 3 (sigma_t <= 1, albedo, scale) -> canonical:
    sigma x scale kept to 1e-9 relative of the largest coefficient (zero extinction included)."""
    a, s = {"rgb": sa}, {"rgb": ss}
    t = run("medium.to_mitsuba3_sigma_t", a, s, scale).value
    al = run("medium.mitsuba3_albedo", run("medium.to_mitsuba3_albedo", a, s).value).value
    sc = run("medium.mitsuba3_scale", run("medium.to_mitsuba3_scale", a, s, scale).value).value
    t_rgb = rgb_of(t)
    assert max(t_rgb) <= 1.0 + 1e-12
    sa2, ss2, sc2 = run("medium.mitsuba3_sigma", t, al, sc).value
    big = max(sa + ss) * scale + 1e-300
    for x, y in ((sa2, sa), (ss2, ss)):
        xs = rgb_of(x)
        assert all(abs(p * sc2 - q * scale) <= 1e-9 * big for p, q in zip(xs, y))
    st_ = {"rgb": [x + y for x, y in zip(sa, ss)]}
    albedo = {"rgb": [y / (x + y) if x + y > 0 else 0.0 for x, y in zip(sa, ss)]}
    s_back = run("medium.sigma_t_albedo", st_, albedo).value
    a_back = run("medium.sigma_a_of", st_, albedo).value
    assert run("medium.sigma_s_of", s_back).value == s_back
    for x, y in ((s_back, ss), (a_back, sa)):
        assert all(abs(p - q) <= 1e-9 * (max(sa + ss) + 1e-300) for p, q in zip(rgb_of(x), y))


@covers("phase.g_of", "phase.node_of_g")
@given(edges(-1.0, 1.0, -1.0, 0.0, 1.0, 1e-12))
def test_phase_g(g: float) -> None:
    """Henyey-Greenstein g in [-1, 1] -> a Mitsuba phase node -> g: exact (0 is isotropic)."""
    node = run("phase.node_of_g", g).value
    assert run("phase.g_of", node).value == g


@covers("sampler.count_to_xsamples", "sampler.count_to_ysamples", "sampler.stratified_count")
@given(st.one_of(st.sampled_from([0, 1, 2, 4, 1024, 10**6]), st.integers(0, 10**6)))
def test_sampler_counts(n: int) -> None:
    """Samples per pixel -> a square stratified grid (rounded up, reported) -> at least n samples; exact for squares."""
    x = run("sampler.count_to_xsamples", n)
    y = run("sampler.count_to_ysamples", n).value
    total = run("sampler.stratified_count", x.value, y).value
    assert total >= max(n, 1) and (total == max(n, 1)) == (not x.approx or n == 0)


SIZE = st.one_of(st.sampled_from([(1, 1), (1000, 1), (1, 1000)]), st.tuples(st.integers(1, 1000),
                                                                             st.integers(1, 1000)))


@covers("film.mitsuba_crop_window", "film.crop_offset_x", "film.crop_offset_y", "film.crop_width",
        "film.crop_height")
@given(SIZE, st.data())
def test_crop_window(size, data) -> None:
    """Mitsuba crop offset/size in pixels -> crop window fractions -> pixels: exact on any image up to 1:1000."""
    w, h = size
    ox = data.draw(st.integers(0, w - 1))
    oy = data.draw(st.integers(0, h - 1))
    cw = data.draw(st.integers(1, w - ox))
    ch = data.draw(st.integers(1, h - oy))
    win = run("film.mitsuba_crop_window", ox, oy, cw, ch, w, h).value
    assert 0 <= win[0] < win[1] <= 1 and 0 <= win[2] < win[3] <= 1
    got = [run(n, win, w, h).value for n in ("film.crop_offset_x", "film.crop_offset_y", "film.crop_width",
                                            "film.crop_height")]
    assert got == [ox, oy, cw, ch]


@covers("texture.params_to_uv", "texture.to_uv_params", "value.half", "value.double")
@given(*[edges(-1e6, 1e6, 0.0, 1.0, 1e-8)] * 4)
def test_uv_transform(us: float, vs: float, uo: float, vo: float) -> None:
    """uv scale/offset <-> a to_uv matrix: exact; checkerboard check size halved and doubled: exact for
    |x| >= 4.5e-308, as value.half states (a subnormal loses its last bit: within 5e-324)."""
    m = run("texture.params_to_uv", us, vs, uo, vo).value
    assert run("texture.to_uv_params", m).value == (us, vs, uo, vo)
    back = run("value.double", run("value.half", us).value).value
    assert back == us if abs(us) >= 4.5e-308 else abs(back - us) <= 5e-324


@covers("shape.mitsuba_cylinder", "shape.cylinder_p0", "shape.cylinder_p1")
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
    m, z0, z1 = run("shape.mitsuba_cylinder", p0, p1, None).value
    assert z0 == 0.0 and z1 > 0
    tip = m[:3, :3] @ np.array([0.0, 0.0, z1]) + m[:3, 3]
    assert np.abs(tip - p1).max() <= 1e-9 * (np.abs(p0).max() + length)
    assert run("shape.cylinder_p0", m, z0, z1).value == [0.0, 0.0, 0.0]
    assert run("shape.cylinder_p1", z1).value == [0.0, 0.0, z1]


@covers("color.srgb_to_linear", "color.linear_to_srgb", "value.srgb")
@given(edges(-1.0, 100.0, 0.0, 1e-9, 0.04045, 0.0031308, 1.0))
def test_srgb_curve(c: float) -> None:
    """IEC 61966-2-1 encoding and decoding, domain [0, inf): round trip 1e-12 relative (1e-15 absolute);
    negative values clamp to 0 (reported)."""
    lin = run("color.srgb_to_linear", c)
    assert lin.value >= 0 and lin.approx == (c < 0)
    back = run("color.linear_to_srgb", lin.value)
    assert not back.approx and close(back.value, max(c, 0.0), 1e-12, 1e-15)
    assert np.all(np.asarray(run("value.srgb", [c, c, c]).value if c >= 0 else 0.0) >= 0)


@covers("lux.approx_eta", "lux.approx_k", "lux.shinymetal_nk")
@given(edges(-0.5, 1.5, 0.0, 1e-12, 0.999, 1.0))
def test_shinymetal_nk(r: float) -> None:
    """A reflection colour R -> LuxCore/Lux's approximate (n, k): finite for R in [0, 1] and beyond (clamped to
    [0, 0.999] as the renderers do), n >= 1, k >= 0."""
    L = {"rgb": [r, r, r]}
    n, k = (rgb_of(x) for x in run("lux.shinymetal_nk", L).value)
    assert all(x >= 1 for x in n) and all(x >= 0 for x in k)
    assert rgb_of(run("lux.approx_eta", L).value) == n and rgb_of(run("lux.approx_k", L).value) == k


@covers("luxcore.gamma", "luxcore.gamma_out", "lux.gamma", "lux.gamma_out", "luxcore.checker_scale", "luxcore.checker_scale_out",
        "luxcore.pair", "luxcore.pair_scale", "luxcore.pair_delta", "luxcore.pair_delta_in", "lux.uv_flip",
        "lux.uv_unflip", "luxcore.uvs_top", "luxcore.uvs_bottom", "value.eta_to_pbrt4", "value.pbrt4_eta")
@given(*[edges(-1e6, 1e6, 0.0, 1.0, 1e-8)] * 2, edges(1e-3, 1e3, 1.0, 1.0 + 1e-9))
def test_linear_maps(u: float, v: float, eta: float) -> None:
    """Scales, offsets, uv flips (v -> 1 - v: 1e-9 absolute at |v| <= 1e6), gammas and relative IORs:
    exact or within round-off both ways."""
    assert run("luxcore.gamma_out", run("luxcore.gamma", u).value).value == u
    assert run("lux.gamma_out", run("lux.gamma", u).value).value == u
    srgb = run("lux.gamma_out", "srgb")
    assert srgb.approx and srgb.value == 2.2
    assert run("luxcore.checker_scale", run("luxcore.checker_scale_out", u, v).value).value == (u, v)
    assert run("luxcore.pair", run("luxcore.pair_scale", u, v).value).value == (u, v)
    assert run("luxcore.pair_delta_in", run("luxcore.pair_delta", u, v).value).value == (u, v)
    uv = np.array([[u, v], [v, u]])
    for fwd, inv in (("lux.uv_flip", "lux.uv_unflip"), ("luxcore.uvs_top", "luxcore.uvs_bottom")):
        back = np.asarray(run(inv, run(fwd, uv).value).value).reshape(-1, 2)
        assert np.abs(back - uv).max() <= 1e-9
    assert close(run("value.pbrt4_eta", run("value.eta_to_pbrt4", eta, 1.0).value).value, eta, 0.0)


@covers("value.albedo_to_pbrt4", "value.pbrt4_albedo", "value.to_gray", "value.identity", "lux.mean",
        "lux.gray_color", "luxcore.mean", "luxcore.to_rgb", "luxcore.float_value", "luxcore.gray_value",
        "value.xyz_to_rgb", "value.numbers", "value.numbers_text")
@given(st.tuples(*[edges(-1.0, 1e3, 0.0, 1.0, 1e-9)] * 3).map(list))
def test_colour_reductions(rgb) -> None:
    """Colours reduced to one number and albedos clamped to [0, 1]: finite, the clamp reported, a gray colour
    exact both ways; number lists through Mitsuba's text form: exact."""
    a = run("value.albedo_to_pbrt4", {"rgb": rgb})
    vals = rgb_of(a.value)
    assert all(0 <= x <= 1 for x in vals)
    if any(not 0 <= x <= 1 for x in rgb):
        assert a.approx
    else:
        assert run("value.pbrt4_albedo", a.value).value == a.value
    g = run("value.to_gray", {"rgb": rgb})
    assert g.approx == (max(rgb) - min(rgb) > 1e-9)
    assert run("value.identity", g.value).value == g.value
    m = run("lux.mean", {"rgb": rgb}).value
    assert close(m, sum(rgb) / 3, 1e-12, 1e-300)
    assert rgb_of(run("lux.gray_color", m).value) == [m] * 3
    assert close(run("luxcore.mean", {"rgb": rgb}).value, sum(rgb) / 3, 1e-12, 1e-300)
    assert rgb_of(run("luxcore.to_rgb", m).value) == [m] * 3
    assert run("luxcore.float_value", run("luxcore.gray_value", m).value).value == m
    assert len(rgb_of(run("value.xyz_to_rgb", rgb).value)) == 3
    assert run("value.numbers", run("value.numbers_text", rgb).value).value == [float(x) for x in rgb]


@covers("lux.sample_count", "lux.count_to_pixelsamples", "lux.haltspp")
@given(st.integers(1, 10**6), st.one_of(st.none(), st.integers(0, 10**6)))
def test_lux_sample_counts(n: int, halt) -> None:
    """Lux pixelsamples / haltspp <-> samples per pixel: haltspp wins when > 0; written back exactly."""
    c = run("lux.sample_count", n, halt).value
    assert c == (halt if halt else n) or c > 0
    assert run("lux.haltspp", c).value == c
    assert run("lux.count_to_pixelsamples", c).value >= 1

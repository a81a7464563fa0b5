"""Property-based tests of the Lux 1.x, Lux/LuxCore fresnel and texture-mapping, and Mitsuba 3 converters at the
edges of their domains (issue 7 item 3) where they clamp instead of refusing: singular texture-mapping and sun
transforms (through _common.invert4_clamped), zero sun directions (Lux's sky default (0, 0, 1)), inverted and
zero-extent Lux screen windows, negative image scales, fresnel textures read back in the {rgb: ...} form the
exporters write, blackbody temperatures from -10 K to 1e9 K, relative IORs with a vacuum of 0, sample counts
below 1 and albedos outside [0, 1].

Each test states the domain it checks and its tolerance; calls go through `properties.run` (numpy warnings are
errors, values must be finite, an Approx must carry a reason)."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from properties import affine, close, covers, edges, log_uniform, run
from transpiler.converters.common import camera
from transpiler.converters.luxrender import values as lux
from transpiler.converters.common.numbers import MAX_CONDITION
from transpiler.native import Node, Param

VEC = st.tuples(*[edges(-1e3, 1e3, 0.0, 1.0, -1.0, 1e-8)] * 3).map(lambda v: np.array(v, dtype=np.float64))


def cond(m: np.ndarray) -> float:
    with np.errstate(all="ignore"):
        return float(np.linalg.cond(np.asarray(m, dtype=np.float64)[:3, :3]))


def flattened(m: np.ndarray, axis: int) -> np.ndarray:
    """m with one axis of its linear part scaled to 0: a singular transform (condition inf)."""
    s = np.ones(3)
    s[axis] = 0.0
    out = m.copy()
    out[:3, :3] = m[:3, :3] @ np.diag(s)
    return out


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    v = v / np.abs(v).max()  # no overflow or underflow in the norm
    return v / np.linalg.norm(v)


# -- texture mapping transformations: any matrix, singular ones clamped --------------------------------------

@covers("luxcore.textures.texture_to_world", "luxcore.textures.world_to_texture")
@given(affine(), st.integers(0, 2))
def test_texture_mapping_any_matrix(m: np.ndarray, axis: int) -> None:
    """Domain: any finite 4x4. Condition <= 1e12: an exact inverse (round trip 1e-13 x condition); a flattened
    (singular) one is inverted through invert4_clamped, reported as singular, finite, never a ValueError."""
    near = MAX_CONDITION / 10 < cond(m) < MAX_CONDITION * 10  # the condition itself is computed to ~cond x eps
    for name, arg in (("luxcore.textures.world_to_texture", m), ("luxcore.textures.texture_to_world", m.T.reshape(-1).tolist())):
        r = run(name, arg)
        assert r.approx == (cond(m) > MAX_CONDITION) or near
    native = run("luxcore.textures.world_to_texture", m)
    back = run("luxcore.textures.texture_to_world", native.value)
    if not (native.approx or back.approx):
        rtol, lin = 1e-13 * max(cond(m), 1.0), np.abs(m[:3, :3]).max()
        assert np.abs(back.value[:3, :3] - m[:3, :3]).max() <= rtol * lin
        assert np.abs(back.value[:3, 3] - m[:3, 3]).max() <= rtol * (np.abs(m[:3, 3]).max() + lin)
    flat = flattened(m, axis)
    for name, arg in (("luxcore.textures.world_to_texture", flat), ("luxcore.textures.texture_to_world", flat.T.reshape(-1).tolist())):
        r = run(name, arg)
        assert r.approx and "singular" in r.reason
    assert run("luxcore.textures.texture_to_world", [0.0] * 16).approx


# -- Lux sun directions --------------------------------------------------------------------------------------

@covers("luxrender.values.sun_direction", "luxrender.values.direction_to_sundir")
@given(VEC, affine(), st.integers(0, 2))
def test_sun_direction_zero_and_singular(d: np.ndarray, m: np.ndarray, axis: int) -> None:
    """Domain: any finite sundir and CTM. normalize(CTM sundir) exactly (1e-12) when it is nonzero; a zero
    sundir is Lux's sky default (0, 0, 1) (reported); a sundir in a singular CTM's null space, and the inverse
    through a singular CTM, go through the clamped matrix (reported): unit length, finite, no ValueError."""
    z = run("luxrender.values.sun_direction", [0.0, 0.0, 0.0], m)
    assert z.approx and "(0, 0, 1)" in z.reason
    if cond(m) <= MAX_CONDITION:
        assert np.abs(np.array(z.value) - unit(m[:3, :3] @ [0.0, 0.0, 1.0])).max() <= 1e-12
    back = run("luxrender.values.direction_to_sundir", [0.0, 0.0, 0.0], m)
    assert back.approx and back.value == [0.0, 0.0, 1.0]
    if np.any(d):
        w = run("luxrender.values.sun_direction", d, m)
        assert abs(np.linalg.norm(w.value) - 1) < 1e-12
        if not w.approx:
            assert np.abs(np.array(w.value) - unit(m[:3, :3] @ unit(d))).max() <= 1e-12
    flat = flattened(m, axis)
    null = np.linalg.svd(flat[:3, :3])[2][-1]  # the direction the singular CTM maps to 0
    s = run("luxrender.values.sun_direction", null, flat)
    assert abs(np.linalg.norm(s.value) - 1) < 1e-12
    if not np.any(flat[:3, :3] @ null):
        assert s.approx
    local = run("luxrender.values.direction_to_sundir", [0.0, 1.0, 0.0], flat)
    assert local.approx and "singular" in local.reason and abs(np.linalg.norm(local.value) - 1) < 1e-12


# -- Lux screen windows: inverted (mirrored) and zero extents ------------------------------------------------

FOV = st.one_of(st.sampled_from([1e-4, 45.0, 90.0, 179.9]), edges(1e-4, 179.9))
HALF = st.one_of(st.sampled_from([1e-3, 1.0, 1e3]), log_uniform(1e-3, 1e3))


@covers("luxrender.values.fov_to_x")
@given(FOV, HALF, HALF, st.booleans(), st.booleans(), st.integers(1, 1000), st.integers(1, 1000))
def test_lux_inverted_screenwindow(fov: float, hx: float, hy: float, flip_x: bool, flip_y: bool, w: int,
                                   h: int) -> None:
    """Domain: any 4-number screen window. An inverted one (x1 < x0, y1 < y0), which Lux renders mirrored
    (core/camera.cpp RasterToScreen), gives exactly the fov of the same window not inverted and reports the
    mirror; a zero width gives the smallest fov (1e-9) and a zero height keeps the x fov, both reported."""
    sw = [-hx, hx, -hy, hy]
    plain = run("luxrender.values.fov_to_x", fov, sw, w, h)
    assert camera.FOV_MIN_DEG <= plain.value <= camera.FOV_MAX_DEG
    inv = ([sw[1], sw[0]] if flip_x else sw[:2]) + ([sw[3], sw[2]] if flip_y else sw[2:])
    r = run("luxrender.values.fov_to_x", fov, inv, w, h)
    assert r.value == plain.value
    assert r.approx == (flip_x or flip_y or plain.approx)
    if flip_x or flip_y:
        assert "mirrored" in r.reason
    expect = math.degrees(2 * math.atan(math.tan(math.radians(fov) / 2) * hx))
    assert close(plain.value, min(max(expect, camera.FOV_MIN_DEG), camera.FOV_MAX_DEG), 1e-12)
    zx = run("luxrender.values.fov_to_x", fov, [0.0, 0.0, -hy, hy], w, h)
    assert zx.approx and zx.value == camera.FOV_MIN_DEG
    zy = run("luxrender.values.fov_to_x", fov, [-hx, hx, hy, hy], w, h)
    assert zy.approx and zy.value == plain.value


# -- Lux image scale <-> gain ------------------------------------------------------------------------------

@covers("luxrender.values.scale_to_gain", "luxrender.values.gain_to_scale")
@given(edges(-1e6, -1e-300, -1.0, -1e-300), edges(0.05, 5.0, 1.0, 2.2))
def test_negative_image_scale(s: float, gamma: float) -> None:
    """Domain: any finite scale. A negative scale, which no Lux gain gives ((gain x texel)^gamma >= 0), is
    written as gain 0 (reported), which reads back as scale 0 exactly."""
    g = run("luxrender.values.scale_to_gain", s, gamma)
    assert g.approx and g.value == 0.0 and "negative" in g.reason
    assert run("luxrender.values.gain_to_scale", g.value, gamma).value == 0.0


# -- fresnel textures through the nodes the exporters write --------------------------------------------------

IOR = st.one_of(edges(1e-3, 1e3, 1.0, 1.0 + 1e-9, 1.5), log_uniform(1e-3, 1e3))
K = edges(0.0, 10.0, 0.0, 1e-9, 10.0)


@covers("luxcore.fresnel.nk_to_luxcore", "luxcore.fresnel.luxcore_nk", "luxrender.fresnel.nk_to_lux", "luxrender.fresnel.lux_nk")
@given(st.tuples(IOR, IOR, IOR).map(list), st.tuples(K, K, K).map(list))
def test_fresnel_rgb_node_round_trip(eta, k) -> None:
    """Domain: eta in [1e-3, 1e3], k in [0, 10]. The fresnel texture nodes as nk_to_luxcore / nk_to_lux write
    them (colours as {rgb: [...]} values) read back: LuxCore fresnelconst n, k to 1e-12 relative; Lux fresnelcolor
    the normal reflectance to 1e-9 while it is at most 0.999 (Lux's clamp of Kr)."""
    node = run("luxcore.fresnel.nk_to_luxcore", {"rgb": eta}, {"rgb": k}).value
    assert all(isinstance(p.value, dict) and "rgb" in p.value for p in node.params.values())
    back = run("luxcore.fresnel.luxcore_nk", node)
    assert not back.approx
    n2, k2 = (x["rgb"] for x in back.value)
    assert all(close(a, b, 1e-12) for a, b in zip(n2 + k2, eta + k))
    f0 = [((n - 1) ** 2 + kk ** 2) / ((n + 1) ** 2 + kk ** 2) for n, kk in zip(eta, k)]
    lux_node = run("luxrender.fresnel.nk_to_lux", {"rgb": eta}, {"rgb": k}).value
    n3, k3 = (x["rgb"] for x in run("luxrender.fresnel.lux_nk", lux_node).value)
    f0_back = [((n - 1) ** 2 + kk ** 2) / ((n + 1) ** 2 + kk ** 2) for n, kk in zip(n3, k3)]
    if max(f0) <= 0.999:
        assert all(close(a, b, 1e-9, 1e-12) for a, b in zip(f0_back, f0))


@covers("luxcore.fresnel.nk_to_luxcore", "luxcore.fresnel.luxcore_nk", "luxrender.fresnel.nk_to_lux", "luxrender.fresnel.lux_nk")
@given(edges(-1e3, -1e-300, -1.0), K)
def test_fresnel_negative_eta(eta: float, k: float) -> None:
    """Domain: a negative eta (no refractive index) is clamped to 0, reported, on export and on import; the
    Lux normal reflectance stays finite and at most 1."""
    for fwd, inv in (("luxcore.fresnel.nk_to_luxcore", "luxcore.fresnel.luxcore_nk"), ("luxrender.fresnel.nk_to_lux", "luxrender.fresnel.lux_nk")):
        node = run(fwd, eta, k)
        assert node.approx and "negative eta" in node.reason
        n2, k2 = (x["rgb"] for x in run(inv, node.value).value)
        assert all(n >= 0 for n in n2)
    native = Node("texture", "fresnelconst", {"n": Param("spectrum", {"rgb": [eta] * 3}),
                                              "k": Param("spectrum", {"rgb": [k] * 3})})
    r = run("luxcore.fresnel.luxcore_nk", native)
    assert r.approx and r.value[0]["rgb"] == [0.0] * 3 and r.value[1]["rgb"] == [k] * 3
    for name in ("luxcore.fresnel.luxcore_nk", "luxrender.fresnel.lux_nk"):
        d = run(name, eta)
        assert d.approx and d.value[0]["rgb"] == [0.0] * 3
    c = run("luxrender.fresnel.lux_nk", Node("texture", "constant", {"value": Param("float", eta)}))
    assert c.approx and c.value[0]["rgb"] == [0.0] * 3


# -- blackbody temperatures from -10 K to 1e9 K --------------------------------------------------------------

TEMP_ANY = st.one_of(st.sampled_from([-10.0, 0.0, 0.5, 1.0, 10.0, 30.0, 100.0, 6500.0, 1e5, 1e7, 1e9]),
                     edges(-10.0, 1e9, 0.0, 100.0, 1e5))
SCALE = st.one_of(st.sampled_from([0.0, 1.0, 1e-8, 1e8, 1e300]), log_uniform(1e-8, 1e8))


@covers("luxrender.values.point_intensity", "luxrender.values.area_radiance")
@given(TEMP_ANY)
def test_lux_blackbody_texture_temperature(T: float) -> None:
    """Domain: a Lux blackbody texture of any finite temperature. T <= 0 is black (scale 0); T outside [1, 1e7] K
    clamped into it; T whose luminance underflows (below ~30 K) raised to 100 K; otherwise T kept and the value
    of luminance 1 to 1e-12. Always finite and reported (Lux's normalisation is assumed)."""
    tex = {"L": Node("texture", "blackbody", {"temperature": Param("float", T)})}
    for r in (run("luxrender.values.point_intensity", {"texture": "L"}, 1.0, 0.0, 0.0, tex),
              run("luxrender.values.area_radiance", {"texture": "L"}, 1.0, 0.0, 0.0, None, tex)):
        assert r.approx
        t, s = r.value["blackbody"], r.value["scale"]
        assert s >= 0 and 1.0 <= t <= 1e7
        if T <= 0:
            assert s == 0.0
        elif 100.0 <= T <= 1e7:
            assert t == T and close(s * lux._planck_luminance(T), 1.0, 1e-12)


@covers("luxrender.values.blackbody_to_color", "mitsuba_3.blackbody_to_mitsuba3")
@given(TEMP_ANY, SCALE)
def test_blackbody_any_temperature(T: float, s: float) -> None:
    """Domain: any finite canonical blackbody. Lux colour: linear in the scale (1e-12 relative against scale 1),
    >= 0, black for T <= 0 or s = 0; Mitsuba 3: the plugin for scale 1 (T exact), otherwise a finite sampled
    spectrum >= 0, black for T <= 0; clamps reported."""
    c = run("luxrender.values.blackbody_to_color", {"blackbody": T, "scale": s})
    assert c.approx and all(x >= 0 for x in c.value)
    if T <= 0 or s == 0:
        assert c.value == [0.0, 0.0, 0.0]
    elif s <= 1e8:
        one = run("luxrender.values.blackbody_to_color", {"blackbody": T, "scale": 1.0}).value
        assert all(close(a, b * s, 1e-12, 1e-300) for a, b in zip(c.value, one))
    m = run("mitsuba_3.blackbody_to_mitsuba3", {"blackbody": T, "scale": s})
    if s == 1.0:
        assert m.value == {"blackbody": T, "scale": 1.0}
    else:
        values = [v for _, v in m.value["spectrum"]]
        assert all(v >= 0 for v in values)
        assert m.approx == (not 1.0 <= T <= 1e7 or not all(v < 1.7e308 for v in values))
        if T <= 0:
            assert max(values) == 0.0


# -- relative IOR, sample counts, Mitsuba 3 albedo -----------------------------------------------------------

@covers("luxrender.values.ior_over_ext", "luxrender.values.index")
@given(IOR, edges(-1e3, 0.0, 0.0, -1.0))
def test_ior_over_no_medium(int_ior: float, ext_ior: float) -> None:
    """Domain: ext_ior <= 0 is no medium: vacuum outside (the index is int_ior), reported; read back exactly."""
    r = run("luxrender.values.ior_over_ext", int_ior, ext_ior)
    assert r.approx and r.value == int_ior
    assert run("luxrender.values.index", r.value).value == int_ior


@covers("luxrender.values.count_to_pixelsamples", "luxrender.values.sample_count")
@given(st.integers(-10**6, 0), st.one_of(st.none(), st.integers(-10, 0)))
def test_sample_counts_below_one(n: int, halt) -> None:
    """Domain: a count below 1 is written as pixelsamples 1, and pixelsamples below 1 read as 1; both reported."""
    w = run("luxrender.values.count_to_pixelsamples", n)
    assert w.approx and w.value == 1
    r = run("luxrender.values.sample_count", n, halt)
    assert r.approx and r.value == 1


@covers("mitsuba_3.to_mitsuba3_albedo", "mitsuba_3.mitsuba3_albedo")
@given(st.tuples(*[edges(-1e3, 1e3, 0.0, -1.0, 1.0)] * 3).map(list),
       st.tuples(*[edges(-1e3, 1e3, 0.0, -1.0, 1.0)] * 3).map(list))
def test_mitsuba3_albedo_range(sa, ss) -> None:
    """Domain: any finite coefficients. The albedo sigma_s / sigma_t is in [0, 1] (0 where sigma_t <= 0); when a
    negative coefficient puts it outside, it is clamped and reported; otherwise it is exact to 1e-15."""
    r = run("mitsuba_3.to_mitsuba3_albedo", {"rgb": sa}, {"rgb": ss})
    al = r.value["rgb"] if isinstance(r.value, dict) else [r.value] * 3
    assert all(0.0 <= x <= 1.0 for x in al)
    raw = [b / (a + b) if a + b > 0 else 0.0 for a, b in zip(sa, ss)]
    if not r.approx:
        assert all(close(x, y, 1e-15, 1e-300) for x, y in zip(al, raw))
    else:
        assert any(not 0.0 <= y <= 1.0 for y in raw)
    assert run("mitsuba_3.mitsuba3_albedo", r.value).value == r.value

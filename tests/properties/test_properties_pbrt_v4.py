"""Property-based tests of the pbrt-v4 and blackbody converters outside their physical domain (issue 7 item 3):
blackbody temperatures <= 0, below 1 K and above 1e7 K, scales up to 1e300 (overflow), light spectra with no
luminance (pbrt-v4 divides by it), negative iso and exposure, singular and projective light and texture CTMs, zero
directions, IORs <= 0. Each clamp must come back as an Approx with a reason and a finite value; inside the domain
the conversions stay exact or within the stated round-trip tolerance.

Calls go through `properties.run` (numpy warnings are errors, values must be finite)."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from properties import close, covers, edges, log_uniform, rotation, quaternions, run
from transpiler.converters.common.numbers import MAX_CONDITION
from transpiler.converters.common.spectrum import T_MAX, T_MIN

FMAX = float(np.finfo(np.float64).max)

# Temperatures across and beyond [T_MIN, T_MAX] = [1, 1e7] K: <= 0, (0, 1), the tested 100 K..1e5 K, above 1e7.
TEMP = st.one_of(st.sampled_from([-1e3, -1.0, 0.0, 1e-300, 0.5, 1.0, 10.0, 100.0, 6504.0, 1e5, 1e7, 1e8, 1e300]),
                 edges(-1e4, 1e9), log_uniform(1e-3, 1e9))
# Scales from 0 to 1e300: B at the peak is 4e-15 at 1 K and 4e20 at 1e7 K, so s / B and s x B overflow.
SCALE = st.one_of(st.sampled_from([0.0, 1.0, 1e-8, 1e300, -1.0]), log_uniform(1e-300, 1e300))


def clamped(t: float) -> float:
    return T_MIN if t <= 0 else min(max(t, T_MIN), T_MAX)


# -- blackbodies -----------------------------------------------------------------------------------

@covers("pbrt_v3.pbrt3_blackbody_to_planck", "pbrt_v3.planck_to_pbrt3_blackbody")
@given(TEMP, SCALE)
def test_pbrt3_blackbody_outside_the_range(t: float, s: float) -> None:
    """pbrt-v3 [T s]: T in [1, 1e7] K exact (round trip 1e-12 relative when nothing overflows); T <= 0 black
    ({"blackbody": 1, "scale": 0}), other T clamped into [1, 1e7], an overflowing scale clamped to the largest
    float: each reported."""
    c = run("pbrt_v3.pbrt3_blackbody_to_planck", [t, s])
    assert c.value["blackbody"] == clamped(t)
    inside = T_MIN <= t <= T_MAX
    if t <= 0:
        assert c.approx and c.value["scale"] == 0.0
    elif not inside:
        assert c.approx and "K" in c.reason
    assert abs(c.value["scale"]) <= FMAX
    if inside and not c.approx:
        back = run("pbrt_v3.planck_to_pbrt3_blackbody", c.value)
        assert back.value[0] == t
        if not back.approx:
            # s / B underflows to a subnormal (or 0) for s below ~1e-290: the round trip keeps 1e-12 relative above
            assert close(back.value[1], s, 1e-12, 1e-280)


@covers("pbrt_v3.planck_to_pbrt3_blackbody")
@given(TEMP, SCALE)
def test_canonical_blackbody_to_pbrt3_outside_the_range(t: float, s: float) -> None:
    """Canonical {T, s} -> pbrt-v3 [T, s B_peak]: T <= 0 written [1, 0] (black); T clamped; s x B clamped to the
    largest float; finite always."""
    r = run("pbrt_v3.planck_to_pbrt3_blackbody", {"blackbody": t, "scale": s})
    assert r.value[0] == clamped(t)
    assert r.approx == (not (T_MIN <= t <= T_MAX) or abs(r.value[1]) == FMAX)
    if t <= 0:
        assert r.value[1] == 0.0


@covers("pbrt_v4.core.pbrt4_blackbody", "pbrt_v4.core.blackbody_to_pbrt4")
@given(TEMP)
def test_pbrt4_blackbody_outside_the_range(t: float) -> None:
    """pbrt-v4 blackbody [T] (peak-normalised): T in [1, 1e7] exact both ways; T <= 0 black (scale 0; pbrt-v4's own
    value is 0 x 1/0), written back as [1] (1 K: 0 over 360-830 nm); other T clamped: reported."""
    c = run("pbrt_v4.core.pbrt4_blackbody", [t])
    assert c.value["blackbody"] == clamped(t)
    assert c.approx == (not T_MIN <= t <= T_MAX)
    back = run("pbrt_v4.core.blackbody_to_pbrt4", c.value)
    assert back.value == [clamped(t)]
    assert back.approx == (t <= 0)
    again = run("pbrt_v4.core.blackbody_to_pbrt4", {"blackbody": t, "scale": 1.0 if t > 0 else 0.0})
    assert again.value == [clamped(t)] and again.approx


@covers("common.spectrum.blackbody_rgb")
@given(TEMP, SCALE)
def test_blackbody_rgb_outside_the_range(t: float, s: float) -> None:
    """common.spectrum.blackbody_rgb, the spectrum reduced to linear sRGB (always reported): finite and >= 0,
    black for T <= 0 or s = 0 (a negative s keeps only its out-of-gamut parts), always reported."""
    rgb = run("common.spectrum.blackbody_rgb", (t, s))
    assert rgb.approx and rgb.value.shape == (3,)
    assert np.all(np.abs(rgb.value) <= FMAX) and np.all(rgb.value >= 0)
    if t <= 0 or s == 0:
        assert np.all(rgb.value == 0.0)
    elif 0 < s < 1e290:  # linear in the scale (no overflow): s x the unit blackbody's RGB, 1e-13 relative
        unit = run("common.spectrum.blackbody_rgb", (t, 1.0)).value
        assert np.all(np.abs(rgb.value - s * unit) <= 1e-13 * s * unit.max() + 1e-300)


# -- light spectra with no luminance, and overflow ---------------------------------------------------

WINDOW = st.tuples(edges(1.0, 2000.0, 1.0, 359.0, 360.0, 830.0, 831.0, 900.0), edges(0.5, 500.0, 0.5, 1.0, 100.0))


@covers("pbrt_v4.core.pbrt4_normalized", "pbrt_v4.core.pbrt4_unnormalized", "pbrt_v4.core.pbrt4_light_scale")
@given(WINDOW, edges(0.0, 1e300, 0.0, 1e-8, 1.0, 1e300), edges(0.0, 1e6, 0.0, 1.0, 1e6))
def test_light_spectrum_without_luminance(window, level: float, scale: float) -> None:
    """A sampled light spectrum over [lo, lo + width] nm: with luminance it is rescaled to luminance `scale`
    (pbrt_v4.core.pbrt4_light_scale gives the scale back, 1e-12 relative, when nothing overflowed); with none over
    360-830 nm (pbrt-v4 divides its scale by 0) it converts black and is written as rgb 0, scale 1: reported."""
    lo, width = window
    v = {"spectrum": [[lo, level], [lo + width, level]]}
    n = run("pbrt_v4.core.pbrt4_normalized", v, scale)
    y = run("pbrt_v4.core.pbrt4_light_scale", v).value
    out = run("pbrt_v4.core.pbrt4_unnormalized", n.value)
    if y == 1.0 and level == 0.0 or not any(p[1] for p in n.value["spectrum"]):
        # no luminance (reported), or scale 0 (or scale / luminance underflowing to 0): black, written as rgb 0
        assert n.approx or scale / y < 1e-300
        assert all(p[1] == 0.0 for p in n.value["spectrum"])
        assert out.approx and out.value == {"rgb": [0.0, 0.0, 0.0]}
        assert run("pbrt_v4.core.pbrt4_light_scale", n.value).value == 1.0
        return
    if not n.approx:
        assert out.value == n.value
        if scale / y * level > 1e-250:  # the rescaled samples stay far from float64's subnormal range
            assert close(run("pbrt_v4.core.pbrt4_light_scale", n.value).value, scale, 1e-12)


@covers("pbrt_v4.core.pbrt4_normalized", "pbrt_v4.core.pbrt4_unnormalized", "pbrt_v4.core.pbrt4_light_scale")
@given(TEMP, edges(0.0, 1e300, 0.0, 1.0, 1e300))
def test_blackbody_light(t: float, scale: float) -> None:
    """A pbrt-v4 blackbody light at any temperature: luminance `scale` back to 1e-12 relative where the blackbody
    has luminance; T <= 0 or a temperature too cold for any visible emission (below ~20 K in float64) is black,
    reported; T outside [1, 1e7] clamped, reported; the written form never makes pbrt-v4 divide by 0."""
    c = run("pbrt_v4.core.pbrt4_blackbody", [t]).value
    n = run("pbrt_v4.core.pbrt4_normalized", c, scale)
    written = run("pbrt_v4.core.pbrt4_unnormalized", n.value)
    ls = run("pbrt_v4.core.pbrt4_light_scale", n.value).value
    if n.value["scale"] == 0.0:  # T <= 0, too cold to have luminance (both reported), or scale 0 (or subnormal)
        assert n.approx or scale < 1e-290
        assert n.approx or t > 0
        assert written.approx and written.value == {"rgb": [0.0, 0.0, 0.0]} and ls == 1.0
        return
    assert written.value == {"native": "blackbody", "value": [clamped(t)]}
    if not n.approx and scale > 0:
        assert close(ls, scale, 1e-12, 1e-290)


@covers("pbrt_v4.core.pbrt4_point_power", "pbrt_v4.core.pbrt4_distant_illuminance", "pbrt_v4.core.pbrt4_uniform_illuminance")
@given(st.tuples(*[edges(0.0, 1e300, 0.0, 1.0, 1e300)] * 3).map(list), edges(0.0, 1e300, 0.0, 1.0, 1e300),
       edges(-1.0, 1e300, -1.0, 0.0, 1.0, 1e300))
def test_light_targets_overflow(rgb, scale: float, target: float) -> None:
    """rgb x scale x P / k_e: exact products; a product beyond the largest float is clamped to it, reported;
    a target <= 0 is not applied (pbrt-v4 `if (phi_v > 0)`)."""
    for name, k_e in (("pbrt_v4.core.pbrt4_point_power", 4 * math.pi), ("pbrt_v4.core.pbrt4_distant_illuminance", 1.0),
                      ("pbrt_v4.core.pbrt4_uniform_illuminance", math.pi)):
        r = run(name, {"rgb": rgb}, scale, target)
        f = target / k_e if target > 0 else 1.0
        want = [c * scale * f for c in rgb]
        if any(math.isinf(w) or math.isinf(c * scale) for w in want for c in rgb):
            # the light's own product, or its product with the target, overflowed: clamped (at that step)
            assert r.approx and all(0 <= got <= FMAX for got in r.value["rgb"])
            continue
        assert not r.approx
        assert all(close(got, w, 1e-15) for got, w in zip(r.value["rgb"], want))


# -- film exposure -----------------------------------------------------------------------------------

@covers("pbrt_v4.core.pbrt4_iso_to_scale", "pbrt_v4.core.scale_to_pbrt4_iso")
@given(edges(-1e6, 1e300, -1.0, -1e-300, 0.0, 100.0, 1e300), edges(-1e300, 1.0, 0.0, -1e300),
       edges(0.0, 1e300, 0.0, 1.0, 1e300, 1e-300))
def test_pbrt4_iso_outside(iso: float, t0: float, t1: float) -> None:
    """iso < 0 clamps to 0 (black) and an overflowing exposure to the largest float, reported; the inverse clamps a
    negative scale to 0 and reports a zero interval; round trip 1e-12 relative otherwise."""
    s = run("pbrt_v4.core.pbrt4_iso_to_scale", iso, t0, t1)
    assert 0.0 <= s.value <= FMAX
    dt = abs(t1 - t0)
    assert s.approx == (iso < 0 or math.isinf(iso / 100.0 * dt))
    if iso < 0:
        assert s.value == 0.0
    neg = run("pbrt_v4.core.scale_to_pbrt4_iso", -abs(iso) - 1.0, t0, t1)
    assert neg.approx and neg.value == 0.0
    back = run("pbrt_v4.core.scale_to_pbrt4_iso", s.value, t0, t1)
    assert 0.0 <= back.value <= FMAX
    if not s.approx and dt > 0 and not back.approx and s.value > 1e-290:
        assert close(back.value, iso, 1e-12)



@covers("pbrt_v4.core.pbrt4_shutter_open", "pbrt_v4.core.shutter_open_to_pbrt4", "pbrt_v4.core.pbrt4_shutter_close",
        "pbrt_v4.core.shutter_close_to_pbrt4")
@given(edges(-1e300, 1e300, 0.0, 0.5, 1.0, -1.0), edges(-1e300, 1e300, 0.0, 0.5, 1.0, -1.0))
def test_pbrt4_shutter_always_opens(t0: float, t1: float) -> None:
    """What is written is a shutter pbrt-v4 accepts (scene.cpp: close - open > 0) or nothing (its default 0..1):
    ordered times exact, equal times None (reported unless both are 0); import keeps a time as it is."""
    assert run("pbrt_v4.core.pbrt4_shutter_open", t0).value == t0 and run("pbrt_v4.core.pbrt4_shutter_close", t1).value == t1
    o = run("pbrt_v4.core.shutter_open_to_pbrt4", t0, t1)
    c = run("pbrt_v4.core.shutter_close_to_pbrt4", t1, t0)
    if t0 == t1:
        assert o.value is None and c.value is None and o.approx == c.approx == (t0 != 0.0)
    else:
        assert not o.approx and not c.approx
        assert (o.value, c.value) == (min(t0, t1), max(t0, t1)) and c.value - o.value > 0


@covers("pbrt_v4.materials.texture_operand_to_pbrt4")
@given(st.one_of(edges(0.0, 1e300, 1.0, 0.5), st.lists(edges(0.0, 1e300, 0.0, 1.0, 2.0), min_size=3, max_size=3)))
def test_pbrt4_texture_operand_is_an_albedo(v) -> None:
    """A spectrum texture operand pbrt-v4 reads as an albedo: components <= 1 pass; a brighter colour becomes a scale
    texture of rgb / m (each <= 1) by the float m, whose product is the colour (1e-15 of its largest component)."""
    value = v if isinstance(v, float) else {"rgb": v}
    r = run("pbrt_v4.materials.texture_operand_to_pbrt4", value)
    rgb = [v] * 3 if isinstance(v, float) else v
    assert not r.approx
    if max(rgb) <= 1.0:
        assert r.value == value
        return
    node = r.value
    assert node.kind == "texture" and node.type == "scale" and node.extra["datatype"] == "spectrum"
    inner, m = node.params["tex"].value["rgb"], node.params["scale"].value
    assert all(0.0 <= c <= 1.0 for c in inner) and max(inner) == 1.0
    assert all(close(c * m, want, 1e-15, 1e-15 * m) for c, want in zip(inner, rgb))  # of the largest component

# -- light positions and texture directions under singular and projective CTMs ----------------------

@st.composite
def singular_affine(draw) -> np.ndarray:
    """R diag(s1, s2, s3) + t with one or all singular values 0, or squeezed to below 1e-12 of the others."""
    r = rotation(draw(quaternions))
    s = np.array([draw(log_uniform(1e-8, 1e8)) for _ in range(3)])
    kind = draw(st.sampled_from(["one", "two", "all", "squeezed"]))
    if kind == "one":
        s[draw(st.integers(0, 2))] = 0.0
    elif kind == "two":
        s[:2] = 0.0
    elif kind == "all":
        s[:] = 0.0
    else:
        s[0] = max(s[1], s[2]) * draw(st.sampled_from([1e-13, 1e-16, 1e-300]))
    m = np.eye(4)
    m[:3, :3] = r @ np.diag(s)
    m[:3, 3] = draw(st.tuples(*[st.floats(-1e8, 1e8)] * 3))
    return m


VEC = st.tuples(*[st.one_of(st.sampled_from([0.0, 1e8, -1e8, 1e-8]), st.floats(-1e8, 1e8))] * 3).map(np.array)


def kept(a: np.ndarray) -> np.ndarray:
    """A x A_c^-1, where A_c is A with its singular values raised to 1e-12 of the largest (invert4_clamped): the part
    of a vector a singular CTM gives back, U diag(min(1, s_i / (1e-12 s_0))) U^T."""
    u, sv, _ = np.linalg.svd(a)
    return (u * np.minimum(1.0, sv / (sv[0] / MAX_CONDITION))) @ u.T


@covers("pbrt_v4.core.position_to_pbrt4", "pbrt_v4.core.pbrt4_point_position")
@given(VEC, singular_affine())
def test_point_light_under_a_singular_ctm(p: np.ndarray, ctm: np.ndarray) -> None:
    """A world position written under a singular CTM: inverted through invert4_clamped (reported), finite; read back
    it lands on the CTM's range (within 1e-3 of the magnitudes: the clamped inverse has condition 1e12)."""
    f = run("pbrt_v4.core.position_to_pbrt4", p, ctm)
    assert f.approx and "singular" in f.reason
    back = run("pbrt_v4.core.pbrt4_point_position", f.value, ctm).value
    a, t = ctm[:3, :3], ctm[:3, 3]
    if not np.abs(a).max() > 0:
        assert np.array_equal(back, t)  # everything maps to the translation
        return
    assert np.abs(back - t - kept(a) @ (p - t)).max() <= 1e-3 * (np.abs(p).max() + np.abs(t).max() + 1.0)


@covers("pbrt_v4.core.pbrt4_point_position", "pbrt_v4.core.position_to_pbrt4")
@given(st.tuples(*[st.integers(-1000, 1000)] * 3).map(np.array), st.tuples(*[st.integers(-10, 10)] * 3))
def test_point_light_under_a_projective_ctm(f: np.ndarray, row) -> None:
    """A projective CTM whose last row sends `from` to w = 0 (infinity; integers, so w is exactly 0): coordinates
    clamped to the largest float, reported; finite both ways."""
    f = f.astype(np.float64)
    m = np.eye(4)
    m[3, :3] = row
    m[3, 3] = -float(np.dot(row, f))  # w = row . f + m33 = 0
    r = run("pbrt_v4.core.pbrt4_point_position", f, m)
    assert r.approx and np.all(np.abs(r.value) <= FMAX)
    run("pbrt_v4.core.position_to_pbrt4", r.value, m)


@covers("pbrt_v4.materials.world_dir_to_pbrt4", "pbrt_v4.materials.pbrt4_dir_to_world")
@given(VEC, singular_affine())
def test_texture_direction_under_a_singular_ctm(d: np.ndarray, ctm: np.ndarray) -> None:
    """directionmix `dir`: a singular texture CTM is inverted through invert4_clamped (reported; it raised
    LinAlgError before), a zero direction becomes pbrt-v4's default (0, 1, 0) (reported); always a unit vector;
    read back (normalize(CTM dir)) it is the part of d the clamped inverse keeps (1e-3 / its length)."""
    local = run("pbrt_v4.materials.world_dir_to_pbrt4", d, ctm)
    assert local.approx
    assert abs(np.linalg.norm(local.value) - 1.0) < 1e-12
    if not np.abs(d).max() > 0:
        assert local.value == [0.0, 1.0, 0.0]
    world = run("pbrt_v4.materials.pbrt4_dir_to_world", local.value, ctm)
    assert abs(np.linalg.norm(world.value) - 1.0) < 1e-12
    a = ctm[:3, :3]
    if np.abs(d).max() > 0 and np.abs(a).max() > 0:
        u = d / np.abs(d).max()
        proj = kept(a) @ (u / np.linalg.norm(u))
        size = float(np.linalg.norm(proj))
        if size > 1e-2:  # round-off of the clamped inverse (condition 1e12), amplified by normalising proj
            assert np.abs(np.array(world.value) - proj / size).max() <= 1e-3 / size


@covers("pbrt_v4.materials.pbrt4_dir_to_world", "pbrt_v4.materials.world_dir_to_pbrt4")
@given(st.one_of(st.just(None), st.builds(lambda q: np.block([[rotation(q), np.zeros((3, 1))],
                                                              [np.zeros((1, 3)), np.ones((1, 1))]]), quaternions)))
def test_zero_texture_direction(ctm) -> None:
    """A zero `dir` (pbrt-v4 would normalise it to NaN): pbrt-v4's default (0, 1, 0) through the CTM, reported."""
    r = run("pbrt_v4.materials.pbrt4_dir_to_world", [0.0, 0.0, 0.0], ctm)
    want = np.array([0.0, 1.0, 0.0]) if ctm is None else ctm[:3, :3] @ np.array([0.0, 1.0, 0.0])
    assert r.approx and np.abs(np.array(r.value) - want).max() <= 1e-12
    w = run("pbrt_v4.materials.world_dir_to_pbrt4", [0.0, 0.0, 0.0], ctm)
    assert w.approx and w.value == [0.0, 1.0, 0.0]


@covers("pbrt_v4.materials.world_dir_to_pbrt4", "pbrt_v4.materials.pbrt4_dir_to_world")
@given(VEC, st.floats(0, 1))
def test_texture_direction_conditioning(d: np.ndarray, k: float) -> None:
    """Below condition 1e12 the inverse is exact (no report) and the round trip holds to 1e-9 x the condition
    number; above it, reported."""
    assume(np.abs(d).max() > 0)
    m = np.diag([1.0, 1.0, 10.0 ** (-14 * k), 1.0])
    cond = 10.0 ** (14 * k)
    local = run("pbrt_v4.materials.world_dir_to_pbrt4", d, m)
    assert local.approx == (cond > MAX_CONDITION * (1 + 1e-9))
    if not local.approx:
        world = run("pbrt_v4.materials.pbrt4_dir_to_world", local.value, m).value
        u = d / np.abs(d).max()
        assert np.abs(np.array(world) - u / np.linalg.norm(u)).max() <= 1e-9 * cond


# -- IORs <= 0 -------------------------------------------------------------------------------------

@covers("pbrt_v4.materials.pbrt4_eta", "pbrt_v4.materials.eta_to_pbrt4")
@given(edges(-1e6, 1e6, 0.0, -0.0, -1e-300, 1e-300, 1.0, 1.0 + 1e-9), edges(-10.0, 10.0, 0.0, 1.0, 1.000277))
def test_ior_not_positive(eta: float, ext: float) -> None:
    """A pbrt-v4 eta <= 0 (pbrt-v4 turns 0 into 1) clamps to 1, reported; positive IORs exact both ways
    (an exterior IOR <= 0 counts as 1)."""
    r = run("pbrt_v4.materials.pbrt4_eta", eta)
    assert r.approx == (eta <= 0) and r.value == (1.0 if eta <= 0 else eta)
    w = run("pbrt_v4.materials.eta_to_pbrt4", eta, ext)
    rel = eta / (ext if ext > 0 else 1.0)
    assert w.approx == (rel <= 0 or math.isinf(rel))
    assert w.value == (1.0 if rel <= 0 else FMAX if math.isinf(rel) else rel)
    s = run("pbrt_v4.materials.pbrt4_eta", {"spectrum": [[300.0, eta], [900.0, eta]]})
    assert s.approx and s.value == (1.0 if eta <= 0 else eta)

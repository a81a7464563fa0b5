"""Property-based tests of the LuxCore sky and sun converters (converters/luxcore/sky.py) and of LuxCore's light
directions (converters/luxcore/values.py), issue 7 item 3: frames and directions under mirrored (determinant -1),
1e8-translated, 1e-8-scaled and determinant-1e-12 transforms (a uniform scale of 1e-4, or one axis squeezed to
1e-12 of the others: condition number 1e12), zero-length directions (LuxCore's default (0, 0, 1), reported),
singular transforms (clamped through _common.invert4_clamped / condition_clamped, reported), and the sky2
gain <-> sky scale calibration, inverse to one ulp.

Every call goes through `properties.run` (numpy warnings are errors, values must be finite)."""
from __future__ import annotations

import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from properties import affine, close, covers, edges, log_uniform, rotation, run
from transpiler import transforms
from transpiler.converters.common.numbers import MAX_CONDITION
from transpiler.converters.luxcore.sky import SKY2_PER_SUNSKY

EPS = 2.0 ** -52  # one ulp of 1, relative

# The four hard cases the issue names, alone and combined with a rotation, next to hypothesis' affine() draws.
_NAMED = [transforms.scale(-1.0, 1.0, 1.0),                      # mirrored: determinant -1
          transforms.translate(1e8, -1e8, 1e8),                   # translated 1e8
          transforms.scale(1e-8, 1e-8, 1e-8),                     # scaled 1e-8 (determinant 1e-24, condition 1)
          transforms.scale(1e-4, 1e-4, 1e-4),                     # determinant 1e-12, condition 1
          transforms.scale(1.0, 1.0, 1e-12),                      # determinant 1e-12, condition 1e12
          transforms.translate(1e8, 0.0, 0.0) @ transforms.scale(-1e-8, 1e-8, 1e-8)]


@st.composite
def _named(draw) -> np.ndarray:
    m = np.array(draw(st.sampled_from(_NAMED)), dtype=np.float64)
    if draw(st.booleans()):
        r = np.eye(4)
        r[:3, :3] = rotation(draw(st.tuples(*[st.floats(-1, 1) for _ in range(4)]).filter(
            lambda q: sum(c * c for c in q) > 1e-2)))
        m = m @ r
    return m


FRAMES = st.one_of(_named(), affine())
VEC = st.tuples(*[st.one_of(st.sampled_from([0.0, 1.0, -1.0, 1e8, -1e8, 1e-8]), st.floats(-1e8, 1e8))] * 3).map(
    np.array)


def cond(m: np.ndarray) -> float:
    return float(np.linalg.cond(np.asarray(m, dtype=np.float64)[:3, :3]))


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    v = v / np.abs(v).max()  # subnormal components: a norm of the raw vector would underflow to 0
    return v / np.linalg.norm(v)


def assert_unit(d) -> None:
    assert len(d) == 3 and abs(np.linalg.norm(d) - 1.0) <= 1e-15


# -- sky and sun frames --------------------------------------------------------------------------------

@covers("luxcore.sky.sky_frame_to_world", "luxcore.sky.world_to_sky_frame")
@given(FRAMES)
def test_sky_frames_round_trip_bitwise(m: np.ndarray) -> None:
    """Domain: any finite 4x4 (mirrored, translated 1e8, scaled 1e-8, determinant 1e-12). LuxCore's Z-up light
    space <-> the canonical Y-up sky frame: T @ Rx(+90) only moves columns and flips one sign, so both round
    trips are bitwise exact and the handedness is kept."""
    w = run("luxcore.sky.sky_frame_to_world", m).value
    assert np.array_equal(w[:, 1], m[:, 2])  # canonical local up (+Y) is LuxCore's local +Z
    assert np.array_equal(w[:, 0], m[:, 0]) and np.array_equal(w[:, 3], m[:, 3])
    assert np.array_equal(run("luxcore.sky.world_to_sky_frame", w).value, m)
    assert np.array_equal(run("luxcore.sky.sky_frame_to_world", run("luxcore.sky.world_to_sky_frame", m).value).value, m)
    assert np.sign(np.linalg.det(w[:3, :3])) == np.sign(np.linalg.det(m[:3, :3]))


def test_sky_frames_reject_structurally_wrong_input() -> None:
    """Not 16 finite values: a one-line ValueError (a structural error, not a clamp)."""
    for bad in ([1.0] * 12, np.full((4, 4), np.nan), "identity"):
        with pytest.raises(ValueError):
            run("luxcore.sky.sky_frame_to_world", bad)
        with pytest.raises(ValueError):
            run("luxcore.sky.world_to_sky_frame", bad)


# -- sun directions ------------------------------------------------------------------------------------

@covers("luxcore.sky.sky_dir_in", "luxcore.sky.sky_dir_out")
@given(VEC, FRAMES)
def test_sky_dir_round_trips(v: np.ndarray, m: np.ndarray) -> None:
    """Domain: any finite dir and transformation. LuxCore dir -> world -> dir, and a world direction -> dir ->
    world: unit vectors, back within 1e-15 x the condition number (measured: at most 2.3 x condition x 2^-52).
    A transformation of condition above 1e12 is inverted through invert4_clamped (reported); a zero dir is
    LuxCore's default (0, 0, 1) (reported, tested below)."""
    if not np.any(v):
        return
    c = max(cond(m), 1.0)
    world = run("luxcore.sky.sky_dir_in", v, m)
    assert_unit(world.value) and not world.approx
    W = run("luxcore.sky.sky_frame_to_world", m).value
    local = run("luxcore.sky.sky_dir_out", world.value, None, W)  # the rule passes (sun_direction, ..., to_world)
    assert_unit(local.value)
    assert local.approx == (c > MAX_CONDITION)
    if local.approx:
        assert "singular or ill-conditioned" in local.reason
        return
    tol = 1e-15 * c
    assert np.abs(np.array(local.value) - unit(v)).max() <= tol
    assert np.abs(np.array(run("luxcore.sky.sky_dir_in", local.value, m).value) - world.value).max() <= tol
    # the other way: v as a world direction, written for the sky's to_world W, read back with W's transformation
    written = run("luxcore.sky.sky_dir_out", v, None, W)
    assert not written.approx
    back = run("luxcore.sky.sky_dir_in", written.value, run("luxcore.sky.world_to_sky_frame", W).value)
    assert np.abs(np.array(back.value) - unit(v)).max() <= tol


@covers("luxcore.sky.sky_dir_in", "luxcore.sky.sky_dir_out")
@given(FRAMES)
def test_zero_sun_direction_is_luxcores_default(m: np.ndarray) -> None:
    """A zero-length dir is LuxCore's default (0, 0, 1) in light space (src/slg/scene/parselights.cpp:
    Property(propName + ".dir")(0.f, 0.f, 1.f)), through the transformation; written, a zero world direction is
    that default dir. Both reported; the value is a unit vector."""
    r = run("luxcore.sky.sky_dir_in", [0.0, 0.0, 0.0], m)
    assert r.approx and "default (0, 0, 1)" in r.reason
    assert np.abs(np.array(r.value) - unit(m[:3, 2])).max() <= 1e-15
    assert run("luxcore.sky.sky_dir_in", [0.0, 0.0, 0.0]).value == [0.0, 0.0, 1.0]
    w = run("luxcore.sky.sky_dir_out", [0.0, 0.0, 0.0], None, run("luxcore.sky.sky_frame_to_world", m).value)
    assert w.approx and w.value == [0.0, 0.0, 1.0] and "default" in w.reason


@covers("luxcore.sky.sky_dir_in", "luxcore.sky.sky_dir_out")
@given(st.sampled_from([0, 1, 2]), log_uniform(1e-8, 1e8), st.booleans())
def test_singular_sky_transformations_are_clamped(axis: int, s: float, mirror: bool) -> None:
    """A transformation with one axis scaled to 0 (determinant 0): a dir along that axis goes through the nearest
    matrix of condition 1e12 (the same axis, reported) instead of LuxCore's NaN; writing for such a to_world
    inverts it through invert4_clamped (reported). Never NaN, never an exception."""
    diag = [s, s, s]
    diag[axis] = 0.0
    if mirror:
        diag[(axis + 1) % 3] = -s
    m = transforms.scale(*diag)
    d = np.zeros(3)
    d[axis] = 2.5
    r = run("luxcore.sky.sky_dir_in", d, m)
    assert r.approx and "singular" in r.reason and np.abs(np.array(r.value) - unit(d)).max() <= 1e-12
    other = np.zeros(3)
    other[(axis + 2) % 3] = 1.0
    fine = run("luxcore.sky.sky_dir_in", other, m)
    assert not fine.approx and fine.value == other.tolist()  # a dir the matrix keeps is not touched
    w = run("luxcore.sky.sky_dir_out", [1.0, 1.0, 1.0], None, run("luxcore.sky.sky_frame_to_world", m).value)
    assert w.approx and "singular" in w.reason
    assert_unit(w.value)
    zero = run("luxcore.sky.sky_dir_in", d, np.diag([0.0, 0.0, 0.0, 1.0]))
    assert zero.approx and zero.value == unit(d).tolist() and "zero" in zero.reason


def test_sky_dir_rejects_structurally_wrong_input() -> None:
    for bad in ([1.0, 2.0], "up", [np.inf, 0.0, 0.0]):
        with pytest.raises(ValueError):
            run("luxcore.sky.sky_dir_in", bad)
        with pytest.raises(ValueError):
            run("luxcore.sky.sky_dir_out", bad, None, np.eye(4))


# -- LuxCore light directions (sharpdistant, distant) ------------------------------------------------------

@covers("luxcore.values.transformed_direction", "luxcore.values.untransformed_direction")
@given(VEC, FRAMES)
def test_light_direction_zero_and_singular(v: np.ndarray, m: np.ndarray) -> None:
    """A zero-length `direction` is LuxCore's default (0, 0, 1) in light space (parselights.cpp:
    Property(propName + ".direction")(Vector(0.f, 0.f, 1.f))), through the transformation, reported; written with
    no transformation, a world direction comes back unchanged (1e-15) and a zero one as (0, 0, 1), reported."""
    zero = run("luxcore.values.transformed_direction", [0.0, 0.0, 0.0], m)
    assert zero.approx and "default (0, 0, 1)" in zero.reason
    assert np.abs(np.array(zero.value) - unit(m[:3, 2])).max() <= 1e-15
    out = run("luxcore.values.untransformed_direction", [0.0, 0.0, 0.0])
    assert out.approx and out.value == [0.0, 0.0, 1.0]
    if np.any(v):
        d = run("luxcore.values.transformed_direction", v, m)
        assert not d.approx and np.abs(np.array(d.value) - unit(m[:3, :3] @ unit(v))).max() <= 1e-15 * max(cond(m), 1)
        w = run("luxcore.values.untransformed_direction", d.value)
        assert not w.approx and np.abs(np.array(w.value) - d.value).max() <= 1e-15
    flat = transforms.scale(1.0, 1.0, 0.0)  # determinant 0: (0, 0, 1) has no image
    s = run("luxcore.values.transformed_direction", [0.0, 0.0, 3.0], flat)
    assert s.approx and "singular" in s.reason and s.value == [0.0, 0.0, 1.0]


@covers("luxcore.values.transformed_direction")
@given(st.tuples(*[edges(-1e308, 1e308, 0.0, 1e308, -1e308, 5e-324)] * 3), log_uniform(1e-300, 1e300))
def test_light_direction_never_overflows(v, s: float) -> None:
    """Components and scales up to the largest float: the direction is found without overflow (the vector and
    the matrix are scaled to a largest entry of 1 first)."""
    r = run("luxcore.values.transformed_direction", list(v), transforms.scale(s, s, s))
    assert_unit(r.value)
    if any(v):
        assert np.abs(np.array(r.value) - unit(v)).max() <= 1e-15


# -- sky2 gain <-> canonical sky scale ---------------------------------------------------------------

GAIN = st.one_of(st.sampled_from([0.0, 1.0, 2.0, 1e-8, 1e8, -1.0, 1e-300, 3.2e303]),
                 log_uniform(1e-300, 3.2e303), edges(-1e6, 1e6, 0.0, 1.0)).filter(
    lambda g: g == 0 or abs(g) >= 1e-300)
SCALE = st.one_of(st.sampled_from([0.0, 1.0, SKY2_PER_SUNSKY, 1.3e-303, sys.float_info.max, -55000.0]),
                  log_uniform(1.3e-303, 1e308), edges(-1e9, 1e9, 0.0)).filter(lambda s: s == 0 or abs(s) >= 1.3e-303)


@covers("luxcore.sky.sky2_gain", "luxcore.sky.sky2_scale")
@given(GAIN, GAIN)
def test_sky2_gain_and_scale_are_inverse(g: float, h: float) -> None:
    """Domain: a finite gain (number or RGB; an RGB is its mean), negative kept, |gain| >= 1e-300 or 0. scale = gain x 55000 exactly as
    computed (one rounding), always reported (the calibration is +-15%); back to the gain within one ulp (2^-52
    relative: two roundings), as RGB."""
    s = run("luxcore.sky.sky2_gain", g)
    assert s.approx and str(round(SKY2_PER_SUNSKY)) in s.reason
    assert s.value == g * SKY2_PER_SUNSKY
    assert run("luxcore.sky.sky2_gain", {"rgb": [g, g, g]}).value == s.value
    back = run("luxcore.sky.sky2_scale", s.value)
    assert back.approx and len(back.value["rgb"]) == 3 and len(set(back.value["rgb"])) == 1
    assert close(back.value["rgb"][0], g, EPS)
    m = run("luxcore.sky.sky2_gain", {"rgb": [g, h, g]})
    assert close(m.value, (2 * g + h) / 3 * SKY2_PER_SUNSKY, 4 * EPS, 1e-300)


@covers("luxcore.sky.sky2_scale", "luxcore.sky.sky2_gain")
@given(SCALE)
def test_sky2_scale_and_gain_are_inverse(s: float) -> None:
    """Domain: a finite scale, |scale| >= 1.3e-303 or 0 (smaller ones give a subnormal gain): gain = scale / 55000
    (RGB), back to the scale within one ulp (2^-52 relative); an RGB scale is its mean."""
    gain = run("luxcore.sky.sky2_scale", s)
    assert gain.value == {"rgb": [s / SKY2_PER_SUNSKY] * 3}
    assert run("luxcore.sky.sky2_scale", {"rgb": [s, s, s]}).value == gain.value
    back = run("luxcore.sky.sky2_gain", gain.value)
    assert close(back.value, s, EPS)


@covers("luxcore.sky.sky2_gain", "luxcore.sky.sky2_scale")
@given(st.one_of(st.sampled_from([3.3e303, 1e305, sys.float_info.max]), log_uniform(3.3e303, 1e308)),
       st.sampled_from([1.0, -1.0]))
def test_sky2_gain_overflow_is_clamped(g: float, sign: float) -> None:
    """A gain whose scale would overflow (above 1.8e308 / 55000 = 3.27e303, RGB components up to the largest
    float) is clamped to the largest finite scale, reported; never inf."""
    for gain in (sign * g, {"rgb": [sign * g] * 3}):
        s = run("luxcore.sky.sky2_gain", gain)
        assert s.approx and "clamped" in s.reason
        assert close(s.value, sign * sys.float_info.max, 2 * EPS)


def test_sky2_textures_are_structural_errors() -> None:
    """A textured gain or scale has no one number: a one-line ValueError."""
    for name in ("luxcore.sky.sky2_gain", "luxcore.sky.sky2_scale"):
        with pytest.raises(ValueError, match="number or an RGB"):
            run(name, {"texture": "t"})


# -- the other clamps of converters/luxcore/values.py -------------------------------------------------------

BIG = st.one_of(st.sampled_from([1e308, sys.float_info.max, 1e200]), log_uniform(1e150, 1e308))


@covers("luxcore.values.gained", "luxcore.values.point_intensity", "luxcore.values.intensity_to_point", "luxcore.values.sigma_times_scale",
        "luxcore.values.mean", "luxcore.values.checker_scale_out")
@given(BIG, BIG, st.sampled_from([1.0, -1.0]))
def test_overflowing_products_are_clamped(c: float, g: float, sign: float) -> None:
    """Colour x gain, 4 pi x intensity, sigma x scale, P x efficiency and doubled checker scales beyond the largest
    float: clamped to it (sign kept), reported, never inf; the mean of such an RGB is finite and exact for a gray."""
    fmax = sys.float_info.max
    rgb = {"rgb": [sign * c, 1.0, c]}
    for r, overflows in ((run("luxcore.values.gained", rgb, g), c * g > fmax),
                         (run("luxcore.values.sigma_times_scale", rgb, g), c * g > fmax),
                         (run("luxcore.values.intensity_to_point", rgb), 4 * np.pi * c > fmax),
                         (run("luxcore.values.point_intensity", rgb, g, g, g), c * g > fmax or g * g > fmax)):
        assert r.approx == overflows and (not overflows or "overflows" in r.reason)
        assert all(abs(x) <= fmax for x in r.value["rgb"])
    assert run("luxcore.values.gained", rgb, g).value["rgb"][0] == (sign * fmax if c * g > fmax else sign * c * g)
    out = run("luxcore.values.checker_scale_out", sign * c, 0.5)
    assert out.approx == (2 * c > fmax) and out.value[0] == (sign * min(2 * c, fmax)) and out.value[1] == 1.0
    m = run("luxcore.values.mean", {"rgb": [sign * c] * 3})
    assert m.value == sign * c and not m.approx
    assert close(run("luxcore.values.mean", [c, c, c / 2]).value, c / 6 * 5, 1e-15)


@covers("luxcore.values.depth_to_bounces")
@given(st.integers(-10**6, -1), st.lists(st.integers(-100, 100), min_size=3, max_size=3))
def test_negative_luxcore_depth_is_zero(total: int, lobes) -> None:
    """A negative path.pathdepth.total is 0, as LuxCore reads it (pathtracer.cpp: Max(0, total)), which still
    samples direct light at the first vertex: one bounce, reported."""
    r = run("luxcore.values.depth_to_bounces", total, *lobes)
    assert r.approx and r.value == 1 and "Max(0" in r.reason


@covers("luxcore.values.depth_to_bounces")
@given(st.integers(2, 200))
def test_luxcore_depth_counts_one_more_than_the_bounces(total: int) -> None:
    """A LuxCore depth limit n >= 2 lets n - 1 bounces through: PathTracer::RenderSample skips direct light
    sampling at the last vertex (measured: total 6 renders Bitterli's box as Mitsuba 3's max_depth 6, 5 bounces).
    The per-lobe defaults (diffuse and glossy 4: PathTracer::GetDefaultProps) bound it when the file sets none."""
    r = run("luxcore.values.depth_to_bounces", total, total, total, total)
    assert r.value == total - 1 and not r.approx
    d = run("luxcore.values.depth_to_bounces", total)
    assert d.value == min(total, 4) - 1 and d.approx == (total > 4)
    if total > 4:
        assert "diffuse 4 (LuxCore's default)" in d.reason
    one = run("luxcore.values.depth_to_bounces", 1, 1, 1, 1)
    assert one.value == 1 and not one.approx
    spec = run("luxcore.values.depth_to_bounces", total + 1, total + 1, total + 1, 2)
    assert spec.value == total and spec.approx == (total > 1) and (not spec.approx or "specular" in spec.reason)


@covers("luxcore.values.ks_to_ior", "luxcore.values.ior_to_ks")
@given(edges(-10.0, 10.0, 0.0, 0.999, 1.0, -1e-300), edges(-1e6, 0.0, 0.0, -1.0))
def test_coating_clamps(ks: float, bad_ior: float) -> None:
    """ks outside [0, 0.999] is clamped into it (IOR 1 to 3998), reported; an IOR <= 0 is clamped to 1 (ks 0),
    reported (((n-1)/(n+1))^2 divided by zero at n = -1)."""
    n = run("luxcore.values.ks_to_ior", ks)
    assert 1.0 <= n.value <= 3998.0 and n.approx == (not 0.0 <= ks <= 0.999)
    f0 = run("luxcore.values.ior_to_ks", bad_ior)
    assert f0.approx and f0.value == 0.0
    with pytest.raises(ValueError):
        run("luxcore.values.ior_to_ks", {"texture": "t"})


@covers("luxcore.values.transformed_point")
@given(VEC)
def test_point_at_infinity_uses_the_affine_part(v: np.ndarray) -> None:
    """A projective light transformation with w = 0 for the point: its affine part, reported; never inf or NaN."""
    m = np.eye(4)
    m[3] = [0.0, 0.0, 0.0, 0.0]
    r = run("luxcore.values.transformed_point", v, m)
    assert r.approx and "infinity" in r.reason and r.value == v.tolist()
    half = np.eye(4)
    half[3, 3] = 2.0
    assert run("luxcore.values.transformed_point", v, half).value == (v / 2).tolist()


@covers("luxcore.values.blackbody", "luxcore.values.blackbody_out", "common.spectrum.blackbody_to_rgb")
@given(st.one_of(edges(-1e6, 0.0, 0.0, -1.0), st.sampled_from([1e-3, 0.5, 1e8, 1e300])), log_uniform(1e-8, 1e308))
def test_blackbody_clamps(t: float, s: float) -> None:
    """T <= 0 emits nothing (scale 0, black RGB), other temperatures outside [1, 1e7] K are clamped into it, a
    scaled RGB beyond the largest float clamped to it: each reported, never a refused file or inf."""
    b = run("luxcore.values.blackbody", t)
    assert b.approx and 1.0 <= b.value["blackbody"] <= 1e7 and b.value["scale"] == (0.0 if t <= 0 else 1.0)
    rgb = run("common.spectrum.blackbody_to_rgb", {"blackbody": t, "scale": s})
    assert rgb.approx and all(0 <= x <= sys.float_info.max for x in rgb.value["rgb"])
    if t <= 0:
        assert rgb.value["rgb"] == [0.0, 0.0, 0.0]


@covers("luxcore.values.haltspp", "luxcore.values.count_to_haltspp")
@given(st.lists(st.integers(0, 2**31), min_size=1, max_size=2))
def test_luxcore_haltspp_is_one_count(v: list) -> None:
    """batch.haltspp: one count (samples per pixel, 0 = no limit) or eye- and light-path counts (filmparse.cpp); the
    canonical sample count is one integer, the eye-path one, approximated only when a light-path limit is lost; it
    is written back as one value."""
    r = run("luxcore.values.haltspp", v)
    assert isinstance(r.value, int) and r.value == v[0]
    assert r.approx == (len(v) == 2 and v[1] != 0)
    assert run("luxcore.values.count_to_haltspp", r.value).value == v[0]


@pytest.mark.parametrize("bad", [[1, 2, 3], [-1], [0.5], []])
def test_luxcore_haltspp_refuses_other_counts(bad: list) -> None:
    with pytest.raises(ValueError):
        run("luxcore.values.haltspp", bad)

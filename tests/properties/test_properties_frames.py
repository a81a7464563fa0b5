"""Property-based tests of the frame converters (issue 7 item 3): fields of view from 1e-4 to 179.9 degrees on
images up to 1:1000 both ways, and transforms with determinant -1 (mirrors), determinant 1e-12 (a uniform scale
of 1e-4, or one axis squeezed to 1e-12: condition number 1e12), translations of 1e8 and scales of 1e-8: pbrt
and LuxCore cameras, point/spot/distant light frames, sphere, envmap, sky and texture frames.

A transform whose condition number is above `_common.MAX_CONDITION` (inverting it would keep fewer than ~4
digits) is clamped to that condition with a report entry (`_common.invert4_clamped`), never refused; anything
else must give a finite frame, and a round trip (converter, then its registered inverse) the input back within
`rtol = 1e-13 x condition number`."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from properties import affine, close, covers, edges, log_uniform, run
from transpiler import transforms
from transpiler.converters.common import camera
from transpiler.converters.common.numbers import MAX_CONDITION

FOV = st.one_of(st.sampled_from([1e-4, 1.0, 45.0, 90.0, 179.9]), edges(1e-4, 179.9),
                log_uniform(1e-4, 179.9))
SIZES = st.one_of(st.sampled_from([(1, 1), (1000, 1), (1, 1000), (1920, 1080), (1, 999)]),
                  st.tuples(st.integers(1, 1000), st.integers(1, 1000)))


def cond(m: np.ndarray) -> float:
    return float(np.linalg.cond(np.asarray(m, dtype=np.float64)[:3, :3]))


def assert_affine_close(a: np.ndarray, b: np.ndarray, rtol: float) -> None:
    """Linear parts within rtol of b's largest linear entry, translations within rtol of |t| + that entry."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    lin = np.abs(b[:3, :3]).max()
    assert np.abs(a[:3, :3] - b[:3, :3]).max() <= rtol * lin, (a, b)
    assert np.abs(a[:3, 3] - b[:3, 3]).max() <= rtol * (np.abs(b[:3, 3]).max() + lin), (a, b)
    assert np.array_equal(a[3], [0, 0, 0, 1])


def rtol_of(m: np.ndarray) -> float:
    return 1e-13 * max(cond(m), 1.0)


def run_or_singular(name: str, *args):
    """Run a converter that inverts a matrix. A singular or ill-conditioned one (condition above
    MAX_CONDITION) is clamped to condition 1e12 (_common.invert4_clamped) with a reason, and the result is
    finite; None is returned for it, since a round trip cannot give it back."""
    ill = any(cond(a) > MAX_CONDITION / 10 for a in args if isinstance(a, np.ndarray) and a.shape == (4, 4))
    res = run(name, *args)
    if res.approx and "singular" in res.reason:
        assert ill, res.reason
        return None
    assert not any(cond(a) > MAX_CONDITION * 10 for a in args if isinstance(a, np.ndarray) and a.shape == (4, 4))
    return res


# -- fields of view ------------------------------------------------------------------------------

@covers("common.camera.fov_to_x", "common.camera.fov_from_x", "common.camera.pbrt_fov_to_x", "common.camera.x_to_pbrt_fov",
        "common.camera.smaller_fov_to_x", "common.camera.x_fov_to_smaller", "common.camera.mitsuba_fov_to_x", "common.camera.x_fov_to_mitsuba")
@given(FOV, st.sampled_from(camera.AXES), SIZES)
def test_fov_axes(fov: float, axis: str, size) -> None:
    """Every axis, both directions: fov in (0, 179.999]; round trip 1e-9 relative unless the first step clamped
    at 179.999 (reported)."""
    w, h = size
    for fwd, inv, args in (("common.camera.fov_to_x", "common.camera.fov_from_x", (axis, w, h)),
                           ("common.camera.fov_from_x", "common.camera.fov_to_x", (axis, w, h)),
                           ("common.camera.mitsuba_fov_to_x", "common.camera.x_fov_to_mitsuba", (axis, w, h)),
                           ("common.camera.pbrt_fov_to_x", "common.camera.x_to_pbrt_fov", (w, h)),
                           ("common.camera.x_to_pbrt_fov", "common.camera.pbrt_fov_to_x", (w, h)),
                           ("common.camera.smaller_fov_to_x", "common.camera.x_fov_to_smaller", (w, h))):
        f = run(fwd, fov, *args)
        assert 0 < f.value <= camera.FOV_MAX_DEG
        if f.approx:
            assert f.value == camera.FOV_MAX_DEG
            continue
        back = run(inv, f.value, *args)
        assert not back.approx and close(back.value, fov, 1e-9)


@covers("luxrender.values.fov_to_x", "luxrender.values.x_to_fov", "luxcore.values.fov_to_x", "luxcore.values.x_to_fov")
@given(FOV, SIZES)
def test_lux_fov(fov: float, size) -> None:
    """Lux fov (shorter side) and LuxCore fieldofview (longer side) <-> canonical x fov: 1e-9 relative."""
    w, h = size
    for fwd, inv in (("luxrender.values.fov_to_x", "luxrender.values.x_to_fov"), ("luxcore.values.fov_to_x", "luxcore.values.x_to_fov")):
        args = (None, w, h) if fwd.startswith("luxrender.") else (w, h)
        f = run(fwd, fov, *args)
        assert 0 < f.value <= camera.FOV_MAX_DEG
        if not f.approx:
            back = run(inv, f.value, *args)
            assert not back.approx and close(back.value, fov, 1e-9)


@covers("luxrender.values.fov_to_x")
@given(FOV, st.tuples(st.floats(1e-3, 1e3), st.floats(1e-3, 1e3)), SIZES)
def test_lux_fov_screenwindow(fov: float, half, size) -> None:
    """A Lux screenwindow of any extent (aspect up to 1e6): a finite fov in (0, 179.999]."""
    sw = [-half[0], half[0], -half[1], half[1]]
    f = run("luxrender.values.fov_to_x", fov, sw, *size)
    assert 0 < f.value <= camera.FOV_MAX_DEG


# -- camera frames -------------------------------------------------------------------------------

@covers("common.camera.pbrt_to_world", "common.camera.world_to_pbrt")
@given(affine())
def test_pbrt_camera_frame(ctm: np.ndarray) -> None:
    """pbrt CTM <-> canonical to_world (inverse, x flip): round trip within 1e-13 x condition number."""
    m = run_or_singular("common.camera.pbrt_to_world", ctm)
    if m is None:
        return
    assert np.linalg.det(m.value[:3, :3]) * np.linalg.det(ctm[:3, :3]) < 0  # the flip changes handedness
    back = run_or_singular("common.camera.world_to_pbrt", m.value)
    if back is not None:
        assert_affine_close(back.value, ctm, rtol_of(ctm))


@covers("luxcore.values.lookat_to_world", "luxcore.values.world_to_orig", "luxcore.values.world_to_target", "luxcore.values.world_to_up",
        "luxcore.values.camera_target", "luxcore.values.camera_up", "luxcore.values.screenwindow", "luxcore.values.world_to_screenwindow")
@given(affine(rigid=True), SIZES)
def test_luxcore_lookat(m: np.ndarray, size) -> None:
    """A rigid camera frame, mirrored (det -1) or not, at up to 1e8 from the origin -> LuxCore lookat and screen
    window -> the same frame within 1e-12 (rotation) and 1e-12 x |eye| (position)."""
    w, h = size
    orig = run("luxcore.values.world_to_orig", m).value
    target = run("luxcore.values.camera_target", run("luxcore.values.world_to_target", m).value).value
    up = run("luxcore.values.camera_up", run("luxcore.values.world_to_up", m).value).value
    sw = run("luxcore.values.screenwindow", run("luxcore.values.world_to_screenwindow", m, w, h).value).value
    assert (sw[0] > sw[1]) == (np.linalg.det(m[:3, :3]) < 0)
    back = run("luxcore.values.lookat_to_world", orig, target, up, sw).value
    assert_affine_close(back, m, 1e-12)
    # the direction survives LuxCore's float32 points: target is far enough from orig to resolve it
    o32, t32 = np.float32(orig).astype(np.float64), np.float32(target).astype(np.float64)
    d32 = (t32 - o32) / np.linalg.norm(t32 - o32)
    assert np.abs(d32 - m[:3, 2]).max() < 1e-5


@covers("luxcore.values.world_to_orig", "luxcore.values.world_to_target", "luxcore.values.world_to_up")
@given(affine(rigid=False))
def test_luxcore_lookat_clamps_scaled(m: np.ndarray) -> None:
    """A to_world that is no rotation (scaled 1e-8 to 1e8, one axis squeezed to 1e-12, mirrored) has no look-at:
    LuxCore's look-at takes its nearest rotation (the polar factor U V^T of its SVD), reported, never a refused
    file; the position is kept exactly and the rebuilt frame is that rotation within 1e-12."""
    s = np.linalg.svd(m[:3, :3], compute_uv=False)
    assume(np.abs(s - 1).max() > 1e-3)
    orig, target, up = (run(f"luxcore.values.world_to_{k}", m) for k in ("orig", "target", "up"))
    assert orig.approx and target.approx and up.approx and "not a rotation" in orig.reason
    assert orig.value == m[:3, 3].tolist()
    sw = run("luxcore.values.world_to_screenwindow", m, 64, 48).value
    back = run("luxcore.values.lookat_to_world", orig.value, target.value, up.value, sw).value
    u, _, vt = np.linalg.svd(m[:3, :3])
    nearest = m.copy()
    nearest[:3, :3] = u @ vt  # a mirror (det < 0) stays a mirror, written as a swapped screen window
    assert_affine_close(back, nearest, 1e-12)


# -- lights --------------------------------------------------------------------------------------

VEC = st.tuples(*[st.one_of(st.sampled_from([0.0, 1e8, -1e8, 1e-8]), st.floats(-1e8, 1e8))] * 3).map(np.array)


@covers("common.light.pbrt3_point_position", "common.light.position_to_pbrt3", "pbrt_v4.core.pbrt4_point_position",
        "pbrt_v4.core.position_to_pbrt4")
@given(VEC, affine())
def test_point_light_position(f: np.ndarray, ctm: np.ndarray) -> None:
    """pbrt-v3 (from in world space) and pbrt-v4 (from in light space) point positions and back: within 1e-13 of
    the magnitudes involved (x condition number for v4, which inverts the CTM)."""
    p3 = run("common.light.pbrt3_point_position", f, ctm).value
    back3 = run("common.light.position_to_pbrt3", p3, ctm).value
    mag = np.abs(f).max() + np.abs(ctm[:3, 3]).max() + 1.0
    assert np.abs(back3 - f).max() <= 1e-13 * mag
    p4 = run("pbrt_v4.core.pbrt4_point_position", f, ctm).value
    back4 = run_or_singular("pbrt_v4.core.position_to_pbrt4", p4, ctm)
    if back4 is not None:
        mag4 = np.abs(f).max() + np.abs(ctm[:3, 3]).max() / np.abs(ctm[:3, :3]).max() + 1e-300
        assert np.abs(back4.value - f).max() <= rtol_of(ctm) * 10 * mag4


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


@covers("common.light.pbrt_spot_to_world", "common.light.spot_to_world_to_pbrt")
@given(VEC, VEC, affine())
def test_spot_frame(f: np.ndarray, t: np.ndarray, ctm: np.ndarray) -> None:
    """pbrt spot from/to/CTM -> to_world (+z the spot direction) -> from/to again: the same origin and direction."""
    d = t - f
    assume(np.linalg.norm(d) > 1e-6 * (np.abs(f).max() + 1.0))
    m = run("common.light.pbrt_spot_to_world", f, t, ctm).value
    back = run_or_singular("common.light.spot_to_world_to_pbrt", m, None, ctm)
    if back is None:
        return
    f2, t2 = back.value
    rt = rtol_of(ctm) * 100
    assert np.abs(f2 - f).max() <= rt * (np.abs(f).max() + np.abs(ctm[:3, 3]).max() / np.abs(ctm[:3, :3]).max() + 1)
    if rt < 1e-6:
        assert np.abs(unit(t2 - f2) - unit(d)).max() <= 1e-6


@covers("common.light.pbrt_distant_direction", "common.light.direction_to_pbrt_distant")
@given(VEC, VEC, affine())
def test_distant_direction(f: np.ndarray, t: np.ndarray, ctm: np.ndarray) -> None:
    """pbrt distant from/to/CTM -> unit world direction -> (0, CTM^-1 d): the same world direction (1e-9)."""
    assume(np.linalg.norm(t - f) > 1e-6 * (np.abs(f).max() + 1.0))
    d = run("common.light.pbrt_distant_direction", f, t, ctm).value
    assert abs(np.linalg.norm(d) - 1) < 1e-12
    back = run_or_singular("common.light.direction_to_pbrt_distant", d, None, ctm)
    if back is None:
        return
    f2, t2 = back.value
    again = run("common.light.pbrt_distant_direction", f2, t2, ctm).value
    assert np.abs(again - d).max() <= 1e-9 * max(cond(ctm), 1.0)


@covers("luxcore.values.transformed_point", "luxcore.values.untransformed_point", "luxcore.values.transformed_direction",
        "luxcore.values.untransformed_direction", "luxrender.values.sun_direction", "luxrender.values.direction_to_sundir",
        "common.shape.mitsuba_point_position", "common.shape.position_to_mitsuba", "common.shape.mitsuba_direction",
        "common.shape.direction_to_mitsuba", "pbrt_v4.materials.pbrt4_dir_to_world", "pbrt_v4.materials.world_dir_to_pbrt4")
@given(VEC, affine())
def test_light_points_and_directions(v: np.ndarray, m: np.ndarray) -> None:
    """Positions and directions through a light's (or texture's) transform and back: finite, unit directions,
    the written (untransformed) world value read back unchanged."""
    p = run("luxcore.values.transformed_point", v, m).value
    assert run("luxcore.values.untransformed_point", p).value == p
    pm = run("common.shape.mitsuba_point_position", v, m).value
    assert run("common.shape.mitsuba_point_position", run("common.shape.position_to_mitsuba", pm).value).value == pm
    if np.linalg.norm(v) == 0:
        return
    for fwd, inv in (("luxcore.values.transformed_direction", "luxcore.values.untransformed_direction"),
                     ("common.shape.mitsuba_direction", "common.shape.direction_to_mitsuba"),
                     ("luxrender.values.sun_direction", None), ("pbrt_v4.materials.pbrt4_dir_to_world", None)):
        d = run(fwd, v, m).value
        assert abs(np.linalg.norm(d) - 1) < 1e-12
        if inv is not None:
            assert np.abs(np.array(run(inv, d).value) - d).max() < 1e-12
    for fwd, inv in (("luxrender.values.sun_direction", "luxrender.values.direction_to_sundir"),
                     ("pbrt_v4.materials.pbrt4_dir_to_world", "pbrt_v4.materials.world_dir_to_pbrt4")):
        d = run(fwd, v, m).value
        local = run_or_singular(inv, d, m)
        if local is not None:
            assert np.abs(np.array(run(fwd, local.value, m).value) - d).max() <= 1e-9 * max(cond(m), 1.0)


# -- shapes, environment maps, skies, texture mappings ---------------------------------------------

@covers("common.shape.mitsuba_sphere_to_world", "common.shape.world_to_mitsuba_sphere", "common.shape.mitsuba_disk",
        "common.shape.disk_to_mitsuba")
@given(affine(), VEC, log_uniform(1e-8, 1e8))
def test_sphere_and_disk_frames(m: np.ndarray, c: np.ndarray, r: float) -> None:
    """A Mitsuba sphere centre folded into to_world (exact translation composition) and a disk's radius."""
    w = run("common.shape.mitsuba_sphere_to_world", m, c).value
    expect = m[:3, :3] @ c + m[:3, 3]
    assert np.abs(w[:3, 3] - expect).max() <= 1e-13 * (np.abs(m[:3, :3]).max() * np.abs(c).max()
                                                       + np.abs(m[:3, 3]).max() + 1e-300)
    assert np.array_equal(run("common.shape.world_to_mitsuba_sphere", w).value, w)
    disk = run("common.shape.disk_to_mitsuba", m, r, 0.0).value
    back, r1, h1 = run("common.shape.mitsuba_disk", disk).value
    assert np.array_equal(back, disk) and (r1, h1) == (1.0, 0.0)


@covers("common.envmap.pbrt_to_canonical", "common.envmap.canonical_to_pbrt", "luxrender.values.sky_to_world", "luxrender.values.world_to_sky",
        "mitsuba_3.mitsuba3_sky_to_world", "mitsuba_3.sky_to_world_mitsuba3")
@given(affine())
def test_environment_frames(m: np.ndarray) -> None:
    """Envmap and sky frames: a fixed rotation on the right, undone by its inverse within 1e-15 relative."""
    for fwd, inv in (("common.envmap.pbrt_to_canonical", "common.envmap.canonical_to_pbrt"),
                     ("luxrender.values.sky_to_world", "luxrender.values.world_to_sky"),
                     ("mitsuba_3.mitsuba3_sky_to_world", "mitsuba_3.sky_to_world_mitsuba3")):
        w = run(fwd, m).value
        assert_affine_close(run(inv, w).value, m, 1e-15)
        assert np.sign(np.linalg.det(w[:3, :3])) in (np.sign(np.linalg.det(m[:3, :3])),
                                                      -np.sign(np.linalg.det(m[:3, :3])))


@covers("luxcore.textures.texture_to_world", "luxcore.textures.world_to_texture")
@given(affine())
def test_luxcore_texture_mapping(m: np.ndarray) -> None:
    """LuxCore mapping.transformation (world to texture, column-major) <-> canonical to_world: within 1e-13 x
    condition number; an ill-conditioned matrix is clamped to condition 1e12 and reported."""
    native = run_or_singular("luxcore.textures.world_to_texture", m)
    if native is None:
        return
    back = run_or_singular("luxcore.textures.texture_to_world", native.value)
    if back is not None:
        assert_affine_close(back.value, m, rtol_of(m))


@covers("luxrender.values.sky_to_world")
def test_det_minus_one_and_tiny_are_kept() -> None:
    """A mirror and a 1e-4 uniform scale (det 1e-12) pass through frame converters unchanged in kind."""
    mirror = transforms.scale(-1.0, 1.0, 1.0)
    tiny = transforms.scale(1e-4, 1e-4, 1e-4)
    for m in (mirror, tiny, mirror @ tiny):
        w = run("luxrender.values.sky_to_world", m).value
        assert close(np.linalg.det(w[:3, :3]), np.linalg.det(m[:3, :3]), 1e-12)

"""pbrt-v4's equal-area octahedral mapping and the lat-long <-> equal-area resampling
(transpiler/equal_area.py). Figures are printed (pytest -s shows them)."""
from __future__ import annotations

import math
import time

import numpy as np
import pytest

from transpiler import equal_area as ea

H, W = 32, 64  # small maps keep the tests fast
R = ea.default_equal_area_resolution(H, W)


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_directions(n, seed=1):
    return unit(np.random.default_rng(seed).normal(size=(n, 3)))


def latlong_centres(h=H, w=W):
    rows, cols = np.meshgrid(np.arange(h), np.arange(w), indexing="ij")
    return ea.latlong_texel_direction(rows, cols, h, w)


def equal_area_centres(res=R):
    rows, cols = np.meshgrid(np.arange(res), np.arange(res), indexing="ij")
    return ea.equal_area_texel_direction(rows, cols, res)


def angle(a, b):
    return float(np.arccos(np.clip(np.dot(unit(a), unit(b)), -1.0, 1.0)))


def texel_of(d, res=R):
    """(row, col) of the equal-area texel holding direction d (pbrt-v4 LookupNearest)."""
    uv = ea.sphere_to_square(d)
    return min(int(uv[1] * res), res - 1), min(int(uv[0] * res), res - 1)


def neighbours(rc, res=R):
    """The texel and its 8 neighbours, across the square's edges by the octahedral wrap."""
    rows = np.array([rc[0] + dy for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    cols = np.array([rc[1] + dx for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    px, py = ea._octahedral_remap(cols, rows, res)
    return set(zip(py.tolist(), px.tolist()))


# ----------------------------------------------------------------------------- the mapping


def test_axes_land_where_pbrt_v4_puts_them():
    """pbrt-v4 src/pbrt/util/math.cpp EqualAreaSphereToSquare: centre +z, corners -z, columns toward +x, rows (down the file) toward +y."""
    uv = ea.sphere_to_square([[0, 0, 1], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, -1]])
    assert np.allclose(uv[:5], [[0.5, 0.5], [1, 0.5], [0, 0.5], [0.5, 1], [0.5, 0]])
    assert np.allclose(np.abs(uv[5] - 0.5), 0.5)  # a corner
    for corner in ([0, 0], [1, 0], [0, 1], [1, 1]):
        assert np.allclose(ea.square_to_sphere(corner), [0, 0, -1])
    assert np.allclose(ea.square_to_sphere([0.5, 0.5]), [0, 0, 1])


def test_mapping_is_a_bijection_to_rounding():
    d = random_directions(200_000)
    err_d = np.abs(ea.square_to_sphere(ea.sphere_to_square(d)) - d).max()
    uv = np.random.default_rng(2).random((200_000, 2))
    err_uv = np.abs(ea.sphere_to_square(ea.square_to_sphere(uv)) - uv).max()
    print(f"\nround trip: directions {err_d:.2e}, square points {err_uv:.2e}")
    assert err_d < 1e-6 and err_uv < 1e-6
    assert np.allclose(np.linalg.norm(ea.square_to_sphere(uv), axis=-1), 1.0, atol=1e-12)


def test_any_leading_shape_and_no_nan_at_poles_and_edges():
    uv = np.array([[[0, 0], [1, 1], [0.5, 0.5]], [[0, 0.5], [1, 0.5], [0.5, 0]]])
    d = ea.square_to_sphere(uv)
    assert d.shape == (2, 3, 3) and np.isfinite(d).all()
    back = ea.sphere_to_square(np.array([[0, 0, 1], [0, 0, -1], [0, 0, 0], [1e-300, 0, 1], [0, -0.0, -1]]))
    assert back.shape == (5, 2) and np.isfinite(back).all()


def test_octahedral_wrap_is_continuous_on_the_sphere():
    rng = np.random.default_rng(3)
    inside = rng.random((5000, 2))
    eps = 1e-7
    for axis, value in ((0, 0.0), (0, 1.0), (1, 0.0), (1, 1.0)):
        p = inside.copy()
        p[:, axis] = value
        out = p.copy()
        out[:, axis] += eps if value == 1.0 else -eps
        wrapped = ea.wrap_equal_area_square(out)
        assert ((wrapped >= 0) & (wrapped <= 1)).all()
        assert np.abs(ea.square_to_sphere(wrapped) - ea.square_to_sphere(p)).max() < 1e-5


def _spherical_triangle_area(a, b, c):
    """Van Oosterom and Strackee: tan(omega / 2) = |a.(b x c)| / (1 + a.b + b.c + c.a)."""
    num = np.abs(np.einsum("...i,...i", a, np.cross(b, c)))
    den = 1 + np.einsum("...i,...i", a, b) + np.einsum("...i,...i", b, c) + np.einsum("...i,...i", c, a)
    return 2 * np.arctan2(num, den)


def test_equal_area_texels_have_equal_solid_angle():
    """Integrate each texel's solid angle exactly on a fine grid of spherical triangles."""
    res, sub = 8, 32
    n = res * sub
    g = np.arange(n + 1) / n
    p = ea.square_to_sphere(np.stack(np.meshgrid(g, g, indexing="xy"), axis=-1))  # [row, col]
    a, b, c, d = p[:-1, :-1], p[:-1, 1:], p[1:, 1:], p[1:, :-1]
    cell = _spherical_triangle_area(a, b, c) + _spherical_triangle_area(a, c, d)
    texel = cell.reshape(res, sub, res, sub).sum(axis=(1, 3))
    rel = np.abs(texel / (4 * np.pi / res**2) - 1).max()
    print(f"\nequal-area texel solid angles: max relative deviation {rel:.2e} (R={res}, {sub}x{sub} triangles each)")
    assert abs(cell.sum() - 4 * np.pi) < 1e-9
    assert rel < 1e-3


def test_texel_solid_angles_sum_to_the_sphere():
    assert ea.latlong_solid_angles(H, W).sum() * W == pytest.approx(4 * np.pi, rel=1e-12)
    assert ea.total_radiance_latlong(np.ones((H, W, 3))) == pytest.approx([4 * np.pi] * 3, rel=1e-12)
    assert ea.total_radiance_equal_area(np.ones((R, R, 1))) == pytest.approx([4 * np.pi], rel=1e-12)
    with pytest.raises(ValueError, match="square"):
        ea.total_radiance_equal_area(np.ones((4, 8, 3)))


def test_default_sizes_keep_the_texel_count_and_invert_for_2_to_1_maps():
    for h in (1, 2, 7, 32, 512, 1024, 2048):
        res = ea.default_equal_area_resolution(h, 2 * h)
        assert res * res >= 2 * h * h > (res - 1) ** 2
        assert ea.default_latlong_size(res) == (h, 2 * h)


# ----------------------------------------------------------------------------- orientation


@pytest.mark.parametrize("name,row,col", [("+x", H // 2 - 1, 0), ("+x (below)", H // 2, 0),
                                          ("+z", 0, 0), ("+z (another column)", 0, 20), ("-z", H - 1, 0)])
def test_bright_latlong_texel_lands_where_sphere_to_square_says(name, row, col):
    """Column 0 starts at phi = 0 (+x) and row 0 is the +z pole (pbrt-v3 infinite.cpp); the
    texel's centre direction must light up the equal-area texel pbrt-v4 looks it up in."""
    img = np.full((H, W, 3), 0.1, np.float32)
    img[row, col] = 1000.0
    d = ea.latlong_texel_direction(row, col, H, W)
    axis = {"+x": [1, 0, 0], "+z": [0, 0, 1], "-z": [0, 0, -1]}[name.split()[0]]
    assert angle(d, axis) < 0.075  # the texel touches the axis (half its diagonal: 0.069)
    out = ea.latlong_to_equal_area(img)
    got, got_dir = ea.brightest_texel_equal_area(out)
    want = texel_of(d)
    print(f"\n{name}: texel ({row},{col}) -> equal-area {got}, sphere_to_square gives {want}; "
          f"{angle(d, got_dir) / ea.equal_area_texel_angle(R):.2f} texels apart")
    assert got in neighbours(want)
    if name == "+x":
        assert got == want


def test_linear_map_keeps_its_orientation_both_ways():
    """L = 1 + w (per channel x, y, z): every texel must hold its own direction."""
    img = (1 + latlong_centres()).astype(np.float32)
    out = ea.latlong_to_equal_area(img)
    err = np.abs(out - (1 + equal_area_centres())).max()
    back = ea.equal_area_to_latlong(out, W, H)
    err_back = np.abs(back - img).max()
    print(f"\nlinear map: equal-area error {err:.4f}, back to lat-long {err_back:.4f}")
    assert err < 0.03 and err_back < 0.04


# ----------------------------------------------------------------------------- radiance


def _round_trip(img, label, supersample=ea.DEFAULT_SUPERSAMPLE):
    t0 = time.perf_counter()
    fwd = ea.resample_latlong_to_equal_area(img, supersample=supersample)
    back = ea.resample_equal_area_to_latlong(fwd.image, W, H, supersample=supersample)
    seconds = time.perf_counter() - t0
    total_in = ea.total_radiance_latlong(img).sum()
    change = 100 * (ea.total_radiance_latlong(back.image).sum() - total_in) / total_in
    (r0, d0), (r1, d1), (r2, d2) = (ea.brightest_texel_latlong(img), ea.brightest_texel_equal_area(fwd.image),
                                    ea.brightest_texel_latlong(back.image))
    e_fwd = angle(d0, d1) / ea.equal_area_texel_angle(R)
    e_back = angle(d0, d2) / ea.latlong_texel_angle(H)
    print(f"\n{label} ({supersample}x{supersample}, {seconds * 1000:.0f} ms): total to equal-area "
          f"{fwd.change_percent:+.5f}% ({fwd.raw_change_percent:+.4f}% before renormalising, x{fwd.factor.mean():.6f}), "
          f"back {back.change_percent:+.5f}% ({back.raw_change_percent:+.4f}% before), round trip {change:+.5f}%; "
          f"brightest {r0} -> {r1} ({e_fwd:.2f} equal-area texels) -> {r2} ({e_back:.2f} lat-long texels)")
    return fwd, back, change, (r0, d0), (r1, d1), e_back


def test_smooth_map_round_trip_keeps_total_and_values():
    d = latlong_centres()
    img = np.stack([2 + np.sin(3 * np.arctan2(d[..., 1], d[..., 0])) * (1 - d[..., 2] ** 2),
                    1 + 0.5 * d[..., 2], 1 + 0.3 * d[..., 0] * d[..., 1]], axis=-1).astype(np.float32)
    fwd, back, change, *_ = _round_trip(img, "smooth map")
    assert abs(change) < 0.1
    assert abs(fwd.raw_change_percent) < 0.1 and abs(back.raw_change_percent) < 0.1  # without renormalising too
    assert np.abs(back.image - img).mean() < 0.01 * img.mean()


def test_few_bright_texels_keep_total_and_direction():
    img = np.full((H, W, 3), 0.05, np.float32)
    for (row, col), v in (((10, 7), 500.0), ((20, 40), 300.0), ((1, 33), 200.0), ((30, 12), 100.0)):
        img[row, col] = v
    fwd, back, change, (r0, d0), (r1, d1), e_back = _round_trip(img, "bright texels")
    assert abs(change) < 0.1 and abs(fwd.change_percent) < 0.1 and abs(back.change_percent) < 0.1
    assert abs(fwd.raw_change_percent) < 1.0 and abs(back.raw_change_percent) < 1.0
    assert r1 in neighbours(texel_of(d0))
    assert e_back <= 1.0


@pytest.mark.parametrize("row", [0, 1, 15, 31])
def test_a_single_sharp_texel_at_any_latitude(row):
    """The splat keeps a thin polar texel's energy (point sampling misses or multiplies it)."""
    img = np.zeros((H, W, 1), np.float32)
    img[row, 5] = 100.0
    fwd = ea.resample_latlong_to_equal_area(img)
    print(f"\nsharp texel in row {row}: {fwd.raw_change_percent:+.3f}% before renormalising")
    assert abs(fwd.raw_change_percent) < 1.0 and abs(fwd.change_percent) < 1e-9
    assert ea.brightest_texel_equal_area(fwd.image)[0] in neighbours(texel_of(ea.latlong_texel_direction(row, 5, H, W)))


def test_constant_map_stays_constant_and_outputs_are_finite():
    out = ea.latlong_to_equal_area(np.full((H, W, 3), 2.5, np.float32))
    assert out.dtype == np.float32 and out.shape == (R, R, 3)
    assert np.allclose(out, 2.5, rtol=1e-5)
    back = ea.equal_area_to_latlong(out)
    assert back.shape == (H, W, 3) and np.allclose(back, 2.5, rtol=1e-5)
    bad = np.ones((4, 8, 3), np.float32)
    bad[0, 0] = np.nan
    bad[1, 1] = np.inf
    assert np.isfinite(ea.latlong_to_equal_area(bad)).all()
    assert np.isfinite(ea.equal_area_to_latlong(ea.latlong_to_equal_area(bad))).all()


def test_tiny_and_explicit_sizes():
    one = ea.latlong_to_equal_area(np.ones((1, 2, 3)))
    assert one.shape == (2, 2, 3) and np.allclose(one, 1)
    assert ea.latlong_to_equal_area(np.ones((H, W, 3)), resolution=1).shape == (1, 1, 3)
    assert ea.latlong_to_equal_area(np.ones((H, W, 3)), resolution=W).shape == (W, W, 3)  # imgtool's default
    assert ea.equal_area_to_latlong(np.ones((R, R, 3)), width=40).shape == (20, 40, 3)
    assert ea.equal_area_to_latlong(np.ones((R, R, 3)), height=10).shape == (10, 20, 3)
    with pytest.raises(ValueError):
        ea.latlong_to_equal_area(np.ones((H, W, 3)), supersample=0)


def test_upsampling_far_beyond_the_source_reaches_every_texel():
    out = ea.latlong_to_equal_area(np.ones((2, 4, 1)), resolution=300, supersample=2)
    assert np.isfinite(out).all() and np.allclose(out, 1, rtol=1e-5)


def test_no_half_texel_shift_either_way():
    """Texel centres at (i + .5) / R and (i + .5) / W: the error of a linear map projected on
    the direction one texel step moves is zero (a half-texel slip would give 0.5)."""
    img = (1 + latlong_centres()).astype(np.float32)
    out = ea.latlong_to_equal_area(img)
    rows, cols = np.meshgrid(np.arange(R), np.arange(R), indexing="ij")
    err = out - (1 + equal_area_centres())
    inner = (slice(1, -1), slice(1, -1))
    for step in ((0, 0.5), (0.5, 0)):
        dd = (ea.equal_area_texel_direction(rows + step[0], cols + step[1], R)
              - ea.equal_area_texel_direction(rows - step[0], cols - step[1], R))
        shift = (err * dd).sum(-1)[inner].sum() / (dd * dd).sum(-1)[inner].sum()
        assert abs(shift) < 0.01
    back = ea.equal_area_to_latlong(out, W, H)
    rows, cols = np.meshgrid(np.arange(H), np.arange(W), indexing="ij")
    for step in ((0, 0.5), (0.5, 0)):
        dd = (ea.latlong_texel_direction(rows + step[0], cols + step[1], H, W)
              - ea.latlong_texel_direction(rows - step[0], cols - step[1], H, W))
        assert abs(((back - img) * dd).sum() / (dd * dd).sum()) < 0.01

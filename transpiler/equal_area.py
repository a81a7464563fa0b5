"""pbrt-v4's equal-area octahedral environment maps, and resampling between them
and lat-long (equirectangular) maps.

Directions here are always in *pbrt light space* (z up). The two image layouts:

lat-long (pbrt-v3 `infinite`, mmp/pbrt-v3 src/lights/infinite.cpp, `InfiniteAreaLight::Le`):
    (u, v) = (phi / 2pi, theta / pi), phi = atan2(w.y, w.x) wrapped into [0, 2pi),
    theta = acos(w.z); w = (sin theta cos phi, sin theta sin phi, cos theta). Column
    u * W, row v * H counted from the top of the file (no flip on reading), so row 0 is
    the +z pole and column 0 starts at phi = 0 (+x), phi increasing toward +y. The
    lookup is bilinear with texel centres at ((i + .5) / W, (j + .5) / H)
    (src/core/mipmap.h `MIPMap::triangle`, `s = st[0] * uSize - 0.5`). This is also the
    input convention of pbrt-v4's `imgtool makeequiarea` (src/pbrt/cmd/imgtool.cpp:
    `SphericalPhi`/`SphericalTheta` of the direction, `Bilerp` with WrapMode Repeat in
    u and Clamp in v). The canonical envmap image is this same image; only the frame
    differs (docs/canonical.md: the canonical to_world = L_pbrt @ R).

equal-area (pbrt-v4 `infinite`, src/pbrt/lights.h `ImageInfiniteLight::Le`):
    uv = EqualAreaSphereToSquare(w_light) (Clarberg's octahedral mapping,
    src/pbrt/util/math.cpp), looked up nearest-texel with `Point2i(p.x * res.x,
    p.y * res.y)` (src/pbrt/util/image.h `LookupNearestChannel`) in a row-major image
    (`PixelOffset = y * width + x`), so u picks the column, v the row counted from the
    top of the file, and texel (col i, row j) covers [i, i+1]/R x [j, j+1]/R with its
    centre at ((i + .5) / R, (j + .5) / R) (imgtool makeequiarea writes pixel (u, v)
    from `pSquare((u + 0.5f) / resolution, (v + 0.5f) / resolution)`). The image centre
    is +z, the four corners are -z, +x is the middle of the right edge (u = 1) and +y
    the middle of the bottom edge (v = 1). Every texel subtends 4pi / R^2 sr.

pbrt-v3 and pbrt-v4 therefore use the same light transform for the same scene: a
lat-long map converted here is what `imgtool makeequiarea` would produce
(checked by rendering that pair against Mitsuba 3: docs/canonical.md section 9,
tests/formats/mitsuba-3/test_mitsuba3_render.py::test_an_envmap_through_pbrt_v4_equal_area_renders_the_same_in_mitsuba3).

Differences from pbrt's code, on purpose:
- sphere_to_square uses the exact arctangent where pbrt-v4 uses a 6th-degree
  minimax polynomial; the two differ by at most 4e-6 in phi * 2 / pi (the
  polynomial's constant term), 2e-6 in uv, far below a texel, and the exact form
  makes the round trip exact to rounding.
- 1 - |z| is computed as (x^2 + y^2) / (1 + |z|), which keeps precision at the poles.
- The integer octahedral wrap mirrors pixel -1 onto pixel 0 (pbrt-v4's
  `RemapPixelCoords` maps it onto pixel 1: `p[0] = -p[0]`); pbrt only ever looks up
  in-range texels for an infinite light, so this only affects our bilinear reads.

Resampling (figures from tests/converters/test_equal_area.py, 64x32 maps, 4x4 supersampling):
- lat-long -> equal-area is a normalised splat: each source texel is cut into pieces
  of equal solid angle, each spread bilinearly over the output texels around it,
  each output texel the mean of what reached it. Point-sampling the source instead
  (what imgtool does, through a Gaussian) misses or multiplies the thin polar texels:
  a single bright texel in a polar row moved the total by -12% to +43% at 4x4 samples;
  the splat keeps it within 0.5% and a constant map exactly constant.
- equal-area -> lat-long is a gather: s x s samples per output texel, uniform in solid
  angle, each a bilinear read of the (uniformly parameterised) square map.
Both then rescale each channel so that the total radiance (the integral of L over the
sphere, texel values times solid angles) equals the source's exactly; `Resampled`
returns the factor and the change before it (below 0.02% for smooth maps).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "DEFAULT_SUPERSAMPLE",
    "Resampled",
    "square_to_sphere",
    "sphere_to_square",
    "wrap_equal_area_square",
    "latlong_to_direction",
    "direction_to_latlong",
    "default_equal_area_resolution",
    "default_latlong_size",
    "latlong_to_equal_area",
    "equal_area_to_latlong",
    "resample_latlong_to_equal_area",
    "resample_equal_area_to_latlong",
    "latlong_solid_angles",
    "total_radiance_latlong",
    "total_radiance_equal_area",
    "latlong_texel_direction",
    "equal_area_texel_direction",
    "brightest_texel_latlong",
    "brightest_texel_equal_area",
    "latlong_texel_angle",
    "equal_area_texel_angle",
]

DEFAULT_SUPERSAMPLE = 4
"""s = 4: lat-long -> equal-area cuts source texels into pieces at most 1/4 of an output
texel wide (so every output texel gathers about 16 or more); equal-area -> lat-long takes
4 x 4 samples per output texel. A sharp texel then keeps its energy within 0.5% before
renormalising (0.12% at s = 8), a smooth map within 0.01%; a 2048x1024 map takes ~25 s."""

_CHUNK = 1 << 19  # samples evaluated per numpy block (bounds memory at ~100 MB)


# --------------------------------------------------------------------------- mappings


def square_to_sphere(uv: ArrayLike) -> np.ndarray:
    """pbrt-v4 `EqualAreaSquareToSphere` (src/pbrt/util/math.cpp): points of [0,1]^2
    (..., 2) to unit directions (..., 3), z up, +z at the centre, -z at the corners.

    Values outside [0, 1] are clamped; use wrap_equal_area_square first to wrap them."""
    uv = np.asarray(uv, dtype=np.float64)
    if uv.shape[-1:] != (2,):
        raise ValueError(f"square_to_sphere expects (..., 2) points, got shape {uv.shape}")
    u = 2.0 * np.clip(uv[..., 0], 0.0, 1.0) - 1.0
    v = 2.0 * np.clip(uv[..., 1], 0.0, 1.0) - 1.0
    au, av = np.abs(u), np.abs(v)
    signed = 1.0 - (au + av)  # > 0: northern hemisphere (inside the diamond)
    r = 1.0 - np.abs(signed)  # distance from the nearest pole, in [0, 1]
    safe_r = np.where(r > 0.0, r, 1.0)
    phi = np.where(r > 0.0, (av - au) / safe_r + 1.0, 1.0) * (math.pi / 4.0)
    z = np.copysign(1.0 - r * r, signed)
    s = r * np.sqrt(np.maximum(2.0 - r * r, 0.0))
    x = np.copysign(np.cos(phi), u) * s
    y = np.copysign(np.sin(phi), v) * s
    return np.stack([x, y, z], axis=-1)


def sphere_to_square(d: ArrayLike) -> np.ndarray:
    """pbrt-v4 `EqualAreaSphereToSquare` (src/pbrt/util/math.cpp): directions (..., 3)
    (normalised here; a zero vector counts as +z) to points of [0,1]^2 (..., 2).

    The exact inverse of square_to_sphere (pbrt approximates the arctangent by a
    polynomial; the difference is at most 2e-6 in uv)."""
    d = np.asarray(d, dtype=np.float64)
    if d.shape[-1:] != (3,):
        raise ValueError(f"sphere_to_square expects (..., 3) directions, got shape {d.shape}")
    n = np.sqrt(np.sum(d * d, axis=-1))
    ok = np.isfinite(n) & (n > 0.0)
    safe_n = np.where(ok, n, 1.0)
    x = np.where(ok, d[..., 0] / safe_n, 0.0)
    y = np.where(ok, d[..., 1] / safe_n, 0.0)
    z = np.where(ok, d[..., 2] / safe_n, 1.0)
    return np.stack(_unit_to_square(x, y, z), axis=-1)


def _unit_to_square(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """sphere_to_square for components of unit vectors, as (u, v)."""
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    r = np.sqrt((ax * ax + ay * ay) / (1.0 + np.minimum(az, 1.0)))  # sqrt(1 - |z|), stable at the poles
    a, b = np.maximum(ax, ay), np.minimum(ax, ay)
    t = np.where(a > 0.0, b / np.where(a > 0.0, a, 1.0), 0.0)
    phi = np.arctan(t) * (2.0 / math.pi)
    phi = np.where(ax < ay, 1.0 - phi, phi)
    v = phi * r
    u = r - v
    south = z < 0.0
    u, v = np.where(south, 1.0 - v, u), np.where(south, 1.0 - u, v)
    u = np.copysign(u, x)
    v = np.copysign(v, y)
    return 0.5 * (u + 1.0), 0.5 * (v + 1.0)


def wrap_equal_area_square(uv: ArrayLike) -> np.ndarray:
    """pbrt-v4 `WrapEqualAreaSquare` (src/pbrt/util/math.cpp): fold points up to one
    square outside [0,1]^2 back in by the octahedron's symmetry (mirror across the
    crossed edge, and across the middle line parallel to it)."""
    uv = np.array(uv, dtype=np.float64, copy=True)
    u, v = uv[..., 0], uv[..., 1]
    lo, hi = u < 0.0, u > 1.0
    u[:] = np.where(lo, -u, np.where(hi, 2.0 - u, u))
    v[:] = np.where(lo | hi, 1.0 - v, v)
    lo, hi = v < 0.0, v > 1.0
    u[:] = np.where(lo | hi, 1.0 - u, u)
    v[:] = np.where(lo, -v, np.where(hi, 2.0 - v, v))
    return uv


def latlong_to_direction(uv: ArrayLike) -> np.ndarray:
    """pbrt-v3 lat-long (u, v) (..., 2) to light-space directions (..., 3):
    phi = 2pi u, theta = pi v, w = (sin theta cos phi, sin theta sin phi, cos theta)."""
    uv = np.asarray(uv, dtype=np.float64)
    phi = 2.0 * math.pi * uv[..., 0]
    theta = math.pi * np.clip(uv[..., 1], 0.0, 1.0)
    st = np.sin(theta)
    return np.stack([st * np.cos(phi), st * np.sin(phi), np.cos(theta)], axis=-1)


def direction_to_latlong(d: ArrayLike) -> np.ndarray:
    """Light-space directions (..., 3) to pbrt-v3 lat-long (u, v) in [0,1]^2
    (pbrt-v3 `SphericalPhi` / `SphericalTheta`: u = atan2(y, x) / 2pi wrapped, v = acos(z) / pi)."""
    d = np.asarray(d, dtype=np.float64)
    n = np.sqrt(np.sum(d * d, axis=-1))
    safe_n = np.where(n > 0.0, n, 1.0)
    phi = np.arctan2(d[..., 1], d[..., 0])
    phi = np.where(phi < 0.0, phi + 2.0 * math.pi, phi)
    z = np.where(n > 0.0, d[..., 2] / safe_n, 1.0)
    theta = np.arccos(np.clip(z, -1.0, 1.0))
    return np.stack([phi / (2.0 * math.pi), theta / math.pi], axis=-1)


# --------------------------------------------------------------------------- sizes


def default_equal_area_resolution(height: int, width: int) -> int:
    """The smallest R with R^2 >= H * W: the same texel count as the lat-long map.

    Why not imgtool's default (R = W, twice the texels)? At the same count an
    equal-area texel subtends 4pi / (HW) sr, 2/pi of a lat-long texel at the equator,
    so no direction is sampled more coarsely than the source's equator; only the
    lat-long map's oversampled polar rows lose detail. It keeps file sizes equal.
    Pass resolution=W to get imgtool's choice."""
    return max(1, math.isqrt(max(int(height) * int(width) - 1, 0)) + 1)


def default_latlong_size(resolution: int) -> tuple[int, int]:
    """(height, width) = (floor(R / sqrt 2), 2 H): a 2:1 map with about R^2 texels; the
    exact inverse of default_equal_area_resolution for 2:1 maps."""
    h = max(1, int(math.floor(int(resolution) / math.sqrt(2.0) + 1e-9)))
    return h, 2 * h


# --------------------------------------------------------------------------- lookups


def _clean(img: ArrayLike, what: str) -> np.ndarray:
    a = np.asarray(img)
    if a.ndim == 2:
        a = a[:, :, None]
    if a.ndim != 3 or a.shape[0] < 1 or a.shape[1] < 1:
        raise ValueError(f"{what} must be an (H, W, C) image, got shape {a.shape}")
    a = a.astype(np.float64)
    return np.nan_to_num(a, nan=0.0, posinf=0.0, neginf=0.0)


def _bilerp_weights(n_x: int, n_y: int, u: np.ndarray, v: np.ndarray):
    """Texel (x0, y0) below (u, v) and the bilinear fractions, texel centres at (i + .5) / n."""
    x = u * n_x - 0.5
    y = v * n_y - 0.5
    x0 = np.floor(x)
    y0 = np.floor(y)
    return x0.astype(np.int64), y0.astype(np.int64), (x - x0)[..., None], (y - y0)[..., None]


def _bilerp(at, x0: np.ndarray, y0: np.ndarray, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """Bilinear blend of the four texels at(x, y) around (x0 + dx, y0 + dy)."""
    return ((1.0 - dy) * ((1.0 - dx) * at(x0, y0) + dx * at(x0 + 1, y0))
            + dy * ((1.0 - dx) * at(x0, y0 + 1) + dx * at(x0 + 1, y0 + 1)))


def _bilerp_latlong(img: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Bilinear read of a lat-long map at (u, v); texel centres at (i + .5) / W; wrap in u,
    clamp in v (imgtool makeequiarea's WrapMode2D(Repeat, Clamp))."""
    h, w, c = img.shape
    flat = img.reshape(-1, c)
    x0, y0, dx, dy = _bilerp_weights(w, h, u, v)
    return _bilerp(lambda px, py: flat[np.clip(py, 0, h - 1) * w + np.mod(px, w)], x0, y0, dx, dy)


def _octahedral_remap(px: np.ndarray, py: np.ndarray, res: int) -> tuple[np.ndarray, np.ndarray]:
    """Integer texel indices up to one texel outside the square, folded back by the
    octahedral wrap (pbrt-v4 src/pbrt/util/image.h `RemapPixelCoords`, OctahedralSphere;
    here pixel -1 mirrors onto pixel 0, the texel its footprint mirrors onto)."""
    outside = (px < 0) | (px >= res) | (py < 0) | (py >= res)
    if not outside.any():
        return px, py
    px, py = px.copy(), py.copy()
    px[outside], py[outside] = _octahedral_fold(px[outside], py[outside], res)
    return px, py


def _octahedral_fold(px: np.ndarray, py: np.ndarray, res: int) -> tuple[np.ndarray, np.ndarray]:
    """The fold itself, for indices known to lie outside the square."""
    lo, hi = px < 0, px >= res
    px = np.where(lo, -1 - px, np.where(hi, 2 * res - 1 - px, px))
    py = np.where(lo | hi, res - 1 - py, py)
    lo, hi = py < 0, py >= res
    py = np.where(lo, -1 - py, np.where(hi, 2 * res - 1 - py, py))
    px = np.where(lo | hi, res - 1 - px, px)
    return np.clip(px, 0, res - 1), np.clip(py, 0, res - 1)


def _bilerp_equal_area(img: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Bilinear read of a square equal-area map at (u, v), texel centres at (i + .5) / R,
    neighbours across an edge found by the octahedral wrap."""
    res, _, c = img.shape
    flat = img.reshape(-1, c)

    def at(px, py):
        qx, qy = _octahedral_remap(px, py, res)
        return flat[qy * res + qx]

    return _bilerp(at, *_bilerp_weights(res, res, u, v))


# --------------------------------------------------------------------------- totals


def latlong_solid_angles(height: int, width: int) -> np.ndarray:
    """Solid angle of each row's texels, (H,): (2pi / W)(cos theta0 - cos theta1)."""
    edges = np.cos(np.pi * np.arange(height + 1, dtype=np.float64) / height)
    return (2.0 * np.pi / width) * (edges[:-1] - edges[1:])


def total_radiance_latlong(img: ArrayLike) -> np.ndarray:
    """Integral of L over the sphere per channel, (C,): sum of texel x solid angle."""
    a = _clean(img, "lat-long map")
    return np.einsum("h,hwc->c", latlong_solid_angles(a.shape[0], a.shape[1]), a)


def total_radiance_equal_area(img: ArrayLike) -> np.ndarray:
    """Integral of L over the sphere per channel, (C,): every texel subtends 4pi / R^2."""
    a = _clean(img, "equal-area map")
    _square(a)
    return a.sum(axis=(0, 1)) * (4.0 * np.pi / (a.shape[0] * a.shape[1]))


def _square(a: np.ndarray) -> None:
    if a.shape[0] != a.shape[1]:
        raise ValueError(f"an equal-area map is square; got {a.shape[1]}x{a.shape[0]} "
                         "(pbrt-v4: 'unlikely this is an equal area environment map')")


# --------------------------------------------------------------------------- texels


def latlong_texel_direction(row: ArrayLike, col: ArrayLike, height: int, width: int) -> np.ndarray:
    """Light-space direction of a lat-long texel's centre."""
    uv = np.stack([(np.asarray(col, dtype=np.float64) + 0.5) / width,
                   (np.asarray(row, dtype=np.float64) + 0.5) / height], axis=-1)
    return latlong_to_direction(uv)


def equal_area_texel_direction(row: ArrayLike, col: ArrayLike, resolution: int) -> np.ndarray:
    """Light-space direction of an equal-area texel's centre (u = column, v = row)."""
    uv = np.stack([(np.asarray(col, dtype=np.float64) + 0.5) / resolution,
                   (np.asarray(row, dtype=np.float64) + 0.5) / resolution], axis=-1)
    return square_to_sphere(uv)


def latlong_texel_angle(height: int) -> float:
    """A lat-long texel's angular height, pi / H (its width is that times sin theta x 2)."""
    return math.pi / height


def equal_area_texel_angle(resolution: int) -> float:
    """The angular size of an equal-area texel, sqrt(4pi) / R (square root of its solid angle)."""
    return math.sqrt(4.0 * math.pi) / resolution


def _brightest(a: np.ndarray) -> tuple[int, int]:
    lum = a.mean(axis=2)
    row, col = np.unravel_index(int(np.argmax(lum)), lum.shape)
    return int(row), int(col)


def brightest_texel_latlong(img: ArrayLike) -> tuple[tuple[int, int], np.ndarray]:
    """(row, col) of the texel with the largest channel mean, and its centre's light-space direction."""
    a = _clean(img, "lat-long map")
    row, col = _brightest(a)
    return (row, col), latlong_texel_direction(row, col, a.shape[0], a.shape[1])


def brightest_texel_equal_area(img: ArrayLike) -> tuple[tuple[int, int], np.ndarray]:
    """(row, col) of the texel with the largest channel mean, and its centre's light-space direction."""
    a = _clean(img, "equal-area map")
    _square(a)
    row, col = _brightest(a)
    return (row, col), equal_area_texel_direction(row, col, a.shape[0])


# --------------------------------------------------------------------------- resampling


@dataclass(frozen=True)
class Resampled:
    """A resampled map and what happened to its total radiance.

    image: float32 (H, W, C). total_in / total_raw / total_out: per-channel integral of
    L over the sphere of the source, of the resampled map before renormalising, and of
    the result. factor: the per-channel renormalisation applied (1 when not renormalised)."""

    image: np.ndarray
    supersample: int
    total_in: np.ndarray
    total_raw: np.ndarray
    total_out: np.ndarray
    factor: np.ndarray

    @staticmethod
    def _pct(a: np.ndarray, b: np.ndarray) -> float:
        ref = float(np.sum(a))
        return 0.0 if ref == 0.0 else 100.0 * (float(np.sum(b)) - ref) / abs(ref)

    @property
    def raw_change_percent(self) -> float:
        """Change of the total (summed over channels) before renormalising, in percent."""
        return self._pct(self.total_in, self.total_raw)

    @property
    def change_percent(self) -> float:
        """Change of the total (summed over channels) of the result, in percent."""
        return self._pct(self.total_in, self.total_out)


def _supersample(s: int) -> int:
    if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 1:
        raise ValueError(f"supersample must be a positive integer, not {s!r}")
    return int(s)


def _renormalise(out: np.ndarray, total_in: np.ndarray, total_raw: np.ndarray, enabled: bool) -> np.ndarray:
    factor = np.ones_like(total_in)
    if enabled:
        ok = (np.abs(total_raw) > 1e-300) & (total_in * total_raw > 0.0)
        factor = np.where(ok, total_in / np.where(ok, total_raw, 1.0), 1.0)
        out *= factor
    return factor


_MAX_SPLIT = 64  # pieces per source texel side at most (a huge upsampling falls back on bilinear reads)


def _splits(h: int, w: int, res: int, s: int) -> tuple[int, np.ndarray]:
    """How finely each lat-long texel is cut for the splat: k_z pieces in z (one count for
    all rows) and k_phi[j] pieces in phi per row, so that no piece is wider, in angle, than
    1/s of an output texel (sqrt(4pi) / R): every output texel then receives about s x s
    or more pieces. Polar rows, whose texels are thin wedges, need no cut in phi."""
    tex = math.sqrt(4.0 * math.pi) / res
    kz = min(_MAX_SPLIT, max(1, math.ceil(s * (math.pi / h) / tex - 1e-9)))
    j = np.arange(h, dtype=np.float64)
    t0, t1 = np.pi * j / h, np.pi * (j + 1) / h
    widest = np.where((t0 <= np.pi / 2) & (t1 >= np.pi / 2), 1.0, np.maximum(np.sin(t0), np.sin(t1)))
    kphi = np.ceil(s * widest * (2.0 * np.pi / w) / tex - 1e-9)
    return kz, np.clip(kphi, 1, _MAX_SPLIT).astype(np.int64)


def resample_latlong_to_equal_area(img: ArrayLike, resolution: int | None = None,
                                   supersample: int = DEFAULT_SUPERSAMPLE,
                                   renormalize: bool = True) -> Resampled:
    """A pbrt-v3 lat-long map (H, W, C) to the (R, R, C) equal-area map pbrt-v4 reads with
    the same light transform; see latlong_to_equal_area.

    Method (a normalised splat): every lat-long texel is cut into pieces of equal solid
    angle (uniform in phi and in z = cos theta), no piece wider than 1/s of an output
    texel; each piece's energy L x d omega, and separately its solid angle d omega, is
    spread over the four output texels around its centre with bilinear weights
    (neighbours across the square's edges by the octahedral wrap). An output texel is
    the ratio: the mean radiance of the pieces that reach it. A constant map stays
    exactly constant, a source texel's energy lands within one output texel of where it
    lies (the sun keeps its place and, before renormalising, its energy within the
    ~1% unevenness of the piece lattice, also at the poles where point sampling of the
    thin polar texels misses or multiplies them), and every output texel is reached."""
    a = _clean(img, "lat-long map")
    h, w, c = a.shape
    res = default_equal_area_resolution(h, w) if resolution is None else int(resolution)
    if res < 1:
        raise ValueError(f"equal-area resolution must be positive, not {resolution!r}")
    s = _supersample(supersample)
    kz, kphi = _splits(h, w, res, s)
    edges = np.cos(np.pi * np.arange(h + 1, dtype=np.float64) / h)
    dphi = 2.0 * np.pi / w
    fz = (np.arange(kz, dtype=np.float64) + 0.5) / kz
    energy_acc = np.zeros((c, res * res), dtype=np.float64)
    weight_acc = np.zeros(res * res, dtype=np.float64)
    for k in np.unique(kphi):
        rows_k = np.nonzero(kphi == k)[0]
        fp = (np.arange(k, dtype=np.float64) + 0.5) / k
        phi = (np.arange(w, dtype=np.float64)[:, None] + fp[None, :]) * dphi  # (W, k)
        cp, sp = np.cos(phi), np.sin(phi)
        step = max(1, _CHUNK // (kz * w * int(k)))
        for b0 in range(0, len(rows_k), step):
            rows = rows_k[b0:b0 + step]
            dz = edges[rows] - edges[rows + 1]
            z = edges[rows][:, None] - dz[:, None] * fz[None, :]  # (n, kz), uniform in z
            st = np.sqrt(np.maximum(1.0 - z * z, 0.0))
            shape = (len(rows), kz, w, int(k))
            stb = st[:, :, None, None]
            u, v = _unit_to_square(stb * cp[None, None], stb * sp[None, None], np.broadcast_to(z[:, :, None, None], shape))
            piece = dz * (dphi / (kz * k))  # solid angle of one piece, per row
            x = u * res - 0.5
            y = v * res - 0.5
            x0, y0 = np.floor(x), np.floor(y)
            fx, fy = (x - x0).ravel(), (y - y0).ravel()
            x0, y0 = x0.astype(np.int64).ravel(), y0.astype(np.int64).ravel()
            omega = np.broadcast_to(piece[:, None, None, None], shape).ravel()
            radiance = np.broadcast_to(a[rows][:, None, :, None, :], shape + (c,)).reshape(-1, c)
            idx = np.concatenate([py * res + px for px, py in
                                  (_octahedral_remap(x0 + ox, y0 + oy, res) for ox, oy in ((0, 0), (1, 0), (0, 1), (1, 1)))])
            gx, gy = 1.0 - fx, 1.0 - fy
            wts = (np.stack([gx * gy, fx * gy, gx * fy, fx * fy]) * omega[None, :])  # (4, N)
            weight_acc += np.bincount(idx, weights=wts.ravel(), minlength=res * res)
            for ch in range(c):
                energy_acc[ch] += np.bincount(idx, weights=(wts * radiance[None, :, ch]).ravel(), minlength=res * res)
    reached = weight_acc > 0.0
    out = np.where(reached[:, None], energy_acc.T / np.where(reached, weight_acc, 1.0)[:, None], 0.0)
    if not reached.all():  # only when the split was capped (a huge upsampling): bilinear reads there
        rows_, cols_ = np.divmod(np.nonzero(~reached)[0], res)
        ll = direction_to_latlong(equal_area_texel_direction(rows_, cols_, res))
        out[~reached] = _bilerp_latlong(a, ll[..., 0], ll[..., 1])
    out = out.reshape(res, res, c)
    total_in = total_radiance_latlong(a)
    total_raw = out.sum(axis=(0, 1)) * (4.0 * np.pi / (res * res))
    factor = _renormalise(out, total_in, total_raw, renormalize)
    return Resampled(out.astype(np.float32), s, total_in, total_raw, total_raw * factor, factor)


def resample_equal_area_to_latlong(img: ArrayLike, width: int | None = None, height: int | None = None,
                                   supersample: int = DEFAULT_SUPERSAMPLE,
                                   renormalize: bool = True) -> Resampled:
    """A pbrt-v4 equal-area map (R, R, C) to a pbrt-v3 lat-long map (H, W, C); see equal_area_to_latlong."""
    a = _clean(img, "equal-area map")
    _square(a)
    res, _, c = a.shape
    if width is None and height is None:
        h, w = default_latlong_size(res)
    elif height is None:
        w = int(width)
        h = max(1, (w + 1) // 2)
    elif width is None:
        h = int(height)
        w = 2 * h
    else:
        h, w = int(height), int(width)
    if h < 1 or w < 1:
        raise ValueError(f"lat-long size must be positive, not {width!r} x {height!r}")
    s = _supersample(supersample)
    offs = (np.arange(s, dtype=np.float64) + 0.5) / s
    phi = 2.0 * np.pi * (np.arange(w, dtype=np.float64)[:, None] + offs[None, :]) / w  # (W, s)
    cp, sp = np.cos(phi), np.sin(phi)
    edges = np.cos(np.pi * np.arange(h + 1, dtype=np.float64) / h)
    out = np.empty((h, w, c), dtype=np.float64)
    rows_per_block = max(1, _CHUNK // (w * s * s))
    for j0 in range(0, h, rows_per_block):
        j1 = min(h, j0 + rows_per_block)
        # Uniform in z = cos(theta) within each row: every sample has the same solid angle.
        z = edges[j0:j1, None] + (edges[j0 + 1:j1 + 1, None] - edges[j0:j1, None]) * offs[None, :]  # (n, s)
        st = np.sqrt(np.maximum(1.0 - z * z, 0.0))
        shape = (j1 - j0, s, w, s)
        stb = st[:, :, None, None]
        u, v = _unit_to_square(stb * cp[None, None], stb * sp[None, None], np.broadcast_to(z[:, :, None, None], shape))
        out[j0:j1] = _bilerp_equal_area(a, u, v).mean(axis=(1, 3))
    total_in = total_radiance_equal_area(a)
    total_raw = np.einsum("h,hwc->c", latlong_solid_angles(h, w), out)
    factor = _renormalise(out, total_in, total_raw, renormalize)
    return Resampled(out.astype(np.float32), s, total_in, total_raw, total_raw * factor, factor)


def latlong_to_equal_area(img: ArrayLike, resolution: int | None = None,
                          supersample: int = DEFAULT_SUPERSAMPLE, renormalize: bool = True) -> np.ndarray:
    """A lat-long map in pbrt-v3's light-space convention (H, W, C) to the square (R, R, C)
    equal-area map pbrt-v4's ImageInfiniteLight reads, such that every light-space
    direction gets the radiance the lat-long map gives it: what `imgtool makeequiarea`
    does (src/pbrt/cmd/imgtool.cpp, with Gaussian-filtered point samples), here by an
    area-weighted splat so that polar texels keep their energy and the total is kept.

    resolution: R; None = default_equal_area_resolution (the same texel count).
    supersample: s; the source is cut into pieces at most 1/s of an output texel wide
    (about s x s or more per output texel), spread with bilinear weights (octahedral
    wrap across the square's edges). renormalize: rescale each channel so that the
    total radiance equals the source's (total_radiance_latlong)."""
    return resample_latlong_to_equal_area(img, resolution, supersample, renormalize).image


def equal_area_to_latlong(img: ArrayLike, width: int | None = None, height: int | None = None,
                          supersample: int = DEFAULT_SUPERSAMPLE, renormalize: bool = True) -> np.ndarray:
    """A pbrt-v4 equal-area map (R, R, C) to a lat-long map in pbrt-v3's convention (H, W, C),
    for reading pbrt-v4 scenes into the canonical lat-long form with the same light transform.

    Size: both None = default_latlong_size(R) (2:1, about R^2 texels); one given = a 2:1 map.
    supersample: s x s samples per output texel, uniform in solid angle (uniform in
    cos theta and phi), each a bilinear read with the octahedral wrap. renormalize:
    keep the total radiance (total_radiance_equal_area) per channel."""
    return resample_equal_area_to_latlong(img, width, height, supersample, renormalize).image

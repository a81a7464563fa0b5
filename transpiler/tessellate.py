"""Analytic shapes as triangle meshes, each with a proven bound on its geometric error.

Every function returns ``(Mesh, max_deviation)``. ``max_deviation`` is an upper bound, in
closed form, of the largest distance from any point of the exact surface to the mesh (the
one-sided Hausdorff distance surface -> mesh). Shapes live in pbrt's object space with pbrt's
(u, v) parameterisation (pbrt-v3 src/shapes/*.cpp); angles are in degrees.
Mitsuba's ``rectangle`` and ``cube`` (Mitsuba src/shapes/rectangle.cpp, cube.cpp) are exact (deviation 0).

Conventions of every mesh
- positions float64 (N, 3), indices int64 (F, 3), counter-clockwise: the right-hand winding
  normal is pbrt's shape normal ``cross(dpdu, dpdv)`` (no ReverseOrientation; the caller applies
  flip_normals and to_world). That is outward for spheres, cylinders and cones, +z for disks,
  away from the axis and down for paraboloids, and for hyperboloids the side pbrt's
  ``cross(dpdu, dpdv)`` gives (away from the axis when p2 lies above p1).
- normals: the exact surface normal at each vertex. Where the surface has no normal (the apex
  of a cone) the vertex gets the normalised mean of the normals around it over [0, phi_max].
- uvs: pbrt's (u, v) of the vertex, u = phi / phi_max. A pole or apex is one vertex (no
  degenerate triangles), with u = 0.5. phi = 0 and phi = phi_max are separate columns even
  for phi_max = 360 (a uv seam; the two columns have identical positions).

Vertices sit on a (phi, ring) grid: ``n_phi`` equal phi segments, and rings chosen per shape
(sphere: equal steps in theta; paraboloid: equal steps in the radius; hyperboloid: equal
steps along the segment p1-p2; cylinder, cone and disk need one row because their profile is
straight).

Deviation bounds (delta = dphi / 2 = phi_max / (2 n_phi)):
- Surfaces of revolution (sphere, cylinder, disk, cone, paraboloid): the four corners of a
  cell are an isosceles trapezoid, hence planar, and the cell's two triangles cover it. A
  surface point p is its profile point P rotated to phi. The closest point Q of the profile
  chord is a <= sagitta_j away from P, along the chord's normal n_j (in the meridian plane);
  the trapezoid contains Q moved towards the axis by b <= rho_Q (1 - cos delta). So, per row j
  (rings j, j+1), with ring_j = max(rho_j, rho_{j+1}) (1 - cos delta) and cos psi_j the
  radial component of n_j,
      deviation <= sqrt(sagitta_j^2 + ring_j^2 + 2 sagitta_j ring_j max(cos psi_j, 0))
  (at most sagitta_j + ring_j; the square root is tighter where the surface is nearly flat).
  sphere: sagitta = r (1 - cos(dtheta / 2)), cos psi_j = sin of the row's middle theta;
  paraboloid z = k rho^2 (k = z_max / r^2): sagitta_j = k drho^2 / (4 sqrt(1 + k^2 (rho_j +
  rho_{j+1})^2)) (the parabola's largest distance from its chord), cos psi_j = dz / chord
  length; cylinder, cone, disk: sagitta 0, so the bound is rho_max (1 - cos delta), reached
  at the middle of a boundary arc.
- Hyperboloid (vertex (phi, t) = Rz(phi) (p1 + t (p2 - p1))): cells are twisted. Cut the mesh
  at height z: in row j it is the polyline R0 -> M -> R1 with R0, R1 on the exact circle and
  M on the cell diagonal, M displaced from the chord R0R1 by h(t) = t (1 - t) 2 sin(delta) dt
  |tau| / rho(t) with tau = det(d_xy, p1_xy), d = p2 - p1. The diagonal is chosen so that M
  lies on the arc's side of the chord; then every point of the arc is within
  max(rho (1 - cos delta), h) of the polyline, and
      deviation <= max(rho_max (1 - cos delta), max_j sin(delta) dt |tau| / (2 rho_min,j))
  where rho_min,j is the smallest radius of row j. The rows are chosen so that the twist term
  does not exceed the phi term, so the bound is rho_max (1 - cos delta), which the widest
  boundary arc reaches. (The twist term is measured in a horizontal cut, so it overstates the
  3D distance where the surface is tilted; letting it dominate would loosen the bound.) A
  segment in a plane through the axis (tau = 0) is a cone or cylinder: planar cells.

Resolution: ``resolution`` is the number of segments of a full circle (default 64), scaled by
phi_max / 360, at least 3. Rings are then the fewest whose profile term does not exceed the
phi term. ``tolerance`` is relative to the shape's size, size = max(largest distance from the z
axis, half the z extent); the absolute tolerance is split evenly between the phi term and the
profile term where the bound is at most their sum (sphere, paraboloid); elsewhere the phi term
gets all of it (and hyperboloid rows follow the phi term as above). Given both, ``resolution``
is a minimum.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Mapping

import numpy as np

from . import meshes as _meshes
from .meshio.mesh import Mesh

__all__ = ["tessellate", "sphere", "cylinder", "disk", "cone", "paraboloid", "hyperboloid",
           "rectangle", "cube", "SHAPES", "DEFAULT_RESOLUTION", "MIN_SEGMENTS"]

DEFAULT_RESOLUTION = 64
MIN_SEGMENTS = 3
_MAX_SEGMENTS = 1 << 20
_SLACK = 1e-12  # relative slack when comparing a bound with a target (rounding only)


# --------------------------------------------------------------------------- helpers

def _positive(name: str, value: Any) -> float:
    x = float(value)
    if not (x > 0 and math.isfinite(x)):
        raise ValueError(f"{name} must be a positive number, got {value!r}")
    return x


def _phi_max(phi_max: Any) -> float:
    """phi_max in degrees, clamped to [0, 360] as pbrt does; an empty sweep is an error."""
    phi = min(max(float(phi_max), 0.0), 360.0)
    if not phi > 0:
        raise ValueError(f"phi_max must be > 0 degrees, got {phi_max!r}: the shape is empty")
    return phi


def _check_controls(resolution: int | None, tolerance: float | None) -> None:
    if resolution is not None and (int(resolution) != resolution or resolution < 1):
        raise ValueError(f"resolution must be a positive integer, got {resolution!r}")
    if tolerance is not None and not (float(tolerance) > 0 and math.isfinite(float(tolerance))):
        raise ValueError(f"tolerance must be a positive number, got {tolerance!r}")


def _phi_segments(phi_deg: float, rho_max: float, resolution: int | None,
                  eps: float | None) -> int:
    """Segments over [0, phi_max]: from the resolution and/or so that rho_max (1 - cos delta) <= eps."""
    counts = [MIN_SEGMENTS]
    if resolution is not None or eps is None:
        res = DEFAULT_RESOLUTION if resolution is None else int(resolution)
        counts.append(math.ceil(res * phi_deg / 360.0 - 1e-9))
    if eps is not None:
        delta = math.acos(max(-1.0, 1.0 - eps / rho_max))
        counts.append(math.ceil(math.radians(phi_deg) / (2.0 * delta)))
    n = max(counts)
    if n > _MAX_SEGMENTS:
        raise ValueError(f"{n} segments are too many: the tolerance is too small")
    return n


def _smallest_count(term: Callable[[int], float], target: float, n_min: int = 1) -> int:
    """The smallest n >= n_min with term(n) <= target, term decreasing in n (doubling, then bisection)."""
    limit = target * (1.0 + _SLACK)
    if term(n_min) <= limit:
        return n_min
    lo, hi = n_min, 2 * n_min
    while term(hi) > limit:
        lo, hi = hi, 2 * hi
        if hi > _MAX_SEGMENTS:
            raise ValueError("too many rings needed: the tolerance is too small")
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if term(mid) <= limit:
            hi = mid
        else:
            lo = mid
    return hi


def _ring_counts(term: Callable[[int], float], targets: list[float], n_min: int = 1) -> int:
    return max(_smallest_count(term, t, n_min) for t in targets)


def _cos_sin_degrees(deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin with exact values at multiples of 90 degrees (so the 360 seam matches 0 bit for bit)."""
    rad = np.radians(deg)
    c, s = np.cos(rad), np.sin(rad)
    quarter = np.isclose(deg / 90.0, np.round(deg / 90.0), rtol=0, atol=1e-12)
    k = np.mod(np.round(deg / 90.0).astype(np.int64), 4)
    c = np.where(quarter, np.array([1.0, 0.0, -1.0, 0.0])[k], c)
    s = np.where(quarter, np.array([0.0, 1.0, 0.0, -1.0])[k], s)
    return c, s


def _build(P: np.ndarray, N: np.ndarray, v: np.ndarray, collapsed: np.ndarray, phi_deg: float,
           n_phi: int, diagonal_ad: bool = True, name: str = "") -> Mesh:
    """The mesh of the surface Rz(phi) P_j, phi in [0, phi_max], one ring per row of P.

    P, N: (R, 3) ring points and unit normals at phi = 0; v: (R,) pbrt's v of each ring;
    collapsed: (R,) rings on the axis, which become one vertex. Rows of cells go from ring j to
    j + 1; a cell (A, B / C, D) = ((i, j), (i+1, j) / (i, j+1), (i+1, j+1)) is split along A-D
    or along B-C. Counter-clockwise in (u, v) is counter-clockwise about cross(dpdu, dpdv).
    """
    P = np.asarray(P, dtype=np.float64)
    N = np.asarray(N, dtype=np.float64)
    collapsed = np.asarray(collapsed, dtype=bool)
    n_rings, n_cols = len(P), n_phi + 1
    phi = np.linspace(0.0, phi_deg, n_cols)
    c, s = _cos_sin_degrees(phi)

    def rotate(V: np.ndarray) -> np.ndarray:  # (R, 3) -> (R, C, 3)
        x = c[None, :] * V[:, :1] - s[None, :] * V[:, 1:2]
        y = s[None, :] * V[:, :1] + c[None, :] * V[:, 1:2]
        z = np.broadcast_to(V[:, 2:3], x.shape)
        return np.stack([x, y, z], axis=-1)

    pos = rotate(np.where(collapsed[:, None], P * [0.0, 0.0, 1.0], P))
    nrm = rotate(N)
    # A point on the axis takes the normalised mean of Rz(phi) N over [0, phi_max].
    phi_rad = math.radians(phi_deg)
    mc, ms = math.sin(phi_rad) / phi_rad, (1.0 - math.cos(phi_rad)) / phi_rad
    mean = np.stack([mc * N[:, 0] - ms * N[:, 1], ms * N[:, 0] + mc * N[:, 1], N[:, 2]], axis=-1)
    length = np.linalg.norm(mean, axis=-1, keepdims=True)
    mean = np.where(length > 1e-9, mean / np.where(length > 0, length, 1.0), [0.0, 0.0, 1.0])
    nrm[:, 0, :] = np.where(collapsed[:, None], mean, nrm[:, 0, :])

    keep = ~collapsed[:, None] | (np.arange(n_cols) == 0)[None, :]
    order = (np.cumsum(keep.ravel()) - 1).reshape(keep.shape)
    idx = np.where(collapsed[:, None], order[:, :1], order).astype(np.int64)

    U = np.broadcast_to(phi / phi_deg, (n_rings, n_cols))
    U = np.where(collapsed[:, None], 0.5, U)
    V = np.broadcast_to(np.asarray(v, dtype=np.float64)[:, None], (n_rings, n_cols))
    uvs = np.stack([U, V], axis=-1)

    a, b = idx[:-1, :-1], idx[:-1, 1:]
    cc, d = idx[1:, :-1], idx[1:, 1:]
    if diagonal_ad:
        tris = np.stack([np.stack([a, b, d], -1), np.stack([a, d, cc], -1)], axis=2)
    else:
        tris = np.stack([np.stack([a, b, cc], -1), np.stack([b, d, cc], -1)], axis=2)
    tris = tris.reshape(-1, 3)
    distinct = (tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 0] != tris[:, 2])
    mesh = Mesh(positions=np.ascontiguousarray(pos[keep]), indices=np.ascontiguousarray(tris[distinct]),
                normals=np.ascontiguousarray(nrm[keep]), uvs=np.ascontiguousarray(uvs[keep]), name=name)
    mesh.validate()
    return mesh


def _revolution_rings(rho: np.ndarray, z: np.ndarray, n_rho: np.ndarray, n_z: np.ndarray):
    """Ring points (rho, 0, z) and normals (n_rho, 0, n_z) at phi = 0."""
    zeros = np.zeros_like(rho)
    return np.stack([rho, zeros, z], -1), np.stack([n_rho, zeros, n_z], -1)


def _combine(sag: np.ndarray, ring: np.ndarray, cos_psi: np.ndarray) -> float:
    """Largest |a n + b r| over rows, a <= sag along the chord normal n, b <= ring along the radial r."""
    return float(np.sqrt(sag ** 2 + ring ** 2 + 2.0 * sag * ring * np.maximum(cos_psi, 0.0)).max())


def _targets(resolution: int | None, eps: float | None, phi_term: float) -> list[float]:
    """What the profile term must not exceed: the phi term (balanced rings) and/or eps."""
    out = []
    if resolution is not None or eps is None:
        out.append(phi_term)
    if eps is not None:
        out.append(eps)
    return out


# --------------------------------------------------------------------------- pbrt quadrics

def sphere(radius: float = 1.0, z_min: float | None = None, z_max: float | None = None,
           phi_max: float = 360.0, *, resolution: int | None = None,
           tolerance: float | None = None) -> tuple[Mesh, float]:
    """pbrt `sphere`: theta from acos(z_min / r) (v = 0) to acos(z_max / r) (v = 1), normal outward.

    Deviation: the largest over rows of sqrt(s^2 + w_j^2 + 2 s w_j sin(theta_mid,j)), with
    s = r (1 - cos(dtheta / 2)) and w_j = max(rho_j, rho_{j+1}) (1 - cos(dphi / 2)); at most
    r (1 - cos(dtheta / 2)) + rho_max (1 - cos(dphi / 2)).
    """
    _check_controls(resolution, tolerance)
    r = _positive("radius", radius)
    z0 = -r if z_min is None else float(z_min)
    z1 = r if z_max is None else float(z_max)
    lo, hi = min(max(min(z0, z1), -r), r), min(max(max(z0, z1), -r), r)
    if not hi > lo:
        raise ValueError(f"sphere z range [{z0}, {z1}] is empty within radius {r}")
    phi = _phi_max(phi_max)
    theta_a, theta_b = math.acos(lo / r), math.acos(hi / r)  # pbrt's thetaMin (v=0), thetaMax (v=1)
    span = theta_a - theta_b
    rho_max = r if theta_b <= math.pi / 2 <= theta_a else r * max(math.sin(theta_a), math.sin(theta_b))
    size = max(rho_max, (hi - lo) / 2)
    eps = None if tolerance is None else float(tolerance) * size
    n_phi = _phi_segments(phi, rho_max, resolution, None if eps is None else eps / 2)
    fac = 1.0 - math.cos(math.radians(phi) / (2 * n_phi))

    def sag(n: int) -> float:
        return r * (1.0 - math.cos(span / (2 * n)))

    both_poles = lo == -r and hi == r
    n_v = _ring_counts(sag, _targets(resolution, None if eps is None else eps / 2, rho_max * fac),
                       2 if both_poles else 1)
    theta = np.linspace(theta_a, theta_b, n_v + 1)
    rho, z = r * np.sin(theta), r * np.cos(theta)
    z[0], z[-1] = lo, hi
    rho[0], rho[-1] = math.sqrt(max(r * r - lo * lo, 0.0)), math.sqrt(max(r * r - hi * hi, 0.0))
    collapsed = rho == 0.0
    P, N = _revolution_rings(rho, z, rho / r, z / r)
    mesh = _build(P, N, np.linspace(0.0, 1.0, n_v + 1), collapsed, phi, n_phi, name="sphere")
    # the chord of row j has the outward normal at theta = (theta_j + theta_{j+1}) / 2
    ring = np.maximum(rho[:-1], rho[1:]) * fac
    return mesh, _combine(np.full(n_v, sag(n_v)), ring, np.sin((theta[:-1] + theta[1:]) / 2))


def cylinder(radius: float = 1.0, z_min: float = -1.0, z_max: float = 1.0, phi_max: float = 360.0,
             *, resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """pbrt `cylinder` without caps: v = (z - z_min) / (z_max - z_min), normal away from the axis.

    Deviation: r (1 - cos(dphi / 2)) (the rulings are exact).
    """
    _check_controls(resolution, tolerance)
    r = _positive("radius", radius)
    lo, hi = sorted((float(z_min), float(z_max)))
    if not hi > lo:
        raise ValueError(f"cylinder z range [{z_min}, {z_max}] is empty")
    phi = _phi_max(phi_max)
    eps = None if tolerance is None else float(tolerance) * max(r, (hi - lo) / 2)
    n_phi = _phi_segments(phi, r, resolution, eps)
    P, N = _revolution_rings(np.array([r, r]), np.array([lo, hi]), np.ones(2), np.zeros(2))
    mesh = _build(P, N, np.array([0.0, 1.0]), np.zeros(2, bool), phi, n_phi, name="cylinder")
    return mesh, r * (1.0 - math.cos(math.radians(phi) / (2 * n_phi)))


def disk(radius: float = 1.0, inner_radius: float = 0.0, height: float = 0.0, phi_max: float = 360.0,
         *, resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """pbrt `disk` at z = height, normal +z: v = (radius - rho) / (radius - inner_radius).

    Deviation: radius (1 - cos(dphi / 2)) (the outer rim; the inner rim lies inside the mesh).
    """
    _check_controls(resolution, tolerance)
    r = _positive("radius", radius)
    ri = float(inner_radius)
    if not 0.0 <= ri < r:
        raise ValueError(f"disk inner_radius must be in [0, radius), got {inner_radius!r}")
    phi = _phi_max(phi_max)
    eps = None if tolerance is None else float(tolerance) * r
    n_phi = _phi_segments(phi, r, resolution, eps)
    h = float(height)
    P, N = _revolution_rings(np.array([r, ri]), np.array([h, h]), np.zeros(2), np.ones(2))
    mesh = _build(P, N, np.array([0.0, 1.0]), np.array([False, ri == 0.0]), phi, n_phi, name="disk")
    return mesh, r * (1.0 - math.cos(math.radians(phi) / (2 * n_phi)))


def cone(radius: float = 1.0, height: float = 1.0, phi_max: float = 360.0, *,
         resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """pbrt-v3 `cone`: base circle at z = 0, apex at z = height, v = z / height, normal outward.

    Deviation: radius (1 - cos(dphi / 2)) (the rulings are exact).
    """
    _check_controls(resolution, tolerance)
    r = _positive("radius", radius)
    h = float(height)
    if not h > 0:
        raise ValueError(f"cone height must be > 0 (pbrt-v3 hits nothing otherwise), got {height!r}")
    phi = _phi_max(phi_max)
    eps = None if tolerance is None else float(tolerance) * max(r, h / 2)
    n_phi = _phi_segments(phi, r, resolution, eps)
    length = math.hypot(h, r)
    P, N = _revolution_rings(np.array([r, 0.0]), np.array([0.0, h]),
                             np.full(2, h / length), np.full(2, r / length))
    mesh = _build(P, N, np.array([0.0, 1.0]), np.array([False, True]), phi, n_phi, name="cone")
    return mesh, r * (1.0 - math.cos(math.radians(phi) / (2 * n_phi)))


def paraboloid(radius: float = 1.0, z_min: float = 0.0, z_max: float = 1.0, phi_max: float = 360.0,
               *, resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """pbrt-v3 `paraboloid` x^2 + y^2 = r^2 z / z_max for z in [z_min, z_max] (and z >= 0).

    v = (z - z_min) / (z_max - z_min); normal away from the axis and down ((0, 0, -1) at the
    apex). Rings are equally spaced in rho. Deviation: the largest over rows of
    sqrt(s_j^2 + w_j^2 + 2 s_j w_j dz_j / l_j) with s_j = k drho^2 / (4 sqrt(1 + k^2 (rho_j +
    rho_{j+1})^2)), k = z_max / r^2, w_j = rho_{j+1} (1 - cos(dphi / 2)), l_j the chord length.
    """
    _check_controls(resolution, tolerance)
    r = _positive("radius", radius)
    lo, hi = sorted((float(z_min), float(z_max)))
    if not hi > 0:
        raise ValueError(f"paraboloid z_max must be > 0, got z range [{z_min}, {z_max}]")
    zlo = max(lo, 0.0)  # the surface has no points below its apex
    if not hi > zlo:
        raise ValueError(f"paraboloid z range [{z_min}, {z_max}] is empty")
    phi = _phi_max(phi_max)
    k = hi / (r * r)
    rho_a = r * math.sqrt(zlo / hi)
    size = max(r, (hi - zlo) / 2)
    eps = None if tolerance is None else float(tolerance) * size
    n_phi = _phi_segments(phi, r, resolution, None if eps is None else eps / 2)
    fac = 1.0 - math.cos(math.radians(phi) / (2 * n_phi))

    def rings(n: int) -> np.ndarray:
        rho = np.linspace(rho_a, r, n + 1)
        rho[0], rho[-1] = rho_a, r
        return rho

    def sagittas(rho: np.ndarray) -> np.ndarray:
        return k * np.diff(rho) ** 2 / (4.0 * np.sqrt(1.0 + (k * (rho[:-1] + rho[1:])) ** 2))

    n_v = _ring_counts(lambda n: float(sagittas(rings(n)).max()),
                       _targets(resolution, None if eps is None else eps / 2, r * fac))
    rho = rings(n_v)
    z = hi * (rho / r) ** 2
    z[0], z[-1] = zlo, hi
    slope = 2.0 * k * rho
    length = np.sqrt(1.0 + slope * slope)
    P, N = _revolution_rings(rho, z, slope / length, -1.0 / length)
    mesh = _build(P, N, (z - lo) / (hi - lo), rho == 0.0, phi, n_phi, name="paraboloid")
    # the chord (drho, dz) has the normal (dz, -drho) / length towards the parabola
    dz, drho = np.diff(z), np.diff(rho)
    return mesh, _combine(sagittas(rho), rho[1:] * fac, dz / np.hypot(dz, drho))


def hyperboloid(p1: Any = (0.0, 0.0, 0.0), p2: Any = (1.0, 1.0, 1.0), phi_max: float = 360.0, *,
                resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """pbrt-v3 `hyperboloid`: the segment p1-p2 swept about z, p(u, v) = Rz(u phi_max) ((1-v) p1 + v p2).

    As pbrt's constructor does, p1 and p2 are swapped when p2.z == 0. v = (z - p1.z) / (p2.z - p1.z);
    the normal is cross(dpdu, dpdv) (away from the axis when p2 is above p1). Deviation:
    max(rho_max (1 - cos(dphi / 2)), max_j sin(dphi / 2) dt |tau| / (2 rho_min,j)),
    tau = det(d_xy, p1_xy), d = p2 - p1 (0 when the segment is in a plane through the axis);
    the rows are the fewest that keep the second term at or below the first.
    """
    _check_controls(resolution, tolerance)
    a = np.asarray(p1, dtype=np.float64).reshape(3)
    b = np.asarray(p2, dtype=np.float64).reshape(3)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise ValueError("hyperboloid p1 and p2 must be finite points")
    if b[2] == 0.0:
        a, b = b, a
    if a[2] == b[2]:
        raise ValueError("hyperboloid p1 and p2 at the same height: pbrt-v3 cannot intersect it")
    d = b - a
    rho1, rho2 = math.hypot(a[0], a[1]), math.hypot(b[0], b[1])
    rho_max = max(rho1, rho2)
    if rho_max == 0.0:
        raise ValueError("hyperboloid segment lies on the z axis: the surface has no area")
    phi = _phi_max(phi_max)
    dxy2 = float(d[0] ** 2 + d[1] ** 2)
    tau = float(d[0] * a[1] - d[1] * a[0])
    t_star = -float(a[0] * d[0] + a[1] * d[1]) / dxy2 if dxy2 > 0 else 0.0
    planar = abs(tau) <= 1e-12 * math.sqrt(dxy2) * rho_max  # segment in a plane through the axis
    size = max(rho_max, abs(d[2]) / 2)
    eps = None if tolerance is None else float(tolerance) * size
    n_phi = _phi_segments(phi, rho_max, resolution, eps)
    delta = math.radians(phi) / (2 * n_phi)
    fac = 1.0 - math.cos(delta)

    def twist(t: np.ndarray) -> np.ndarray:
        tc = np.clip(t_star, t[:-1], t[1:])
        rho_min = np.hypot(a[0] + tc * d[0], a[1] + tc * d[1])
        return math.sin(delta) * np.diff(t) * abs(tau) / (2.0 * rho_min)

    if planar:
        # A cone or cylinder: straight profile, planar cells; a ring where the segment meets the axis.
        axis_tol = 1e-12 * rho_max
        cross = dxy2 > 0 and 0.0 < t_star < 1.0 and min(rho1, rho2) > axis_tol  # a double cone
        t = np.array([0.0, t_star, 1.0]) if cross else np.array([0.0, 1.0])
        pts = a[None, :] + t[:, None] * d[None, :]
        rho = np.hypot(pts[:, 0], pts[:, 1])
        collapsed = rho <= axis_tol
        deviation = rho_max * fac
    else:
        # Rows keep the twist term at or below the phi term even when a tolerance is given: the
        # phi term is then reached (at the widest boundary ring) and the bound stays tight.
        n_v = _ring_counts(lambda n: float(twist(np.linspace(0.0, 1.0, n + 1)).max()), [rho_max * fac])
        t = np.linspace(0.0, 1.0, n_v + 1)
        pts = a[None, :] + t[:, None] * d[None, :]
        collapsed = np.zeros(len(t), bool)
        deviation = max(rho_max * fac, float(twist(t).max()))
    pts[0], pts[-1] = a, b
    pts[collapsed, :2] = 0.0
    # cross(dpdu, dpdv) / phi_max at phi = 0: (-y, x, 0) x d = (d_z x, d_z y, -(x d_x + y d_y))
    N = np.stack([d[2] * pts[:, 0], d[2] * pts[:, 1], -(pts[:, 0] * d[0] + pts[:, 1] * d[1])], -1)
    length = np.linalg.norm(N, axis=-1, keepdims=True)
    N = N / np.where(length > 0, length, 1.0)
    if collapsed.any():
        # On the axis the normal is that of the adjacent nappe (constant along a cone's ruling).
        rows = np.flatnonzero(collapsed)
        neighbour = np.where(rows + 1 < len(t), rows + 1, rows - 1)
        neighbour = np.where(collapsed[neighbour], rows - 1, neighbour)
        N[rows] = N[neighbour]
    mesh = _build(pts, N, t, collapsed, phi, n_phi, diagonal_ad=tau >= 0, name="hyperboloid")
    return mesh, deviation


# --------------------------------------------------------------------------- Mitsuba, exact

def _from_dict(data: Mapping[str, np.ndarray], name: str) -> Mesh:
    mesh = Mesh(positions=np.asarray(data["positions"], dtype=np.float64).reshape(-1, 3).copy(),
                indices=np.asarray(data["indices"], dtype=np.int64).reshape(-1, 3).copy(),
                normals=np.asarray(data["normals"], dtype=np.float64).reshape(-1, 3).copy(),
                uvs=np.asarray(data["uvs"], dtype=np.float64).reshape(-1, 2).copy(), name=name)
    mesh.validate()
    return mesh


def rectangle(*, resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """Mitsuba `rectangle` ([-1, 1]^2 in z = 0, normal +z) as two triangles; exact, deviation 0.

    Vertex data (including the uv convention) come from transpiler.meshes.rectangle().
    """
    _check_controls(resolution, tolerance)
    return _from_dict(_meshes.rectangle(), "rectangle"), 0.0


def cube(*, resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """Mitsuba `cube` ([-1, 1]^3, 24 vertices, flat faces with per-face normals); exact, deviation 0.

    Vertex data (including the per-face uv) come from transpiler.meshes.cube().
    """
    _check_controls(resolution, tolerance)
    return _from_dict(_meshes.cube(), "cube"), 0.0


# --------------------------------------------------------------------------- dispatch

SHAPES: dict[str, tuple[Callable[..., tuple[Mesh, float]], tuple[str, ...]]] = {
    "sphere": (sphere, ("radius", "z_min", "z_max", "phi_max")),
    "cylinder": (cylinder, ("radius", "z_min", "z_max", "phi_max")),
    "disk": (disk, ("radius", "inner_radius", "height", "phi_max")),
    "cone": (cone, ("radius", "height", "phi_max")),
    "paraboloid": (paraboloid, ("radius", "z_min", "z_max", "phi_max")),
    "hyperboloid": (hyperboloid, ("p1", "p2", "phi_max")),
    "rectangle": (rectangle, ()),
    "cube": (cube, ()),
}


def tessellate(shape_type: str, params: Mapping[str, Any] | None = None, *,
               resolution: int | None = None, tolerance: float | None = None) -> tuple[Mesh, float]:
    """Tessellate a canonical analytic shape: ``(Mesh, max_deviation)`` in object space.

    ``params`` uses canonical names (radius, z_min, z_max, phi_max, inner_radius, height, p1, p2);
    missing or None values take pbrt's defaults; other keys (to_world, flip_normals, alpha, ...)
    are ignored, since transforms and orientation flips are the caller's. ``tolerance`` is
    relative to the shape's size (see the module docstring).
    """
    try:
        func, names = SHAPES[shape_type]
    except KeyError:
        raise ValueError(f"cannot tessellate shape type {shape_type!r}; known: {', '.join(SHAPES)}") from None
    params = params or {}
    kwargs = {name: params[name] for name in names if params.get(name) is not None}
    try:
        key = (shape_type, tuple(sorted((k, float(v)) for k, v in kwargs.items())), resolution, tolerance)
        hash(key)
    except (TypeError, ValueError):  # a value that is not one number: tessellated (and refused) as it is
        return func(**kwargs, resolution=resolution, tolerance=tolerance)
    return _tessellated(key, func, kwargs)


def _tessellated(key: tuple, func: Callable[..., tuple[Mesh, float]], kwargs: dict) -> tuple[Mesh, float]:
    """`func`'s mesh for one set of parameters, built once per process (scenes repeat the same unit sphere
    thousands of times) and returned read-only, so that no caller can change what another one holds."""
    hit = _TESSELLATED.get(key)
    if hit is None:
        mesh, deviation = func(**kwargs, resolution=key[2], tolerance=key[3])
        for a in (mesh.positions, mesh.indices, mesh.normals, mesh.uvs):
            if isinstance(a, np.ndarray):
                a.flags.writeable = False
        if len(_TESSELLATED) >= 256:
            _TESSELLATED.pop(next(iter(_TESSELLATED)))
        hit = _TESSELLATED[key] = (mesh, deviation)
    return hit


_TESSELLATED: dict[tuple, tuple[Mesh, float]] = {}

"""Tessellation of analytic shapes: counts, exactness, orientation, uvs and the stated deviation.

The exact surfaces are written here again from pbrt-v3's parameterisation (src/shapes/*.cpp),
independently of transpiler/tessellate.py, and the deviation is measured as the distance from
dense surface samples to the closest point of the mesh's triangles.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from transpiler import meshes
from transpiler.meshio import Mesh
from transpiler.tessellate import tessellate

# ------------------------------------------------------------------ the exact surfaces (pbrt-v3)

DEFAULTS = {
    "sphere": {"radius": 1.0, "z_min": None, "z_max": None, "phi_max": 360.0},
    "cylinder": {"radius": 1.0, "z_min": -1.0, "z_max": 1.0, "phi_max": 360.0},
    "disk": {"radius": 1.0, "inner_radius": 0.0, "height": 0.0, "phi_max": 360.0},
    "cone": {"radius": 1.0, "height": 1.0, "phi_max": 360.0},
    "paraboloid": {"radius": 1.0, "z_min": 0.0, "z_max": 1.0, "phi_max": 360.0},
    "hyperboloid": {"p1": (0.0, 0.0, 0.0), "p2": (1.0, 1.0, 1.0), "phi_max": 360.0},
}


def full(shape: str, params: dict) -> dict:
    p = dict(DEFAULTS[shape])
    p.update({k: v for k, v in params.items() if v is not None})
    if shape == "sphere":
        r = p["radius"]
        p["z_min"] = -r if p["z_min"] is None else p["z_min"]
        p["z_max"] = r if p["z_max"] is None else p["z_max"]
        p["z_min"], p["z_max"] = (min(max(z, -r), r) for z in sorted((p["z_min"], p["z_max"])))
    if shape in ("cylinder", "paraboloid"):  # pbrt orders the range
        p["z_min"], p["z_max"] = sorted((p["z_min"], p["z_max"]))
    if shape == "hyperboloid":
        p1, p2 = np.array(p["p1"], float), np.array(p["p2"], float)
        if p2[2] == 0:  # pbrt's constructor swaps the points
            p1, p2 = p2, p1
        p["p1"], p["p2"] = p1, p2
    return p


def v_range(shape: str, p: dict) -> tuple[float, float]:
    if shape == "paraboloid":  # the surface starts at its apex when z_min < 0
        return (max(p["z_min"], 0.0) - p["z_min"]) / (p["z_max"] - p["z_min"]), 1.0
    return 0.0, 1.0


def surface(shape: str, p: dict, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """pbrt's p(u, v) in object space."""
    phi = u * math.radians(p["phi_max"])
    c, s = np.cos(phi), np.sin(phi)
    if shape == "sphere":
        r = p["radius"]
        ta, tb = math.acos(p["z_min"] / r), math.acos(p["z_max"] / r)
        th = ta + v * (tb - ta)
        return np.stack([r * np.sin(th) * c, r * np.sin(th) * s, r * np.cos(th)], -1)
    if shape == "cylinder":
        r = p["radius"]
        return np.stack([r * c, r * s, p["z_min"] + v * (p["z_max"] - p["z_min"])], -1)
    if shape == "disk":
        rho = p["radius"] - v * (p["radius"] - p["inner_radius"])
        return np.stack([rho * c, rho * s, np.full_like(rho, p["height"])], -1)
    if shape == "cone":
        rho = p["radius"] * (1 - v)
        return np.stack([rho * c, rho * s, v * p["height"]], -1)
    if shape == "paraboloid":
        z = p["z_min"] + v * (p["z_max"] - p["z_min"])
        rho = p["radius"] * np.sqrt(np.maximum(z, 0) / p["z_max"])
        return np.stack([rho * c, rho * s, z], -1)
    if shape == "hyperboloid":
        pr = (1 - v)[..., None] * p["p1"] + v[..., None] * p["p2"]
        return np.stack([pr[..., 0] * c - pr[..., 1] * s, pr[..., 0] * s + pr[..., 1] * c, pr[..., 2]], -1)
    raise AssertionError(shape)


def inverse(shape: str, p: dict, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """pbrt's inverse mapping (u, v) of points on or near the surface (Intersect)."""
    if shape == "hyperboloid":
        v = (x[:, 2] - p["p1"][2]) / (p["p2"][2] - p["p1"][2])
        pr = (1 - v)[:, None] * p["p1"] + v[:, None] * p["p2"]
        phi = np.arctan2(pr[:, 0] * x[:, 1] - x[:, 0] * pr[:, 1], x[:, 0] * pr[:, 0] + x[:, 1] * pr[:, 1])
    else:
        phi = np.arctan2(x[:, 1], x[:, 0])
    phi = np.where(phi < 0, phi + 2 * np.pi, phi)
    phi = np.where(2 * np.pi - phi < 1e-9, 0.0, phi)  # rounding just below 2 pi is phi = 0
    u = phi / math.radians(p["phi_max"])
    rho = np.hypot(x[:, 0], x[:, 1])
    if shape == "sphere":
        r = p["radius"]
        ta, tb = math.acos(p["z_min"] / r), math.acos(p["z_max"] / r)
        v = (np.arccos(np.clip(x[:, 2] / np.linalg.norm(x, axis=1), -1, 1)) - ta) / (tb - ta)
    elif shape in ("cylinder", "paraboloid"):
        v = (x[:, 2] - p["z_min"]) / (p["z_max"] - p["z_min"])
    elif shape == "disk":
        v = (p["radius"] - rho) / (p["radius"] - p["inner_radius"])
    elif shape == "cone":
        v = x[:, 2] / p["height"]
    return u, v


def analytic_normal(shape: str, p: dict, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """normalize(cross(dpdu, dpdv)) by central differences of p(u, v): pbrt's shape normal."""
    h = 1e-6
    du = (surface(shape, p, u + h, v) - surface(shape, p, u - h, v)) / (2 * h)
    dv = (surface(shape, p, u, v + h) - surface(shape, p, u, v - h)) / (2 * h)
    n = np.cross(du, dv)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def on_surface_error(shape: str, p: dict, x: np.ndarray) -> np.ndarray:
    """Distance-like residual of the implicit equation of each shape (0 on the surface)."""
    rho = np.hypot(x[:, 0], x[:, 1])
    if shape == "sphere":
        return np.abs(np.linalg.norm(x, axis=1) - p["radius"])
    if shape == "cylinder":
        return np.abs(rho - p["radius"])
    if shape == "disk":
        return np.abs(x[:, 2] - p["height"])
    if shape == "cone":
        return np.abs(rho - p["radius"] * (1 - x[:, 2] / p["height"]))
    if shape == "paraboloid":
        return np.abs(rho ** 2 - p["radius"] ** 2 * x[:, 2] / p["z_max"])
    if shape == "hyperboloid":
        t = (x[:, 2] - p["p1"][2]) / (p["p2"][2] - p["p1"][2])
        pr = (1 - t)[:, None] * p["p1"] + t[:, None] * p["p2"]
        return np.abs(rho - np.hypot(pr[:, 0], pr[:, 1]))
    raise AssertionError(shape)


# ------------------------------------------------------------------ distance to a triangle mesh

def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(np.einsum("...k,...k->...", p - a, ab) / np.maximum(np.einsum("...k,...k->...", ab, ab), 1e-300), 0, 1)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def distance_to_mesh(points: np.ndarray, mesh: Mesh, chunk: int = 128) -> np.ndarray:
    """Exact distance from each point to the closest point of the mesh's triangles (brute force)."""
    tri = mesh.positions[mesh.indices]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    n = np.cross(b - a, c - a)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    out = np.empty(len(points))
    for start in range(0, len(points), chunk):
        q = points[start:start + chunk, None, :]
        h = np.einsum("ptk,tk->pt", q - a, n)
        foot = q - h[..., None] * n
        inside = ((np.einsum("ptk,tk->pt", np.cross(b - a, foot - a), n) >= 0)
                  & (np.einsum("ptk,tk->pt", np.cross(c - b, foot - b), n) >= 0)
                  & (np.einsum("ptk,tk->pt", np.cross(a - c, foot - c), n) >= 0))
        d = np.minimum(np.minimum(_segment_distance(q, a, b), _segment_distance(q, b, c)), _segment_distance(q, c, a))
        d = np.where(inside, np.minimum(np.abs(h), d), d)
        out[start:start + chunk] = d.min(axis=1)
    return out


def measured_deviation(shape: str, params: dict, mesh: Mesh, sub: int = 8, n_random: int = 2000) -> float:
    """Largest distance from surface samples to the mesh: every mesh cell subdivided sub x sub
    in (u, v) (so cell centres and edge midpoints are included), plus random samples."""
    p = full(shape, params)
    off_axis = np.hypot(mesh.positions[:, 0], mesh.positions[:, 1]) > 0
    u_nodes = np.unique(np.round(mesh.uvs[off_axis, 0], 12))
    v_nodes = np.unique(np.round(mesh.uvs[:, 1], 12))
    fine = lambda nodes: np.concatenate([np.linspace(a, b, sub, endpoint=False) for a, b in zip(nodes[:-1], nodes[1:])] + [nodes[-1:]])
    uu, vv = np.meshgrid(fine(u_nodes), fine(v_nodes))
    rng = np.random.default_rng(1)
    v0, v1 = v_range(shape, p)
    ur, vr = rng.uniform(0, 1, n_random), rng.uniform(v0, v1, n_random)
    pts = np.concatenate([surface(shape, p, uu.ravel(), vv.ravel()), surface(shape, p, ur, vr)])
    return float(distance_to_mesh(pts, mesh).max())


def triangle_areas(mesh: Mesh) -> np.ndarray:
    tri = mesh.positions[mesh.indices]
    return 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)


# ------------------------------------------------------------------ the cases

CASES = [
    ("sphere", {}),
    ("sphere", {"radius": 2.0, "z_min": -0.5, "z_max": 1.6, "phi_max": 90.0}),
    ("sphere", {"radius": 1.0, "z_min": 0.3, "z_max": 0.9, "phi_max": 250.0}),
    ("sphere", {"radius": 1.5, "z_min": -1.5, "z_max": 0.2}),
    ("cylinder", {}),
    ("cylinder", {"radius": 0.5, "z_min": 2.0, "z_max": -1.0, "phi_max": 90.0}),
    ("disk", {}),
    ("disk", {"radius": 2.0, "inner_radius": 0.5, "height": 0.3, "phi_max": 90.0}),
    ("cone", {}),
    ("cone", {"radius": 0.5, "height": 3.0, "phi_max": 270.0}),
    ("paraboloid", {}),
    ("paraboloid", {"radius": 3.0, "z_min": 0.5, "z_max": 1.0, "phi_max": 90.0}),
    ("paraboloid", {"radius": 0.5, "z_min": -1.0, "z_max": 4.0}),
    ("hyperboloid", {}),
    ("hyperboloid", {"p1": (1.0, 0.0, -1.0), "p2": (0.0, 1.0, 1.0)}),
    ("hyperboloid", {"p1": (1.0, 0.0, -1.0), "p2": (0.0, -1.0, 1.0), "phi_max": 120.0}),
    ("hyperboloid", {"p1": (1.0, 0.1, -1.0), "p2": (-1.0, 0.0, 1.0)}),
    ("hyperboloid", {"p1": (-1.0, 0.0, -1.0), "p2": (1.0, 0.0, 1.0)}),
    ("hyperboloid", {"p1": (0.5, 0.5, 1.0), "p2": (0.5, 0.5, -1.0), "phi_max": 180.0}),
    ("hyperboloid", {"p1": (0.3, -0.4, 2.0), "p2": (1.0, 0.5, 0.0)}),
]
IDS = [f"{s}-{i}" for i, (s, _) in enumerate(CASES)]


@pytest.mark.parametrize("shape,params", CASES, ids=IDS)
def test_mesh_is_exact_oriented_and_clean(shape, params):
    mesh, dev = tessellate(shape, params, resolution=12)
    p = full(shape, params)
    mesh.validate()
    assert mesh.positions.dtype == np.float64 and mesh.indices.dtype == np.int64
    assert mesh.normals.dtype == np.float64 and mesh.uvs.dtype == np.float64
    size = max(np.abs(mesh.positions).max(), 1.0)
    # every vertex on the exact surface
    assert on_surface_error(shape, p, mesh.positions).max() <= 1e-12 * size
    # every vertex used, no degenerate triangle, no repeated index
    assert np.array_equal(np.unique(mesh.indices), np.arange(mesh.n_vertices))
    assert triangle_areas(mesh).min() > 1e-9 * size * size
    # normals: unit, equal to pbrt's cross(dpdu, dpdv) at the vertex's (u, v)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-12)
    regular = np.hypot(mesh.positions[:, 0], mesh.positions[:, 1]) > 0  # on the axis: see the pole test
    n = analytic_normal(shape, p, mesh.uvs[regular, 0], mesh.uvs[regular, 1])
    assert np.allclose(mesh.normals[regular], n, atol=1e-6)
    # uvs in [0, 1], following pbrt's inverse mapping of the vertex position
    assert mesh.uvs.min() >= 0.0 and mesh.uvs.max() <= 1.0
    on_axis = np.hypot(mesh.positions[:, 0], mesh.positions[:, 1]) == 0
    u, v = inverse(shape, p, mesh.positions[~on_axis])
    seam = np.isclose(mesh.uvs[~on_axis, 0], 1.0) & np.isclose(u, 0.0)
    assert np.allclose(np.where(seam, 1.0, u), mesh.uvs[~on_axis, 0], atol=1e-9)
    assert np.allclose(v, mesh.uvs[~on_axis, 1], atol=1e-9)
    assert np.allclose(mesh.uvs[on_axis, 0], 0.5)
    # outward winding: the face normal agrees with the analytic normal at the face centre
    tri = mesh.positions[mesh.indices]
    face = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    uc, vc = inverse(shape, p, tri.mean(axis=1))
    assert np.all(np.einsum("ij,ij->i", face, analytic_normal(shape, p, uc, vc)) > 0)
    # the vertex normals agree with the winding too
    assert np.all(np.einsum("ij,ij->i", face, mesh.normals[mesh.indices].sum(axis=1)) > 0)


@pytest.mark.parametrize("shape,params", CASES, ids=IDS)
@pytest.mark.parametrize("resolution", [6, 16])
def test_stated_deviation_bounds_the_measured_one_within_factor_2(shape, params, resolution):
    mesh, dev = tessellate(shape, params, resolution=resolution)
    measured = measured_deviation(shape, params, mesh, sub=8 if resolution < 10 else 4)
    assert measured <= dev * (1 + 1e-9)
    assert dev <= 2 * measured, (dev, measured)


@pytest.mark.parametrize("shape,params", CASES, ids=IDS)
@pytest.mark.parametrize("tolerance", [0.05, 0.005])
def test_tolerance_is_met(shape, params, tolerance):
    mesh, dev = tessellate(shape, params, tolerance=tolerance)
    p = full(shape, params)
    rho = np.hypot(mesh.positions[:, 0], mesh.positions[:, 1])
    z = mesh.positions[:, 2]
    size = max(rho.max(), (z.max() - z.min()) / 2)
    assert dev <= tolerance * size * (1 + 1e-9)
    if tolerance == 0.05:
        measured = measured_deviation(shape, params, mesh, sub=4, n_random=500)
        assert measured <= dev * (1 + 1e-9)
        assert dev <= 2 * measured
    # a coarser tolerance never gives a finer mesh
    coarse, _ = tessellate(shape, params, tolerance=tolerance * 4)
    assert coarse.n_triangles <= mesh.n_triangles


def test_counts_for_given_resolutions():
    # full sphere, 8 segments: 4 rows in theta (dtheta = dphi), two poles, 3 rings of 9
    m, _ = tessellate("sphere", {}, resolution=8)
    assert (m.n_vertices, m.n_triangles) == (2 + 3 * 9, 8 + 2 * 8 * 2 + 8)
    m, _ = tessellate("sphere", {}, resolution=64)
    assert (m.n_vertices, m.n_triangles) == (2 + 31 * 65, 64 * 2 + 2 * 64 * 30)
    m, _ = tessellate("sphere", {})  # the default is 64
    assert m.n_vertices == 2 + 31 * 65
    m, _ = tessellate("sphere", {"phi_max": 90}, resolution=64)  # 16 segments, same rings
    assert (m.n_vertices, m.n_triangles) == (2 + 31 * 17, 16 * 2 + 2 * 16 * 30)
    m, _ = tessellate("cylinder", {}, resolution=10)
    assert (m.n_vertices, m.n_triangles) == (22, 20)
    m, _ = tessellate("cylinder", {"phi_max": 45}, resolution=16)
    assert (m.n_vertices, m.n_triangles) == (4 * 2, 3 * 2)  # at least 3 segments
    m, _ = tessellate("disk", {}, resolution=10)
    assert (m.n_vertices, m.n_triangles) == (12, 10)
    m, _ = tessellate("disk", {"inner_radius": 0.5}, resolution=10)
    assert (m.n_vertices, m.n_triangles) == (22, 20)
    m, _ = tessellate("cone", {}, resolution=10)
    assert (m.n_vertices, m.n_triangles) == (12, 10)
    m, _ = tessellate("hyperboloid", {}, resolution=10)  # the default segment meets the axis at p1
    assert (m.n_vertices, m.n_triangles) == (12, 10)
    m, _ = tessellate("hyperboloid", {"p1": (-1, 0, -1), "p2": (1, 0, 1)}, resolution=10)
    assert (m.n_vertices, m.n_triangles) == (23, 20)  # a double cone, apex vertex in the middle
    m, _ = tessellate("paraboloid", {}, resolution=10)
    rows = len(np.unique(m.uvs[:, 1])) - 1
    assert (m.n_vertices, m.n_triangles) == (1 + rows * 11, 10 + 2 * 10 * (rows - 1))
    m, _ = tessellate("hyperboloid", {"p1": (1, 0, -1), "p2": (0, 1, 1)}, resolution=10)
    rows = len(np.unique(m.uvs[:, 1])) - 1
    assert rows > 1 and (m.n_vertices, m.n_triangles) == ((rows + 1) * 11, 2 * 10 * rows)
    m, _ = tessellate("rectangle", {})
    assert (m.n_vertices, m.n_triangles) == (4, 2)
    m, _ = tessellate("cube", {})
    assert (m.n_vertices, m.n_triangles) == (24, 12)


def test_deviation_formulas_in_closed_form():
    half = math.pi / 16  # 16 segments of a full circle
    _, dev = tessellate("cylinder", {"radius": 2.0}, resolution=16)
    assert dev == pytest.approx(2 * (1 - math.cos(half)), rel=1e-12)
    _, dev = tessellate("disk", {"radius": 3.0, "inner_radius": 1.0}, resolution=16)
    assert dev == pytest.approx(3 * (1 - math.cos(half)), rel=1e-12)
    _, dev = tessellate("cone", {"radius": 0.5, "height": 4.0}, resolution=16)
    assert dev == pytest.approx(0.5 * (1 - math.cos(half)), rel=1e-12)
    m, dev = tessellate("sphere", {"radius": 2.0}, resolution=16)  # 8 rows: dtheta = dphi
    assert len(np.unique(m.uvs[:, 1])) == 9
    s = w = 2 * (1 - math.cos(half))  # the rows next to the equator: theta_mid = pi/2 -+ pi/16
    assert dev == pytest.approx(math.sqrt(s * s + w * w + 2 * s * w * math.cos(half)), rel=1e-12)
    _, dev = tessellate("sphere", {"radius": 2.0}, resolution=14)  # 7 rows: the middle row spans the equator
    s = 2 * (1 - math.cos(math.pi / 14))
    w = 2 * math.cos(math.pi / 14) * (1 - math.cos(math.pi / 14))
    assert dev == pytest.approx(s + w, rel=1e-12)
    _, dev = tessellate("hyperboloid", {}, resolution=16)
    assert dev == pytest.approx(math.sqrt(2) * (1 - math.cos(half)), rel=1e-12)


def test_partial_shapes_have_the_right_extent():
    m, _ = tessellate("sphere", {"radius": 2.0, "z_min": -0.5, "z_max": 1.6, "phi_max": 90}, resolution=32)
    x, y, z = m.positions.T
    assert x.min() >= 0 and y.min() >= 0
    assert z.min() == -0.5 and z.max() == 1.6
    assert 1.99 < x.max() <= 2.0 and 1.99 < y.max() <= 2.0  # the widest ring is near the equator
    assert np.allclose(m.positions[m.uvs[:, 0] == 0, 1], 0)  # phi = 0 is the x-z plane
    assert np.allclose(m.positions[np.isclose(m.uvs[:, 0], 1), 0], 0)  # phi = 90 is the y-z plane
    assert m.uvs[:, 0].min() == 0 and m.uvs[:, 0].max() == 1
    assert m.uvs[:, 1].min() == 0 and m.uvs[:, 1].max() == 1
    assert np.allclose(m.uvs[z == -0.5, 1], 0) and np.allclose(m.uvs[z == 1.6, 1], 1)
    # pbrt orders and clamps the z range
    a, _ = tessellate("sphere", {"z_min": 5, "z_max": 0.5}, resolution=8)
    assert a.positions[:, 2].max() == 1 and a.positions[:, 2].min() == 0.5
    m, _ = tessellate("cylinder", {"z_min": 2, "z_max": -1, "phi_max": 180}, resolution=8)
    assert m.positions[:, 2].min() == -1 and m.positions[:, 2].max() == 2
    assert m.positions[:, 1].min() >= 0 and np.allclose(np.hypot(*m.positions[:, :2].T), 1)
    m, _ = tessellate("disk", {"radius": 2, "inner_radius": 0.5, "height": 0.3, "phi_max": 270}, resolution=8)
    rho = np.hypot(m.positions[:, 0], m.positions[:, 1])
    assert np.all(m.positions[:, 2] == 0.3) and rho.min() == pytest.approx(0.5) and rho.max() == pytest.approx(2)
    assert np.allclose(m.uvs[np.isclose(rho, 2), 1], 0) and np.allclose(m.uvs[np.isclose(rho, 0.5), 1], 1)
    m, _ = tessellate("paraboloid", {"radius": 2, "z_min": -1, "z_max": 4}, resolution=8)
    assert m.positions[:, 2].min() == 0 and m.positions[:, 2].max() == 4
    assert m.uvs[:, 1].min() == pytest.approx(0.2) and m.uvs[:, 1].max() == 1  # pbrt's v from z_min = -1
    m, _ = tessellate("cone", {"radius": 2, "height": 3, "phi_max": 90}, resolution=8)
    assert m.positions[:, 2].max() == 3 and np.hypot(*m.positions[:, :2].T).max() == pytest.approx(2)


def test_poles_and_apexes_are_single_vertices():
    m, _ = tessellate("sphere", {}, resolution=8)
    poles = np.flatnonzero(np.hypot(m.positions[:, 0], m.positions[:, 1]) == 0)
    assert len(poles) == 2
    assert np.allclose(m.normals[poles], [[0, 0, -1], [0, 0, 1]])
    assert np.allclose(m.uvs[poles], [[0.5, 0], [0.5, 1]])
    m, _ = tessellate("cone", {}, resolution=8)
    apex = np.flatnonzero(m.positions[:, 2] == 1)
    assert len(apex) == 1 and np.allclose(m.normals[apex], [0, 0, 1])
    m, _ = tessellate("paraboloid", {}, resolution=8)
    apex = np.flatnonzero(m.positions[:, 2] == 0)
    assert len(apex) == 1 and np.allclose(m.normals[apex], [0, 0, -1])
    m, _ = tessellate("disk", {}, resolution=8)
    centre = np.flatnonzero(np.hypot(m.positions[:, 0], m.positions[:, 1]) == 0)
    assert len(centre) == 1 and np.allclose(m.normals[centre], [0, 0, 1])


def test_orientation_follows_pbrt():
    # the disk faces +z, counter-clockwise seen from +z
    m, _ = tessellate("disk", {}, resolution=8)
    tri = m.positions[m.indices]
    assert np.all(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2] > 0)
    # a hyperboloid whose p2 lies below p1 faces the axis, as cross(dpdu, dpdv) does in pbrt
    m, _ = tessellate("hyperboloid", {"p1": (1, 0, 1), "p2": (1, 0, -1)}, resolution=8)
    radial = m.positions * [1, 1, 0]
    assert np.all(np.einsum("ij,ij->i", m.normals, radial) < 0)
    # pbrt swaps p1 and p2 when p2.z == 0: then v runs from the old p2
    m, _ = tessellate("hyperboloid", {"p1": (1, 0, 1), "p2": (2, 0, 0)}, resolution=8)
    assert np.allclose(m.uvs[m.positions[:, 2] == 0, 1], 0) and np.allclose(m.uvs[m.positions[:, 2] == 1, 1], 1)
    assert np.all(np.einsum("ij,ij->i", m.normals, m.positions * [1, 1, 0]) > 0)
    # paraboloids: away from the axis and down
    m, _ = tessellate("paraboloid", {}, resolution=8)
    assert np.all(m.normals[:, 2] < 0)


def test_hyperboloid_diagonal_bulges_towards_the_surface(monkeypatch):
    """Twisted cells are split along the diagonal on the arc's side, for either twist direction;
    the other diagonal would be worse than the stated bound."""
    import transpiler.tessellate as tess

    build = tess._build
    for p2 in ((0, 1, 1), (0, -1, 1)):
        params = {"p1": (1, 0, -1), "p2": p2}
        good, dev = tessellate("hyperboloid", params, resolution=16)
        with monkeypatch.context() as m:
            m.setattr(tess, "_build", lambda *a, diagonal_ad=True, **k: build(*a, diagonal_ad=not diagonal_ad, **k))
            bad, _ = tessellate("hyperboloid", params, resolution=16)
        assert np.array_equal(good.positions, bad.positions) and not np.array_equal(good.indices, bad.indices)
        measured_good = measured_deviation("hyperboloid", params, good, sub=4)
        measured_bad = measured_deviation("hyperboloid", params, bad, sub=4)
        assert measured_good <= dev * (1 + 1e-9) < measured_bad


def test_rectangle_and_cube_are_exact():
    r, dev = tessellate("rectangle", {"to_world": np.eye(4)})
    assert dev == 0.0
    ref = meshes.rectangle()
    assert np.array_equal(r.positions, ref["positions"]) and np.array_equal(r.uvs, ref["uvs"])
    assert np.all(r.positions[:, 2] == 0) and np.abs(r.positions[:, :2]).max() == 1
    assert np.allclose(r.normals, [0, 0, 1])
    tri = r.positions[r.indices]
    assert np.all(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2] > 0)
    assert np.isclose(triangle_areas(r).sum(), 4.0)
    assert np.allclose(r.uvs[:, 0], (r.positions[:, 0] + 1) / 2)
    c, dev = tessellate("cube", {})
    assert dev == 0.0 and c.n_vertices == 24
    assert np.all(np.abs(c.positions) == 1)
    tri = c.positions[c.indices]
    face = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    fn = c.normals[c.indices[:, 0]]
    assert np.allclose(c.normals[c.indices[:, 1]], fn) and np.allclose(c.normals[c.indices[:, 2]], fn)
    assert np.all(np.einsum("ij,ij->i", face, fn) > 0)  # counter-clockwise seen from outside
    assert np.allclose(np.einsum("ij,ij->i", tri.mean(axis=1), fn), 1 / 3 + 2 / 3)  # centroid on the face
    assert sorted(map(tuple, np.unique(fn, axis=0))) == sorted(map(tuple, np.vstack([np.eye(3), -np.eye(3)])))
    assert np.isclose(triangle_areas(c).sum(), 24.0)
    assert c.uvs.min() == 0 and c.uvs.max() == 1


def test_dispatch_defaults_and_errors():
    a, da = tessellate("sphere", {"radius": 1.0, "z_min": None, "flip_normals": True}, resolution=8)
    b, db = tessellate("sphere", {}, resolution=8)
    assert np.array_equal(a.positions, b.positions) and da == db
    with pytest.raises(ValueError, match="cannot tessellate"):
        tessellate("torus", {})
    with pytest.raises(ValueError):
        tessellate("sphere", {"phi_max": 0})
    with pytest.raises(ValueError):
        tessellate("sphere", {"z_min": 0.5, "z_max": 0.5})
    with pytest.raises(ValueError):
        tessellate("disk", {"inner_radius": 1.0})
    with pytest.raises(ValueError):
        tessellate("cone", {"height": -1})
    with pytest.raises(ValueError):
        tessellate("hyperboloid", {"p1": (1, 0, 1), "p2": (0, 1, 1)})
    with pytest.raises(ValueError):
        tessellate("hyperboloid", {"p1": (0, 0, 0), "p2": (0, 0, 1)})
    with pytest.raises(ValueError):
        tessellate("sphere", {}, resolution=0)
    with pytest.raises(ValueError):
        tessellate("sphere", {}, tolerance=0)
    # phi_max beyond 360 is clamped as in pbrt
    m, _ = tessellate("cylinder", {"phi_max": 400}, resolution=8)
    assert np.array_equal(m.positions[m.uvs[:, 0] == 0], m.positions[m.uvs[:, 0] == 1])
    # resolution and tolerance together: resolution is a minimum
    fine, _ = tessellate("sphere", {}, resolution=64, tolerance=0.1)
    assert fine.n_vertices == tessellate("sphere", {}, resolution=64)[0].n_vertices
    fine, dev = tessellate("sphere", {}, resolution=4, tolerance=1e-3)
    assert dev <= 1e-3


def test_large_tessellations():
    """Fine tessellations give exactly their triangle counts and stay within the tolerance; how long they take
    is measured by `python -m transpiler.bench accuracy` (benchmarks/accuracy.py), not asserted here, where a
    loaded machine failed a wall-clock bound."""
    m, _ = tessellate("sphere", {}, resolution=2048)
    assert m.n_triangles == 2 * 2048 * 1023
    m, deviation = tessellate("hyperboloid", {"p1": (1, 0, -1), "p2": (0, 1, 1)}, tolerance=1e-5)
    assert m.n_triangles == 445702 and deviation <= 1e-5

"""Property-based tests of area-light power normalisation (issue 7 item 3): meshes with zero-area triangles
(repeated vertices, collinear points), scaled by 1e-8 .. 1e8, moved by up to 1e8, mirrored; the world area
(meshes.world_area) and the Lux / LuxCore emitted radiance that divides by it (converters/luxrender/values.py
area_radiance, converters/luxcore/values.py emission_radiance).

The reference area uses another formula, |A e1 x A e2| = |det A| |A^-T (e1 x e2)|, so the two agree only if
both are right; tolerance 1e-12 x the condition number of A."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import example, given
from hypothesis import strategies as st

from properties import affine, close, covers, edges, log_uniform, run
from transpiler import meshes
from transpiler.native import Node, Param


@st.composite
def meshes_with_degenerates(draw) -> tuple[np.ndarray, np.ndarray]:
    """Up to 12 vertices in [-1, 1]^3 and up to 16 triangles, some with a repeated index or collinear points."""
    n = draw(st.integers(3, 12))
    p = np.array(draw(st.lists(st.tuples(*[st.floats(-1, 1)] * 3), min_size=n, max_size=n)), dtype=np.float64)
    p = np.vstack([p, 0.5 * (p[0] + p[1])])  # the midpoint of 0-1: triangle (0, 1, n) is collinear
    tris = draw(st.lists(st.tuples(*[st.integers(0, n)] * 3), min_size=0, max_size=16))
    tris += draw(st.sampled_from([[], [(0, 1, n)], [(0, 0, 1)], [(2, 2, 2)], [(0, 1, n), (1, 1, 0)]]))
    return p, np.array(tris, dtype=np.int64).reshape(-1, 3)


def reference_area(p: np.ndarray, tri: np.ndarray, m: np.ndarray) -> float:
    if tri.size == 0:
        return 0.0
    a = m[:3, :3]
    n = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    cof = abs(np.linalg.det(a)) * (n @ np.linalg.inv(a))  # rows: |det A| A^-T n
    return float(0.5 * np.linalg.norm(cof, axis=1).sum())


_UNIT = (np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0]]), np.array([[0, 1, 2], [0, 0, 3]]))


@given(meshes_with_degenerates(), affine())
@example(_UNIT, np.diag([1e-8, 1e-8, 1e-8, 1.0]) + np.array([[0, 0, 0, 1e8]] * 3 + [[0, 0, 0, 0]]))
@example(_UNIT, np.diag([-1.0, 1.0, 1.0, 1.0]))
def test_world_area(mesh, m: np.ndarray) -> None:
    """world_area is finite, >= 0, 0 for degenerate-only meshes, and equals the cofactor formula."""
    p, tri = mesh
    area = meshes.world_area(p, tri, m)
    assert math.isfinite(area) and area >= 0
    c = np.linalg.cond(m[:3, :3])
    if c < 1e8:
        ref = reference_area(p, tri, m)
        assert close(area, ref, 1e-12 * c, 1e-300 + 1e-14 * np.abs(m[:3, :3]).max() ** 2 * len(tri))
    # every triangle degenerate: nothing emits
    degenerate = np.array([[0, 0, 1], [2, 2, 2]], dtype=np.int64)
    assert meshes.world_area(p, degenerate, m) == 0.0


def canonical_shape(p: np.ndarray, tri: np.ndarray, m: np.ndarray) -> dict:
    return {"class": "shape", "type": "trianglemesh", "params": {"positions": p, "indices": tri, "to_world": m}}


def lux_shape(p: np.ndarray, tri: np.ndarray, m: np.ndarray) -> Node:
    return Node("shape", "trianglemesh", {"P": Param("point", p.reshape(-1)),
                                          "triindices": Param("integer", tri.reshape(-1))}, transform=m)


POWER = edges(0.0, 1e4, 0.0, 100.0)
RGB = st.tuples(*[edges(0.0, 10.0, 0.0, 1.0)] * 3).map(list)


@covers("luxcore.values.emission_radiance", "luxcore.values.radiance_to_emission")
@given(meshes_with_degenerates(), affine(), RGB, POWER, edges(0.0, 100.0, 0.0, 17.0),
       st.sampled_from([90.0, 45.0, 1e-9, 0.0]))
def test_luxcore_emission_power(mesh, m, rgb, power, eff, theta) -> None:
    """LuxCore emission with power: Le = e x P x eff / (Y x K x A); finite for every mesh (A = 0 emits nothing,
    reported), equal to the formula with the reference area to 1e-9 relative."""
    p, tri = mesh
    shape = canonical_shape(p, tri, m)
    le = run("luxcore.values.emission_radiance", {"rgb": rgb}, 1.0, power, eff, True, False, theta, shape)
    out = le.value["rgb"]
    assert all(x >= 0 for x in out)
    y = 0.212671 * rgb[0] + 0.715160 * rgb[1] + 0.072169 * rgb[2]
    area = meshes.world_area(p, tri, m)
    # P x eff / Y is LuxCore's factor; one that underflows (a subnormal efficiency) is 0, and LuxCore then falls
    # back to the plain gain (material.cpp), as the converter does; one of a few subnormal digits is not checked
    # against the formula to 1e-9
    if y > 0 and power * eff / y > 1e-290:
        if area == 0:
            assert le.approx and out == [0.0, 0.0, 0.0]
        else:
            k = math.pi if theta >= 90 else (4 * math.pi * math.sin(math.radians(theta) / 2) ** 2 if theta > 0 else 1.0)
            expect = [c * power * eff / (y * k * area) for c in rgb]
            assert all(close(a, b, 1e-9, 1e-300) for a, b in zip(out, expect))
    assert run("luxcore.values.radiance_to_emission", le.value).value == le.value


@covers("luxrender.values.area_radiance", "luxrender.values.radiance_to_area_L")
@given(meshes_with_degenerates(), affine(), RGB, POWER, edges(0.0, 100.0, 0.0, 17.0), log_uniform(1e-8, 1e8))
def test_lux_area_power(mesh, m, rgb, power, efficacy, gain) -> None:
    """Lux area light Le = L x gain x P x efficacy / (pi A Y): finite for every mesh; a zero-area mesh is not
    normalised (reported); round trip through the export (power 0) exact to 1e-12."""
    p, tri = mesh
    le = run("luxrender.values.area_radiance", {"rgb": rgb}, gain, power, efficacy, lux_shape(p, tri, m), None)
    out = le.value["rgb"]
    assert all(x >= 0 for x in out)
    y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
    area = meshes.world_area(p, tri, m)
    if power * efficacy > 0 and y > 0 and area == 0:
        assert le.approx
    if power * efficacy > 0 and y > 0 and area > 0 and not le.approx:
        # Le = (L / Y) x gain x P x efficacy / (pi A), computed so that a luminance near the smallest float
        # cannot overflow (thorough profile: rgb (0, 0, 2.2e-308) gave inf and NaN, a smaller one 1/0)
        expect = [c / y * gain * power * efficacy / (math.pi * area) for c in rgb]
        assert all(close(a, b, 1e-9, 1e-300) for a, b in zip(out, expect))
    back = run("luxrender.values.radiance_to_area_L", le.value, 1.0, 0.0).value
    assert all(close(a, b, 1e-12) for a, b in zip(back["rgb"], out))

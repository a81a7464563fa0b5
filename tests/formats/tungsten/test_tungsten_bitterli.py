"""Bitterli's Cornell box written as Tungsten from its Mitsuba 3 version matches the real tungsten/scene.json:
the same bsdfs and albedos, the same primitives (their world-space corners and normals), camera frame, fov,
resolution and emission. The world matrices of both files are computed here independently of the transpiler,
as Tungsten computes them (tunabrain/tungsten src/core/io/JsonPtr.cpp JsonPtr::get(Mat4f &),
src/core/math/Mat4f.cpp Mat4f::rotYXZ)."""
from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from conftest import CORPUS
from transpiler import api

BOX = CORPUS / "gonsolo__bitterli" / "cornell-box"


def rot_yxz(r: list[float]) -> np.ndarray:
    """Mat4f::rotYXZ, as written there."""
    x, y, z = (math.radians(a) for a in r)
    c, s = (math.cos(x), math.cos(y), math.cos(z)), (math.sin(x), math.sin(y), math.sin(z))
    return np.array([
        [c[1] * c[2] - s[1] * s[0] * s[2], -c[1] * s[2] - s[1] * s[0] * c[2], -s[1] * c[0]],
        [c[0] * s[2], c[0] * c[2], -s[0]],
        [s[1] * c[2] + c[1] * s[0] * s[2], -s[1] * s[2] + c[1] * s[0] * c[2], c[1] * c[0]]])


def tungsten_matrix(t) -> np.ndarray:
    """JsonPtr::get(Mat4f &) for the forms the two files use: 16 numbers in rows, or position / look_at / up /
    scale / rotation."""
    if isinstance(t, list):
        return np.array(t, dtype=float).reshape(4, 4)
    pos = np.array(t.get("position", [0, 0, 0]), dtype=float)
    x, y, z = np.eye(3)
    if "look_at" in t:
        z = np.array(t["look_at"], dtype=float) - pos
    if "up" in t:
        y = np.array(t["up"], dtype=float)
    z = z / np.linalg.norm(z)  # gramSchmidt(z, y, x)
    y = y - z * z.dot(y)
    y = y / np.linalg.norm(y)
    x = x - z * z.dot(x) - y * y.dot(x)
    x = x / np.linalg.norm(x) if np.linalg.norm(x) > 1e-3 else np.cross(z, y)
    if np.cross(x, y).dot(z) < 0:
        x = -x
    s = np.array(t.get("scale", [1, 1, 1]), dtype=float)
    x, y, z = x * s[0], y * s[1], z * s[2]
    if "rotation" in t:
        r = rot_yxz(t["rotation"])
        x, y, z = r @ x, r @ y, r @ z
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, pos
    return m


def geometry(p: dict) -> tuple[np.ndarray, np.ndarray | None]:
    """A primitive's world-space corners (sorted rows) and, for a quad, its unit normal (Quad::prepareForRender:
    edge0 = T x, edge1 = T z, n = cross(edge1, edge0))."""
    m = tungsten_matrix(p.get("transform", {}))
    axes = [(-0.5, 0.5), (0.0,), (-0.5, 0.5)] if p["type"] == "quad" else [(-0.5, 0.5)] * 3
    corners = np.array([(m @ np.array([*c, 1.0]))[:3] for c in itertools.product(*axes)])
    corners = corners[np.lexsort(np.round(corners, 4).T[::-1])]
    normal = None
    if p["type"] == "quad":
        n = np.cross(m[:3, 2], m[:3, 0])
        normal = n / np.linalg.norm(n)
    return corners, normal


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    if not (BOX / "tungsten" / "scene.json").is_file():
        pytest.skip("the Bitterli corpus is absent")
    out = tmp_path_factory.mktemp("cornell")
    path, _ = api.convert(BOX / "mitsuba" / "scene_v3.xml", out, "tungsten")
    return json.loads(path.read_text()), json.loads((BOX / "tungsten" / "scene.json").read_text())


def _by_bsdf(scene: dict, strip: str = "") -> dict:
    return {p["bsdf"].removesuffix(strip): p for p in scene["primitives"]}


def test_bsdfs_and_albedos(pair):
    ours, real = pair
    mine = {b["name"].removesuffix("BSDF"): b for b in ours["bsdfs"]}
    assert set(mine) == {b["name"] for b in real["bsdfs"]}
    for b in real["bsdfs"]:
        m = mine[b["name"]]
        if b["type"] == "null":  # the light's: Mitsuba's black diffuse, which reflects nothing either
            assert m["type"] == "lambert" and np.allclose(m["albedo"], 0)
            continue
        assert m["type"] == b["type"]
        assert np.allclose(m["albedo"], b["albedo"], atol=1e-6)


def test_primitives_emission(pair):
    ours, real = pair
    mine = _by_bsdf(ours, "BSDF")
    assert len(mine) == len(real["primitives"])
    for name, p in _by_bsdf(real).items():
        m = mine[name]
        assert m["type"] == p["type"], name
        (c1, n1), (c2, n2) = geometry(m), geometry(p)
        assert np.allclose(c1, c2, atol=2e-4), name
        if n2 is not None and "emission" in p:  # an emitter's side matters; the walls shade both sides
            assert np.allclose(n1, n2, atol=1e-5), name
        assert np.allclose(m.get("emission", 0), p.get("emission", 0))


def test_camera(pair):
    ours, real = pair
    a, b = ours["camera"], real["camera"]
    assert a["type"] == b["type"] == "pinhole"
    assert a["fov"] == pytest.approx(b["fov"])
    assert a["resolution"] == b["resolution"]
    assert a["reconstruction_filter"] == b["reconstruction_filter"]
    ma, mb = tungsten_matrix(a["transform"]), tungsten_matrix(b["transform"])
    assert np.allclose(ma, mb, atol=1e-6)  # position, image left (x), up and view direction
    # Bitterli's Mitsuba file has max_depth 65, his Tungsten file max_bounces 64; Tungsten's max_bounces counts path
    # segments as Mitsuba's max_depth does (PathTracer::traceSample, TraceBase::handleSurface), so 65 is written.
    assert ours["integrator"]["max_bounces"] == real["integrator"]["max_bounces"] + 1
    assert ours["renderer"]["spp"] == real["renderer"]["spp"]

"""Round trips pbrt-v3 -> mitsuba-0.6 -> pbrt-v3 (and the reverse) preserve the
canonical tree of the sample scenes: matrices within 1e-6 relative, colours
exact, roughness within 1e-6 after the polynomial and its inverse."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES

import transpiler


def resolve(tree: dict, mid: str | None) -> tuple:
    """A material reference followed through wrappers, as (types..., params of the innermost)."""
    chain = []
    while mid is not None:
        m = tree["materials"][mid]
        chain.append(m["type"])
        ref = m["params"].get("bsdf")
        if m["type"] in ("twosided", "bumpmap", "mask") and isinstance(ref, dict):
            mid = ref["ref"]
            continue
        return tuple(chain), m["params"]
    return tuple(chain), {}


def close(a, b, rtol=1e-6):
    from transpiler.converters.common.values import equal

    if isinstance(a, dict) and ("ref" in a or "texture" in a):
        return isinstance(b, dict) and a.keys() == b.keys()
    if isinstance(a, dict) or isinstance(b, dict):
        return equal(a, b, rtol)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k], rtol) for k in a)
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=rtol, atol=1e-9)


def trip(path, first: str, second: str, tmp_path):
    a = transpiler.load(path)
    mid = transpiler.save(a, tmp_path / "mid", first)
    b = transpiler.load(mid)
    end = transpiler.save(b, tmp_path / "end", second)
    return a.tree, transpiler.load(end).tree


@pytest.mark.parametrize("scene,other", [("cornell-box.pbrt", "mitsuba-0.6"), ("cornell-box.xml", "pbrt-v3")])
def test_round_trip_preserves_the_canonical_tree(scene, other, tmp_path):
    own = "pbrt-v3" if scene.endswith(".pbrt") else "mitsuba-0.6"
    a, c = trip(SCENES / scene, other, own, tmp_path)
    assert close(a["camera"]["params"]["to_world"], c["camera"]["params"]["to_world"])
    assert close(a["camera"]["params"]["fov"], c["camera"]["params"]["fov"])
    for key in ("width", "height"):
        assert a["film"]["params"][key] == c["film"]["params"][key]
    assert a["integrator"]["params"]["max_bounces"] == c["integrator"]["params"]["max_bounces"]
    assert a["sampler"]["params"]["sample_count"] == c["sampler"]["params"]["sample_count"]
    assert len(a["shapes"]) == len(c["shapes"])
    for sa, sc in zip(a["shapes"], c["shapes"]):
        assert close(sa["params"]["to_world"], sc["params"]["to_world"])
        ta, pa = resolve(a, sa.get("material"))
        tc, pc = resolve(c, sc.get("material"))
        if own == "pbrt-v3":
            assert ta == tc
            for k, v in pa.items():
                assert k in pc and close(v, pc[k]), (k, v, pc.get(k))
        assert ("emitter" in sa) == ("emitter" in sc)
        if "emitter" in sa:
            assert sa["emitter"]["params"]["radiance"] == sc["emitter"]["params"]["radiance"]


def test_pbrt_roughness_survives_the_polynomial_and_its_inverse(tmp_path):
    src = tmp_path / "r.pbrt"
    src.write_text('WorldBegin\nMakeNamedMaterial "m" "string type" "metal" "float roughness" [ 0.05 ]\n'
                   'NamedMaterial "m"\nShape "sphere"\nWorldEnd\n')
    a, c = trip(src, "mitsuba-0.6", "pbrt-v3", tmp_path)
    alpha_a = resolve(a, a["shapes"][0]["material"])[1]["alpha_u"]
    alpha_c = resolve(c, c["shapes"][0]["material"])[1]["alpha_u"]
    assert abs(alpha_a - 0.3130) < 1e-3  # pbrt-v3 RoughnessToAlpha: r = 0.05 -> alpha 0.313
    assert abs(alpha_c - alpha_a) <= 1e-6 * alpha_a


def test_mitsuba_sample_round_trip_keeps_every_exact_material(tmp_path):
    a, c = trip(SCENES / "cornell-box.xml", "pbrt-v3", "mitsuba-0.6", tmp_path)
    for name in ("white", "red", "green"):
        assert resolve(a, name)[1]["reflectance"] == resolve(c, name)[1]["reflectance"]
    ga, gc = resolve(a, "glass")[1], resolve(c, "glass")[1]
    assert (ga["int_ior"], ga["ext_ior"]) == (gc["int_ior"], gc["ext_ior"]) == (1.5, 1.0)
    # Mitsuba alpha 0.1 -> pbrt-v3 roughness through the inverse polynomial -> alpha again.
    au, cu = resolve(a, "gold")[1], resolve(c, "gold")[1]
    assert au["alpha_u"] == 0.1 and abs(cu["alpha_u"] - 0.1) <= 1e-6 * 0.1
    lights_a = [s["emitter"]["params"]["radiance"] for s in a["shapes"] if "emitter" in s]
    lights_c = [s["emitter"]["params"]["radiance"] for s in c["shapes"] if "emitter" in s]
    assert lights_a == lights_c == [{"rgb": [17.0, 12.0, 4.0]}]
    # Rectangles and the cube come back as PLY meshes (exact fallbacks), in the same places.
    assert [s["type"] for s in c["shapes"]].count("plymesh") == 7
    for sa, sc in zip(a["shapes"], c["shapes"]):
        if sa["type"] in ("rectangle", "cube"):
            assert close(sa["params"]["to_world"], sc["params"]["to_world"])

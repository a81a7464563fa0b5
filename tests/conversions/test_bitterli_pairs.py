"""Bitterli scenes that exist as Mitsuba 0.6 and as pbrt-v3 (lahagemann test files):
converting the Mitsuba file to pbrt-v3 gives the reference pbrt file's camera,
resolution, light emission and material types, compared on canonical trees.

Which pass and why not: all 12 pairs match in camera (position, direction, up,
fov within 0.01 degrees) and resolution. Emission values match in 11; `lamp` is
listed in NO_AREA_COMPARE with the reason. Material types match for every shared
material name (diffuse -> matte, conductor -> metal/mirror, dielectric -> glass,
roughplastic -> substrate, mask over diffuse -> uber) except the two listed in
KNOWN_TYPE_DIFFERENCES, where the reference made a different hand choice.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import CORPUS, or_skip
from snippets import camera, inner_type

import transpiler

BASE = CORPUS / "lahagemann__pbr_scene_converter" / "test_files"
PAIRS = sorted(p.stem for p in (BASE / "mitsuba").glob("*.xml") if (BASE / "pbrt" / f"{p.stem}.pbrt").exists())


# (scene, material) -> (our type, the reference's type, why they differ).
KNOWN_TYPE_DIFFERENCES = {
    ("bathroom", "BulbGlass"): ("dielectric", "uber",
                                "Mitsuba thindielectric: the reference fakes thin glass with uber's Kt; we fall back "
                                "to a solid dielectric (reported as approximated)"),
    ("material-testball", "Material"): ("conductor", "substrate",
                                        "Mitsuba coating over roughconductor: we keep the conductor and drop the coat "
                                        "(reported); the reference chose substrate"),
}


def emissions(tree):
    out = []
    for s in tree["shapes"]:
        if "emitter" in s:
            r = s["emitter"]["params"].get("radiance")
            out.append(tuple(r["rgb"]) if isinstance(r, dict) else (float(r),) * 3)
    return np.array(sorted(out))


@pytest.mark.parametrize("name", or_skip(PAIRS))
def test_mitsuba_to_pbrt_matches_the_reference(name, tmp_path):
    if not BASE.exists():
        pytest.skip("../shared/corpus is absent")
    ours = transpiler.load(BASE / "mitsuba" / f"{name}.xml")
    out = transpiler.save(ours, tmp_path, "pbrt-v3", missing_assets="warn")
    got = transpiler.load(out).tree
    ref = transpiler.load(BASE / "pbrt" / f"{name}.pbrt").tree
    (pg, dg, ug, fg), (pr, dr, ur, fr) = camera(got), camera(ref)
    assert np.allclose(pg, pr, atol=1e-4), (pg, pr)
    assert np.allclose(dg, dr, atol=1e-4), (dg, dr)
    assert np.allclose(ug, ur, atol=1e-4), (ug, ur)
    assert abs(fg - fr) < 0.01, (fg, fr)
    for key in ("width", "height"):
        assert got["film"]["params"][key] == ref["film"]["params"][key]
    for mid in sorted(set(got["materials"]) & set(ref["materials"])):
        if mid.startswith("_"):
            continue
        ours, theirs = inner_type(got, mid), inner_type(ref, mid)
        if (name, mid) in KNOWN_TYPE_DIFFERENCES:
            assert (ours, theirs) == KNOWN_TYPE_DIFFERENCES[(name, mid)][:2]
        else:
            assert ours == theirs, (mid, ours, theirs)
    if name not in NO_AREA_COMPARE:
        eg, er = emissions(got), emissions(ref)
        assert eg.shape == er.shape and np.allclose(eg, er, rtol=1e-5), (eg, er)


# Scenes whose area lights are not compared, with the reason.
NO_AREA_COMPARE = {
    "lamp": "its area lights sit on OBJ meshes; pbrt-v3 cannot read OBJ and OBJ->PLY conversion comes with "
            "issue 3, so those shapes are dropped (and reported) for now",
}

"""pbrt-v3 -> pbrt-v4 on real scenes.

1. scenes/cornell-box.pbrt and every corpus pbrt-v3 scene whose referenced files are present
   convert to pbrt-v4, and the output passes the strict parameter check (pbrt4_check) with no
   problem and reads back with the same number of shapes.
2. The Bitterli scenes that exist as pbrt-v3 (lahagemann test files) and as pbrt-v4 (gonsolo's
   copies), both with their files present (PAIRS.tsv: cornell-box, veach-mis, volumetric-caustic):
   our v4 output and the reference v4 file give the same camera (position, direction, up within
   1e-4; fov within 0.01 degrees), the same area-light emission, and the same material types.

Differences accepted, each named in ACCEPTED with the reason: gonsolo edited render settings of
his copies (lines marked "# gonsolo": resolution, sample counts, max depth, the Cornell box's pixel
filter) and wrote volumetric-caustic with volpath where the v3 file has bdpt. Those settings are
not compared.
"""
from __future__ import annotations

import csv

import numpy as np
import pytest

from conftest import CORPUS, ROOT, SCENES, corpus_rows, or_skip
from snippets import camera, inner_type

import transpiler
from transpiler.pbrt4_check import check_file

ROWS = corpus_rows({"pbrt-v3"})
SOURCES = [SCENES / "cornell-box.pbrt"] + [CORPUS / r["path"] for r in ROWS]


@pytest.mark.slow
@pytest.mark.parametrize("src", SOURCES, ids=[p.name if p.parent == SCENES else str(p.relative_to(CORPUS)) for p in SOURCES])
def test_v3_scene_converts_to_v4_that_pbrt_v4_accepts(src, tmp_path):
    scene = transpiler.load(src)
    out = transpiler.save(scene, tmp_path / "out", "pbrt-v4")
    assert check_file(out) == []
    back = transpiler.load(out)
    assert back.format == "pbrt-v4"
    assert len(back.tree["shapes"]) == len(scene.tree["shapes"])
    assert "WorldEnd" not in out.read_text()


def test_corpus_has_the_v3_scenes():
    if not CORPUS.exists():
        pytest.skip("../shared/corpus is absent")
    assert len(ROWS) >= 4, [r["path"] for r in ROWS]


def _pairs() -> list[tuple[str, str, str]]:
    index = CORPUS / "PAIRS.tsv"
    if not index.exists():
        return []
    with open(index, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    ok = ("yes", "none-needed")
    return sorted({(r["scene"], r["path_a"], r["path_b"]) for r in rows
                   if r["format_a"] == "pbrt-v3" and r["format_b"] == "pbrt-v4"
                   and r["a_refs_present"] in ok and r["b_refs_present"] in ok})


PAIRS = _pairs()

# What the comparison accepts, per scene: which render settings differ and why.
ACCEPTED = {
    "cornell-box": "gonsolo's copy: 64x64 instead of 1024x1024, 1 spp, maxdepth 4, a gaussian pixel filter (# gonsolo)",
    "veach-mis": "gonsolo's copy: 1 spp instead of 64 (# gonsolo)",
    "volumetric-caustic": "gonsolo's copy: 512x512, 8 spp and volpath where the v3 file asks for bdpt",
}


def emissions(tree):
    out = []
    for s in tree["shapes"]:
        if "emitter" in s:
            r = s["emitter"]["params"]["radiance"]
            out.append(tuple(r["rgb"]) if isinstance(r, dict) else (float(r),) * 3)
    return np.array(sorted(out))


def test_the_three_pairs_are_present():
    if not CORPUS.exists():
        pytest.skip("../shared/corpus is absent")
    assert [p[0] for p in PAIRS] == ["cornell-box", "veach-mis", "volumetric-caustic"]
    assert set(ACCEPTED) == {p[0] for p in PAIRS}


@pytest.mark.parametrize("name,v3,v4", or_skip([pytest.param(*p, id=p[0]) for p in PAIRS], 3))
def test_v3_to_v4_matches_the_reference_v4_file(name, v3, v4, tmp_path):
    out = transpiler.save(transpiler.load(CORPUS / v3), tmp_path, "pbrt-v4")
    assert check_file(out) == []
    assert check_file(CORPUS / v4) == [] or not (ROOT / "rules" / "pbrt-v4.media.yaml").exists()
    got, ref = transpiler.load(out).tree, transpiler.load(CORPUS / v4).tree
    (pg, dg, ug, fg), (pr, dr, ur, fr) = camera(got), camera(ref)
    assert np.allclose(pg, pr, atol=1e-4), (pg, pr)
    assert np.allclose(dg, dr, atol=1e-4), (dg, dr)
    assert np.allclose(ug, ur, atol=1e-4), (ug, ur)
    assert abs(fg - fr) < 0.01, (fg, fr)
    eg, er = emissions(got), emissions(ref)
    assert eg.shape == er.shape and len(eg) >= 1 and np.allclose(eg, er, rtol=1e-6), (eg, er)
    if not (ROOT / "rules" / "pbrt-v4.materials.yaml").exists():
        pytest.skip("rules/pbrt-v4.materials.yaml is not there yet: material types not compared")
    names = sorted(k for k in set(got["materials"]) | set(ref["materials"]) if not k.startswith("_"))
    assert names == sorted(k for k in ref["materials"] if not k.startswith("_"))
    for mid in names:
        assert inner_type(got, mid) == inner_type(ref, mid), mid
    # gonsolo changed the resolution (ACCEPTED), not the frame's aspect ratio.
    assert got["film"]["params"]["width"] / got["film"]["params"]["height"] == \
        ref["film"]["params"]["width"] / ref["film"]["params"]["height"]

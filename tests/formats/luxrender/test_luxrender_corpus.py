"""Every LuxRender 1.x scene of the shared corpus whose files are present (INDEX.tsv format lux-1) reads, converts
to pbrt-v4 (passing the strict v4 parameter check), to Mitsuba 3 (which loads it) and back to LuxRender (which
reads again with the same camera, film and shape count). Skipped when ../shared/corpus is absent."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import CORPUS, corpus_rows

import transpiler

ROWS = corpus_rows({"lux-1"})
IDS = [r["path"] for r in ROWS]

# Failures in other formats' writers, not in the Lux reader (reported to the coordinator, issue 5):
_KNOWN = {
}


def _known(target: str, path: str) -> str | None:
    return next((why for (t, tail), why in _KNOWN.items() if t == target and path.endswith(tail)), None)


@pytest.fixture(scope="module")
def loaded():
    return {}


def _load(path):
    return transpiler.load(CORPUS / path, "luxrender")


@pytest.mark.slow
@pytest.mark.skipif(not ROWS, reason="../shared/corpus is absent or has no lux-1 scene with its files")
@pytest.mark.parametrize("path", IDS)
def test_corpus_scene_reads(path):
    scene = _load(path)
    tree = scene.tree
    if path.endswith(".lxm"):  # a materials fragment read on its own
        assert tree["materials"]
        return
    assert tree["shapes"], "a scene with geometry"
    assert tree["camera"]["type"] in ("perspective", "orthographic")


@pytest.mark.slow
@pytest.mark.skipif(not ROWS, reason="../shared/corpus is absent or has no lux-1 scene with its files")
@pytest.mark.parametrize("target", ["pbrt-v4", "mitsuba-3", "luxrender"])
@pytest.mark.parametrize("path", IDS)
def test_corpus_scene_converts(path, target, tmp_path, request):
    why = _known(target, path)
    if why:  # runs anyway: an XPASS says the other writer was fixed
        request.applymarker(pytest.mark.xfail(reason=why, strict=False))
    out, report = transpiler.convert(CORPUS / path, tmp_path / "out", target, from_format="luxrender")
    if target == "pbrt-v4":
        check = pytest.importorskip("transpiler.pbrt4_check")
        assert check.check_file(out) == []
    elif target == "mitsuba-3":
        mi = pytest.importorskip("mitsuba")
        mi.set_variant("scalar_rgb")
        mi.load_file(str(out))
    else:
        a, b = _load(path).tree, transpiler.load(out).tree
        assert len(b["shapes"]) == len(a["shapes"])
        if "camera" in a:
            assert np.allclose(a["camera"]["params"]["to_world"], b["camera"]["params"]["to_world"], atol=1e-9)
            assert b["camera"]["params"]["fov"] == pytest.approx(a["camera"]["params"]["fov"], rel=1e-9)
        if "film" in a:
            assert (b["film"]["params"]["width"], b["film"]["params"]["height"]) == \
                (a["film"]["params"]["width"], a["film"]["params"]["height"])


OTHER = [r for r in corpus_rows({"pbrt-v3", "pbrt-v4", "mitsuba-0.5/0.6", "mitsuba-3"})
         if int(r["size_bytes"] or 0) < 3_000_000]
_FROM = {"pbrt-v3": None, "pbrt-v4": None, "mitsuba-0.5/0.6": "mitsuba-0.6", "mitsuba-3": "mitsuba-3"}


@pytest.mark.slow
@pytest.mark.skipif(not OTHER, reason="../shared/corpus is absent")
@pytest.mark.parametrize("row", OTHER, ids=[r["path"] for r in OTHER])
def test_other_corpus_scenes_write_as_lux(row, tmp_path):
    """Scenes of the other formats reach Lux (fallbacks for what Lux lacks) and read back with the same
    camera and film."""
    from transpiler.api import save

    scene = transpiler.load(CORPUS / row["path"], _FROM[row["format"]])
    out = save(scene, tmp_path / "out", "luxrender", missing_assets="warn")
    back = transpiler.load(out).tree
    a = scene.tree
    if "camera" in a and "camera" in back:
        assert np.allclose(a["camera"]["params"]["to_world"], back["camera"]["params"]["to_world"], atol=1e-6)
        if "fov" in a["camera"]["params"]:
            assert back["camera"]["params"]["fov"] == pytest.approx(a["camera"]["params"]["fov"], rel=1e-6)
    if "film" in a:
        assert (back["film"]["params"]["width"], back["film"]["params"]["height"]) == \
            (a["film"]["params"]["width"], a["film"]["params"]["height"])

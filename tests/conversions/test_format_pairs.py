"""Every pair among pbrt-v3, pbrt-v4, Mitsuba 0.6 and Mitsuba 3 converts (issue 4): each sample
scene, first brought into each of the four formats, is converted to each of the four and read
back; the camera, the film size, the shapes and the emitted radiance survive, pbrt-v4 output
passes the strict v4 parameter check, and Mitsuba 3 loads its output."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES

import transpiler

FORMATS = ["pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3"]
SAMPLES = ["cornell-box.pbrt", "cornell-box.xml"]


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    """(sample, format) -> the sample scene written in that format by us."""
    root = tmp_path_factory.mktemp("sources")
    out = {}
    for sample in SAMPLES:
        for fmt in FORMATS:
            path, _ = transpiler.convert(SCENES / sample, root / f"{sample}-{fmt}", fmt)
            out[sample, fmt] = path
    return out


def _eye(tree) -> np.ndarray:
    return np.asarray(tree["camera"]["params"]["to_world"], dtype=np.float64)[:3, 3]


def _radiances(tree) -> list:
    return sorted(str(s["emitter"]["params"].get("radiance")) for s in tree["shapes"] if s.get("emitter"))


@pytest.mark.parametrize("target", FORMATS)
@pytest.mark.parametrize("source", FORMATS)
@pytest.mark.parametrize("sample", SAMPLES)
def test_pair_converts_and_keeps_the_scene(sample, source, target, sources, tmp_path):
    src = sources[sample, source]
    original = transpiler.load(SCENES / sample).tree
    out, report = transpiler.convert(src, tmp_path / "out", target, from_format=source)
    back = transpiler.load(out, target).tree
    assert np.allclose(_eye(back), _eye(original), atol=1e-6)
    assert back["camera"]["params"]["fov"] == pytest.approx(original["camera"]["params"]["fov"], abs=1e-6)
    for k in ("width", "height"):
        assert back["film"]["params"][k] == original["film"]["params"][k]
    assert len(back["shapes"]) == len(original["shapes"])
    assert _radiances(back) == _radiances(original)
    if target == "pbrt-v4":
        check = pytest.importorskip("transpiler.pbrt4_check")
        assert check.check_file(out) == []
    if target == "mitsuba-3":
        mi = pytest.importorskip("mitsuba")
        mi.set_variant("scalar_rgb")
        mi.load_file(str(out))

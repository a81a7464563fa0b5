"""Reading Tungsten: every Bitterli Tungsten scene whose files are present converts to Mitsuba 3 and loads there,
and the generic JSON reader's nodes round-trip through the Tungsten rules (write, read, compare)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import CORPUS, corpus_rows, or_skip
from transpiler import api, formats

BITTERLI = [r["path"] for r in corpus_rows({"tungsten"}) if r["path"].startswith("gonsolo__bitterli/")]


def test_no_python_names_tungsten_but_the_verify_adapter():
    """Tungsten is rules, a template and the generic JSON reader: the only Python that names it runs the binary."""
    from conftest import ROOT

    naming = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "transpiler").rglob("*.py")
                    if "tungsten" in p.read_text(encoding="utf-8").lower())
    assert naming == ["transpiler/verify/adapters.py"]


def test_declared_read_and_write():
    f = formats.get("tungsten")
    assert f.read is not None and f.write is not None
    assert "tungsten" in formats.readable() and "tungsten" in formats.writable()


@pytest.mark.parametrize("rel", or_skip(BITTERLI))
def test_bitterli_tungsten_loads_in_mitsuba3(rel, tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    src = CORPUS / rel
    assert formats.detect(src) == "tungsten"
    out, report = api.convert(src, tmp_path, "mitsuba-3")
    scene = mi.load_file(str(out))
    doc = json.loads(src.read_text())
    shapes = [p for p in doc["primitives"] if p["type"] not in ("infinite_sphere", "infinite_sphere_cap", "skydome")]
    assert scene.shapes()  # Mitsuba 3 merges meshes that share a bsdf, so the file's shapes are counted
    assert out.read_text().count("<shape ") == len(shapes)
    sensor = scene.sensors()[0]
    assert list(sensor.film().size()) == doc["camera"]["resolution"]


def test_cornell_box_round_trip(tmp_path):
    """Tungsten -> Tungsten: the same primitives, matrices, albedos and emission."""
    src = CORPUS / "gonsolo__bitterli" / "cornell-box" / "tungsten" / "scene.json"
    if not src.is_file():
        pytest.skip("the Bitterli corpus is absent")
    from test_tungsten_bitterli import geometry, tungsten_matrix

    out, _ = api.convert(src, tmp_path, "tungsten")
    a, b = json.loads(out.read_text()), json.loads(src.read_text())
    assert [p["type"] for p in a["primitives"]] == [p["type"] for p in b["primitives"]]
    for p, q in zip(a["primitives"], b["primitives"]):
        (c1, n1), (c2, n2) = geometry(p), geometry(q)
        assert np.allclose(c1, c2, atol=1e-5)
        if n2 is not None:
            assert np.allclose(n1, n2, atol=1e-6)
        assert np.allclose(p.get("emission", 0), q.get("emission", 0))
    assert np.allclose(tungsten_matrix(a["camera"]["transform"]), tungsten_matrix(b["camera"]["transform"]), atol=1e-6)
    albedo = {m["name"]: m.get("albedo") for m in b["bsdfs"] if m["type"] == "lambert"}
    for m in a["bsdfs"]:
        if m["name"] in albedo:
            assert np.allclose(m["albedo"], albedo[m["name"]])


def test_a_folder_finds_tungsten_scenes_and_no_other_json(tmp_path):
    from transpiler.batch import find_scenes

    (tmp_path / "scene.json").write_text('{"bsdfs": [], "primitives": []}')
    (tmp_path / "package.json").write_text('{"name": "x"}')
    assert find_scenes(tmp_path) == [tmp_path / "scene.json"]

"""Issue 3 acceptance: Mitsuba scenes with OBJ or .serialized meshes convert to pbrt-v3 with every
mesh written as PLY; triangle counts match and positions agree within 1e-6 of the scene's bounding-box
diagonal, checked by reading the written PLY back."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import CORPUS, corpus_rows, or_skip

import transpiler

ROWS = [r for r in corpus_rows({"mitsuba-0.5/0.6", "mitsuba-3"}) if "obj" in r["features"] or "serialized" in r["features"]]


def source_mesh(shape):
    from transpiler.meshio import obj, serialized
    from transpiler.meshes import merge

    f = shape["params"]["filename"]["file"]
    if shape["type"] == "objmesh":
        return merge(obj.read_obj(f))
    return serialized.read_serialized(f, int(shape["params"].get("shape_index", 0)))


def test_there_are_such_scenes():
    if not CORPUS.exists():
        pytest.skip("../shared/corpus is absent")
    assert len(ROWS) >= 3


@pytest.mark.parametrize("row", or_skip([pytest.param(r, id=r["path"]) for r in ROWS]))
def test_meshes_become_ply_with_the_same_triangles(row, tmp_path):
    from transpiler.meshio.ply import read_ply

    src = transpiler.load(CORPUS / row["path"])
    out = transpiler.save(src, tmp_path / "out", "pbrt-v3")
    got = transpiler.load(out).tree
    assert "Shape \"plymesh\"" in out.read_text()
    pairs = [(a, b) for a, b in zip(src.tree["shapes"], got["shapes"]) if a["type"] in ("objmesh", "serialized")]
    assert pairs, "the scene has file meshes"
    meshes = [(source_mesh(a), read_ply(b["params"]["filename"]["file"])) for a, b in pairs]
    everything = np.concatenate([m.positions for m, _ in meshes])
    diagonal = float(np.linalg.norm(everything.max(0) - everything.min(0)))
    for (a, b), (mine, theirs) in zip(pairs, meshes):
        assert b["type"] == "plymesh"
        assert theirs.n_triangles == mine.n_triangles
        corners_src = mine.positions[mine.indices]
        corners_out = theirs.positions[theirs.indices]
        assert np.abs(corners_src - corners_out).max() <= 1e-6 * diagonal

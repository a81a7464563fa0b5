"""Generated PLY files are known as they are written: Mitsuba 3's PLY converter and the area of an emitter do
not read back a file `meshes.write_generated` has just written."""
from __future__ import annotations

from unittest import mock

import numpy as np

from transpiler import meshes
from transpiler.converters.mitsuba_3 import to_mitsuba3_ply
from transpiler.meshio import Mesh


def _mesh() -> Mesh:
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=np.float32)
    return Mesh(p, np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64))


def test_a_generated_file_is_not_read_back():
    path = meshes.write_generated(_mesh(), "quad")
    with mock.patch("transpiler.meshio.ply.read_ply", side_effect=AssertionError("read back")):
        assert to_mitsuba3_ply({"file": str(path)}) == {"file": str(path)}
        assert meshes.mesh_file_area(path) == 1.0
    assert meshes.generated_mesh(path) is not None


def test_only_the_last_few_meshes_stay_in_memory():
    paths = [meshes.write_generated(Mesh(_mesh().positions + i, _mesh().indices), "m") for i in range(10)]
    assert meshes.generated_mesh(paths[0]) is None and meshes.generated_mesh(paths[-1]) is not None
    assert meshes.mesh_file_area(paths[0]) == 1.0  # read from the file
    assert all(meshes.is_generated_triangles(p) for p in paths)

"""The .wo3 mesh reader and writer: a round trip, and the refusals of a malformed file."""
from __future__ import annotations

import numpy as np
import pytest

from transpiler.meshio.mesh import Mesh, MeshError
from transpiler.meshio.wo3 import read_wo3, write_wo3


def test_round_trip(tmp_path):
    mesh = Mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32), np.array([[0, 1, 2]], np.int64),
                np.array([[0, 0, 1]] * 3, np.float32), np.array([[0, 0], [1, 0], [0, 1]], np.float32))
    write_wo3(mesh, tmp_path / "a.wo3")
    back = read_wo3(tmp_path / "a.wo3")
    assert np.array_equal(back.positions, mesh.positions) and np.array_equal(back.indices, mesh.indices)
    assert np.array_equal(back.normals, mesh.normals) and np.array_equal(back.uvs, mesh.uvs)


def test_malformed(tmp_path):
    bad = tmp_path / "b.wo3"
    bad.write_bytes(np.uint64(5).tobytes() + b"\0" * 10)
    with pytest.raises(MeshError):
        read_wo3(bad)

"""Mitsuba .serialized reading and writing (transpiler.meshio.serialized).

The files are built here byte by byte from the layout of Mitsuba 0.6 src/librender/trimesh.cpp,
independently of the writer."""
from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

from transpiler.meshio.mesh import Mesh
from transpiler.meshio.obj import read_obj, write_obj
from transpiler.meshio.serialized import count_serialized, read_serialized, write_serialized

SHARED = Path(__file__).resolve().parents[3] / "shared"
TUTORIALS = SHARED / "corpus" / "mitsuba-renderer__mitsuba-tutorials"


def block(version: int, name: str, positions, indices, normals=None, uvs=None, colors=None,
          double: bool = False, extra_flags: int = 0) -> bytes:
    """One mesh block: 4 header bytes, then the zlib stream."""
    real = "<f8" if double else "<f4"
    flags = (0x2000 if double else 0x1000) | extra_flags
    body = b""
    for bit, arr in ((0x0001, normals), (0x0002, uvs), (0x0008, colors)):
        if arr is not None:
            flags |= bit
    body += struct.pack("<I", flags)
    if version == 4:
        body += name.encode("utf-8") + b"\0"
    positions = np.asarray(positions)
    indices = np.asarray(indices)
    body += struct.pack("<QQ", len(positions), len(indices))
    for arr in (positions, normals, uvs, colors):
        if arr is not None:
            body += np.asarray(arr, dtype=real).tobytes()
    body += np.asarray(indices, dtype="<u4").tobytes()
    return struct.pack("<HH", 0x041C, version) + zlib.compress(body)


def with_dictionary(blocks: list[bytes], version: int) -> bytes:
    offsets, pos = [], 0
    for b in blocks:
        offsets.append(pos)
        pos += len(b)
    table = np.asarray(offsets, dtype="<u8" if version == 4 else "<u4").tobytes()
    return b"".join(blocks) + table + struct.pack("<I", len(blocks))


TRI = [[0, 1, 2], [0, 2, 3]]
P0 = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
N0 = np.array([[0, 0, 1]] * 4, np.float32)
UV0 = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float32)
P1 = np.array([[0.1, 0.2, 0.3], [1e-300, 2.5, -3.75], [4.0, 1e300, 6.0]], np.float64)
C1 = np.array([[1, 0, 0], [0, 0.5, 0], [0, 0, 0.25]], np.float64)
P2 = np.array([[5, 5, 5], [6, 5, 5], [5, 6, 5], [5, 5, 6], [7, 7, 7]], np.float32)
UV2 = np.array([[0.1, 0.9], [0.2, 0.8], [0.3, 0.7], [0.4, 0.6], [0.5, 0.5]], np.float32)
T2 = [[0, 1, 2], [0, 2, 3], [1, 3, 4]]


@pytest.fixture
def three_shapes(tmp_path) -> Path:
    data = with_dictionary([
        block(4, "floor", P0, TRI, normals=N0, uvs=UV0),
        block(4, "dbl", P1, [[0, 1, 2]], colors=C1, double=True, extra_flags=0x0010),
        block(4, "écho", P2, T2, uvs=UV2),
    ], 4)
    p = tmp_path / "three.serialized"
    p.write_bytes(data)
    return p


def test_three_shapes_read_by_index(three_shapes):
    assert count_serialized(three_shapes) == 3

    m = read_serialized(three_shapes)  # shape_index 0 by default
    assert m.name == "floor"
    assert m.positions.dtype == np.float32 and m.indices.dtype == np.int32
    np.testing.assert_array_equal(m.positions, P0)
    np.testing.assert_array_equal(m.normals, N0)
    np.testing.assert_array_equal(m.uvs, UV0)
    np.testing.assert_array_equal(m.indices, TRI)
    assert m.colors is None and m.material is None

    m = read_serialized(three_shapes, 1)
    assert m.name == "dbl"
    assert m.positions.dtype == np.float64
    assert m.positions.tobytes() == P1.tobytes()
    assert m.colors.dtype == np.float32
    np.testing.assert_array_equal(m.colors, C1.astype(np.float32))
    np.testing.assert_array_equal(m.indices, [[0, 1, 2]])
    assert m.normals is None and m.uvs is None

    m = read_serialized(three_shapes, 2)
    assert m.name == "écho"
    np.testing.assert_array_equal(m.positions, P2)
    np.testing.assert_array_equal(m.uvs, UV2)
    np.testing.assert_array_equal(m.indices, T2)
    assert m.normals is None and m.colors is None
    for k in range(3):
        read_serialized(three_shapes, k).validate()


@pytest.mark.parametrize("index", [3, 4, -1])
def test_shape_index_out_of_range(three_shapes, index):
    with pytest.raises(ValueError, match="shape_index"):
        read_serialized(three_shapes, index)


def test_version3_with_uint32_offsets(tmp_path):
    data = with_dictionary([
        block(3, "", P2, T2),
        block(3, "", P1, [[2, 1, 0]], normals=P1, double=True),
        block(3, "", P0, TRI, uvs=UV0),
    ], 3)
    # the dictionary is 3 uint32 offsets and the count
    assert struct.unpack_from("<4I", data, len(data) - 16)[3] == 3
    p = tmp_path / "v3.serialized"
    p.write_bytes(data)
    assert count_serialized(p) == 3
    m0, m1, m2 = (read_serialized(p, k) for k in range(3))
    assert m0.name == m1.name == m2.name == ""
    np.testing.assert_array_equal(m0.positions, P2)
    np.testing.assert_array_equal(m0.indices, T2)
    assert m1.positions.tobytes() == P1.tobytes() and m1.normals.tobytes() == P1.tobytes()
    np.testing.assert_array_equal(m1.indices, [[2, 1, 0]])
    np.testing.assert_array_equal(m2.positions, P0)
    np.testing.assert_array_equal(m2.uvs, UV0)
    with pytest.raises(ValueError, match="out of range"):
        read_serialized(p, 3)


def test_single_block_without_dictionary_and_trailing_bytes(tmp_path):
    p = tmp_path / "one.serialized"
    p.write_bytes(block(4, "solo", P0, TRI))
    assert count_serialized(p) == 1
    np.testing.assert_array_equal(read_serialized(p).positions, P0)
    with pytest.raises(ValueError, match="out of range"):
        read_serialized(p, 1)
    # two blocks without a dictionary are found by walking the zlib streams
    p.write_bytes(block(4, "a", P0, TRI) + block(4, "b", P2, T2))
    assert count_serialized(p) == 2
    assert read_serialized(p, 1).name == "b"


def test_bad_files(tmp_path):
    good = block(4, "x", P0, TRI)
    cases = {
        "magic": struct.pack("<HH", 0x1234, 4) + good[4:],
        "swapped": struct.pack("<HH", 0x1C04, 4) + good[4:],
        "version": struct.pack("<HH", 0x041C, 5) + good[4:],
        "empty": b"",
        "truncated": good[:-8],
        "short_data": struct.pack("<HH", 0x041C, 4) + zlib.compress(struct.pack("<I", 0x1000) + b"x\0"
                                                                     + struct.pack("<QQ", 10, 10)),
        "bad_index": block(4, "x", P0, [[0, 1, 4]]),
    }
    for what, data in cases.items():
        p = tmp_path / f"{what}.serialized"
        p.write_bytes(data)
        with pytest.raises(ValueError):
            read_serialized(p)
        if what in ("magic", "swapped", "version", "empty"):
            with pytest.raises(ValueError):
                count_serialized(p)


# -- the writer ---------------------------------------------------------------------

def random_mesh(rng, n, dtype, **attrs) -> Mesh:
    idx = rng.integers(0, n, (2 * n, 3)).astype(np.int32)
    return Mesh(rng.standard_normal((n, 3)).astype(dtype), idx,
                normals=rng.standard_normal((n, 3)).astype(dtype) if attrs.get("normals") else None,
                uvs=rng.random((n, 2)).astype(dtype) if attrs.get("uvs") else None,
                colors=rng.random((n, 3)).astype(np.float32) if attrs.get("colors") else None,
                name=attrs.get("name", ""))


def test_writer_round_trip_bit_exact(tmp_path):
    rng = np.random.default_rng(7)
    meshes = [random_mesh(rng, 300, np.float32, normals=True, uvs=True, colors=True, name="all"),
              random_mesh(rng, 50, np.float64, uvs=True, name="double"),
              random_mesh(rng, 20, np.float32, name="bare ünïcode")]
    p = tmp_path / "w.serialized"
    write_serialized(meshes, p)
    data = p.read_bytes()
    assert struct.unpack_from("<HH", data, 0) == (0x041C, 4)
    (count,) = struct.unpack_from("<I", data, len(data) - 4)
    assert count == 3
    offsets = struct.unpack_from("<3Q", data, len(data) - 4 - 24)
    assert offsets[0] == 0
    for o in offsets:
        assert struct.unpack_from("<HH", data, o) == (0x041C, 4)
    assert count_serialized(p) == 3
    for k, mesh in enumerate(meshes):
        back = read_serialized(p, k)
        assert back.name == mesh.name
        for attr in ("positions", "normals", "uvs", "colors", "indices"):
            a, b = getattr(mesh, attr), getattr(back, attr)
            if a is None:
                assert b is None, attr
            else:
                assert a.dtype == b.dtype and a.shape == b.shape, attr
                assert a.tobytes() == b.tobytes(), attr
    # flags of the double mesh: double precision and uvs
    d = zlib.decompressobj()
    raw = d.decompress(data[offsets[1] + 4:])
    assert struct.unpack_from("<I", raw, 0)[0] == 0x2000 | 0x0002


def test_writer_accepts_one_mesh_and_refuses_none(tmp_path):
    mesh = Mesh(P0, np.asarray(TRI, np.int64), name="q")
    write_serialized(mesh, tmp_path / "one.serialized")
    back = read_serialized(tmp_path / "one.serialized")
    np.testing.assert_array_equal(back.indices, TRI)
    with pytest.raises(ValueError):
        write_serialized([], tmp_path / "none.serialized")


def test_obj_to_serialized_and_back(tmp_path):
    rng = np.random.default_rng(11)
    mesh = random_mesh(rng, 100, np.float32, normals=True, uvs=True, name="m")
    mesh.indices = np.concatenate([np.arange(100), rng.integers(0, 100, 200)]).astype(np.int32).reshape(-1, 3)
    write_obj(mesh, tmp_path / "m.obj")
    (from_obj,) = read_obj(tmp_path / "m.obj")
    write_serialized([from_obj], tmp_path / "m.serialized")
    back = read_serialized(tmp_path / "m.serialized")
    for attr in ("positions", "normals", "uvs", "indices"):
        assert getattr(back, attr).tobytes() == getattr(mesh, attr).tobytes(), attr


# -- the shared corpus -------------------------------------------------------------

def test_tutorial_corpus_meshes():
    if not TUTORIALS.exists():
        pytest.skip("the mitsuba-tutorials corpus is absent")
    objs = sorted(TUTORIALS.rglob("*.obj"))
    serialized = sorted(TUTORIALS.rglob("*.serialized"))
    if not objs and not serialized:
        pytest.skip("no mesh file in the mitsuba-tutorials corpus")
    for f in objs:
        assert sum(m.n_triangles for m in read_obj(f)) > 0, f
    for f in serialized:
        n = count_serialized(f)
        assert n > 0, f
        for k in range(n):
            m = read_serialized(f, k)
            m.validate()
            assert m.n_triangles > 0, (f, k)

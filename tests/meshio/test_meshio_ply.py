"""PLY reading and writing (transpiler.meshio.ply): formats, types, triangulation, skipping, errors.

The files are written by the tests themselves, with a small independent writer (`make_ply`)
that packs every row with the struct module, so the reader is checked against exact values.
"""
from __future__ import annotations

import os
import struct
import time

import numpy as np
import pytest

from transpiler.meshio.mesh import Mesh
from transpiler.meshio.ply import ply_header, read_ply, write_ply

_STRUCT = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
           "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
           "float": "f", "float32": "f", "double": "d", "float64": "d"}


def make_ply(path, fmt: str, elements, comments=("test file",), newline="\n") -> None:
    """Write a PLY file. elements: [(name, props, rows)] where a prop is ("float", "x") or
    ("list", "uchar", "int", "vertex_indices") and a row is a tuple (a list value is a sequence)."""
    head = ["ply", f"format {fmt} 1.0", *[f"comment {c}" for c in comments]]
    for name, props, rows in elements:
        head.append(f"element {name} {len(rows)}")
        head += [f"property {' '.join(p)}" for p in props]
    head.append("end_header")
    out = bytearray(newline.join(head).encode("ascii") + newline.encode("ascii"))
    order = {"binary_little_endian": "<", "binary_big_endian": ">"}.get(fmt)
    for name, props, rows in elements:
        for row in rows:
            assert len(row) == len(props)
            if order is None:
                words = []
                for p, value in zip(props, row):
                    if p[0] == "list":
                        words += [str(len(value)), *[repr(v) for v in value]]
                    else:
                        words.append(repr(value))
                out += (" ".join(words) + newline).encode("ascii")
            else:
                for p, value in zip(props, row):
                    if p[0] == "list":
                        out += struct.pack(order + _STRUCT[p[1]], len(value))
                        out += struct.pack(order + _STRUCT[p[2]] * len(value), *value)
                    else:
                        out += struct.pack(order + _STRUCT[p[0]], value)
    path.write_bytes(bytes(out))


XYZ = [("float", "x"), ("float", "y"), ("float", "z")]
FACE = [("list", "uchar", "int", "vertex_indices")]
FORMATS = ["ascii", "binary_little_endian", "binary_big_endian"]


def fan(faces):
    """The expected triangles, written out by hand-rolled Python (the oracle)."""
    return [(f[0], f[i], f[i + 1]) for f in faces for i in range(1, len(f) - 1)]


def rows(faces):
    """Face rows for an element whose only property is the index list."""
    return [(f,) for f in faces]


def grid_vertices(n):
    return [(float(i), float(i % 7) * 0.5, -float(i) * 0.25) for i in range(n)]


# ------------------------------------------------------------------------- triangulation

def test_ascii_quad_and_pentagon_become_fans(tmp_path):
    p = tmp_path / "poly.ply"
    faces = [(0, 1, 2, 3, 4), (5, 6, 7), (1, 2, 6, 5)]
    make_ply(p, "ascii", [("vertex", XYZ, grid_vertices(8)), ("face", FACE, rows(faces))])
    m = read_ply(p)
    assert m.indices.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4], [5, 6, 7], [1, 2, 6], [1, 6, 5]]
    assert m.indices.dtype == np.int32
    assert m.positions.dtype == np.float32
    assert m.positions.tolist() == [list(v) for v in grid_vertices(8)]
    assert m.normals is None and m.uvs is None and m.colors is None


@pytest.mark.parametrize("fmt", FORMATS)
def test_mixed_polygons_in_every_format(tmp_path, fmt):
    rng = np.random.default_rng(7)
    n = 50
    faces = [tuple(int(v) for v in rng.choice(n, size=int(k), replace=False)) for k in rng.integers(3, 9, size=300)]
    p = tmp_path / "mixed.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(n)), ("face", FACE, rows(faces))])
    assert read_ply(p).indices.tolist() == [list(t) for t in fan(faces)]


@pytest.mark.parametrize("fmt", FORMATS)
def test_uniform_quads(tmp_path, fmt):
    faces = [(0, 1, 2, 3), (4, 5, 6, 7), (3, 2, 1, 0)]
    p = tmp_path / "quads.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(8)),
                      ("face", [("list", "uint8", "uint32", "vertex_index")], rows(faces))])
    assert read_ply(p).indices.tolist() == [list(t) for t in fan(faces)]


@pytest.mark.parametrize("fmt", ["binary_little_endian", "binary_big_endian"])
def test_degenerate_faces_are_dropped(tmp_path, fmt):
    # rows with 0, 1 or 2 indices yield no triangle (and take the reader's slow, general path)
    faces = [(0, 1, 2), (), (3,), (4, 5), (0, 2, 3, 4), (1, 2)]
    p = tmp_path / "degenerate.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(6)), ("face", FACE, rows(faces))])
    assert read_ply(p).indices.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4]]


def test_many_mixed_faces_binary_matches_ascii(tmp_path):
    # enough rows that the vectorised row search really works over a big body
    rng = np.random.default_rng(3)
    n = 3000
    counts = rng.integers(3, 6, size=20000)
    faces = [tuple(int(v) for v in rng.integers(0, n, size=int(k))) for k in counts]
    verts = grid_vertices(n)
    a, b = tmp_path / "a.ply", tmp_path / "b.ply"
    make_ply(a, "ascii", [("vertex", XYZ, verts), ("face", FACE, rows(faces))])
    make_ply(b, "binary_little_endian", [("vertex", XYZ, verts), ("face", FACE, rows(faces))])
    expect = np.array(fan(faces), dtype=np.int32)
    assert np.array_equal(read_ply(a).indices, expect)
    assert np.array_equal(read_ply(b).indices, expect)


# ---------------------------------------------------------------------------------- types

def test_big_endian_double_positions_and_uint_count_list(tmp_path):
    verts = [(0.1, -2.5e300, 1.0 / 3.0), (np.nextafter(1.0, 2.0), 5e-324, -0.0), (3.0, 4.0, 5.0), (7.0, 8.0, 9.0)]
    faces = [(0, 1, 2, 3), (3, 2, 1)]
    p = tmp_path / "be.ply"
    make_ply(p, "binary_big_endian",
             [("vertex", [("double", "x"), ("double", "y"), ("double", "z")], verts),
              ("face", [("list", "uint", "int", "vertex_indices")], rows(faces))])
    m = read_ply(p)
    assert m.positions.dtype == np.float64
    assert np.array_equal(m.positions.view(np.uint64), np.array(verts, dtype=np.float64).view(np.uint64))
    assert m.indices.tolist() == [[0, 1, 2], [0, 2, 3], [3, 2, 1]]
    assert m.positions.dtype.isnative and m.indices.dtype.isnative


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("count_type,index_type", [("uchar", "int"), ("char", "uint"), ("ushort", "short"),
                                                   ("int16", "uint16"), ("int", "int"), ("uint32", "int32"),
                                                   ("int8", "uint8"), ("uint", "ushort")])
def test_count_and_index_types(tmp_path, fmt, count_type, index_type):
    faces = [(0, 1, 2), (2, 3, 0, 1)]
    p = tmp_path / "t.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(4)),
                      ("face", [("list", count_type, index_type, "vertex_indices")], rows(faces))])
    assert read_ply(p).indices.tolist() == [[0, 1, 2], [2, 3, 0], [2, 0, 1]]


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("ptype", ["char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                   "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"])
def test_position_scalar_types(tmp_path, fmt, ptype):
    verts = [(1, 2, 3), (4, 5, 6), (7, 8, 9)]
    p = tmp_path / "s.ply"
    make_ply(p, fmt, [("vertex", [(ptype, "x"), (ptype, "y"), (ptype, "z")], verts), ("face", FACE, rows([(0, 1, 2)]))])
    m = read_ply(p)
    assert m.positions.tolist() == [list(map(float, v)) for v in verts]
    wide = ptype in ("double", "float64", "int", "uint", "int32", "uint32")
    assert m.positions.dtype == (np.float64 if wide else np.float32)


# ----------------------------------------------------------------------- skipped content

def _busy_elements():
    """A vertex element with extra scalar and list properties between the ones we read, an
    edge element between vertex and face, a face element with properties around its list, and a
    material element at the end: all of it must be skipped."""
    vprops = [("uchar", "flags"), ("float", "x"), ("list", "uchar", "float", "weights"), ("float", "y"),
              ("float", "z"), ("double", "confidence"), ("float", "nx"), ("float", "ny"), ("float", "nz"),
              ("short", "label")]
    verts = [(i % 3, float(i), [0.5] * (i % 4), float(-i), 0.25 * i, 1e-3 * i, 0.0, 0.0, 1.0, -i)
             for i in range(6)]
    eprops = [("int", "vertex1"), ("int", "vertex2"), ("uchar", "red"), ("uchar", "green"), ("uchar", "blue")]
    edges = [(0, 1, 255, 0, 0), (1, 2, 0, 255, 0)]
    fprops = [("uchar", "material_index"), ("list", "uchar", "int", "vertex_indices"),
              ("list", "uchar", "float", "texcoord"), ("float", "quality")]
    faces = [(1, (0, 1, 2), [0.0] * 6, 0.5), (2, (2, 3, 4, 5), [1.0] * 8, 0.25), (0, (5, 4, 3), [], 1.0)]
    mprops = [("uchar", "ambient_red"), ("list", "uchar", "uchar", "name"), ("float", "power")]
    materials = [(10, [65, 66], 1.5), (20, [], 2.5)]
    return [("vertex", vprops, verts), ("edge", eprops, edges), ("face", fprops, faces),
            ("material", mprops, materials)]


@pytest.mark.parametrize("fmt", FORMATS)
def test_extra_elements_and_properties_are_skipped(tmp_path, fmt):
    p = tmp_path / "busy.ply"
    make_ply(p, fmt, _busy_elements())
    m = read_ply(p)
    assert m.positions.tolist() == [[float(i), float(-i), 0.25 * i] for i in range(6)]
    assert m.normals.tolist() == [[0.0, 0.0, 1.0]] * 6
    assert m.indices.tolist() == [[0, 1, 2], [2, 3, 4], [2, 4, 5], [5, 4, 3]]
    assert m.uvs is None and m.colors is None  # the edge colours belong to the edges


@pytest.mark.parametrize("fmt", FORMATS)
def test_face_element_before_vertex_element(tmp_path, fmt):
    p = tmp_path / "order.ply"
    make_ply(p, fmt, [("face", FACE, rows([(0, 1, 2, 3)])), ("vertex", XYZ, grid_vertices(4))])
    m = read_ply(p)
    assert m.indices.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert m.positions.tolist() == [list(v) for v in grid_vertices(4)]


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("names", [("u", "v"), ("s", "t"), ("texture_u", "texture_v"), ("texture_s", "texture_t")])
def test_uv_name_variants(tmp_path, fmt, names):
    verts = [(0.0, 0.0, 0.0, 0.125, 0.75), (1.0, 0.0, 0.0, 1.0, -0.5), (0.0, 1.0, 0.0, 0.0, 2.0)]
    p = tmp_path / "uv.ply"
    make_ply(p, fmt, [("vertex", XYZ + [("float", names[0]), ("float", names[1])], verts),
                      ("face", FACE, rows([(0, 1, 2)]))])
    m = read_ply(p)
    assert m.uvs.dtype == np.float32
    assert m.uvs.tolist() == [[0.125, 0.75], [1.0, -0.5], [0.0, 2.0]]  # as stored: no v flip


# --------------------------------------------------------------------------------- colours

@pytest.mark.parametrize("fmt", FORMATS)
def test_uchar_colours_become_unit_floats(tmp_path, fmt):
    props = XYZ + [("uchar", "red"), ("uchar", "green"), ("uchar", "blue"), ("uchar", "alpha")]
    verts = [(0.0, 0.0, 0.0, 255, 0, 51, 7), (1.0, 0.0, 0.0, 128, 255, 1, 7), (0.0, 1.0, 0.0, 0, 0, 0, 7)]
    p = tmp_path / "c.ply"
    make_ply(p, fmt, [("vertex", props, verts), ("face", FACE, rows([(0, 1, 2)]))])
    m = read_ply(p)
    assert m.colors.dtype == np.float32
    expect = np.array([v[3:6] for v in verts], dtype=np.float64) / 255.0
    assert np.array_equal(m.colors, expect.astype(np.float32))


@pytest.mark.parametrize("fmt", FORMATS)
def test_float_colours_are_kept(tmp_path, fmt):
    props = XYZ + [("float", "red"), ("float", "green"), ("float", "blue")]
    verts = [(0.0, 0.0, 0.0, 0.1, 0.5, 1.0), (1.0, 0.0, 0.0, 0.0, 0.25, 0.75), (0.0, 1.0, 0.0, 1.0, 1.0, 1.0)]
    p = tmp_path / "cf.ply"
    make_ply(p, fmt, [("vertex", props, verts), ("face", FACE, rows([(0, 1, 2)]))])
    m = read_ply(p)
    assert np.array_equal(m.colors, np.array([v[3:] for v in verts], dtype=np.float32))


def test_colours_round_trip_through_uchar(tmp_path):
    colors = np.array([[0.0, 0.5, 1.0], [0.2, 0.4, 0.6], [1.0, 1.0, 0.0]], dtype=np.float32)
    mesh = Mesh(positions=np.eye(3, dtype=np.float32), indices=np.array([[0, 1, 2]], dtype=np.int32), colors=colors)
    p = tmp_path / "c.ply"
    write_ply(mesh, p)
    props = {q["name"]: q["type"] for q in ply_header(p)["elements"][0]["properties"]}
    assert props["red"] == props["green"] == props["blue"] == "uchar"
    back = read_ply(p).colors
    assert np.array_equal(back, (np.rint(colors.astype(np.float64) * 255) / 255).astype(np.float32))
    assert np.abs(back - colors).max() <= 0.5 / 255 + 1e-7


# ------------------------------------------------------------------------------ round trip

def _bits(a):
    return a.view(np.uint32 if a.dtype == np.float32 else np.uint64)


def test_write_then_read_is_bit_exact_float32(tmp_path):
    special = np.array([0.0, -0.0, 1e-45, -1e-45, 1.1754942e-38, 1.17549435e-38, 3.4028235e38, -3.4028235e38,
                        np.inf, -np.inf, np.nan, 1.0 / 3.0, np.pi, -7.5], dtype=np.float32)
    n = 42
    rng = np.random.default_rng(1)
    positions = rng.standard_normal((n, 3)).astype(np.float32)
    positions.flat[: len(special)] = special
    normals = np.roll(positions, 5).copy()
    uvs = rng.random((n, 2), dtype=np.float32)
    uvs.flat[: len(special)] = special
    indices = rng.integers(0, n, size=(60, 3)).astype(np.int32)
    mesh = Mesh(positions=positions, indices=indices, normals=normals, uvs=uvs)
    p = tmp_path / "exact.ply"
    write_ply(mesh, p)
    back = read_ply(p)
    for key in ("positions", "normals", "uvs"):
        a, b = getattr(mesh, key), getattr(back, key)
        assert b.dtype == np.float32 and b.shape == a.shape and b.flags.c_contiguous
        assert np.array_equal(_bits(a), _bits(b)), key
        finite = np.isfinite(a)
        assert np.array_equal(a[finite], b[finite]), key
    assert np.signbit(back.positions.flat[1]) and back.positions.flat[1] == 0.0
    assert back.positions.flat[2] == np.float32(1e-45)  # subnormal survives
    assert np.array_equal(back.indices, indices) and back.indices.dtype == np.int32


def test_write_keeps_float64_as_double(tmp_path):
    positions = np.array([[0.1, 0.2, 0.3], [1e-310, -0.0, 1e300], [1.0, 2.0, 3.0]], dtype=np.float64)
    mesh = Mesh(positions=positions, indices=np.array([[0, 1, 2]], dtype=np.int64))
    p = tmp_path / "d.ply"
    write_ply(mesh, p)
    assert [q["type"] for q in ply_header(p)["elements"][0]["properties"]] == ["double"] * 3
    back = read_ply(p)
    assert back.positions.dtype == np.float64
    assert np.array_equal(_bits(back.positions), _bits(positions))


def test_header_of_written_file(tmp_path):
    mesh = Mesh(positions=np.zeros((3, 3), np.float32), indices=np.array([[0, 1, 2]]),
                normals=np.zeros((3, 3), np.float32), uvs=np.zeros((3, 2), np.float32))
    p = tmp_path / "h.ply"
    write_ply(mesh, p)
    text = p.read_bytes().split(b"end_header\n")[0].decode("ascii").splitlines()
    assert text == ["ply", "format binary_little_endian 1.0", "comment written by transpiler",
                    "element vertex 3", "property float x", "property float y", "property float z",
                    "property float nx", "property float ny", "property float nz",
                    "property float u", "property float v",
                    "element face 1", "property list uchar int vertex_indices"]
    size = len(p.read_bytes()) - p.read_bytes().index(b"end_header\n") - len(b"end_header\n")
    assert size == 3 * 8 * 4 + 1 * 13


def test_random_100k_triangle_mesh_round_trip(tmp_path):
    rng = np.random.default_rng(100)
    n, f = 50_000, 100_000
    mesh = Mesh(positions=rng.standard_normal((n, 3)).astype(np.float32),
                indices=rng.integers(0, n, size=(f, 3)).astype(np.int32),
                normals=rng.standard_normal((n, 3)).astype(np.float32),
                uvs=rng.random((n, 2)).astype(np.float32))
    p = tmp_path / "big.ply"
    write_ply(mesh, p)
    back = read_ply(p)
    for key in ("positions", "normals", "uvs", "indices"):
        assert np.array_equal(getattr(back, key), getattr(mesh, key)), key
    assert back.n_triangles == f and back.colors is None
    back.validate()


def test_writer_packs_rows_in_chunks(tmp_path, monkeypatch):
    # a tiny chunk makes every element span many chunks, with a short last one
    from transpiler.meshio import ply
    monkeypatch.setattr(ply, "_WRITE_CHUNK", 100)
    rng = np.random.default_rng(5)
    n = 1001
    mesh = Mesh(positions=rng.standard_normal((n, 3)).astype(np.float32),
                indices=rng.integers(0, n, size=(777, 3)).astype(np.int64),
                uvs=rng.random((n, 2)).astype(np.float32), colors=rng.random((n, 3)).astype(np.float32))
    p = tmp_path / "chunks.ply"
    write_ply(mesh, p)
    size = len(p.read_bytes()) - p.read_bytes().index(b"end_header\n") - len(b"end_header\n")
    assert size == n * (5 * 4 + 3) + 777 * 13
    back = read_ply(p)
    assert np.array_equal(back.positions, mesh.positions) and np.array_equal(back.uvs, mesh.uvs)
    assert np.array_equal(back.indices, mesh.indices)
    assert np.abs(back.colors - mesh.colors).max() <= 0.5 / 255 + 1e-7


def test_empty_mesh_round_trip(tmp_path):
    mesh = Mesh(positions=np.zeros((0, 3), np.float32), indices=np.zeros((0, 3), np.int32))
    p = tmp_path / "empty.ply"
    write_ply(mesh, p)
    back = read_ply(p)
    assert back.positions.shape == (0, 3) and back.indices.shape == (0, 3)


def test_point_cloud_without_faces(tmp_path):
    p = tmp_path / "points.ply"
    make_ply(p, "binary_little_endian", [("vertex", XYZ, grid_vertices(5))])
    m = read_ply(p)
    assert m.n_vertices == 5 and m.indices.shape == (0, 3)


def test_plyfile_reads_what_we_write(tmp_path):
    plyfile = pytest.importorskip("plyfile")
    mesh = Mesh(positions=np.arange(12, dtype=np.float32).reshape(4, 3),
                indices=np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32))
    p = tmp_path / "x.ply"
    write_ply(mesh, p)
    data = plyfile.PlyData.read(str(p))
    assert np.array_equal(data["vertex"]["y"], mesh.positions[:, 1])
    assert [list(f) for f in data["face"]["vertex_indices"]] == mesh.indices.tolist()


# ---------------------------------------------------------------------------------- header

def test_ply_header_reads_only_the_header(tmp_path):
    p = tmp_path / "h.ply"
    make_ply(p, "binary_big_endian", _busy_elements(), comments=("made by a test", "second"))
    body_start = p.read_bytes().index(b"end_header\n") + len(b"end_header\n")
    p.write_bytes(p.read_bytes()[: body_start + 3])  # the body is cut short: the header is still fine
    h = ply_header(p)
    assert h["format"] == "binary_big_endian" and h["version"] == "1.0"
    assert h["comments"] == ["made by a test", "second"]
    assert h["header_bytes"] == body_start
    assert [(e["name"], e["count"]) for e in h["elements"]] == [("vertex", 6), ("edge", 2), ("face", 3), ("material", 2)]
    assert h["elements"][0]["properties"][:3] == [
        {"name": "flags", "type": "uchar"}, {"name": "x", "type": "float"},
        {"name": "weights", "type": "list", "count_type": "uchar", "item_type": "float"}]
    with pytest.raises(ValueError, match="truncated"):
        read_ply(p)


@pytest.mark.parametrize("fmt", FORMATS)
def test_crlf_header_and_ascii_body(tmp_path, fmt):
    p = tmp_path / "crlf.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(4)), ("face", FACE, rows([(0, 1, 2, 3)]))], newline="\r\n")
    m = read_ply(p)
    assert m.indices.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert m.positions.tolist() == [list(v) for v in grid_vertices(4)]


@pytest.mark.parametrize("fmt", ["binary_little_endian", "binary_big_endian"])
def test_negative_list_count(tmp_path, fmt):
    p = tmp_path / "neg.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(3)), ("face", FACE, rows([(0, 1, 2)]))])
    data = bytearray(p.read_bytes())
    data[-13] = 0xFF  # the count byte of the only face, as a char: -1
    p.write_bytes(bytes(data).replace(b"list uchar int", b"list char  int"))
    _one_line_error(p, "truncated body \\(or bad list counts\\)")


# ---------------------------------------------------------------------------------- errors

def _one_line_error(path, match):
    with pytest.raises(ValueError, match=match) as info:
        read_ply(path)
    msg = str(info.value)
    assert "\n" not in msg and str(path) in msg
    return msg


def test_bad_magic(tmp_path):
    p = tmp_path / "bad.ply"
    p.write_bytes(b"plx\nformat ascii 1.0\nend_header\n")
    _one_line_error(p, "not a PLY file")
    p.write_bytes(b"")
    _one_line_error(p, "not a PLY file")
    with pytest.raises(ValueError, match="not a PLY file"):
        ply_header(p)


def test_missing_end_header(tmp_path):
    p = tmp_path / "noend.ply"
    p.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n")
    _one_line_error(p, "end_header")


@pytest.mark.parametrize("line,match", [
    ("property float16 x", "unknown property type 'float16'"),
    ("property list float int vertex_indices", "not an integer type"),
    ("property list uchar quad vertex_indices", "unknown property type 'quad'"),
])
def test_unknown_type(tmp_path, line, match):
    p = tmp_path / "type.ply"
    p.write_bytes(f"ply\nformat ascii 1.0\nelement vertex 1\n{line}\nend_header\n1\n".encode())
    _one_line_error(p, match)


def test_bad_format_and_keyword(tmp_path):
    p = tmp_path / "fmt.ply"
    p.write_bytes(b"ply\nformat binary_middle_endian 1.0\nend_header\n")
    _one_line_error(p, "unknown format")
    p.write_bytes(b"ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n")
    _one_line_error(p, "unknown keyword 'elemnt'")
    p.write_bytes(b"ply\nformat ascii 1.0\nelement vertex many\nend_header\n")
    _one_line_error(p, "bad element count")


@pytest.mark.parametrize("fmt", FORMATS)
def test_truncated_body(tmp_path, fmt):
    p = tmp_path / "cut.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(4)), ("face", FACE, rows([(0, 1, 2), (0, 2, 3, 1)]))])
    data = p.read_bytes()
    p.write_bytes(data[:-3])  # inside the last face
    _one_line_error(p, "truncated|values")
    start = data.index(b"end_header\n") + len(b"end_header\n")
    p.write_bytes(data[: start + 5])  # inside the vertices
    _one_line_error(p, "truncated|values")


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("bad", [4, 100, -1])
def test_index_out_of_range(tmp_path, fmt, bad):
    p = tmp_path / "range.ply"
    make_ply(p, fmt, [("vertex", XYZ, grid_vertices(4)), ("face", FACE, rows([(0, 1, 2), (0, 2, bad)]))])
    msg = _one_line_error(p, "out of range")
    assert str(bad) in msg


def test_ascii_token_that_is_not_a_number(tmp_path):
    p = tmp_path / "nan.ply"
    p.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  b"property float z\nend_header\n1 2 three\n")
    _one_line_error(p, "not a number")


def test_ascii_row_with_wrong_length_names_its_line(tmp_path):
    p = tmp_path / "row.ply"
    p.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                  b"0 0 0\n1 0 0\n0 1\n3 0 1 2\n")
    _one_line_error(p, "line 12: element .vertex. row has 2 values")
    p.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                  b"0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n")
    _one_line_error(p, "line 13: element .face.")


def test_no_vertex_element(tmp_path):
    p = tmp_path / "nov.ply"
    make_ply(p, "ascii", [("point", XYZ, grid_vertices(2))])
    _one_line_error(p, "no 'vertex' element")


def _random_mesh(n: int, nf: int, seed: int = 3) -> Mesh:
    rng = np.random.default_rng(seed)
    return Mesh(positions=rng.standard_normal((n, 3)).astype(np.float32),
                indices=rng.integers(0, n, size=(nf, 3)).astype(np.int32),
                normals=rng.standard_normal((n, 3)).astype(np.float32),
                uvs=rng.random((n, 2), dtype=np.float32))


def test_threaded_copies_and_pipelined_writes_are_bit_exact(tmp_path, monkeypatch):
    """Big meshes are copied in parallel row ranges and written in pipelined chunks; force both
    on a small mesh (uneven ranges, several chunks) and compare every bit."""
    import transpiler.meshio.ply as ply
    monkeypatch.setattr(ply, "_PARALLEL_ROWS", 8)
    monkeypatch.setattr(ply, "_COPY_ROWS", 5)
    monkeypatch.setattr(ply, "_WRITE_CHUNK", 200)
    monkeypatch.setattr(ply.os, "cpu_count", lambda: 3)
    mesh = _random_mesh(1001, 777)
    p = tmp_path / "big.ply"
    write_ply(mesh, p)
    monkeypatch.setattr(ply, "_WRITE_CHUNK", 1 << 20)
    q = tmp_path / "one-chunk.ply"
    write_ply(mesh, q)
    assert p.read_bytes() == q.read_bytes()
    back = read_ply(p)
    for key in ("positions", "normals", "uvs", "indices"):
        a, b = getattr(mesh, key), getattr(back, key)
        assert b.flags.c_contiguous and np.array_equal(_bits(a) if a.dtype.kind == "f" else a,
                                                       _bits(b) if b.dtype.kind == "f" else b), key
    raw = bytearray(p.read_bytes())  # face 700's second index set to 1001, in the last row range
    raw[-13 * (777 - 700) + 1 + 4: -13 * (777 - 700) + 1 + 8] = struct.pack("<i", 1001)
    (tmp_path / "bad.ply").write_bytes(bytes(raw))
    with pytest.raises(ValueError, match="face index 1001 out of range for 1001 vertices"):
        read_ply(tmp_path / "bad.ply")


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_reading_works_in_a_forked_child_after_the_parent_used_its_threads(tmp_path, monkeypatch):
    """A forked child inherits the module's pool object but not its threads; it must not hang."""
    import transpiler.meshio.ply as ply
    monkeypatch.setattr(ply, "_PARALLEL_ROWS", 8)
    mesh = _random_mesh(300, 200)
    p = tmp_path / "m.ply"
    write_ply(mesh, p)
    read_ply(p)  # the parent starts its threads
    pid = os.fork()
    if pid == 0:  # child: exit 0 only if the read completes and is right
        try:
            os._exit(0 if np.array_equal(read_ply(p).indices, mesh.indices) else 3)
        except BaseException:
            os._exit(4)
    deadline = time.monotonic() + 30
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, 9)
            pytest.fail("the forked child hung reading a PLY file")
        time.sleep(0.02)
    assert os.waitstatus_to_exitcode(status) == 0


_VERTS = ("vertex", [("float", "x"), ("float", "y"), ("float", "z")], [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)])


@pytest.mark.parametrize("fmt", ["binary_little_endian", "binary_big_endian"])
@pytest.mark.parametrize("faces, expected", [
    ([(0, 1, 2), (0, 2, 3)], True),
    ([(0, 1, 2, 3)], False),
    ([(0, 1, 2), (0, 1, 2, 3), (0, 2, 3)], False),
    ([(0, 1)] + [(0, 1, 2)] * 5 + [(0, 1, 2, 3)], False),  # a 2-gon and a quad: as many bytes as 7 triangles
    ([], True),
])
def test_triangles_only_tells_from_the_face_counts(tmp_path, fmt, faces, expected) -> None:
    """triangles_only answers as the face lists a full read finds (every count 3), for either byte order."""
    from transpiler.meshio.ply import triangles_only

    p = tmp_path / "m.ply"
    make_ply(p, fmt, [_VERTS, ("face", [("list", "uchar", "int", "vertex_indices")], [(f,) for f in faces])])
    assert triangles_only(p) is expected
    if expected:
        assert read_ply(p).n_triangles == len(faces)


def test_triangles_only_with_fixed_face_properties_and_wide_counts(tmp_path) -> None:
    from transpiler.meshio.ply import triangles_only

    props = [("int", "flags"), ("list", "ushort", "uint", "vertex_indices"), ("float", "quality")]
    p = tmp_path / "m.ply"
    make_ply(p, "binary_little_endian", [_VERTS, ("face", props, [(7, (0, 1, 2), 0.5), (8, (0, 2, 3), 1.5)])])
    assert triangles_only(p) is True
    make_ply(p, "binary_little_endian", [_VERTS, ("face", props, [(7, (0, 1, 2), 0.5), (8, (0, 1, 2, 3), 1.5)])])
    assert triangles_only(p) is False


def test_triangles_only_leaves_to_a_full_read_what_it_cannot_tell(tmp_path) -> None:
    """None (read the mesh) for ascii, a list before the faces, another face list, and a file cut short."""
    from transpiler.meshio.ply import triangles_only

    tri = ("face", [("list", "uchar", "int", "vertex_indices")], [((0, 1, 2),), ((0, 2, 3),)])
    p = tmp_path / "m.ply"
    make_ply(p, "ascii", [_VERTS, tri])
    assert triangles_only(p) is None
    listed = ("vertex", [("float", "x"), ("list", "uchar", "float", "w")], [(0, (1.0,)), (1, ()), (2, ()), (3, ())])
    make_ply(p, "binary_little_endian", [listed, tri])
    assert triangles_only(p) is None
    two = ("face", [("list", "uchar", "int", "vertex_indices"), ("list", "uchar", "float", "texcoord")],
           [((0, 1, 2), (0.0,) * 6)])
    make_ply(p, "binary_little_endian", [_VERTS, two])
    assert triangles_only(p) is None
    make_ply(p, "binary_little_endian", [_VERTS, tri])
    p.write_bytes(p.read_bytes()[:-1])
    assert triangles_only(p) is None

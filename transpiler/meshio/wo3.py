"""The .wo3 binary mesh format: a little-endian uint64 vertex count, that many vertices of 8 float32 (position,
normal, uv), a uint64 triangle count, that many triangles of three uint32 vertex indices and an int32 material
index, as its renderer reads and writes it (src/core/io/MeshIO.cpp loadWo3/saveWo3, src/core/primitives/Vertex.hpp,
src/core/primitives/Triangle.hpp TriangleI; the repository is named in the rule table that declares wo3)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .mesh import Mesh, MeshError

_VERTEX = np.dtype([("p", "<f4", 3), ("n", "<f4", 3), ("uv", "<f4", 2)])
_TRIANGLE = np.dtype([("v", "<u4", 3), ("material", "<i4")])


def read_wo3(path) -> Mesh:
    """The mesh of a .wo3 file; MeshError when it is shorter or longer than its counts say, or an index is out of
    range. Normals that are all zero (a file written without them) are None."""
    data = Path(path).read_bytes()
    if len(data) < 8:
        raise MeshError(f"{path}: too short for a .wo3 mesh", path)
    nv = int(np.frombuffer(data, "<u8", 1, 0)[0])
    end_v = 8 + nv * _VERTEX.itemsize
    if end_v + 8 > len(data):
        raise MeshError(f"{path}: {nv} vertices do not fit in {len(data)} bytes", path)
    verts = np.frombuffer(data, _VERTEX, nv, 8)
    nt = int(np.frombuffer(data, "<u8", 1, end_v)[0])
    if end_v + 8 + nt * _TRIANGLE.itemsize != len(data):
        raise MeshError(f"{path}: {nt} triangles do not match the file's size", path)
    if nt == 0:
        raise MeshError(f"{path}: the file holds no faces", path)
    tris = np.frombuffer(data, _TRIANGLE, nt, end_v + 8)
    idx = tris["v"].astype(np.int64)
    if idx.max() >= nv:
        raise MeshError(f"{path}: a triangle indexes vertex {int(idx.max())} of {nv}", path)
    normals = verts["n"].copy()
    return Mesh(verts["p"].copy(), idx, None if not normals.any() else normals, verts["uv"].copy())


def write_wo3(mesh: Mesh, path) -> None:
    """Write a mesh as .wo3 (missing normals and uvs as zeros, material -1)."""
    mesh.validate()
    n = mesh.n_vertices
    verts = np.zeros(n, _VERTEX)
    verts["p"] = mesh.positions
    if mesh.normals is not None:
        verts["n"] = mesh.normals
    if mesh.uvs is not None:
        verts["uv"] = mesh.uvs
    tris = np.zeros(mesh.n_triangles, _TRIANGLE)
    tris["v"] = mesh.indices
    tris["material"] = -1
    with open(path, "wb") as f:
        f.write(np.uint64(n).astype("<u8").tobytes())
        f.write(verts.tobytes())
        f.write(np.uint64(mesh.n_triangles).astype("<u8").tobytes())
        f.write(tris.tobytes())

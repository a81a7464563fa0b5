"""Mitsuba `.serialized` meshes (versions 3 and 4) read and written with numpy.

Layout (Mitsuba 0.6 `src/librender/trimesh.cpp`; Mitsuba 3 `src/shapes/serialized.cpp`), all
little-endian. Each mesh is a block: uint16 magic 0x041C, uint16 version (3 or
4), then a zlib stream holding uint32 flags, the NUL-terminated UTF-8 name
(version 4 only), uint64 vertex and triangle counts, positions, normals (flag
0x0001), uvs (0x0002) and colours (0x0008), float32 or float64 (0x2000), and
uint32 triangle indices. A file with several meshes ends with a dictionary: the
absolute offset of every block (uint64 in version 4, uint32 in version 3), then
the uint32 number of meshes.

The face-normals flag (0x0010) has no place in `Mesh` and is ignored, as
Mitsuba 3 does (only the scene's `face_normals` property counts there).
"""
from __future__ import annotations

import mmap
import os
import struct
import zlib
from contextlib import contextmanager
from typing import NamedTuple

import numpy as np

from ..inputs import BoundedInflater, current, size_text
from .mesh import Mesh, MeshError

__all__ = ["read_serialized", "count_serialized", "write_serialized"]

MAGIC = 0x041C
HAS_NORMALS = 0x0001
HAS_UVS = 0x0002
HAS_TANGENTS = 0x0004  # never stored
HAS_COLORS = 0x0008
FACE_NORMALS = 0x0010
SINGLE_PRECISION = 0x1000
DOUBLE_PRECISION = 0x2000

def read_serialized(path, shape_index: int = 0) -> Mesh:
    """Mesh number `shape_index` of a `.serialized` file.

    Arrays keep the file's precision (float32 or float64); colours are float32;
    indices are int32 (int64 beyond 2**31 vertices). Like Mitsuba, index 0 is read
    from the start of the file without consulting the dictionary."""
    shape_index = int(shape_index)
    with _mapped(path) as buf:
        version = _header(buf, 0, path)
        if shape_index < 0:
            raise MeshError(f"{path}: shape_index {shape_index} is negative", path)
        offset = 0
        if shape_index > 0:
            offsets = _offsets(buf, version, path)
            if shape_index >= len(offsets):
                raise MeshError(f"{path}: shape_index {shape_index} is out of range "
                                f"(the file holds {len(offsets)} mesh{'es' if len(offsets) != 1 else ''})", path)
            offset = offsets[shape_index]
        return _read_block(buf, offset, path)


def count_serialized(path) -> int:
    """How many meshes a `.serialized` file holds (from its dictionary, or by walking the
    blocks when the file has none)."""
    with _mapped(path) as buf:
        return len(_offsets(buf, _header(buf, 0, path), path))


def write_serialized(meshes: list[Mesh], path, *, level: int = 1) -> None:
    """Write meshes as one version-4 `.serialized` file with its dictionary.

    A mesh is written in double precision when its positions are float64, else in
    single precision (its other arrays are converted to that precision). `level` is
    the zlib level: 1 compresses mesh data about as well as 6 and four times faster."""
    if isinstance(meshes, Mesh):
        meshes = [meshes]
    meshes = list(meshes)
    if not meshes:
        raise ValueError("write_serialized needs at least one mesh")
    offsets = []
    with open(path, "wb") as f:
        for mesh in meshes:
            mesh.validate()
            name = mesh.name.encode("utf-8")
            if b"\0" in name:
                raise ValueError(f"mesh name {mesh.name!r} contains a NUL character")
            if mesh.n_triangles and int(mesh.indices.max()) >= 2**32:
                raise ValueError("the .serialized format has 32-bit indices")
            double = mesh.positions.dtype == np.float64
            real = np.dtype("<f8" if double else "<f4")
            flags = DOUBLE_PRECISION if double else SINGLE_PRECISION
            arrays = [mesh.positions]
            for bit, arr in ((HAS_NORMALS, mesh.normals), (HAS_UVS, mesh.uvs), (HAS_COLORS, mesh.colors)):
                if arr is not None:
                    flags |= bit
                    arrays.append(arr)
            offsets.append(f.tell())
            f.write(struct.pack("<HH", MAGIC, 4))
            z = zlib.compressobj(level)
            f.write(z.compress(struct.pack("<I", flags) + name + b"\0"
                               + struct.pack("<QQ", mesh.n_vertices, mesh.n_triangles)))
            for arr in arrays:
                f.write(z.compress(np.ascontiguousarray(arr, dtype=real).tobytes()))
            f.write(z.compress(np.ascontiguousarray(mesh.indices, dtype="<u4").tobytes()))
            f.write(z.flush())
        f.write(np.asarray(offsets, dtype="<u8").tobytes())
        f.write(struct.pack("<I", len(meshes)))


@contextmanager
def _mapped(path):
    with open(path, "rb") as f:
        if os.fstat(f.fileno()).st_size == 0:
            yield b""
            return
        with mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as m:
            yield m


def _header(buf, offset: int, path) -> int:
    """The version of the block at `offset`; ValueError unless it is a v3/v4 block."""
    if len(buf) < offset + 4:
        raise MeshError(f"{path}: no .serialized mesh header at offset {offset}", path)
    magic, version = struct.unpack_from("<HH", buf, offset)
    if magic == 0x1C04:
        raise MeshError(f"{path}: a .serialized file of an old Mitsuba version (byte-swapped magic 0x1C04)", path)
    if magic != MAGIC:
        raise MeshError(f"{path}: not a Mitsuba .serialized mesh (bad magic 0x{magic:04X} at offset {offset})", path)
    if version not in (3, 4):
        raise MeshError(f"{path}: unsupported .serialized version {version} at offset {offset}", path)
    return version


def _offsets(buf, version: int, path) -> list[int]:
    """The offsets of the blocks: the dictionary's when it is consistent, else found by walking."""
    size = len(buf)
    width = 8 if version == 4 else 4
    if size >= 8:
        (count,) = struct.unpack_from("<I", buf, size - 4)
        table = size - 4 - width * count
        if 0 < count and table >= 4:
            offs = list(struct.unpack_from(f"<{count}{'Q' if version == 4 else 'I'}", buf, table))
            if (offs[0] == 0 and all(a < b for a, b in zip(offs, offs[1:])) and offs[-1] + 4 <= table
                    and all(buf[o:o + 2] == b"\x1c\x04" for o in offs)):
                return offs
    return _walk(buf, path)


def _walk(buf, path) -> list[int]:
    """The offsets of consecutive blocks from the start of the file (a file without dictionary). Each stream
    is run to its end to find the next block, without keeping its output, and refused when it holds more
    than its header declares (Mitsuba's writer, trimesh.cpp TriMesh::serialize, writes exactly that)."""
    offs, pos = [], 0
    while pos + 4 <= len(buf) and buf[pos:pos + 2] == b"\x1c\x04":
        version = _header(buf, pos, path)
        offs.append(pos)
        h = _block_header(buf, pos, version, path)
        with _stream_errors(path, pos):
            try:
                h.z.skip_to_end(h.z.produced - len(h.z.out) + h.need + _SLACK)
            except OverflowError:
                raise MeshError(f"{path}: the zlib stream at offset {pos + 4} holds more than the "
                                 f"{size_text(h.need)} of mesh data its header declares", path) from None
        pos = h.z.end
    return offs


_SLACK = 1 << 16  # bytes a stream may hold past its declared data (a walk refuses more)
_MAX_NAME = 1 << 16  # the longest mesh name read


class _BlockHeader(NamedTuple):
    z: BoundedInflater  # positioned at the mesh data
    flags: int
    name: str
    nv: int
    nf: int
    need: int  # bytes of mesh data the header declares


@contextmanager
def _stream_errors(path, offset: int):
    """A truncated or corrupt zlib stream of the block at `offset` as a MeshError naming it."""
    try:
        yield
    except EOFError:
        raise MeshError(f"{path}: the zlib stream at offset {offset + 4} is truncated", path) from None
    except zlib.error as e:
        raise MeshError(f"{path}: corrupt zlib stream at offset {offset + 4}: {e}", path) from None


def _block_header(buf, offset: int, version: int, path) -> _BlockHeader:
    """Start inflating the block at `offset` and read its header (flags, name, counts). The mesh data it
    declares is checked against --max-input-size (transpiler/inputs.py) before any of it is inflated."""
    where = f"{path}: mesh at offset {offset}"
    z = BoundedInflater(buf, offset + 4)
    with _stream_errors(path, offset):
        head = z.read(4)
        if len(head) < 4:
            raise MeshError(f"{where}: truncated", path)
        (flags,) = struct.unpack_from("<I", head, 0)
        name = ""
        if version == 4:
            raw = z.read_until(b"\0", _MAX_NAME)
            if raw is None:
                raise MeshError(f"{where}: the name is not NUL-terminated", path)
            name = raw.decode("utf-8", "replace")
        counts = z.read(16)
    if len(counts) < 16:
        raise MeshError(f"{where}: truncated", path)
    nv, nf = struct.unpack_from("<QQ", counts, 0)
    per_vertex = 3 + sum(k for bit, k in ((HAS_NORMALS, 3), (HAS_UVS, 2), (HAS_COLORS, 3)) if flags & bit)
    need = per_vertex * nv * (8 if flags & DOUBLE_PRECISION else 4) + 12 * nf
    limit = current().max_input_size
    if need > limit:
        raise MeshError(f"{where}: its header declares {nv} vertices and {nf} triangles ({size_text(need)}), "
                         f"more than --max-input-size {size_text(limit)}", path)
    return _BlockHeader(z, flags, name, nv, nf, need)


def _read_block(buf, offset: int, path) -> Mesh:
    """The mesh of the block at `offset`: its stream is inflated in bounded chunks up to the size its header
    declares and no further (Mitsuba reads just that much, trimesh.cpp TriMesh(Stream *))."""
    version = _header(buf, offset, path)
    where = f"{path}: mesh at offset {offset}"
    z, flags, name, nv, nf, need = _block_header(buf, offset, version, path)
    with _stream_errors(path, offset):
        raw = z.read(need)
    if len(raw) < need:
        raise MeshError(f"{where}: holds {len(raw)} bytes of mesh data, "
                         f"{nv} vertices and {nf} triangles need {need}", path)
    p = 0
    real = np.dtype("<f8" if flags & DOUBLE_PRECISION else "<f4")
    groups = [(True, 3)] + [(bool(flags & bit), k) for bit, k in ((HAS_NORMALS, 3), (HAS_UVS, 2), (HAS_COLORS, 3))]
    native = real.newbyteorder("=")
    arrays = []
    for present, k in groups:
        if not present:
            arrays.append(None)
            continue
        a = np.frombuffer(raw, dtype=real, count=nv * k, offset=p).reshape(nv, k)
        arrays.append(a.astype(native, copy=False))
        p += nv * k * real.itemsize
    idx = np.frombuffer(raw, dtype="<u4", count=3 * nf, offset=p).reshape(nf, 3)
    if nf and int(idx.max()) >= nv:
        raise MeshError(f"{where}: a triangle index is out of range ({nv} vertices)", path)
    idx = idx.astype(np.uint32, copy=False).view(np.int32) if nv < 2**31 else idx.astype(np.int64)
    positions, normals, uvs, colors = arrays
    return Mesh(positions=positions, indices=idx, normals=normals, uvs=uvs,
                colors=None if colors is None else colors.astype(np.float32, copy=False), name=name)

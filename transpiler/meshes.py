"""Mesh data the converters generate: Mitsuba's rectangle and cube as triangle
meshes, and binary little-endian PLY output, all with numpy (no per-vertex loops)."""
from __future__ import annotations

import atexit
import hashlib
import shutil
import tempfile
from pathlib import Path

import numpy as np

_GENERATED: Path | None = None


def generated_dir() -> Path:
    """A per-process folder for files that converters create (moved into OUTDIR by assets)."""
    global _GENERATED
    if _GENERATED is None:
        _GENERATED = Path(tempfile.mkdtemp(prefix="transpiler-generated-"))
        atexit.register(shutil.rmtree, _GENERATED, True)
    return _GENERATED


def rectangle() -> dict:
    """Mitsuba `rectangle`: [-1,1]^2 in z=0, normal +z, uv = ((x+1)/2, (y+1)/2) (mitsuba.md 7).

    Mitsuba's v = 0 is the image's top row; canonical uvs put v = 0 at the bottom (pbrt's
    convention), so v is returned as 1 - (y+1)/2."""
    p = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float64)
    uv = (p[:, :2] + 1) / 2
    uv[:, 1] = 1.0 - uv[:, 1]
    return {"positions": p, "indices": np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64),
            "normals": np.tile([0.0, 0.0, 1.0], (4, 1)), "uvs": uv}


def cube() -> dict:
    """Mitsuba `cube`: [-1,1]^3, 24 vertices with per-face normals and [0,1]^2 uv per face."""
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u_axis, v_axis = [(1, 2), (2, 0), (0, 1)][axis]
            corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64)
            p = np.zeros((4, 3))
            p[:, axis] = sign
            p[:, u_axis] = corners[:, 0]
            p[:, v_axis] = corners[:, 1] * sign  # keeps counter-clockwise winding seen from outside
            faces.append((p, n))
    positions = np.concatenate([f[0] for f in faces])
    normals = np.concatenate([np.tile(f[1], (4, 1)) for f in faces])
    base = (np.arange(6) * 4)[:, None]
    indices = (base + np.array([0, 1, 2, 0, 2, 3])).reshape(-1, 3).astype(np.int64)
    # Mitsuba's per-face uv with v flipped into the canonical bottom-left convention.
    uvs = np.tile(np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=np.float64), (6, 1))
    return {"positions": positions, "indices": indices, "normals": normals, "uvs": uvs}


def write_ply(mesh: dict, path: Path) -> Path:
    """Binary little-endian PLY with float32 attributes and int32 triangle lists."""
    p = np.asarray(mesh["positions"], dtype=np.float32).reshape(-1, 3)
    idx = np.asarray(mesh["indices"], dtype=np.int32).reshape(-1, 3)
    cols = [("x", p[:, 0]), ("y", p[:, 1]), ("z", p[:, 2])]
    if mesh.get("normals") is not None and np.size(mesh["normals"]) == p.size:
        n = np.asarray(mesh["normals"], dtype=np.float32).reshape(-1, 3)
        cols += [("nx", n[:, 0]), ("ny", n[:, 1]), ("nz", n[:, 2])]
    if mesh.get("uvs") is not None and np.size(mesh["uvs"]) == len(p) * 2:
        uv = np.asarray(mesh["uvs"], dtype=np.float32).reshape(-1, 2)
        cols += [("u", uv[:, 0]), ("v", uv[:, 1])]
    vertex = np.empty(len(p), dtype=[(name, "<f4") for name, _ in cols])
    for name, data in cols:
        vertex[name] = data
    face = np.empty(len(idx), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    face["n"] = 3
    face["i"] = idx
    header = ["ply", "format binary_little_endian 1.0", "comment written by transpiler",
              f"element vertex {len(p)}"] + [f"property float {name}" for name, _ in cols] + [
        f"element face {len(idx)}", "property list uchar int vertex_indices", "end_header"]
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(vertex.tobytes())
        f.write(face.tobytes())
    return path


def write_generated_ply(mesh: dict, stem: str) -> Path:
    """Write a mesh into the generated folder under a name derived from its content (deterministic)."""
    h = hashlib.sha1()
    for key in ("positions", "indices", "normals", "uvs"):
        if mesh.get(key) is not None:
            h.update(np.ascontiguousarray(mesh[key]).tobytes())
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in stem) or "mesh"
    return write_ply(mesh, generated_dir() / "meshes" / f"{safe}-{h.hexdigest()[:8]}.ply")


def merge(parts: list) -> "Mesh":
    """Several meshes (OBJ groups) as one; an attribute missing from any part is dropped from all."""
    from .meshio import Mesh

    if len(parts) == 1:
        return parts[0]
    offsets = np.cumsum([0] + [m.n_vertices for m in parts[:-1]])
    idx = np.concatenate([m.indices.astype(np.int64) + o for m, o in zip(parts, offsets)])

    def cat(name: str):
        arrays = [getattr(m, name) for m in parts]
        return None if any(a is None for a in arrays) else np.concatenate(arrays)

    return Mesh(np.concatenate([m.positions for m in parts]), idx, cat("normals"), cat("uvs"), cat("colors"),
                name=parts[0].name)


def flip_v(mesh: "Mesh") -> "Mesh":
    """The same mesh with v -> 1 - v (between the top-left and bottom-left image origins)."""
    from dataclasses import replace

    if mesh.uvs is None:
        return mesh
    uv = np.array(mesh.uvs, copy=True)
    uv[:, 1] = 1.0 - uv[:, 1]
    return replace(mesh, uvs=uv.astype(mesh.uvs.dtype, copy=False))


def write_generated(mesh: "Mesh", stem: str) -> Path:
    """Write a Mesh as binary PLY into the generated folder, named by its content (deterministic)."""
    from .meshio.ply import write_ply as write

    h = hashlib.sha1()
    for arr in (mesh.positions, mesh.indices, mesh.normals, mesh.uvs, mesh.colors):
        if arr is not None:
            h.update(np.ascontiguousarray(arr).tobytes())
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in stem) or "mesh"
    path = generated_dir() / "meshes" / f"{safe}-{h.hexdigest()[:8]}.ply"
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists():
        write(mesh, path)
    return path
